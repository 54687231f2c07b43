"""LearnerService without ROS: exactly-once ingest, journal replay after a crash, checkpoint/resume,
pacing, clear errors for missing inputs."""
import numpy as np
import pytest

from learner_node.config import LearnerConfig
from learner_node.service import LearnerService
from msgs_py.errors import DecodeError
from msgs_py.transition_codec import record_to_weights, transitions_to_record
from simlauncher.task_spec import get_task
from simlauncher.testing.artifacts import make_random_artifacts
from simlauncher.transition import Transition

TASK = get_task("pick_place")


@pytest.fixture(scope="module")
def art(tmp_path_factory):
    return make_random_artifacts(tmp_path_factory.mktemp("art"), episodes=1)


def _batch(seq, n=3, actor="a1", success_at=None):
    rng = np.random.default_rng(seq)
    img = lambda: {c: rng.integers(0, 255, (64, 64, 3), dtype=np.uint8) for c in TASK.cameras}  # noqa: E731
    trs = [Transition(img(), np.zeros(4, np.float32), np.array([0.1, 0, 0, 0], np.float32),
                      float(i == success_at), i == success_at, False, img(), np.zeros(4, np.float32),
                      episode_id=seq, step=i) for i in range(n)]
    return transitions_to_record(trs, {"actor_id": actor, "seq": seq})


def _cfg(art, tmp_path, **kw):
    # the warm start runs, small (full size: minutes)
    kw = {"offline_updates": 2, "actor_bc_init_steps": 2, "real_demos": [art["demos"]], **kw}
    return LearnerConfig(bc_policy=art["bc"], sim_demos=[art["demos"]],
                         run_dir=str(tmp_path), warmup_steps=4, checkpoint_every_s=1e9, **kw)


def test_each_batch_enters_the_buffer_once_and_survives_a_crash(art, tmp_path):
    svc = LearnerService(_cfg(art, tmp_path))
    assert svc.ingest(_batch(0))[2] == 3
    assert svc.ingest(_batch(0))[2] == 0  # a resend after a lost ack
    svc.ingest(_batch(1))
    svc.checkpoint()
    svc.ingest(_batch(2))  # journalled, not yet in a checkpoint
    del svc  # crash: no final checkpoint
    again = LearnerService(_cfg(art, tmp_path))
    assert len(again.buffers["online"]) == 9 and again.env_steps == 9
    assert again.ingest(_batch(2))[2] == 0 and again.filter.duplicates >= 1


def test_successful_online_episode_grows_d_real_and_pacing_follows_updates(art, tmp_path):
    svc = LearnerService(_cfg(art, tmp_path, utd=1.0, max_lag_steps=2))
    real0 = len(svc.buffers["real"])
    svc.ingest(_batch(0, n=3, success_at=2))
    assert len(svc.buffers["real"]) == real0 + 3
    svc.ingest(_batch(1, n=3))  # no episode end: not appended yet
    assert len(svc.buffers["real"]) == real0 + 3
    assert svc.updates_due() == 2  # 6 env steps - 4 warm-up, UTD 1
    assert svc.train(10) == 2 and svc.updates_due() == 0
    arrays, version, meta = record_to_weights(svc.weights_payload())
    assert version >= 0 and meta["online_updates"] == 2 and meta["updates"] == 2 + 2  # + the 2 offline ones
    assert any(k.startswith("actor.") for k in arrays) and any(k.startswith("critic.") for k in arrays)


def test_bad_inputs_are_named(art, tmp_path):
    svc = LearnerService(_cfg(art, tmp_path))
    with pytest.raises(DecodeError):
        svc.ingest(b"SLRC" + bytes(40))
    with pytest.raises(ValueError, match="bc_policy is required"):
        LearnerService(LearnerConfig(run_dir=str(tmp_path / "x")))
    with pytest.raises(ValueError, match="no demo bags"):
        LearnerService(LearnerConfig(bc_policy=art["bc"], run_dir=str(tmp_path / "y")))


def test_a_fresh_learner_warm_starts_before_its_first_weights_and_a_resumed_one_does_not(art, tmp_path):
    svc = LearnerService(_cfg(art, tmp_path, offline_updates=3))
    assert svc.agent.num_updates == 3 and svc.updates == 0  # offline updates are not owed to the pacing
    from msgs_py.transition_codec import record_to_weights
    meta = record_to_weights(svc.weights_payload())[2]
    assert meta["updates"] == 3 and meta["online_updates"] == 0  # the actor's proposal: BC stops acting alone
    svc.checkpoint()
    svc.close()
    again = LearnerService(_cfg(art, tmp_path, offline_updates=3))
    assert again.agent.num_updates == 3  # restored, not warm-started a second time
    again.close()


def test_agent_overrides_reach_the_agent_and_travel_with_the_weights(art, tmp_path):
    svc = LearnerService(_cfg(art, tmp_path, agent_overrides="proposal_margin=0.02,gripper_epsilon=0.1"))
    assert (svc.agent_cfg.proposal_margin, svc.agent_cfg.gripper_epsilon) == (0.02, 0.1)
    assert svc.agent_cfg.offline_updates == 2  # the warm-start parameters still apply beside them
    _, _, meta = record_to_weights(svc.weights_payload())
    assert meta["agent_overrides"] == {"proposal_margin": 0.02, "gripper_epsilon": 0.1}


@pytest.mark.parametrize("overrides, match", [("proposal_margn=0.02", "FIELD one of"),
                                              ("offline_updates=5", r"\['offline_updates'\] set twice")])
def test_bad_agent_overrides_are_refused_with_the_reason(art, tmp_path, overrides, match):
    with pytest.raises(ValueError, match=match):
        LearnerService(_cfg(art, tmp_path, agent_overrides=overrides))


def test_failed_episodes_in_d_real_are_loaded_and_warned_about(art, tmp_path):
    from simlauncher.testing.artifacts import record_random_bags

    failed = record_random_bags(tmp_path / "bags_failed", 2, seed=3, success=False)
    logs, warnings = [], []
    cfg = _cfg(art, tmp_path / "run", real_demos=[art["demos"], failed])
    svc = LearnerService(cfg, log=logs.append, warn=warnings.append)
    assert len(svc.buffers["real"]) > 0
    assert any("2 of them failed" in line for line in logs)
    assert len(warnings) == 1 and "D_real holds 2 failed episodes of 3" in warnings[0] and "bags/" in warnings[0]
    LearnerService(_cfg(art, tmp_path / "run2"), log=logs.append, warn=warnings.append)  # expert demos: no warning
    assert len(warnings) == 1
