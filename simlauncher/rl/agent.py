"""One agent for every method: SAC with a critic ensemble (RLPD), a discrete gripper critic (HIL-SERL)
and IBRL's bootstrap proposal. Methods differ only in ``AgentConfig`` flags (see ``methods.py``).

State = frozen-encoder features ‖ proprio (cached in the buffers). Action layout: the task's continuous
dims in [-1, 1], then (gripper tasks) the gripper value in {-1, 0, +1}. The continuous critics see the
continuous part only; the gripper critic values the discrete part (HIL-SERL's split).
"""
from __future__ import annotations

import math

import numpy as np
import torch
import torch.nn.functional as F

from simlauncher.nn.heads import (BCPolicy, CriticEnsemble, GripperCritic, TanhGaussianActor, gripper_index,
                                  gripper_value)
from simlauncher.rl import conservative, targets
from simlauncher.rl.arrays import load_module_arrays, load_optimizer_arrays, module_arrays, optimizer_arrays
from simlauncher.rl.config import AgentConfig
from simlauncher.task_spec import GRIPPER_JOINT, GRIPPER_MAX_WIDTH, GRIPPER_OPEN_FRACTION, TaskSpec

BATCH_KEYS = ("state", "action", "reward", "terminated", "next_state")
OPTIONAL_BATCH_KEYS = ("truncated", "mc_return")


def _polyak(target: torch.nn.Module, online: torch.nn.Module, tau: float) -> None:
    with torch.no_grad():  # one multi-tensor op instead of one lerp per parameter
        torch._foreach_lerp_(list(target.parameters()), list(online.parameters()), tau)


def _adam(params, lr: float) -> torch.optim.Adam:
    # fused CPU Adam: measured 9.0 → 2.2 ms per critic-ensemble step on this machine (docs/bench/learner.md)
    return torch.optim.Adam(params, lr=lr, fused=True)


def _to_tensors(batch: dict) -> dict[str, torch.Tensor]:
    missing = [k for k in BATCH_KEYS if k not in batch]
    if missing:
        raise KeyError(f"minibatch lacks {missing}; expected keys {BATCH_KEYS}")
    keys = BATCH_KEYS + tuple(k for k in OPTIONAL_BATCH_KEYS if k in batch)
    return {k: torch.as_tensor(np.asarray(batch[k]), dtype=torch.float32) for k in keys}


