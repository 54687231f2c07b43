#!/bin/bash
# Eighteenth round (issue 9, 2026-12-21): the seventeenth round's residual actor on pick_insert, where the
# sim-BC's continuous motion in `real` is the limit (fifteenth round). Inputs: the fifteenth round's (insert_round15.sh):
# the chosen launch BC (candidate 1, 15 % alone) and its D_real. Margin 0, against the fifteenth round's
# frozen-actor control sl_insert_nomargin. Two or three runs at a time on the two cores; every run resumes from its latest
# checkpoint, so rerunning a phase continues it.
#   docs/results/probes/insert_round18.sh [PHASE]
#     scales (default): bands 0.05 and 0.1, seed 0
#     wide:             band 0.2 seed 0, band 0.1 seed 1, and the frozen-actor control on seed 1 (three runs)
#     band02:           band 0.2 on seeds 1 and 2
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
D=runs/exp/pick_insert; S=runs/exp/pick_insert_sel
export OUT=runs/probe18 TASK=pick_insert IMAGE_SIZE=128 SIM=$D/dfunnel128 STEPS=15000
export BC=$D/bc_funnel128_s0_1500/bc_policy.rec REAL="$S/sel_1/*"
run() { docs/results/probes/warm_probe_run.sh "$@" --eval-every 1000; }
RES="--agent gripper_epsilon=0.1 --agent actor_update_after=1000 --agent actor_residual_scale"
case ${1:-scales} in
  scales) SEED=0 run sl_insert_res005 $RES=0.05 & SEED=0 run sl_insert_res010 $RES=0.1 & ;;
  wide) SEED=0 run sl_insert_res020 $RES=0.2 & SEED=1 run sl_insert_res010_s1 $RES=0.1 &
    SEED=1 run sl_insert_nomargin_s1 --agent gripper_epsilon=0.1 & ;;
  band02) SEED=1 run sl_insert_res020_s1 $RES=0.2 & SEED=2 run sl_insert_res020_s2 $RES=0.2 & ;;
  *) echo "unknown phase $1 (scales, wide or band02)" >&2; exit 2 ;;
esac
wait
