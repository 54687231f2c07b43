"""Privileged state-based RL (paper §III-B, following PartManip): PPO on proprio + object state.

Why PPO and not SAC on this budget (2 shared CPU cores, no GPU): the policy input is a ~20-d state, so
each PPO update is a handful of small-MLP minibatch steps over a whole rollout (≈ 0.05 ms of compute per
env step), whereas SAC at update-to-data 1 costs a 256-batch actor + twin-critic step per env step
(≈ 3-5 ms on one thread, more than the MuJoCo step itself). With the sim as the cheap part, the
wall-clock winner is the on-policy method that spends its time in the simulator. PPO also takes the
hybrid action natively: a Gaussian over the continuous Δ-TCP/Δ-hand dims and a 3-way categorical over
the gripper {close, stay, open} — no relaxation needed. This is PartManip's choice too (PPO teacher).
That argument holds only while PPO's own exploration finds the reward: for the upright toast and can it never
found the grasp (docs/pretrain.md, attempts 7-14), so those tasks use demo-seeded SAC (``state_sac.py``,
``pretrain state --algo sac``), whose slower steps are paid back by not having to search.

Action repeat (``action_repeat`` control steps per policy decision, dense rewards summed) shortens the
effective horizon; the stored hybrid episodes keep every control step.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn
from torch.distributions import Categorical, Normal

from simlauncher.task_spec import GRIPPER_VALUES, TaskSpec


@dataclass(frozen=True)
class PPOConfig:
    """PPO hyper-parameters (defaults: the common MuJoCo settings of Schulman et al. 2017 / CleanRL)."""

    num_envs: int = 8
    """Environments stepped in lock-step."""
    rollout_steps: int = 64
    """Policy steps per env per update."""
    action_repeat: int = 2
    """Control steps per policy decision (dense rewards summed)."""
    gamma: float = 0.99
    """Discount per policy step."""
    gae_lambda: float = 0.95
    """GAE λ."""
    clip: float = 0.2
    """Policy-ratio clip ε."""
    epochs: int = 10
    """Passes over each rollout (at most; see ``target_kl``)."""
    minibatches: int = 4
    """Minibatches per pass."""
    target_kl: float = 0.03
    """Stop the epochs of an update once the mean approx-KL exceeds this (0 = never)."""
    lr: float = 3e-4
    """Adam learning rate."""
    ent_coef: float = 0.0
    """Entropy bonus weight of the continuous Gaussian (its learned log σ explores on its own)."""
    gripper_ent_coef: float = 0.01
    """Entropy bonus weight of the gripper categorical (keeps close/open exploring until grasps pay)."""
    vf_coef: float = 0.5
    """Value-loss weight."""
    max_grad_norm: float = 0.5
    """Gradient-norm clip."""
    hidden: int = 256
    """Width of the two hidden layers of actor and critic."""
    init_log_std: float = -0.5
    """Initial log σ of the continuous Gaussian (σ≈0.6 of the [-1, 1] range)."""
    reward_scale: float = 0.1
    """Multiplier on the dense reward before PPO sees it (success pays up to ~150 per episode)."""


def _mlp(inp: int, hidden: int, out: int, out_gain: float) -> nn.Sequential:
    layers = [nn.Linear(inp, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(), nn.Linear(hidden, out)]
    for i, layer in enumerate(m for m in layers if isinstance(m, nn.Linear)):
        nn.init.orthogonal_(layer.weight, gain=out_gain if i == 2 else math.sqrt(2))
        nn.init.zeros_(layer.bias)
    return nn.Sequential(*layers)


class ActorCritic(nn.Module):
    """Gaussian (continuous dims) × categorical (gripper) policy and a value head, separate MLPs."""

    def __init__(self, obs_dim: int, task: TaskSpec, cfg: PPOConfig):
        super().__init__()
        self.n_cont = task.continuous_dim
        self.has_gripper = task.has_gripper
        n_out = self.n_cont + (len(GRIPPER_VALUES) if self.has_gripper else 0)
        self.actor = _mlp(obs_dim, cfg.hidden, n_out, 0.01)
        self.critic = _mlp(obs_dim, cfg.hidden, 1, 1.0)
        self.log_std = nn.Parameter(torch.full((self.n_cont,), float(cfg.init_log_std)))

    def dists(self, obs: torch.Tensor) -> tuple[Normal, Categorical | None]:
        out = self.actor(obs)
        normal = Normal(out[:, : self.n_cont], self.log_std.exp().expand(out.shape[0], -1))
        cat = Categorical(logits=out[:, self.n_cont:]) if self.has_gripper else None
        return normal, cat

    def value(self, obs: torch.Tensor) -> torch.Tensor:
        return self.critic(obs).squeeze(-1)

    def sample(self, obs: torch.Tensor, deterministic: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
        """Raw action sample ``[B, n_cont (+1 gripper index)]`` and its log-probability."""
        normal, cat = self.dists(obs)
        u = normal.mean if deterministic else normal.sample()
        logp = normal.log_prob(u).sum(-1)
        if cat is None:
            return u, logp
        g = cat.probs.argmax(-1) if deterministic else cat.sample()
        return torch.cat([u, g[:, None].float()], dim=1), logp + cat.log_prob(g)

    def log_prob_entropy(self, obs: torch.Tensor, raw: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Log-probability of ``raw``, entropy of the Gaussian, entropy of the gripper categorical (0 if none)."""
        normal, cat = self.dists(obs)
        logp = normal.log_prob(raw[:, : self.n_cont]).sum(-1)
        ent = normal.entropy().sum(-1)
        grip_ent = torch.zeros_like(ent)
        if cat is not None:
            g = raw[:, self.n_cont].long()
            logp, grip_ent = logp + cat.log_prob(g), cat.entropy()
        return logp, ent, grip_ent


