"""Where a trained agent's evaluation trials fail: the dense-reward stage each one reached (issue #9 probe).

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/failure_stages.py RUN [RUN ...] [--trials 20] [--bc]

For each run directory, loads its latest checkpoint and replays the run's own evaluation trials (same scenes,
deterministic acting; ``--bc``: the BC policy alone through the same observation path). Per trial it records,
from the simulator's privileged state, the highest stage of ``TaskLogic.stage`` reached (pick_place: 0 reach/
close, 1 lift, 2 carry above the plate, 3 lower, 4 release on it), how often the object was grasped (a regrasp
means it was dropped), the step of the first grasp, whether the episode ended with the object held, and (gripper
tasks) how high the TCP was above the object at the first "close" command (an early close: docs/rl.md, "Seventh
round"), and how far the object's centre got below where it started (more than ``OFF_TABLE_CM``: it left the
table).
Prints one line per trial and a summary of the failures by stage; ``--json F`` writes both.

    .venv/bin/python docs/results/probes/failure_stages.py --grid F.json [F.json ...]

prints the trials of every run in those files side by side, one row per evaluation scene ("ok/L": success in L
steps; "F<stage>/L": failed after L steps, stage reached; fewer than the time limit's steps is an episode the env
ended early, e.g. a simulator divergence; "/off": the object left the table), so it shows whether different runs
fail on the same scenes.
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


OFF_TABLE_CM = 5.0
"""An object whose centre got more than this below its start left the table (a can lying on its side is 2.7 cm
lower, the banana cannot get lower on the table at all)."""


def closed_early(rec: dict) -> bool:
    return (rec["first_close_height_cm"] or 0) > EARLY_CLOSE_CM


def trace_trial(env, act, seed: int, options: dict | None = None) -> dict:
    """One evaluation episode with its stage trace (``options``: the env's reset options)."""
    obs, _ = env.reset(seed=seed, options=options)
    rec = {"seed": seed, "max_stage": 0, "grasps": 0, "first_grasp_step": None, "first_close_height_cm": None, "steps": 0,
           "lowest_cm": 0.0}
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
        rec["lowest_cm"] = min(rec["lowest_cm"], round(float(s.obj_pos[2] - s.obj_init[2]) * 100, 1))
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
               "failures_off_table": sum(r["lowest_cm"] < -OFF_TABLE_CM for r in fails),
               "failures_ended_early": sum(r["steps"] < env.spec_.max_episode_steps for r in fails),
               "successes_early_close": sum(closed_early(r) for r in recs if r["success"])}
    return {"summary": summary, "trials": recs}


def scene_grid(results: list[dict]) -> str:
    """The trials of several ``probe_run`` results side by side, one row per evaluation scene."""
    names = [r["summary"]["run"].rstrip("/").split("/")[-1] + (" (bc)" if r["summary"]["policy"] == "bc" else "")
             for r in results]
    width = max(12, *map(len, names))
    lines = ["scene " + " ".join(n.rjust(width) for n in names)]
    for k in range(min(len(r["trials"]) for r in results)):
        cells = [("ok" if t["success"] else f"F{t['max_stage']}") + f"/{t['steps']}"
                 + ("/off" if t.get("lowest_cm", 0.0) < -OFF_TABLE_CM else "")
                 for t in (r["trials"][k] for r in results)]
        lines.append(f"{k:5d} " + " ".join(c.rjust(width) for c in cells))
    lines.append("  won " + " ".join(f"{r['summary']['successes']}/{r['summary']['trials']}".rjust(width) for r in results))
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="*", help="training run directories (with latest.json)")
    ap.add_argument("--grid", nargs="+", metavar="JSON", help="print the trials in these --json files side by side "
                    "(no rollouts)")
    ap.add_argument("--trials", type=int, default=20, help="evaluation trials per run (the run's scenes 0..N-1)")
    ap.add_argument("--bc", action="store_true", help="act with the run's BC policy alone instead of the agent")
    ap.add_argument("--json", help="write every run's trials and summary to this file")
    args = ap.parse_args()
    if args.grid:
        print(scene_grid([res for path in args.grid for res in json.load(open(path))]))
        return
    if not args.runs:
        ap.error("give training run directories, or --grid JSON files")
    out = []
    for path in args.runs:
        res = probe_run(path, args.trials, args.bc)
        for r in res["trials"]:
            print(f"  seed {r['seed']}: success {int(r['success'])} stage {r['max_stage']} grasps {r['grasps']} "
                  f"first grasp {r['first_grasp_step']} first close at {r['first_close_height_cm']} cm held at end {int(r['held_at_end'])} steps {r['steps']} "
                  f"lowest {r['lowest_cm']} cm")
        print(json.dumps(res["summary"]), flush=True)
        out.append(res)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1, default=lambda x: x.item() if isinstance(x, np.generic) else str(x))


if __name__ == "__main__":
    main()
