"""A task's best recipe run over ROS (sim node, mask tracker, learner and actor as four processes) against the same
recipe run in process (``simlauncher train``, the seeds of ``best_recipes.py``'s SimLauncher row), issue #9.

    .venv/bin/python docs/results/probes/ros_recipe.py TASK ACTOR_EPISODES_CSV [--eval EVAL_JSON] [--out PNG]
        [--save DEST_DIR --stack STACK_YAML --started-at COMMIT]

``--save`` copies what the run left (the actor's episodes.csv and actor_summary.json, the learner's
learner_stats.csv and its checkpoint's learner.json, the evaluation JSON) into DEST_DIR with a run.json: the
stack, the commit the run was started from, the machine and the wall time.

The two cannot match episode for episode (the sim node draws its own scenes, and updates interleave with steps
by wall clock, not by the loop's order), so the comparison is of the statistics: the training episodes (how many,
their success and length over the run and over the last 20, the share of actions the BC proposal won), and, with
``--eval`` (``simlauncher experiment eval-learner``'s JSON), the final agent on the 20 evaluation scenes
against the in-process seeds' evaluation at 15 000 steps. The PNG draws the running success and length against env
steps, in-process seeds thin, the ROS run thick.
"""
import argparse
import json
import shutil
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # docs/results: best_recipes
from best_recipes import BUDGET, RECIPES, MethodCurves   # noqa: E402
from simlauncher.rl.train_log import read_actor_episodes   # noqa: E402


def row(label: str, episodes: list[dict], evaluation: str) -> str:
    share = 100 * np.mean([r["success"] for r in episodes])
    bc = 100 * np.average([r["bc_frac"] for r in episodes], weights=[r["length"] for r in episodes])
    last = episodes[-1]
    return (f"| {label} | {last['env_step']} | {len(episodes)} | {share:.1f} % | {100 * last['success_rate']:.0f} % | "
            f"{last['mean_length']:.0f} | {bc:.0f} % | {evaluation} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("task", choices=sorted(RECIPES))
    ap.add_argument("episodes", type=Path, help="the ROS run's actor episodes.csv")
    ap.add_argument("--eval", type=Path, help="eval-learner's JSON for the ROS run's final checkpoint")
    ap.add_argument("--out", type=Path, help="PNG of the running success and length against env steps")
    ap.add_argument("--save", type=Path, help="copy the run's CSVs and JSONs here, with a run.json (needs --eval)")
    ap.add_argument("--stack", help="with --save: the stack YAML the run was started with")
    ap.add_argument("--started-at", help="with --save: the commit the run was started from")
    args = ap.parse_args()
    if args.save and not (args.eval and args.stack and args.started_at):
        ap.error("--save needs --eval, --stack and --started-at")
    ros = read_actor_episodes(args.episodes)
    inproc = MethodCurves.read(RECIPES[args.task].runs["SimLauncher"])
    print("| run | env steps | training episodes | of them successes | running success of the last 20 | "
          f"length of the last 20 | actions from the BC proposal | evaluation (20 trials) at the end |")
    print("|---|---|---|---|---|---|---|---|")
    for seed, (episodes, curve) in enumerate(zip(inproc.episodes, inproc.done)):
        print(row(f"in process, seed {seed}", episodes, f"{curve[BUDGET]:.0f} % (at {BUDGET})"))
    ev = json.loads(args.eval.read_text()) if args.eval else None
    evaluation = f"{100 * ev['success_rate']:.0f} % (at {ev['env_steps']})" if ev else "–"
    print(row("over ROS, seed 0", ros, evaluation))
    if args.out:
        plot(args.task, ros, inproc.episodes, args.out)
    if args.save:
        save(args, ev)


def save(args, ev: dict) -> None:
    from simlauncher.machine import machine_info

    actor, learner = args.episodes.parent, Path(ev["learner"])
    args.save.mkdir(parents=True, exist_ok=True)
    for src in (args.episodes, actor / "actor_summary.json", learner / "learner_stats.csv",
                learner / "checkpoint" / "learner.json", args.eval):
        shutil.copy(src, args.save / src.name)
    stats = (learner / "learner_stats.csv").read_text().strip().splitlines()
    wall = float(stats[-1].split(",")[0])   # the learner's clock, from its start to its last stats row
    run = {"task": args.task, "stack": args.stack, "started_at": args.started_at, "machine": machine_info(),
           "learner_wall_s": wall, "env_steps": ev["env_steps"], "files": sorted(p.name for p in args.save.iterdir())}
    (args.save / "run.json").write_text(json.dumps(run, indent=2) + "\n")
    print(f"saved {args.save}")


def plot(task: str, ros: list[dict], inproc: list[list[dict]], out: Path) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, key, scale, label in ((axes[0], "success_rate", 100, "running success % (latest 20)"),
                                  (axes[1], "mean_length", 1, "running length, env steps (latest 20)")):
        for seed, episodes in enumerate(inproc):
            ax.plot([r["env_step"] for r in episodes], [scale * r[key] for r in episodes], lw=0.8, color="C0",
                    alpha=0.6, label="in process (simlauncher train), seeds 0-2" if seed == 0 else None)
        ax.plot([r["env_step"] for r in ros], [scale * r[key] for r in ros], lw=1.8, color="k",
                label="over ROS (4 processes), seed 0")
        ax.set(xlabel="env steps (10 Hz)", ylabel=label)
        ax.grid(alpha=0.3)
    axes[0].set_ylim(0, 102)
    axes[0].legend(fontsize=8, loc="lower right")
    fig.suptitle(f"{task}: the best recipe's training episodes, in process and over ROS", fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
