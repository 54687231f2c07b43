"""The actor's policy: frozen encoder → state; RL actor and BC head proposed by ``ActionProposal``.

The actor builds the same agent the learner trains (``method_config``) and only ever loads streamed
arrays into it, so actor and learner cannot disagree about network shapes.

Weights are double-buffered (issue 6: weight decoding must never stall the 10 Hz loop): a streamed
record is decoded and loaded into a *spare* agent by ``WeightLoader``'s background thread, and the
control thread swaps the spare in with one reference assignment between two steps (``try_swap``).
"""
from __future__ import annotations

import json
import threading
import time
from collections import deque
from typing import Callable

import numpy as np
import torch

from actor_node.observation import Observation
from simlauncher.nn.features import FeatureExtractor
from simlauncher.rl.bc_io import load_bc_export
from simlauncher.rl.agent import Agent
from simlauncher.rl.config import parse_agent_overrides
from simlauncher.rl.methods import method_config
from simlauncher.rl.proposal import ActionProposal, BetaSchedule
from simlauncher.task_spec import TaskSpec


class ActorPolicy:
    """``act(obs, mode) -> (action, source)``; ``prepare(arrays, meta)`` (any thread) loads weights into
    the spare agent, ``try_swap()`` (control thread, between steps) makes them the acting ones."""

    def __init__(self, task: TaskSpec, method: str, bc_path: str, seed: int = 0, agent_overrides: str = ""):
        torch.set_num_threads(1)  # leave the other core to the learner and the sim (DESIGN.md §4)
        self.task = task
        encoder, self.bc = load_bc_export(bc_path, task)
        self.extractor = FeatureExtractor(encoder, task)
        overrides = parse_agent_overrides(agent_overrides)
        self.agent_cfg, _ = method_config(method, task, **overrides)
        self.agent_overrides = json.loads(json.dumps(overrides))  # tuples as lists, as weights records carry them
        self.agent = Agent(self.agent_cfg, task, self.extractor.state_dim, bc_policy=self.bc, seed=seed)
        self._spare = Agent(self.agent_cfg, task, self.extractor.state_dim, bc_policy=self.bc, seed=seed)
        self._spare.gen = self.agent.gen  # one exploration RNG stream whichever buffer acts
        proposer = self.bc if self.agent_cfg.action_proposal else None
        self.proposal = ActionProposal(self.agent, proposer, BetaSchedule(self.agent_cfg.beta), seed=seed)
        self._lock = threading.Lock()  # held while the spare is written; the control thread never waits on it
        self._ready: dict | None = None  # meta of the weights loaded into the spare, not yet swapped in
        self.version = -1
        self.env_step = 0
        self.last_probs = np.array([1.0, 0.0])

    @property
    def weights_ready(self) -> bool:
        """New weights wait in the spare buffer (the next step boundary swaps them in)."""
        return self._ready is not None

    def prepare(self, arrays: dict[str, np.ndarray], meta: dict) -> None:
        """Load streamed arrays into the spare agent (slow: call off the control thread).

        Raises ``KeyError``/``ValueError`` naming the array when the record does not fit the networks, and
        ``ValueError`` when the learner trains under other agent overrides than this actor acts with."""
        self._check_overrides(meta)
        with self._lock:
            self._ready = None  # the spare is being overwritten: not swappable until done
            self._spare.load_policy_arrays(arrays)
            self._spare.num_updates = int(meta.get("updates", self._spare.num_updates))  # 0: critic untrained
            self._ready = dict(meta)

    def _check_overrides(self, meta: dict) -> None:
        theirs = meta.get("agent_overrides")
        if theirs is None:  # a learner from before the parameter existed: nothing to compare
            return
        if theirs != self.agent_overrides:
            raise ValueError(f"the learner trains with agent_overrides {theirs}, this actor acts with "
                             f"{self.agent_overrides}: "
                             "start both with the same agent_overrides parameter")

    def try_swap(self) -> dict | None:
        """Swap prepared weights in (O(1)); returns their meta, or None when none are ready or the loader
        is writing the spare right now (then the next step swaps; the loop never blocks on the loader)."""
        if self._ready is None or not self._lock.acquire(blocking=False):
            return None
        try:
            meta, self._ready = self._ready, None
            if meta is None:
                return None
            self.agent, self._spare = self._spare, self.agent
            self.proposal.agent = self.agent
        finally:
            self._lock.release()
        self.version = int(meta.get("version", self.version + 1))
        # β follows the run's env-step count, also for an actor that joined or restarted late
        self.env_step = max(self.env_step, int(meta.get("env_steps", 0)))
        return meta

    def load_weights(self, arrays: dict[str, np.ndarray], meta: dict) -> None:
        """Synchronous load + swap (tests, tools); the node uses ``WeightLoader`` + ``try_swap``."""
        self.prepare(arrays, meta)
        while self.try_swap() is None:  # only fails while another thread holds the lock
            time.sleep(0.001)

    def act(self, obs: Observation, mode: str) -> tuple[np.ndarray, str]:
        state = self.extractor.obs_to_state({"images": obs.images, "proprio": obs.proprio})
        if mode == "collect" or not self.agent_cfg.rl_enabled:
            return self.bc.act(state[None])[0].astype(np.float32), "bc"
        result = self.proposal.propose(state, self.env_step, deterministic=(mode == "eval"))
        if mode == "train":
            self.env_step += 1
        self.last_probs = result.probs
        return np.asarray(result.action, np.float32), result.source


