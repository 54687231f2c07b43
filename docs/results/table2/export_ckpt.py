"""Export one BC checkpoint of a run directory as a BC export, to evaluate an intermediate step, or the mean of
several checkpoints' weights (tail averaging).

    .venv/bin/python docs/results/table2/export_ckpt.py RUN_DIR STEP OUT.rec
    .venv/bin/python docs/results/table2/export_ckpt.py RUN_DIR FIRST-LAST OUT.rec   # every saved checkpoint in
                                                                                    # [FIRST, LAST], averaged
(simlauncher.pretrain.bc.export_bc_checkpoint; the run's config.json gives the architecture)"""
import re
import sys

from simlauncher.pretrain.bc import export_bc_checkpoint
from simlauncher.pretrain.runs import saved_checkpoint_steps

if len(sys.argv) != 4:
    raise SystemExit(__doc__)
run_dir, which, out = sys.argv[1:]
if m := re.fullmatch(r"(\d+)-(\d+)", which):
    first, last = int(m[1]), int(m[2])
    saved = saved_checkpoint_steps(run_dir)
    steps = [s for s in saved if first <= s <= last]
    if not steps:
        raise SystemExit(f"{run_dir}: no saved checkpoint in [{first}, {last}] (saved: {saved or 'none'})")
    print(f"averaging {len(steps)} checkpoints: {steps}")
    print(export_bc_checkpoint(run_dir, steps, out))
else:
    print(export_bc_checkpoint(run_dir, int(which), out))
