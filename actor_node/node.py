"""actor_node: the 10 Hz control loop of SimLauncher over ROS 2.

Thin node: parameters → ``ActorConfig``; subscriptions feed ``ObservationAssembler``; complete
observations go to ``ActorCore``, whose outputs are published. Weights, acks and pace records from the
learner are decoded here and handed to the core. Everything with maths lives in the pure modules.
"""
from __future__ import annotations

import os
import sys
import time

import numpy as np

from actor_node.config import ActorConfig
from simlauncher.config_docs import help_text

SUMMARY = ("SimLauncher actor: reads the robot's (masked) observations, acts with RL + BC policies under\n"
           "action proposal, sends transitions to the learner, swaps in streamed weights, records MCAP bags.")


def _tune_runtime(core) -> None:
    """Interpreter settings for a latency-critical loop that shares its process with worker threads.

    * ``gc.freeze()`` after start-up: torch, rclpy and the networks leave ~300k long-lived objects; a full
      collection that walks them took 170 ms here (measured), and one can fire in the middle of a step.
      Frozen objects are skipped, so later full collections only walk what the run allocates.
    * Switch interval 1 ms (CPython default 5 ms): the weight loader and the bag writer hold the GIL in
      Python code; a control step waiting for it then waits ≤ 1 ms instead of ≤ 5 ms.
    Full-collection pauses are timed into the diagnostics (``gc_full_ms_*``).
    """
    from simlauncher.realtime import freeze_startup_objects

    freeze_startup_objects(on_pause_ms=lambda ms: core.record_timing("gc_full", ms))
    sys.setswitchinterval(0.001)


