#!/bin/bash
# Thirty-seventh round (issue 9): pick_place's SimLauncher recipe with the gripper CQL penalty. The round's probe
# (grip_preferences.py) found the expert-D_sim warm start's gripper critic closing before the banana is between the
# fingers and keeping a gripper closed on nothing shut against the BC's reopen; the twentieth round's penalty
# (gripper_cql_weight=0.5, pick_insert's recipe) pushes the gripper critic down on the commands the data never
# took, which is that extrapolation. Everything else is the table's recipe (place_round22.sh sl_S: launch BC
# runs/bcvar/s1, D_sim runs/exp/pick_place/dsim, D_real sel_s1, margin 0.02, gripper ε 0.1, 15 000 steps).
#   docs/results/probes/place_round37.sh [stage ...]   stages:
#     gcql_S    the recipe + gripper_cql_weight=0.5, seed S, 15 000 steps (runs/probe37/sl_gcql05_seedS, in the
#               background, log with a DONE line)
#     warm      its warm start alone (a 1-step run of seed 0, runs/probe37/warm_gcql05_seed0), evaluated at margins
#               -100 / 0.02 / 100 ($T/round37_warmstart_margins_gcql05.json) and by grip_preferences.py
#               ($T/round37_grip_preferences_gcql05.json)
#     unseen    the three runs at 15 000 on the 60 unseen scenes ($T/round37_unseen60/)
# Inputs: docs/results/probes/place_round22.sh inputs bc dreal.
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
W=runs/probe37; T=docs/results/probes/launch_selection
G="--agent gripper_epsilon=0.1 --agent proposal_margin=0.02 --agent gripper_cql_weight=0.5"
run() {   # NAME STEPS: the recipe with the penalty in $W
  OUT=$W STEPS=$2 SEED=${SEED:-0} BC=runs/bcvar/s1/bc_policy.rec REAL="runs/exp/pick_place_sel/sel_s1/*" \
    docs/results/probes/warm_probe_run.sh "$1" $G --eval-every 1000
}
for stage in "$@"; do seed=${stage##*_}; case $stage in
  gcql_*) (trap '' HUP; SEED=$seed run sl_gcql05_seed$seed 15000) > /dev/null 2>&1 & ;;
  warm)   run warm_gcql05_seed0 1
          .venv/bin/python docs/results/probes/proposal_rule.py $W/warm_gcql05_seed0 --rules min --margins -100 0.02 100 \
            --trials 20 --json $T/round37_warmstart_margins_gcql05.json
          .venv/bin/python docs/results/probes/grip_preferences.py $W/warm_gcql05_seed0 \
            --json $T/round37_grip_preferences_gcql05.json ;;
  unseen) docs/results/probes/unseen60.sh $T/round37_unseen60 0.02 $W/sl_gcql05_seed{0,1,2} ;;
  *) echo "unknown stage $stage"; exit 2 ;;
esac; done
