#!/bin/bash
# The 60 unseen evaluation scenes (scene base 5000, as `pretrain eval --seed 5000 --episodes 60`) for trained runs,
# one JSON per run, skipped where it exists (so an interrupted call resumes run by run). Issue 9, thirty-first round.
#   docs/results/probes/unseen60.sh DEST MARGIN RUN [RUN ...]    writes DEST/unseen60_<run name>.json
# MARGIN: the proposal margin the trials act with (the runs' own training margin; 1 = the launch BC alone).
set -euo pipefail
cd "$(dirname "$0")/../../.."   # the repository root
dest=${1:?DEST}; margin=${2:?MARGIN}; shift 2
mkdir -p "$dest"
for run in "$@"; do
  out="$dest/unseen60_$(basename "$run").json"
  [ -s "$out" ] && { echo "$out exists, skipped"; continue; }
  env MUJOCO_GL=egl OMP_NUM_THREADS=1 .venv/bin/python docs/results/probes/proposal_rule.py "$run" --rules min \
    --trials 60 --scene-base 5000 --margins "$margin" --json "$out.tmp"
  mv "$out.tmp" "$out"
done
