"""Trace a pick_insert BC policy next to the scripted expert (issue #4 probe): every 5 steps of the first
two held-out evaluation scenes, the toast-minus-TCP offset (m), the policy's action and the action the expert
would command from the same state.

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/insert_trace.py runs/exp/pick_insert/bc_dart128/bc_policy.rec
"""
import sys, numpy as np, torch
sys.path.insert(0, 'docs/results/probes')
torch.set_num_threads(1)
from sim_node.env import SimLauncherEnv
from sim_node.expert import ScriptedExpert
from simlauncher.pretrain.evaluate import EvalConfig, eval_actor
from simlauncher.rl.evaluation import eval_scene_seed
pol = sys.argv[1]
act = eval_actor(EvalConfig(policy=pol, task="pick_insert"))
env = SimLauncherEnv("pick_insert", profile="twin", image_size=128, render=True, seed=12345)
ex = ScriptedExpert("pick_insert")
for k in range(2):
    obs, _ = env.reset(seed=eval_scene_seed(k, 12345)); ex.reset()
    for t in range(80):
        s = env.scene_state(); ae = ex.act(env); a = act(obs)
        if t % 5 == 0:
            print(k, t, "obj-tcp", np.round(s.obj_pos - s.tcp, 3), "a", np.round(a, 2), "exp", np.round(ae, 2))
        obs, _, term, trunc, info = env.step(np.asarray(a, np.float32))
        if term or trunc: break
