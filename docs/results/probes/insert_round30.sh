#!/bin/bash
# Thirtieth round (issue 9): DAgger for pick_insert's sim-BC. The nineteenth round's latency-1 BC (seed 0, 90 % alone
# in `real`) drives the latency-1 twin, the funnel_slot expert labels every state it reaches (`pretrain dagger`), and
# the BC is trained again on the demos + those states. Every stage resumes.
#   docs/results/probes/insert_round30.sh [stage ...]
#     dag1                 100 student-driven, expert-labelled episodes (seed 100), rendered at 128² in the same profile
#     ft1_S                fine-tune the student on demos + dag1 (1500 steps, BC seed S)
#     dag2, ft2_S          the same with the student's own gripper commands kept (--no-relabel-gripper)
#     dag3, ft3_S          dag1 / ft1 with the labeller closing within 1.5 cm instead of 6 mm (--label-close-radius-m)
#     dag4, ft4_S          dag3 / ft3 with each episode ended at the first let-go after a grasp (--end-at-release)
#     ft0_S                the control: the same fine-tune of the student on the demos alone
#     ft0o_S, ft4o_S       ft0 / ft4 with the student's optimiser state restored too (--init-optimizer)
#     agg1_S, agg4_S       the nineteenth round's recipe from scratch on demos + dag1 / dag4 (3000 steps, BC seed S)
#     eval_RUN_STEP        export that checkpoint (STEP A-B: the mean of the checkpoints A..B, tail averaging); stage breakdown on the 20 evaluation scenes in `real` and the twin
#     unseen_RUN_STEP      the same export on 60 unseen scenes in `real` (scene base 5000, as the twenty-ninth round)
#     unseenbase           the launch BC itself on those 60 scenes (the twenty-ninth round's 43 of 60 through the agent)
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=${D:-runs/exp/pick_insert}; OUTD=docs/results/probes/insert_dagger
L=docs/results/probes/insert_slot/profiles/twin_latency1.yaml
STUDENT=$D/bc_slotlat128_s0   # insert_round19.sh bclat_0
BCARGS="--task pick_insert --batch-size 32 --checkpoint-every 250 --input-size 128 --augment-shift-pad 8"
mkdir -p $OUTD
export_of() {  # RUN STEP -> the export of that checkpoint (made once)
  local E=$D/$1/bc_step$2.rec
  [ -f $E ] || .venv/bin/python docs/results/table2/export_ckpt.py $D/$1 $2 $E >&2
  echo $E; }
for stage in "$@"; do case $stage in
  dag1)
    $P pretrain dagger --out $D/dagger1_states --policy $STUDENT/bc_policy.rec --task pick_insert --profile $L --episodes 100 --seed 100
    $P pretrain render $D/dagger1_states --out $D/dagger1_128 --task pick_insert --profile $L --image-size 128 --workers 1 --seed 100 ;;
  dag2)    # dag1 with the student's own gripper commands stored (only the arm motion relabelled), same scenes
    $P pretrain dagger --out $D/dagger2_states --policy $STUDENT/bc_policy.rec --task pick_insert --profile $L --episodes 100 --seed 100 --no-relabel-gripper
    $P pretrain render $D/dagger2_states --out $D/dagger2_128 --task pick_insert --profile $L --image-size 128 --workers 1 --seed 100 ;;
  dag3)    # dag1 with the labelling expert closing within 1.5 cm of the grasp point (sim_node.tasks.CLOSE_RADIUS)
    $P pretrain dagger --out $D/dagger3_states --policy $STUDENT/bc_policy.rec --task pick_insert --profile $L --episodes 100 --seed 100 --label-close-radius-m 0.015
    $P pretrain render $D/dagger3_states --out $D/dagger3_128 --task pick_insert --profile $L --image-size 128 --workers 1 --seed 100 ;;
  dag4)    # dag3, each episode ended at the first let-go after a grasp (--end-at-release)
    $P pretrain dagger --out $D/dagger4_states --policy $STUDENT/bc_policy.rec --task pick_insert --profile $L --episodes 100 --seed 100 --label-close-radius-m 0.015 --end-at-release
    $P pretrain render $D/dagger4_states --out $D/dagger4_128 --task pick_insert --profile $L --image-size 128 --workers 1 --seed 100 ;;
  ft0_*)   # the control: the same fine-tune on the demos alone
    s=${stage#ft0_}
    $P pretrain bc $D/dslot_lat1_128 --run-dir $D/bc_dag0ft_s$s --init-from $STUDENT --steps 1500 --seed $s $BCARGS ;;
  ft0o_*|ft4o_*)   # ft0 / ft4 with the student's optimiser state too (--init-optimizer): its training continued
    k=${stage%%_*}; k=${k#ft}; k=${k%o}; s=${stage#ft*_}; data=$D/dslot_lat1_128; [ $k = 0 ] || data="$data $D/dagger${k}_128"
    $P pretrain bc $data --run-dir $D/bc_dag${k}fto_s$s --init-from $STUDENT --init-optimizer --steps 1500 --seed $s $BCARGS ;;
  ft2_*|ft3_*|ft4_*)
    k=${stage%%_*}; k=${k#ft}; s=${stage#ft*_}
    $P pretrain bc $D/dslot_lat1_128 $D/dagger${k}_128 --run-dir $D/bc_dag${k}ft_s$s --init-from $STUDENT --steps 1500 --seed $s $BCARGS ;;
  ft1_*)
    s=${stage#ft1_}
    $P pretrain bc $D/dslot_lat1_128 $D/dagger1_128 --run-dir $D/bc_dag1ft_s$s --init-from $STUDENT --steps 1500 --seed $s $BCARGS ;;
  agg1_*|agg4_*)
    k=${stage%%_*}; k=${k#agg}; s=${stage#agg*_}
    $P pretrain bc $D/dslot_lat1_128 $D/dagger${k}_128 --run-dir $D/bc_dag${k}agg_s$s --steps 3000 --seed $s $BCARGS ;;
  eval_*)
    rest=${stage#eval_}; run=${rest%_*}; step=${rest##*_}; E=$(export_of $run $step)
    for prof in real $L; do
      tag=$([ $prof = real ] && echo real || echo lat1twin); F=$OUTD/phases_${run}_${step}_$tag.json
      [ -f $F ] || .venv/bin/python docs/results/probes/insert_phases.py --policy $E --profile $prof --episodes 20 --image-size 128 --out $F
    done ;;
  unseen_*)
    rest=${stage#unseen_}; run=${rest%_*}; step=${rest##*_}; E=$(export_of $run $step); F=$OUTD/unseen60_${run}_$step.json
    [ -f $F ] || $P pretrain eval --policy $E --task pick_insert --profile real --episodes 60 --seed 5000 --image-size 128 --out $F ;;
  unseenbase)
    F=$OUTD/unseen60_bc_slotlat128_s0_3000.json
    [ -f $F ] || $P pretrain eval --policy $STUDENT/bc_policy.rec --task pick_insert --profile real --episodes 60 --seed 5000 --image-size 128 --out $F ;;
  *) echo "unknown stage $stage (dag1, dag2, dag3, dag4, ft0_S, ft0o_S, ft4o_S, ft1_S, ft2_S, ft3_S, ft4_S, agg1_S, agg4_S, eval_RUN_STEP, unseen_RUN_STEP, unseenbase)" >&2; exit 2 ;;
esac; done
echo ROUND30_DONE "$@"
