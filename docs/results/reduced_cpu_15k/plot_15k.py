"""Evaluation success vs env step for the 15 000-step round, every seed of a method pooled over the suite's
groups (the suite's own PNGs draw each group apart). Runs that have not reached 15 000 steps are left out.
Also prints the docs/results.md table: evaluation success (mean ± std over seeds) at every 3000 steps, the mean
over 3000–15 000, and the running success of the last 20 training episodes at 15 000.
    .venv/bin/python docs/results/reduced_cpu_15k/plot_15k.py"""
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from simlauncher.rl.train_log import read_csv

HERE = Path(__file__).parent
STEPS = 15_000
METHODS = {"simlauncher": "SimLauncher", "ibrl": "IBRL", "rlpd": "RLPD"}


def curve(path):
    rows = read_csv(path)
    return np.array([r["env_step"] for r in rows]), np.array([100 * r["success_rate"] for r in rows])


def complete_runs(method):
    """Run directories (under this folder) of ``method`` whose evaluations reached STEPS."""
    runs = [p.parent for p in HERE.glob(f"*/pick_place/{method}/seed*/evals.csv")]
    done = [r for r in runs if (x := curve(r / "evals.csv")[0]).size and x[-1] == STEPS]
    return sorted(done, key=lambda r: int(r.name.removeprefix("seed")))


def _pm(values) -> str:
    v = np.asarray(values, float)
    return f"{v.mean():.0f} ± {v.std():.0f}" if len(v) > 1 else f"{v[0]:.0f}"


def table_row(runs, name) -> str:
    curves = [curve(r / "evals.csv") for r in runs]
    at = lambda step: [y[list(x).index(step)] for x, y in curves]
    mean_round = [y[(x >= 3000) & (x <= STEPS)].mean() for x, y in curves]
    running = [100 * read_csv(r / "episodes.csv")[-1]["success_rate"] for r in runs]
    seeds = ", ".join(r.name.removeprefix("seed") for r in runs)
    cells = [_pm(at(s)) for s in range(0, STEPS + 1, 3000)] + [_pm(mean_round), _pm(running) + " %"]
    return f"| {name} ({seeds}) | " + " | ".join(cells) + " |"


RUNS = {name: complete_runs(method) for method, name in METHODS.items()}
fig, ax = plt.subplots(figsize=(7, 4))
for name, runs in RUNS.items():
    if not runs:
        continue
    curves = [curve(r / "evals.csv") for r in runs]
    label = f"{name} ({len(curves)} seed{'s' if len(curves) > 1 else ''})"
    x, ys = curves[0][0], np.stack([c[1] for c in curves])
    ax.plot(x, ys.mean(0), marker="o", ms=3, label=label)
    if len(ys) > 1:
        ax.fill_between(x, ys.min(0), ys.max(0), alpha=0.2)
ax.axhline(45, color="grey", ls="--", lw=1, label="BC alone (45 %)")
ax.axhline(95, color="k", ls=":", lw=1, label="goal (95 %)")
ax.set(xlabel="env steps (10 Hz: 1000 steps = 1.7 robot-minutes)", ylabel="evaluation success, 20 trials (%)",
       title="pick_place, real profile, 15 000 env steps", ylim=(-3, 103))
ax.legend(fontsize=8, loc="lower right")
fig.tight_layout()
fig.savefig(HERE / "evals_15k.png", dpi=120)
print(HERE / "evals_15k.png")
for name, runs in RUNS.items():
    if runs:
        print(table_row(runs, name))
