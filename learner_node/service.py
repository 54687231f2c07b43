"""The learner's work, free of ROS: ingest transitions, train, produce weights/pace/stats, checkpoint.

Exactly-once: a batch is journalled before it is acked, the duplicate filter drops resends, and a
checkpoint (agent + buffers + filter) truncates the journal. On restart the checkpoint is loaded and
the journal replayed through the same ``ingest`` path.
"""
from __future__ import annotations

import csv
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np
import torch

from learner_node.checkpoint import load_checkpoint, save_checkpoint
from learner_node.config import LearnerConfig
from learner_node.inbox import DuplicateFilter
from learner_node.journal import Journal
from learner_node.pacing import PacingConfig, allowed_env_steps, updates_owed
from msgs_py.records import Kind, encode_record
from msgs_py.transition_codec import record_to_transitions, weights_to_record
from simlauncher.nn.features import FeatureExtractor
from simlauncher.rl.bc_io import load_bc_export
from simlauncher.rl.agent import Agent
from simlauncher.rl.buffers import EpisodeCollector, MixedSampler, ReplayBuffer
from simlauncher.rl.config import parse_agent_overrides
from simlauncher.rl.demo_bags import read_demo_episodes
from simlauncher.rl.methods import method_config
from simlauncher.rl.warm_start import warm_start
from simlauncher.task_spec import get_task


def load_demo_buffer(patterns, extractor: FeatureExtractor, name: str, room: int, log=print,
                     gamma: float | None = None, warn=None) -> ReplayBuffer:
    """Demo bags → buffer of cached features (the same reader as ``simlauncher bag``), with ``room``
    free rows beyond the demos (D_real grows with successful online episodes). ``warn``, when given, is
    called if any loaded episode failed (``simlauncher.rl.demo_bags``)."""
    episodes = read_demo_episodes(patterns, extractor.task, name, warn)
    if not episodes:
        return ReplayBuffer(max(room, 1), extractor.state_dim, extractor.task.action_dim, name=name)
    total = sum(len(e.actions) for e in episodes)
    buf = ReplayBuffer.from_episodes(episodes, extractor, capacity=total + room, name=name, gamma=gamma)
    failed = sum(not e.success for e in episodes)
    log(f"loaded {len(episodes)} episodes ({len(buf)} transitions) into D_{name} from {len(episodes)} bags"
        + (f", {failed} of them failed" if failed else ""))
    return buf


# Weights go to actors as float16 (issue 6): half the bytes on the wire; tests/actor_learner check that
# the action proposal's Q ranking and the actor's actions agree with float32 within tolerance.
WEIGHTS_PRECISION = "float16"

STATS_COLUMNS = ["wall_s", "updates", "env_steps", "weights_version", "episodes_success", "episodes_failure",
                 "buffer_online", "buffer_real", "buffer_sim", "duplicates", "critic_loss", "actor_loss", "alpha"]


def with_warm_start(cfg: LearnerConfig, overrides: dict) -> dict:
    """The learner's AgentConfig overrides: the parsed ``agent_overrides`` plus the two warm-start parameters
    when set (learner-only, so they are not among the overrides the actor must share)."""
    warm = {k: v for k, v in (("offline_updates", cfg.offline_updates),
                              ("actor_bc_init_steps", cfg.actor_bc_init_steps)) if v >= 0}
    both = sorted(set(warm) & set(overrides))
    if both:
        raise ValueError(f"{both} set twice: as learner parameters and in agent_overrides; keep one")
    return {**overrides, **warm}


