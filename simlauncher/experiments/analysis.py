"""Tables and learning curves of a suite, from the runs' ``episodes.csv`` files.

Curves (paper Fig. 3/4): the running success rate and episode length over the latest 20 episodes, against
env steps and against robot wall-clock (10 Hz control plus an assumed reset time per episode), mean and
±1 std over seeds on a common step grid. A seed contributes to a grid point once it has finished an
episode there. Table I analog: the earliest step at which the seed-mean SimLauncher running success
reaches the threshold (100 %), and every method's running success (mean ± std over seeds) at that step.
"""
from __future__ import annotations

import json
import math
import shutil
from collections import defaultdict
from pathlib import Path

import numpy as np

from simlauncher.experiments.runner import META, RESULT, is_done
from simlauncher.experiments.suite import Suite
from simlauncher.rl.train_log import read_csv

Key = tuple  # (group, task, label)


def load_runs(suite: Suite, finished_only: bool = True, name: str = "episodes.csv") -> dict[Key, dict[int, list[dict]]]:
    """{(group, task, label): {seed: rows of ``name``}} for every finished run (or every run with rows);
    ``name`` is episodes.csv (training episodes) or evals.csv (evaluation trials, TrainConfig.eval_every).

    Tables and curves use finished runs only: a seed still running would pull the seed mean towards its
    early episodes."""
    out: dict[Key, dict[int, list[dict]]] = defaultdict(dict)
    for r in suite.runs:
        csv = Path(r.config.out_dir) / name
        if finished_only and not is_done(r):
            continue
        if csv.is_file():
            rows = read_csv(csv)
            if rows:
                out[(r.group, r.task, r.label)][r.seed] = rows
    return dict(out)


def robot_seconds(rows: list[dict], control_hz: float, reset_s: float) -> np.ndarray:
    """Robot wall-clock at the end of each episode: steps at ``control_hz`` plus one reset per episode."""
    steps = np.asarray([r["env_step"] for r in rows], float)
    return steps / control_hz + reset_s * np.arange(1, len(rows) + 1)


