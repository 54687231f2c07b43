"""Which gripper commands a run's gripper critic prefers over its BC's, and where, on the run's own evaluation trials
(issue #9, thirty-seventh round: why the SAC-episode D_sim's warm start loses trials the expert D_sim's keeps).

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/grip_preferences.py RUN [RUN ...] [--trials 20] [--json F]

Loads each run's latest checkpoint and replays its evaluation trials (deterministic acting, the run's own proposal
margin). At every step, before acting, it records from the simulator's privileged state the task stage
(``TaskLogic.stage``: pick_place 0 reach/close, 1 lift, 2 carry above the plate, 3 lower, 4 release), whether the
object is held and whether the gripper is open, the BC's gripper command, the gripper critic's greedy command (argmax of its ensemble mean, the
command of the RL action) and which action the proposal executed. Per stage (split by held and by open) it prints the
steps, the share where the critic's command differs from the BC's, the commands it prefers there, and the share of
steps whose executed gripper command is not the BC's (the critic's preference acted on); then the same for the failed
trials' steps alone.
"""
from __future__ import annotations

import argparse
import json
from collections import Counter, defaultdict

import numpy as np
import torch

from gripper_agreement import NAMES, commands   # the sibling probe: BC's and critic's gripper commands of states
from simlauncher.nn.heads import gripper_index
from simlauncher.rl.evaluation import EVAL_SEED, eval_scene_seed
from simlauncher.rl.train_loop import load_checkpointed_run, obs_to_state

OPEN_WIDTH_M = 0.06
"""A gripper wider than this counts as open (the Franka hand opens to 0.08 m, closes to 0 on nothing and to about
0.036 m on the banana)."""


def step_record(run, env, obs) -> tuple[dict, np.ndarray]:
    """What the BC, the gripper critic and the proposal choose in the current state; → (record, executed action)."""
    state = obs_to_state(obs, run.ext)
    ac = run.task.continuous_dim
    bc, critic, _ = (int(x[0]) for x in commands(run, state[None]))
    res = run.eval_proposal.propose(state, run.env_step, deterministic=True)
    executed = int(gripper_index(torch.as_tensor(res.action[ac:ac + 1]))[0])
    scene = env.scene_state()
    rec = {"stage": int(env.logic.stage(scene)[0]), "held": bool(env.logic.grasped(scene)),
           "open": bool(scene.grip[0] > OPEN_WIDTH_M), "bc": bc,
           "critic": critic, "executed": executed, "source": res.source}
    return rec, res.action


def trace(run, env, seed: int) -> tuple[list[dict], bool]:
    obs, _ = env.reset(seed=seed)
    steps, done, info, term = [], False, {}, False
    while not done:
        rec, action = step_record(run, env, obs)
        steps.append(rec)
        obs, _, term, trunc, info = env.step(action)
        done = term or trunc
    return steps, bool(info.get("success", term))


def summarise(records: list[dict]) -> list[dict]:
    """Per (stage, held, gripper open): steps, critic ≠ BC share and its preferred commands, executed ≠ BC share,
    RL share."""
    groups = defaultdict(list)
    for r in records:
        groups[(r["stage"], r["held"], r["open"])].append(r)
    rows = []
    for (stage, held, is_open), rs in sorted(groups.items()):
        differ = [r for r in rs if r["critic"] != r["bc"]]
        rows.append({"stage": stage, "held": held, "gripper_open": is_open, "steps": len(rs),
                     "critic_differs": round(len(differ) / len(rs), 3),
                     "critic_prefers": dict(Counter(f"{NAMES[r['critic']]} (BC {NAMES[r['bc']]})" for r in differ)),
                     "executed_not_bc_grip": round(sum(r["executed"] != r["bc"] for r in rs) / len(rs), 3),
                     "rl_action": round(sum(r["source"] == "rl" for r in rs) / len(rs), 3)})
    return rows


def probe(path: str, trials: int) -> dict:
    run = load_checkpointed_run(path)
    env = run.env_factory(EVAL_SEED)
    records, outcomes = [], []
    for k in range(trials):
        steps, success = trace(run, env, eval_scene_seed(k))
        records += [dict(r, trial=k, success=success) for r in steps]
        outcomes.append(success)
    if hasattr(env, "close"):
        env.close()
    return {"run": path, "env_step": run.env_step, "margin": run.agent.cfg.proposal_margin,
            "successes": sum(outcomes), "trials": trials, "by_stage": summarise(records),
            "by_stage_failed_trials": summarise([r for r in records if not r["success"]])}


def print_rows(rows: list[dict], indent: str) -> None:
    for row in rows:
        print(f"{indent}stage {row['stage']} {'held' if row['held'] else 'free'}, gripper "
              f"{'open' if row['gripper_open'] else 'closed'}: {row['steps']} steps, critic ≠ BC on "
              f"{row['critic_differs']:.0%} {row['critic_prefers']}, executed grip ≠ BC's on "
              f"{row['executed_not_bc_grip']:.0%}, RL action on {row['rl_action']:.0%}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="training run directories (with latest.json)")
    ap.add_argument("--trials", type=int, default=20, help="evaluation trials per run (the run's scenes 0..N-1)")
    ap.add_argument("--json", help="write every run's summary to this file")
    args = ap.parse_args()
    out = []
    for path in args.runs:
        res = probe(path, args.trials)
        print(f"{path} @ {res['env_step']} (margin {res['margin']}): {res['successes']}/{res['trials']}")
        print_rows(res["by_stage"], "  ")
        print("  the failed trials' steps alone:")
        print_rows(res["by_stage_failed_trials"], "    ")
        out.append(res)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