class WeightLoader:
    """Decodes weight records and prepares them on a policy in one background thread; newest wins.

    ``submit(data)`` only stores a reference (the DDS callback returns at once); records that arrive
    while one is being decoded replace each other, so a slow actor skips versions instead of queueing.
    ``decode(data) -> (arrays, meta)`` raises for bad records; ``on_error(exc)`` then counts it.
    ``on_ready()`` (loader thread) tells the control thread that a swap is possible now.
    """

    def __init__(self, decode: Callable, prepare: Callable[[dict, dict], None],
                 on_error: Callable[[BaseException], None], on_ready: Callable[[], None] | None = None,
                 name: str = "weight-loader", realtime_priority: int = 0):
        self._decode, self._prepare, self._on_error, self._on_ready = decode, prepare, on_error, on_ready
        self._priority = realtime_priority
        self.realtime_error: str | None = None
        self._cv = threading.Condition()
        self._next: tuple | None = None
        self._busy = False
        self._closed = False
        self.skipped = 0
        self.loaded = 0
        self.load_ms: deque[float] = deque(maxlen=200)
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def submit(self, data, received_monotonic: float | None = None) -> None:
        with self._cv:
            if self._next is not None:
                self.skipped += 1
            self._next = (data, time.monotonic() if received_monotonic is None else received_monotonic)
            self._cv.notify()

    @property
    def pending(self) -> bool:
        """A record is queued or being decoded."""
        return self._next is not None or self._busy

    def _run(self) -> None:
        if self._priority > 0:
            from simlauncher.realtime import set_realtime
            self.realtime_error = set_realtime(self._priority)
        while True:
            with self._cv:
                while self._next is None and not self._closed:
                    self._cv.wait()
                if self._closed:
                    return
                (data, received), self._next = self._next, None
                self._busy = True
            try:
                self._load_one(data, received)
            finally:
                self._busy = False

    def _load_one(self, data, received: float) -> None:
        t0 = time.perf_counter()
        try:
            arrays, meta = self._decode(data)
            self._prepare(arrays, dict(meta, received_monotonic=received))
        except Exception as exc:  # noqa: BLE001 - any bad record is counted, never kills the actor
            self._on_error(exc)
            return
        self.loaded += 1
        self.load_ms.append((time.perf_counter() - t0) * 1e3)
        if self._on_ready is not None:
            self._on_ready()

    def wait_idle(self, timeout: float = 5.0) -> bool:
        """Block until nothing is queued or loading (tests, shutdown)."""
        deadline = time.monotonic() + timeout
        while self.pending and time.monotonic() < deadline:
            time.sleep(0.002)
        return not self.pending

    def close(self) -> None:
        with self._cv:
            self._closed = True
            self._cv.notify()
        self._thread.join(timeout=2.0)
