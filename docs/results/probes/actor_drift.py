"""How far a training run's RL actor has moved from the BC policy, and what its critics think of that.

    MUJOCO_GL=egl .venv/bin/python docs/results/probes/actor_drift.py runs/probe4/d8_anchor10_online

Loads the run's latest checkpoint (config, agent, online buffer) and, on up to 512 states of each buffer
(R, D_sim, D_real), prints per action dimension the mean |tanh μ(s) − a_bc(s)|, the mean |action| of
both, and the ensemble-reduced Q of the actor's mean action, the BC action and the stored action.
Used for the dex_grasp actor probes (docs/rl.md "Fourth round", "Twelfth round").
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch

from simlauncher.rl.train_loop import load_checkpointed_run


@torch.no_grad()
def buffer_samples(run, samples: int):
    """Per non-empty buffer (R, D_sim, D_real): (name, buffer, row indices, states, actor mean action, BC action,
    stored action), on up to ``samples`` rows drawn with a fixed seed. Shared with crr_filter.py."""
    agent = run.agent
    for name in ("online", "sim", "real"):
        buf = run.buffers.get(name)
        if buf is None or len(buf) == 0:
            continue
        idx = np.random.default_rng(0).choice(len(buf), min(len(buf), samples), replace=False)
        s = torch.as_tensor(buf.state[idx]).float()  # buffers store features as float16
        mu, _ = agent.policy(s, deterministic=True)  # the deterministic RL action (free or residual actor)
        a_bc = run.bc.act_tensor(s)[:, : agent.ac]
        yield name, buf, idx, s, mu, a_bc, torch.as_tensor(buf.action[idx])[:, : agent.ac]


@torch.no_grad()
def report(run, samples: int = 512) -> None:
    agent = run.agent
    for name, buf, _, s, mu, a_bc, a_data in buffer_samples(run, samples):
        q = {k: agent._reduce(agent.critic(s, a)).mean().item() for k, a in (("mu", mu), ("bc", a_bc), ("data", a_data))}
        win = (agent._reduce(agent.critic(s, mu)) > agent._reduce(agent.critic(s, a_bc))).float().mean().item()
        print(f"{name} ({len(buf)} rows)")
        print("  |mu - a_bc| per dim:", np.round((mu - a_bc).abs().mean(0).numpy(), 3))
        print("  |mu| per dim:       ", np.round(mu.abs().mean(0).numpy(), 2))
        print("  |a_bc| per dim:     ", np.round(a_bc.abs().mean(0).numpy(), 2))
        print(f"  Q(mu) {q['mu']:.3f}  Q(a_bc) {q['bc']:.3f}  Q(stored) {q['data']:.3f}  Q(mu) > Q(a_bc) on {win:.0%}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    report(load_checkpointed_run(Path(sys.argv[1])))
