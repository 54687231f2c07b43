#!/bin/bash
# Fourteenth round (issue 9): choose the launch policy by its D_real yield in `real`, then finish its D_real.
#   [TASK=pick_place] [IMAGE_SIZE=64] docs/results/probes/launch_selection.sh OUT BC [BC ...]
# Each candidate sim-BC runs 10 selection rollouts (rollout scenes 777 * 1 000 003 + k, never the evaluation
# scenes 12345 ...), successes kept as D_real bags in OUT/sel_<i>; the candidate with the most successes then
# continues to 20 successes (at most MAX_ATTEMPTS attempts in all, default 40). Every rollout is robot time and is counted as such.
# SELECT_ONLY=1 stops after the selection rollouts (to roll out candidates while others still train).
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
export MUJOCO_GL=egl OMP_NUM_THREADS=1
OUT=${1:?output directory}; shift
P=".venv/bin/python -m simlauncher.cli experiment rollouts --task ${TASK:-pick_place} --image-size ${IMAGE_SIZE:-64} --successes 20"
candidates=("$@"); best=""; best_n=-1; i=0
for bc in "${candidates[@]}"; do
  # resumable: a candidate whose selection rollouts finished (OUT/sel_i.json written) is not rolled out again
  [ -s "$OUT/sel_$i.json" ] || { $P --bc "$bc" --out "$OUT/sel_$i" --max-attempts 10 > "$OUT/sel_$i.json.part" && mv "$OUT/sel_$i.json.part" "$OUT/sel_$i.json"; }
  n=$(.venv/bin/python -c "import json,sys; print(json.load(open(sys.argv[1]))['successes'])" "$OUT/sel_$i.json")
  echo "candidate $i ($bc): $n of 10"
  if [ "$n" -gt "$best_n" ]; then best=$i; best_n=$n; fi
  i=$((i + 1))
done
[ -n "${SELECT_ONLY:-}" ] && exit 0
echo "chosen: candidate $best; collecting its D_real to 20 successes in $OUT/sel_$best"
$P --bc "${candidates[$best]}" --out "$OUT/sel_$best" --max-attempts ${MAX_ATTEMPTS:-40} > "$OUT/sel_$best.final.json"
cat "$OUT/sel_$best.final.json"
