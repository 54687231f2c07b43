"""Run directories: every pre-training stage keeps its config, a JSON-lines log and a PNG of its curves.

Layout of ``<run_dir>``::

    config.json        the stage's config dataclass (the resumed run must match it)
    log.jsonl          one JSON object per logged point (``step`` plus metrics)
    curves.png         every logged metric against ``step`` (re-drawn at each checkpoint)
    checkpoints/       ``ckpt_<step>.rec`` record files (simlauncher.pretrain.storage), newest = resume point
"""
from __future__ import annotations

import dataclasses
import json
import re
import time
from pathlib import Path


class RunConfigMismatch(RuntimeError):
    """A run directory was resumed with a different config."""


class RunDir:
    """One stage's output directory."""

    # Budget fields may grow between runs: resuming with a larger budget continues training.
    BUDGET_FIELDS = frozenset({"total_env_steps", "steps", "checkpoint_every", "log_every"})

    def __init__(self, path: str | Path, config, stage: str, resume: bool = True):
        self.path = Path(path)
        self.stage = stage
        self.path.mkdir(parents=True, exist_ok=True)
        (self.path / "checkpoints").mkdir(exist_ok=True)
        cfg = dataclasses.asdict(config) if dataclasses.is_dataclass(config) else dict(config)
        # A field added after a run started is no change while it keeps its default (old run dirs stay resumable).
        self._defaults = json.loads(json.dumps(dataclasses.asdict(type(config)()))) if dataclasses.is_dataclass(config) else {}
        self._write_or_check_config({"stage": stage, "config": cfg}, resume)

    def _write_or_check_config(self, record: dict, resume: bool) -> None:
        path = self.path / "config.json"
        new = json.loads(json.dumps(record))  # tuples -> lists, as stored
        if path.exists() and resume:
            old = json.loads(path.read_text())
            if old != new:
                self._refuse_changed_config(path, old, new)
        path.write_text(json.dumps(new, indent=2) + "\n")

    def _refuse_changed_config(self, path: Path, old: dict, new: dict) -> None:
        old_cfg, new_cfg = old.get("config", {}), new["config"]
        added_at_default = {k for k in set(new_cfg) - set(old_cfg) if k in self._defaults and new_cfg[k] == self._defaults[k]}
        diff = sorted(k for k in set(old_cfg) | set(new_cfg)
                      if old_cfg.get(k) != new_cfg.get(k) and k not in self.BUDGET_FIELDS | added_at_default)
        if not diff and old.get("stage") == new["stage"]:
            return  # only budget fields grew
        # a nested section on one side only (ppo vs sac) means another algorithm, not a changed option
        algo = sorted(k for k in set(old_cfg) ^ set(new_cfg) if isinstance(old_cfg.get(k, new_cfg.get(k)), dict))
        hint = f" — the two runs have different algorithm sections ({', '.join(algo)}): check --algo" if algo else ""
        raise RunConfigMismatch(f"{path}: run was started with a different config (differs in: "
                                f"{', '.join(diff) or 'stage'}){hint}; use a new --run-dir or pass --no-resume to start over")

    @property
    def log_path(self) -> Path:
        return self.path / "log.jsonl"

    def log(self, step: int, **metrics) -> None:
        rec = {"step": int(step), "time": time.time(), **{k: float(v) for k, v in metrics.items()}}
        with open(self.log_path, "a") as f:
            f.write(json.dumps(rec) + "\n")

    def read_log(self) -> list[dict]:
        if not self.log_path.exists():
            return []
        out = []
        for line in self.log_path.read_text().splitlines():
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError:
                continue  # a line cut by a crash mid-write; the checkpoint is the source of truth
        return out

    def truncate_log(self, max_step: int) -> None:
        """Drop log points after the resumed checkpoint so curves do not double up."""
        keep = [r for r in self.read_log() if r["step"] <= max_step]
        self.log_path.write_text("".join(json.dumps(r) + "\n" for r in keep))

    def checkpoint_path(self, step: int) -> Path:
        return checkpoint_file(self.path, step)

    def latest_checkpoint(self) -> Path | None:
        steps = saved_checkpoint_steps(self.path)
        return self.checkpoint_path(steps[-1]) if steps else None

    def plot(self, title: str | None = None) -> Path | None:
        return plot_curves(self.read_log(), self.path / "curves.png", title or self.stage)


def checkpoint_file(run_path: str | Path, step: int) -> Path:
    """Where a run directory keeps (or would keep) its checkpoint of ``step``."""
    return Path(run_path) / "checkpoints" / f"ckpt_{step:09d}.rec"


def saved_checkpoint_steps(run_path: str | Path) -> list[int]:
    """The steps of the ``checkpoints/ckpt_<step>.rec`` files in a run directory, ascending (none: empty)."""
    names = (p.name for p in (Path(run_path) / "checkpoints").glob("ckpt_*.rec"))
    return sorted(int(m[1]) for n in names if (m := re.fullmatch(r"ckpt_(\d+)\.rec", n)))


def plot_curves(log: list[dict], out: Path, title: str) -> Path | None:
    """One subplot per metric against ``step``; returns the PNG path (None when nothing was logged)."""
    if not log:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = sorted({k for r in log for k in r} - {"step", "time"})
    cols = min(3, len(keys)) or 1
    rows = (len(keys) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 2.8 * rows), squeeze=False)
    for ax, key in zip(axes.flat, keys):
        pts = [(r["step"], r[key]) for r in log if key in r]
        ax.plot([p[0] for p in pts], [p[1] for p in pts])
        ax.set_title(key, fontsize=9)
        ax.set_xlabel("step", fontsize=8)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=80)
    plt.close(fig)
    return out
