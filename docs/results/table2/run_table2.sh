#!/bin/bash
# Table II analog (docs/results.md): BC success vs demo source and count, each BC trained adequately.
# Run from the repository root:  bash docs/results/table2/run_table2.sh   (T=runs/t2 by default; resumable:
# a step whose log ends with its result JSON is skipped, collect/render skip finished bags, bc resumes from its
# checkpoints, an eval with its JSON present is skipped).
# Inputs reused from scripts/prep_task_inputs.sh (100 expert demos runs/exp/pick_place/dsim, 20 stand-in human
# demos human0); regenerated with it (ONLY=demos) when missing. Every step prints START/END lines with UTC time
# and wall seconds.
# STEPS1000 (default 4500) = BC steps of the 1000-demo row; EXTEND1000 (default 0 = off) = a second, longer
# budget for the same run (resumed from its last checkpoint), evaluated separately. EXTRA_SEEDS (default 1;
# "" = none) = BC seeds for a repeat of the rows up to 100 demos.
set -e
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli pretrain"
D=runs/exp/pick_place; T=${T:-runs/t2}; E=$T/eval
STEPS1000=${STEPS1000:-4500}; EXTEND1000=${EXTEND1000:-0}; EXTRA_SEEDS=${EXTRA_SEEDS-1}
mkdir -p $T $E
step() {  # step NAME cmd...  (logs to $T/NAME.log)
  local name=$1; shift; local t0=$(date +%s)
  if [ -f $T/$name.log ] && [ "$(tail -n 1 $T/$name.log)" = "}" ]; then echo "SKIP  $name (done: $T/$name.log)"; return; fi
  echo "START $name $(date -u +%H:%M:%S)  $*"
  "$@" > $T/$name.log 2>&1
  echo "END   $name $(date -u +%H:%M:%S) wall_s=$(( $(date +%s) - t0 ))"
}
evals() {  # evals RUN TAG
  for prof in twin real; do
    [ -f $E/$2_$prof.json ] || step eval_$2_$prof $P eval --policy $1 --task pick_place --profile $prof \
        --episodes 20 --image-size 64 --out $E/$2_$prof.json
  done
}
BC="--task pick_place --batch-size 32 --seed 0 --checkpoint-every 250"

# inputs: D_sim (100 expert demos) and the 20 stand-in human demos, from the same script as the RL suites'
[ -d $D/dsim ] && [ -d $D/human0 ] || step prep_demos env ONLY=demos scripts/prep_task_inputs.sh pick_place expert

# rows up to 100 demos: the shipped recipe (1500 steps, batch 32, seed 0)
for N in 100 10 20 50; do
  step bc_sim$N $P bc $D/dsim --run-dir $T/bc_sim$N --max-demos $N --steps 1500 $BC
  evals $T/bc_sim$N sim$N
done
step bc_human20 $P bc $D/human0 --run-dir $T/bc_human20 --steps 1500 $BC
evals $T/bc_human20 human20

# 1000 sim demos (new expert episodes, seeds 100*1000003+k; rendered with the default camera-jitter seed 0)
step collect_sim1000 $P collect --out $T/states1000 --task pick_place --source expert --episodes 1000 --workers 1 --seed 100
step render_sim1000 $P render $T/states1000 --out $T/dsim1000 --image-size 64 --workers 1
step bc_sim1000_s$STEPS1000 $P bc $T/dsim1000 --run-dir $T/bc_sim1000 --steps $STEPS1000 $BC
evals $T/bc_sim1000 sim1000_s$STEPS1000
# the same run at step 1500 (the steps of the smaller rows), from its checkpoint
[ -f $T/sim1000_s1500/bc_policy.rec ] || step export_sim1000_s1500 .venv/bin/python docs/results/table2/export_ckpt.py \
    $T/bc_sim1000 1500 $T/sim1000_s1500/bc_policy.rec
evals $T/sim1000_s1500/bc_policy.rec sim1000_s1500
if [ "$EXTEND1000" -gt 0 ]; then
  step bc_sim1000_s$EXTEND1000 $P bc $T/dsim1000 --run-dir $T/bc_sim1000 --steps $EXTEND1000 $BC
  evals $T/bc_sim1000 sim1000_s$EXTEND1000
fi

# repeat the rows up to 100 demos with other BC seeds (20-episode evaluations are noisy: ±10 points)
for S in $EXTRA_SEEDS; do
  for N in 10 20 50 100; do
    step bc_sim${N}_seed$S $P bc $D/dsim --run-dir $T/bc_sim${N}_seed$S --max-demos $N --steps 1500 ${BC/--seed 0/--seed $S}
    evals $T/bc_sim${N}_seed$S sim${N}_seed$S
  done
  step bc_human20_seed$S $P bc $D/human0 --run-dir $T/bc_human20_seed$S --steps 1500 ${BC/--seed 0/--seed $S}
  evals $T/bc_human20_seed$S human20_seed$S
done

# reference: the IBRL human-BC of runs/prep.sh (BCHead on the frozen sim encoder of the shipped export)
[ -f $D/bc_human.rec ] || step headbc_human20 .venv/bin/python -m simlauncher.cli experiment head-bc $D/human0 \
    --encoder artifacts/pick_place/bc_policy.rec --out $D/bc_human.rec --steps 3000
evals $D/bc_human.rec headbc_human20
echo TABLE2_DONE
