"""Issue #9's goal, task by task, over the best recipe found for each (README "Where each task stands"), from the
committed evaluation CSVs: the Table I analog (the step by which every SimLauncher seed has had a 100 % checkpoint,
and each method's success there), success at 15 000 env steps and averaged over 3000-15 000 (mean ± std over the
seeds that reached 15 000; 20 evaluation trials per checkpoint), and three panels per task: the evaluation curves
against env steps, and the training episodes' running success and running length (latest 20) against robot minutes.

    .venv/bin/python docs/results/best_recipes.py --out docs/results/best_recipes.png

Which runs feed each row, and the round of docs/results.md that made them, is ``RECIPES`` below. Runs that
stopped before 15 000 are listed and left out of the numbers.
"""
import argparse
import functools
from dataclasses import dataclass
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from simlauncher.experiments.analysis import on_grid, robot_seconds
from simlauncher.rl.train_log import common_steps, eval_success, first_full_success, read_csv

HERE = Path(__file__).parent
BUDGET = 15_000      # env steps: issue #9's goal, 25 robot-minutes at 10 Hz
WINDOW_FROM = 3000   # the averaging window's start used throughout docs/results.md
GOAL = 95.0          # % evaluation success the goal asks of SimLauncher


@dataclass(frozen=True)
class Recipe:
    """The runs behind one task's row."""
    recipe: str                      # the agent settings, as `simlauncher train --agent` takes them
    rounds: str                      # where docs/results.md describes the runs
    bc_alone: float                  # % success of the launch sim-BC alone on the same 20 evaluation scenes
    runs: dict[str, tuple[str, ...]]  # method → its seeds' evals.csv, relative to this folder
    note: str = ""                   # what the CSVs do not hold, said in the task's row


