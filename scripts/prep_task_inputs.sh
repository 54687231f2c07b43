#!/bin/bash
# Regenerate one task's RL-suite inputs (issue 9): D_sim from a state policy (or the scripted expert),
# the sim-pretrained visuomotor BC, 20 stand-in human demos in `real`, the human-BC head and D_real
# (20 successful BC rollouts in `real`). Every stage resumes.
#   scripts/prep_task_inputs.sh TASK SOURCE [BC_STEPS]
#   ONLY=demos scripts/prep_task_inputs.sh TASK SOURCE   # only D_sim and the 20 human demos (Table II's inputs)
#   e.g. scripts/prep_task_inputs.sh dex_grasp runs/pre2/s19_dex_seed1_bc10 1500
#   D=runs/exp/pick_place_rot3 BC_ARGS="--augment-rotate-deg 3" scripts/prep_task_inputs.sh pick_place expert
#     # another output directory (default runs/exp/TASK) and extra `pretrain bc` options
set -euo pipefail
TASK=${1:?task}; SOURCE=${2:?"state-policy run dir or 'expert'"}; BC_STEPS=${3:-1500}
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=${D:-runs/exp/$TASK}; BC_ARGS=${BC_ARGS:-}
$P pretrain collect --out $D/states_sim --task $TASK --source $SOURCE --episodes 100 --workers 1 --seed 0
$P pretrain render $D/states_sim --out $D/dsim --task $TASK --image-size 64 --workers 1
$P pretrain collect --out $D/states_human --task $TASK --profile real --source expert_human --episodes 20 --workers 1 --seed 7
$P pretrain render $D/states_human --out $D/human0 --task $TASK --profile real --image-size 64 --jitter-pos-m 0 --jitter-angle-deg 0 --workers 1 --seed 7
[ "${ONLY:-}" = demos ] && { echo PREP_DONE $TASK demos; exit 0; }
$P pretrain bc $D/dsim --task $TASK --run-dir $D/bc_sim --steps $BC_STEPS --batch-size 32 --checkpoint-every 250 $BC_ARGS
$P pretrain eval --policy $D/bc_sim --task $TASK --profile twin --episodes 20 --image-size 64
$P pretrain eval --policy $D/bc_sim --task $TASK --profile real --episodes 20 --image-size 64
$P experiment head-bc $D/human0 --task $TASK --encoder $D/bc_sim/bc_policy.rec --out $D/bc_human.rec --steps 3000
$P experiment rollouts --task $TASK --bc $D/bc_sim/bc_policy.rec --out $D/dreal --successes 20 --max-attempts 150
echo PREP_DONE $TASK
