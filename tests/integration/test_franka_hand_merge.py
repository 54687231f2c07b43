"""The Franka driver's merge of the LEAP hand joints into ``joint_states`` (found by the Dex Grasp
actor test: before the hand's first message the driver published arm-only joint states, and the actor
cannot build a Dex Grasp proprio from those). Now the observation is withheld until the hand joints are
there, and again when they go stale."""
import pytest
from sensor_msgs.msg import JointState

from msgs_py.robot_codec import joint_state_to_msg
from simlauncher.task_spec import ARM_JOINTS, LEAP_JOINTS
from tests.drivers.rosutil import Probe

from .robots import ros_params

pytestmark = pytest.mark.ros
HAND = "/merge/hand/joint_states"


def _withholding_again(log: str) -> bool:
    """The hand joints came back and the driver's latest word on them is that it withholds again."""
    return "are back" in log and log.rfind("withholding joint_states") > log.rfind("are back")


def test_joint_states_wait_for_fresh_hand_joints(node_procs, rclpy_context):
    franka = node_procs("simlauncher-franka", ros_params(task="dex_grasp", robot="merge", backend="fake",
                                                         hand_joint_states_topic=HAND, hand_timeout_s=0.3))
    probe = Probe(rclpy_context, "hand_merge_probe")
    got = []
    sub = probe.node.create_subscription(JointState, "/merge/joint_states", got.append, 10)
    hand_pub = probe.node.create_publisher(JointState, HAND, 10)
    franka.wait_for_log("franka driver up", timeout=30)
    probe.wait(lambda: hand_pub.get_subscription_count() > 0, 20, "the driver's hand subscription")
    probe.wait(lambda: sub.get_publisher_count() > 0, 20, "the driver's joint_states publisher")
    franka.wait_for_log("withholding joint_states", timeout=10)  # its control loop runs, without hand joints
    probe.spin(0.6)
    assert got == [], "joint_states without the hand joints were published"
    for _ in range(10):  # the hand driver at 50 Hz, here 20 Hz
        hand_pub.publish(joint_state_to_msg(LEAP_JOINTS, [0.1] * 16, probe.now_ns()))
        probe.spin(0.05)
    probe.wait(lambda: len(got) >= 2, 5, "joint_states with the hand joints")
    assert list(got[-1].name) == list(ARM_JOINTS) + list(LEAP_JOINTS)
    assert list(got[-1].position[-16:]) == pytest.approx([0.1] * 16)
    # hand silent > hand_timeout_s: withheld again. Wait for the driver to say so (a fixed 0.6 s raced a
    # driver that took the hand messages late), then for what it published before that to arrive.
    probe.wait(lambda: _withholding_again(franka.log_text()), 10, "the driver to withhold joint_states again")
    probe.spin(0.3)
    n = len(got)
    probe.spin(0.5)
    assert len(got) == n, "joint_states kept coming with stale hand joints"
    assert franka.alive()
    probe.close()
