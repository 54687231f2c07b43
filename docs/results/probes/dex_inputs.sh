#!/bin/bash
# Sixteenth round (issue 9): rebuild dex_grasp's RL inputs (the fourth round's recipe) with BC seeds as launch
# candidates. Every stage resumes.   docs/results/probes/dex_inputs.sh [stage ...]   stages: state demos bc_S
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=${D:-runs/exp/dex_grasp}; S=runs/pre2/s19_dex_seed1_bc10
for stage in "$@"; do case $stage in
  state)   # SAC + expert demos on the privileged state (docs/results.md "State policies"; 100 % twin, 98 % real then)
    $P pretrain state --algo sac --run-dir $S --task dex_grasp --seed 1 --total-env-steps 60000 --sac-bc-weight 10
    $P pretrain eval --policy $S --kind state --task dex_grasp --profile twin --episodes 50 ;;
  demos)   # D_sim (100 state-policy episodes at 64²) and the 20 stand-in human demos (scripts/prep_task_inputs.sh)
    ONLY=demos scripts/prep_task_inputs.sh dex_grasp $S ;;
  bc_*)    # the launch candidates: BC seeds on the same D_sim, the fourth round's recipe run to 3000 steps (the
           # learning rate is constant, so each run's 1500-step checkpoint is the fourth round's 1500-step recipe)
    s=${stage#bc_}
    $P pretrain bc $D/dsim --task dex_grasp --run-dir $D/bc_sim_s$s --steps 3000 --batch-size 32 --seed $s --checkpoint-every 250 ;;
  *) echo "unknown stage $stage (state, demos, bc_S)" >&2; exit 2 ;;
esac; done
echo INPUTS_DONE "$@"