def on_grid(x: np.ndarray, y: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Step-function value of (x, y) at each grid point: the last y with x ≤ point; NaN before the first."""
    idx = np.searchsorted(x, grid, side="right") - 1
    out = np.where(idx >= 0, np.asarray(y, float)[np.clip(idx, 0, None)], np.nan)
    return out


def seed_stats(per_seed: dict[int, list[dict]], grid: np.ndarray, key: str, x: str = "env_step",
               control_hz: float = 10.0, reset_s: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(mean, std, n_seeds) of column ``key`` over seeds at each grid point."""
    vals = []
    for rows in per_seed.values():
        xs = robot_seconds(rows, control_hz, reset_s) if x == "robot_s" else np.asarray([r["env_step"] for r in rows], float)
        vals.append(on_grid(xs, [r[key] for r in rows], grid))
    v = np.stack(vals)
    n = np.sum(~np.isnan(v), axis=0)
    with np.errstate(all="ignore"):
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            return np.nanmean(v, axis=0), np.nanstd(v, axis=0), n


def step_grid(groups: dict[Key, dict[int, list[dict]]], points: int = 200) -> np.ndarray:
    last = max((rows[-1]["env_step"] for per in groups.values() for rows in per.values()), default=1)
    return np.linspace(0, last, points)


def threshold_step(per_seed: dict[int, list[dict]], threshold: float = 1.0,
                   min_episodes: int = 20) -> tuple[float | None, float, float]:
    """(earliest step where the seed-mean running success ≥ threshold or None, best mean, step of best).

    A seed counts only once its running window is full (``min_episodes`` episodes, the paper's 20 trials):
    one lucky first episode is a running success of 100 %, not a solved task. Evaluation rows (each already
    over its trials) pass ``min_episodes=0``."""
    if min_episodes > 0:
        per_seed = {k: [r for r in rows if int(r["episode"]) >= min_episodes - 1] for k, rows in per_seed.items()}
    if not all(per_seed.values()):
        return None, float("nan"), float("nan")
    steps = np.unique(np.concatenate([[r["env_step"] for r in rows] for rows in per_seed.values()]).astype(float))
    mean, _, n = seed_stats(per_seed, steps, "success_rate")
    full = n == len(per_seed)  # only where every seed has a value
    if not full.any():
        return None, float("nan"), float("nan")
    m, s = mean[full], steps[full]
    hit = np.nonzero(m >= threshold - 1e-9)[0]
    best = int(np.argmax(m))
    return (float(s[hit[0]]) if len(hit) else None), float(m[best]), float(s[best])


def _fmt(mean: float, std: float, n: int) -> str:
    if n == 0 or math.isnan(mean):
        return "–"
    return f"{100 * mean:.0f} ± {100 * std:.0f} % (n={n})"


def table_one(runs: dict[Key, dict[int, list[dict]]], group: str = "main", threshold: float = 1.0,
              evals: bool = False) -> str:
    """Markdown Table I analog for ``group``: SimLauncher's threshold step and every method's success there;
    on training episodes' running success, or (``evals``) on the evaluation trials at each checkpoint."""
    tasks = sorted({t for g, t, _ in runs if g == group})
    lines = ["| task | step S | " + " | ".join(_labels(runs, group)) + " |",
             "|---|---|" + "---|" * len(_labels(runs, group))]
    for task in tasks:
        sl = runs.get((group, task, "simlauncher"))
        if not sl:
            continue
        hit, best, best_step = threshold_step(sl, threshold, min_episodes=0 if evals else 20)
        # Not reached: compare everyone at the last step all SimLauncher seeds got to (the budget's end).
        step = hit if hit is not None else float(min(rows[-1]["env_step"] for rows in sl.values()))
        note = f"{step:.0f}" if hit is not None else (f"{step:.0f} = end (SimLauncher never reached {threshold:.0%}; "
                                                      f"best {best:.0%} at step {best_step:.0f})")
        cells = []
        for label in _labels(runs, group):
            per = runs.get((group, task, label))
            if not per:
                cells.append("–")
                continue
            m, s, n = seed_stats(per, np.asarray([step]), "success_rate")
            cells.append(_fmt(m[0], s[0], int(n[0])))
        lines.append(f"| {task} | {note} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def eval_table(evals: dict[Key, dict[int, list[dict]]], group: str) -> str:
    """Markdown: evaluation success (mean ± std over seeds) of every method at each evaluated env step."""
    lines = []
    for task in sorted({t for g, t, _ in evals if g == group}):
        labels = [lab for lab in _labels(evals, group) if (group, task, lab) in evals]
        steps = sorted({r["env_step"] for lab in labels for rows in evals[(group, task, lab)].values() for r in rows})
        lines += [f"| {task}: env step | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
        for step in steps:
            cells = []
            for lab in labels:
                m, s, n = seed_stats(evals[(group, task, lab)], np.asarray([step]), "success_rate")
                cells.append(_fmt(m[0], s[0], int(n[0])))
            lines.append(f"| {step:.0f} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _labels(runs, group) -> list[str]:
    order = ["simlauncher", "ibrl", "rlpd", "bc", "no_sim_demo", "no_real_demo", "no_action_proposal"]
    labels = {lab for g, _, lab in runs if g == group}
    return sorted(labels, key=lambda x: (order.index(x.split(":")[0]) if x.split(":")[0] in order else 99, x))


def final_table(suite: Suite, runs: dict[Key, dict[int, list[dict]]]) -> str:
    """Markdown: per group/task/label, the last step reached, final running success / length and wall time."""
    walls: dict[Key, list[float]] = defaultdict(list)
    for r in suite.runs:
        res = Path(r.config.out_dir) / RESULT
        if res.is_file():
            walls[(r.group, r.task, r.label)].append(json.loads(res.read_text()).get("wall_s", float("nan")))
    lines = ["| group | task | method | seeds | env steps | episodes | success (last 20) | length (last 20) | "
             "BC-action share (last 20) | success of episodes after the 1st update | wall / run |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (g, t, lab), per in sorted(runs.items(), key=lambda kv: (kv[0][0], kv[0][1], _labels(runs, kv[0][0]).index(kv[0][2]))):
        step = min(rows[-1]["env_step"] for rows in per.values())
        m, s, n = seed_stats(per, np.asarray([float(step)]), "success_rate")
        ml, sl, _ = seed_stats(per, np.asarray([float(step)]), "mean_length")
        eps = np.mean([len(rows) for rows in per.values()])
        bc = np.mean([np.mean([float(r["bc_frac"] or 0) for r in rows[-20:]]) for rows in per.values()])
        learned = [[r["success"] for r in rows if float(r["updates"] or 0) > 0] for rows in per.values()]
        after = (f"{100 * np.mean([s for ls in learned for s in ls]):.0f} % ({int(sum(map(sum, learned)))}/"
                 f"{sum(map(len, learned))})") if any(learned) else "– (no updates)"
        w = walls.get((g, t, lab))
        wall = f"{np.mean(w) / 60:.1f} min" if w else "running"
        lines.append(f"| {g} | {t} | {lab} | {len(per)} | {step:.0f} | {eps:.0f} | {_fmt(m[0], s[0], int(n[0]))} | "
                     f"{ml[0]:.0f} ± {sl[0]:.0f} | {100 * bc:.0f} % | {after} | {wall} |")
    return "\n".join(lines)


def plot_group(runs: dict[Key, dict[int, list[dict]]], group: str, task: str, png: Path, control_hz: float,
               reset_s: float) -> Path | None:
    """2×2 PNG: success / length vs env steps and vs robot hours; mean line, ±1 std band over seeds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sub = {k: v for k, v in runs.items() if k[0] == group and k[1] == task}
    if not sub:
        return None
    grid = step_grid(sub)
    last_s = max(robot_seconds(rows, control_hz, reset_s)[-1] for per in sub.values() for rows in per.values())
    tgrid = np.linspace(0, last_s, 200)
    fig, ax = plt.subplots(2, 2, figsize=(11, 7))
    for label in _labels(runs, group):
        per = sub.get((group, task, label))
        if not per:
            continue
        for col, (x, g, scale) in enumerate((("env_step", grid, 1.0), ("robot_s", tgrid, 1 / 3600))):
            for row, key in enumerate(("success_rate", "mean_length")):
                m, s, _ = seed_stats(per, g, key, x, control_hz, reset_s)
                line, = ax[row, col].plot(g * scale, m, label=f"{label} ({len(per)} seeds)")
                ax[row, col].fill_between(g * scale, m - s, m + s, color=line.get_color(), alpha=0.2)
    for col, xl in enumerate(("env steps", f"robot hours (10 Hz + {reset_s:.0f} s reset/episode)")):
        ax[0, col].set(ylabel="success rate (last 20 episodes)", ylim=(-0.02, 1.02), xlabel=xl)
        ax[1, col].set(ylabel="episode length (last 20 episodes)", xlabel=xl)
    ax[0, 0].legend(fontsize=8)
    fig.suptitle(f"{task} — {group} (mean ± std over seeds)")
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=80)
    plt.close(fig)
    return png


def plot_evals(evals: dict[Key, dict[int, list[dict]]], group: str, task: str, png: Path) -> Path | None:
    """PNG: evaluation success (deterministic trials on the held-out scenes) vs env steps, mean ± std over seeds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [lab for lab in _labels(evals, group) if (group, task, lab) in evals]
    if not labels:
        return None
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for lab in labels:
        per = evals[(group, task, lab)]
        steps = np.asarray(sorted({r["env_step"] for rows in per.values() for r in rows}), float)
        m, s, _ = seed_stats(per, steps, "success_rate")
        line, = ax.plot(steps, m, "o-", label=f"{lab} ({len(per)} seeds)")
        ax.fill_between(steps, m - s, m + s, color=line.get_color(), alpha=0.2)
    trials = int(next(iter(evals[(group, task, labels[0])].values()))[0]["trials"])
    ax.set(xlabel="env steps", ylabel=f"evaluation success ({trials} trials)", ylim=(-0.02, 1.02),
           title=f"{task} — {group}: evaluation trials (mean ± std over seeds)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=80)
    plt.close(fig)
    return png


def export(suite: Suite) -> dict:
    """Copy CSVs and run records into ``results_dir``, draw the PNGs, write ``summary.md``; returns paths."""
    runs = load_runs(suite)
    res_dir = suite.results_dir
    res_dir.mkdir(parents=True, exist_ok=True)
    for r in suite.runs:
        src = Path(r.config.out_dir)
        if (src / "episodes.csv").is_file():
            dst = res_dir / r.run_id
            dst.mkdir(parents=True, exist_ok=True)
            for name in ("episodes.csv", "evals.csv", META, RESULT):
                if (src / name).is_file():
                    shutil.copyfile(src / name, dst / name)
    pngs = [p for g, t in sorted({(g, t) for g, t, _ in runs})
            if (p := plot_group(runs, g, t, res_dir / f"{g}_{t}.png", suite.control_hz, suite.reset_s))]
    partial = load_runs(suite, finished_only=False)
    running = [f"{g}/{t}/{lab}/seed{sd} ({rows[-1]['env_step']:.0f} steps logged)" for (g, t, lab), per in sorted(partial.items())
               for sd, rows in sorted(per.items()) if sd not in runs.get((g, t, lab), {})]
    parts = [f"# Suite `{suite.name}`", "", "Finished runs only" + (f"; still running / interrupted (CSV copied, not "
             f"in the tables): {', '.join(running)}" if running else "") + ".", "",
             "## Final running success per run group", "", final_table(suite, runs)]
    evals = load_runs(suite, name="evals.csv")
    pngs += [p for g, t in sorted({(g, t) for g, t, _ in evals})
             if (p := plot_evals(evals, g, t, res_dir / f"{g}_{t}_evals.png"))]
    for group in sorted({g for g, _, _ in runs}):
        if any(k[0] == group and k[2] == "simlauncher" for k in evals):
            parts += ["", f"## Table I analog — group `{group}`, evaluation trials (deterministic, held-out scenes)",
                      "", table_one(evals, group, evals=True), "", "Per checkpoint:", "", eval_table(evals, group)]
        if any(k[0] == group and k[2] == "simlauncher" for k in runs):
            parts += ["", f"## Table I analog — group `{group}`, running success of training episodes", "",
                      table_one(runs, group)]
    summary = res_dir / "summary.md"
    summary.write_text("\n".join(parts) + "\n")
    return {"summary": str(summary), "pngs": [str(p) for p in pngs], "runs_with_data": sum(len(v) for v in runs.values())}
