"""Policy and value heads on cached states (frozen-encoder features ‖ proprio).

* ``TanhGaussianActor`` — SAC actor over the continuous action dims (RLPD / SAC, Haarnoja et al. 2018).
* ``CriticEnsemble`` — Q(s, a_c) for E critics at once (RLPD: E = 10, LayerNorm, 256-256).
* ``GripperCritic`` — HIL-SERL's grasp critic: Q(s, ·) over {close, stay, open}, a small ensemble.
* ``BCHead`` / ``BCPolicy`` — the BC policy interface the pre-training pipeline trains and the
  action/bootstrap proposal calls on cached states.
"""
from __future__ import annotations

import math

import numpy as np
import torch
from torch import nn

from simlauncher.nn.ensemble import EnsembleLayerNorm, EnsembleLinear, EnsembleMLP
from simlauncher.nn.mlp import mlp
from simlauncher.task_spec import GRIPPER_VALUES, TaskSpec

# SAC's usual clamp on the Gaussian log-std (Haarnoja et al. 2018 reference implementation).
LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0
NUM_GRIPPER_ACTIONS = len(GRIPPER_VALUES)
_GRIPPER_VALUES_T = torch.tensor(GRIPPER_VALUES, dtype=torch.float32)


class TanhGaussianActor(nn.Module):
    """π(a|s): tanh-squashed diagonal Gaussian over ``act_dim`` continuous dims in [-1, 1]."""

    def __init__(self, state_dim: int, act_dim: int, hidden: tuple[int, ...] = (256, 256), init_std: float | None = None):
        super().__init__()
        self.act_dim = act_dim
        self.net = mlp(state_dim, hidden, 2 * act_dim, layer_norm=False)
        if init_std is not None:
            self._small_init(init_std)

    @torch.no_grad()
    def _small_init(self, init_std: float) -> None:
        """Start near a = 0 with std ``init_std``: a fresh SAC actor with σ ≈ 1 commands near-uniform random
        Δ-TCP steps, which on a robot (and under action proposal, where it wins half the coin flips of an
        untrained critic) undoes the pre-trained policy's progress. IBRL explores with std 0.1 (TD3)."""
        last = [m for m in self.net.modules() if isinstance(m, nn.Linear)][-1]
        last.weight.mul_(0.01)
        last.bias[: self.act_dim].zero_()
        last.bias[self.act_dim:].fill_(math.log(init_std))

    def forward(self, state: torch.Tensor, deterministic: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
        """Returns (action [B, A] in (-1, 1), log π(a|s) [B])."""
        mean, log_std = self.net(state).chunk(2, dim=-1)
        if deterministic:
            action = torch.tanh(mean)
            return action, torch.zeros(action.shape[0], dtype=action.dtype, device=action.device)
        log_std = log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)
        std = log_std.exp()
        noise = torch.randn_like(mean)
        pre = mean + std * noise
        action = torch.tanh(pre)
        # log N(pre) minus the tanh Jacobian, written in the numerically stable softplus form.
        log_prob = (-0.5 * noise.pow(2) - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
        log_prob = log_prob - (2 * (math.log(2) - pre - nn.functional.softplus(-2 * pre))).sum(-1)
        return action, log_prob

    def log_prob(self, state: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """log π(a|s) [B] of given actions in [-1, 1] (clipped to ±(1 − 1e-4) so atanh stays finite)."""
        mean, log_std = self.net(state).chunk(2, dim=-1)
        log_std = log_std.clamp(LOG_STD_MIN, LOG_STD_MAX)
        a = action.clamp(-1 + 1e-4, 1 - 1e-4)
        pre = torch.atanh(a)
        z = (pre - mean) / log_std.exp()
        return (-0.5 * z.pow(2) - log_std - 0.5 * math.log(2 * math.pi) - torch.log1p(-a.pow(2))).sum(-1)


class CriticEnsemble(nn.Module):
    """E critics Q_e(s, a) → [E, B], one batched forward."""

    def __init__(self, state_dim: int, act_dim: int, n: int = 10, hidden: tuple[int, ...] = (256, 256),
                 layer_norm: bool = True, state_trunk: int | None = None):
        super().__init__()
        self.n = n
        # Optional per-critic state trunk (DrQ-v2 / RLPD-pixels: linear → LayerNorm → tanh to ~50 dims)
        # before the action is concatenated, so 3 action inputs are not drowned by 260 image features.
        self.trunk = None
        if state_trunk:
            self.trunk = nn.ModuleList([EnsembleLinear(n, state_dim, state_trunk), EnsembleLayerNorm(n, state_trunk)])
        in_dim = (state_trunk or state_dim) + act_dim
        self.net = EnsembleMLP(n, in_dim, hidden, 1, layer_norm=layer_norm)

    def forward(self, state: torch.Tensor, action: torch.Tensor, members: torch.Tensor | None = None) -> torch.Tensor:
        """→ [E, B], or [len(members), B] when only ``members`` run."""
        if self.trunk is None:
            return self.net(torch.cat([state, action], dim=-1), members).squeeze(-1)
        h = torch.tanh(self.trunk[1](self.trunk[0](state, members), members))  # [E, B, k]
        a = action.unsqueeze(0).expand(h.shape[0], -1, -1) if action.dim() == 2 else action
        return self.net(torch.cat([h, a], dim=-1), members).squeeze(-1)


class GripperCritic(nn.Module):
    """E discrete critics Q_e(s, ·) over {close, stay, open} → [E, B, 3] (HIL-SERL grasp critic)."""

    def __init__(self, state_dim: int, n: int = 2, hidden: tuple[int, ...] = (256, 256), layer_norm: bool = True):
        super().__init__()
        self.n = n
        self.net = EnsembleMLP(n, state_dim, hidden, NUM_GRIPPER_ACTIONS, layer_norm=layer_norm)

    def forward(self, state: torch.Tensor) -> torch.Tensor:
        return self.net(state)


def gripper_index(values: torch.Tensor) -> torch.Tensor:
    """Gripper command values in {-1, 0, +1} → class index {0, 1, 2} (nearest value)."""
    return torch.round(values).clamp(-1, 1).long() + 1


def gripper_value(index: torch.Tensor) -> torch.Tensor:
    """Class index {0, 1, 2} → command value in GRIPPER_VALUES."""
    return _GRIPPER_VALUES_T.to(index.device)[index]


class BCHead(nn.Module):
    """BC head on a state: continuous mean in [-1, 1] (tanh) and, for gripper tasks, 3 gripper logits."""

    def __init__(self, state_dim: int, task: TaskSpec, hidden: tuple[int, ...] = (256, 256)):
        super().__init__()
        self.state_dim, self.hidden = state_dim, tuple(hidden)
        self.continuous_dim = task.continuous_dim
        self.has_gripper = task.has_gripper
        out = task.continuous_dim + (NUM_GRIPPER_ACTIONS if task.has_gripper else 0)
        self.net = mlp(state_dim, hidden, out, layer_norm=True)

    def forward(self, state: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Returns (continuous mean [B, Ac] in [-1, 1], gripper logits [B, 3] or None)."""
        out = self.net(state)
        mean = torch.tanh(out[:, : self.continuous_dim])
        logits = out[:, self.continuous_dim:] if self.has_gripper else None
        return mean, logits


class BCPolicy:
    """Deterministic BC policy on cached states: ``act(state_batch) -> float32[B, A]`` (task action layout)."""

    def __init__(self, head: BCHead):
        self.head = head.eval()
        for p in self.head.parameters():
            p.requires_grad_(False)

    @torch.no_grad()
    def act_tensor(self, state: torch.Tensor) -> torch.Tensor:
        mean, logits = self.head(state)
        if logits is None:
            return mean
        return torch.cat([mean, gripper_value(logits.argmax(-1)).unsqueeze(-1)], dim=-1)

    def act(self, state_batch) -> np.ndarray:
        state = torch.as_tensor(np.asarray(state_batch, dtype=np.float32))
        if state.dim() != 2 or state.shape[1] != self.head.state_dim:
            raise ValueError(f"BCPolicy.act expects float32[B, {self.head.state_dim}], got {list(state.shape)}")
        return self.act_tensor(state).numpy().astype(np.float32)
