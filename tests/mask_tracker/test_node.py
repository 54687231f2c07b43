"""Integration: the real mask tracker node in a separate process, driven over DDS from this process.

Generated frames are published from the test (sim_node images are exercised by the bench); each test
module run gets its own ROS_DOMAIN_ID on loopback.
"""
from __future__ import annotations

import os
import random
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("ROS_DOMAIN_ID", str(random.Random(os.getpid()).randrange(120, 200)))

rclpy = pytest.importorskip("rclpy")

from actor_node.mask_tracker.synthetic import generate, iou  # noqa: E402
from simlauncher.masking import apply_mask  # noqa: E402

pytestmark = pytest.mark.ros
REPO = Path(__file__).resolve().parents[2]


def _start_node(params: dict) -> subprocess.Popen:
    args = [sys.executable, "-m", "actor_node.mask_tracker_node", "--ros-args"]
    for k, v in params.items():
        args += ["-p", f"{k}:={v}"]
    return subprocess.Popen(args, cwd=REPO, env=dict(os.environ), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def _stop(proc: subprocess.Popen) -> str:
    proc.send_signal(2)
    try:
        out, _ = proc.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
    return out


class Probe:
    """Publishes camera frames and collects the tracker's outputs and diagnostics."""

    def __init__(self, camera: str = "front", robot: str = "robot"):
        from diagnostic_msgs.msg import DiagnosticArray
        from sensor_msgs.msg import Image
        from std_srvs.srv import Trigger

        from msgs_py import qos, topics

        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx)
        self.node = rclpy.create_node("mask_probe", context=self.ctx)
        self.exec = rclpy.executors.SingleThreadedExecutor(context=self.ctx)
        self.exec.add_node(self.node)
        t = topics.RobotTopics(robot)
        self.img_pub = self.node.create_publisher(Image, t.image_raw(camera), qos.OBSERVATION)
        self.gt_pub = self.node.create_publisher(Image, t.segmentation_gt(camera), qos.OBSERVATION)
        self.masks, self.masked, self.diags = {}, {}, []
        self.outputs = [
            self.node.create_subscription(Image, t.mask(camera), lambda m: self._got(self.masks, m), qos.OBSERVATION),
            self.node.create_subscription(Image, t.image_masked(camera), lambda m: self._got(self.masked, m), qos.OBSERVATION)]
        self.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS_TOPIC, lambda m: self.diags.extend(m.status), qos.STATUS)
        self.reinit = self.node.create_client(Trigger, t.reinit_masks_service)
        self.Trigger = Trigger

    def _got(self, store, msg):
        from msgs_py.image_codec import msg_to_image
        from msgs_py.stamps import stamp_to_ns

        store[stamp_to_ns(msg.header.stamp)] = msg_to_image(msg)

    def spin_until(self, cond, timeout=10.0) -> bool:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            self.exec.spin_once(timeout_sec=0.02)
            if cond():
                return True
        return False

    def wait_matched(self, gt: bool = False):
        ok = self.spin_until(lambda: self.img_pub.get_subscription_count() > 0 and (not gt or self.gt_pub.get_subscription_count() > 0)
                             and self.reinit.service_is_ready(), 20.0)
        assert ok, "mask tracker node did not come up"
        # Outputs are volatile: one published before the node's publisher matched our subscription is lost.
        # Wait for our side of that match, then a little for the node's side of it.
        ok = self.spin_until(lambda: all(s.get_publisher_count() > 0 for s in self.outputs), 20.0)
        assert ok, "the mask tracker node's mask/image_masked publishers did not match"
        self.spin_until(lambda: False, 0.3)

    def publish(self, image, stamp_ns, encoding=None, gt=None):
        from msgs_py.image_codec import image_to_msg

        msg = image_to_msg(image, stamp_ns, "front_optical")
        if encoding:
            msg.encoding = encoding
        self.img_pub.publish(msg)
        if gt is not None:
            self.gt_pub.publish(image_to_msg(gt, stamp_ns, "front_optical"))

    def call_reinit(self):
        fut = self.reinit.call_async(self.Trigger.Request())
        assert self.spin_until(fut.done, 10.0)
        return fut.result()

    def close(self):
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)


@pytest.fixture()
def probe():
    p = Probe()
    yield p
    p.close()


def _annotation(tmp_path, mask):
    cv2.imwrite(str(tmp_path / "front_mask.png"), mask)
    doc = {"version": 1, "cameras": {"front": {"image_size": [128, 128], "objects": [{"name": "all", "mask": "front_mask.png"}]}}}
    (tmp_path / "ann.yaml").write_text(yaml.safe_dump(doc))
    return tmp_path / "ann.yaml"


