#!/bin/bash
# Fifteenth round (issue 9): rebuild pick_insert's RL inputs at 128² (the sixth round's recipe, docs/results.md
# "Where the pick_insert BC fails") with BC seeds 0..N-1 as launch candidates. Every stage resumes.
#   docs/results/probes/insert_inputs.sh [stage ...]     stages: dsim bc_S bc6_S (S = seed) human
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=${D:-runs/exp/pick_insert}
for stage in "$@"; do case $stage in
  dsim)   # 100 funnel-expert demos in the twin, rendered at 128²
    $P pretrain collect --out $D/states_funnel --task pick_insert --source expert --expert-approach funnel --episodes 100 --workers 1 --seed 0
    $P pretrain render $D/states_funnel --out $D/dfunnel128 --task pick_insert --image-size 128 --workers 1 ;;
  bc_*)   # the 128² BC recipe, 3000 steps (the sixth round's RL input was seed 0's 3000-step export)
    s=${stage#bc_}
    $P pretrain bc $D/dfunnel128 --task pick_insert --run-dir $D/bc_funnel128_s$s --steps 3000 --batch-size 32 --seed $s \
      --checkpoint-every 250 --input-size 128 --augment-shift-pad 8 ;;
  bc6_*)  # the sixth round's exact schedule: 1500 steps, then a copy resumed to 3000 (a resume re-seeds the batch
          # stream with seed + step, so this is a different draw from a straight 3000-step run of the same seed)
    s=${stage#bc6_}; R=$D/bc_funnel128_s${s}_1500; C=$D/bc_funnel128_s${s}_r3000
    $P pretrain bc $D/dfunnel128 --task pick_insert --run-dir $R --steps 1500 --batch-size 32 --seed $s \
      --checkpoint-every 250 --input-size 128 --augment-shift-pad 8
    [ -d $C ] || { mkdir -p $C && cp -r $R/{checkpoints,config.json,log.jsonl} $C/; }
    $P pretrain bc $D/dfunnel128 --task pick_insert --run-dir $C --steps 3000 --batch-size 32 --seed $s \
      --checkpoint-every 250 --input-size 128 --augment-shift-pad 8 ;;
  human)  # 20 stand-in human demos in `real` (funnel approach) for IBRL / RLPD
    $P pretrain collect --out $D/states_human_funnel --task pick_insert --profile real --source expert_human --expert-approach funnel --episodes 20 --workers 1 --seed 7
    $P pretrain render $D/states_human_funnel --out $D/human0_funnel128 --task pick_insert --profile real --image-size 128 --jitter-pos-m 0 --jitter-angle-deg 0 --workers 1 --seed 7 ;;
  *) echo "unknown stage $stage (dsim, bc_S, bc6_S, human)" >&2; exit 2 ;;
esac; done
echo INPUTS_DONE "$@"
