#!/bin/bash
# Thirty-first round (issue 9): is pick_insert's limit the 15 000-step budget? The table's seed-0 runs of
# insert_round20.sh, continued from their 15 000-step checkpoints to 30 000 env steps with nothing else changed.
# The actor of SimLauncher's recipe is frozen for its first 20 000 updates and β anneals over 20 000 env steps
# (TrainConfig / AgentConfig defaults), so within 15 000 steps only the critic learned; past 20 000 the actor
# trains and the proposal turns greedy. Each stage copies the run dir of runs/probe20 into runs/probe31 once (the
# 15 000-step checkpoint there stays as it was) and resumes the copy with STEPS=30000.
#   docs/results/probes/insert_round31.sh sl     sl_slot_margin002_gcql05 (SimLauncher, margin 0.02 + gripper CQL 0.5)
#   docs/results/probes/insert_round31.sh ibrl   ibrl_slot_margin002 (IBRL, margin 0.02)
#   docs/results/probes/insert_round31.sh res    sl_slot_res005_gcql05 (SimLauncher, residual actor s = 0.05)
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
copy() { [ -d runs/probe31/$1 ] || { mkdir -p runs/probe31; cp -r runs/probe20/$1 runs/probe31/$1; }; }
for stage in "$@"; do case $stage in
  sl)   copy sl_slot_margin002_gcql05; OUT=runs/probe31 STEPS=30000 docs/results/probes/insert_round20.sh gcql 0 ;;
  ibrl) copy ibrl_slot_margin002; OUT=runs/probe31 STEPS=30000 docs/results/probes/insert_round20.sh ibrl 0 ;;
  res)  copy sl_slot_res005_gcql05; OUT=runs/probe31 STEPS=30000 docs/results/probes/insert_round20.sh resgcql 0 ;;
  *) echo "unknown stage $stage (sl, ibrl or res)" >&2; exit 2 ;;
esac; done
echo ROUND31_DONE "$@"
