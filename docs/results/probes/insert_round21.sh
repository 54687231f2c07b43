#!/bin/bash
# Twenty-first round (issue 9): pick_insert's launch BC fails mostly on the edges of the object's start square
# (start_grid.py); the same demos drawn from a square 1.25 times as wide, so those edges lie inside the BC's data.
# The twentieth round's recipe otherwise: 100 funnel_slot demos (seed 1) in the latency-1 twin, the 128² BC.
# Every stage resumes.
#   docs/results/probes/insert_round21.sh [stage ...]   stages:
#     dwide          the 100 demos from the wider square (same seeds as dslot_lat1_128: the same draws, 1.25 × as far
#                    from the centre), rendered at 128²
#     bcwide_S       the BC (seed S) on them, 3000 steps, the bclat_S recipe of insert_round19.sh
#     evalwide_S     that BC alone on the 20 evaluation scenes in `real` (pretrain eval)
#     grid_KIND_S    start_grid.py over the task's square in `real` for a BC export: KIND wide (this round's) or
#                    lat (the twentieth round's launch candidates, bc_slotlat128_S)
#     plot           redraw insert_rl20/evals.png from the committed CSVs of the twentieth and twenty-first rounds
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=${D:-runs/exp/pick_insert}; OUTD=docs/results/probes/insert_wide
L=docs/results/probes/insert_slot/profiles/twin_latency1.yaml; SCALE=1.25
mkdir -p $OUTD
for stage in "$@"; do case $stage in
  dwide)
    $P pretrain collect --out $D/states_slot_lat1_wide --task pick_insert --profile $L --source expert --expert-approach funnel_slot \
      --episodes 100 --workers 1 --seed 1 --object-start-scale $SCALE
    $P pretrain render $D/states_slot_lat1_wide --out $D/dslot_lat1_wide128 --task pick_insert --profile $L --image-size 128 --workers 1 --seed 1 ;;
  bcwide_*) s=${stage#bcwide_}
    $P pretrain bc $D/dslot_lat1_wide128 --task pick_insert --run-dir $D/bc_slotlatwide128_s$s --steps 3000 --batch-size 32 --seed $s \
      --checkpoint-every 250 --input-size 128 --augment-shift-pad 8 ;;
  evalwide_*) s=${stage#evalwide_}
    $P pretrain eval --policy $D/bc_slotlatwide128_s$s/bc_policy.rec --task pick_insert --profile real --episodes 20 --image-size 128 \
      --out $OUTD/bcwide_s$s.eval_real.json ;;
  grid_wide_*|grid_lat_*) IFS=_ read -r _ kind s <<< "$stage"
    case $kind in wide) R=$D/bc_slotlatwide128_s$s ;; lat) R=$D/bc_slotlat128_s$s ;; esac
    .venv/bin/python docs/results/probes/start_grid.py $R/bc_policy.rec --task pick_insert --profile real --n 6 \
      --out $OUTD/start_grid_${kind}_s$s.png --json $OUTD/start_grid_${kind}_s$s.json ;;
  plot) I=docs/results/probes/insert_rl20; seeds() { echo "$I/$1.evals.csv,$I/$1_s1.evals.csv,$I/$1_s2.evals.csv"; }
    .venv/bin/python docs/results/probes/plot_probe_evals.py "SimLauncher, margin 0.02=$(seeds sl_slot_margin002)" \
      "SimLauncher, margin + gripper CQL 0.5=$(seeds sl_slot_margin002_gcql05)" \
      "SimLauncher, residual 0.05=$I/sl_slot_res005.evals.csv" \
      "SimLauncher, residual 0.05 + gripper CQL 0.5=$I/sl_slot_res005_gcql05.evals.csv" \
      "IBRL, margin 0.02=$(seeds ibrl_slot_margin002)" "RLPD=$(seeds rlpd_slot)" \
      --bc 90 --bc-label "launch sim-BC alone (18/20)" --bc 10 --bc-label "IBRL's human-BC head alone (2/20)" \
      --title "pick_insert, twentieth and twenty-first rounds: evaluation success (20 trials)" --out $I/evals.png ;;
  *) echo "unknown stage $stage (dwide, bcwide_S, evalwide_S, grid_wide_S, grid_lat_S, plot)" >&2; exit 2 ;;
esac; done
echo ROUND21_DONE "$@"
