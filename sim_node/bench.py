"""``simlauncher bench sim``: control-step cost and the node's wall-clock period error.

1. One control step of ``pick_place`` (10 Hz: 50 physics substeps + OSC + two 128² cameras, with and
   without ground-truth masks), single thread. Goal <= 15 ms.
2. ``simlauncher-sim`` in wall-clock mode at 10 Hz as a separate process while another process burns
   a core; period error of the published ``joint_states`` header stamps (timer jitter) and of their
   arrival times at a subscriber. Goal p99 < 5 ms.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

import numpy as np

import sim_node  # noqa: F401


def _time_steps(env, n: int, masks: bool, cpu: list | None = None) -> list[float]:
    """Wall time per step; with ``cpu``, also the process CPU time per step (all threads: llvmpipe's
    too), which a loaded machine inflates far less than wall time."""
    from sim_node.expert import ScriptedExpert

    env.render_masks = masks
    ex = ScriptedExpert("pick_place")
    env.reset(seed=0)
    times = []
    for _ in range(n):
        a = ex.act(env)
        t0, c0 = time.perf_counter(), time.process_time()
        _, _, term, trunc, _ = env.step(a)
        times.append(time.perf_counter() - t0)
        if cpu is not None:
            cpu.append(time.process_time() - c0)
        if term or trunc:
            env.reset()
            ex.reset()
    return times


def bench_step(n: int, image_size: int) -> dict:
    """Step cost: with masks (what the ground-truth tracker needs), RGB only (the node without a
    segmentation subscriber), RGB without multisampling (aliased; not the default), physics only."""
    import torch

    from sim_node.env import EnvConfig, SimLauncherEnv

    torch.set_num_threads(1)
    env = SimLauncherEnv("pick_place", image_size=image_size, seed=0)
    cpu_full, cpu_rgb = [], []
    full, rgb = _time_steps(env, n, True, cpu_full), _time_steps(env, n, False, cpu_rgb)
    env.close()
    env0 = SimLauncherEnv("pick_place", image_size=image_size, seed=0, config=EnvConfig(rgb_samples=0))
    rgb0 = _time_steps(env0, n, False)
    env0.close()
    phys = _time_steps(SimLauncherEnv("pick_place", render=False, seed=0), n, False)
    ms = lambda x, q: float(np.percentile(np.asarray(x) * 1e3, q))  # noqa: E731
    return {"step_p50_ms": ms(full, 50), "step_p90_ms": ms(full, 90), "step_p99_ms": ms(full, 99),
            "rgb_only_p50_ms": ms(rgb, 50), "rgb_only_p90_ms": ms(rgb, 90),
            "rgb_no_msaa_p50_ms": ms(rgb0, 50), "physics_only_p50_ms": ms(phys, 50),
            "cpu_step_p50_ms": ms(cpu_full, 50), "cpu_step_p90_ms": ms(cpu_full, 90),
            "cpu_rgb_only_p50_ms": ms(cpu_rgb, 50), "cpu_rgb_only_p90_ms": ms(cpu_rgb, 90)}


def bench_period(seconds: float, segmentation: bool, realtime: int = 0, probe_realtime: bool = False) -> dict:
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import Image, JointState

    from msgs_py import qos
    from msgs_py.topics import RobotTopics

    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "ROS_DOMAIN_ID": os.environ.get("ROS_DOMAIN_ID", "77")}
    os.environ.update(env)
    burner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    script = os.path.join(os.path.dirname(sys.executable), "simlauncher-sim")
    node_proc = subprocess.Popen([script, "--ros-args", "-p", "robot:=bench", "-p", "mode:=wallclock",
                                  "-p", f"realtime_priority:={realtime}"], env=env,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    stamps, arrivals, wall = [], [], []
    if probe_realtime:  # before rclpy.init: the DDS receive threads inherit the policy
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(max(1, realtime - 1)))
    try:
        rclpy.init()
        node = rclpy.create_node("sim_bench")

        def on_js(m):
            stamps.append(m.header.stamp.sec * 1e9 + m.header.stamp.nanosec)
            arrivals.append(time.monotonic_ns())
            wall.append(time.time_ns())

        diag = {}

        def on_diag(arr):
            for st in arr.status:
                if st.name == "sim_node/bench":
                    diag.update({kv.key: kv.value for kv in st.values})

        from msgs_py.topics import DIAGNOSTICS_TOPIC
        node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, on_diag, qos.STATUS)
        topics = RobotTopics("bench")
        node.create_subscription(JointState, topics.joint_states, on_js, qos.OBSERVATION)
        if segmentation:  # as the ground-truth mask tracker does: the node then renders masks every step
            for cam in ("front", "side"):
                node.create_subscription(Image, topics.segmentation_gt(cam), lambda m: None, qos.OBSERVATION)
        deadline = time.monotonic() + 60
        while len(stamps) < 5 and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        stamps.clear(), arrivals.clear(), wall.clear()
        base = dict(diag)
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.01)
        counts = {k: int(diag.get(k, 0)) - int(base.get(k, 0)) for k in ("published_late", "ticks_missed")}
        node.destroy_node()
        rclpy.try_shutdown()
    finally:
        for p in (node_proc, burner):
            p.terminate()
            p.wait(5)
    err = lambda x: np.abs(np.diff(np.asarray(x, dtype=np.float64)) / 1e6 - 100.0)  # noqa: E731
    if len(stamps) < 3:
        return {"error": "too few joint_states received"}
    es, ea = err(stamps), err(arrivals)
    lat = (np.asarray(wall, dtype=np.float64) - np.asarray(stamps)) / 1e6  # stamp (nominal publish) -> arrival
    pct = lambda x, q: float(np.percentile(x, q))  # noqa: E731
    return {"messages": len(stamps), **counts, "stamp_period_err_p50_ms": pct(es, 50), "stamp_period_err_p99_ms": pct(es, 99),
            "arrival_period_err_p50_ms": pct(ea, 50), "arrival_period_err_p99_ms": pct(ea, 99),
            "arrival_period_err_max_ms": float(ea.max()), "stamp_to_arrival_p50_ms": pct(lat, 50),
            "stamp_to_arrival_p99_ms": pct(lat, 99)}


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="simlauncher bench sim", description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=200, help="control steps to time")
    p.add_argument("--image-size", type=int, default=128, help="camera resolution")
    p.add_argument("--seconds", type=float, default=20.0, help="duration of the period measurement")
    p.add_argument("--skip-node", action="store_true", help="only the in-process step benchmark")
    p.add_argument("--skip-step", action="store_true", help="only the node's period measurement")
    p.add_argument("--segmentation", action="store_true", help="the period probe also subscribes to segmentation_gt")
    p.add_argument("--realtime", type=int, default=0, help="the node's realtime_priority (0: normal scheduling, this benchmark's default; the node's own default is 20)")
    p.add_argument("--probe-realtime", action="store_true", help="the subscriber probe also runs SCHED_FIFO (a real-time consumer)")
    args = p.parse_args(argv)
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    if not args.skip_step:
        res = bench_step(args.steps, args.image_size)
        print("control step:", {k: round(v, 2) for k, v in res.items()})
    if not args.skip_node:
        res2 = bench_period(args.seconds, args.segmentation, args.realtime, args.probe_realtime)
        print(f"load average after: {os.getloadavg()[0]:.2f} (includes this benchmark's burner)")
        print("wall-clock period (other core busy):", {k: round(v, 2) if isinstance(v, float) else v for k, v in res2.items()})
    return 0
