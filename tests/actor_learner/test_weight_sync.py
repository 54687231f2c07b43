"""Weight sync off the control thread (issue 6): float16 records keep the proposal's Q ranking, the
background loader prepares a spare agent that is swapped in only between steps and never blocks the
loop, bad records are counted, and bag writing runs behind the loop in order."""
import csv
import threading
import time

import numpy as np
import pytest
import torch

from actor_node.config import ActorConfig
from actor_node.core import ActorCore, BackgroundRecorder
from actor_node.observation import Observation
from actor_node.policy import ActorPolicy, WeightLoader
from msgs_py.errors import DecodeError
from msgs_py.transition_codec import record_to_weights, weights_to_record
from simlauncher.task_spec import get_task

TASK = get_task("pick_place")


@pytest.fixture(scope="module")
def bc_path(tmp_path_factory):
    from simlauncher.nn.encoder import EncoderConfig, ImageEncoder
    from simlauncher.nn.heads import BCHead
    from simlauncher.rl.bc_io import save_bc_export

    enc = ImageEncoder(EncoderConfig(num_cameras=len(TASK.cameras)))
    return str(save_bc_export(tmp_path_factory.mktemp("bc") / "bc.rec", enc, BCHead(enc.out_dim + TASK.proprio_dim, TASK), TASK))


def _trained_like(policy, seed=0):
    """Policy arrays moved away from their initialisation, as training does (bigger, less regular values)."""
    rng = np.random.default_rng(seed)
    return {k: (v + rng.normal(0, 0.2, v.shape)).astype(v.dtype) if v.dtype == np.float32 else v
            for k, v in policy.agent.policy_arrays().items()}


def _decode(data):
    arrays, version, meta = record_to_weights(data)
    return arrays, dict(meta, version=version)


def test_float16_weights_keep_the_proposal_q_ranking(bc_path):
    ref, half = ActorPolicy(TASK, "simlauncher", bc_path), ActorPolicy(TASK, "simlauncher", bc_path)
    arrays = _trained_like(ref)
    rec32 = weights_to_record(arrays, 1, {"updates": 5})
    rec16 = weights_to_record(arrays, 1, {"updates": 5}, precision="float16")
    assert len(rec16) < 0.55 * len(rec32)
    for pol, rec in ((ref, rec32), (half, rec16)):
        a, meta = _decode(rec)
        assert all(v.dtype != np.float16 for v in a.values())
        pol.load_weights(a, meta)
    states = torch.as_tensor(np.random.default_rng(1).normal(0, 1, (300, ref.extractor.state_dim)), dtype=torch.float32)
    q32, q16, d_act = [], [], []
    for s in states:
        a_bc = ref.bc.act_tensor(s[None])
        a32, qa = ref.agent.act_and_score(s[None], a_bc, deterministic=True)
        a16, qb = half.agent.act_and_score(s[None], a_bc, deterministic=True)
        q32.append(qa.numpy()), q16.append(qb.numpy()), d_act.append(float((a32 - a16).abs().max()))
    q32, q16 = np.array(q32), np.array(q16)
    scale = np.abs(q32).max()
    assert np.abs(q32 - q16).max() < 1e-2 * scale
    assert max(d_act) < 2e-2  # the deterministic RL action (tanh-squashed) barely moves
    clear = np.abs(q32[:, 0] - q32[:, 1]) > 2e-2 * scale  # rankings decided by more than the rounding
    assert clear.sum() > 100
    np.testing.assert_array_equal(q32[clear].argmax(1), q16[clear].argmax(1))


def test_float16_leaves_out_of_range_arrays_float32_and_old_readers_still_load():
    arrays = {"small": np.array([0.5, -2.0], np.float32), "huge": np.array([1e6], np.float32),
              "count": np.array([3], np.int64)}
    out, version, meta = record_to_weights(weights_to_record(arrays, 4, precision="float16"))
    assert version == 4 and "float16" not in meta
    np.testing.assert_array_equal(out["huge"], arrays["huge"]) and out["count"].dtype == np.int64
    assert out["small"].dtype == np.float32 and np.allclose(out["small"], arrays["small"])
    with pytest.raises(ValueError, match="precision"):
        weights_to_record(arrays, 1, precision="bfloat16")


def test_loader_prepares_in_the_background_and_swaps_only_between_steps(bc_path):
    pol = ActorPolicy(TASK, "simlauncher", bc_path)
    errors = []
    loader = WeightLoader(_decode, pol.prepare, errors.append)
    try:
        arrays = _trained_like(pol)
        loader.submit(weights_to_record(arrays, 7, {"updates": 3, "env_steps": 40}, precision="float16"))
        assert loader.wait_idle()
        assert pol.weights_ready and pol.version == -1  # loaded into the spare, not acting yet
        acting = pol.agent
        meta = pol.try_swap()
        assert meta["version"] == 7 and pol.version == 7 and pol.env_step == 40
        assert pol.agent is not acting and pol.proposal.agent is pol.agent and not pol.weights_ready
        got = pol.agent.actor.state_dict()
        key = next(k for k in arrays if k.startswith("actor."))
        assert np.allclose(got[key[len("actor."):]].numpy(), arrays[key], atol=1e-2)
        # malformed and mis-shaped records are counted and leave the acting weights alone
        loader.submit(b"SLRC" + b"\x01" * 40)
        loader.submit(weights_to_record({"actor.bogus": np.zeros(3, np.float32)}, 8))
        assert loader.wait_idle()
        assert len(errors) + loader.skipped == 2 and any(isinstance(e, DecodeError) or isinstance(e, KeyError) for e in errors)
        assert pol.try_swap() is None and pol.version == 7
    finally:
        loader.close()


