"""ActorCore bookkeeping without ROS: weight swaps at step boundaries, pacing and outbox holds,
collect-mode stop, episode CSV, transitions in the outbox decode back."""
import csv

import numpy as np

from actor_node.config import ActorConfig
from actor_node.core import ActorCore
from actor_node.observation import Observation
from msgs_py.transition_codec import record_to_transitions
from simlauncher.task_spec import get_task

TASK = get_task("pick_place")


class ConstantPolicy:
    """A policy whose action is its weights' value: shows which weights acted at each step."""

    def __init__(self):
        self.version, self.value = -1, 0.0

    def load_weights(self, arrays, meta):
        self.version, self.value = int(meta["version"]), float(arrays["value"][0])

    def act(self, obs, mode):
        return np.array([self.value, 0, 0, 0], np.float32), "rl"


def _obs(step, success=False):
    img = np.full((8, 8, 3), step % 255, np.uint8)
    return Observation(1000 + step, {"front": img, "side": img}, np.zeros(4, np.float32), success, step)


def _core(tmp_path, **kw):
    cfg = ActorConfig(bc_policy="unused", run_dir=str(tmp_path), **kw)
    return ActorCore(cfg, TASK, ConstantPolicy())


def test_weights_swap_only_between_steps_and_actor_waits_for_first_weights(tmp_path):
    core = _core(tmp_path)
    assert core.may_step() == "no_weights"
    core.offer_weights({"value": np.array([0.1], np.float32)}, {"version": 0})
    assert core.may_step() is None
    out = core.start_episode(_obs(0))
    assert out.action[0] == np.float32(0.1) and core.weights_version == 0
    core.offer_weights({"value": np.array([0.2], np.float32)}, {"version": 1})
    core.offer_weights({"value": np.array([0.3], np.float32)}, {"version": 2})  # newest wins
    out = core.on_observation(_obs(1))
    assert out.action[0] == np.float32(0.3) and core.weights_version == 2


def test_pacing_and_full_outbox_hold_the_robot(tmp_path):
    core = _core(tmp_path, max_pending_batches=2)
    core.offer_weights({"value": np.array([0.0], np.float32)}, {"version": 0})
    core.start_episode(_obs(0))
    core.on_pace(1)
    core.on_observation(_obs(1))
    assert core.may_step() == "pacing"
    core.on_pace(100)
    core.on_observation(_obs(2))
    assert core.may_step() == "outbox_full"
    core.outbox.ack([0, 1])
    assert core.may_step() is None and core.outbox.pending == 0


def test_transitions_reach_the_outbox_with_terminal_flags(tmp_path):
    core = _core(tmp_path)
    core.offer_weights({"value": np.array([0.5], np.float32)}, {"version": 0})
    core.start_episode(_obs(0))
    core.on_observation(_obs(1))
    out = core.on_observation(_obs(2, success=True))
    assert out.episode.success and out.reset
    payloads = [b.payload for b in core.outbox.due()]
    trs = [t for p in payloads for t in record_to_transitions(p, TASK)[0]]
    assert [t.terminated for t in trs] == [False, True] and [t.reward for t in trs] == [0.0, 1.0]
    rows = list(csv.DictReader(open(tmp_path / "episodes.csv")))
    assert rows[0]["success"] == "1" and rows[0]["length"] == "2"


def test_collect_mode_stops_after_enough_successes(tmp_path):
    core = _core(tmp_path, mode="collect", collect_successes=2)
    outs = []
    for _ in range(2):
        core.start_episode(_obs(0))
        outs.append(core.on_observation(_obs(1, success=True)))
    assert not outs[0].stop and outs[1].stop and not outs[1].reset
    assert core.outbox.pending == 0  # collect mode sends nothing to a learner


def test_step_budget_stops_at_the_end_of_the_episode_that_reaches_it(tmp_path):
    core = _core(tmp_path, max_env_steps=3)
    core.offer_weights({"value": np.array([0.0], np.float32)}, {"version": 0})
    core.start_episode(_obs(0))
    assert not core.on_observation(_obs(1)).stop
    first = core.on_observation(_obs(2, success=True))  # 2 steps: under the budget, next episode starts
    assert first.reset and not first.stop
    core.start_episode(_obs(0))
    assert core.on_observation(_obs(1)).episode is None  # step 3 reached mid-episode: the episode goes on
    last = core.on_observation(_obs(2, success=True))
    assert last.stop and not last.reset and core.env_steps == 4
    rows = list(csv.DictReader(open(tmp_path / "episodes.csv")))
    assert [r["env_steps"] for r in rows] == ["2", "4"]


def test_timing_parameters_are_validated_with_their_names(tmp_path):
    import pytest

    from actor_node.mask_tracker.config import MaskTrackerConfig

    with pytest.raises(ValueError, match="realtime_priority"):
        ActorConfig(bc_policy="unused", run_dir=str(tmp_path), realtime_priority=120)
    with pytest.raises(ValueError, match="max_env_steps"):
        ActorConfig(bc_policy="unused", run_dir=str(tmp_path), max_env_steps=-1)
    with pytest.raises(ValueError, match="command_delay_ms"):
        ActorConfig(bc_policy="unused", run_dir=str(tmp_path), command_delay_ms=-1.0)
    with pytest.raises(ValueError, match="realtime_worker_priority"):  # workers must stay below the loop
        ActorConfig(bc_policy="unused", run_dir=str(tmp_path), realtime_priority=20, realtime_worker_priority=25)
    with pytest.raises(ValueError, match="realtime_priority"):
        MaskTrackerConfig(realtime_priority=-3)
