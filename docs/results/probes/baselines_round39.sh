#!/bin/bash
# Thirty-ninth round (issue 9): does the gripper penalty make IBRL defer to its human-BC head? The thirty-eighth round
# measured IBRL + gripper_cql_weight=0.5 (baselines_round38.sh) far under IBRL without it and read that as deference;
# this measures it on the runs at 15 000, on their own 20 evaluation scenes:
#   docs/results/probes/baselines_round39.sh [stage ...]   stages:
#     defer_place   pick_place runs (runs/probe38/ibrl_place_gcql05_seed{0,1,2}): each trial at the run's margin (0.02)
#                   and with the BC head alone (margin 100), trial by trial (proposal_rule.py), and where the gripper
#                   critic differs from the BC's command (grip_preferences.py) → launch_selection/round39_*.json
#     defer_insert  the same for pick_insert (runs/probe38/ibrl_insert_gcql05_seed{0,1,2}) → insert_rl20/round39_*.json
# Each output is skipped where it exists, so an interrupted call resumes file by file.
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=docs/results/probes; W=runs/probe38
defer() {   # defer TASKWORD DEST: both probes on the three seeds of runs/probe38/ibrl_TASKWORD_gcql05_seed*
  local runs=($W/ibrl_$1_gcql05_seed{0,1,2}) out
  out=$2/round39_margins_ibrl_$1_gcql05.json
  [ -s "$out" ] || { .venv/bin/python $P/proposal_rule.py "${runs[@]}" --rules min --margins 0.02 100 --json "$out.tmp"
                     mv "$out.tmp" "$out"; }
  out=$2/round39_grip_preferences_ibrl_$1_gcql05.json
  [ -s "$out" ] || { .venv/bin/python $P/grip_preferences.py "${runs[@]}" --json "$out.tmp"; mv "$out.tmp" "$out"; }
}
for stage in "$@"; do case $stage in
  defer_place)  defer place $P/launch_selection ;;
  defer_insert) defer insert $P/insert_rl20 ;;
  *) echo "unknown stage $stage (defer_place, defer_insert)" >&2; exit 2 ;;
esac; done