_PP, _DEX, _INS = "probes/launch_selection", "probes/dex_residual", "probes/insert_rl20"
IBRL_PENALTY = "IBRL with the gripper penalty (gripper_cql_weight=0.5, thirty-eighth round)"
RECIPES = {
    "pick_place": Recipe(
        "proposal_margin=0.02, launch BC chosen by its D_real yield", "fourteenth and twenty-second rounds", 95.0,
        {"SimLauncher": tuple(f"{_PP}/sl_launch_s1_margin002_seed{s}.evals.csv" for s in range(3)),
         "SimLauncher with the gripper penalty (gripper_cql_weight=0.5, thirty-seventh round)": tuple(
             f"{_PP}/sl_gcql05_seed{s}.evals.csv" for s in range(3)),
         "IBRL": tuple(f"{_PP}/ibrl_enc_s1_margin002_seed{s}.evals.csv" for s in range(3)),
         IBRL_PENALTY: tuple(f"{_PP}/round38_ibrl_place_gcql05_seed{s}.evals.csv" for s in range(3)),
         "RLPD": tuple(f"{_PP}/rlpd_enc_s1_seed{s}.evals.csv" for s in range(3)),
         "RLPD on the shipped BC's encoder (fifth round)": tuple(
             f"reduced_cpu_15k/{g}/pick_place/rlpd/seed{s}/evals.csv"
             for g, s in (("main", 0), ("baseline_seeds", 1), ("baseline_seeds", 2)))},
        "SimLauncher seed 2, IBRL seeds 1-2 and RLPD on the same encoder ran on rebuilt inputs that reproduce every "
        "recorded check (twenty-second round; RLPD seed 2: twenty-third)"),
    "pick_insert": Recipe(
        "proposal_margin=0.02 gripper_cql_weight=0.5, BC on latency-1 twin demos", "nineteenth to twenty-first rounds",
        90.0,
        # seed 0: the uninterrupted run (twenty-ninth and thirty-third rounds repeat it row for row); the twentieth
        # round's own CSV was resumed from its 12 500 checkpoint and differs from there (90 against 85 % at 15 000)
        {"SimLauncher": (f"{_INS}/round29_sl_slot_margin002_gcql05_rerun.evals.csv",
                         *(f"{_INS}/sl_slot_margin002_gcql05{s}.evals.csv" for s in ("_s1", "_s2"))),
         "SimLauncher without the gripper penalty": tuple(f"{_INS}/sl_slot_margin002{s}.evals.csv"
                                                          for s in ("", "_s1", "_s2")),
         "SimLauncher with the actor learning from update 1000 (fortieth round)": tuple(
             f"{_INS}/round40_sl_slot_margin002_gcql05_actor1000{s}.evals.csv" for s in ("", "_s1", "_s2")),
         "IBRL": tuple(f"{_INS}/ibrl_slot_margin002{s}.evals.csv" for s in ("", "_s1", "_s2")),
         IBRL_PENALTY: tuple(f"{_INS}/round38_ibrl_insert_gcql05_seed{s}.evals.csv" for s in range(3)),
         "RLPD": tuple(f"{_INS}/rlpd_slot{s}.evals.csv" for s in ("", "_s1", "_s2"))},
        "IBRL runs with the margin, and with the gripper penalty in its own row; IBRL seed 1 was resumed at 2000 (twenty-first round)"),
    "dex_grasp": Recipe(
        "actor_residual_scale=0.05 actor_update_after=1000", "seventeenth round (IBRL, RLPD: sixteenth and twenty-third)",
        80.0,
        {"SimLauncher": tuple(f"{_DEX}/sl_dex_res005{s}.evals.csv" for s in ("", "_s1", "_s2")),
         "SimLauncher with the frozen distilled actor": (
             "probes/dex_selection/sl_dex_nomargin.evals.csv",
             *(f"{_DEX}/sl_dex_nomargin{s}.evals.csv" for s in ("_s1", "_s2"))),
         # seed 2 of IBRL and seeds 1-2 of RLPD on these (AVX-512-built) inputs: thirty-second and thirty-third rounds
         "IBRL": ("probes/dex_selection/ibrl_dex_margin002.evals.csv", "probes/dex_selection/ibrl_dex_margin002_s1.evals.csv",
                  "probes/dex_selection/round32_ibrl_dex_margin002_s2_avx512.evals.csv"),
         "RLPD": ("probes/dex_selection/rlpd_dex.evals.csv", "probes/dex_selection/round32_rlpd_dex_s1_avx512.evals.csv",
                  "probes/dex_selection/round33_rlpd_dex_s2_avx512.evals.csv")},
        "inputs built with AVX-512 convolution kernels (repeat with DNNL_MAX_CPU_ISA=AVX512_CORE; the thirty-second "
        "round ran IBRL seed 2 and RLPD seed 1 on them, the thirty-third RLPD seed 2)"),
    # The same recipe and baselines on the inputs rebuilt with AVX2 convolution kernels (twenty-third round on).
    "dex_grasp, rebuilt inputs": Recipe(
        "actor_residual_scale=0.05 actor_update_after=1000",
        "twenty-sixth to twenty-ninth rounds; built with AVX2 convolution kernels, the encoder's default since the "
        "thirty-second round", 75.0,
        {"SimLauncher": tuple(f"ros_recipe/dex_grasp/inprocess_rebuilt{s}.evals.csv" for s in ("", "_s1", "_s2")),
         "SimLauncher with the frozen distilled actor": tuple(
             f"probes/dex_selection/round27_sl_frozen_rebuilt_s{s}.evals.csv" for s in range(3)),
         "SimLauncher with γ 0.99 (twenty-eighth round)": tuple(
             f"probes/dex_selection/round28_sl_res005_g0.99_s{s}.evals.csv" for s in range(3)),
         "SimLauncher with the frozen actor and γ 0.99 (twenty-ninth round)": tuple(
             f"probes/dex_selection/round29_sl_frozen_rebuilt_g0.99_s{s}.evals.csv" for s in range(3)),
         "IBRL": (*(f"probes/dex_selection/round27_ibrl_rebuilt_s{s}.evals.csv" for s in (0, 1)),
                  "probes/dex_selection/ibrl_dex_margin002_s2.evals.csv"),
         "IBRL with γ 0.99 (twenty-eighth and twenty-ninth rounds)": (
             *(f"probes/dex_selection/round28_ibrl_rebuilt_g0.99_s{s}.evals.csv" for s in (0, 1)),
             "probes/dex_selection/round29_ibrl_rebuilt_g0.99_s2.evals.csv"),
         "RLPD": tuple(f"probes/dex_selection/rlpd_dex_s{s}.evals.csv" for s in (1, 2))},
        "the launch selection rerun on them picks the same candidate and D_real (twenty-seventh round); RLPD has the "
        "two seeds that ran on the rebuilt encoder"),
}