def test_swap_never_waits_for_a_loader_that_is_writing(bc_path):
    pol = ActorPolicy(TASK, "simlauncher", bc_path)
    pol.prepare(_trained_like(pol), {"version": 1})
    with pol._lock:  # the loader is writing the spare right now
        # the control thread asks; a blocking acquire would wait for this lock, which is held until the check ends
        result = []
        control = threading.Thread(target=lambda: result.append(pol.try_swap()), daemon=True)
        control.start()
        control.join(timeout=5.0)
        assert not control.is_alive() and result == [None]
    assert pol.try_swap()["version"] == 1


class _SwapPolicy:
    def __init__(self):
        self.version, self.weights_ready, self._meta = -1, False, None

    def try_swap(self):
        if not self.weights_ready:
            return None
        self.weights_ready, self.version = False, self._meta["version"]
        return self._meta

    def act(self, obs, mode):
        return np.array([0.1, 0, 0, 0], np.float32), "rl"


class _SlowRecorder:
    """Blocks in ``begin`` until the test lets it go: the loop must not wait for it."""

    def __init__(self):
        self.calls, self.thread, self.go = [], set(), threading.Event()

    def begin(self, episode_id, meta):
        assert self.go.wait(10)
        self.calls.append("begin")
        self.thread.add(threading.get_ident())

    def step(self, obs, action, source, outcome=None):
        self.calls.append("step")

    def end(self, summary, final_obs):
        self.calls.append("end")
        return "/bags/ep_0"


def _obs(step, success=False):
    img = np.zeros((8, 8, 3), np.uint8)
    return Observation(1000 + step, {"front": img, "side": img}, np.zeros(4, np.float32), success, step)


def test_core_steps_on_prepared_weights_and_records_behind_the_loop(tmp_path):
    pol, rec = _SwapPolicy(), _SlowRecorder()
    bg = BackgroundRecorder(rec)
    core = ActorCore(ActorConfig(bc_policy="unused", run_dir=str(tmp_path)), TASK, pol, bg)
    assert core.may_step() == "no_weights"
    pol._meta = {"version": 3, "published_unix_ns": time.time_ns(), "received_monotonic": time.monotonic()}
    pol.weights_ready = True
    assert core.may_step() is None
    core.start_episode(_obs(0))
    core.on_observation(_obs(1))
    out = core.on_observation(_obs(2, success=True))  # returned while the bag writer is still blocked
    assert rec.calls == []
    rec.go.set()
    assert out.episode.success and core.weights_version == 3 and len(core.weight_sync_ms) == 1
    bg.close()
    assert rec.calls == ["begin", "step", "step", "step", "end"] and threading.get_ident() not in rec.thread
    rows = list(csv.DictReader(open(tmp_path / "episodes.csv")))
    assert rows[0]["bag"] == "/bags/ep_0" and rows[0]["weights_version"] == "3"
    assert "weights_receive_to_swap_ms_p99" in core.diagnostics()


def test_deadline_publisher_sends_on_the_stamp_grid_and_counts_late_commands():
    from actor_node.core import DeadlinePublisher

    sent, deadlines = [], {}
    pub = DeadlinePublisher(lambda m: sent.append((m, time.time_ns())))
    try:
        # Stamps 200 ms apart, each command due 100 ms after its stamp: room for this thread to be scheduled
        # late (before the deadline) and for the publisher thread to wake late (before the next command
        # supersedes the waiting one) on a loaded machine; 60/40 ms left each only 16-28 ms.
        t0 = time.time_ns()
        for k in range(5):  # commands computed with 0/12/24 ms jitter
            stamp = t0 + k * 200_000_000
            while time.time_ns() < stamp + (k % 3) * 12_000_000:
                time.sleep(0.001)
            deadlines[k] = stamp + 100_000_000
            pub.submit(k, deadlines[k], stamp)
        deadline = time.monotonic() + 5.0
        while len(sent) < 5 and time.monotonic() < deadline:  # the last one is out (not a fixed sleep)
            time.sleep(0.001)
        pub.submit("superseded", time.time_ns() + 200_000_000, 0)
        pub.submit("late", time.time_ns() - 1, 0)
        time.sleep(0.3)  # past the superseded command's deadline: it must never go out
    finally:
        pub.close()
    assert [m for m, _ in sent] == [0, 1, 2, 3, 4, "late"] and pub.late == 1 and pub.replaced == 1
    after = np.array([t - deadlines[m] for m, t in sent[:5]]) / 1e6  # ms after each deadline
    assert np.all(after >= 0) and np.median(after) < 3.0, after  # on the grid, not 0/12/24 ms of jitter


def test_actor_acts_with_its_overrides_and_refuses_weights_trained_under_others(bc_path):
    pol = ActorPolicy(TASK, "simlauncher", bc_path, agent_overrides="proposal_margin=0.02,critic_hidden=[64,64]")
    assert pol.agent_cfg.proposal_margin == 0.02 and pol.agent_cfg.critic_hidden == (64, 64)
    arrays = pol.agent.policy_arrays()
    pol.prepare(arrays, {"version": 1, "agent_overrides": {"proposal_margin": 0.02, "critic_hidden": [64, 64]}})
    assert pol.try_swap() is not None and pol.version == 1
    with pytest.raises(ValueError, match="start both with the same agent_overrides"):
        pol.prepare(arrays, {"version": 2, "agent_overrides": {"proposal_margin": 0.0}})
    assert not pol.weights_ready and pol.version == 1  # the refused record left the acting weights alone
