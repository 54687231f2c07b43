"""Conservative critic penalties (pure maths, analytically tested): CQL(H) (Kumar et al. 2020) with Cal-QL's
calibration (Nakamoto et al. 2023).

Why: the sparse-reward critics fitted on SimLauncher's buffers are nearly flat in the action at one state
(Q(μ) − Q(a_bc) within ±0.04, docs/rl.md "Fourth round"), so an actor that follows their gradient goes where
they extrapolate, and the proposal cannot tell the two actions apart. CQL pushes Q down on actions *not* taken
(uniform and policy samples, soft-max weighted) and up on the stored ones, so Q gets a maximum near the data;
Cal-QL stops the push-down on policy actions at the behaviour's Monte-Carlo return, so Q stays on the scale of
real returns and online fine-tuning does not start from an under-estimate ("unlearning" dip).
"""
from __future__ import annotations

import math

import torch


def uniform_log_density(act_dim: int) -> float:
    """log of the uniform density on [-1, 1]^act_dim (CQL's importance weight of the random samples)."""
    return -act_dim * math.log(2.0)


def calibrate(q_pi: torch.Tensor, mc_return: torch.Tensor | None) -> torch.Tensor:
    """Cal-QL: max(Q(s, a_π), V_μ(s)) with V_μ the row's MC return-to-go (−inf where unknown keeps Q).
    q_pi [E, B, N], mc_return [B] → [E, B, N]."""
    if mc_return is None:
        return q_pi
    return torch.maximum(q_pi, mc_return.view(1, -1, 1).to(q_pi.dtype))


def continuous_penalty(q_data: torch.Tensor, q_rand: torch.Tensor, q_pi: torch.Tensor, log_pi: torch.Tensor,
                       act_dim: int, mc_return: torch.Tensor | None = None) -> torch.Tensor:
    """CQL(H) for one minibatch, per critic: mean_B[ logsumexp_n(Q(s, a_n) − log p(a_n)) − Q(s, a_data) ].

    The log-sum-exp runs over N uniform samples (density 2^−d) and N samples of the current policy (density
    π(a|s)), the importance-sampled estimate of log ∫ exp Q(s, a) da of the CQL paper (its constant log 2N is
    dropped: it changes no gradient). Shapes: q_data [E, B], q_rand and q_pi [E, B, N], log_pi [B, N] → [E]."""
    q_pi = calibrate(q_pi, mc_return)
    scores = torch.cat([q_rand - uniform_log_density(act_dim), q_pi - log_pi.unsqueeze(0)], dim=-1)
    return (torch.logsumexp(scores, dim=-1) - q_data).mean(-1)


def discrete_penalty(q_all: torch.Tensor, q_data: torch.Tensor, mc_return: torch.Tensor | None = None) -> torch.Tensor:
    """Discrete CQL (the gripper critic's three commands): mean_B[ logsumexp_a Q(s, a) − Q(s, a_data) ], with
    Cal-QL's floor at the MC return on every command. q_all [E, B, 3], q_data [E, B] (q_all at the stored
    commands) → [E]."""
    q_all = calibrate(q_all, mc_return)
    return (torch.logsumexp(q_all, dim=-1) - q_data).mean(-1)
