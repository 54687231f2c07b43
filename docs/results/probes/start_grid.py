"""Where over the object's start region a trained run's policy succeeds (issue #9 probe): one evaluation episode per
cell of a grid of object start positions spanning the task's whole start square (``TaskLogic.nominal_xy`` ±
``rand_xy``, the square every training and evaluation scene is drawn from), deterministic acting, the rest of the
scene drawn from the cell's own seed (``SimLauncherEnv.reset(options={"object_xy": ...})``).

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/start_grid.py RUN [--bc] [--n 6] [--out grid.png] [--json F]
    MUJOCO_GL=egl .venv/bin/python docs/results/probes/start_grid.py BC.rec [--task pick_insert] [--profile real] ...

Why: the 20 evaluation scenes sample the square sparsely, and pick_insert's one scene that every policy fails
(12345037053, the toast at (0.429, -0.050)) sits in a corner; the grid says whether that is one unlucky spot or an
edge of the square the launch policy never learnt. Each cell records success and the highest ``TaskLogic.stage``
reached (failure_stages.trace_trial); the PNG draws them over (x, y), the evaluation scenes' starts as crosses.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import torch

from failure_stages import run_policy, trace_trial   # the sibling probe: a run's policy, one traced episode
from simlauncher.rl.evaluation import EVAL_SEED, eval_scene_seed

GRID_SEED = 777   # cell k's scene seed is eval_scene_seed(k, GRID_SEED): away from the evaluation scenes' base


def grid_starts(logic, n: int) -> list[tuple[float, float]]:
    """n × n object start positions over the start square, edges included (x outer, y inner)."""
    (x0, y0), r = logic.nominal_xy, logic.rand_xy
    return [(x, y) for x in np.linspace(x0 - r, x0 + r, n) for y in np.linspace(y0 - r, y0 + r, n)]


def policy_and_env(source: str, bc: bool, task: str, profile: str):
    """``act(obs)`` and the evaluation env: a training run's agent (or its BC, ``bc``) through the run's own
    observation path, or a BC export (``*.rec``) through ``pretrain eval``'s, in ``profile`` at 128²."""
    if source.endswith(".rec"):
        from sim_node.env import SimLauncherEnv
        from simlauncher.pretrain.evaluate import EvalConfig, eval_actor

        env = SimLauncherEnv(task, profile=profile, image_size=128, render=True, seed=EVAL_SEED)
        return eval_actor(EvalConfig(policy=source, kind="bc", task=task)), env
    _, act, env = run_policy(source, bc)
    return act, env


def probe_grid(act, env, n: int) -> tuple[list[dict], np.ndarray]:
    """The grid's cells, and the starts of the 20 evaluation scenes."""
    cells = []
    for k, (x, y) in enumerate(grid_starts(env.logic, n)):
        rec = trace_trial(env, act, eval_scene_seed(k, GRID_SEED), options={"object_xy": (x, y)})
        rec.update(x=round(float(x), 4), y=round(float(y), 4))
        print(f"  ({x:.3f}, {y:.3f}): success {int(rec['success'])} stage {rec['max_stage']} grasps {rec['grasps']} "
              f"steps {rec['steps']}", flush=True)
        cells.append(rec)
    return cells, eval_starts(env, 20)


def eval_starts(env, trials: int) -> np.ndarray:
    """The object starts of the run's own evaluation scenes 0..trials-1 (for the crosses on the plot)."""
    starts = []
    for k in range(trials):
        env.reset(seed=eval_scene_seed(k))
        starts.append(env.scene_state().obj_init[:2])
    return np.array(starts)


def plot(cells: list[dict], evals: np.ndarray, title: str, out: str) -> None:
    fig, ax = plt.subplots(figsize=(5.2, 4.6))
    xy = np.array([(c["x"], c["y"]) for c in cells])
    ok = np.array([c["success"] for c in cells])
    stage = np.array([c["max_stage"] for c in cells])
    sc = ax.scatter(xy[~ok, 1], xy[~ok, 0], c=stage[~ok], cmap="autumn", vmin=0, vmax=4, s=260, marker="s",
                    label="failed (colour: highest stage)")
    ax.scatter(xy[ok, 1], xy[ok, 0], c="tab:green", s=260, marker="s", label="succeeded")
    ax.scatter(evals[:, 1], evals[:, 0], c="k", marker="x", s=30, label="evaluation scenes' starts")
    fig.colorbar(sc, ax=ax, label="highest stage reached (failed cells)")
    ax.set(xlabel="object start y (m)", ylabel="object start x (m)", title=title)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("source", help="training run directory (with latest.json), or a BC export (*.rec)")
    ap.add_argument("--bc", action="store_true", help="a run: act with its BC policy alone instead of the agent")
    ap.add_argument("--task", default="pick_insert", help="a BC export's task (a run knows its own)")
    ap.add_argument("--profile", default="real", help="a BC export's sim profile (a run uses its own)")
    ap.add_argument("--n", type=int, default=6, help="grid cells per side (n² episodes)")
    ap.add_argument("--out", help="draw the grid into this PNG")
    ap.add_argument("--json", help="write the cells to this file")
    args = ap.parse_args()
    torch.set_num_threads(1)
    act, env = policy_and_env(args.source, args.bc, args.task, args.profile)
    cells, evals = probe_grid(act, env, args.n)
    print(f"{sum(c['success'] for c in cells)} of {len(cells)} cells succeeded")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(cells, f, indent=1, default=lambda x: x.item() if isinstance(x, np.generic) else str(x))
    if args.out:
        name = "/".join(Path(args.source).parts[-2:])
        policy = "a BC export" if args.source.endswith(".rec") else "its BC alone" if args.bc else "the agent"
        plot(cells, evals, f"{name}: {policy}", args.out)


if __name__ == "__main__":
    main()
