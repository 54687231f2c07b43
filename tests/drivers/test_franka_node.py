"""The real Franka driver node (separate process) against its fake backend, over DDS."""
import math

import numpy as np
import pytest
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from msgs_py import qos
from msgs_py.topics import RobotTopics
from simlauncher.task_spec import get_task
from tests.drivers.rosutil import Probe

pytestmark = pytest.mark.ros
T = RobotTopics("franka_test")
TASK = get_task("pick_place")
DIAG = "franka_driver/franka_test"


def tcp(probe):
    p = probe.latest[T.tcp_pose].pose.position
    return np.array([p.x, p.y, p.z])


def status(probe):
    m = probe.latest[T.task_status]
    return dict(zip(m.name, m.position))


@pytest.fixture
def franka(node_procs, rclpy_context):
    proc = node_procs("franka_driver.node", ["--ros-args", "-p", "robot:=franka_test", "-p", "backend:=fake",
                                             "-p", "reset_random_xyz:=[0.02, 0.02, 0.0]", "-p", "fake_tau_s:=0.05"])
    probe = Probe(rclpy_context)
    for topic, typ in ((T.tcp_pose, PoseStamped), (T.joint_states, JointState), (T.task_status, JointState)):
        probe.listen(typ, topic)
    probe.wait(lambda: all(t in probe.latest for t in (T.tcp_pose, T.joint_states, T.task_status)), 60, "driver topics")  # process start
    probe.wait(lambda: probe.publisher(T.command).get_subscription_count() > 0, 10, "command subscription")
    yield proc, probe
    probe.close()


def test_interface_commands_rejections_watchdog(franka):
    proc, probe = franka
    js = probe.latest[T.joint_states]
    assert list(js.name) == [f"panda_joint{i}" for i in range(1, 8)] + ["panda_finger_width"]
    assert probe.trigger(T.reset_service).success
    probe.spin(0.3)
    start = tcp(probe)
    probe.send(T.command, TASK, [1.0, 0.0, 0.0, -1.0], steps=8)
    probe.spin(0.3)
    moved = tcp(probe) - start
    assert moved[0] > 0.08 and abs(moved[1]) < 1e-3, moved
    assert status(probe)["episode_step"] == 8
    # Bad commands: rejected, counted, and the arm does not move.
    before = tcp(probe)
    names = list(TASK.action_names)
    probe.send_raw(T.command, names, [math.nan, 0, 0, 0])
    probe.send_raw(T.command, names, [5.0, 0, 0, 0])
    probe.send_raw(T.command, names, [0.5, 0, 0, 0], stamp_ns=probe.now_ns() - 5 * 10**9)
    probe.send_raw(T.command, ["tcp_dx"], [0.5])
    probe.spin(1.2)
    assert np.linalg.norm(tcp(probe) - before) < 2e-3
    # the counts come with the 1 Hz diagnostics summary: wait for one after the last rejection (the 1.2 s
    # above leaves a loaded machine only ~0.3 s of slack for it)
    keys = ("non_finite", "out_of_range", "stale", "bad_names")
    try:
        probe.wait(lambda: all(probe.diag_value(DIAG, f"rejected/{k}") >= 1 for k in keys), 10, "rejection counts")
    except TimeoutError:
        pass  # the asserts below name the missing count
    for key in keys:
        assert probe.diag_value(DIAG, f"rejected/{key}") >= 1, (key, [kv.key for kv in probe.diags[DIAG][-1].values])
    assert any("holding" in m for m in probe.diag_messages(DIAG))  # watchdog fired after the last command
    assert status(probe)["episode_step"] == 8


def test_estop_latches_and_success_sources(franka):
    proc, probe = franka
    assert probe.trigger(T.estop_service).success
    start = tcp(probe)
    probe.send(T.command, TASK, [0.0, 1.0, 0.0, 0.0], steps=4)
    probe.spin(0.3)
    assert np.linalg.norm(tcp(probe) - start) < 2e-3
    assert not probe.trigger(T.reset_service).success  # latched: no motion until cleared
    assert probe.trigger(T.estop_clear_service).success
    probe.send(T.command, TASK, [0.0, 1.0, 0.0, 0.0], steps=4)
    probe.spin(0.3)
    assert tcp(probe)[1] - start[1] > 0.03
    probe.spin(1.1)  # next 1 Hz diagnostics summary
    assert probe.diag_value(DIAG, "rejected/estop_latched") >= 4
    # success: from a teleop event, then cleared by reset, then from the mark_success service
    ev = probe.node.create_publisher(String, T.teleop_events, qos.STATUS)
    probe.wait(lambda: ev.get_subscription_count() > 0, 10, "teleop_events subscription")
    ev.publish(String(data="success"))
    probe.wait(lambda: status(probe)["success"] == 1.0, 5, "success from teleop event")
    assert probe.trigger(T.reset_service).success
    probe.wait(lambda: status(probe)["success"] == 0.0, 5, "success cleared by reset")
    assert probe.trigger(T.mark_success_service).success
    probe.wait(lambda: status(probe)["success"] == 1.0, 5, "success from mark_success")
    assert probe.latest[T.tcp_pose].header.stamp.sec > 0


def test_unreachable_real_backend_names_ip(node_procs):
    proc = node_procs("franka_driver.node", ["--ros-args", "-p", "backend:=panda", "-p", "robot_ip:=10.9.8.7"])
    code = proc.proc.wait(30)
    assert code == 2 and "10.9.8.7" in proc.log_text()
