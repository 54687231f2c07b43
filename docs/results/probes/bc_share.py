"""Share of training steps that executed the BC policy's action, and success over all training episodes, per seed.

    python3 docs/results/probes/bc_share.py docs/results/reduced_cpu_takeaway3/takeaway3/pick_place/simlauncher-hybrid \\
        docs/results/reduced_cpu_takeaway3/success_only/pick_place/simlauncher \\
        docs/results/reduced_cpu_takeaway3/success_only_300/pick_place/simlauncher-expert300

Each argument is a method directory with ``seed*/episodes.csv`` (the suite's committed CSVs). ``bc_frac`` is the
per-episode share of steps where the action proposal chose BC's action; it is weighted by episode length here.
"""
import csv
import sys
from pathlib import Path


def seed_stats(episodes_csv: Path) -> tuple[float, float]:
    rows = list(csv.DictReader(episodes_csv.open()))
    steps = sum(int(r["length"]) for r in rows)
    bc_share = sum(float(r["bc_frac"]) * int(r["length"]) for r in rows) / steps
    return bc_share, sum(int(r["success"]) for r in rows) / len(rows)


if __name__ == "__main__":
    for method_dir in map(Path, sys.argv[1:]):
        stats = [seed_stats(p) for p in sorted(method_dir.glob("seed*/episodes.csv"))]
        shares, successes = zip(*stats)
        print(f"{method_dir}: BC share per seed {' / '.join(f'{x:.2f}' for x in shares)} "
              f"(mean {sum(shares) / len(shares):.2f}); success over all training episodes "
              f"{100 * sum(successes) / len(successes):.0f} %")
