#!/bin/bash
# Twenty-fifth round (issue 9): does pick_insert's launch BC improve with twice the latency-1 demos? The
# nineteenth round's BC (100 funnel_slot demos from the latency-1 twin, seed 1: insert_round19.sh dlat) inserts
# 90 % alone in `real` for BC seed 0 and 30 % for seed 1; its misses sit on the start square's edges (twenty-first
# round). This round adds 100 more demos (collection seed 2, the same twin and expert) and trains the same 128²
# recipe on all 200, for as many epochs. Every stage resumes.
#   docs/results/probes/insert_round25.sh [stage ...]   stages: dlat2 bc200_S (S = BC seed) eval200_S_STEP
#     dlat2           100 funnel_slot demos, collection seed 2, latency-1 twin, rendered at 128²
#     bc200_S         BC seed S on dslot_lat1_128 + dslot_lat1s2_128, 6000 steps (the 100-demo BC's 3000 steps
#                     were about 15 epochs; 0 % at 1500 steps, 7.5 epochs), checkpoints every 250
#     eval200_S_STEP  export that checkpoint, then insert_phases.py on the 20 evaluation scenes in `real`
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=${D:-runs/exp/pick_insert}; OUTD=docs/results/probes/insert_bc200
L=docs/results/probes/insert_slot/profiles/twin_latency1.yaml
mkdir -p $OUTD
for stage in "$@"; do case $stage in
  dlat2)
    $P pretrain collect --out $D/states_slot_lat1_s2 --task pick_insert --profile $L --source expert --expert-approach funnel_slot --episodes 100 --workers 1 --seed 2
    $P pretrain render $D/states_slot_lat1_s2 --out $D/dslot_lat1s2_128 --task pick_insert --profile $L --image-size 128 --workers 1 --seed 2 ;;
  bc200_*)
    s=${stage#bc200_}
    $P pretrain bc $D/dslot_lat1_128 $D/dslot_lat1s2_128 --task pick_insert --run-dir $D/bc_slotlat200_s$s --steps 6000 \
      --batch-size 32 --seed $s --checkpoint-every 250 --input-size 128 --augment-shift-pad 8 ;;
  eval200_*)
    IFS=_ read -r _ s step <<< "$stage"; R=$D/bc_slotlat200_s$s; E=$R/bc_step$step.rec; F=$OUTD/phases_s${s}_${step}_real.json
    [ -f $E ] || .venv/bin/python docs/results/table2/export_ckpt.py $R $step $E
    [ -f $F ] || .venv/bin/python docs/results/probes/insert_phases.py --policy $E --profile real --episodes 20 --image-size 128 --out $F ;;
  *) echo "unknown stage $stage (dlat2, bc200_S, eval200_S_STEP)" >&2; exit 2 ;;
esac; done
echo ROUND25_DONE "$@"