@dataclass(frozen=True)
class MethodCurves:
    """One method's curves over its seeds: the seeds that reached the budget (pooled at their common steps) and
    those that stopped before it (drawn, not counted), with the complete seeds' training episodes."""
    done: list[dict[int, float]]      # per complete seed: env step → % success
    stopped: list[dict[int, float]]
    steps: list[int]                  # the complete seeds' common steps
    success: np.ndarray               # [seed, step] % success at those steps
    episodes: list[list[dict]]        # per complete seed: the rows of the episodes.csv beside its evals.csv

    @classmethod
    @functools.cache   # the figure and both tables ask for the same runs; each CSV is read once
    def read(cls, paths: tuple[str, ...]) -> "MethodCurves":
        curves = [eval_success(HERE / p) for p in paths]
        complete = [max(c, default=-1) >= BUDGET for c in curves]
        done = [c for c, ok in zip(curves, complete) if ok]
        stopped = [c for c, ok in zip(curves, complete) if not ok]
        episodes = [read_csv(HERE / p.replace("evals.csv", "episodes.csv")) for p, ok in zip(paths, complete) if ok]
        if not done:
            return cls(done, stopped, [], np.zeros((0, 0)), episodes)
        steps, success = common_steps(done)
        return cls(done, stopped, steps, np.array(success), episodes)

    def firsts(self) -> list[int | None]:
        """Each complete seed's first step at 100 %."""
        return [first_full_success(c) for c in self.done]

    def at(self, step: int) -> np.ndarray:
        return self.success[:, self.steps.index(step)]


def mean_std(values) -> str:
    return f"{np.mean(values):.1f} ± {np.std(values):.1f} %" if len(values) > 1 else f"{values[0]:.1f} %"


def task_rows(task: str, recipe: Recipe) -> list[str]:
    methods = {m: MethodCurves.read(p) for m, p in recipe.runs.items()}
    sl_firsts = methods["SimLauncher"].firsts()
    by_step = None if None in sl_firsts else max(sl_firsts)   # every SimLauncher seed has had a 100 % checkpoint
    rows = []
    for method, c in methods.items():
        if not c.done:
            rows.append(f"| {task} | {method} | 0 (stopped: {len(c.stopped)}) | – | – | – | – |")
            continue
        firsts = " / ".join(str(f) for f in c.firsts()).replace("None", "never")
        at_t = mean_std(c.at(by_step)) if by_step is not None else "–"
        window = c.success[:, np.array(c.steps) >= WINDOW_FROM].mean(1)
        n = f"{len(c.done)}" + (f" (+{len(c.stopped)} stopped, left out)" if c.stopped else "")
        rows.append(f"| {task} | {method} | {n} | {firsts} | {at_t} | {mean_std(c.at(BUDGET))} | {mean_std(window)} |")
    t = "never" if by_step is None else str(by_step)
    note = f"; {recipe.note}" if recipe.note else ""
    return [f"| **{task}** (launch BC alone {recipe.bc_alone:.0f} %; `{recipe.recipe}`; {recipe.rounds}{note}) "
            f"| | | | step {t} | | |"] + rows


# One colour per method in every panel (the variants after the three methods get their own).
COLOURS = {"SimLauncher": "C0", "IBRL": "C1", "RLPD": "C2",
           "SimLauncher without the gripper penalty": "C9",
           "SimLauncher with the gripper penalty (gripper_cql_weight=0.5, thirty-seventh round)": "C9",
           IBRL_PENALTY: "peru",
           "RLPD on the shipped BC's encoder (fifth round)": "C3",
           "SimLauncher with the frozen distilled actor": "C4",
           "SimLauncher with the actor learning from update 1000 (fortieth round)": "C4",
           "SimLauncher with γ 0.99 (twenty-eighth round)": "C6",
           "SimLauncher with the frozen actor and γ 0.99 (twenty-ninth round)": "C5",
           "IBRL with γ 0.99 (twenty-eighth and twenty-ninth rounds)": "C8"}
RESET_S, CONTROL_HZ = 10.0, 10.0   # robot clock: 10 Hz control plus an assumed 10 s reset per episode (suite default)


def plot_evals(ax, recipe: Recipe) -> None:
    for method, paths in recipe.runs.items():
        c = MethodCurves.read(paths)
        if not c.done:
            continue
        n, colour = len(c.done), COLOURS.get(method)
        ax.plot(c.steps, c.success.mean(0), marker="o", ms=3, color=colour,
                label=f"{method} ({n} seed{'s' if n > 1 else ''})")
        if n > 1:
            ax.fill_between(c.steps, c.success.min(0), c.success.max(0), color=colour, alpha=0.15)
        for curve in c.stopped:   # thin and dashed: what a stopped seed reached, outside the numbers
            ax.plot(list(curve), list(curve.values()), ls="--", lw=0.8, color=colour, alpha=0.6)
    ax.axhline(recipe.bc_alone, ls="--", lw=1, color="C7", label=f"launch BC alone ({recipe.bc_alone:.0f} %)")
    ax.axhline(GOAL, ls=":", lw=1, color="k", label=f"goal ({GOAL:.0f} %)")
    ax.set(xlabel="env steps (10 Hz)", ylim=(0, 102))


