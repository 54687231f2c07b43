"""Finger widths at which a PPO state policy's steps count as grasped on pick_place, with the pre-f7fc5b6 grasp
rule (no width test), in the 2 ms env that 8cf2c15's run trained in (docs/results.md, "Rerun with the current code").

    PYTHONPATH=. .venv/bin/python docs/results/probes/grasp_widths.py runs/pre3/pp_state_8cf2c15/checkpoints/ckpt_000061440.rec stoch 16
    PYTHONPATH=. .venv/bin/python docs/results/probes/grasp_widths.py runs/pre3/pp_state_8cf2c15 det 10

Arguments: a state-policy run dir or checkpoint, 'det' or 'stoch' (the policy mean or sampled actions, as in
training), episodes (seeds 1000 + k; torch seeded with 0, so 'stoch' repeats). Prints the success count, the grasped steps by width (<= 0, 0-1 cm, > 1 cm),
each episode's width at its first grasp, and width quantiles.
"""
import sys

import numpy as np
import torch

import sim_node.tasks
from ppo_physics import env_2ms  # this directory
from simlauncher.pretrain.state_train import load_state_policy


def main(policy_path: str, mode: str, episodes: int) -> None:
    sim_node.tasks.GRASP_MIN_WIDTH = float("-inf")  # the pre-f7fc5b6 rule, as ppo_physics.env_no_width_rule
    torch.manual_seed(0)  # the sampled actions ('stoch') are drawn with torch's global generator
    policy, deterministic = load_state_policy(policy_path), mode == "det"
    env = env_2ms("pick_place", render=False, seed=0)
    widths, successes, first = [], 0, []
    for ep in range(episodes):
        obs, _ = env.reset(seed=1000 + ep)
        first_width, info = None, {}
        for _ in range(env.task_spec.max_episode_steps):
            obs, _r, term, trunc, info = env.step(policy.act(obs, deterministic))
            s = env.scene_state()
            if env.logic.grasped(s):
                widths.append(float(s.grip[0]))
                first_width = float(s.grip[0]) if first_width is None else first_width
            if term or trunc:
                break
        successes += bool(info.get("success"))
        first.append(first_width)
    w = np.array(widths)
    print(f"episodes {episodes} success {successes} grasped steps {len(w)} w<=0: {int((w <= 0).sum())} "
          f"0<w<=1cm: {int(((w > 0) & (w <= 0.01)).sum())} >1cm: {int((w > 0.01).sum())}")
    print("first-grasp widths", [None if x is None else round(x, 4) for x in first])
    print("width quantiles", np.quantile(w, [0, .1, .5, .9, 1]).round(4) if len(w) else None)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]))
