"""Learning-curve bookkeeping: per-episode rows, running averages over the last N episodes, CSV and PNG."""
from __future__ import annotations

import csv
from collections import deque
from pathlib import Path

COLUMNS = ("episode", "env_step", "success", "length", "success_rate", "mean_length", "bc_frac",
           "updates", "critic_loss", "q_mean", "alpha")
EVAL_COLUMNS = ("env_step", "updates", "trials", "successes", "success_rate", "mean_length")
# Counts in both CSVs: read back as ints, so a resumed run rewrites them as it first wrote them ("1000", not "1000.0").
INT_COLUMNS = frozenset({"episode", "env_step", "success", "length", "updates", "trials", "successes"})


def write_csv_atomic(path: Path, columns, rows: list[dict]) -> Path:
    """Write ``rows`` under ``columns`` through a temporary file, so a reader never sees half a CSV."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, restval="")
        w.writeheader()
        w.writerows(rows)
    tmp.replace(path)
    return path


def _cell(column: str, text: str | None):
    if text in ("", None):
        return text
    x = float(text)
    return int(x) if column in INT_COLUMNS and x.is_integer() else x


def read_csv(path: Path) -> list[dict]:
    """Rows of a CSV written by this module: counts (``INT_COLUMNS``) as ints, other numbers as floats."""
    with open(path, newline="") as f:
        return [{k: _cell(k, v) for k, v in r.items()} for r in csv.DictReader(f)]


def read_actor_episodes(path: Path) -> list[dict]:
    """The training episodes of an actor node's ``episodes.csv`` (actor_node/core.py) in this module's columns
    (``env_step``, ``success``, ``length``, running ``success_rate`` / ``mean_length`` over the latest 20,
    ``bc_frac``), so tables and curves read a run over ROS as they read ``simlauncher train``'s."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"episode", "env_steps", "success", "length", "success_rate_20", "length_20", "bc_actions", "rl_actions"}
    if rows and not need <= set(rows[0]):
        raise ValueError(f"{path}: not an actor episodes.csv (missing columns {sorted(need - set(rows[0]))})")
    out = []
    for r in rows:
        bc, rl = int(r["bc_actions"]), int(r["rl_actions"])
        out.append({"episode": int(r["episode"]), "env_step": int(r["env_steps"]), "success": int(r["success"]),
                    "length": int(r["length"]), "success_rate": float(r["success_rate_20"]),
                    "mean_length": float(r["length_20"]), "bc_frac": bc / max(bc + rl, 1)})
    return out


def eval_success(path: Path) -> dict[int, float]:
    """Evaluation success in % by env step, from an ``evals.csv`` (``EVAL_COLUMNS``, written by the training loop)."""
    return {int(r["env_step"]): 100 * float(r["success_rate"]) for r in read_csv(path)}


def first_full_success(curve: dict[int, float]) -> int | None:
    """The first env step of an :func:`eval_success` curve at 100 % (every evaluation trial succeeded), or None."""
    return next((k for k in sorted(curve) if curve[k] >= 100), None)


def eval_success_over_seeds(paths) -> tuple[list[int], list[list[float]]]:
    """Evaluation success in % of several seeds' ``evals.csv`` (one row each) at the env steps all of them reached.

    Pooling only the common steps keeps a seed mean from mixing in a run that stopped early (issue #9 probe tables).
    """
    curves = [eval_success(p) for p in paths]   # a malformed CSV raises its own error here
    try:
        return common_steps(curves)
    except ValueError:
        raise ValueError(f"the runs {[str(p) for p in paths]} share no evaluation step") from None


def common_steps(curves: list[dict[int, float]]) -> tuple[list[int], list[list[float]]]:
    """``eval_success`` curves (step → %) pooled at the steps every one of them has: (steps, [curve][step])."""
    steps = sorted(set.intersection(*(set(c) for c in curves))) if curves else []
    if not steps:
        raise ValueError("the curves share no evaluation step")
    return steps, [[c[k] for k in steps] for c in curves]


class EpisodeLog:
    """Running success rate and episode length over the last ``window`` episodes (paper's curves: 20)."""

    def __init__(self, csv_path: Path, window: int = 20, rows: list[dict] | None = None):
        self.csv_path, self.window = Path(csv_path), window
        self.rows: list[dict] = list(rows or [])
        self._recent = deque(((r["success"], r["length"]) for r in self.rows[-window:]), maxlen=window)

    def add(self, env_step: int, success: bool, length: int, bc_frac: float, updates: int, metrics: dict) -> dict:
        self._recent.append((int(success), length))
        row = {"episode": len(self.rows), "env_step": env_step, "success": int(success), "length": length,
               "success_rate": sum(s for s, _ in self._recent) / len(self._recent),
               "mean_length": sum(n for _, n in self._recent) / len(self._recent), "bc_frac": round(bc_frac, 4),
               "updates": updates, **{k: round(float(metrics[k]), 5) for k in ("critic_loss", "q_mean", "alpha") if k in metrics}}
        self.rows.append(row)
        return row

    def write_csv(self) -> Path:
        return write_csv_atomic(self.csv_path, COLUMNS, self.rows)

    read_csv = staticmethod(read_csv)

    def plot(self, png_path: Path, title: str, evals: list[dict] | None = None) -> Path | None:
        """Running success and length against env steps; evaluation trials (if any) as markers."""
        if not self.rows:
            return None
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        steps = [r["env_step"] for r in self.rows]
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.5))
        a1.plot(steps, [r["success_rate"] for r in self.rows], label="training episodes")
        if evals:
            a1.plot([r["env_step"] for r in evals], [r["success_rate"] for r in evals], "o--",
                    label=f"evaluation ({int(evals[0]['trials'])} trials)")
            a1.legend(loc="lower right", fontsize=8)
        a1.set(xlabel="env steps", ylabel=f"success rate (last {self.window})", ylim=(-0.02, 1.02), title=title)
        a2.plot(steps, [r["mean_length"] for r in self.rows])
        a2.set(xlabel="env steps", ylabel=f"episode length (last {self.window})")
        fig.tight_layout()
        fig.savefig(png_path, dpi=90)
        plt.close(fig)
        return Path(png_path)
