"""The actor's step logic, free of ROS: observation in → command out, transitions to the learner.

The node feeds it complete observations, weight records, acks and pace records and publishes what
it returns. Keeping this pure makes the whole episode/transition/pacing behaviour unit-testable.
"""
from __future__ import annotations

import csv
import queue
import threading
import time
from collections import deque
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Protocol

import numpy as np

from actor_node.config import ActorConfig
from actor_node.episode import EpisodeSummary, EpisodeTracker
from actor_node.observation import Observation
from actor_node.outbox import TransitionOutbox
from msgs_py.transition_codec import transitions_to_record
from simlauncher.realtime import set_realtime
from simlauncher.task_spec import TaskSpec
from simlauncher.transition import Transition


class Policy(Protocol):
    """What the actor needs from a policy (see ``actor_node.policy.ActorPolicy``)."""

    version: int

    def act(self, obs: Observation, mode: str) -> tuple[np.ndarray, str]: ...

    def load_weights(self, arrays: dict[str, np.ndarray], meta: dict) -> None: ...

    # Optional (``ActorPolicy``): weights prepared off the control thread, swapped in between steps.
    # ``weights_ready: bool`` and ``try_swap() -> dict | None`` (meta of the weights swapped in).


class Recorder(Protocol):
    def begin(self, episode_id: int, meta: dict) -> None: ...

    def step(self, obs: Observation, action: np.ndarray | None, source: str,
             outcome: tuple[float, bool, bool] | None = None) -> None: ...

    def end(self, summary: EpisodeSummary, final_obs: Observation) -> str: ...


