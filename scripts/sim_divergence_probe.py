"""How often does the physics diverge under a noisy expert? (docs/sim.md, "Physics substep")

    .venv/bin/python scripts/sim_divergence_probe.py --physics-dt 0.002 --episodes 40
    .venv/bin/python scripts/sim_divergence_probe.py --physics-dt 0.001 --episodes 40

The scripted expert acts in the `real` profile with σ = 0.3 Gaussian noise on Δxyz and a random gripper
command on 10 % of the steps (so objects get dropped from height, which is what triggered the divergences);
prints diverged episodes (``info["sim_unstable"]``) and successes. No rendering.

    .venv/bin/python scripts/sim_divergence_probe.py --policy uniform --episodes 100

``--policy uniform`` acts with uniformly random actions in [-1, 1] (gripper in {-1, 0, 1}), a fresh RL actor's
behaviour; ``--policy bangbang`` holds a random corner of the action box (each axis ±1, gripper closed half the
time) for 10 steps at a time, the saturated actions a tanh actor produces once it has learnt something wrong.
RLPD's runs diverge at the object's free joint (docs/results.md, twenty-fourth round).
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")


def main() -> None:
    from sim_node.env import EnvConfig, SimLauncherEnv
    from sim_node.expert import ScriptedExpert

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="pick_place")
    p.add_argument("--profile", default="real")
    p.add_argument("--physics-dt", type=float, default=EnvConfig().physics_dt)
    p.add_argument("--torque-every", type=int, default=EnvConfig().torque_every)
    p.add_argument("--episodes", type=int, default=40)
    p.add_argument("--noise", type=float, default=0.3, help="std of the Gaussian added to the expert's Δxyz")
    p.add_argument("--policy", choices=("noisy_expert", "uniform", "bangbang"), default="noisy_expert",
                   help="noisy_expert: the scripted expert plus noise; uniform: uniformly random actions")
    a = p.parse_args()
    cfg = EnvConfig(physics_dt=a.physics_dt, torque_every=a.torque_every)
    env = SimLauncherEnv(a.task, profile=a.profile, render=False, seed=0, config=cfg)
    rng, diverged, successes, t0 = np.random.default_rng(0), 0, 0, time.time()
    for ep in range(a.episodes):
        env.reset(seed=ep)
        expert = ScriptedExpert(a.task, rng=np.random.default_rng(ep))
        for t in range(env.task_spec.max_episode_steps):
            if a.policy == "bangbang":
                if t % 10 == 0:
                    held = rng.choice([-1.0, 1.0], env.action_space.shape).astype(np.float32)
                    if env.task_spec.has_gripper:
                        held[3] = rng.choice([-1.0, 1.0])
                act = held.copy()
            elif a.policy == "uniform":
                act = rng.uniform(-1, 1, env.action_space.shape).astype(np.float32)
                if env.task_spec.has_gripper:
                    act[3] = rng.integers(-1, 2)
            else:
                act = expert.act(env)
                act[:3] = np.clip(act[:3] + a.noise * rng.standard_normal(3), -1, 1)
                if env.task_spec.has_gripper and rng.random() < 0.1:
                    act[3] = rng.integers(-1, 2)
            _, _, term, trunc, info = env.step(act)
            if info["sim_unstable"]:
                diverged += 1
                break
            if term or trunc:
                successes += int(term)
                break
    print(f"{a.task}/{a.profile} {a.policy} physics_dt={a.physics_dt} torque_every={a.torque_every}: {diverged}/{a.episodes} "
          f"diverged, {successes}/{a.episodes} succeeded ({time.time() - t0:.0f} s)")


if __name__ == "__main__":
    main()
