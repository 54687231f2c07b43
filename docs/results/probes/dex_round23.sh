#!/bin/bash
# Twenty-third round (issue 9): dex_grasp's missing baseline seeds (IBRL seed 2, RLPD seeds 1-2) on the sixteenth
# round's inputs, rebuilt from scratch (the run directories were lost with the machine again). IBRL and RLPD need
# neither the selection nor D_real: only the chosen launch BC's encoder (candidate 1: BC seed 0 at 3000 steps),
# IBRL's human-BC head on it, and the 20 stand-in human demos. Every stage resumes where its tool does.
#   docs/results/probes/dex_round23.sh [stage ...]   stages:
#     inputs     the SAC state policy, D_sim, the human demos and BC seed 0 (dex_inputs.sh state demos bc_0)
#     evalbc     that BC alone on the 20 evaluation scenes in `real` (16 / 20 then: dex_selection/bc_cand1_eval.json)
#     selcheck   that BC's 10 selection rollouts in `real` (8 / 10, mean length 34.3 then: dex_selection/sel_1.json),
#                by launch_selection.sh with this BC as its only candidate (so its files are $N/sel_0*)
#     headbc     IBRL's human-BC head on its encoder, 3000 steps, and its evaluation (14 / 20 then: bc_human_eval.json)
#     ibrl_S     IBRL, margin 0.02, 15 000 steps, seed S (probe run ibrl_dex_margin002_sS; the sixteenth round's)
#     rlpd_S     RLPD on the same encoder and the 20 human demos, seed S (rlpd_dex_sS)
#     plot       redraw dex_selection/evals.png from the committed CSVs
# The ibrl/rlpd stages run in the background, one core each; wait for their logs' DONE line.
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=runs/exp/dex_grasp; S=runs/exp/dex_grasp_sel; BC=$D/bc_sim_s0/bc_policy.rec
I=docs/results/probes/dex_selection; N=runs/logs/dex_round23   # the evaluations' JSON files, to compare with $I's
mkdir -p $S $N
run() {   # NAME SEED [--agent ...]: a 15 000-step probe run of docs/results/probes/warm_probe_run.sh in runs/probe16
  local name=$1 seed=$2; shift 2
  OUT=runs/probe16 TASK=dex_grasp SIM=$D/dsim SEED=$seed STEPS=15000 \
    nohup docs/results/probes/warm_probe_run.sh $name "$@" --eval-every 1000 > /dev/null 2>&1 &
}
for stage in "$@"; do case $stage in
  inputs) docs/results/probes/dex_inputs.sh state demos bc_0 ;;
  evalbc) $P pretrain eval --policy $BC --task dex_grasp --profile real --episodes 20 --image-size 64 --out $N/bc_cand1_eval.json ;;
  selcheck) SELECT_ONLY=1 TASK=dex_grasp IMAGE_SIZE=64 docs/results/probes/launch_selection.sh $N $BC ;;
  headbc) $P experiment head-bc $D/human0 --task dex_grasp --encoder $BC --out $S/bc_human.rec --steps 3000
          $P pretrain eval --policy $S/bc_human.rec --task dex_grasp --profile real --episodes 20 --image-size 64 \
            --out $N/bc_human_eval.json ;;
  ibrl_*) s=${stage#ibrl_}; METHOD=ibrl BC=$S/bc_human.rec REAL="$D/human0/*" run ibrl_dex_margin002_s$s $s \
            --agent proposal_margin=0.02 ;;
  rlpd_*) s=${stage#rlpd_}; METHOD=rlpd BC=$BC REAL="$D/human0/*" run rlpd_dex_s$s $s ;;
  plot)   seeds() { local f=""; for x in "" _s1 _s2; do [ -f $I/$1$x.evals.csv ] && f="$f${f:+,}$I/$1$x.evals.csv"; done; echo "$f"; }
    .venv/bin/python docs/results/probes/plot_probe_evals.py \
      "SimLauncher, margin 0.02=$(seeds sl_dex_margin002)" "SimLauncher, no margin=$(seeds sl_dex_nomargin)" \
      "IBRL, margin 0.02=$(seeds ibrl_dex_margin002)" "RLPD, same encoder=$(seeds rlpd_dex)" \
      --bc 80 --bc-label "launch sim-BC alone (16/20)" --bc 70 --bc-label "IBRL's human-BC head alone (14/20)" \
      --title "dex_grasp, sixteenth and twenty-third rounds: evaluation success (20 trials)" --out $I/evals.png ;;
  *) echo "unknown stage $stage (inputs, evalbc, selcheck, headbc, ibrl_S, rlpd_S, plot)" >&2; exit 2 ;;
esac; done
echo ROUND23_DONE "$@"
