#!/bin/bash
# Twentieth round (issue 9): RL on pick_insert from the first sim-BC that transfers, the nineteenth round's
# latency-1 BC (insert_round19.sh dlat bclat_0 bclat_1: 90 % / 30 % alone in `real`). Every stage resumes.
#   docs/results/probes/insert_round20.sh launch   the launch selection over the two latency-1 BC seeds (their 10
#                                                  selection rollouts each are the nineteenth round's), the chosen
#                                                  one's D_real to 20 successes, IBRL's human-BC head on its encoder
#   docs/results/probes/insert_round20.sh rl [N]   seed N (default 0), four runs at once on the two cores:
#     sl_slot_margin002   SimLauncher, proposal margin 0.02 (the pick_place recipe, fourteenth round)
#     sl_slot_res005      SimLauncher, residual actor s = 0.05, margin 0 (the dex_grasp recipe, seventeenth round)
#     ibrl_slot_margin002 IBRL: human-BC head on the same encoder, the 20 human demos, margin 0.02
#     rlpd_slot           RLPD: the same encoder, the 20 human demos, no BC
#   docs/results/probes/insert_round20.sh gcql [N]  sl_slot_margin002_gcql05: sl_slot_margin002 with the
#                                                  discrete CQL penalty on the gripper critic (gripper_cql_weight 0.5)
#   docs/results/probes/insert_round20.sh resgcql [N]  sl_slot_res005_gcql05: sl_slot_res005 with the gripper CQL
#                                                  penalty, whose early mistakes it executed without the margin
#   docs/results/probes/insert_round20.sh seed N    sl_slot_margin002_sN and ibrl_slot_margin002_sN (two runs)
#   docs/results/probes/insert_round20.sh ibrl N    ibrl_slot_margin002_sN alone (IBRL's seeds 1-2)
#   docs/results/probes/insert_round20.sh rlpd N    rlpd_slot_sN alone (RLPD's seeds 1-2)
#   docs/results/probes/insert_round20.sh gamma G [N [sl|ibrl]]  (twenty-eighth round) sl_slot_res005_gcql05
#                                                  and ibrl_slot_margin002 (or the one named) with discount G
#                                                  instead of 0.97 (suffix _gG):
#                                                  with a sparse reward and ~100-step episodes the start of an
#                                                  episode sees Q ≈ 0.97^100 ≈ 0.05, where the edge scenes are lost
#   docs/results/probes/insert_round20.sh step0 [N] the warm start alone and its step-0 evaluation (one env step,
#                                                  runs/probe20_diag/sl_step0[_gcql05][_sN]), without and with the
#                                                  gripper CQL penalty, for gripper_agreement.py
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
D=runs/exp/pick_insert; S=runs/exp/pick_insert_sel19; BC=$D/bc_slotlat128_s0/bc_policy.rec
# OUT and STEPS may be overridden (insert_round31.sh continues copies of these runs to 30 000 in runs/probe31)
export OUT=${OUT:-runs/probe20} TASK=pick_insert IMAGE_SIZE=128 SIM=$D/dslot_lat1_128 STEPS=${STEPS:-15000}
run() { docs/results/probes/warm_probe_run.sh "$@" --agent gripper_epsilon=0.1 --eval-every 1000; }
sl() { BC=$BC REAL="$S/sel_0/*" run "$@"; }
ibrl() { METHOD=ibrl BC=$S/bc_human.rec REAL="$D/human0_funnel128/*" run "$@"; }
check_launch() {   # the launch BC must be the one the selection chose (candidate 0); a rerun that chose otherwise stops here
  grep -q '^chosen: candidate 0' $S/selection.log || { echo "the selection did not choose candidate 0; see $S/selection.log" >&2; exit 1; }
}
case ${1:?stage: launch, rl, gcql, resgcql, seed, ibrl, rlpd, gamma or step0} in
  launch) HUMAN=$D/human0_funnel128 TAG=slot NO_RL=1 docs/results/probes/launch_round.sh $S \
            $BC $D/bc_slotlat128_s1/bc_policy.rec ;;
  gamma) g=${2:?discount}; n=${3:-0}; sfx=_g$g$([ "$n" = 0 ] || echo _s$n); export SEED=$n; check_launch
    [ "${4:-sl}" != sl ] || sl sl_slot_res005_gcql05$sfx --agent actor_update_after=1000 \
      --agent actor_residual_scale=0.05 --agent gripper_cql_weight=0.5 --agent gamma=$g &
    [ "${4:-ibrl}" != ibrl ] || ibrl ibrl_slot_margin002$sfx --agent proposal_margin=0.02 --agent gamma=$g &
    wait ;;
  rl|gcql|resgcql|seed|ibrl|rlpd|step0) n=${2:-0}; sfx=$([ "$n" = 0 ] || echo _s$n); export SEED=$n; check_launch
    case $1 in
      rl) sl sl_slot_margin002$sfx --agent proposal_margin=0.02 &
        sl sl_slot_res005$sfx --agent actor_update_after=1000 --agent actor_residual_scale=0.05 &
        ibrl ibrl_slot_margin002$sfx --agent proposal_margin=0.02 &
        METHOD=rlpd BC=$BC REAL="$D/human0_funnel128/*" run rlpd_slot$sfx & ;;
      gcql) sl sl_slot_margin002_gcql05$sfx --agent proposal_margin=0.02 --agent gripper_cql_weight=0.5 & ;;
      resgcql) sl sl_slot_res005_gcql05$sfx --agent actor_update_after=1000 --agent actor_residual_scale=0.05 \
          --agent gripper_cql_weight=0.5 & ;;
      step0) OUT=runs/probe20_diag STEPS=1 sl sl_step0$sfx --agent proposal_margin=0.02
        OUT=runs/probe20_diag STEPS=1 sl sl_step0_gcql05$sfx --agent proposal_margin=0.02 --agent gripper_cql_weight=0.5 ;;
      ibrl) ibrl ibrl_slot_margin002$sfx --agent proposal_margin=0.02 & ;;
      rlpd) METHOD=rlpd BC=$BC REAL="$D/human0_funnel128/*" run rlpd_slot$sfx & ;;
      seed) sl sl_slot_margin002$sfx --agent proposal_margin=0.02 & ibrl ibrl_slot_margin002$sfx --agent proposal_margin=0.02 & ;;
    esac
    wait ;;
  *) echo "unknown stage $1 (launch, rl, gcql, resgcql, seed, ibrl, rlpd, gamma or step0)" >&2; exit 2 ;;
esac
echo ROUND20_DONE "$@"
