"""Trace a pick_insert BC policy next to the scripted expert (issue #4 probe): every ``--every`` steps of the first
``--episodes`` held-out evaluation scenes, the toast-minus-TCP offset (m), the toast-minus-slot-goal offset (m),
the toast's orientation (quaternion w: 1 upright, 0.71 knocked over), the policy's action and the action the (phased)
expert would command from the same state.

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/insert_trace.py runs/exp/pick_insert/bc_dart128/bc_policy.rec
    MUJOCO_GL=egl .venv/bin/python docs/results/probes/insert_trace.py POLICY --episodes 1 --every 3
    MUJOCO_GL=egl .venv/bin/python docs/results/probes/insert_trace.py POLICY --profile real --scenes 18 --every 1 --steps 25
"""
import argparse

import numpy as np
import torch

from sim_node.env import SimLauncherEnv
from sim_node.expert import ScriptedExpert
from simlauncher.pretrain.evaluate import EvalConfig, eval_actor
from simlauncher.rl.evaluation import eval_scene_seed


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("policy", help="BC export (bc_policy.rec), trained on 128² frames")
    p.add_argument("--episodes", type=int, default=2)
    p.add_argument("--every", type=int, default=5, help="print every N steps")
    p.add_argument("--steps", type=int, default=150, help="steps per episode at most")
    p.add_argument("--profile", default="twin", help="sim profile (name or YAML)")
    p.add_argument("--scenes", type=int, nargs="+", help="evaluation scene indices to trace (default: 0..episodes-1)")
    a = p.parse_args()
    torch.set_num_threads(1)
    act = eval_actor(EvalConfig(policy=a.policy, task="pick_insert"))
    env = SimLauncherEnv("pick_insert", profile=a.profile, image_size=128, render=True, seed=12345)
    for k in a.scenes or range(a.episodes):
        obs, _ = env.reset(seed=eval_scene_seed(k, 12345))
        expert, goal = ScriptedExpert("pick_insert"), env.logic.goal()
        for t in range(a.steps):
            s = env.scene_state()
            a_exp, a_bc = expert.act(env), act(obs)
            if t % a.every == 0:
                print(k, t, "obj-tcp", np.round(s.obj_pos - s.tcp, 3), "obj-goal", np.round(s.obj_pos - goal, 3),
                      "obj_qw", round(float(s.obj_quat[0]), 2), "a", np.round(a_bc, 2), "exp", np.round(a_exp, 2))
            obs, _, term, trunc, _ = env.step(np.asarray(a_bc, np.float32))
            if term or trunc:
                break


if __name__ == "__main__":
    main()
