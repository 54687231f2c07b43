"""learner_node: SimLauncher's RLPD learner over ROS 2.

Thin node: parameters → ``LearnerConfig``; transition records → ``LearnerService.ingest`` (acked once
journalled); a timer runs the owed updates a few at a time so incoming messages keep flowing; weights
(RELIABLE + TRANSIENT_LOCAL, depth 1) every ``publish_every`` updates; pace records for lock-step
actors; stats on ``/simlauncher/learner_stats``; checkpoints every ``checkpoint_every_s`` and on Ctrl-C.
"""
from __future__ import annotations

import os
import sys
import time
from pathlib import Path

from learner_node.config import LearnerConfig
from simlauncher.config_docs import help_text

SUMMARY = ("SimLauncher learner: buffers R / D_real / D_sim (demo bags loaded at start), trains RLPD with\n"
           "SimLauncher's demo mix and IBRL proposals, streams versioned weights to actors, checkpoints and resumes.")


def lower_priority(nice: int) -> bool:
    """Add ``nice`` to the calling thread only (Linux niceness is per thread; threads it starts later
    inherit it). Returns whether it was applied."""
    if nice <= 0 or not hasattr(os, "setpriority"):
        return False
    import threading

    tid = threading.get_native_id()
    try:
        os.setpriority(os.PRIO_PROCESS, tid, min(19, os.getpriority(os.PRIO_PROCESS, tid) + nice))
    except OSError:
        return False
    return True


class _LatestWorker:
    """One background thread running ``fn(item)`` on the newest submitted item (older ones are skipped).

    The learner encodes and publishes weights here (≈7 MB: ~15 ms encoding, plus the DDS write), so the
    training thread only copies the arrays (issue 6)."""

    def __init__(self, fn, on_error, name: str):
        import threading

        self._fn, self._on_error = fn, on_error
        self._cv = threading.Condition()
        self._item, self._closed, self.skipped = None, False, 0
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def submit(self, item) -> None:
        with self._cv:
            self.skipped += self._item is not None
            self._item = item
            self._cv.notify()

    def _run(self) -> None:
        while True:
            with self._cv:
                while self._item is None and not self._closed:
                    self._cv.wait()
                if self._item is None:
                    return
                item, self._item = self._item, None
            try:
                self._fn(item)
            except Exception as exc:  # noqa: BLE001 - a failed publish is logged; the next one retries
                self._on_error(f"weights publish failed: {exc!r}")

    def close(self) -> None:
        """Finish the queued item, then stop."""
        with self._cv:
            self._closed = True
            self._cv.notify()
        self._thread.join(timeout=10.0)


