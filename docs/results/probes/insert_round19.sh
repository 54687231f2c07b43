#!/bin/bash
# Nineteenth round (issue 9): a teacher that is Markov over the slot too ('funnel_slot', sim_node/expert.py).
# The same 128² BC recipe as the sixth / fifteenth rounds on 100 funnel_slot demos; every stage resumes.
#   docs/results/probes/insert_round19.sh [stage ...]     stages: dsim dlat  bc_S bcmix_S bclat_S (S = seed)
#     eval_S_STEP evalmix_S_STEP evallat_S_STEP
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=${D:-runs/exp/pick_insert}; OUTD=docs/results/probes/insert_slot
mkdir -p $OUTD
run_dir() {  # KIND SEED: the BC run directory of a bc / bcmix / bclat stage (the eval stages use the same names)
  case $1 in bc) echo $D/bc_slot128_s$2 ;; bcmix) echo $D/bc_slotmix128_s$2 ;; bclat) echo $D/bc_slotlat128_s$2 ;; esac; }
for stage in "$@"; do case $stage in
  dsim)   # 100 funnel_slot demos in the twin (the funnel demos' seed 0), rendered at 128²
    $P pretrain collect --out $D/states_slot --task pick_insert --source expert --expert-approach funnel_slot --episodes 100 --workers 1 --seed 0
    $P pretrain render $D/states_slot --out $D/dslot128 --task pick_insert --image-size 128 --workers 1 ;;
  dlat)   # 100 more funnel_slot demos (seed 1) in the twin with one step of command latency, rendered in that
          # profile (its visuals are the twin's; the state layout carries the pending command)
    L=docs/results/probes/insert_slot/profiles/twin_latency1.yaml
    $P pretrain collect --out $D/states_slot_lat1 --task pick_insert --profile $L --source expert --expert-approach funnel_slot --episodes 100 --workers 1 --seed 1
    $P pretrain render $D/states_slot_lat1 --out $D/dslot_lat1_128 --task pick_insert --profile $L --image-size 128 --workers 1 --seed 1 ;;
  bc_*|bcmix_*|bclat_*) # the 128² recipe straight to 3000 steps, checkpoints every 250 for the intermediate
          # evaluations; bc: the twin demos, bclat: the latency-1 demos alone (a twin that models the latency),
          # bcmix: both (a latency randomisation over {0, 1})
    IFS=_ read -r kind s <<< "$stage"
    case $kind in bc) data="$D/dslot128" ;; bclat) data="$D/dslot_lat1_128" ;; bcmix) data="$D/dslot128 $D/dslot_lat1_128" ;; esac
    $P pretrain bc $data --task pick_insert --run-dir $(run_dir $kind $s) --steps 3000 --batch-size 32 --seed $s \
      --checkpoint-every 250 --input-size 128 --augment-shift-pad 8 ;;
  eval_*|evalmix_*|evallat_*) # eval_S_STEP: export that checkpoint, then the stage breakdown on the 20 evaluation scenes, twin and real
    IFS=_ read -r kind s step <<< "$stage"; R=$(run_dir bc${kind#eval} $s); E=$R/bc_step$step.rec
    [ -f $E ] || .venv/bin/python docs/results/table2/export_ckpt.py $R $step $E
    for prof in twin real; do
      F=$OUTD/phases_${kind#eval}s${s}_${step}_$prof.json
      [ -f $F ] || .venv/bin/python docs/results/probes/insert_phases.py --policy $E --profile $prof --episodes 20 --image-size 128 --out $F
    done ;;
  *) echo "unknown stage $stage (dsim, dlat, bc_S, bcmix_S, bclat_S, eval_S_STEP, evalmix_S_STEP, evallat_S_STEP)" >&2; exit 2 ;;
esac; done
echo ROUND19_DONE "$@"
