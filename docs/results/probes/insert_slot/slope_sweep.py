"""How the funnel_slot expert's cone slope was chosen (nineteenth round, issue 9): its success and mean episode
length per slope on 30 scenes outside the evaluation set (seeds 90000 + k).

    .venv/bin/python docs/results/probes/insert_slot/slope_sweep.py --profile real --slopes 2 3 5
"""
import argparse

import numpy as np

import sim_node.expert as expert
from sim_node.env import SimLauncherEnv

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("--profile", default="real")
p.add_argument("--slopes", type=float, nargs="+", default=[2.0, 3.0, 5.0])
p.add_argument("--episodes", type=int, default=30)
a = p.parse_args()
env = SimLauncherEnv("pick_insert", profile=a.profile, render=False, seed=12345)
for slope in a.slopes:
    expert.SLOT_FUNNEL_SLOPE = slope  # read at every step by ScriptedExpert._slot_funnel
    runs = [expert.run_episode(env, expert.ScriptedExpert("pick_insert", approach="funnel_slot"), seed=90000 + k)
            for k in range(a.episodes)]
    print(f"{a.profile} slope {slope:g}: {sum(r[0] for r in runs)} of {a.episodes} inserted, "
          f"{np.mean([r[1] for r in runs]):.1f} steps on average", flush=True)
