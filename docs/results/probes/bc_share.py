"""Share of training steps that executed the BC policy's action, and success over all training episodes, per seed.

    python3 docs/results/probes/bc_share.py docs/results/reduced_cpu_takeaway3/takeaway3/pick_place/simlauncher-hybrid \\
        docs/results/reduced_cpu_takeaway3/success_only/pick_place/simlauncher \\
        docs/results/reduced_cpu_takeaway3/success_only_300/pick_place/simlauncher-expert300

    python3 docs/results/probes/bc_share.py docs/results/probes/launch_selection/sl_launch_s1_margin002 \\
        docs/results/probes/takeaway3/sl_hybrid

Each argument is a method directory with ``seed*/episodes.csv`` (the suite's committed CSVs) or the common prefix of
probe runs committed as ``PREFIX_seedS.episodes.csv`` (``commit_run.py``), or the seeds' episodes CSVs named one by
one, comma-separated (runs committed under other names, e.g. ``ibrl_slot_margin002{,_s1,_s2}.episodes.csv``). ``bc_frac`` is the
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
    for arg in sys.argv[1:]:
        method_dir = Path(arg)
        if arg.endswith("episodes.csv"):   # the seeds' CSVs named one by one, comma-separated (run dirs' too)
            files = [Path(f) for f in arg.split(",")]
        else:
            files = sorted(method_dir.glob("seed*/episodes.csv")) or sorted(
                method_dir.parent.glob(f"{method_dir.name}_seed*.episodes.csv"))
        if not files:
            sys.exit(f"{method_dir}: no seed*/episodes.csv under it and no {method_dir.name}_seed*.episodes.csv beside it")
        stats = [seed_stats(p) for p in files]
        shares, successes = zip(*stats)
        print(f"{method_dir}: BC share per seed {' / '.join(f'{x:.2f}' for x in shares)} "
              f"(mean {sum(shares) / len(shares):.2f}); success over all training episodes "
              f"{100 * sum(successes) / len(successes):.0f} %")
