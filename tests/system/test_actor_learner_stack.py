"""The distributed system in separate processes over DDS: sim (real profile, lock-step), ground-truth
mask tracker, learner, actor. Failures it must survive: learner killed and restarted (no transition lost
or duplicated), actor killed and restarted (learner keeps its buffers, new actor gets the latest
weights), malformed records (rejected, counted, nothing crashes), Ctrl-C (bags readable, checkpoint
complete)."""
import csv
import json
import signal
import time
from pathlib import Path

import pytest

from msgs_py.bag_io import find_bags, read_episode_bag
from simlauncher.task_spec import get_task

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def _p(**params):
    args = ["--ros-args"]
    for k, v in params.items():
        args += ["-p", f"{k}:={str(v).lower() if isinstance(v, bool) else v}"]
    return args


# pick_place's recipe (configs/experiments/best_recipes.yaml), through ROS parameters to both nodes: the actor
# refuses weights trained under other overrides, so every test below also checks that the two agree
RECIPE = "proposal_margin=0.02,gripper_epsilon=0.1"


def _learner_args(art, run):
    return _p(task="pick_place", method="simlauncher", bc_policy=art["bc"], sim_demos=art["demos"],
              real_demos=art["demos"], run_dir=run / "learner", warmup_steps=20, utd=1.0, publish_every=5,
              checkpoint_every_s=3.0, max_lag_steps=5, offline_updates=5, actor_bc_init_steps=5,
              agent_overrides=RECIPE)


def _actor_args(art, run, tag):
    return _p(task="pick_place", method="simlauncher", mode="train", control="lockstep", bc_policy=art["bc"],
              run_dir=run / tag, resend_after_s=1.0, agent_overrides=RECIPE)


def _last_row(path: Path) -> dict:
    if not path.exists():
        return {}
    rows = list(csv.DictReader(open(path)))
    return rows[-1] if rows else {}


