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
#     avg200_S / avglat_S  the mean of the second half's checkpoints (export_ckpt.py FIRST-LAST: 3250-6000 of a
#                     bc200 run, 1750-3000 of the nineteenth round's 100-demo bclat run), then as eval200
#     lat1twin        every last-step and averaged BC above on the 20 evaluation scenes in the latency-1 twin (no
#                     robot time: can the twin choose among BCs?)
#     launch          the launch selection over the four averaged BCs (CANDS; 10 rollouts each in `real`), the
#                     chosen one's D_real to 20 successes, IBRL's human-BC head on its encoder (launch_round.sh)
#     sl_N / ibrl_N   SimLauncher with pick_insert's recipe (margin 0.02, gripper CQL 0.5) / IBRL (margin 0.02)
#                     from the chosen BC, seed N, 15 000 steps, into runs/probe25 (the twentieth round's settings)
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=${D:-runs/exp/pick_insert}; OUTD=docs/results/probes/insert_bc200
L=docs/results/probes/insert_slot/profiles/twin_latency1.yaml
SEL=runs/exp/pick_insert_sel25; SIMS="$D/dslot_lat1_128 $D/dslot_lat1s2_128"   # the RL's D_sim: all 200 latency-1 demos
# the launch candidates: the four averaged BCs (two 100-demo seeds, two 200-demo seeds), in this order
CANDS=($D/bc_slotlat128_s0/bc_avg1750-3000.rec $D/bc_slotlat128_s1/bc_avg1750-3000.rec
       $D/bc_slotlat200_s0/bc_avg3250-6000.rec $D/bc_slotlat200_s1/bc_avg3250-6000.rec)
mkdir -p $OUTD
phases() {  # POLICY PROFILE OUT.json: the 20 evaluation scenes, unless OUT.json exists
  [ -f $3 ] || .venv/bin/python docs/results/probes/insert_phases.py --policy $1 --profile $2 --episodes 20 --image-size 128 --out $3; }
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
    phases $E real $F ;;
  avg200_*|avglat_*)
    kind=${stage%%_*}; s=${stage#*_}
    case $kind in avg200) R=$D/bc_slotlat200_s$s; span=3250-6000 ;; avglat) R=$D/bc_slotlat128_s$s; span=1750-3000 ;; esac
    E=$R/bc_avg$span.rec; F=$OUTD/phases_${kind}_s${s}_real.json
    [ -f $E ] || .venv/bin/python docs/results/table2/export_ckpt.py $R $span $E
    phases $E real $F ;;
  lat1twin)
    for E in $D/bc_slotlat128_s{0,1}/bc_policy.rec $D/bc_slotlat200_s{0,1}/bc_policy.rec "${CANDS[@]}"; do
      F=$OUTD/lat1twin_$(basename $(dirname $E))_$(basename $E .rec).json
      phases $E $L $F
    done ;;
  launch)
    HUMAN=$D/human0_funnel128 TASK=pick_insert IMAGE_SIZE=128 SIM=$SIMS OUT=runs/probe25 TAG=avg NO_RL=1 \
      docs/results/probes/launch_round.sh $SEL "${CANDS[@]}" ;;
  sl_*|ibrl_*)
    IFS=_ read -r method n <<< "$stage"; sfx=$([ "$n" = 0 ] || echo _s$n)
    best=$(sed -n 's/^chosen: candidate \([0-9]*\).*/\1/p' $SEL/selection.log)
    [ -n "$best" ] || { echo "no launch selection in $SEL; run the launch stage first" >&2; exit 1; }
    run() { env OUT=runs/probe25 TASK=pick_insert IMAGE_SIZE=128 SIM="$SIMS" SEED=$n STEPS=15000 \
      docs/results/probes/warm_probe_run.sh "$@" --agent gripper_epsilon=0.1 --agent proposal_margin=0.02 --eval-every 1000; }
    case $method in
      sl) BC=${CANDS[$best]} REAL="$SEL/sel_$best/*" run sl_avg_margin002_gcql05$sfx --agent gripper_cql_weight=0.5 ;;
      ibrl) METHOD=ibrl BC=$SEL/bc_human.rec REAL="$D/human0_funnel128/*" run ibrl_avg_margin002$sfx ;;
    esac ;;
  *) echo "unknown stage $stage (dlat2, bc200_S, eval200_S_STEP, avg200_S, avglat_S, lat1twin, launch, sl_N, ibrl_N)" >&2; exit 2 ;;
esac; done
echo ROUND25_DONE "$@"
