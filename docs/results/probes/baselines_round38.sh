#!/bin/bash
# Thirty-eighth round (issue 9): the baselines with the gripper CQL penalty. SimLauncher's pick_insert recipe and
# pick_place's penalty row carry gripper_cql_weight=0.5; IBRL ran without it. "Same budget, do not tune the
# baselines down": IBRL here gets the penalty too, on exactly its earlier inputs and settings.
#   docs/results/probes/baselines_round38.sh [stage ...]   stages:
#     place_S    pick_place IBRL (place_round22.sh ibrl_S's human-BC head, human demos, margin 0.02, gripper ε 0.1)
#                + gripper_cql_weight=0.5, seed S, 15 000 steps (runs/probe38/ibrl_place_gcql05_seedS)
#     insert_S   pick_insert IBRL (insert_round20.sh ibrl S's inputs and settings) + gripper_cql_weight=0.5,
#                seed S, 15 000 steps (runs/probe38/ibrl_insert_gcql05_seedS)
#     unseen     the runs at 15 000 on the 60 unseen scenes (place: launch_selection/round38_unseen60,
#                insert: insert_rl20/round38_unseen60)
# Each run goes to the background (log with a DONE line). Inputs: place_round22.sh inputs bc headbc (and the
# dreal stage for the SimLauncher runs it is compared with); insert_round19.sh dlat bclat_0 bclat_1,
# insert_inputs.sh human, insert_round20.sh launch.
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
W=runs/probe38; G="--agent gripper_epsilon=0.1 --agent proposal_margin=0.02 --agent gripper_cql_weight=0.5 --eval-every 1000"
bg() { (trap '' HUP; "$@") > /dev/null 2>&1 & }
for stage in "$@"; do seed=${stage##*_}; case $stage in
  place_*)  bg env OUT=$W STEPS=15000 SEED=$seed METHOD=ibrl BC=runs/exp/pick_place_sel/bc_human_s1.rec \
              REAL="runs/exp/pick_place/human0/*" docs/results/probes/warm_probe_run.sh ibrl_place_gcql05_seed$seed $G ;;
  insert_*) D=runs/exp/pick_insert
            bg env OUT=$W STEPS=15000 SEED=$seed TASK=pick_insert IMAGE_SIZE=128 SIM=$D/dslot_lat1_128 METHOD=ibrl \
              BC=runs/exp/pick_insert_sel19/bc_human.rec REAL="$D/human0_funnel128/*" \
              docs/results/probes/warm_probe_run.sh ibrl_insert_gcql05_seed$seed $G ;;
  unseen)   docs/results/probes/unseen60.sh docs/results/probes/launch_selection/round38_unseen60 0.02 $W/ibrl_place_gcql05_seed{0,1,2}
            docs/results/probes/unseen60.sh docs/results/probes/insert_rl20/round38_unseen60 0.02 \
              $W/ibrl_insert_gcql05_seed{0,1,2} ;;
  *) echo "unknown stage $stage (place_S, insert_S, unseen)" >&2; exit 2 ;;
esac; done
