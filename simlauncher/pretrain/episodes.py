"""Sim-state episodes: what collection and state-policy training store before rendering.

An episode is stored as an un-rendered episode bag (``msgs_py.bag_io``, sim_state topic): MuJoCo states (``env.get_state()``, T+1 of them) plus the actions taken, so it
can be **post-rendered** later (``env.set_state(s)`` + ``env.render_observation()``), with any camera
jitter — the paper's hybrid demos (Takeaway 3) and, uniformly, the success-only demos too.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from simlauncher.task_spec import TaskSpec, get_task

CONTROL_PERIOD_NS = 100_000_000  # 10 Hz control (paper §IV): bag stamps advance by one period per step
T0_NS = 1_000_000_000


@dataclass
class SimEpisode:
    """One episode as simulator states, proprio and actions (no images yet)."""

    task: str
    """Task id."""
    sim_states: np.ndarray
    """float64[T+1, D] ``env.get_state()`` before each step and after the last."""
    proprio: np.ndarray
    """float32[T+1, P] proprio of each observation."""
    actions: np.ndarray
    """float32[T, A] env actions (TaskSpec.action_names layout)."""
    rewards: np.ndarray
    """float32[T] sparse env rewards."""
    terminated: np.ndarray
    """bool[T]."""
    truncated: np.ndarray
    """bool[T]."""
    meta: dict = field(default_factory=dict)
    """source, profile, reset seed, success, training step, ..."""

    @property
    def success(self) -> bool:
        return bool(self.meta.get("success", False))

    def __len__(self) -> int:
        return int(self.actions.shape[0])

    def save(self, path: str | Path) -> Path:
        """Write an un-rendered episode bag (sim_state topic, no images), as ``msgs_py.bag_io`` defines."""
        return write_episode_bag(path, self, images=None)

    @classmethod
    def load(cls, path: str | Path, task: str | None = None) -> "SimEpisode":
        """Read an episode bag that carries sim states (rendered or not); errors name the bag."""
        from msgs_py.bag_io import read_episode_bag
        from msgs_py.errors import decode_error

        ep = read_episode_bag(path, get_task(task) if task else None, require_images=False)
        if ep.sim_states is None:
            raise decode_error("missing_topic", f"bag {path}: no sim_state topic, so it cannot be post-rendered "
                                                "(only bags from `pretrain state`/`pretrain collect` can)")
        return cls(ep.task, ep.sim_states, ep.proprio, ep.actions, ep.rewards, ep.terminated, ep.truncated,
                   {**ep.meta, "success": ep.success})


def joint_state_of(task: TaskSpec, proprio: np.ndarray) -> tuple[list[str], np.ndarray, np.ndarray]:
    """(joint names, positions, tcp xyz) whose ``build_proprio`` is exactly ``proprio`` (bag round trip)."""
    names = [n for n in task.proprio if n not in ("tcp_x", "tcp_y", "tcp_z")]
    idx = [task.proprio.index(n) for n in names]
    tcp = np.asarray([proprio[task.proprio.index(k)] for k in ("tcp_x", "tcp_y", "tcp_z")], np.float64)
    return names, np.asarray(proprio, np.float64)[idx], tcp


def write_episode_bag(path: str | Path, ep: SimEpisode, images: list[dict] | None, extra_meta: dict | None = None) -> Path:
    """One episode -> one MCAP bag with the live recorder's topics; ``images[t]`` = masked frames of obs t."""
    from msgs_py.bag_io import EpisodeBagWriter

    task = get_task(ep.task)
    meta = {k: v for k, v in ep.meta.items() if k not in ("success", "task", "steps", "cameras", "robot", "bag_schema", "has_images")}
    writer = EpisodeBagWriter(path, task, meta=meta, record_sim_state=True)
    try:
        for t in range(len(ep) + 1):
            names, pos, tcp = joint_state_of(task, ep.proprio[t])
            last = t == len(ep)
            writer.write_step(T0_NS + t * CONTROL_PERIOD_NS, None if images is None else images[t], names, pos, tcp,
                              action=None if last else ep.actions[t],
                              reward=0.0 if last else float(ep.rewards[t]),
                              terminated=False if last else bool(ep.terminated[t]),
                              truncated=False if last else bool(ep.truncated[t]),
                              success=bool(ep.success and last), sim_state=ep.sim_states[t])
    except BaseException:
        writer.abort()
        raise
    return writer.close(ep.success, extra_meta)


class EpisodeRecorder:
    """Accumulates one env's states/actions while it steps."""

    def __init__(self, task: str, meta: dict):
        self.task, self.meta = task, dict(meta)
        self.states: list[np.ndarray] = []
        self.proprio: list[np.ndarray] = []
        self.actions: list[np.ndarray] = []
        self.rewards: list[float] = []
        self.terms: list[bool] = []
        self.truncs: list[bool] = []
        self.success = False

    def start(self, env, obs: dict) -> None:
        self.states.append(np.asarray(env.get_state(), np.float64).copy())
        self.proprio.append(np.asarray(obs["proprio"], np.float32).copy())

    def step(self, env, obs, action, reward, terminated, truncated, info) -> None:
        self.states.append(np.asarray(env.get_state(), np.float64).copy())
        self.proprio.append(np.asarray(obs["proprio"], np.float32).copy())
        self.actions.append(np.asarray(action, np.float32))
        self.rewards.append(float(reward))
        self.terms.append(bool(terminated))
        self.truncs.append(bool(truncated))
        self.success = self.success or bool(info.get("success", False))

    def finish(self) -> SimEpisode:
        return SimEpisode(self.task, np.stack(self.states), np.stack(self.proprio), np.stack(self.actions).astype(np.float32),
                          np.asarray(self.rewards, np.float32), np.asarray(self.terms, bool),
                          np.asarray(self.truncs, bool), {**self.meta, "success": self.success, "length": len(self.actions)})


def run_episode(env, task: str, act: Callable[[dict], np.ndarray], seed: int, meta: dict | None = None,
                max_steps: int | None = None,
                perturb: Callable[[np.ndarray], np.ndarray] | None = None,
                drive: Callable[[dict], np.ndarray] | None = None,
                stop: Callable[[dict], bool] | None = None) -> SimEpisode:
    """Roll ``act(obs) -> action`` out for one episode from ``env.reset(seed=seed)``, recording states.

    With ``perturb``, the env executes ``perturb(action)`` while the stored action stays ``act``'s label
    (DART, Laskey et al. 2017: the demos visit the states a slightly wrong learner reaches, labelled with the
    expert's correction). With ``drive``, the env executes ``drive(obs)`` (then ``perturb``, if given) and
    ``act`` only labels (DAgger, Ross et al. 2011: the learner's own states, labelled by the expert); ``act``
    is called first, so a labeller that reads the env sees the state the observation came from. ``stop(info)``
    true after a step ends the recording there (neither terminated nor truncated)."""
    obs, _ = env.reset(seed=int(seed))
    rec = EpisodeRecorder(task, {**(meta or {}), "seed": int(seed)})
    rec.start(env, obs)
    for _ in range(max_steps or 10**9):
        action = np.asarray(act(obs), np.float32)
        executed = action if drive is None else np.asarray(drive(obs), np.float32)
        executed = executed if perturb is None else np.asarray(perturb(executed), np.float32)
        obs, reward, terminated, truncated, info = env.step(executed)
        rec.step(env, obs, action, reward, terminated, truncated, info)
        if terminated or truncated or (stop is not None and stop(info)):
            break
    return rec.finish()
