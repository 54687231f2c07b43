"""One markdown table row per probe run, from its evals.csv and episodes.csv (issue #9 probe tables).

    .venv/bin/python docs/results/probes/eval_table_row.py LABEL=RUN_DIR [...] [--from-step 3000]
    .venv/bin/python docs/results/probes/eval_table_row.py "LABEL=SEED0_DIR,SEED1_DIR,SEED2_DIR" ...
    .venv/bin/python docs/results/probes/eval_table_row.py LABEL=docs/results/probes/.../RUN.evals.csv   # a committed copy

Columns: the evaluations in %, their mean from ``--from-step`` on, the last evaluation, the first step at 100 %,
and the training episodes' successes. A run that has not reached its last step says where it stopped.
Several run directories after one label, comma-separated, are seeds of one method: the row gives the seed mean
of each evaluation, mean ± std over seeds of the window mean and of the last evaluation, at the steps every seed
reached, each seed's first 100 %, and the training episodes of all seeds up to that step.
A run is its directory or its committed copy under docs/results/probes/ (``RUN.evals.csv`` beside ``RUN.episodes.csv``).
"""
import argparse
from pathlib import Path

import numpy as np

from simlauncher.rl.train_log import eval_success, eval_success_over_seeds, first_full_success, read_csv


def episode_share(episodes: list[dict]) -> str:
    """The training episodes' successes, as "W of N (P %)"."""
    wins = sum(int(float(e["success"])) for e in episodes)
    return f"{wins} of {len(episodes)} ({100 * wins / max(1, len(episodes)):.0f} %)"


def run_csvs(run: str) -> tuple[Path, Path]:
    """A run's evals and episodes CSVs: ``RUN_DIR/{evals,episodes}.csv`` or a committed ``RUN.evals.csv`` and its
    ``RUN.episodes.csv``."""
    if run.endswith(".evals.csv"):
        return Path(run), Path(run[:-len(".evals.csv")] + ".episodes.csv")
    return Path(run, "evals.csv"), Path(run, "episodes.csv")


def table_row(label: str, run_dir: str, from_step: int, to_step: float = float("inf")) -> str:
    evals_csv, episodes_csv = run_csvs(run_dir)
    evals = {k: v for k, v in eval_success(evals_csv).items() if k <= to_step}   # % by env step
    steps = sorted(evals)
    window = [evals[k] for k in steps if k >= from_step]
    mean = f"{sum(window) / len(window):.1f} % ({from_step}–{steps[-1]})" if window else "–"
    first = first_full_success(evals)
    first = "never" if first is None else str(first)
    share = episode_share([e for e in read_csv(episodes_csv) if float(e["env_step"]) <= to_step])
    row = " ".join(str(round(evals[k])) for k in steps)
    return f"| {label} | {row} | {mean} | {round(evals[steps[-1]])} % at {steps[-1]} | {first} | {share} |"


def pooled_row(label: str, run_dirs: list[str], from_step: int, to_step: float = float("inf")) -> str:
    try:
        steps, success = eval_success_over_seeds([run_csvs(d)[0] for d in run_dirs])
    except ValueError as e:
        raise SystemExit(str(e)) from None
    kept = [i for i, k in enumerate(steps) if k <= to_step]
    steps, success = [steps[i] for i in kept], np.array(success)[:, kept]   # seeds × steps
    in_window = np.array(steps) >= from_step
    window = success[:, in_window].mean(1) if in_window.any() else None
    mean = f"{window.mean():.1f} ± {window.std():.1f} % ({from_step}–{steps[-1]})" if window is not None else "–"
    first = " / ".join(str(first_full_success(dict(zip(steps, seed)))) for seed in success).replace("None", "never")
    share = episode_share([e for d in run_dirs for e in read_csv(run_csvs(d)[1])
                           if float(e["env_step"]) <= steps[-1]])
    row = " ".join(f"{m:.0f}" for m in success.mean(0))
    last = f"{success[:, -1].mean():.1f} ± {success[:, -1].std():.1f} % at {steps[-1]}"
    return f"| {label} ({len(run_dirs)} seeds) | {row} | {mean} | {last} | {first} | {share} |"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", metavar="LABEL=RUN_DIR",
                    help="a label and a `simlauncher train --out` dir (or a committed RUN.evals.csv)")
    ap.add_argument("--from-step", type=int, default=3000, help="first env step of the averaged window")
    ap.add_argument("--to-step", type=float, default=float("inf"),
                    help="last env step of every column (default: the run's last), e.g. to compare a stopped run "
                         "with a complete one over the steps both reached")
    args = ap.parse_args()
    for item in args.runs:
        label, _, path = item.rpartition("=")   # the last '=': labels may contain one ("s = 0.05")
        if not label or not path:
            raise SystemExit(f"expected LABEL=RUN_DIR, got {item!r}")
        dirs = path.split(",")
        for d in dirs:
            evals_csv, episodes_csv = run_csvs(d)
            for f in (evals_csv, episodes_csv):
                if not f.is_file():
                    raise SystemExit(f"{f} not found: is {d!r} a `simlauncher train --out` dir run with --eval-every, "
                                     "or a committed RUN.evals.csv with its RUN.episodes.csv?")
        print(table_row(label, path, args.from_step, args.to_step) if len(dirs) == 1
              else pooled_row(label, dirs, args.from_step, args.to_step))


if __name__ == "__main__":
    main()
