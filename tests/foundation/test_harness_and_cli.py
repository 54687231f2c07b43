import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from simlauncher.testing import claim_domain_id, ros_env

ROOT = Path(__file__).resolve().parents[2]


def test_session_env_is_isolated(ros_domain_id):
    assert 1 <= ros_domain_id <= 100
    assert os.environ["ROS_DOMAIN_ID"] == str(ros_domain_id)
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST" and os.environ["MUJOCO_GL"] == "egl"


def test_claim_domain_id_locks_across_processes():
    mine = claim_domain_id(seed=40)
    code = f"from simlauncher.testing.env import claim_domain_id; print(claim_domain_id(seed=40))"
    other = int(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=30).stdout)
    assert other != mine and ros_env(mine, {})["ROS_DOMAIN_ID"] == str(mine)


def test_run_suite_fails_when_nothing_collected(tmp_path):
    (tmp_path / "empty").mkdir()
    code = f"from simlauncher.testing.run_suite import main; raise SystemExit(main([], paths=[{str(tmp_path / 'empty')!r}]))"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert proc.returncode == 1 and "collected no tests" in proc.stderr


def test_bag_info_cli(tmp_path):
    from msgs_py.bag_io import EpisodeBagWriter
    from simlauncher.task_spec import ARM_JOINTS, GRIPPER_JOINT, get_task

    task = get_task("pick_place")
    w = EpisodeBagWriter(tmp_path / "ep0", task)
    for t in range(3):
        imgs = {c: np.zeros((8, 8, 3), np.uint8) for c in task.cameras}
        w.write_step(t + 1, imgs, [*ARM_JOINTS, GRIPPER_JOINT], np.zeros(8), [0, 0, 0], action=None if t == 2 else [0, 0, 0, 1])
    w.close(success=True)
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "metadata.yaml").write_text("garbage: [")
    proc = subprocess.run([sys.executable, "-m", "simlauncher.cli", "bag", "info", str(tmp_path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 1, proc.stderr
    assert "task=pick_place steps=2 success=True cameras=front 8x8, side 8x8" in proc.stdout
    assert "broken: UNREADABLE [bad_bag]" in proc.stdout and "total: 2 bags, 1 readable, 1 successful, 2 steps" in proc.stdout


def test_bag_replay_needs_out():
    proc = subprocess.run([sys.executable, "-m", "simlauncher.cli", "bag", "replay", "x"], capture_output=True, text=True, timeout=30)
    assert proc.returncode == 2 and "--out" in proc.stderr


@pytest.mark.ros
def test_graph_cli_lists_topics_and_rates(node_procs):
    node_procs("simlauncher.testing.demo_nodes", ["ticker"]).wait_for_log("ticker node up", timeout=20)
    pub = node_procs("simlauncher.testing.demo_nodes", ["records", "--ros-args", "-p", "weights_mb:=0.1"])
    pub.wait_for_log("records node up", timeout=20)
    expected = ("/simlauncher/policy_weights  [std_msgs/msg/UInt8MultiArray]", "pub: /demo_records", "/rosout")
    # The CLI gives discovery a fixed 1 s (graph_cli.collect), which a loaded machine can overrun: a few tries.
    for _ in range(3):
        proc = subprocess.run([sys.executable, "-m", "simlauncher.cli", "graph", "--duration", "0.5"], capture_output=True, text=True, timeout=60)
        assert proc.returncode == 0, proc.stderr
        if all(e in proc.stdout for e in expected):
            break
    assert "/simlauncher/policy_weights  [std_msgs/msg/UInt8MultiArray]" in proc.stdout
    assert "pub: /demo_records" in proc.stdout and "/rosout" in proc.stdout


def test_graph_cli_help():
    proc = subprocess.run([sys.executable, "-m", "simlauncher.cli", "graph", "--help"], capture_output=True, text=True, timeout=30)
    assert proc.returncode == 0 and "--duration" in proc.stdout
