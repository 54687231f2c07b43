"""The real LEAP hand node (separate process) against the Dynamixel emulator on a pty."""
import numpy as np
import pytest
from sensor_msgs.msg import JointState

from leap_hand_driver import control_table as ct
from leap_hand_driver.emulator import DynamixelBus, PtyEmulator
from msgs_py.topics import RobotTopics
from simlauncher.task_spec import LEAP_JOINTS, get_task
from tests.drivers.rosutil import Probe

pytestmark = pytest.mark.ros
T = RobotTopics("leap_test")
TASK = get_task("dex_grasp")
HAND_TOPIC = f"{T.ns}/hand/joint_states"
DIAG = "leap_hand_driver/leap_test"


@pytest.fixture
def emulator():
    bus = DynamixelBus(range(16))
    with PtyEmulator(bus) as emu:
        yield bus, emu


def start(node_procs, emu):
    return node_procs("leap_hand_driver.node", ["--ros-args", "-p", "robot:=leap_test", "-p", f"port:={emu.device}",
                                                "-p", "frozen_positions:=[0.0, 0.3, 0.0, 0.0, 0.0]"])


def test_delta_commands_frozen_joints_and_torque_off(node_procs, rclpy_context, emulator):
    bus, emu = emulator
    proc = start(node_procs, emu)
    probe = Probe(rclpy_context)
    probe.listen(JointState, HAND_TOPIC)
    probe.wait(lambda: HAND_TOPIC in probe.latest, 60, "hand joint_states")  # process start: slow on a loaded 2-core VM
    assert list(probe.latest[HAND_TOPIC].name) == list(LEAP_JOINTS)
    assert all(m.get(ct.OPERATING_MODE) == ct.MODE_CURRENT_BASED_POSITION and m.get(ct.TORQUE_ENABLE) for m in bus.motors.values())
    probe.wait(lambda: probe.publisher(T.command).get_subscription_count() > 0, 10, "command subscription")
    action = np.zeros(TASK.action_dim, dtype=np.float32)
    action[TASK.action_names.index("d_leap_joint0")] = 1.0
    action[TASK.action_names.index("d_leap_joint12")] = -1.0
    probe.send(T.command, TASK, action, steps=5)

    def hand():
        return dict(zip(probe.latest[HAND_TOPIC].name, probe.latest[HAND_TOPIC].position))

    # wait for the fifth step to show (a fixed 0.5 s was too short with the nodes starved of CPU)
    probe.wait(lambda: hand()["leap_joint0"] > 0.9, 10, "the five delta commands in the hand's joint_states")
    probe.spin(0.3)  # and nothing further arrives
    q = hand()
    assert q["leap_joint0"] == pytest.approx(1.0, abs=0.02)  # 5 steps x 0.2 rad (sim_node max_hand_step_rad)
    assert q["leap_joint12"] == pytest.approx(-0.349, abs=0.02)  # clipped at the twin's lower limit
    assert q["leap_joint8"] == pytest.approx(0.3, abs=0.01)  # frozen at its configured position
    assert q["leap_joint4"] == pytest.approx(0.0, abs=0.01)
    assert bus.motors[8].get(ct.GOAL_POSITION) == 2048 + round(0.3 / (2 * np.pi / 4096))
    # a NaN command is refused: nothing moves
    bad = action.copy()
    bad[3] = np.nan
    probe.send_raw(T.command, TASK.action_names, bad)
    # counted in the 1 Hz diagnostics summary: wait for it (a fixed 1.2 s left ~0.3 s of slack)
    probe.wait(lambda: probe.diag_value(DIAG, "rejected/non_finite") >= 1, 10, "the NaN command's rejection count")
    # a motor that stops answering is reported by id and joint name
    bus.motors[3].missing = True
    probe.wait(lambda: any("[3]" in m and "leap_joint3" in m for m in probe.diag_messages(DIAG)), 5, "missing-motor diagnostic")
    bus.motors[3].missing = False
    assert proc.stop(grace=5.0) == 0
    assert not any(m.get(ct.TORQUE_ENABLE) for m in bus.motors.values())
    probe.close()


def test_missing_motor_at_start_names_port_and_id(node_procs, emulator):
    bus, emu = emulator
    bus.motors[7].missing = True
    proc = start(node_procs, emu)
    assert proc.proc.wait(30) == 2
    log = proc.log_text()
    assert "[7]" in log and emu.device in log


def test_missing_port_is_explained(node_procs):
    proc = node_procs("leap_hand_driver.node", ["--ros-args", "-p", "port:=/dev/does_not_exist"])
    assert proc.proc.wait(30) == 2
    assert "/dev/does_not_exist" in proc.log_text() and "dialout" in proc.log_text()
