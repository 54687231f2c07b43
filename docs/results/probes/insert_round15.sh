#!/bin/bash
# Fifteenth round (issue 9), after insert_inputs.sh (dsim human bc6_0 bc_1): export the eight launch candidates,
# run the launch selection in `real`, collect the chosen candidate's D_real, fit IBRL's human-demo BC head on the
# chosen encoder, and start the two 15 000-step RL runs (SimLauncher and IBRL, proposal margin 0.02), one core each (launch_round.sh).
#   docs/results/probes/insert_round15.sh            (every step resumes: finished outputs are kept)
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
D=runs/exp/pick_insert; C=$D/cands; S=runs/exp/pick_insert_sel; mkdir -p $C $S
export_at() {  # run dir, step, name: an intermediate BC checkpoint as a BC export
  [ -s $C/$3.rec ] || .venv/bin/python docs/results/table2/export_ckpt.py $1 $2 $C/$3.rec; }
export_at $D/bc_funnel128_s0_r3000 2000 s0_r2000
export_at $D/bc_funnel128_s0_r3000 2500 s0_r2500
for step in 1500 2000 2500; do export_at $D/bc_funnel128_s1 $step s1_$step; done
cands=($D/bc_funnel128_s0_r3000/bc_policy.rec $D/bc_funnel128_s0_1500/bc_policy.rec $C/s0_r2000.rec $C/s0_r2500.rec
       $C/s1_1500.rec $C/s1_2000.rec $C/s1_2500.rec $D/bc_funnel128_s1/bc_policy.rec)
TASK=pick_insert IMAGE_SIZE=128 SIM=$D/dfunnel128 HUMAN=$D/human0_funnel128 OUT=runs/probe15 TAG=insert \
  AGENT="--agent gripper_epsilon=0.1" docs/results/probes/launch_round.sh $S "${cands[@]}"
echo ROUND15_DONE
