#!/bin/bash
# Fortieth round (issue 9): pick_insert's SimLauncher recipe (proposal margin 0.02, gripper CQL 0.5, the
# twentieth round's launch BC and D_real) with its actor learning from the first online updates instead of
# being frozen for 20 000 (`actor_update_after`, whose default dates from the early rounds' collapse, before the
# margin and the gripper penalty existed). The paper's RL actor learns from the start; here the margin keeps the
# BC's command unless the critic prefers the actor's by 0.02, so a drifting actor should cost little.
#   docs/results/probes/insert_round40.sh actor N    sl_slot_margin002_gcql05_actor1000[_sN] in runs/probe40
#   docs/results/probes/insert_round40.sh rules N    that run's 20 evaluation scenes at its latest checkpoint with
#                                                  margins 0.02 (its own), 0, -100 (the learnt actor's action on
#                                                  every step; the gripper critic still picks the command) and
#                                                  100 (the BC alone): insert_rl20/round40_rules_actor1000[_sN].json
#   docs/results/probes/insert_round40.sh unseen N   the 60 unseen scenes at margin 0.02 (unseen60.sh)
# Resumes (warm_probe_run.sh); inputs: docs/results/probes/insert_round19.sh dlat bclat_0 bclat_1,
# insert_inputs.sh human, insert_round20.sh launch.
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
D=runs/exp/pick_insert; S=runs/exp/pick_insert_sel19
export OUT=${OUT:-runs/probe40} TASK=pick_insert IMAGE_SIZE=128 SIM=$D/dslot_lat1_128 STEPS=${STEPS:-15000}
grep -q '^chosen: candidate 0' $S/selection.log || { echo "the selection did not choose candidate 0; see $S/selection.log" >&2; exit 1; }
n=${2:-0}; sfx=$([ "$n" = 0 ] || echo _s$n)   # the seed and its run-name suffix (none for seed 0)
case ${1:?stage: actor, rules or unseen} in
  actor) export SEED=$n
    BC=$D/bc_slotlat128_s0/bc_policy.rec REAL="$S/sel_0/*" docs/results/probes/warm_probe_run.sh \
      sl_slot_margin002_gcql05_actor1000$sfx --agent gripper_epsilon=0.1 --eval-every 1000 \
      --agent proposal_margin=0.02 --agent gripper_cql_weight=0.5 --agent actor_update_after=1000 ;;
  rules) J=docs/results/probes/insert_rl20/round40_rules_actor1000$sfx.json
    [ -s $J ] || { .venv/bin/python docs/results/probes/proposal_rule.py $OUT/sl_slot_margin002_gcql05_actor1000$sfx \
      --rules min --margins 0.02 0 -100 100 --json $J.tmp && mv $J.tmp $J; } ;;
  unseen)
    docs/results/probes/unseen60.sh docs/results/probes/insert_rl20/round40_unseen60 0.02 $OUT/sl_slot_margin002_gcql05_actor1000$sfx ;;
  *) echo "unknown stage $1 (actor, rules, unseen)" >&2; exit 2 ;;
esac
echo ROUND40_DONE "$@"