def to_env_action(raw: np.ndarray, task: TaskSpec) -> np.ndarray:
    """Raw policy sample → env action: continuous dims clipped to [-1, 1], gripper index → {-1, 0, +1}."""
    raw = np.asarray(raw, np.float32)
    act = np.clip(raw[..., : task.continuous_dim], -1.0, 1.0)
    if task.has_gripper:
        grip = np.asarray(GRIPPER_VALUES, np.float32)[raw[..., task.continuous_dim].astype(np.int64)]
        act = np.concatenate([act, grip[..., None]], axis=-1)
    return act.astype(np.float32)


class RunningNorm:
    """Running mean/variance of observations (Welford, batched), as PPO's observation normalisation."""

    def __init__(self, dim: int):
        self.mean = np.zeros(dim, np.float64)
        self.var = np.ones(dim, np.float64)
        self.count = 1e-4

    def update(self, x: np.ndarray) -> None:
        x = np.asarray(x, np.float64).reshape(-1, self.mean.shape[0])
        b_mean, b_var, b_n = x.mean(0), x.var(0), x.shape[0]
        delta, tot = b_mean - self.mean, self.count + b_n
        self.mean = self.mean + delta * b_n / tot
        self.var = (self.var * self.count + b_var * b_n + delta**2 * self.count * b_n / tot) / tot
        self.count = tot

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return np.clip((x - self.mean) / np.sqrt(self.var + 1e-8), -10.0, 10.0).astype(np.float32)


def gae(rewards, values, next_values, dones, gamma: float, lam: float) -> tuple[np.ndarray, np.ndarray]:
    """Generalised advantage estimation over ``[T, N]`` arrays; ``dones`` cut the recursion.

    ``next_values`` is V(s_{t+1}) already zeroed at termination (and V(final obs) at truncation), so
    time-limit truncation bootstraps while success termination does not.
    """
    T = rewards.shape[0]
    adv = np.zeros_like(rewards)
    last = np.zeros(rewards.shape[1], np.float32)
    for t in reversed(range(T)):
        delta = rewards[t] + gamma * next_values[t] - values[t]
        last = delta + gamma * lam * (1.0 - dones[t]) * last
        adv[t] = last
    return adv, adv + values


def ppo_update(model: ActorCritic, opt: torch.optim.Optimizer, batch: dict[str, torch.Tensor], cfg: PPOConfig,
               generator: torch.Generator | None = None) -> dict[str, float]:
    """Clipped-surrogate PPO epochs over one rollout; returns mean losses and approx-KL."""
    n = batch["obs"].shape[0]
    mb = max(1, n // cfg.minibatches)
    stats = {"policy_loss": 0.0, "value_loss": 0.0, "entropy": 0.0, "gripper_entropy": 0.0, "approx_kl": 0.0}
    count, epochs = 0, 0
    for _ in range(cfg.epochs):
        perm = torch.randperm(n, generator=generator)
        epoch_kl = []
        for start in range(0, n - mb + 1, mb):
            step = _ppo_minibatch(model, opt, batch, perm[start:start + mb], cfg)
            epoch_kl.append(step["approx_kl"])
            for k, v in step.items():
                stats[k] += v
            count += 1
        epochs += 1
        # Many epochs on a small rollout is what makes PPO sample-efficient here; the KL stop keeps
        # them from walking the policy off its data (as in OpenAI baselines / SB3 ``target_kl``).
        if cfg.target_kl and float(np.mean(epoch_kl)) > cfg.target_kl:
            break
    out = {k: v / max(count, 1) for k, v in stats.items()}
    out["epochs"] = float(epochs)
    return out


def _ppo_minibatch(model: ActorCritic, opt: torch.optim.Optimizer, batch: dict[str, torch.Tensor], idx: torch.Tensor,
                   cfg: PPOConfig) -> dict[str, float]:
    logp, ent, grip_ent = model.log_prob_entropy(batch["obs"][idx], batch["raw"][idx])
    ratio = (logp - batch["logp"][idx]).exp()
    adv = batch["adv"][idx]
    adv = (adv - adv.mean()) / (adv.std() + 1e-8)
    pg = -torch.min(ratio * adv, ratio.clamp(1 - cfg.clip, 1 + cfg.clip) * adv).mean()
    vloss = 0.5 * (model.value(batch["obs"][idx]) - batch["ret"][idx]).pow(2).mean()
    loss = pg + cfg.vf_coef * vloss - cfg.ent_coef * ent.mean() - cfg.gripper_ent_coef * grip_ent.mean()
    opt.zero_grad(set_to_none=True)
    loss.backward()
    nn.utils.clip_grad_norm_(model.parameters(), cfg.max_grad_norm)
    opt.step()
    with torch.no_grad():
        kl = float(((ratio - 1) - ratio.log()).mean())
    return {"policy_loss": float(pg.detach()), "value_loss": float(vloss.detach()), "entropy": float(ent.mean().detach()),
            "gripper_entropy": float(grip_ent.mean().detach()), "approx_kl": kl}
