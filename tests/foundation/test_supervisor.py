import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from simlauncher.supervisor import StackError, Supervisor, load_stack, ros_args

ROOT = Path(__file__).resolve().parents[2]
PLAIN = "simlauncher.testing.demo_nodes"


def write_stack(tmp_path, nodes, grace=2):
    import yaml

    path = tmp_path / "stack.yaml"
    path.write_text(yaml.safe_dump({"name": "t", "grace_s": grace, "nodes": nodes}))
    return path


def run(stack):
    lines, reports = [], []
    sup = Supervisor(stack, emit=lambda n, l: lines.append((n, l)), report=reports.append)
    return sup, sup.run(), lines, reports


def test_load_stack_builds_commands(tmp_path):
    (tmp_path / "p.yaml").write_text("x: {ros__parameters: {a: 1}}\n")
    path = write_stack(tmp_path, [{"name": "a", "module": "m.n", "args": ["x"], "params": {"task": "pick_place", "n": 3, "f": True},
                                   "params_file": "p.yaml", "env": {"K": 1}, "restart": "on-failure"}])
    (node,) = load_stack(path, python="/venv/bin/python").nodes
    assert node.argv[:4] == ("/venv/bin/python", "-m", "m.n", "x")
    assert "task:=pick_place" in node.argv and "n:=3" in node.argv and "f:=true" in node.argv
    assert node.argv[-1] == str(tmp_path / "p.yaml") and node.env == {"K": "1"} and node.restart == "on-failure"
    assert ros_args({}, None) == []


@pytest.mark.parametrize("nodes, match", [
    ([{"name": "a"}], "exactly one"),
    ([{"name": "a", "module": "m", "script": "s"}], "exactly one"),
    ([{"name": "a", "script": "no-such-script"}], "not found"),
    ([{"name": "a", "module": "m"}, {"name": "a", "module": "m"}], "unique"),
    ([{"name": "a", "module": "m", "restart": "always"}], "restart"),
    ([{"name": "a", "module": "m", "typo": 1}], "unknown keys"),
])
def test_load_stack_errors(tmp_path, nodes, match):
    with pytest.raises(StackError, match=match):
        load_stack(write_stack(tmp_path, nodes))


def test_crash_reported_and_rest_shut_down_cleanly(tmp_path):
    stack = load_stack(write_stack(tmp_path, [
        {"name": "steady", "module": PLAIN, "args": ["plain"]},
        {"name": "crasher", "module": PLAIN, "args": ["plain", "--crash-after", "0.5", "--exit-code", "3"]},
    ]))
    # The crasher's clock starts only once `steady` is up (its SIGINT handler installed): on a timer from
    # its own start it raced steady's start-up, and a SIGINT before the handler is no clean shutdown.
    up = tmp_path / "steady_up"
    crasher = stack.nodes[1]
    wait_then_run = (f"import os, sys, time\nt = time.monotonic() + 60\n"
                     f"while not os.path.exists({str(up)!r}):\n"
                     f"    if time.monotonic() > t: sys.exit('steady never came up')\n"
                     f"    time.sleep(0.02)\n"
                     f"from {PLAIN} import main\nsys.exit(main(sys.argv[1:]))")
    crasher.__dict__["argv"] = (sys.executable, "-c", wait_then_run, *crasher.argv[3:])  # frozen dataclass: test-only override
    lines, reports = [], []

    def emit(name, line):
        lines.append((name, line))
        if (name, line) == ("steady", "plain node up"):
            up.touch()

    sup = Supervisor(stack, emit=emit, report=reports.append)
    out = sup.run()
    assert out.exit_code == 1 and out.failed == "crasher" and out.node_code == 3
    assert any("crashing with code 3" in l for l in out.tail)
    assert any("'crasher' died with exit code 3" in r for r in reports)
    assert ("steady", "plain node clean shutdown") in lines
    assert sup.procs[0].poll() == 0  # SIGINT was enough: no SIGTERM/SIGKILL
    assert not any("SIGTERM" in r for r in reports)


def test_restart_on_failure_then_gives_up(tmp_path):
    stack = load_stack(write_stack(tmp_path, [
        {"name": "flaky", "module": PLAIN, "args": ["plain", "--crash-after", "0.1"], "restart": "on-failure", "max_restarts": 2},
    ]))
    sup, out, lines, reports = run(stack)
    assert out.failed == "flaky" and sup.procs[0].restarts == 2
    assert sum("plain node up" == l for _, l in lines) == 3


def test_stop_request_escalates_for_stubborn_node(tmp_path):
    stubborn = ["-c", "import signal,time; signal.signal(signal.SIGINT, signal.SIG_IGN); print('up', flush=True); time.sleep(60)"]
    stack = load_stack(write_stack(tmp_path, [{"name": "stubborn", "module": "x.y"}], grace=0.5))
    stack.nodes[0].__dict__["argv"] = (sys.executable, *stubborn)  # frozen dataclass: test-only override
    lines, reports = [], []

    def emit(name, line):
        lines.append(line)
        if line == "up":  # SIGINT is ignored from here on (a fixed delay raced the interpreter's start-up)
            sup.request_stop()

    sup = Supervisor(stack, emit=emit, report=reports.append)
    out = sup.run()
    assert out.exit_code == 0 and any("SIGTERM" in r for r in reports)
    assert sup.procs[0].poll() == -signal.SIGTERM


@pytest.mark.ros
def test_cli_up_with_ros_nodes(tmp_path):
    """`simlauncher up` on real rclpy nodes: the crash is reported, the ticker stops on SIGINT."""
    proc = subprocess.run([sys.executable, "-m", "simlauncher.cli", "up", str(ROOT / "configs/stacks/demo_crash.yaml")],
                          capture_output=True, text=True, timeout=60, cwd=ROOT)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 1, out
    assert "'crasher' died with exit code 3" in out and "ticker crashing with code 3" in out
    assert "ticker node clean shutdown" in out and "ticker=0" in out


def test_cli_help():
    proc = subprocess.run([sys.executable, "-m", "simlauncher.cli", "up", "--help"], capture_output=True, text=True, timeout=30)
    assert proc.returncode == 0 and "stack YAML" in proc.stdout
