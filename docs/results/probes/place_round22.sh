#!/bin/bash
# Twenty-second round (issue 9): pick_place's missing seeds on the fourteenth round's inputs, rebuilt from scratch
# (the run directories were lost with the machine on 2026-12-18). Every stage resumes where its tool does.
#   docs/results/probes/place_round22.sh [stage ...]   stages:
#     inputs     D_sim (100 scripted-expert episodes, seed 0, 64²) and the 20 stand-in human demos (seed 7) in
#                runs/exp/pick_place: the first four commands of scripts/prep_task_inputs.sh
#     bc         the launch BC, seed 1, 1500 steps (runs/bcvar/s1; the fourteenth round's chosen candidate)
#     evalbc     that BC alone on the 20 evaluation scenes in `real` (95 % then)
#     dreal      its D_real: rollouts on the rollout scenes to 20 successes (20 in 25 then:
#                launch_selection/rollouts_bc_seed1.json holds the kept episodes and every length)
#     headbc     IBRL's human-BC head on the same frozen encoder, 3000 steps, and its evaluation (25 % then)
#     sl_S       SimLauncher, margin 0.02, gripper ε 0.1, 15 000 steps, seed S (probe run sl_launch_s1_margin002_seedS)
#     ibrl_S     IBRL with the same settings on the human-BC head and the 20 human demos (ibrl_enc_s1_margin002_seedS)
#     rlpd_S     RLPD on the same encoder and the 20 human demos (rlpd_enc_s1_seedS)
#     abl_M_S    an ablation of the SimLauncher run with the same settings and inputs, seed S: M is no_sim_demo
#                (D_real and online replay only), no_real_demo (D_sim and online) or no_action_proposal (run abl_M_seedS;
#                seed 0: twenty-third round, seeds 1-2: twenty-fourth)
#     plot       redraw launch_selection/evals.png and ablations.png from the committed CSVs
# The sl/ibrl/rlpd stages run in the background, one core each; wait for their logs' DONE line.
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=runs/exp/pick_place; S=runs/exp/pick_place_sel; BC=runs/bcvar/s1
I=docs/results/probes/launch_selection
mkdir -p $S   # the dreal stage writes its summary there before its tool makes the folder
run() {   # NAME [--agent ...]: a 15 000-step probe run of docs/results/probes/warm_probe_run.sh in runs/probe14
  # (NICE=10 lets runs started later yield the cores to those already running)
  OUT=runs/probe14 STEPS=15000 nohup nice -n ${NICE:-0} docs/results/probes/warm_probe_run.sh "$@" --eval-every 1000 > /dev/null 2>&1 &
}
M="--agent gripper_epsilon=0.1 --agent proposal_margin=0.02"   # the fourteenth round's settings
for stage in "$@"; do case $stage in
  inputs) ONLY=demos scripts/prep_task_inputs.sh pick_place expert ;;
  bc)     $P pretrain bc $D/dsim --task pick_place --run-dir $BC --steps 1500 --batch-size 32 --seed 1 --checkpoint-every 250 ;;
  evalbc) $P pretrain eval --policy $BC --task pick_place --profile real --episodes 20 --image-size 64 ;;
  dreal)  $P experiment rollouts --task pick_place --image-size 64 --successes 20 --bc $BC/bc_policy.rec --out $S/sel_s1 \
            --max-attempts 40 > $S/sel_s1.json ;;
  headbc) $P experiment head-bc $D/human0 --task pick_place --encoder $BC/bc_policy.rec --out $S/bc_human_s1.rec --steps 3000
          $P pretrain eval --policy $S/bc_human_s1.rec --task pick_place --profile real --episodes 20 --image-size 64 ;;
  sl_*)   SEED=${stage#sl_} BC=$BC/bc_policy.rec REAL="$S/sel_s1/*" run sl_launch_s1_margin002_seed${stage#sl_} $M ;;
  ibrl_*) SEED=${stage#ibrl_} METHOD=ibrl BC=$S/bc_human_s1.rec REAL="$D/human0/*" run ibrl_enc_s1_margin002_seed${stage#ibrl_} $M ;;
  rlpd_*) SEED=${stage#rlpd_} METHOD=rlpd BC=$BC/bc_policy.rec REAL="$D/human0/*" run rlpd_enc_s1_seed${stage#rlpd_} \
            --agent gripper_epsilon=0.1 ;;
  abl_*)  m=${stage#abl_}; s=${m##*_}; m=${m%_*}   # abl_no_sim_demo_0 → method no_sim_demo, seed 0
          SEED=$s METHOD=$m BC=$BC/bc_policy.rec REAL="$S/sel_s1/*" run abl_${m}_seed$s $M ;;
  plot)   seeds() { local f=""; for s in 0 1 2; do [ -f $I/$1_seed$s.evals.csv ] && f="$f${f:+,}$I/$1_seed$s.evals.csv"; done; echo "$f"; }
    .venv/bin/python docs/results/probes/plot_probe_evals.py \
      "SimLauncher, seed-1 BC, margin 0.02=$(seeds sl_launch_s1_margin002)" "SimLauncher, seed-1 BC, no margin=$(seeds sl_launch_s1)" \
      "IBRL, margin 0.02=$(seeds ibrl_enc_s1_margin002)" "IBRL, no margin=$(seeds ibrl_enc_s1)" \
      "SimLauncher, shipped BC, margin 0.02=$(seeds sl_shipped_margin002)" \
      "RLPD, same encoder=$(seeds rlpd_enc_s1)" \
      --bc 95 --bc-label "launch sim-BC alone (19/20)" --bc 25 --bc-label "IBRL's human-BC head alone (5/20)" \
      --title "pick_place, fourteenth and twenty-second rounds: evaluation success (20 trials)" --out $I/evals.png
    .venv/bin/python docs/results/probes/plot_probe_evals.py \
      "SimLauncher, margin 0.02=$(seeds sl_launch_s1_margin002)" "w/o sim demos=$(seeds abl_no_sim_demo)" \
      "w/o real demos=$(seeds abl_no_real_demo)" "w/o action proposal=$(seeds abl_no_action_proposal)" \
      "RLPD, same encoder=$(seeds rlpd_enc_s1)" --bc 95 --bc-label "launch sim-BC alone (19/20)" \
      --title "pick_place ablations, twenty-third and twenty-fourth rounds: evaluation success (20 trials)" --out $I/ablations.png ;;
  *) echo "unknown stage $stage (inputs, bc, evalbc, dreal, headbc, sl_S, ibrl_S, rlpd_S, abl_M_S, plot)" >&2; exit 2 ;;
esac; done
echo ROUND22_DONE "$@"
