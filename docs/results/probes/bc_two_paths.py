"""The launch BC acting through a training run's agent (proposal margin 100: every step the BC's action, the BC head
on the frozen encoder's features) against the same BC export end to end (`pretrain eval`'s actor), scene by scene.
Issue #9, thirty-fifth round.

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/bc_two_paths.py RUN BC_DIR [--task pick_place] [--trials 20]
        [--json F]

For each evaluation scene (the runs' own, ``eval_scene_seed(k)``) it prints both paths' success and length, and the
largest difference between the two actions for the same observation along the export's own rollout — so a scene
that goes the other way can be told apart from a different policy (float rounding gives ~1e-7).
"""
from __future__ import annotations

import argparse
import json
from dataclasses import replace

import numpy as np

from simlauncher.pretrain.evaluate import EvalConfig, eval_actor
from simlauncher.rl.evaluation import EVAL_SEED, eval_scene_seed, run_trial
from simlauncher.rl.train_loop import load_checkpointed_run


def export_trial_with_gap(env, agent_act, export_act, seed: int) -> tuple[int, int, float]:
    """The export's trial on scene ``seed`` (success, length), and the largest |a_agent − a_export| along it: the
    agent is asked for its action on every observation the export acts on."""
    gap = 0.0

    def act(obs):
        nonlocal gap
        a = export_act(obs)
        gap = max(gap, float(np.abs(agent_act(obs) - a).max()))
        return a
    success, length = run_trial(env, act, seed)
    return success, length, gap


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="a training run directory (with latest.json) whose BC is BC_DIR's export")
    ap.add_argument("bc", help="the BC run directory or export (as `pretrain eval --policy`)")
    ap.add_argument("--task", default="pick_place", help="task id")
    ap.add_argument("--trials", type=int, default=20, help="evaluation scenes")
    ap.add_argument("--json", help="write the per-scene rows to this file")
    args = ap.parse_args()
    run = load_checkpointed_run(args.run)
    run.agent.cfg = replace(run.agent.cfg, proposal_margin=100.0)   # the BC's action at every step
    env = run.env_factory(EVAL_SEED)
    export_act = eval_actor(EvalConfig(policy=args.bc, task=args.task, profile="real", image_size=env.image_size))
    rows = []
    for k in range(args.trials):
        seed = eval_scene_seed(k)
        (sa, na), (sb, nb, gap) = run_trial(env, run.eval_act, seed), export_trial_with_gap(env, run.eval_act, export_act, seed)
        rows.append({"scene": k, "agent": [sa, na], "export": [sb, nb], "max_action_gap": gap})
        print(f"scene {k}: agent {'success' if sa else 'failure'} in {na}, export {'success' if sb else 'failure'} "
              f"in {nb}, largest action gap {rows[-1]['max_action_gap']:.1e}", flush=True)
    print(f"agent {sum(r['agent'][0] for r in rows)}/{args.trials}, export {sum(r['export'][0] for r in rows)}/"
          f"{args.trials}, scenes that differ in outcome or length: {sum(r['agent'] != r['export'] for r in rows)}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