def _build_node(cfg_args):
    import rclpy
    from rclpy.node import Node
    from std_msgs.msg import String, UInt8MultiArray
    from sensor_msgs.msg import Image, JointState
    from geometry_msgs.msg import PoseStamped
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from std_srvs.srv import Trigger

    from actor_node.core import ActorCore
    from actor_node.observation import ObservationAssembler, required_joints
    from msgs_py import qos, topics
    from msgs_py.errors import DecodeError, decode_error
    from msgs_py.image_codec import msg_to_image
    from msgs_py.records import msg_to_bytes, record_to_msg, decode_record, Kind
    from msgs_py.rejections import RejectionCounter
    from msgs_py.robot_codec import action_to_msg, msg_to_action, msg_to_joint_state, msg_to_pose, msg_to_task_status
    from msgs_py.stamps import stamp_to_ns
    from msgs_py.transition_codec import record_to_ack, record_to_weights
    from simlauncher.config_docs import declare_config
    from simlauncher.task_spec import get_task

    def _decode_weights(data):
        arrays, version, meta = record_to_weights(data)
        return arrays, dict(meta, version=version)

    class ActorNode(Node):
        """Wires ROS topics to ``ActorCore``."""

        def __init__(self):
            super().__init__("actor")
            self.cfg = declare_config(self, ActorConfig)
            self.task = get_task(self.cfg.task)
            self.rejections = RejectionCounter(log=self.get_logger().warning)
            self._needed_joints = required_joints(self.task)
            self.core = ActorCore(self.cfg, self.task, self._make_policy(), self._make_recorder())
            lock = self.cfg.control == "lockstep"
            self.asm = ObservationAssembler(self.task, "exact" if lock else self.cfg.assembly,
                                            max_age_ns=int(1.5e9 / self.cfg.rate_hz))
            self.t = topics.RobotTopics(self.cfg.robot)
            self._subscribe(lock)
            self._advertise(lock)
            self._init_loop_state()
            self._start_timers(lock)
            self._msgs = dict(DiagnosticArray=DiagnosticArray, DiagnosticStatus=DiagnosticStatus, KeyValue=KeyValue)
            self._codec = dict(action_to_msg=action_to_msg, record_to_msg=record_to_msg)
            self._tune_process()
            self.get_logger().info(
                f"actor {self.core.actor_id}: task={self.task.name} method={self.cfg.method} mode={self.cfg.mode} "
                f"control={self.cfg.control} robot=/{self.cfg.robot} run_dir={self.cfg.run_dir}"
                + (f" agent_overrides={self.cfg.agent_overrides}" if self.cfg.agent_overrides else ""))

        # ---- construction: each piece of the node, in the order __init__ builds it -----------
        def _make_policy(self):
            """The RL + BC policy and its background weight loader (``self.loader``); none in teleop."""
            self.loader = None
            if self.cfg.mode == "teleop":
                return None
            from actor_node.policy import ActorPolicy, WeightLoader
            policy = ActorPolicy(self.task, self.cfg.method, self.cfg.bc_policy, seed=self.cfg.seed,
                                 agent_overrides=self.cfg.agent_overrides)
            # decode + load on a background thread; the control step only swaps (issue 6)
            # Ready weights are swapped by a guard-condition callback on this (single-threaded) executor:
            # at once, yet never inside a control step, which runs on the same thread.
            self._weights_ready_gc = self.create_guard_condition(self.core_swap_weights)
            # realtime: one step below the loop, so on a busy machine ~10 ms of decoding every few seconds
            # is not queued behind other jobs (weight-sync tail, docs/bench/system.md) yet never preempts a step
            rt = max(1, self.cfg.realtime_priority - 1) if self.cfg.realtime_priority > 0 else 0
            self.loader = WeightLoader(_decode_weights, policy.prepare, self._weights_rejected,
                                       on_ready=self._weights_ready_gc.trigger, realtime_priority=rt)
            return policy

        def _make_recorder(self):
            """The MCAP bag recorder, writing on its own thread; none unless ``record`` is set."""
            if not self.cfg.record:
                return None
            from actor_node.core import BackgroundRecorder
            from actor_node.recorder import BagRecorder
            return BackgroundRecorder(BagRecorder(self.cfg.run_dir, self.task, self.cfg.robot,
                                                  separate_failures=self.cfg.mode == "collect"),
                                      on_error=self.get_logger().error, gated=True)

        def _subscribe(self, lock):
            """The robot's observations, the learner's weights / acks / pace, and teleop input."""
            obs_qos = qos.OBSERVATION if lock else qos.SENSOR
            for cam in self.task.cameras:
                name = self.t.image_masked(cam) if self.cfg.image_topic == "image_masked" else self.t.image_raw(cam)
                self.create_subscription(Image, name, lambda m, c=cam: self._on_image(c, m), obs_qos)
            self.create_subscription(JointState, self.t.joint_states, self._on_joints, obs_qos)
            self.create_subscription(PoseStamped, self.t.tcp_pose, self._on_tcp, obs_qos)
            self.create_subscription(JointState, self.t.task_status, self._on_status, qos.OBSERVATION)
            self.create_subscription(UInt8MultiArray, topics.WEIGHTS_TOPIC, self._on_weights, qos.WEIGHTS)
            self.create_subscription(UInt8MultiArray, topics.TRANSITION_ACKS_TOPIC, self._on_ack, qos.TRANSITIONS)
            if lock:  # pace records (10 Hz) only pace lock-step actors; wall-clock ones need not decode them
                self.create_subscription(UInt8MultiArray, topics.PACE_TOPIC, self._on_pace, qos.STATUS)
            if self.cfg.mode == "teleop":
                self._teleop_action = None
                self.create_subscription(JointState, self.t.teleop_command, self._on_teleop, qos.COMMAND)
                self.create_subscription(String, self.t.teleop_events, self._on_teleop_event, qos.STATUS)

        def _advertise(self, lock):
            """Commands (optionally on a deadline thread), transitions, diagnostics and the reset client."""
            self.cmd_pub = self.create_publisher(JointState, self.t.command, qos.COMMAND)
            self.deadline = None
            if self.cfg.command_delay_ms > 0 and not lock:
                from actor_node.core import DeadlinePublisher
                self.deadline = DeadlinePublisher(self.cmd_pub.publish, self._command_sent,
                                                  realtime_priority=self.cfg.realtime_priority)
            self.tr_pub = self.create_publisher(UInt8MultiArray, topics.TRANSITIONS_TOPIC, qos.TRANSITIONS)
            self.diag_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS_TOPIC, qos.STATUS)
            self.reset_cli = self.create_client(Trigger, self.t.reset_service)

        def _init_loop_state(self):
            """The episode state machine starts in ``reset``: reset -> awaiting_first -> running."""
            self._state = "reset"
            self._deferred = None
            self._first_obs = None
            self._reset_after_stamp = -1
            self._reset_future = None
            self._last_stamp = -1
            self._last_progress = 0.0

        def _start_timers(self, lock):
            self.create_timer(0.2, self._housekeeping)
            # 50 Hz retries only while something waits (a reset, a held step): an idle 50 Hz timer costs the
            # executor ~5 % of a core in wake-ups (py-spy, issue 6) on the core the sim and tracker share
            self._retry_timer = self.create_timer(0.02, self._retry_deferred)
            if not lock and self.cfg.assembly == "latest":
                self.create_timer(1.0 / self.cfg.rate_hz, self._on_tick)

        def _tune_process(self):
            """GC and GIL settings, then realtime priorities: this thread runs the executor (the loop);
            DDS threads and the bag writer go one tier below it."""
            _tune_runtime(self.core)
            from simlauncher.realtime import apply_realtime
            for warning in apply_realtime(self.cfg.realtime_priority, self.cfg.realtime_worker_priority):
                self.get_logger().warning(warning)

        # ---- decoding: bad messages are counted and dropped, never crash the loop ----------
        def _decode(self, source, fn, msg):
            try:
                return fn(msg)
            except DecodeError as err:
                self.rejections.reject(source, err)
                return None

        def _offer(self, obs):
            if obs is None:
                return
            if self.cfg.control == "wallclock":
                # a complete observation older than 1.5 periods is stale: hold (no command) and count it
                age = self.get_clock().now().nanoseconds - obs.stamp_ns
                if age > self.asm.max_age_ns:
                    self.asm.stale += 1
                    self.core.held["stale"] = self.asm.stale
                    return
            self._handle(obs)

        def _on_image(self, cam, msg):
            img = self._decode(f"image:{cam}", lambda m: msg_to_image(m, expect_encoding="rgb8"), msg)
            if img is not None:
                self._offer(self.asm.add_image(cam, stamp_to_ns(msg.header.stamp), img))

        def _on_joints(self, msg):
            js = self._decode("joint_states", msg_to_joint_state, msg)
            if js is not None and not set(self._needed_joints) <= set(js.names):
                missing = sorted(set(self._needed_joints) - set(js.names))
                self.rejections.reject("joint_states", decode_error(
                    "bad_names", f"joint_states lacks {missing} that task {self.task.name!r} needs; check the driver"))
                return
            if js is not None:
                self._offer(self.asm.add_joints(js.stamp_ns, js.names, js.position))

        def _on_tcp(self, msg):
            pose = self._decode("tcp_pose", msg_to_pose, msg)
            if pose is not None:
                self._offer(self.asm.add_tcp(pose.stamp_ns, pose.xyz))

        def _on_status(self, msg):
            st = self._decode("task_status", msg_to_task_status, msg)
            if st is not None:
                self._offer(self.asm.add_status(st.stamp_ns, st.success, st.episode_step, st.sim_unstable))

        def _on_weights(self, msg):
            if self.loader is not None:  # teleop has no policy: weights are not needed
                self.loader.submit(msg.data)  # a reference only; the loader thread decodes and checks it

        def _command_sent(self, stamp_ns, now_ns):
            if self.cfg.control != "lockstep":  # lock-step stamps are sim time (/clock), not wall time
                self.core.record_timing("stamp_to_command", (now_ns - stamp_ns) / 1e6)

        def core_swap_weights(self):
            self.core.swap_weights()

        def _weights_rejected(self, err):
            """Loader thread: a record that does not decode or does not fit the networks is counted."""
            if not isinstance(err, DecodeError):
                err = decode_error("bad_shape", f"weights do not fit this actor's networks: {err}")
            self.rejections.reject("weights", err)

        def _on_ack(self, msg):
            ack = self._decode("ack", lambda m: record_to_ack(msg_to_bytes(m)), msg)
            if ack is not None and ack[0] == self.core.actor_id:
                self.core.outbox.ack(ack[1])

        def _on_pace(self, msg):
            rec = self._decode("pace", lambda m: decode_record(msg_to_bytes(m), expect_kind=Kind.PACE), msg)
            if rec is not None and self.cfg.control == "lockstep":
                self.core.on_pace(int(rec.meta["allowed_env_steps"]))

        def _on_teleop(self, msg):
            action = self._decode("teleop_command", lambda m: msg_to_action(m, self.task), msg)
            if action is not None:
                self._teleop_action = action
                self._teleop_stamp = stamp_to_ns(msg.header.stamp)

        def _teleop_for(self, obs):
            """Lock-step: the teleop command stamped for this observation (None: wait for it); wall-clock
            (a person at a SpaceMouse): the latest one."""
            action = getattr(self, "_teleop_action", None)
            if self.cfg.control == "lockstep" and getattr(self, "_teleop_stamp", None) != obs.stamp_ns:
                return None
            return action

        def _on_teleop_event(self, msg):
            if msg.data in ("reset", "discard"):
                self.get_logger().info(f"teleop event {msg.data!r}: ending the episode")
                self._state = "reset"
                self._retry_timer.reset()

        # ---- the loop ------------------------------------------------------------------------
        def _on_tick(self):
            obs = self.asm.latest(self.get_clock().now().nanoseconds)
            if obs is None:
                self.core.held["stale"] = self.asm.stale
                return
            if obs.stamp_ns != self._last_stamp:
                self._handle(obs)

        def _retry_deferred(self):
            if self._state == "awaiting_first" and self._first_obs is not None:
                self._begin_episode()
            if self._deferred is not None and self.core.may_step() is None:
                obs, self._deferred = self._deferred, None
                self._handle(obs)
            if self._state == "reset" and self._reset_future is None:
                self._request_reset()
            if self._state == "running" and self._deferred is None:
                self._retry_timer.cancel()  # nothing waits; re-armed by the next hold or reset

        def _handle(self, obs):
            if self._state in ("reset", "awaiting_first"):
                # The first observation of the new episode may arrive before the reset response does.
                if obs.episode_step == 0 and obs.stamp_ns > self._reset_after_stamp:
                    self._first_obs = obs
                if self._state == "awaiting_first" and self._first_obs is not None:
                    self._begin_episode()
                return
            if self._state != "running":
                return
            why = self.core.may_step()
            if why is not None:
                self.core.held[why] += 1
                self._deferred = obs
                self._retry_timer.reset()
                return
            teleop = self._teleop_for(obs) if self.cfg.mode == "teleop" else None
            if self.cfg.mode == "teleop" and teleop is None and self.cfg.control == "lockstep":
                self.core.held["teleop"] += 1
                self._deferred = obs  # retried when the teleop command for this stamp arrives
                self._retry_timer.reset()
                return
            self._last_stamp = obs.stamp_ns
            t0 = time.perf_counter()
            self._publish(obs, self.core.on_observation(obs, teleop), t0)

        def _begin_episode(self):
            why = self.core.may_step()
            if why is not None:
                self.core.held[why] += 1
                self._retry_timer.reset()
                return  # retried by _retry_deferred while awaiting_first
            if self.cfg.mode == "teleop" and self.cfg.control == "lockstep" and self._teleop_for(self._first_obs) is None:
                self.core.held["teleop"] += 1
                return
            obs, self._first_obs = self._first_obs, None
            self._state = "running"
            self._last_stamp = obs.stamp_ns
            t0 = time.perf_counter()
            self._publish(obs, self.core.start_episode(obs, self._teleop_for(obs) if self.cfg.mode == "teleop" else None), t0)

        def _publish(self, obs, out, t0=None):
            if out.action is not None and not (out.episode is not None):
                msg = action_to_msg(self.task, out.action, obs.stamp_ns)
                if t0 is not None:  # where the control step's time goes (diagnostics, issue 6)
                    self.core.record_timing("step", (time.perf_counter() - t0) * 1e3)
                    if self.cfg.control != "lockstep":  # lock-step stamps are sim time, not comparable to the wall clock
                        self.core.record_timing("stamp_to_decision", (time.time_ns() - obs.stamp_ns) / 1e6)
                if self.deadline is not None:
                    self.deadline.submit(msg, obs.stamp_ns + int(self.cfg.command_delay_ms * 1e6), obs.stamp_ns)
                else:
                    self.cmd_pub.publish(msg)
                    self._command_sent(obs.stamp_ns, time.time_ns())
            self._send_due()
            if self.core.recorder is not None:
                self.core.recorder.release()  # the command is out: bag writing may use the CPU now
            if out.episode is not None:
                e = out.episode
                self.get_logger().info(
                    f"episode {e.episode_id}: success={int(e.success)} steps={e.steps} | success@20="
                    f"{self.core.stats.success_rate:.2f} env_steps={self.core.env_steps} "
                    f"weights=v{self.core.weights_version} bc/rl={e.sources.get('bc', 0)}/{e.sources.get('rl', 0)}")
            if out.stop:
                self.get_logger().info(f"done: {self.core.episodes} episodes, {self.core.successes} successes")
                self._state, self._drain_deadline = "draining", time.monotonic() + self.cfg.drain_timeout_s
                self._exit_when_drained()
            if out.reset:
                self._state = "reset"
                self._retry_timer.reset()

        def _warn_if_starved(self):
            """Lock-step waits for every observation: say which parts are missing instead of hanging silently."""
            if self._state != "running" or self._deferred is not None:
                self._starved_since = None
                return
            now = time.monotonic()
            if getattr(self, "_seen_stamp", None) != self._last_stamp:
                self._seen_stamp, self._starved_since = self._last_stamp, now
                return
            if self._starved_since is not None and now - self._starved_since > 5.0:
                self.get_logger().warning(
                    f"no complete observation for {now - self._starved_since:.0f} s after stamp {self._last_stamp}; "
                    f"parts received: {self.asm.pending_parts()} — check the sim, the mask tracker's diagnostics "
                    "(a withheld masked frame) and the camera topics")
                self._starved_since = now

        def _request_reset(self):
            if not self.reset_cli.service_is_ready():
                return
            self._reset_after_stamp = self._last_stamp
            self._first_obs = None
            self._deferred = None
            self._reset_future = self.reset_cli.call_async(Trigger.Request())
            self._reset_future.add_done_callback(self._on_reset_done)

        def _on_reset_done(self, future):
            self._reset_future = None
            res = future.result()
            if res is None or not res.success:
                self.get_logger().warning(f"reset failed: {getattr(res, 'message', 'no response')}; retrying")
                return
            self._state = "awaiting_first"
            if self._first_obs is not None:
                self._begin_episode()

        def _send_due(self):
            for batch in self.core.outbox.due():
                self.tr_pub.publish(record_to_msg(batch.payload))

        def _exit_when_drained(self):
            """Stop once the learner holds every sent transition (or the drain timeout passed: say how many not)."""
            pending = self.core.outbox.pending_transitions
            if pending and time.monotonic() < self._drain_deadline:
                return
            if pending:
                self.get_logger().warning(f"stopping with {pending} transitions unacknowledged after "
                                          f"{self.cfg.drain_timeout_s:.0f} s (is the learner running?)")
            self._state = "stopped"
            raise SystemExit(0)

        def _housekeeping(self):
            self._send_due()
            if self._state == "draining":
                self._exit_when_drained()
            self._warn_if_starved()
            self._ticks = getattr(self, "_ticks", -1) + 1
            if self._ticks % 5:  # resends at 5 Hz, diagnostics at 1 Hz (percentiles cost ~1 ms of the loop's core)
                return
            d = self.core.diagnostics()
            d.update({f"rejected_{k}": v for k, v in self.rejections.as_key_values()})
            if self.deadline is not None:
                d.update(command_late=self.deadline.late, command_replaced=self.deadline.replaced)
            if self.loader is not None and self.loader.load_ms:  # decode + load on the loader thread
                ms = np.asarray(self.loader.load_ms)
                d.update(weights_decode_load_ms_p50=round(float(np.percentile(ms, 50)), 2),
                         weights_decode_load_ms_max=round(float(ms.max()), 2), weights_skipped=self.loader.skipped)
            D = self._msgs
            status = D["DiagnosticStatus"](name=f"actor/{self.core.actor_id}", hardware_id=self.cfg.robot,
                                            level=D["DiagnosticStatus"].OK if not self.core.outbox.full else D["DiagnosticStatus"].WARN,
                                            message=self._state,
                                            values=[D["KeyValue"](key=k, value=str(v)) for k, v in d.items()])
            arr = D["DiagnosticArray"](status=[status])
            arr.header.stamp = self.get_clock().now().to_msg()
            self.diag_pub.publish(arr)

        def destroy_node(self):
            if self.deadline is not None:
                self.deadline.close()
            if self.loader is not None:
                self.loader.close()
            if self.core.recorder is not None:
                self.core.recorder.interrupt()  # Ctrl-C mid-episode: queued writes first, then close the bag
                self.core.recorder.close()
            self.core.write_summary()
            super().destroy_node()

    return ActorNode


def main(args=None) -> int:
    argv = sys.argv if args is None else args
    if any(a in ("-h", "--help") for a in argv[1:]):
        print(help_text(ActorConfig, "simlauncher-actor", SUMMARY))
        return 0
    from msgs_py.ros_context import spin_node

    try:
        code = spin_node(_build_node(argv), args=argv)
    except ValueError as exc:  # bad configuration: say what and stop
        print(f"simlauncher-actor: {exc}", file=sys.stderr)
        return 2
    # Everything is closed (bags, summary, ROS context). Exit now: a finished run once hung in interpreter
    # teardown (DDS / torch threads) after this point, which would keep a supervisor waiting forever.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    sys.exit(main())