def plot_training(ax, recipe: Recipe, key: str = "success_rate", scale: float = 100.0) -> None:
    """A running statistic of the training episodes (latest 20; ``key`` of episodes.csv, times ``scale``) against
    robot minutes, mean and min–max over seeds."""
    for method, paths in recipe.runs.items():
        per_seed = MethodCurves.read(paths).episodes
        if not per_seed:
            continue
        last = max(robot_seconds(rows, CONTROL_HZ, RESET_S)[-1] for rows in per_seed)
        grid = np.linspace(0, last, 300)
        vals = np.stack([on_grid(robot_seconds(r, CONTROL_HZ, RESET_S), [x[key] for x in r], grid)
                         for r in per_seed]) * scale
        every = ~np.isnan(vals).any(0)   # where every seed has finished an episode
        ax.plot(grid[every] / 60, vals[:, every].mean(0), color=COLOURS.get(method), lw=1.2, label=method)
        if len(per_seed) > 1:
            ax.fill_between(grid[every] / 60, vals[:, every].min(0), vals[:, every].max(0),
                            color=COLOURS.get(method), alpha=0.15)
    ax.set(xlabel=f"robot minutes (10 Hz + {RESET_S:.0f} s reset per episode)")


def training_rows(task: str, recipe: Recipe) -> list[str]:
    """The training episodes per method: all successes, the last 20, and the robot minutes the 15 000 steps took."""
    rows = []
    for method, paths in recipe.runs.items():
        per_seed = MethodCurves.read(paths).episodes
        if not per_seed:
            continue
        share = [100 * np.mean([r["success"] for r in rows]) for rows in per_seed]
        last = [100 * rows[-1]["success_rate"] for rows in per_seed]
        length = [rows[-1]["mean_length"] for rows in per_seed]
        minutes = [robot_seconds(rows, CONTROL_HZ, RESET_S)[-1] / 60 for rows in per_seed]
        rows.append(f"| {task} | {method} | {np.mean([len(r) for r in per_seed]):.0f} | {mean_std(share)} | "
                    f"{mean_std(last)} | {np.mean(length):.0f} ± {np.std(length):.0f} | "
                    f"{np.mean(minutes):.0f} ± {np.std(minutes):.0f} |")
    return rows


def plot(out: Path) -> None:
    fig, axes = plt.subplots(3, len(RECIPES), figsize=(5 * len(RECIPES), 11.5), sharey="row")
    for col, (task, recipe) in enumerate(RECIPES.items()):
        plot_evals(axes[0, col], recipe)
        plot_training(axes[1, col], recipe)
        plot_training(axes[2, col], recipe, "mean_length", 1.0)
        axes[1, col].set_ylim(0, 102)
        axes[0, col].set_title(task)
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
        # Below the column, not over its curves: the rebuilt dex_grasp panel has seven of them.
        handles, labels = axes[0, col].get_legend_handles_labels()
        axes[2, col].legend(handles, labels, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    axes[0, 0].set_ylabel("evaluation success % (20 trials)")
    axes[1, 0].set_ylabel("training episodes: running success %\n(latest 20, exploration included)")
    axes[2, 0].set_ylabel("training episodes: running length\n(env steps, latest 20)")
    fig.suptitle("Each task's best recipe in `real`: mean over the seeds that reached 15 000 steps, band min–max, "
                 "dashed: stopped seeds", fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120, bbox_inches="tight")
    print(f"wrote {out}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, help="also draw the three tasks' curves into this PNG")
    args = ap.parse_args()
    print("| task | method | seeds | first 100 % (per seed) | at the step by which every SimLauncher seed has had "
          f"100 % | at {BUDGET} | mean {WINDOW_FROM}–{BUDGET} |")
    print("|---|---|---|---|---|---|---|")
    for task, recipe in RECIPES.items():
        print("\n".join(task_rows(task, recipe)))
    print("\n| task | method | training episodes (mean over seeds) | of them successes | running success of the last 20 "
          f"| length of the last 20 (env steps) | robot minutes for {BUDGET} steps ({CONTROL_HZ:.0f} Hz + {RESET_S:.0f} s per reset) |")
    print("|---|---|---|---|---|---|---|")
    for task, recipe in RECIPES.items():
        print("\n".join(training_rows(task, recipe)))
    if args.out:
        plot(args.out)


if __name__ == "__main__":
    main()