class Agent:
    """``Agent(cfg, task, state_dim, bc_policy=None, seed=0)``; see module docstring."""

    def __init__(self, cfg: AgentConfig, task: TaskSpec, state_dim: int, bc_policy: BCPolicy | None = None,
                 seed: int = 0):
        if cfg.bootstrap_proposal and cfg.rl_enabled and bc_policy is None:
            raise ValueError("bootstrap_proposal needs a BC policy: pass bc_policy=... or use a method without proposals")
        self.cfg, self.task, self.state_dim, self.bc = cfg, task, state_dim, bc_policy
        self.ac = task.continuous_dim
        self.gen = torch.Generator().manual_seed(seed)
        self.np_rng = np.random.default_rng(seed)
        torch.manual_seed(seed)
        self.actor = TanhGaussianActor(state_dim, self.ac, cfg.actor_hidden, cfg.actor_init_std)
        self.critic = CriticEnsemble(state_dim, self.ac, cfg.num_critics, cfg.critic_hidden, cfg.critic_layer_norm,
                                     cfg.critic_state_trunk)
        self.critic_target = CriticEnsemble(state_dim, self.ac, cfg.num_critics, cfg.critic_hidden, cfg.critic_layer_norm,
                                            cfg.critic_state_trunk)
        self.critic_target.load_state_dict(self.critic.state_dict())
        self.log_alpha = torch.tensor(math.log(cfg.init_temperature), requires_grad=True)
        self.target_entropy = cfg.target_entropy if cfg.target_entropy is not None else -self.ac / 2.0
        self.actor_opt = _adam(self.actor.parameters(), cfg.actor_lr if cfg.actor_lr is not None else cfg.lr)
        self.critic_opt = _adam(self.critic.parameters(), cfg.lr)
        self.alpha_opt = _adam([self.log_alpha], cfg.lr)
        self.grip = self.grip_target = self.grip_opt = None
        if task.has_gripper:
            self.grip = GripperCritic(state_dim, cfg.gripper_critics, cfg.gripper_hidden, cfg.critic_layer_norm)
            self.grip_target = GripperCritic(state_dim, cfg.gripper_critics, cfg.gripper_hidden, cfg.critic_layer_norm)
            self.grip_target.load_state_dict(self.grip.state_dict())
            self.grip_opt = _adam(self.grip.parameters(), cfg.lr)
        if cfg.grasp_penalty_on not in ("command", "toggle"):
            raise ValueError(f"grasp_penalty_on must be 'command' or 'toggle', got {cfg.grasp_penalty_on!r}")
        self.width_idx = self._width_index() if task.has_gripper and cfg.grasp_penalty_on == "toggle" else None
        self.num_updates = 0
        # The critic-only phase exists to evaluate a BC-initialised actor before improving it; an actor that
        # starts random (no BC policy to distil, e.g. RLPD) would only explore without learning meanwhile.
        self.residual_scale = cfg.actor_residual_scale if bc_policy is not None else 0.0
        bc_init = bc_policy is not None and (cfg.actor_bc_init_steps > 0 or self.residual_scale > 0)
        self.actor_update_after = cfg.actor_update_after if bc_init else 0
        # Like the critic-only phase, the BC anchor needs a policy to anchor to; methods without one (RLPD) run
        # the plain actor objective under the same suite-wide overrides.
        self.actor_bc_weight = cfg.actor_bc_weight if bc_policy is not None else 0.0

    def bc_continuous(self, state: torch.Tensor) -> torch.Tensor:
        """The BC policy's continuous action [B, Ac] (its gripper column dropped); no_grad inside BCPolicy."""
        return self.bc.act_tensor(state)[:, : self.ac]

    def policy(self, state: torch.Tensor, deterministic: bool = False,
               a_bc: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """The RL policy's continuous action [B, Ac] and log π [B]: the actor's own, or with
        ``actor_residual_scale`` the BC action plus the scaled residual (log π of the residual). ``a_bc``: the
        BC policy's continuous action on ``state`` where the caller has it already (else computed here)."""
        a, logp = self.actor(state, deterministic=deterministic)
        if self.residual_scale == 0:
            return a, logp
        if a_bc is None:
            a_bc = self.bc_continuous(state)
        return (a_bc + self.residual_scale * a).clamp(-1.0, 1.0), logp

    @property
    def alpha(self) -> torch.Tensor:
        return self.log_alpha.exp().detach()

    # ------------------------------------------------------------------ learning
    def update(self, batches: list[dict]) -> dict[str, float]:
        """One learner step: ``len(batches)`` (UTD) critic updates, then one actor + temperature update."""
        if not self.cfg.rl_enabled:
            raise RuntimeError("this agent has rl_enabled=False (method 'bc'): it does not learn")
        if not batches:
            raise ValueError("update needs at least one minibatch")
        metrics: dict[str, float] = {}
        for batch in batches:
            tb = _to_tensors(batch)
            metrics.update(self._critic_step(tb))
            if self.grip is not None:
                metrics.update(self._gripper_step(tb))
        if self.num_updates >= self.actor_update_after:
            metrics.update(self._actor_step(tb))
        self.num_updates += 1
        return metrics

    def next_value(self, next_state: torch.Tensor, idx: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """v(s') for the continuous critics (subset min; soft; bootstrap proposal if on) and BC-win mask."""
        bootstrap_bc = self.cfg.bootstrap_proposal and self.bc is not None
        a_bc = self.bc_continuous(next_state) if bootstrap_bc else None
        a_rl, logp = self.policy(next_state, a_bc=a_bc)
        if not bootstrap_bc:
            q_rl = self.critic_target(next_state, a_rl, idx).min(0).values
            v_rl = targets.soft_value(q_rl, logp, self.alpha, self.cfg.backup_entropy)
            return v_rl, torch.zeros_like(v_rl, dtype=torch.bool)
        # One target forward on [s'; s'] × [a_rl; a_bc], only the subset's critics (same subset for both).
        q = self.critic_target(torch.cat([next_state, next_state]), torch.cat([a_rl, a_bc]), idx).min(0).values
        q_rl, q_bc = q.chunk(2)
        v_rl = targets.soft_value(q_rl, logp, self.alpha, self.cfg.backup_entropy)
        return targets.proposal_value(v_rl, q_bc), q_bc > v_rl

    def _critic_step(self, tb: dict[str, torch.Tensor]) -> dict[str, float]:
        idx = targets.sample_subset(self.cfg.num_critics, self.cfg.target_subset, self.gen)
        with torch.no_grad():
            v, bc_win = self.next_value(tb["next_state"], idx)
            y = self._bounded(targets.td_target(tb["reward"], self._done(tb), self.cfg.gamma, v), tb)
        q = self.critic(tb["state"], tb["action"][:, : self.ac])
        td_loss = F.mse_loss(q, y.unsqueeze(0).expand_as(q))
        loss = td_loss * self.cfg.num_critics  # the sum of the critics' own losses: each learns at lr
        extra: dict[str, float] = {}
        if self.cfg.cql_weight > 0:
            penalty = self._cql_penalty(tb, q)
            loss = loss + self.cfg.cql_weight * penalty.sum()
            extra["cql_penalty"] = penalty.mean().item()
        self.critic_opt.zero_grad(set_to_none=True)
        loss.backward()
        self.critic_opt.step()
        _polyak(self.critic_target, self.critic, self.cfg.tau)
        return {"critic_loss": td_loss.item(), "q_mean": q.mean().item(),
                "target_mean": y.mean().item(), "bc_target_frac": bc_win.float().mean().item(), **extra}

    def _cql_penalty(self, tb: dict[str, torch.Tensor], q_data: torch.Tensor) -> torch.Tensor:
        """Per-critic CQL(H) penalty of the batch (``cql_weight``): N uniform and N policy actions per state,
        one critic forward over all of them, on the first ``cql_batch`` rows. [E]."""
        k = self.cfg.cql_batch or len(q_data[0])
        s, n, q_data = tb["state"][:k], self.cfg.cql_samples, q_data[:, :k]
        s_rep = s.repeat_interleave(n, dim=0)  # row b·N + i
        a_rand = torch.rand(s_rep.shape[0], self.ac, generator=self.gen) * 2 - 1
        with torch.no_grad():  # the penalty trains the critics only (CQL: policy samples are constants)
            a_pi, log_pi = self.policy(s_rep)
        q_ood = self.critic(torch.cat([s_rep, s_rep]), torch.cat([a_rand, a_pi]))  # [E, 2·B·N]
        q_rand, q_pi = (q.reshape(q.shape[0], -1, n) for q in q_ood.chunk(2, dim=1))
        mc = self._cql_floor(tb)
        return conservative.continuous_penalty(q_data, q_rand, q_pi, log_pi.reshape(-1, n), self.ac,
                                               None if mc is None else mc[:k])

    def _cql_floor(self, tb: dict[str, torch.Tensor]) -> torch.Tensor | None:
        """The rows' MC returns for Cal-QL's floor (``cql_calibrated``), None when off or not in the batch."""
        return tb.get("mc_return") if self.cfg.cql_calibrated else None

    def _width_index(self) -> int:
        """Index of the finger width in the state (features ‖ proprio), for toggle-based grasp penalties."""
        if GRIPPER_JOINT not in self.task.proprio:
            raise ValueError(f"grasp_penalty_on 'toggle' reads {GRIPPER_JOINT!r} from the proprio, which task "
                             f"{self.task.name!r} does not have ({self.task.proprio}); use 'command'")
        return self.state_dim - self.task.proprio_dim + self.task.proprio.index(GRIPPER_JOINT)

    def _penalised_commands(self, state: torch.Tensor, a_idx: torch.Tensor) -> torch.Tensor:
        """[B] bool: the stored gripper commands that pay ``grasp_penalty`` (see ``grasp_penalty_on``)."""
        if self.width_idx is None:  # 'command' (checked in __init__)
            return a_idx != 1
        is_open = state[:, self.width_idx] > GRIPPER_OPEN_FRACTION * GRIPPER_MAX_WIDTH
        return ((a_idx == 0) & is_open) | ((a_idx == 2) & ~is_open)  # close while open | open while closed

    def _gripper_step(self, tb: dict[str, torch.Tensor]) -> dict[str, float]:
        a_idx = gripper_index(tb["action"][:, self.ac])
        reward = tb["reward"] + self.cfg.grasp_penalty * self._penalised_commands(tb["state"], a_idx).float()
        with torch.no_grad():
            bc_idx = None
            if self.cfg.bootstrap_proposal and self.bc is not None:
                bc_idx = gripper_index(self.bc.act_tensor(tb["next_state"])[:, self.ac])
            v = targets.gripper_next_value(self.grip(tb["next_state"]), self.grip_target(tb["next_state"]), bc_idx)
            y = self._bounded(targets.td_target(reward, self._done(tb), self.cfg.gamma, v), tb)
        q_all = self.grip(tb["state"])  # [E, B, 3]
        q = q_all.gather(2, a_idx.view(1, -1, 1).expand(q_all.shape[0], -1, 1)).squeeze(-1)
        td_loss = F.mse_loss(q, y.unsqueeze(0).expand_as(q))
        loss = td_loss * q.shape[0]
        extra: dict[str, float] = {}
        w = self.cfg.cql_weight if self.cfg.gripper_cql_weight is None else self.cfg.gripper_cql_weight
        if w > 0:
            penalty = conservative.discrete_penalty(q_all, q, self._cql_floor(tb))
            loss = loss + w * penalty.sum()
            extra["grip_cql_penalty"] = penalty.mean().item()
        self.grip_opt.zero_grad(set_to_none=True)
        loss.backward()
        self.grip_opt.step()
        _polyak(self.grip_target, self.grip, self.cfg.tau)
        return {"grip_loss": td_loss.item(), "grip_q_mean": q.mean().item(), **extra}

    def _done(self, tb: dict[str, torch.Tensor]) -> torch.Tensor:
        """Rows whose TD target does not bootstrap: terminated, and truncated too with ``time_limit_is_failure``."""
        if not self.cfg.time_limit_is_failure:
            return tb["terminated"]
        if "truncated" not in tb:
            raise KeyError("time_limit_is_failure needs 'truncated' in the minibatch (ReplayBuffer rows carry it)")
        return torch.maximum(tb["terminated"], tb["truncated"])

    def _bounded(self, y: torch.Tensor, tb: dict[str, torch.Tensor]) -> torch.Tensor:
        """max(y, G_MC) where the row's episode return-to-go is known (``mc_lower_bound``), else y."""
        if not self.cfg.mc_lower_bound or "mc_return" not in tb:
            return y
        return targets.mc_lower_bound(y, tb["mc_return"])

    def _actor_step(self, tb: dict[str, torch.Tensor]) -> dict[str, float]:
        if self.cfg.actor_objective == "crr":
            return self._crr_actor_step(tb)
        a, logp = self.policy(tb["state"])
        # RLPD: the actor maximises the mean over the whole ensemble (the min-subset is for targets only).
        # Critic weights are frozen here so backward skips their weight gradients (~1/3 of the step's FLOPs).
        self.critic.requires_grad_(False)
        try:
            q_ens = self.critic(tb["state"], a)
            q = q_ens.mean(0)
            if self.cfg.actor_q_std_penalty > 0:  # pessimism where the critics disagree (off the data)
                q = q - self.cfg.actor_q_std_penalty * q_ens.std(0)
            actor_loss = (self.alpha * logp - q).mean()
            extra: dict[str, float] = {}
            if self.actor_bc_weight > 0:
                anchor, extra = self._bc_anchor(tb["state"])
                # TD3+BC: divide the RL term by mean|Q| so the anchor's weight means the same at any value scale.
                actor_loss = actor_loss / q.abs().mean().detach().clamp_min(1e-3) + self.actor_bc_weight * anchor
            self.actor_opt.zero_grad(set_to_none=True)
            actor_loss.backward()
        finally:
            self.critic.requires_grad_(True)
        self.actor_opt.step()
        alpha_loss = -(self.log_alpha * (logp.detach() + self.target_entropy)).mean()
        self.alpha_opt.zero_grad(set_to_none=True)
        alpha_loss.backward()
        self.alpha_opt.step()
        return {"actor_loss": actor_loss.item(), "alpha": self.alpha.item(), "entropy": -logp.mean().item(), **extra}

    def _crr_actor_step(self, tb: dict[str, torch.Tensor]) -> dict[str, float]:
        """CRR-binary (see ``AgentConfig.actor_objective``): clone the stored continuous actions that the critic
        ensemble's mean scores above one sample of the actor's own. No temperature: the loss has no entropy term."""
        s, a_data = tb["state"], tb["action"][:, : self.ac]
        with torch.no_grad():
            a_pi, _ = self.policy(s)
            q = self.critic(torch.cat([s, s]), torch.cat([a_data, a_pi])).mean(0)
            q_data, q_pi = q.chunk(2)
            keep = (q_data > q_pi).to(s.dtype)
        logp = self.actor.log_prob(s, a_data)
        actor_loss = -(keep * logp).sum() / keep.sum().clamp_min(1.0)
        self.actor_opt.zero_grad(set_to_none=True)
        actor_loss.backward()
        self.actor_opt.step()
        return {"actor_loss": actor_loss.item(), "crr_kept": keep.mean().item(), "alpha": self.alpha.item()}

    def _bc_anchor(self, state: torch.Tensor) -> tuple[torch.Tensor, dict[str, float]]:
        """Mean squared distance of the actor's mean action to the BC policy's (``actor_bc_weight``), over
        the states where the Q-filter keeps it (all states when ``actor_bc_filter`` is off)."""
        a_bc = self.bc_continuous(state)
        mean_a, _ = self.policy(state, deterministic=True, a_bc=a_bc)
        with torch.no_grad():
            keep = torch.ones(state.shape[0], dtype=mean_a.dtype)
            if self.cfg.actor_bc_filter:
                q = self.critic(torch.cat([state, state]), torch.cat([a_bc, mean_a.detach()])).min(0).values
                q_bc, q_pi = q.chunk(2)
                keep = (q_bc >= q_pi).to(mean_a.dtype)
        dist = (mean_a - a_bc).pow(2).mean(-1)
        anchor = (keep * dist).sum() / keep.sum().clamp_min(1.0)
        return anchor, {"actor_bc_mse": dist.mean().item(), "actor_bc_kept": keep.mean().item()}

    # ------------------------------------------------------------------ acting
    @torch.no_grad()
    def act_tensor(self, state: torch.Tensor, deterministic: bool) -> torch.Tensor:
        """states [B, D] → actions [B, A] in the task layout."""
        a, _ = self.policy(state, deterministic=deterministic)
        if self.grip is None:
            return a
        g = self.grip(state).mean(0).argmax(-1)
        if not deterministic and self.cfg.gripper_epsilon > 0:
            explore = torch.rand(g.shape, generator=self.gen) < self.cfg.gripper_epsilon
            g = torch.where(explore, torch.randint(0, 3, g.shape, generator=self.gen), g)
        return torch.cat([a, gripper_value(g).unsqueeze(-1)], dim=-1)

    def act(self, state: np.ndarray, deterministic: bool = False) -> np.ndarray:
        """float32[D] → float32[A] (task action layout)."""
        s = torch.as_tensor(np.asarray(state, dtype=np.float32))
        if s.shape != (self.state_dim,):
            raise ValueError(f"Agent.act expects float32[{self.state_dim}], got {list(s.shape)}")
        return self.act_tensor(s[None], deterministic)[0].numpy()

    @torch.inference_mode()
    def act_and_score(self, state: torch.Tensor, other: torch.Tensor, deterministic: bool) -> tuple[torch.Tensor, torch.Tensor]:
        """Batch-1 proposal path: a_rl for state [1, D] and Q(s, ·) of [a_rl; other [K, A]] → ([1, A], [1 + K]).

        Same numbers as ``act_tensor`` + ``q_value`` but each network runs once (the actor's 10 Hz budget)."""
        a, _ = self.policy(state, deterministic=deterministic)
        gq_all = None
        if self.grip is not None:
            gq_all = self.grip(state)[:, 0]  # [E, 3]
            g = gq_all.mean(0).argmax()
            if not deterministic and self.cfg.gripper_epsilon > 0 and torch.rand((), generator=self.gen) < self.cfg.gripper_epsilon:
                g = torch.randint(0, 3, (), generator=self.gen)
            a = torch.cat([a, gripper_value(g).view(1, 1)], dim=-1)
        cand = torch.cat([a, other])
        q = self._score(self.critic(state.expand(len(cand), -1), cand[:, : self.ac]))
        if gq_all is not None:
            q = 0.5 * (q + self._score(gq_all[:, gripper_index(cand[:, self.ac])]))
        return a, q

    @torch.no_grad()
    def q_value(self, state: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Q(s, a) used by the action proposal: the ensemble reduced by ``cfg.proposal_q`` (min or mean); for
        gripper tasks the average of that and the gripper critic's reduced value at a's gripper command (both
        estimate the same return, so averaging keeps the scale that β was chosen for). [B, D], [B, A] → [B]."""
        if self.cfg.proposal_q == "min_advantage":
            raise ValueError("proposal_q 'min_advantage' scores a_rl against a_bc as a pair; q_value scores rows "
                             "one by one: use act_and_score")
        q = self._reduce(self.critic(state, action[:, : self.ac]))
        if self.grip is None:
            return q
        g = self._reduce(self.grip(state)).gather(1, gripper_index(action[:, self.ac])[:, None]).squeeze(1)
        return 0.5 * (q + g)

    def _score(self, q_ens: torch.Tensor) -> torch.Tensor:
        """[E, C] ensemble values of the proposal's candidates (a_rl first, then the others) → [C] scores.

        'min' / 'mean': each candidate's Q reduced over the ensemble. 'min_advantage' (exactly two candidates,
        a_rl and a_bc): a_bc scores its ensemble-mean Q and a_rl that plus its *worst-case advantage*
        min_i [Q_i(a_rl) − Q_i(a_bc)], so a_rl wins only where every critic prefers it; the softmax sees only the
        difference. Why: the ensemble members disagree by more than the gaps that decide a gripper command, and a
        per-candidate min still picks a_rl on such noise. Measured on the 15k pick_place checkpoints: no change
        (48/60 either way; docs/rl.md, "Seventh round"), so it is off by default."""
        if self.cfg.proposal_q != "min_advantage":
            return self._reduce(q_ens)
        if q_ens.shape[-1] != 2:
            raise ValueError(f"proposal_q 'min_advantage' compares a_rl with one other action, got {q_ens.shape[-1]} candidates")
        ref = q_ens[:, 1].mean(0)
        return torch.stack([ref + (q_ens[:, 0] - q_ens[:, 1]).min(0).values, ref])

    def _reduce(self, q_ens: torch.Tensor) -> torch.Tensor:
        """[E, ...] ensemble values → [...] by ``cfg.proposal_q``."""
        if self.cfg.proposal_q == "min":
            return q_ens.min(0).values
        if self.cfg.proposal_q == "mean":
            return q_ens.mean(0)
        raise ValueError(f"proposal_q must be 'min', 'mean' or 'min_advantage', got {self.cfg.proposal_q!r}")

    # ------------------------------------------------------------------ weights and checkpoints
    def _policy_modules(self) -> dict[str, torch.nn.Module]:
        mods = {"actor.": self.actor, "critic.": self.critic}
        if self.grip is not None:
            mods["grip."] = self.grip
        return mods

    def policy_arrays(self) -> dict[str, np.ndarray]:
        """What the learner streams to actors: actor, critics (for proposals) and gripper critic."""
        out: dict[str, np.ndarray] = {}
        for prefix, mod in self._policy_modules().items():
            out.update(module_arrays(prefix, mod))
        return out

    def load_policy_arrays(self, arrays: dict[str, np.ndarray]) -> None:
        for prefix, mod in self._policy_modules().items():
            load_module_arrays(prefix, mod, arrays)

    def _optimizers(self) -> dict[str, torch.optim.Optimizer]:
        opts = {"opt.actor.": self.actor_opt, "opt.critic.": self.critic_opt, "opt.alpha.": self.alpha_opt}
        if self.grip_opt is not None:
            opts["opt.grip."] = self.grip_opt
        return opts

    def state_arrays(self) -> dict[str, np.ndarray]:
        """Full checkpoint: networks, targets, temperature, optimiser moments, update counter, RNG."""
        out = self.policy_arrays()
        out.update(module_arrays("critic_target.", self.critic_target))
        if self.grip_target is not None:
            out.update(module_arrays("grip_target.", self.grip_target))
        for prefix, opt in self._optimizers().items():
            out.update(optimizer_arrays(prefix, opt))
        out["log_alpha"] = self.log_alpha.detach().numpy().copy()
        out["num_updates"] = np.array(self.num_updates, dtype=np.int64)
        out["torch_rng"] = self.gen.get_state().numpy().copy()
        return out

    def load_state_arrays(self, arrays: dict[str, np.ndarray]) -> None:
        self.load_policy_arrays(arrays)
        load_module_arrays("critic_target.", self.critic_target, arrays)
        if self.grip_target is not None:
            load_module_arrays("grip_target.", self.grip_target, arrays)
        for prefix, opt in self._optimizers().items():
            load_optimizer_arrays(prefix, opt, arrays)
        with torch.no_grad():
            # record files (msgs_py.records) store 0-d arrays as shape [1]: accept either
            self.log_alpha.copy_(torch.as_tensor(arrays["log_alpha"]).reshape(self.log_alpha.shape))
        self.num_updates = int(np.asarray(arrays["num_updates"]).reshape(()))
        self.gen.set_state(torch.as_tensor(arrays["torch_rng"], dtype=torch.uint8))
