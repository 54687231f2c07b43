#!/bin/bash
# The shared tail of the launch-selection rounds (issue 9, fifteenth and sixteenth): run the selection in `real`
# over the given candidates, collect the chosen one's D_real, fit IBRL's human-demo BC head on the chosen encoder,
# and start SimLauncher and IBRL (proposal margin 0.02, 15 000 steps) as runs sl_TAG_margin002 / ibrl_TAG_margin002,
# one core each. Every step resumes.
#   TASK=T IMAGE_SIZE=N SIM=D_SIM HUMAN=HUMAN_DEMOS OUT=runs/probeN TAG=name [AGENT="--agent k=v ..."] [SEED=0]
#   [STEPS=15000] [MAX_ATTEMPTS=64] [NO_RL=1] docs/results/probes/launch_round.sh SEL_DIR CANDIDATE.rec [...]
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
S=${1:?selection directory}; shift; cands=("$@")
: "${TASK:?}" "${IMAGE_SIZE:?}" "${SIM:?}" "${HUMAN:?}" "${OUT:?}" "${TAG:?}"
mkdir -p $S
TASK=$TASK IMAGE_SIZE=$IMAGE_SIZE MAX_ATTEMPTS=${MAX_ATTEMPTS:-64} docs/results/probes/launch_selection.sh $S "${cands[@]}" \
  | tee $S/selection.log
best=$(sed -n 's/^chosen: candidate \([0-9]*\).*/\1/p' $S/selection.log); bc=${cands[$best]}
echo "launch BC: $bc (candidate $best)"
[ -s $S/bc_human.rec ] || .venv/bin/python -m simlauncher.cli experiment head-bc $HUMAN --task $TASK \
  --encoder $bc --out $S/bc_human.rec --steps 3000
[ -n "${NO_RL:-}" ] && exit 0
R="env OUT=$OUT TASK=$TASK IMAGE_SIZE=$IMAGE_SIZE SIM=$SIM SEED=${SEED:-0} STEPS=${STEPS:-15000}"
M="${AGENT:-} --agent proposal_margin=0.02 --eval-every 1000"
$R BC=$bc REAL="$S/sel_$best/*" docs/results/probes/warm_probe_run.sh sl_${TAG}_margin002 $M &
$R METHOD=ibrl BC=$S/bc_human.rec REAL="$HUMAN/*" docs/results/probes/warm_probe_run.sh ibrl_${TAG}_margin002 $M &
wait
