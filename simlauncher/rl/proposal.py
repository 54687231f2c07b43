"""IBRL action proposal: pick a_rl or a_bc with p ∝ exp(β·Q(s, a)), β annealed from β0 to ∞.

The paper gives β0 (50; 10 for Dex Grasp) and says β is annealed to ∞ but gives no schedule. Default
here ('inverse_linear'): the softmax *temperature* 1/β falls linearly from 1/β0 to 0 over
``anneal_steps`` env steps, i.e. β(t) = β0 / (1 − t/N); from N on the choice is argmax. Linear in
temperature spends most of the schedule near β0 (where the BC policy still gets sampled) and only
sharpens at the end — see docs/rl.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch

from simlauncher.rl.config import BetaConfig

SOURCES = ("rl", "bc")


class BetaSchedule:
    """β as a function of env steps (see module docstring)."""

    def __init__(self, cfg: BetaConfig):
        if cfg.kind not in ("inverse_linear", "exponential", "constant"):
            raise ValueError(f"unknown beta schedule {cfg.kind!r}; use inverse_linear, exponential or constant")
        if cfg.beta0 <= 0 or cfg.anneal_steps <= 0:
            raise ValueError(f"beta0 and anneal_steps must be positive, got {cfg.beta0}, {cfg.anneal_steps}")
        self.cfg = cfg

    def __call__(self, step: int) -> float:
        c = self.cfg
        if c.kind == "constant":
            return c.beta0
        if step >= c.anneal_steps:
            return math.inf
        frac = max(step, 0) / c.anneal_steps
        if c.kind == "inverse_linear":
            return c.beta0 / (1.0 - frac)
        return c.beta0 * c.beta_growth ** frac


def proposal_probs(q: np.ndarray, beta: float) -> np.ndarray:
    """softmax(β·q) over candidates (stable); β = ∞ → one-hot argmax (ties go to the first, RL)."""
    q = np.asarray(q, dtype=np.float64)
    if math.isinf(beta):
        p = np.zeros_like(q)
        p[int(np.argmax(q))] = 1.0
        return p
    z = beta * (q - q.max())
    e = np.exp(z)
    return e / e.sum()


@dataclass
class ProposalResult:
    """What the proposal picked and why."""

    action: np.ndarray
    """float32[A] chosen action (task layout)."""
    source: str
    """'rl' or 'bc'."""
    probs: np.ndarray
    """float64[2] probabilities of (rl, bc)."""
    q: np.ndarray
    """float64[2] Q(s, a_rl), Q(s, a_bc)."""
    beta: float
    """β used."""


class ActionProposal:
    """``ActionProposal(agent, bc_policy, schedule, seed)``: ``propose(state, env_step)`` → ProposalResult.

    Pure: only calls ``agent.act_tensor`` / ``agent.q_value`` and ``bc_policy.act_tensor`` on a cached
    state. With no BC policy it returns the RL action (methods without proposals).
    """

    def __init__(self, agent, bc_policy, schedule: BetaSchedule, seed: int = 0):
        self.agent, self.bc, self.schedule = agent, bc_policy, schedule
        self.rng = np.random.default_rng(seed)

    @torch.inference_mode()
    def propose(self, state: np.ndarray, env_step: int, deterministic: bool = False) -> ProposalResult:
        s = torch.as_tensor(np.asarray(state, dtype=np.float32))[None]
        beta = self.schedule(env_step)
        if self.bc is None:
            a_rl = self.agent.act_tensor(s, deterministic)
            return ProposalResult(a_rl[0].numpy(), "rl", np.array([1.0, 0.0]), np.full(2, np.nan), beta)
        a_bc = self.bc.act_tensor(s)
        if self.agent.num_updates == 0:
            # An untrained critic ranks a_rl and a_bc at random (measured: it picked a_rl 93-100 % of the
            # warm-up steps on pick_place), so until the first update the pre-trained policy acts.
            return ProposalResult(a_bc[0].numpy().astype(np.float32), "bc", np.array([0.0, 1.0]),
                                  np.full(2, np.nan), beta)
        a_rl, q = self.agent.act_and_score(s, a_bc, deterministic)
        q = q.double().numpy()
        margin = np.array([self.agent.cfg.proposal_margin, 0.0])  # the RL action must beat a_bc by this much
        probs = proposal_probs(q - margin, math.inf if deterministic else beta)
        k = int(self.rng.random() >= probs[0])
        chosen = (a_rl if k == 0 else a_bc)[0].numpy().astype(np.float32)
        return ProposalResult(chosen, SOURCES[k], probs, q, beta)
