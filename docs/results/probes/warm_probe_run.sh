#!/bin/bash
# usage: [TASK=pick_place] [OUT=runs/probe3] [SEED=1] [STEPS=6000] [IMAGE_SIZE=64] [SIM="runs/exp/TASK/dsim ..."] warm_probe_run.sh NAME [--agent k=v ...] [--eval-every N]
# (the warm-start probes p1-p7 wrote to runs/probe2, the evaluation-trial probes p8-p15 to runs/probe3)
# The log NAME.log is appended (a rerun resumes the run and keeps the earlier sessions' lines): the run is finished
# when the log's LAST line is DONE (`tail -n 1`); a DONE from an earlier session stays above the next start line.
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
TASK=${TASK:-pick_place}; D=runs/exp/$TASK
name=$1; shift
O=${OUT:-runs/probe2}
mkdir -p $O
echo "== $(date -u +%FT%TZ) start: $name" >> $O/$name.log
sims=(); for d in ${SIM:-$D/dsim}; do sims+=("$d/*"); done   # SIM: one or more demo directories, space-separated
.venv/bin/python -m simlauncher.cli train --task $TASK --method ${METHOD:-simlauncher} --profile real --seed ${SEED:-0} \
  --steps ${STEPS:-3000} --image-size ${IMAGE_SIZE:-64} --warmup-steps 500 --checkpoint-every 500 \
  --sim-demos "${sims[@]}" --real-demos "${REAL:-$D/dreal/*}" --bc ${BC:-$D/bc_sim/bc_policy.rec} \
  --out $O/$name "$@" >> $O/$name.log 2>&1   # appended: a rerun resumes the run, and its log keeps every session
echo DONE >> $O/$name.log