class LearnerService:
    """Buffers R / D_real / D_sim, the agent and the bookkeeping of one learner."""

    def __init__(self, cfg: LearnerConfig, log=print, warn=None):
        torch.set_num_threads(1)  # one core for the learner, one for actor + sim + DDS (DESIGN.md §4)
        self.cfg, self.log, self.warn = cfg, log, warn or log
        self.task = get_task(cfg.task)
        if not cfg.bc_policy:
            raise ValueError("bc_policy is required: the learner's frozen encoder comes from the BC export "
                             "(`simlauncher pretrain bc`)")
        encoder, self.bc = load_bc_export(cfg.bc_policy, self.task)
        self.extractor = FeatureExtractor(encoder, self.task)
        self.agent_overrides = parse_agent_overrides(cfg.agent_overrides)
        self.agent_cfg, self.mix = method_config(cfg.method, self.task, **with_warm_start(cfg, self.agent_overrides))
        self.agent = Agent(self.agent_cfg, self.task, self.extractor.state_dim, bc_policy=self.bc, seed=cfg.seed)
        self.pacing = PacingConfig(cfg.utd, cfg.warmup_steps, cfg.max_lag_steps)
        self.run_dir = Path(cfg.run_dir)
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self.filter = DuplicateFilter()
        self.env_steps = 0
        self.updates = 0
        self.version = -1
        self.episodes = {"success": 0, "failure": 0}
        self.last_metrics: dict[str, float] = {}
        self._collectors: dict[str, EpisodeCollector] = {}
        self._last_ckpt = time.monotonic()
        self._start = time.monotonic()
        fresh = not (cfg.resume and self._resume())
        if fresh:
            self.buffers = self._fresh_buffers()
        self.sampler = MixedSampler(self.buffers, self.mix.as_dict(), self.agent_cfg.batch_size, seed=cfg.seed)
        if fresh and self.agent_cfg.rl_enabled:  # before the first weights go out (docs/rl.md "Cold start")
            warm_start(self.agent, self.buffers, self.mix.as_dict(), self.agent_cfg.batch_size, cfg.seed, log=log)
        self.journal = Journal(self.run_dir / "journal.bin")
        replayed = sum(self.ingest(p, journal=False)[2] for p in self.journal.entries())
        if replayed:
            log(f"replayed {replayed} journalled transition batches received after the last checkpoint")

    # ---- set-up ---------------------------------------------------------------------------------
    def _fresh_buffers(self) -> dict[str, ReplayBuffer]:
        c = self.cfg
        bufs = {"online": ReplayBuffer(c.replay_capacity, self.extractor.state_dim, self.task.action_dim, name="online")}
        need = self.mix.as_dict()
        if "sim" in need or c.sim_demos:
            bufs["sim"] = load_demo_buffer(c.sim_demos, self.extractor, "sim", 0, self.log, self.agent_cfg.gamma)
        if "real" in need or c.real_demos or self.mix.append_success_to_real:
            room = c.real_growth_capacity if self.mix.append_success_to_real else 0
            bufs["real"] = load_demo_buffer(c.real_demos, self.extractor, "real", room, self.log, self.agent_cfg.gamma,
                                            warn=self.warn)
        for name in need:
            if name != "online" and len(bufs[name]) == 0 and self.agent_cfg.rl_enabled:
                raise ValueError(f"method {c.method!r} samples {need[name]:.0%} of each minibatch from D_{name}, "
                                 f"but no demo bags were given or found (parameter {name}_demos={getattr(c, name + '_demos')!r})")
        return bufs

    def _resume(self) -> bool:
        loaded = load_checkpoint(self.run_dir, ReplayBuffer)
        if loaded is None:
            return False
        arrays, self.buffers, state = loaded
        self.agent.load_state_arrays(arrays)
        self.filter = DuplicateFilter.from_json(state["filter"])
        self.env_steps, self.updates, self.version = state["env_steps"], state["updates"], state["version"]
        self.episodes = state["episodes"]
        self.log(f"resumed from checkpoint: {self.updates} updates, {self.env_steps} env steps, weights v{self.version}, "
                 + ", ".join(f"{k}={len(b)}" for k, b in self.buffers.items()))
        return True

    # ---- transitions in ------------------------------------------------------------------------
    def ingest(self, payload: bytes, journal: bool = True) -> tuple[str, int, int]:
        """Decode, de-duplicate, journal and buffer one batch → (actor_id, seq, n accepted transitions).

        Raises ``msgs_py.errors.DecodeError`` for a malformed batch (nothing is buffered then)."""
        transitions, meta = record_to_transitions(payload, self.task)
        actor, seq = str(meta["actor_id"]), int(meta["seq"])
        if self.filter.seen(actor, seq):
            self.filter.accept(actor, seq)  # counts the duplicate
            return actor, seq, 0
        if journal:
            self.journal.append(payload)
        self._buffer(actor, transitions)
        self.filter.accept(actor, seq)
        return actor, seq, len(transitions)

    def _buffer(self, actor: str, transitions) -> None:
        obs = {c: np.stack([t.obs_images[c] for t in transitions]) for c in self.task.cameras}
        nxt = {c: np.stack([t.next_images[c] for t in transitions]) for c in self.task.cameras}
        s = self.extractor.states(obs, np.stack([t.obs_proprio for t in transitions]))
        s2 = self.extractor.states(nxt, np.stack([t.next_proprio for t in transitions]))
        real = self.buffers.get("real") if self.mix.append_success_to_real else None
        collector = self._collectors.get(actor)
        if collector is None:  # buffers are fixed by now (a resume replaces them before any batch arrives)
            collector = self._collectors[actor] = EpisodeCollector(real, online=self.buffers["online"],
                                                                   gamma=self.agent_cfg.gamma)
        for i, t in enumerate(transitions):
            row = (s[i], t.action, t.reward, t.terminated, t.truncated, s2[i], t.episode_id)
            collector.add(*row, online_index=self.buffers["online"].add(*row))
            if t.terminated or t.truncated:
                success = bool(t.terminated and t.reward > 0)
                collector.end_episode(success)
                self.episodes["success" if success else "failure"] += 1
        self.env_steps += len(transitions)

    # ---- training ------------------------------------------------------------------------------
    def updates_due(self) -> int:
        if not self.agent_cfg.rl_enabled or not self.sampler.ready():
            return 0
        return max(0, updates_owed(self.pacing, self.env_steps) - self.updates)

    def train(self, max_updates: int) -> int:
        """Do up to ``max_updates`` updates that are owed; returns how many were done."""
        n = min(max_updates, self.updates_due())
        for _ in range(n):
            self.last_metrics = self.agent.update(self.sampler.sample_utd(1))
            self.updates += 1
        return n

    def weights_due(self) -> bool:
        return self.version < 0 or self.updates - self._published_at >= self.cfg.publish_every

    _published_at = 0

    def weights_snapshot(self) -> tuple[dict[str, np.ndarray], int, dict]:
        """Copy the policy arrays now (≈1 ms, on the training thread) → (arrays, version, meta).

        The slow part — encoding ≈7 MB — is ``encode_weights``, which any thread may run on the copy."""
        self.version += 1
        self._published_at = self.updates
        meta = {"method": self.cfg.method, "task": self.task.name, "state_dim": self.extractor.state_dim,
                "agent_overrides": self.agent_overrides,  # the actor checks it acts with the same agent
                # the agent's own count (offline warm-start updates included): the actor's proposal lets BC act
                # while it is 0, exactly as the in-process loop does
                "updates": self.agent.num_updates, "online_updates": self.updates,
                "env_steps": self.env_steps, "wall_s": time.monotonic() - self._start,
                "published_unix_ns": time.time_ns()}  # for the actor's weight-sync latency (same host clock)
        return self.agent.policy_arrays(), self.version, meta

    @staticmethod
    def encode_weights(snapshot: tuple[dict[str, np.ndarray], int, dict]) -> bytes:
        """A ``weights_snapshot`` as a WEIGHTS record in ``WEIGHTS_PRECISION``."""
        arrays, version, meta = snapshot
        return weights_to_record(arrays, version, meta, precision=WEIGHTS_PRECISION)

    def weights_payload(self) -> bytes:
        return self.encode_weights(self.weights_snapshot())

    def pace_payload(self) -> bytes:
        allowed = allowed_env_steps(self.pacing, self.updates) if self.agent_cfg.rl_enabled else 2**62
        return encode_record(Kind.PACE, {}, {"allowed_env_steps": int(allowed), "updates": self.updates,
                                             "env_steps": self.env_steps})

    # ---- persistence and stats ------------------------------------------------------------------
    def checkpoint_due(self) -> bool:
        return time.monotonic() - self._last_ckpt >= self.cfg.checkpoint_every_s

    def checkpoint(self) -> Path:
        state = {"filter": self.filter.to_json(), "env_steps": self.env_steps, "updates": self.updates,
                 "version": self.version, "episodes": self.episodes, "config": asdict(self.cfg)}
        path = save_checkpoint(self.run_dir, self.agent.state_arrays(), self.buffers, state)
        self.journal.truncate()
        self._last_ckpt = time.monotonic()
        return path

    def stats(self) -> dict[str, float]:
        d = {"updates": self.updates, "env_steps": self.env_steps, "weights_version": self.version,
             "duplicates": self.filter.duplicates, "episodes_success": self.episodes["success"],
             "episodes_failure": self.episodes["failure"], "updates_due": self.updates_due()}
        d.update({f"buffer_{k}": len(b) for k, b in self.buffers.items()})
        d.update({f"buffer_{k}_MB": round(b.memory_bytes / 2**20, 2) for k, b in self.buffers.items()})
        d.update({k: round(float(v), 5) for k, v in self.last_metrics.items()})
        return d

    def append_stats_csv(self) -> None:
        path = self.run_dir / "learner_stats.csv"
        d = dict(wall_s=round(time.monotonic() - self._start, 2), **self.stats())
        new = not path.exists()
        with open(path, "a", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=STATS_COLUMNS, extrasaction="ignore", restval="")
            if new:
                w.writeheader()
            w.writerow(d)

    def close(self) -> None:
        self.journal.close()
