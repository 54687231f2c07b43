"""Export one BC checkpoint of a run directory as a BC export, to evaluate an intermediate step.

    .venv/bin/python docs/results/table2/export_ckpt.py RUN_DIR STEP OUT.rec

(simlauncher.pretrain.bc.export_bc_checkpoint; the run's config.json gives the architecture)"""
import sys

from simlauncher.pretrain.bc import export_bc_checkpoint

if len(sys.argv) != 4:
    raise SystemExit(__doc__)
print(export_bc_checkpoint(sys.argv[1], int(sys.argv[2]), sys.argv[3]))