def test_opencv_node_stamps_health_reinit_and_bad_input(tmp_path, probe):
    seq = generate("moving_robot", n_frames=16, seed=0)
    proc = _start_node({"cameras": "front", "backend": "opencv", "annotation_file": _annotation(tmp_path, seq.masks[0]),
                        "diagnostics_period_s": 0.2, "lock_step": "true"})
    try:
        probe.wait_matched()
        stamps = [1_000_000_000 + 100_000_000 * i for i in range(len(seq.images))]
        for im, s in zip(seq.images, stamps):
            probe.publish(im, s)
            assert probe.spin_until(lambda: s in probe.masked and s in probe.masks, 5.0), f"no output for stamp {s}"
        for im, gt, s in zip(seq.images, seq.masks, stamps):  # same stamp, masked = apply_mask(input, mask)
            assert np.array_equal(probe.masked[s], apply_mask(im, probe.masks[s]))
            assert iou(probe.masks[s], gt) > 0.8
        # Bad encoding: rejected, counted, no output, node alive.
        probe.publish(seq.images[-1], 9_000_000_000, encoding="bgr8")
        assert probe.spin_until(lambda: any("bad_encoding" in kv.key for d in probe.diags for kv in d.values), 5.0)
        assert 9_000_000_000 not in probe.masked
        # Resolution change mid-stream: withheld with an ERROR diagnostic.
        big = cv2.resize(seq.images[-1], (256, 256))
        probe.diags.clear()
        probe.publish(big, 9_100_000_000)
        assert probe.spin_until(lambda: any(d.level == b"\x02" and "resolution changed" in d.message for d in probe.diags), 5.0), [(d.level, d.message) for d in probe.diags]
        assert 9_100_000_000 not in probe.masked
        # Re-initialise: the annotation (declared at 128²) scales to the new resolution.
        res = probe.call_reinit()
        assert res.success, res.message
        probe.publish(big, 9_200_000_000)
        assert probe.spin_until(lambda: 9_200_000_000 in probe.masked, 5.0)
        assert probe.masked[9_200_000_000].shape == (256, 256, 3)
        assert proc.poll() is None
    finally:
        out = _stop(proc)
    assert "Traceback" not in out, out


def test_ground_truth_node_matches_by_stamp(probe):
    seq = generate("occlusion", n_frames=4, seed=1)
    proc = _start_node({"cameras": "front", "backend": "ground_truth", "lock_step": "true"})
    try:
        probe.wait_matched(gt=True)
        for i, (im, gt) in enumerate(zip(seq.images, seq.masks)):
            probe.publish(im, 5_000 + i, gt=gt)
        assert probe.spin_until(lambda: len(probe.masks) == 4, 5.0), probe.masks.keys()
        for i, gt in enumerate(seq.masks):
            assert np.array_equal(probe.masks[5_000 + i], gt)
    finally:
        out = _stop(proc)
    assert "Traceback" not in out, out


def test_unknown_camera_in_annotation_is_a_diagnostic_not_a_crash(tmp_path, probe):
    seq = generate("moving_robot", n_frames=2, seed=0)
    ann = _annotation(tmp_path, seq.masks[0])
    doc = yaml.safe_load(ann.read_text())
    doc["cameras"]["sidee"] = doc["cameras"]["front"]
    ann.write_text(yaml.safe_dump(doc))
    proc = _start_node({"cameras": "front", "annotation_file": ann, "diagnostics_period_s": 0.2})
    try:
        probe.wait_matched()
        # Input is best-effort: on a loaded machine the first frame can be lost, so offer it until the
        # diagnostic comes (up to 20 s).
        reported = lambda: any(d.level == b"\x02" and "unknown camera" in d.message for d in probe.diags)  # noqa: E731
        for _ in range(20):
            probe.publish(seq.images[0], 1)
            if probe.spin_until(reported, 1.0):
                break
        assert reported()
        assert not probe.masked
        assert not probe.call_reinit().success
        assert proc.poll() is None
    finally:
        out = _stop(proc)
    assert "Traceback" not in out, out


def test_help_and_sam2_without_checkpoint_exit_clearly():
    out = subprocess.run([sys.executable, "-m", "actor_node.mask_tracker_node", "--help"], cwd=REPO, capture_output=True, text=True, timeout=30)
    assert out.returncode == 0 and "annotation_file" in out.stdout and "max_area_ratio" in out.stdout
    out = subprocess.run([sys.executable, "-m", "actor_node.mask_tracker_node", "--ros-args", "-p", "backend:=sam2", "-p", "cameras:=front"],
                         cwd=REPO, capture_output=True, text=True, timeout=30, env=dict(os.environ))
    assert out.returncode == 2 and "sam2" in out.stderr and "Traceback" not in out.stderr, out.stderr
