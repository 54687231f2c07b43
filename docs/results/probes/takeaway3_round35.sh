#!/bin/bash
# Thirty-fifth and thirty-sixth rounds (issue 9): Takeaway 3 (paper §IV: hybrid sim demos, failures included, against
# success-only ones) on the table's pick_place SimLauncher recipe. The eighth round ran it at 3000 steps on the agent
# and inputs of 2026-12-15; here SimLauncher gets the table's settings (the launch BC runs/bcvar/s1, its D_real sel_s1,
# proposal margin 0.02, gripper ε 0.1, 15 000 steps, evaluations every 1000 on the 20 fixed scenes in `real`) with a
# hybrid D_sim in place of the 100 scripted-expert successes; the table's SimLauncher runs (sl_launch_s1_margin002_seed0-2)
# are the success-only side. Only D_sim changes: the launch BC is the same, and the frozen actor is distilled from it
# on the demo states (D_sim's and D_real's), so it is fitted on the hybrid set's states too.
#   docs/results/probes/takeaway3_round35.sh [stage ...]   stages:
#     hybrid   the hybrid D_sim: today's default state policy (demo-seeded SAC, `pretrain state`, seed 0, 60 000 steps
#              in the twin) storing 100 of its training episodes spaced uniformly over the run, failures included
#              (runs/pre35/pp_sac_hybrid_seed0/hybrid), rendered as D_sim is (64², default camera jitter) into
#              runs/exp/pick_place/dsim_hybrid; `simlauncher bag info` on it goes to $T/dsim_hybrid_info.txt
#     sl_S     SimLauncher, seed S, with that D_sim (runs/probe35/sl_hybrid_seedS, log sl_hybrid_seedS.log with a
#              DONE line at the end; in the background, one core each)
#     warm     what the warm start alone gives each D_sim: 1-step runs of seed 0 with the success-only and the hybrid
#              D_sim (runs/probe35/warm_{dsim,hybrid}_seed0; their step-0 evaluation repeats the full runs'), then
#              their agents evaluated with the proposal margin at -100 (the RL action alone: the frozen actor's
#              motion and the gripper critic's command), 0.02 (the recipe) and 100 (the BC alone) on the 20 fixed
#              scenes: $T/round35_warmstart_margins.json
#     warm_succ  the same for a D_sim of the hybrid set's 89 successes only (runs/exp/pick_place/dsim_hybrid_succ,
#              copied from dsim_hybrid): the failures against SAC as demonstrator, at the warm start:
#              $T/round35_warmstart_margins_hybrid_succ.json
#   Thirty-sixth round: the same with a mostly-failure hybrid set, as in the eighth round (PPO from a plain reset):
#     hybrid_ppo  PPO (`pretrain state --algo ppo`, seed 0, 300 000 steps in the twin, the eighth round's command)
#              storing 100 training episodes (runs/pre36/pp_ppo_hybrid_seed0/hybrid), rendered into
#              runs/exp/pick_place/dsim_hybrid_ppo; its bag info in $T/dsim_hybrid_ppo_info.txt
#     sl_ppo_S SimLauncher, seed S, with that D_sim (runs/probe35/sl_hybrid_ppo_seedS, in the background)
#     warm_ppo the warm start alone with it, at the three margins: $T/round36_warmstart_margins_hybrid_ppo.json
#     cross    the warm starts' parts crossed (proposal_rule.py --parts-from), at margins -100 and 0.02: the SAC hybrid,
#              SAC-successes-only and PPO agents with the expert-D_sim agent's actor, gripper critic or continuous
#              critics ($T/round36_cross_{actor,grip,critic}_expert.json), and the four uncrossed, which adds the
#              share of evaluation steps that took the BC's action to the warm and warm_succ stages' numbers
#              ($T/round36_warm_bc_share.json); needs warm, warm_succ and warm_ppo
#     cross_into  the other way: the expert-D_sim agent with each of the other three's actor or gripper critic
#              ($T/round36_cross_{actor,grip}_{hybrid,hybrid_succ,hybrid_ppo}.json)
#     warm_stages  where the three warm starts' evaluation trials (the recipe, margin 0.02) fail, early closes
#              included (failure_stages.py): $T/round36_warm_failure_stages.json
#   Thirty-seventh round:
#     grip_prefs  where the four warm starts' gripper critics override the BC on their evaluation trials, by task stage,
#              held or not and gripper open or closed (grip_preferences.py): $T/round37_grip_preferences.json;
#              needs warm, warm_succ and warm_ppo
#     plot     docs/results/probes/takeaway3/evals.png from the committed CSVs
# Inputs: docs/results/probes/place_round22.sh inputs bc dreal (D_sim, the launch BC and its D_real).
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
P=".venv/bin/python -m simlauncher.cli"; D=runs/exp/pick_place; H=runs/pre35/pp_sac_hybrid_seed0; HP=runs/pre36/pp_ppo_hybrid_seed0
T=docs/results/probes/takeaway3; L=docs/results/probes/launch_selection; W=runs/probe35
sl() {   # NAME SIM STEPS: the table's SimLauncher recipe (place_round22.sh sl_S) with D_sim SIM, in $W
  OUT=$W STEPS=$3 SEED=${SEED:-0} SIM=$2 BC=runs/bcvar/s1/bc_policy.rec REAL="runs/exp/pick_place_sel/sel_s1/*" \
    docs/results/probes/warm_probe_run.sh "$1" --agent gripper_epsilon=0.1 --agent proposal_margin=0.02 --eval-every 1000
}
sl_background() {   # NAME SIM: sl's 15 000-step run in the background, kept alive when the terminal closes (as nohup)
  (trap '' HUP; sl "$1" "$2" 15000) > /dev/null 2>&1 &
}
as_dsim() {   # STATES DSIM INFO: render a state policy's stored episodes as D_sim is (64², default camera jitter)
  $P pretrain render "$1" --out "$2" --task pick_place --image-size 64 --workers 1
  mkdir -p $T && $P bag info "$2" > "$3"
}
margins() {   # JSON RUN... [proposal_rule.py options]: each run's agent as the RL action alone (-100), the recipe
              # (0.02) and the BC alone (100); MARGINS: other margins
  local out=$1; shift
  .venv/bin/python docs/results/probes/proposal_rule.py "$@" --rules min --margins ${MARGINS:--100 0.02 100} --trials 20 \
    --json "$out"
}
for stage in "$@"; do seed=${stage##*_}; case $stage in
  hybrid) $P pretrain state --run-dir $H --task pick_place --seed 0 --total-env-steps 60000 --hybrid-episodes 100
          as_dsim $H/hybrid $D/dsim_hybrid $T/dsim_hybrid_info.txt ;;
  hybrid_ppo) $P pretrain state --algo ppo --run-dir $HP --task pick_place --seed 0 --total-env-steps 300000 \
            --hybrid-episodes 100 --checkpoint-every 10
          as_dsim $HP/hybrid $D/dsim_hybrid_ppo $T/dsim_hybrid_ppo_info.txt ;;
  sl_ppo_*) SEED=$seed sl_background sl_hybrid_ppo_seed$seed $D/dsim_hybrid_ppo ;;
  warm_ppo) sl warm_hybrid_ppo_seed0 $D/dsim_hybrid_ppo 1
          margins $T/round36_warmstart_margins_hybrid_ppo.json $W/warm_hybrid_ppo_seed0 ;;
  cross)  A="$W/warm_hybrid_seed0 $W/warm_hybrid_succ_seed0 $W/warm_hybrid_ppo_seed0"
          MARGINS="-100 0.02" margins $T/round36_warm_bc_share.json $W/warm_dsim_seed0 $A
          for part in actor grip critic; do
            MARGINS="-100 0.02" margins $T/round36_cross_${part}_expert.json $A --parts-from $W/warm_dsim_seed0 --parts $part
          done ;;
  grip_prefs) .venv/bin/python docs/results/probes/grip_preferences.py $W/warm_dsim_seed0 $W/warm_hybrid_seed0 \
            $W/warm_hybrid_succ_seed0 $W/warm_hybrid_ppo_seed0 --json $T/round37_grip_preferences.json ;;
  cross_into)
          for d in hybrid hybrid_succ hybrid_ppo; do for part in actor grip; do
            MARGINS="-100 0.02" margins $T/round36_cross_${part}_$d.json $W/warm_dsim_seed0 --parts-from $W/warm_${d}_seed0 \
              --parts $part
          done; done ;;
  warm_stages) .venv/bin/python docs/results/probes/failure_stages.py $W/warm_{dsim,hybrid,hybrid_succ}_seed0 \
            --trials 20 --json $T/round36_warm_failure_stages.json ;;
  sl_*)   SEED=$seed sl_background sl_hybrid_seed$seed $D/dsim_hybrid ;;
  warm)   sl warm_dsim_seed0 $D/dsim 1; sl warm_hybrid_seed0 $D/dsim_hybrid 1
          margins $T/round35_warmstart_margins.json $W/warm_dsim_seed0 $W/warm_hybrid_seed0 ;;
  warm_succ) mkdir -p $D/dsim_hybrid_succ
          for e in $(grep 'success=True' $T/dsim_hybrid_info.txt | cut -d: -f1); do cp -rn $e $D/dsim_hybrid_succ/; done
          sl warm_hybrid_succ_seed0 $D/dsim_hybrid_succ 1
          margins $T/round35_warmstart_margins_hybrid_succ.json $W/warm_hybrid_succ_seed0 ;;
  plot)   seeds() { local f=""; for s in 0 1 2; do [ -f $1_seed$s.evals.csv ] && f="$f${f:+,}$1_seed$s.evals.csv"; done; echo "$f"; }
          ppo=$(seeds $T/sl_hybrid_ppo)
          .venv/bin/python docs/results/probes/plot_probe_evals.py \
            "SimLauncher, success-only D_sim (100 expert demos)=$(seeds $L/sl_launch_s1_margin002)" \
            "SimLauncher, hybrid D_sim (100 SAC training episodes)=$(seeds $T/sl_hybrid)" \
            ${ppo:+"SimLauncher, failure-only D_sim (100 PPO training episodes)=$ppo"} \
            --title "pick_place, Takeaway 3 (rounds 35-36): SimLauncher's D_sim with or without failures" \
            --out $T/evals.png ;;
  *) echo "unknown stage $stage (hybrid, sl_S, warm, warm_succ, hybrid_ppo, sl_ppo_S, warm_ppo, cross, cross_into, warm_stages, plot)" >&2; exit 2 ;;
esac; done
