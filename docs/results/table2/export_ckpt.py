"""Export one BC checkpoint of a run directory as a BC export, to evaluate an intermediate step.

    .venv/bin/python docs/results/table2/export_ckpt.py RUN_DIR STEP OUT.rec
(the run's config.json gives the architecture; pairs/demos are not known here and are left out of the meta)"""
import json, sys
from pathlib import Path

import torch

from simlauncher.nn.augment import AugmentConfig
from simlauncher.pretrain.bc import BCConfig, VisuomotorBC, _restore, json_safe
from simlauncher.rl.bc_io import save_bc_export
from simlauncher.task_spec import get_task

run, step, out = Path(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
c = json.loads((run / "config.json").read_text())["config"]
c["augment"] = AugmentConfig(**c["augment"])
c["head_hidden"] = tuple(c["head_hidden"])
cfg = BCConfig(**c)
task = get_task(cfg.task)
model = VisuomotorBC(task, cfg)
opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
got = _restore(run / "checkpoints" / f"ckpt_{step:09d}.rec", model, opt)
assert got == step, (got, step)
Path(out).parent.mkdir(parents=True, exist_ok=True)
print(save_bc_export(out, model.encoder, model.head, task, {"bc_config": json_safe({**c, "augment": c["augment"].__dict__}), "steps": step,
                                                           "exported_from": str(run)}))
