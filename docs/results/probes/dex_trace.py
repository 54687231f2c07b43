"""One evaluation trial of a trained run, step by step (issue #9 probe, twenty-seventh round): which proposal acted
(the BC's action or the RL actor's), how high the can is above its start, how many hand parts touch it, whether it
still touches the table, the TCP height, the can's xy offset from the TCP, and the arm command.

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/dex_trace.py RUN SCENE [SCENE ...] [--every 4]

SCENE k is the run's k-th evaluation scene (the ones ``failure_stages.py`` numbers). Between two printed steps,
the change of the xy offset over the printed interval (0.1 s per step) gives the can's speed.
"""
import argparse

import numpy as np

from failure_stages import run_policy
from simlauncher.rl.evaluation import eval_scene_seed
from simlauncher.rl.train_loop import obs_to_state


def trace(run, env, scene: int, every: int) -> None:
    obs, _ = env.reset(seed=eval_scene_seed(scene))
    print(f"scene {scene}: object at xy {np.round(env.scene_state().obj_init[:2], 3)}")
    t, done = 0, False
    while not done:
        state = obs_to_state(obs, run.ext)
        action = run.eval_proposal.propose(state, run.env_step, deterministic=True).action
        source = "bc" if np.allclose(action, run.bc.act(state[None])[0], atol=1e-5) else "rl"
        obs, _, term, trunc, info = env.step(action)
        t, done = t + 1, term or trunc
        s = env.scene_state()
        if t % every == 0 or done:
            print(f"  t{t:3d} {source} lift {100 * (s.obj_pos[2] - s.obj_init[2]):6.1f} cm  hand {s.contacts['hand']} "
                  f"table {int(s.contacts['obj_table'])}  tcp z {s.tcp[2]:.3f}  obj-tcp xy {np.round(s.obj_pos[:2] - s.tcp[:2], 3)}"
                  f"  arm {np.round(action[:3], 2)}  success {bool(info.get('success', False))}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="training run directory (with latest.json)")
    ap.add_argument("scenes", nargs="+", type=int, help="evaluation scene indices")
    ap.add_argument("--every", type=int, default=4, help="print every N-th step (and the last)")
    args = ap.parse_args()
    run, _, env = run_policy(args.run, bc=False)
    for k in args.scenes:
        trace(run, env, k, args.every)


if __name__ == "__main__":
    main()
