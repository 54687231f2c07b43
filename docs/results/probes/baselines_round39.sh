#!/bin/bash
# Thirty-ninth round (issue 9): does the gripper penalty make IBRL defer to its human-BC head? The thirty-eighth round
# measured IBRL + gripper_cql_weight=0.5 (baselines_round38.sh) far under IBRL without it and read that as deference;
# this measures it at 15 000 steps on the runs' own 20 evaluation scenes: each trial at the run's margin (0.02) and
# with the BC head alone (margin 100), trial by trial (proposal_rule.py), and where the gripper critic differs from
# the BC's command and which action ran, per task stage (grip_preferences.py).
#   docs/results/probes/baselines_round39.sh [stage ...]   stages:
#     defer_place   the penalised pick_place runs, runs/probe38/ibrl_place_gcql05_seed{0,1,2}
#                   → launch_selection/round39_{margins,grip_preferences}_ibrl_place_gcql05.json
#     defer_insert  the penalised pick_insert runs, runs/probe38/ibrl_insert_gcql05_seed{0,1,2} → insert_rl20/
#     base_place    IBRL without the penalty, seed 0 (place_round22.sh ibrl_0 reruns runs/probe14/ibrl_enc_s1_margin002_seed0)
#                   → launch_selection/round39_{margins,grip_preferences}_ibrl_place_nopenalty.json
#     base_insert   the same for pick_insert (insert_round20.sh ibrl 0 reruns runs/probe20/ibrl_slot_margin002) → insert_rl20/
# Each output is skipped where it exists, so an interrupted call resumes file by file.
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=docs/results/probes; W=runs/probe38
defer() {   # defer OUT_PREFIX RUN...: both probes on the runs → OUT_PREFIX's two JSONs (round39_{margins,grip_preferences}_NAME)
  local dir=${1%/*} name=${1##*/} out; shift
  out=$dir/round39_margins_$name.json
  [ -s "$out" ] || { .venv/bin/python $P/proposal_rule.py "$@" --rules min --margins 0.02 100 --json "$out.tmp"
                     mv "$out.tmp" "$out"; }
  out=$dir/round39_grip_preferences_$name.json
  [ -s "$out" ] || { .venv/bin/python $P/grip_preferences.py "$@" --json "$out.tmp"; mv "$out.tmp" "$out"; }
}
for stage in "$@"; do case $stage in
  defer_place)  defer $P/launch_selection/ibrl_place_gcql05 $W/ibrl_place_gcql05_seed{0,1,2} ;;
  defer_insert) defer $P/insert_rl20/ibrl_insert_gcql05 $W/ibrl_insert_gcql05_seed{0,1,2} ;;
  base_place)   defer $P/launch_selection/ibrl_place_nopenalty runs/probe14/ibrl_enc_s1_margin002_seed0 ;;
  base_insert)  defer $P/insert_rl20/ibrl_insert_nopenalty runs/probe20/ibrl_slot_margin002 ;;
  *) echo "unknown stage $stage (defer_place, defer_insert, base_place, base_insert)" >&2; exit 2 ;;
esac; done
