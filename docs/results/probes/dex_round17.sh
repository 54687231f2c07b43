#!/bin/bash
# Seventeenth round (issue 9): SimLauncher on dex_grasp with a residual actor bounded around the BC action
# (`actor_residual_scale`, docs/rl.md "Twelfth round"), the actor learning from the first online update, against
# the same agent with the usual frozen distilled actor. Inputs: the sixteenth round's (dex_round16.sh): the chosen
# launch BC (candidate 1, BC seed 0 at 3000 steps) and its D_real. Two runs at a time, one core each; every run
# resumes from its latest checkpoint.
#   docs/results/probes/dex_round17.sh PAIR     PAIR: scales (0.05 and 0.1, seed 0), s1 or s2 (0.05 and control)
#   docs/results/probes/dex_round17.sh ibrl N   IBRL (human-BC head, human demos) with the 0.05 residual, seed N
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
# This round ran on an AVX-512 host: its numbers repeat with the oneDNN convolutions that host used (the encoder
# pins AVX2 otherwise; docs/results.md, thirty-second round). dex_inputs.sh needs the same setting for its BCs.
export DNNL_MAX_CPU_ISA=${DNNL_MAX_CPU_ISA:-AVX512_CORE}
D=runs/exp/dex_grasp; S=runs/exp/dex_grasp_sel
export OUT=runs/probe17 TASK=dex_grasp SIM=$D/dsim STEPS=15000 BC=$D/bc_sim_s0/bc_policy.rec REAL="$S/sel_1/*"
run() { docs/results/probes/warm_probe_run.sh "$@" --eval-every 1000; }
RES="--agent actor_update_after=1000 --agent actor_residual_scale"
case ${1:?pair: scales, s1 or s2} in
  scales) SEED=0 run sl_dex_res005 $RES=0.05 & SEED=0 run sl_dex_res010 $RES=0.1 & ;;
  s1|s2) n=${1#s}; SEED=$n run sl_dex_res005_s$n $RES=0.05 & SEED=$n run sl_dex_nomargin_s$n & ;;
  ibrl) n=${2:?seed}; sfx=$([ "$n" = 0 ] || echo _s$n)
    SEED=$n METHOD=ibrl BC=$S/bc_human.rec REAL="$D/human0/*" run ibrl_dex_res005$sfx $RES=0.05 & ;;
  *) echo "unknown pair $1" >&2; exit 2 ;;
esac
wait
