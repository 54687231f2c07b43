#!/bin/bash
# usage: run.sh NAME [--agent k=v ...]   (docs/results/probes/warm_probe_run.sh, output under runs/probe3)
cd /work/main
export MUJOCO_GL=egl OMP_NUM_THREADS=1
D=runs/exp/pick_place
name=$1; shift
.venv/bin/python -m simlauncher.cli train --task pick_place --method ${METHOD:-simlauncher} --profile real --seed ${SEED:-0} \
  --steps ${STEPS:-3000} --image-size 64 --warmup-steps 500 --checkpoint-every 500 \
  --sim-demos "$D/dsim/*" --real-demos "${REAL:-$D/dreal/*}" --bc ${BC:-$D/bc_sim/bc_policy.rec} \
  --out runs/probe3/$name "$@" > runs/probe3/$name.log 2>&1
echo DONE >> runs/probe3/$name.log
