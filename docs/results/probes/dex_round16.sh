#!/bin/bash
# Sixteenth round (issue 9): the fourteenth round's launch selection on dex_grasp. After
#   docs/results/probes/dex_inputs.sh state demos bc_0 bc_1 bc_2 bc_3
# export the eight launch candidates (BC seeds 0..3 at 1500 and 3000 steps), run the selection in `real`, collect the
# chosen candidate's D_real, fit IBRL's human-demo BC head on the chosen encoder, and start the two 15 000-step RL
# runs (SimLauncher and IBRL, proposal margin 0.02), one core each (launch_round.sh).
#   docs/results/probes/dex_round16.sh            (every step resumes: finished outputs are kept)
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
# This round ran on an AVX-512 host: its numbers repeat with the oneDNN convolutions that host used (the encoder
# pins AVX2 otherwise; docs/results.md, thirty-second round). dex_inputs.sh needs the same setting for its BCs.
export DNNL_MAX_CPU_ISA=${DNNL_MAX_CPU_ISA:-AVX512_CORE}
export MUJOCO_GL=egl OMP_NUM_THREADS=1
D=runs/exp/dex_grasp; C=$D/cands; S=runs/exp/dex_grasp_sel; mkdir -p $C $S
cands=()
for s in 0 1 2 3; do
  [ -s $C/s${s}_1500.rec ] || .venv/bin/python docs/results/table2/export_ckpt.py $D/bc_sim_s$s 1500 $C/s${s}_1500.rec
  cands+=($C/s${s}_1500.rec $D/bc_sim_s$s/bc_policy.rec)
done
TASK=dex_grasp IMAGE_SIZE=64 SIM=$D/dsim HUMAN=$D/human0 OUT=runs/probe16 TAG=dex \
  docs/results/probes/launch_round.sh $S "${cands[@]}"
echo ROUND16_DONE