def _build_node():
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from rclpy.node import Node
    from std_msgs.msg import UInt8MultiArray

    from learner_node.service import LearnerService
    from msgs_py import qos, topics
    from msgs_py.errors import DecodeError
    from msgs_py.records import msg_to_bytes, record_to_msg
    from msgs_py.rejections import RejectionCounter
    from msgs_py.transition_codec import ack_to_record
    from simlauncher.config_docs import declare_config

    class LearnerNode(Node):
        """Wires ROS topics to ``LearnerService``."""

        def __init__(self):
            super().__init__("learner")
            self.cfg = declare_config(self, LearnerConfig)
            log = self.get_logger()
            self.rejections = RejectionCounter(log=log.warning)
            log.info(f"learner: task={self.cfg.task} method={self.cfg.method} run_dir={self.cfg.run_dir}"
                     + (f" agent_overrides={self.cfg.agent_overrides}" if self.cfg.agent_overrides else "") + "; loading…")
            self.service = LearnerService(self.cfg, log=log.info, warn=log.warning)
            self.weights_pub = self.create_publisher(UInt8MultiArray, topics.WEIGHTS_TOPIC, qos.WEIGHTS)
            self.ack_pub = self.create_publisher(UInt8MultiArray, topics.TRANSITION_ACKS_TOPIC, qos.TRANSITIONS)
            self.pace_pub = self.create_publisher(UInt8MultiArray, topics.PACE_TOPIC, qos.STATUS)
            self.stats_pub = self.create_publisher(DiagnosticArray, topics.LEARNER_STATS_TOPIC, qos.STATUS)
            self.create_subscription(UInt8MultiArray, topics.TRANSITIONS_TOPIC, self._on_transitions, qos.TRANSITIONS)
            self._msgs = (DiagnosticArray, DiagnosticStatus, KeyValue)
            self._record_to_msg, self._msg_to_bytes, self._ack = record_to_msg, msg_to_bytes, ack_to_record
            self._DecodeError = DecodeError
            self._weights_ms = {"snapshot": 0.0, "encode_publish": 0.0}
            self._weights_worker = _LatestWorker(self._encode_and_publish, log.error, "weights-publisher")
            self._encode_and_publish(self.service.weights_snapshot())  # first weights before training starts
            self._last_log = time.monotonic()
            self.create_timer(0.002, self._train_tick)
            self.create_timer(0.1, self._pace_tick)
            self.create_timer(1.0, self._stats_tick)
            from simlauncher.realtime import freeze_startup_objects
            freeze_startup_objects()  # torch, rclpy, buffers: never walked again by full collections
            if lower_priority(self.cfg.nice):  # after the DDS and publisher threads exist: they keep theirs
                log.info(f"training thread at niceness +{self.cfg.nice}: the control path preempts training")
            log.info("learner ready: " + ", ".join(f"{k}={v}" for k, v in self.service.stats().items() if k.startswith("buffer_")))

        def _on_transitions(self, msg):
            try:
                actor, seq, n = self.service.ingest(self._msg_to_bytes(msg))
            except self._DecodeError as err:
                self.rejections.reject("transitions", err)
                return
            except KeyError as err:  # meta without actor_id/seq
                self.rejections.reject("transitions", self._DecodeError("bad_meta", f"missing {err}"))
                return
            self.ack_pub.publish(self._record_to_msg(self._ack(actor, [seq])))

        def _publish_weights(self):
            """Training thread: copy the arrays only; encoding and the DDS write run on the worker."""
            t0 = time.perf_counter()
            self._weights_worker.submit(self.service.weights_snapshot())
            self._weights_ms["snapshot"] = (time.perf_counter() - t0) * 1e3

        def _encode_and_publish(self, snapshot):
            t0 = time.perf_counter()
            self.weights_pub.publish(self._record_to_msg(self.service.encode_weights(snapshot)))
            self._weights_ms["encode_publish"] = (time.perf_counter() - t0) * 1e3

        def _train_tick(self):
            done = self.service.train(self.cfg.updates_per_tick)
            if done and self.service.weights_due():
                self._publish_weights()
            if self.service.checkpoint_due():
                self._checkpoint()

        def _pace_tick(self):
            self.pace_pub.publish(self._record_to_msg(self.service.pace_payload()))

        def _stats_tick(self):
            stats = self.service.stats()
            stats.update({f"rejected_{k}": v for k, v in self.rejections.as_key_values()})
            stats.update({f"weights_{k}_ms": round(v, 2) for k, v in self._weights_ms.items()})
            DA, DS, KV = self._msgs
            arr = DA(status=[DS(name="learner", level=DS.OK, message="training" if stats["updates"] else "warming up",
                                values=[KV(key=k, value=str(v)) for k, v in stats.items()])])
            arr.header.stamp = self.get_clock().now().to_msg()
            self.stats_pub.publish(arr)
            self.service.append_stats_csv()
            if time.monotonic() - self._last_log >= 10.0:
                self._last_log = time.monotonic()
                self.get_logger().info(
                    f"updates={stats['updates']} env_steps={stats['env_steps']} weights=v{stats['weights_version']} "
                    f"R={stats.get('buffer_online', 0)} D_real={stats.get('buffer_real', 0)} D_sim={stats.get('buffer_sim', 0)} "
                    f"episodes ok/fail={stats['episodes_success']}/{stats['episodes_failure']}")

        def _checkpoint(self):
            t0 = time.perf_counter()
            path = self.service.checkpoint()
            self.get_logger().info(f"checkpoint {path} ({time.perf_counter() - t0:.2f}s, {self.service.updates} updates)")

        def destroy_node(self):
            # Ctrl-C: leave a complete checkpoint behind (print: ROS logging is gone with the context)
            self._weights_worker.close()
            t0 = time.perf_counter()
            path = self.service.checkpoint()
            print(f"[learner] final checkpoint {path} ({time.perf_counter() - t0:.2f}s, {self.service.updates} updates)",
                  flush=True)
            self.service.close()
            super().destroy_node()

    return LearnerNode


# Fast DDS resends a lost fragment of a RELIABLE sample only after the writer's next heartbeat, 3 s by
# default; a 3.5 MB weights record is ~55 fragments, and a reader starved of CPU drops some from its
# shared-memory port. Measured here: single weight-sync samples of 3.0 and 5.8 s (docs/bench/system.md).
# 100 ms heartbeats bound that recovery; the extra traffic is a few small packets per second per writer.
FASTDDS_PROFILE = """<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <publisher profile_name="simlauncher_learner_writers" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
    </times>
  </publisher>
</profiles>
"""


def use_fast_heartbeats() -> str | None:
    """Point Fast DDS at ``FASTDDS_PROFILE`` unless the user gave a profile file or another RMW; call
    before ``rclpy.init`` (the participant reads it when created). Returns the file used, if any."""
    import tempfile

    if os.environ.get("FASTRTPS_DEFAULT_PROFILES_FILE") or os.environ.get("FASTDDS_DEFAULT_PROFILES_FILE"):
        return None
    if os.environ.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp") != "rmw_fastrtps_cpp":
        return None
    path = Path(tempfile.gettempdir()) / "simlauncher_learner_fastdds.xml"  # one shared, constant file
    if not path.exists() or path.read_text() != FASTDDS_PROFILE:
        tmp = path.with_name(f".{path.name}.{os.getpid()}")
        tmp.write_text(FASTDDS_PROFILE)
        os.replace(tmp, path)  # atomic: a learner starting at the same time never reads half a file
    os.environ["FASTRTPS_DEFAULT_PROFILES_FILE"] = str(path)
    return str(path)


def main(args=None) -> int:
    argv = sys.argv if args is None else args
    if any(a in ("-h", "--help") for a in argv[1:]):
        print(help_text(LearnerConfig, "simlauncher-learner", SUMMARY))
        return 0
    from msgs_py.ros_context import spin_node

    use_fast_heartbeats()
    try:
        return spin_node(_build_node(), args=argv)
    except (ValueError, FileNotFoundError) as exc:  # bad configuration or missing inputs: say what and stop
        print(f"simlauncher-learner: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
