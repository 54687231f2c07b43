"""Where a trained agent's evaluation trials fail: the dense-reward stage each one reached (issue #9 probe).

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/failure_stages.py RUN [RUN ...] [--trials 20] [--bc]

For each run directory, loads its latest checkpoint and replays the run's own evaluation trials (same scenes,
deterministic acting; ``--bc``: the BC policy alone through the same observation path). Per trial it records,
from the simulator's privileged state, the highest stage of ``TaskLogic.stage`` reached (pick_place: 0 reach/
close, 1 lift, 2 carry above the plate, 3 lower, 4 release on it), how often the object was grasped (a regrasp
means it was dropped), the step of the first grasp, whether the episode ended with the object held, and (gripper
tasks) how high the TCP was above the object at the first "close" command (an early close: docs/rl.md, "Seventh
round").
Prints one line per trial and a summary of the failures by stage; ``--json F`` writes both.
"""
from __future__ import annotations

import argparse
import json
from collections import Counter

import numpy as np

from simlauncher.rl.evaluation import EVAL_SEED, eval_scene_seed
from simlauncher.rl.train_loop import load_checkpointed_run, obs_to_state

EARLY_CLOSE_CM = 5.0
"""A first "close" with the TCP more than this above the object centre is counted as an early close (the banana is
3.6 cm wide; the fingers close in ~2 steps)."""


def closed_early(rec: dict) -> bool:
    return (rec["first_close_height_cm"] or 0) > EARLY_CLOSE_CM


def trace_trial(env, act, seed: int, options: dict | None = None) -> dict:
    """One evaluation episode with its stage trace (``options``: the env's reset options)."""
    obs, _ = env.reset(seed=seed, options=options)
    rec = {"seed": seed, "max_stage": 0, "grasps": 0, "first_grasp_step": None, "first_close_height_cm": None, "steps": 0}
    gripper = env.logic.name != "dex_grasp"
    held, done, info, term = False, False, {}, False
    while not done:
        a = act(obs)
        if gripper and rec["first_close_height_cm"] is None and a[-1] < -0.5:
            s = env.scene_state()
            rec["first_close_height_cm"] = round(float(s.tcp[2] - s.obj_pos[2]) * 100, 1)
        obs, _, term, trunc, info = env.step(a)
        rec["steps"] += 1
        s = env.scene_state()
        now_held = env.logic.grasped(s)
        if now_held and not held:
            rec["grasps"] += 1
            rec["first_grasp_step"] = rec["first_grasp_step"] or rec["steps"]
        held = now_held
        rec["max_stage"] = max(rec["max_stage"], int(env.logic.stage(s)[0]))
        done = term or trunc
    rec["success"] = bool(info.get("success", term))
    rec["held_at_end"] = held
    return rec


def run_policy(path: str, bc: bool):
    """A training run's latest checkpoint, its deterministic ``act(obs)`` (the agent, or with ``bc`` its BC policy
    through the same observation path) and its evaluation env."""
    run = load_checkpointed_run(path)
    act = (lambda obs: run.bc.act(obs_to_state(obs, run.ext)[None])[0]) if bc else run.eval_act
    return run, act, run.env_factory(EVAL_SEED)


def probe_run(path: str, trials: int, bc: bool) -> dict:
    run, act, env = run_policy(path, bc)
    recs = [trace_trial(env, act, eval_scene_seed(k)) for k in range(trials)]
    if hasattr(env, "close"):
        env.close()
    fails = [r for r in recs if not r["success"]]
    summary = {"run": path, "policy": "bc" if bc else "agent", "env_step": run.env_step,
               "successes": len(recs) - len(fails), "trials": trials,
               "failures_by_max_stage": dict(sorted(Counter(r["max_stage"] for r in fails).items())),
               "failures_with_regrasp": sum(r["grasps"] > 1 for r in fails),
               "failures_never_grasped": sum(r["grasps"] == 0 for r in fails),
               "failures_held_at_end": sum(r["held_at_end"] for r in fails),
               "failures_early_close": sum(map(closed_early, fails)),
               "successes_early_close": sum(closed_early(r) for r in recs if r["success"])}
    return {"summary": summary, "trials": recs}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="training run directories (with latest.json)")
    ap.add_argument("--trials", type=int, default=20, help="evaluation trials per run (the run's scenes 0..N-1)")
    ap.add_argument("--bc", action="store_true", help="act with the run's BC policy alone instead of the agent")
    ap.add_argument("--json", help="write every run's trials and summary to this file")
    args = ap.parse_args()
    out = []
    for path in args.runs:
        res = probe_run(path, args.trials, args.bc)
        for r in res["trials"]:
            print(f"  seed {r['seed']}: success {int(r['success'])} stage {r['max_stage']} grasps {r['grasps']} "
                  f"first grasp {r['first_grasp_step']} first close at {r['first_close_height_cm']} cm held at end {int(r['held_at_end'])} steps {r['steps']}")
        print(json.dumps(res["summary"]), flush=True)
        out.append(res)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1, default=lambda x: x.item() if isinstance(x, np.generic) else str(x))


if __name__ == "__main__":
    main()