def _wait(pred, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():
            return
        time.sleep(0.2)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def _learner_steps(run) -> int:
    return int(_last_row(run / "learner" / "learner_stats.csv").get("env_steps") or 0)


@pytest.fixture
def robot(node_procs):
    sim = node_procs("simlauncher-sim", _p(task="pick_place", profile="real", mode="lockstep", image_size=64, seed=3))
    masks = node_procs("simlauncher-mask-tracker", _p(task="pick_place", backend="ground_truth", lock_step=True))
    return sim, masks


def test_learner_restart_loses_and_duplicates_nothing(robot, node_procs, stack_artifacts, tmp_path):
    sim, _ = robot
    learner = node_procs("simlauncher-learner", _learner_args(stack_artifacts, tmp_path))
    actor = node_procs("simlauncher-actor", _actor_args(stack_artifacts, tmp_path, "actor"))
    learner.wait_for_log("learner ready", timeout=120)
    _wait(lambda: _learner_steps(tmp_path) >= 40, 240, "40 env steps at the learner")
    # Kill only once a checkpoint exists, and after more steps arrived on top of it: the restart must then
    # load the checkpoint *and* replay the journal. (Killing before the first checkpoint raced on fast CI
    # machines: the new learner then rightly started fresh and there was no checkpoint to resume.)
    checkpoint = tmp_path / "learner" / "checkpoint" / "learner.json"
    _wait(checkpoint.exists, 120, "the learner's first checkpoint")
    at_checkpoint = _learner_steps(tmp_path)
    _wait(lambda: _learner_steps(tmp_path) >= at_checkpoint + 10, 240, "steps after the first checkpoint")
    learner.proc.send_signal(signal.SIGKILL)  # no checkpoint on the way out: the journal must cover it
    learner.proc.wait()
    time.sleep(3.0)  # the actor holds (pacing) and keeps unacked transitions
    assert actor.alive()
    learner2 = node_procs("simlauncher-learner", _learner_args(stack_artifacts, tmp_path))
    assert "resumed from checkpoint" in learner2.wait_for_log("learner ready", timeout=120)
    before = _learner_steps(tmp_path)
    _wait(lambda: _learner_steps(tmp_path) >= before + 20, 240, "training to continue after the restart")
    sim.stop()  # no more observations: the actor stops producing and its outbox drains through acks
    time.sleep(4.0)
    actor.proc.send_signal(signal.SIGINT)
    assert actor.proc.wait(timeout=30) == 0, actor.log_text()[-3000:]
    summary = json.loads((tmp_path / "actor" / "actor_summary.json").read_text())
    _wait(lambda: _learner_steps(tmp_path) >= summary["outbox_acked_transitions"], 30, "learner stats to catch up")
    learner2.proc.send_signal(signal.SIGINT)
    assert learner2.proc.wait(timeout=60) == 0, learner2.log_text()[-3000:]
    state = json.loads((tmp_path / "learner" / "checkpoint" / "learner.json").read_text())
    # every transition the learner acked is in its buffer exactly once, also across the kill
    assert summary["outbox_pending_transitions"] == 0
    assert summary["outbox_acked_transitions"] == summary["env_steps"] > 60
    assert state["env_steps"] == summary["env_steps"]
    # Ctrl-C leaves readable bags (the open episode marked interrupted)
    bags = find_bags([str(tmp_path / "actor" / "bags")])
    assert bags
    for bag in bags:
        read_episode_bag(bag, get_task("pick_place"))


def _diag_listener(node, topic):
    """Latest key/values per diagnostic status name seen on ``topic``."""
    from diagnostic_msgs.msg import DiagnosticArray

    from msgs_py import qos

    seen: dict[str, dict[str, str]] = {}

    def cb(msg):
        for st in msg.status:
            seen[st.name] = {kv.key: kv.value for kv in st.values}

    node.create_subscription(DiagnosticArray, topic, cb, qos.STATUS)
    return seen


def _spin_until(node, pred, timeout, what):
    import rclpy

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
        if pred():
            return
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def _settled_learner_stats(node, learners, timeout):
    """The learner's stats once no more transitions come in: two consecutive stats messages (1 Hz), both
    received after this call, with the same env_steps."""
    import rclpy

    deadline = time.monotonic() + timeout
    last, steps = learners.get("learner"), None
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
        current = learners.get("learner")
        if current is last:  # no new stats message (each one replaces the dict, see _diag_listener)
            continue
        last = current
        if int(current["env_steps"]) == steps:
            return current
        steps = int(current["env_steps"])
    raise AssertionError(f"timed out after {timeout} s waiting for the learner's env_steps to settle")


def test_actor_restart_keeps_buffers_and_malformed_records_are_counted(robot, node_procs, stack_artifacts,
                                                                        tmp_path, rclpy_context):
    import rclpy
    from std_msgs.msg import UInt8MultiArray

    from msgs_py import qos, topics
    from msgs_py.records import record_to_msg

    node = rclpy.create_node("system_test_probe")
    actors = _diag_listener(node, topics.DIAGNOSTICS_TOPIC)
    learners = _diag_listener(node, topics.LEARNER_STATS_TOPIC)
    learner = node_procs("simlauncher-learner", _learner_args(stack_artifacts, tmp_path))
    actor = node_procs("simlauncher-actor", _actor_args(stack_artifacts, tmp_path, "actor1"))
    learner.wait_for_log("learner ready", timeout=120)

    def learner_stat(key):
        return int(learners.get("learner", {}).get(key, 0))

    _spin_until(node, lambda: learner_stat("env_steps") >= 20, 240, "20 env steps at the learner")
    # malformed records on both bulk topics: rejected with a reason and counted, nobody crashes
    bad_tr = node.create_publisher(UInt8MultiArray, topics.TRANSITIONS_TOPIC, qos.TRANSITIONS)
    bad_w = node.create_publisher(UInt8MultiArray, topics.WEIGHTS_TOPIC, qos.WEIGHTS)  # destroyed below: no latching
    garbage = record_to_msg(b"SLRC" + b"\x01" * 40)
    _spin_until(node, lambda: bad_tr.get_subscription_count() > 0 and bad_w.get_subscription_count() > 0, 30, "matches")
    for _ in range(3):
        bad_tr.publish(garbage)
        bad_w.publish(garbage)
        rclpy.spin_once(node, timeout_sec=0.1)

    def rejected(stats, source):
        return sum(int(v) for k, v in stats.items() if k.startswith(f"rejected_{source}"))

    _spin_until(node, lambda: rejected(learners.get("learner", {}), "transitions") >= 3, 30, "learner rejections")
    _spin_until(node, lambda: any(k.startswith("actor/") for k in actors), 30, "the actor's diagnostics")
    actor_name = next(k for k in actors if k.startswith("actor/"))
    # The actor keeps only the newest weights record (KEEP_LAST 1, newest-wins loader): a learner record
    # arriving right behind a malformed one can supersede it before it is decoded. Offer it until counted.
    deadline, offered = time.monotonic() + 30, time.monotonic()
    while rejected(actors.get(actor_name, {}), "weights") < 1:
        assert time.monotonic() < deadline, "timed out after 30 s waiting for actor rejections"
        if time.monotonic() - offered > 1.5:  # diagnostics are 1 Hz
            bad_w.publish(garbage)
            offered = time.monotonic()
        rclpy.spin_once(node, timeout_sec=0.1)
    assert learner.alive() and actor.alive()
    node.destroy_publisher(bad_w)

    actor.proc.send_signal(signal.SIGKILL)
    actor.proc.wait()
    # Snapshot the learner once the killed actor's last transitions are in: the stats seen so far may be up
    # to a second old, and the steps taken since would otherwise pass for the new actor's below.
    settled = _settled_learner_stats(node, learners, 60)
    steps_before = int(settled["env_steps"])
    version = int(settled["weights_version"])
    actor2 = node_procs("simlauncher-actor", _actor_args(stack_artifacts, tmp_path, "actor2"))
    # the new actor gets the latest weights on joining (TRANSIENT_LOCAL) and the learner keeps its buffers
    _spin_until(node, lambda: any(int(v.get("weights_version", -1)) >= version for k, v in actors.items()
                                  if k.startswith("actor/") and k != actor_name), 120, "weights at the new actor")
    _spin_until(node, lambda: learner_stat("env_steps") >= steps_before + 10, 240, "steps from the new actor")
    assert learner_stat("buffer_online") >= steps_before + 10
    assert actor2.alive()
    node.destroy_node()


def test_actor_stopping_after_its_episodes_leaves_no_transition_unacknowledged(robot, node_procs, stack_artifacts,
                                                                              tmp_path):
    learner = node_procs("simlauncher-learner", _learner_args(stack_artifacts, tmp_path))
    actor = node_procs("simlauncher-actor", _actor_args(stack_artifacts, tmp_path, "actor")
                       + ["-p", "max_episodes:=2", "-p", "max_episode_steps:=15"])
    learner.wait_for_log("learner ready", timeout=120)
    # max_episodes: the actor stops by itself, after the learner acknowledged the last episode's transitions
    assert actor.proc.wait(timeout=240) == 0, actor.log_text()[-3000:]
    summary = json.loads((tmp_path / "actor" / "actor_summary.json").read_text())
    assert summary["outbox_pending_transitions"] == 0
    assert summary["outbox_acked_transitions"] == summary["env_steps"] > 0
    learner.proc.send_signal(signal.SIGINT)
    assert learner.proc.wait(timeout=60) == 0, learner.log_text()[-3000:]
