#!/bin/bash
# Eighteenth round (issue 9, started 2026-12-21): the seventeenth round's residual actor on pick_insert, where the
# sim-BC's continuous motion in `real` is the limit (fifteenth round). Inputs: the fifteenth round's (insert_round15.sh):
# the chosen launch BC (candidate 1, 15 % alone) and its D_real. Residual bands 0.05 and 0.1, seed 0, margin 0,
# against the fifteenth round's frozen-actor control sl_insert_nomargin. Two runs at once, one core each; both resume.
#   docs/results/probes/insert_round18.sh
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
D=runs/exp/pick_insert; S=runs/exp/pick_insert_sel
export OUT=runs/probe18 TASK=pick_insert IMAGE_SIZE=128 SIM=$D/dfunnel128 SEED=0 STEPS=15000
export BC=$D/bc_funnel128_s0_1500/bc_policy.rec REAL="$S/sel_1/*"
RES="--agent gripper_epsilon=0.1 --agent actor_update_after=1000 --agent actor_residual_scale"
docs/results/probes/warm_probe_run.sh sl_insert_res005 $RES=0.05 --eval-every 1000 &
docs/results/probes/warm_probe_run.sh sl_insert_res010 $RES=0.1 --eval-every 1000 &
wait
