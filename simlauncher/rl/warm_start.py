"""Warm start before the first online step: the RL actor starts as the pre-trained policy, the critics
are fitted to the demo buffers. Both run on data the learner already holds, before any robot time.

Why (docs/rl.md "Cold start"): with a freshly initialised actor, every method that lets it act collapsed
below the BC policy as soon as learning started — the early critic cannot yet tell a_rl from a_bc, so the
proposal coin-flips between a good action and noise at every step. SimLauncher's premise is that the
sim-pre-trained policy *launches* real-world RL; distilling it into the actor makes a_rl ≈ a_bc on the first
step, so exploration perturbs a working policy instead of replacing it, and the offline critic updates give
the bootstrap targets (paper §III-C: target values bootstrapped from sim demos and real BC rollouts) a head
start. The same options apply to every method that has a BC policy (IBRL gets its own human-demo BC).
"""
from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F
from tqdm import tqdm

from simlauncher.rl.buffers import MixedSampler, ReplayBuffer


def offline_fractions(fractions: dict[str, float]) -> dict[str, float]:
    """The method's minibatch mix without the online buffer R, renormalised (R is empty before acting)."""
    demo = {k: f for k, f in fractions.items() if k != "online" and f > 0}
    total = sum(demo.values())
    return {k: f / total for k, f in demo.items()} if total > 0 else {}


def distill_bc_into_actor(agent, states: np.ndarray, steps: int, batch_size: int = 256, lr: float = 1e-3,
                          seed: int = 0, progress: bool = False) -> float:
    """Regress the actor's deterministic action tanh(μ(s)) onto the BC policy's continuous action on
    ``states`` (float[N, D], demo states); the log-σ outputs are left at their initial value. Returns the
    final minibatch MSE. The gripper critic is not touched (it is a Q-function, fitted by the offline
    updates)."""
    if agent.bc is None:
        raise ValueError("distill_bc_into_actor needs the agent's BC policy (method without proposals?)")
    if len(states) == 0:
        raise ValueError("no demo states to distil the BC policy on: load D_sim / D_real first")
    rng = np.random.default_rng(seed)
    opt = torch.optim.Adam(agent.actor.parameters(), lr=lr)  # a separate optimiser: RL's Adam moments start clean
    loss = torch.tensor(float("nan"))
    for _ in tqdm(range(steps), desc="actor ← BC", disable=not progress, leave=False):
        s = torch.as_tensor(states[rng.integers(0, len(states), batch_size)], dtype=torch.float32)
        with torch.no_grad():
            target = agent.bc_continuous(s)
        mean, _ = agent.actor.net(s).chunk(2, dim=-1)
        loss = F.mse_loss(torch.tanh(mean), target)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
    return float(loss.item())


def demo_states(buffers: dict[str, ReplayBuffer], names) -> np.ndarray:
    """All states held by the named demo buffers, stacked (float32[N, D])."""
    parts = [buffers[n].get(np.arange(len(buffers[n])))["state"] for n in names if n in buffers and len(buffers[n])]
    return np.concatenate(parts).astype(np.float32) if parts else np.zeros((0, 0), np.float32)


def offline_updates(agent, buffers: dict[str, ReplayBuffer], fractions: dict[str, float], n: int, batch_size: int,
                    seed: int = 0, progress: bool = False) -> dict[str, float]:
    """``n`` agent updates (critics, gripper critic, actor, temperature) on the demo buffers only."""
    mix = offline_fractions(fractions)
    if not mix:
        raise ValueError("offline updates need demo buffers in the method's mix (this method samples only R)")
    sampler = MixedSampler(buffers, mix, batch_size, seed=seed + 7919)
    if not sampler.ready():
        raise ValueError(f"offline updates: a demo buffer of the mix {sorted(mix)} is empty")
    metrics: dict[str, float] = {}
    for _ in tqdm(range(n), desc="offline updates", disable=not progress, leave=False):
        metrics = agent.update(sampler.sample_utd(1))
    return metrics


def warm_start(agent, buffers: dict[str, ReplayBuffer], fractions: dict[str, float], batch_size: int,
               seed: int = 0, progress: bool = False, log=print) -> dict[str, float]:
    """Apply the agent config's warm start (``actor_bc_init_steps``, ``offline_updates``); returns a summary."""
    cfg, out = agent.cfg, {}
    if agent.residual_scale > 0:
        log(f"warm start: residual actor (scale {agent.residual_scale}) starts at the BC action; no distillation")
    elif cfg.actor_bc_init_steps > 0 and agent.bc is not None:
        states = demo_states(buffers, offline_fractions(fractions) or ("sim", "real"))
        out["actor_bc_mse"] = distill_bc_into_actor(agent, states, cfg.actor_bc_init_steps, batch_size, seed=seed,
                                                    progress=progress)
        log(f"warm start: actor distilled from the BC policy on {len(states)} demo states "
            f"({cfg.actor_bc_init_steps} steps, final MSE {out['actor_bc_mse']:.4f})")
    if cfg.offline_updates > 0:
        m = offline_updates(agent, buffers, fractions, cfg.offline_updates, batch_size, seed, progress)
        out.update({f"offline_{k}": v for k, v in m.items()})
        log(f"warm start: {cfg.offline_updates} offline updates on {sorted(offline_fractions(fractions))} "
            f"(critic loss {m.get('critic_loss', float('nan')):.4f}, q {m.get('q_mean', float('nan')):.3f})")
    return out