class BackgroundRecorder:
    """Runs a ``Recorder``'s calls in order on one worker thread, so bag I/O never delays a command.

    Measured here (128² ×2 cameras, docs/bench/system.md): ``BagRecorder.step`` p50 0.15 ms but p99 5 ms and
    max 130 ms (MCAP chunk writes), ``begin`` ~40 ms (bag directory + writer). Observations handed over are
    never mutated afterwards, so the worker may read them. A failing write is reported, not raised.
    """

    def __init__(self, recorder: Recorder, on_error: Callable[[str], None] = print, gated: bool = False):
        self.inner, self._on_error, self.gated = recorder, on_error, gated
        self._q: "queue.Queue" = queue.Queue()
        # gated: calls wait here until ``release()`` (the node calls it once the command is out), so the
        # worker's GIL-holding serialisation runs in the idle part of the period, not during a step
        self._staged: list = []
        self._thread = threading.Thread(target=self._run, name="bag-recorder", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while True:
            item = self._q.get()
            if item is None:
                self._q.task_done()
                return
            fn, args, done = item
            try:
                out = fn(*args)
                if done is not None:
                    done(out)
            except Exception as exc:  # noqa: BLE001 - a bag problem must not stop the robot
                self._on_error(f"recording failed in {getattr(fn, '__name__', fn)}: {exc!r}")
            finally:
                self._q.task_done()

    def _put(self, item) -> None:
        if self.gated:
            self._staged.append(item)
        else:
            self._q.put(item)

    def release(self) -> None:
        """Hand the staged calls to the worker (gated mode; control thread)."""
        staged, self._staged = self._staged, []
        for item in staged:
            self._q.put(item)

    def begin(self, episode_id: int, meta: dict) -> None:
        self._put((self.inner.begin, (episode_id, dict(meta)), None))

    def step(self, obs, action, source, outcome=None) -> None:
        self._put((self.inner.step, (obs, action, source, outcome), None))

    def end_then(self, summary, final_obs, done: Callable[[str], None]) -> None:
        """Close the episode's bag on the worker, then ``done(bag_path)`` there."""
        self._put((self.inner.end, (summary, final_obs), done))

    def drain(self) -> None:
        """Release what is staged and wait until every queued call ran (shutdown, tests)."""
        self.release()
        self._q.join()

    def interrupt(self) -> str:
        self.drain()
        return self.inner.interrupt()

    def close(self) -> None:
        self.drain()
        self._q.put(None)
        self._thread.join(timeout=5.0)


class DeadlinePublisher:
    """Publishes each command at a given wall-clock deadline from its own thread (``command_delay_ms``).

    The sim (and a hardware-triggered camera) stamps observations on a regular tick grid; a command sent
    at ``stamp + delay`` leaves on that same grid, so rendering, masking, DDS and inference jitter before it
    no longer reaches the robot's command period. A command computed after its deadline goes out at
    once and counts as ``late``.
    """

    def __init__(self, publish: Callable[[object], None], on_sent: Callable[[int, int], None] | None = None,
                 now_ns: Callable[[], int] = time.time_ns, realtime_priority: int = 0):
        self._publish, self._on_sent, self._now = publish, on_sent, now_ns
        self._priority = realtime_priority
        self.realtime_error: str | None = None
        self._cv = threading.Condition()
        self._item: tuple | None = None
        self._closed = False
        self.late = 0
        self.replaced = 0
        self._thread = threading.Thread(target=self._run, name="command-deadline", daemon=True)
        self._thread.start()

    def submit(self, msg, deadline_ns: int, stamp_ns: int) -> None:
        late = self._now() >= deadline_ns
        with self._cv:
            if self._item is not None:  # a newer command supersedes one still waiting (never both)
                self.replaced += 1
            self._item = None if late else (msg, deadline_ns, stamp_ns)
            self._cv.notify()
        if late:
            self.late += 1
            self._send(msg, stamp_ns)

    def _send(self, msg, stamp_ns: int) -> None:
        self._publish(msg)
        if self._on_sent is not None:
            self._on_sent(stamp_ns, self._now())

    def _run(self) -> None:
        self.realtime_error = set_realtime(self._priority)  # the wake-up at the deadline is the period
        while True:
            with self._cv:
                while not self._closed and (self._item is None or self._now() < self._item[1]):
                    wait = None if self._item is None else (self._item[1] - self._now()) / 1e9
                    self._cv.wait(wait)
                if self._closed:
                    return
                (msg, _, stamp_ns), self._item = self._item, None
            self._send(msg, stamp_ns)

    def close(self) -> None:
        with self._cv:
            self._closed = True
            self._cv.notify()
        self._thread.join(timeout=2.0)


@dataclass
class StepOutput:
    """What the node must do after one observation."""

    action: np.ndarray | None = None
    """Command to publish now (None: nothing, e.g. waiting for weights or pacing)."""
    source: str = ""
    """Which policy proposed the action (rl / bc / teleop)."""
    episode: EpisodeSummary | None = None
    """Set when this observation ended an episode."""
    reset: bool = False
    """Ask the robot to reset now."""
    stop: bool = False
    """The configured number of episodes / successes is reached."""


@dataclass
class RunningStats:
    """Success and length over the latest episodes (paper's curves: running average over 20)."""

    window: int = 20
    successes: list[float] = field(default_factory=list)
    lengths: list[int] = field(default_factory=list)

    def add(self, s: EpisodeSummary) -> None:
        self.successes = (self.successes + [float(s.success)])[-self.window:]
        self.lengths = (self.lengths + [s.steps])[-self.window:]

    @property
    def success_rate(self) -> float:
        return float(np.mean(self.successes)) if self.successes else 0.0

    @property
    def mean_length(self) -> float:
        return float(np.mean(self.lengths)) if self.lengths else 0.0


class ActorCore:
    """Episode loop, transition outbox, weight swapping and pacing of one actor."""

    def __init__(self, cfg: ActorConfig, task: TaskSpec, policy: Policy | None, recorder: Recorder | None = None,
                 clock: Callable[[], float] = time.monotonic):
        self.cfg, self.task, self.policy, self.recorder = cfg, task, policy, recorder
        self.actor_id = cfg.actor_id or f"{cfg.robot}-{uuid.uuid4().hex[:8]}"
        self.tracker = EpisodeTracker(cfg.max_episode_steps or task.max_episode_steps)
        self.outbox = TransitionOutbox(cfg.max_pending_batches, cfg.resend_after_s, clock=clock)
        self.stats = RunningStats()
        self._batch: list[Transition] = []
        self._outcome: tuple[float, bool, bool] | None = None
        self._pending_weights: tuple[dict, dict] | None = None
        self.allowed_env_steps: int | None = None  # lock-step pacing from the learner; None: unpaced
        self.env_steps = 0
        self.episodes = 0
        self.successes = 0
        self.held = {"no_weights": 0, "pacing": 0, "outbox_full": 0, "teleop": 0, "stale": 0}
        self.weight_sync_ms: deque[float] = deque(maxlen=200)
        self.timings: dict[str, deque[float]] = {}  # name -> recent durations in ms (diagnostics)
        self._csv_path = Path(cfg.run_dir) / "episodes.csv"
        self._wall_start = clock()
        self._clock = clock

    # ---- inputs from the node -------------------------------------------------------------
    def offer_weights(self, arrays: dict[str, np.ndarray], meta: dict) -> None:
        """Keep the newest weights; they are swapped in at the next step boundary (atomic)."""
        self._pending_weights = (arrays, meta)

    def on_pace(self, allowed_env_steps: int) -> None:
        self.allowed_env_steps = int(allowed_env_steps)

    @property
    def learning(self) -> bool:
        return self.cfg.mode == "train"

    @property
    def weights_version(self) -> int:
        return -1 if self.policy is None else self.policy.version

    def may_step(self) -> str | None:
        """Why the actor must hold now, or None when it may act."""
        if self.policy is not None and self.cfg.mode in ("train", "eval") and self.cfg.wait_for_weights \
                and self.policy.version < 0 and self._pending_weights is None \
                and not getattr(self.policy, "weights_ready", False):
            return "no_weights"
        if self.learning and self.allowed_env_steps is not None and self.env_steps >= self.allowed_env_steps:
            return "pacing"
        if self.learning and self.outbox.full:
            return "outbox_full"
        return None

    def start_episode(self, obs: Observation, teleop_action: np.ndarray | None = None) -> StepOutput:
        """First observation after a reset."""
        self.tracker.start(obs)
        self._outcome = None
        if self.recorder is not None:
            self.recorder.begin(self.tracker.episode_id, {
                "actor_id": self.actor_id, "mode": self.cfg.mode, "method": self.cfg.method,
                "weights_version": self.weights_version, "demo_source": self.cfg.demo_source or self.cfg.mode})
        return self._act(obs, teleop_action)

    def on_observation(self, obs: Observation, teleop_action: np.ndarray | None = None) -> StepOutput:
        """An observation inside a running episode: close the last transition, then act."""
        transition, summary = self.tracker.observe(obs)
        self._outcome = None if transition is None else (transition.reward, transition.terminated, transition.truncated)
        if transition is not None:
            self.env_steps += 1
            if self.learning:
                self._batch.append(transition)
                if len(self._batch) >= self.cfg.transitions_per_message or summary is not None:
                    self._flush_batch()
        if summary is not None:
            return self._end_episode(summary, obs)
        return self._act(obs, teleop_action)

    # ---- internals -------------------------------------------------------------------------
    def swap_weights(self) -> None:
        """Make the newest weights the acting ones. Call only from the control thread between steps
        (the node does so when the loader signals ready, and every step does so first)."""
        self._swap_weights()

    def _swap_weights(self) -> None:
        meta = None
        if self._pending_weights is not None and self.policy is not None:
            arrays, meta = self._pending_weights
            self._pending_weights = None
            self.policy.load_weights(arrays, meta)
        elif self.policy is not None and hasattr(self.policy, "try_swap"):
            meta = self.policy.try_swap()  # prepared by the background loader: O(1)
        if meta and "published_unix_ns" in meta:  # learner publish -> applied here (one host, or NTP-synced hosts)
            self.weight_sync_ms.append((time.time_ns() - int(meta["published_unix_ns"])) / 1e6)
            if "received_monotonic" in meta:  # of that: decoding + loading + waiting for a step boundary
                self.record_timing("weights_receive_to_swap", (self._clock() - meta["received_monotonic"]) * 1e3)

    def record_timing(self, name: str, ms: float) -> None:
        """Keep a duration (ms) for the ``<name>_ms_p50/p99/max`` diagnostics."""
        self.timings.setdefault(name, deque(maxlen=600)).append(float(ms))

    def _act(self, obs: Observation, teleop_action: np.ndarray | None = None) -> StepOutput:
        self._swap_weights()
        if self.cfg.mode == "teleop":
            if teleop_action is None:
                teleop_action = np.zeros(self.task.action_dim, np.float32)  # no input: hold
            action, source = np.asarray(teleop_action, np.float32), "teleop"
        else:
            action, source = self.policy.act(obs, self.cfg.mode)
        if self.recorder is not None:
            self.recorder.step(obs, action, source, self._outcome)
            self._outcome = None
        self.tracker.acted(action, source)
        return StepOutput(action=action, source=source)

    def _flush_batch(self) -> None:
        seq = self.outbox.allocate_seq()
        payload = transitions_to_record(self._batch, {"actor_id": self.actor_id, "seq": seq, "task": self.task.name})
        self.outbox.put(seq, payload, len(self._batch))
        self._batch = []

    def _end_episode(self, summary: EpisodeSummary, obs: Observation) -> StepOutput:
        self.episodes += 1
        self.successes += int(summary.success)
        self.stats.add(summary)
        row = self._csv_row(summary)  # the counters now, whenever the bag is closed
        if isinstance(self.recorder, BackgroundRecorder):
            self.recorder.step(obs, None, "", self._outcome)
            self.recorder.end_then(summary, obs, lambda bag: self._write_csv_row(row, bag))
        elif self.recorder is not None:
            self.recorder.step(obs, None, "", self._outcome)
            self._write_csv_row(row, self.recorder.end(summary, obs))
        else:
            self._write_csv_row(row, "")
        stop = (self.cfg.max_episodes and self.episodes >= self.cfg.max_episodes) or \
               (self.cfg.max_env_steps and self.env_steps >= self.cfg.max_env_steps) or \
               (self.cfg.mode == "collect" and self.successes >= self.cfg.collect_successes)
        return StepOutput(episode=summary, reset=not stop, stop=bool(stop))

    def _csv_row(self, s: EpisodeSummary) -> list:
        return [s.episode_id, self.env_steps, round(self._clock() - self._wall_start, 2), int(s.success),
                s.steps, round(self.stats.success_rate, 4), round(self.stats.mean_length, 2),
                self.weights_version, s.sources.get("bc", 0), s.sources.get("rl", 0)]

    def _write_csv_row(self, row: list, bag: str) -> None:
        self._csv_path.parent.mkdir(parents=True, exist_ok=True)
        new = not self._csv_path.exists()
        with open(self._csv_path, "a", newline="") as fh:
            w = csv.writer(fh)
            if new:
                w.writerow(["episode", "env_steps", "wall_s", "success", "length", "success_rate_20",
                            "length_20", "weights_version", "bc_actions", "rl_actions", "bag"])
            w.writerow([*row, bag])

    def write_summary(self) -> Path:
        """``run_dir/actor_summary.json``: counters at shutdown (what was sent, acked, still pending)."""
        import json
        path = Path(self.cfg.run_dir) / "actor_summary.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps({"actor_id": self.actor_id, **self.diagnostics()}, indent=1))
        return path

    def diagnostics(self) -> dict[str, float]:
        d = dict(self.outbox.stats())
        d.update({f"held_{k}": v for k, v in self.held.items()})
        d.update(env_steps=self.env_steps, episodes=self.episodes, successes=self.successes,
                 success_rate_20=self.stats.success_rate, weights_version=self.weights_version)
        if self.weight_sync_ms:
            d.update(weight_sync_ms_p50=round(float(np.percentile(self.weight_sync_ms, 50)), 2),
                     weight_sync_ms_p99=round(float(np.percentile(self.weight_sync_ms, 99)), 2),
                     weight_sync_ms_max=round(float(max(self.weight_sync_ms)), 2))
        for name, values in list(self.timings.items()):
            if values:
                v = np.asarray(values)
                d.update({f"{name}_ms_p50": round(float(np.percentile(v, 50)), 2),
                          f"{name}_ms_p99": round(float(np.percentile(v, 99)), 2),
                          f"{name}_ms_max": round(float(v.max()), 2)})
        return d
