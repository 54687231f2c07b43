#!/bin/bash
# interleaved A/B of gc.freeze in sim_node + tracker; goal settings, 60 s windows
# "before" tree first: mkdir -p /tmp/before && git archive 2d80cab | tar -x -C /tmp/before
cd "$(git rev-parse --show-toplevel)"
for i in 1 2 3 4; do
  for v in before after; do
    echo "== $v $i $(date +%T) load $(cut -d' ' -f1 /proc/loadavg)"
    if [ $v = before ]; then export PYTHONPATH=/tmp/before; else unset PYTHONPATH; fi
    .venv/bin/python -m simlauncher.cli bench system --seconds 60 --realtime 20 --realtime-tracker --command-delay-ms 25 --json /tmp/gcab/$v$i.json > /tmp/gcab/$v$i.log 2>&1
    echo "rc $?"
  done
done
