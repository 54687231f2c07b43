"""Evaluation success against env steps for probe runs (one line per CSV), issue #9 probes.

    .venv/bin/python docs/results/probes/plot_probe_evals.py LABEL=RUN.evals.csv [...] --out F.png [--bc 95 --bc-label ...]
    .venv/bin/python docs/results/probes/plot_probe_evals.py "SimLauncher=s0.evals.csv,s1.evals.csv,s2.evals.csv" ... --out F.png

Each argument is a label and an ``evals.csv`` written by ``simlauncher train --eval-every`` (or its copy under
docs/results/probes/). Several CSVs after one label, comma-separated, are seeds of one method: the line is their
mean and the band their minimum to maximum, at each step that every one of them reached so far (the label says
how many seeds); each seed is also drawn as a thin line. ``--bc`` draws the launch policy's own success on the
same scenes as a dashed line.
"""
import argparse

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from simlauncher.rl.train_log import eval_success, eval_success_over_seeds


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", metavar="LABEL=CSV", help="a label and an evals.csv")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--bc", type=float, action="append", default=[], help="a BC success rate in %% (repeatable)")
    ap.add_argument("--bc-label", action="append", default=[], help="label of each --bc line")
    ap.add_argument("--title", default="evaluation success (20 trials)", help="plot title")
    args = ap.parse_args()
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for item in args.runs:
        label, _, path = item.partition("=")
        if not path:
            raise SystemExit(f"expected LABEL=CSV, got {item!r}")
        paths = path.split(",")
        try:
            steps, success = eval_success_over_seeds(paths)
        except ValueError as e:
            raise SystemExit(f"{e}; plot them one by one") from None
        success = np.array(success)   # seeds × steps
        if len(success) > 1:
            label = f"{label} (mean of {len(success)} seeds, band min–max)"
        (line,) = ax.plot(steps, success.mean(0), marker="o", ms=3, label=label)
        if len(success) > 1:
            ax.fill_between(steps, success.min(0), success.max(0), color=line.get_color(), alpha=0.15)
            for p in paths:   # each seed thin, so the steps that not every seed reached yet still show
                curve = eval_success(p)
                ax.plot(list(curve), list(curve.values()), color=line.get_color(), lw=0.6, alpha=0.5)
    for i, bc in enumerate(args.bc):
        ax.axhline(bc, ls="--", lw=1, color=f"C{7 + i % 3}",
                   label=args.bc_label[i] if i < len(args.bc_label) else f"BC alone ({bc:.0f} %)")
    ax.set(xlabel="env steps (10 Hz)", ylabel="success %", ylim=(0, 102), title=args.title)
    ax.grid(alpha=0.3)
    # below the axes (the lines fill them); one column when two long labels side by side would overflow the figure
    wide = max(len(label) for label in ax.get_legend_handles_labels()[1]) > 60
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=1 if wide else 2)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
