#!/bin/bash
# interleaved A/B of sim_node publish_offset_s 0.03 (the default until this A/B) vs 0.045 (the default after it); goal settings, 60 s windows
cd "$(git rev-parse --show-toplevel)"
for i in 1 2; do
  for off in 0.03 0.045; do
    echo "== $off $i $(date +%T) load $(cut -d' ' -f1 /proc/loadavg)"
    .venv/bin/python -m simlauncher.cli bench system --seconds 60 --realtime 20 --realtime-tracker --command-delay-ms 25 --sim-publish-offset $off --json /tmp/offab/off${off}_$i.json > /tmp/offab/off${off}_$i.log 2>&1
    echo "rc $?"
  done
done
