"""Opt-in real-time scheduling for control loops (the nodes' ``realtime_priority`` parameters)."""
from __future__ import annotations

import gc
import os
import time


def set_realtime(priority: int) -> str | None:
    """SCHED_FIFO ``priority`` (1-99) for the *calling thread* (Linux applies it per thread), as robot
    drivers run their control loops; None on success or when 0, else why it was not applied (no
    CAP_SYS_NICE, not Linux). Worker threads keep normal scheduling, so they never preempt the loop."""
    if priority <= 0:
        return None
    if not hasattr(os, "sched_setscheduler"):
        return "this OS has no sched_setscheduler"
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (PermissionError, OSError) as exc:
        return f"{exc} (grant CAP_SYS_NICE or set realtime_priority to 0)"
    return None


class FullCollectionTimer:
    """``gc.callbacks`` hook that times full (generation-2) collections: how many, the longest pause, and
    each pause handed to ``on_pause_ms`` (e.g. a node's timing record). Nodes show it in diagnostics, so a
    stall in a control loop can be told apart from a scheduling one."""

    def __init__(self, on_pause_ms=None) -> None:
        self.count = 0
        self.max_ms = 0.0
        self._on_pause_ms = on_pause_ms
        self._started: float | None = None

    def __call__(self, phase: str, info: dict) -> None:
        if info.get("generation") != 2:
            return
        if phase == "start":
            self._started = time.perf_counter()
        elif self._started is not None:
            ms = (time.perf_counter() - self._started) * 1e3
            self._started = None
            self.count += 1
            self.max_ms = max(self.max_ms, ms)
            if self._on_pause_ms is not None:
                self._on_pause_ms(ms)

    def as_key_values(self) -> list[tuple[str, str]]:
        return [("gc_full_count", str(self.count)), ("gc_full_max_ms", f"{self.max_ms:.1f}")]


def freeze_startup_objects(on_pause_ms=None) -> FullCollectionTimer:
    """Collect once, then ``gc.freeze()`` what start-up left (imports, MuJoCo/torch objects, rclpy
    entities), so later full collections walk only what the run allocates; returns the timer of those
    collections. Measured on the 2-core VM: a full collection walked 330k objects in 170-370 ms in the
    actor and 51k in 29 ms in sim_node (imports alone) — long enough to make a 10 Hz tick late when it
    fires mid-loop (docs/bench/system.md). Call it at the end of a node's start-up."""
    gc.collect()
    gc.freeze()
    timer = FullCollectionTimer(on_pause_ms)
    gc.callbacks.append(timer)
    return timer
