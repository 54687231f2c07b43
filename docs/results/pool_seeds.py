"""Evaluation success vs env step with every seed of a method pooled over a suite's groups (the suite's own
PNGs and summary.md draw each group apart). Runs whose evaluations have not reached ``--steps`` are left out.
Also prints the docs/results.md table: evaluation success (mean ± std over seeds) every ``--every`` steps, the
mean over ``--every``..``--steps``, and the running success of the last 20 training episodes at the end.

    .venv/bin/python docs/results/pool_seeds.py docs/results/reduced_cpu_15k --task pick_place --steps 15000 \\
        --every 3000 --bc 45 --out docs/results/reduced_cpu_15k/evals_15k.png
    .venv/bin/python docs/results/pool_seeds.py docs/results/reduced_cpu_insert --task pick_insert --steps 3000 \\
        --every 1000 --bc 20 --out docs/results/reduced_cpu_insert/evals_pooled.png
    .venv/bin/python docs/results/pool_seeds.py docs/results/reduced_cpu_15k docs/results/reduced_cpu_takeaway2 \\
        --task pick_place --steps 15000 --every 3000 --out docs/results/reduced_cpu_takeaway2/evals_takeaway2.png
    .venv/bin/python docs/results/pool_seeds.py docs/results/reduced_cpu_recovery --task pick_place --steps 15000 \\
        --every 3000 --bc 45 --windows 0:6000,7000:15000 --out docs/results/reduced_cpu_recovery/evals_recovery.png
"""
import argparse
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from simlauncher.rl.train_log import read_csv

METHODS = {"simlauncher": "SimLauncher", "ibrl": "IBRL", "rlpd": "RLPD", "no_sim_demo": "w/o sim demos",
           "no_real_demo": "w/o real demos", "no_action_proposal": "w/o action proposal", "bc": "BC",
           # suite variants (group `variant:`), run directories named method-variant
           "simlauncher-hybrid": "SimLauncher, hybrid D_sim", "simlauncher-human-dreal": "SimLauncher, human demos as D_real",
           "simlauncher-expert300": "SimLauncher, 300 expert demos as D_sim",
           "rlpd-sim100": "RLPD, 100 sim demos", "rlpd-sim20": "RLPD, 20 sim demos",
           "simlauncher-recovery": "SimLauncher, recovery D_sim"}


def curve(path):
    rows = read_csv(path)
    return np.array([r["env_step"] for r in rows]), np.array([100 * r["success_rate"] for r in rows])


def complete_runs(results: list[Path], task: str, method: str, steps: int):
    """Run directories (exported under any of ``results``) of ``method`` whose evaluations reached ``steps``."""
    runs = [p.parent for r in results for p in r.glob(f"*/{task}/{method}/seed*/evals.csv")]
    done = [r for r in runs if (x := curve(r / "evals.csv")[0]).size and x[-1] == steps]
    return sorted(done, key=lambda r: int(r.name.removeprefix("seed")))


def _pm(values) -> str:
    v = np.asarray(values, float)
    return f"{v.mean():.0f} ± {v.std():.0f}" if len(v) > 1 else f"{v[0]:.0f}"


def table_row(runs, curves, name: str, steps: int, every: int, windows=()) -> str:
    at = lambda step: [y[list(x).index(step)] for x, y in curves]
    mean_over = lambda lo, hi: [y[(x >= lo) & (x <= hi)].mean() for x, y in curves]
    running = [100 * read_csv(r / "episodes.csv")[-1]["success_rate"] for r in runs]
    seeds = ", ".join(r.name.removeprefix("seed") for r in runs)
    cells = [_pm(at(s)) for s in range(0, steps + 1, every)] + [_pm(mean_over(every, steps))]
    cells += [_pm(mean_over(lo, hi)) for lo, hi in windows] + [_pm(running) + " %"]
    return f"| {name} ({seeds}) | " + " | ".join(cells) + " |"


def plot(curves_by_name: dict, args) -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, curves in curves_by_name.items():
        label = f"{name} ({len(curves)} seed{'s' if len(curves) > 1 else ''})"
        x, ys = curves[0][0], np.stack([c[1] for c in curves])
        ax.plot(x, ys.mean(0), marker="o", ms=3, label=label)
        if len(ys) > 1:
            ax.fill_between(x, ys.min(0), ys.max(0), alpha=0.2)
    if args.bc is not None:
        ax.axhline(args.bc, color="grey", ls="--", lw=1, label=f"BC alone ({args.bc:.0f} %)")
    ax.axhline(95, color="k", ls=":", lw=1, label="goal (95 %)")
    ax.set(xlabel="env steps (10 Hz: 1000 steps = 1.7 robot-minutes)", ylabel="evaluation success, 20 trials (%)",
           title=f"{args.task}, real profile, {args.steps} env steps", ylim=(-3, 103))
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(args.out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", type=Path, nargs="+", help="suites' results_dirs (docs/results/<suite>), pooled")
    ap.add_argument("--task", required=True, help="task id")
    ap.add_argument("--steps", type=int, required=True, help="env steps a run must have reached")
    ap.add_argument("--every", type=int, required=True, help="table columns every this many env steps")
    ap.add_argument("--bc", type=float, default=None, help="draw BC's success (%%) as a reference line")
    ap.add_argument("--out", type=Path, required=True, help="PNG to write")
    ap.add_argument("--windows", default="", help="extra table columns: mean over each LO:HI env-step window, "
                    "comma-separated (e.g. 0:6000,7000:15000)")
    args = ap.parse_args()
    windows = [tuple(int(v) for v in w.split(":")) for w in args.windows.split(",") if w]
    runs_by_name = {name: runs for method, name in METHODS.items()
                    if (runs := complete_runs(args.results, args.task, method, args.steps))}
    if not runs_by_name:
        raise SystemExit(f"{', '.join(map(str, args.results))}: no {args.task} run reached {args.steps} env steps")
    curves_by_name = {name: [curve(r / "evals.csv") for r in runs] for name, runs in runs_by_name.items()}
    plot(curves_by_name, args)
    for name, runs in runs_by_name.items():
        print(table_row(runs, curves_by_name[name], name, args.steps, args.every, windows))


if __name__ == "__main__":
    main()
