#!/bin/bash
# Twenty-seventh round (issue 9): dex_grasp's whole launch recipe on the rebuilt inputs. The twenty-third round
# rebuilt only the sixteenth round's chosen candidate (BC seed 0 at 3000 steps) and launched from it without running
# the selection again; its recipe then got 76.7 ± 4.7 % at 15 000 (twenty-sixth round) against 98.3 ± 2.4 % on the
# lost inputs. Here the selection runs as the recipe says: all eight candidates (BC seeds 0..3 at 1500 and 3000
# steps) rebuilt on the rebuilt D_sim, 10 selection rollouts each in `real`, the most successful one's D_real, then
# the seventeenth round's residual recipe from it. Every stage resumes where its tool does.
#   docs/results/probes/dex_round27.sh [stage ...]   stages:
#     bcs       BC seeds 1..3 (dex_inputs.sh bc_1 bc_2 bc_3; seed 0 is the twenty-third round's rebuild), two at once
#     select    export the 1500-step candidates, the selection rollouts and the chosen one's D_real, in $S
#     evalbc    every candidate alone on the 20 evaluation scenes in `real` (analysis only: the selection does not
#               see these scenes), JSONs in $N
#     sl_S      the residual recipe from the chosen candidate, seed S (runs/probe27/sl_dex_res005_sel27[_sS]),
#               in the background; wait for its log's DONE line
#     alr_LR_S  the same with the residual actor's learning rate LR instead of 3e-5 (runs/probe27/
#               sl_dex_res005_alrLR_sS): the 3e-5 default keeps a free BC-initialised actor from drifting off the
#               BC (docs/rl.md "Cold start"); the residual is bounded to ±0.05 around the BC action anyway
#     frozen_S  SimLauncher with the frozen distilled actor instead of the residual (the sixteenth round's
#               sl_dex_nomargin: 90.5 ± 2.5 % averaged on the lost inputs, seventeenth round), seed S
#               (runs/probe27/sl_dex_frozen_rebuilt_sS), in the background
#     ibrl_S    IBRL (margin 0.02, the table's IBRL recipe) on the same rebuilt encoder and human-BC head as the
#               twenty-third round's seed 2 (runs/probe27/ibrl_dex_margin002_rebuilt_sS), in the background: with
#               seeds 0-1 here, all three IBRL seeds run on the inputs SimLauncher's rebuilt seeds ran on
#     gamma_G_S (twenty-eighth round) the residual recipe with discount G instead of 0.97 (runs/probe27/
#               sl_dex_res005_gG_sS), in the background: most of its agents' failures are a lift that starts before
#               the grip holds, and with a sparse reward a step saved is worth 1/γ − 1 of the value (3 % at 0.97,
#               1 % at 0.99), so a longer horizon should weigh a risky early lift against the grasp it can lose
#     ibrlgamma_G_S  (twenty-eighth round) IBRL as in ibrl_S with discount G (runs/probe27/
#               ibrl_dex_margin002_rebuilt_gG_sS): a discount that helps SimLauncher is given to the baseline too
#     frozengamma_G_S  (twenty-ninth round) the frozen distilled actor as in frozen_S with discount G (runs/probe27/
#               sl_dex_frozen_rebuilt_gG_sS): the frozen actor was the better SimLauncher variant at γ 0.97 on these
#               inputs' fixed scenes, the residual on the unseen ones; both get the discount
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=runs/exp/dex_grasp; C=$D/cands; S=runs/exp/dex_grasp_sel27
N=runs/logs/dex_round27; mkdir -p $C $S $N
cands=(); for s in 0 1 2 3; do cands+=($C/s${s}_1500.rec $D/bc_sim_s$s/bc_policy.rec); done
chosen() {   # the chosen candidate's index, from the selection log
  sed -n 's/^chosen: candidate \([0-9]*\).*/\1/p' $S/selection.log
}
run() {   # NAME SEED BC REAL [--agent ...]: a 15 000-step probe run (warm_probe_run.sh; METHOD from the caller), in the background
  local name=$1 seed=$2 bc=$3 real=$4; shift 4
  OUT=runs/probe27 TASK=dex_grasp SIM=$D/dsim SEED=$seed STEPS=15000 BC=$bc REAL="$real" \
    nohup docs/results/probes/warm_probe_run.sh $name "$@" --eval-every 1000 > /dev/null 2>&1 &
}
launch() {   # NAME SEED [--agent ...]: SimLauncher from the chosen candidate and its D_real
  local name=$1 seed=$2 i; shift 2; i=$(chosen)
  run $name $seed ${cands[$i]} "$S/sel_$i/*" "$@"
}
ibrl() {   # NAME SEED [--agent ...]: IBRL (margin 0.02) on the rebuilt encoder's human-BC head and the 20 human demos
  local name=$1 seed=$2; shift 2
  METHOD=ibrl run $name $seed runs/exp/dex_grasp_sel/bc_human.rec "$D/human0/*" --agent proposal_margin=0.02 "$@"
}
value_seed() {   # V_S (a stage's suffix, e.g. 0.99_2) -> v=V s=S
  v=${1%_*}; s=${1#*_}
}
RESIDUAL="--agent actor_update_after=1000 --agent actor_residual_scale=0.05"   # the seventeenth round's recipe
for stage in "$@"; do case $stage in
  bcs) docs/results/probes/dex_inputs.sh bc_1 bc_3 & docs/results/probes/dex_inputs.sh bc_2; wait ;;
  select)
    for s in 0 1 2 3; do
      [ -s $C/s${s}_1500.rec ] || .venv/bin/python docs/results/table2/export_ckpt.py $D/bc_sim_s$s 1500 $C/s${s}_1500.rec
    done
    TASK=dex_grasp IMAGE_SIZE=64 MAX_ATTEMPTS=64 docs/results/probes/launch_selection.sh $S "${cands[@]}" | tee $S/selection.log ;;
  evalbc)
    for i in "${!cands[@]}"; do
      [ -s $N/bc_cand${i}_eval.json ] || $P pretrain eval --policy ${cands[$i]} --task dex_grasp --profile real \
        --episodes 20 --image-size 64 --out $N/bc_cand${i}_eval.json
    done ;;
  sl_*)  s=${stage#sl_}; launch sl_dex_res005_sel27$([ "$s" = 0 ] || echo _s$s) $s $RESIDUAL ;;
  alr_*) value_seed ${stage#alr_}; launch sl_dex_res005_alr${v}_s$s $s $RESIDUAL --agent actor_lr=$v ;;
  frozen_*) s=${stage#frozen_}; launch sl_dex_frozen_rebuilt_s$s $s ;;
  frozengamma_*) value_seed ${stage#frozengamma_}; launch sl_dex_frozen_rebuilt_g${v}_s$s $s --agent gamma=$v ;;
  gamma_*) value_seed ${stage#gamma_}; launch sl_dex_res005_g${v}_s$s $s $RESIDUAL --agent gamma=$v ;;
  ibrl_*) s=${stage#ibrl_}; ibrl ibrl_dex_margin002_rebuilt_s$s $s ;;
  ibrlgamma_*) value_seed ${stage#ibrlgamma_}; ibrl ibrl_dex_margin002_rebuilt_g${v}_s$s $s --agent gamma=$v ;;
  *) echo "unknown stage $stage (bcs, select, evalbc, sl_S, alr_LR_S, frozen_S, ibrl_S, gamma_G_S, ibrlgamma_G_S, frozengamma_G_S)" >&2; exit 2 ;;
esac; done
echo ROUND27_DONE "$@"
