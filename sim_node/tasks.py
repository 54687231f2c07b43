"""Per-task scene logic: randomisation, success, shaped reward and privileged state (pure numpy).

Each task reads a :class:`SceneState` snapshot (built by the env from MuJoCo data) so the logic is
testable without the simulator internals.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim_node import mjcf

# Success thresholds (issue 3 task table).
PLACE_OPEN_WIDTH = 0.05  # gripper counts as open above this total finger width (banana is 3.6 cm thick)
REST_SPEED = 0.05  # m/s: "resting" on the plate
INSERT_DEPTH = 0.05  # toast bottom must be this far below the toaster top
LIFT_HEIGHT = 0.05  # dex grasp: can lifted >= 5 cm (paper task description)

# Dense-reward stages (see TaskLogic.stage). Carry heights are object-centre heights that clear the
# fixtures: the scale plate top is at 5 cm (banana half-thickness 1.8 cm), the toaster top at 12 cm
# (toast half-height 4.5 cm) — the scripted expert carries at the same heights.
N_STAGES = {"pick_place": 5, "pick_insert": 4, "dex_grasp": 2}
CARRY_Z = {"pick_place": 0.15, "pick_insert": 0.22}  # dex lifts LIFT_HEIGHT above obj_init instead
# Object centre this close (xy) to the goal -> the "lower" stage. The banana (3.6 x 19 cm) resting with its
# centre of mass within 5 cm of the centre of the 16 cm plate stays on it, its overhanging tip above the
# scale base, never the table; a wide column keeps exploration noise from throwing a descending banana
# back to "carry" (docs/pretrain.md attempt 6). Toast in the slot has 7.5 mm clearance per side; its 2 cm column
# is wider than that for the same reason, and the insert progress itself pays the last millimetres.
ALIGN_XY = {"pick_place": 0.05, "pick_insert": 0.02}
CLOSE_RADIUS = 0.015  # m: closing pays only with the TCP this close to the grasp point (else fingers hit it)
DEX_FLEX = np.array([0, 4, 13])  # LEAP MCP flexion of index, middle, thumb (joint 8 is frozen by default)
DEX_FLEX_CLOSED = 1.75  # rad: the expert's closing posture for those joints (sim_node.expert.DEX_CLOSED)
# Grasp detection (docs/pretrain.md attempts 7-8). Both pads touching is not a grasp: closed fingers pressing on
# a toppled toast from outside touch it with both pads at width ~0. The real grasps measure 2.4 cm (toast,
# 2.5 cm thick) and 3.1-3.5 cm (banana, 3.6 cm), so 1 cm separates "object between the pads" from "pinching air
# or an edge". The LEAP hand's palm resting on the lid plus one fingertip also makes 2 contacts; the expert's
# hand is >= 70 % flexed at its first real grasp, so half-flexed MCPs are required too.
GRASP_MIN_WIDTH = 0.01  # m, total finger opening; tested for the toast only (GRASP_WIDTH_TASKS)
# Not for the banana: with the test, PPO on pick_place never got going (stage 1 in 2-4 % of episodes until 145k,
# seed 0; bisected to f7fc5b6, docs/results.md "Rerun with the current code"). Its early policies touch the
# banana with both pads at widths <= 1 cm (31 of 332 grasped steps at 61k env steps), and the carry stage
# those touches open is the stepping stone to real grasps; a flat banana cannot be knocked over, which is
# what made the fake grasp harmful on the toast.
GRASP_WIDTH_TASKS = ("pick_insert",)
DEX_GRASP_MIN_FLEX = 0.5  # mean MCP flexion (fraction of DEX_FLEX_CLOSED)
# Upright objects (toast 2.5 x 9 x 9 cm, can 6.6 x 12 cm) topple when the fingers sweep into them from the side.
# A toppled toast cannot be inserted nor a toppled can be grasped from above, so reach progress is halved then,
# and the reach distance grows below a funnel over the grasp point. Halved, not zeroed: with zero
# (attempt 8) the policy hovered 11 cm above the toast for the whole run, because a noisy descent (σ ≈ 0.55)
# topples the toast 5 times in 20 and the cliff made any descent look bad (probe: docs/pretrain.md).
TOPPLE_TILT_DEG = 30.0
TOPPLED_SCALE = 0.5
UPRIGHT_TASKS = ("pick_insert", "dex_grasp")
FUNNEL_SLOPE = 1.0  # funnel height above the grasp point per metre of TCP xy error (attempt 8: 2.0) ...
FUNNEL_MAX = 0.04  # ... capped 4 cm above the grasp point (toast top: +2.2 cm). Attempts 9-12 had 8 cm (the
# expert's pre-grasp height): the policies sat on that floor with the weak far-field xy pull left to close the gap.


@dataclass
class SceneState:
    """What the task logic needs from the simulator at one instant."""

    tcp: np.ndarray
    """TCP position (m, base frame)."""
    tcp_vel: np.ndarray
    """TCP linear velocity (m/s)."""
    grip: np.ndarray
    """Gripper width [1] (gripper tasks) or 16 LEAP joint positions (dex)."""
    obj_pos: np.ndarray
    """Task object position."""
    obj_quat: np.ndarray
    """Task object orientation (wxyz)."""
    obj_vel: np.ndarray
    """Task object linear velocity."""
    obj_init: np.ndarray
    """Object position after the reset settle."""
    contacts: dict
    """Named contact flags (bool) / counts between object and robot / fixtures."""


def tilt_deg(quat_wxyz: np.ndarray) -> float:
    """Angle between the object's z axis and the world z axis (degrees)."""
    w, x, y, z = np.asarray(quat_wxyz, np.float64)
    cos = 1.0 - 2.0 * (x * x + y * y)
    return float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))


def _closeness(d: float) -> float:
    """1 at d = 0, 0 beyond 50 cm: a linear ramp (the same pull per centimetre anywhere in the workspace;
    a tanh is flat far away, so PPO got almost no signal from the start pose or when a carried object
    overshot the goal) plus a sharp tanh (precision in the last centimetres)."""
    return float(0.5 * max(0.0, 1.0 - d / 0.5) + 0.5 * (1.0 - np.tanh(20.0 * d)))


@dataclass(frozen=True)
class TaskLogic:
    name: str
    """Task id."""
    obj_body: str
    """Name of the manipulated body."""
    nominal_xy: tuple[float, float]
    """Object spawn centre (m)."""
    rand_xy: float
    """Object spawn half-range in x and y (m)."""
    hand_rand: float = 0.0
    """Initial TCP offset half-range in x, y, z (m)."""

    def goal(self) -> np.ndarray:
        if self.name == "pick_place":
            return np.array([0.5, 0.2, 0.05 + 0.018])
        if self.name == "pick_insert":
            return np.array([mjcf.TOASTER_POS[0], mjcf.TOASTER_POS[1] + mjcf.SLOT_Y[0], mjcf.SLOT_FLOOR + mjcf.TOAST_HALF[2]])
        return None  # dex: goal is relative to the initial can position

    def goal_pos(self, s: SceneState) -> np.ndarray:
        g = self.goal()
        return g if g is not None else s.obj_init + np.array([0.0, 0.0, LIFT_HEIGHT + 0.03])

    def success(self, s: SceneState) -> bool:
        c = s.contacts
        if self.name == "pick_place":
            return bool(c["obj_goal"] and np.linalg.norm(s.obj_vel) < REST_SPEED and s.grip[0] > PLACE_OPEN_WIDTH
                        and not (c["left"] or c["right"]) and not c["obj_table"])
        if self.name == "pick_insert":
            g = self.goal()
            dx, dy = np.abs(s.obj_pos[:2] - g[:2])
            bottom = s.obj_pos[2] - mjcf.TOAST_HALF[2]
            return bool(dx < mjcf.SLOT_HALF[0] and dy < mjcf.SLOT_HALF[1] and bottom < mjcf.TOASTER_HEIGHT - INSERT_DEPTH)
        lifted = s.obj_pos[2] - s.obj_init[2] >= LIFT_HEIGHT
        return bool(lifted and c["hand"] >= 2 and not c["obj_table"])

    def dense_reward(self, s: SceneState, success: bool, steps_left: int = 0) -> float:
        """Staged shaping in [0, 1) per step; on success ``1 + steps_left`` (see :func:`stage`).

        Success terminates the episode, so a terminal bonus smaller than what the policy could keep
        collecting by *not* finishing teaches it to hover one step short of success (the failure of
        the first PPO runs, docs/pretrain.md). Paying the per-step maximum for every remaining step
        makes success an absorbing state worth at least as much as any stage it ends.
        """
        if success:
            return 1.0 + float(max(steps_left, 0))
        k, progress = self.stage(s)
        return float((k + progress) / N_STAGES[self.name])

    def stage(self, s: SceneState) -> tuple[int, float]:
        """(stage index, progress in [0, 1]) of the staged dense reward (PartManip-style).

        pick_place: 0 reach + close when around the object, 1 lift, 2 carry above the plate, 3 lower,
        4 release on the plate. pick_insert: 0 reach/close, 1 lift above the toaster, 2 carry over the
        slot, 3 lower into it. dex_grasp: 0 reach/close the hand, 1 lift. Each stage's progress term is
        bounded by 1 and the next stage starts at ``k + 1``, so advancing always pays more than
        perfecting the current stage.
        """
        if self.name == "pick_place" and s.contacts["obj_goal"] and not s.contacts["obj_table"]:
            released = s.grip[0] / (2 * mjcf.FINGER_MAX)
            return 4, float(0.5 * released + 0.5 * (not (s.contacts["left"] or s.contacts["right"])))
        if self.name == "pick_insert" and self._in_slot(s):
            return 3, self._insert_progress(s)
        if not self.grasped(s):
            return 0, self._reach_progress(s)
        span = LIFT_HEIGHT if self.name == "dex_grasp" else CARRY_Z[self.name] - s.obj_init[2]
        lift = float(np.clip((s.obj_pos[2] - s.obj_init[2]) / span, 0.0, 1.0))
        if self.name == "dex_grasp":
            return 1, lift
        goal = self.goal_pos(s)
        xy = float(np.linalg.norm(s.obj_pos[:2] - goal[:2]))
        # Over the goal the fixture is below the object, so "aligned" implies it was carried there high.
        if xy <= ALIGN_XY[self.name]:
            if self.name == "pick_insert":
                return 3, self._insert_progress(s)
            return 3, _closeness(float(np.linalg.norm(s.obj_pos - goal)))
        if lift < 0.9:
            return 1, lift
        # Carry towards the point above the goal *at carry height*: an xy-only term let the first policies
        # lift to the workspace ceiling (0.5 m) and stall there.
        above = np.array([goal[0], goal[1], CARRY_Z[self.name]])
        return 2, _closeness(float(np.linalg.norm(s.obj_pos - above)))

    def _in_slot(self, s: SceneState) -> bool:
        """Toast centre over the slot (within ALIGN_XY) with its bottom below the toaster top, held or not: a
        released toast falling in is the last step of the task, so it must not fall back to "reach"."""
        g = self.goal()
        xy = float(np.linalg.norm(s.obj_pos[:2] - g[:2]))
        return xy <= ALIGN_XY[self.name] and s.obj_pos[2] - mjcf.TOAST_HALF[2] < mjcf.TOASTER_HEIGHT

    def _insert_progress(self, s: SceneState) -> float:
        """Depth from carry height to the slot floor, xy precision, and a share for opening: success comes after
        the release (a held toast stops above the INSERT_DEPTH line: the fingers sit on the slot walls). The
        explicit xy term matters because a toast off by a few mm rests on the toaster top, where a 3-D distance
        is all height and barely says which way to slide (7.5 mm clearance per side)."""
        g = self.goal()
        depth = float(np.clip((CARRY_Z[self.name] - s.obj_pos[2]) / (CARRY_Z[self.name] - g[2]), 0.0, 1.0))
        xy = float(np.linalg.norm(s.obj_pos[:2] - g[:2]))
        return 0.45 * depth + 0.3 * (1.0 - float(np.tanh(xy / 0.01))) + 0.25 * float(s.grip[0] / (2 * mjcf.FINGER_MAX))

    def grasp_point(self, s: SceneState) -> np.ndarray:
        """Where the reward measures the reach to (pick_insert: the expert's grasp height on the toast)."""
        if self.name == "pick_insert":
            return s.obj_pos + np.array([0, 0, mjcf.TOAST_HALF[2] - 0.022])  # the expert's grasp height
        if self.name == "dex_grasp":
            return s.obj_pos + np.array([0, 0, mjcf.CAN_HALF_HEIGHT + 0.006])  # palm just above the lid
        return s.obj_pos

    def _reach_distance(self, s: SceneState) -> float:
        """TCP → grasp point distance; for upright objects plus how far the TCP is below a funnel over the grasp
        point (height FUNNEL_SLOPE x xy error), so the hand must arrive from above (a sideways approach sweeps
        the toast/can over). A floor, not a moving target: attempts 8-10 measured the distance to a point
        raised with the xy error, which at any height is nearest at xy error = height / 2 — centring over the
        object did not pay, and the policies hovered 9-11 cm above it, offset sideways."""
        pt = self.grasp_point(s)
        d = float(np.linalg.norm(s.tcp - pt))
        if self.name not in UPRIGHT_TASKS:
            return d
        xy = float(np.linalg.norm(s.tcp[:2] - pt[:2]))
        return d + max(0.0, pt[2] + min(FUNNEL_MAX, FUNNEL_SLOPE * xy) - float(s.tcp[2]))

    def _reach_progress(self, s: SceneState) -> float:
        """0.75 for the TCP at the grasp point, +0.25 for closing the gripper/hand once it is there (upright objects:
        +0.125 for keeping it open until then); halved once an upright object has toppled (the task cannot be
        finished from there)."""
        toppled = self.name in UPRIGHT_TASKS and tilt_deg(s.obj_quat) > TOPPLE_TILT_DEG
        d = self._reach_distance(s)
        if self.name == "dex_grasp":
            closed = float(np.mean(np.clip(s.grip[DEX_FLEX] / DEX_FLEX_CLOSED, 0.0, 1.0)))
        else:
            closed = float(1.0 - s.grip[0] / (2 * mjcf.FINGER_MAX))
        if d < CLOSE_RADIUS:
            hand = closed
        else:
            # Upright objects: an open hand on the way in. A closed gripper coming down on the toast (the
            # gripper categorical is still random early on) pushes it over: 10 of 20 noisy expert approaches
            # toppled it with a random gripper, 0-5 with an open one (docs/pretrain.md).
            hand = 0.5 * (1.0 - closed) if self.name in UPRIGHT_TASKS else 0.0
        return (TOPPLED_SCALE if toppled else 1.0) * (0.75 * _closeness(d) + 0.25 * hand)

    def grasped(self, s: SceneState) -> bool:
        """Object held: both pads on it (gripper; for the toast with the fingers apart), or >= 2 hand contacts
        with the MCPs half flexed (LEAP); see GRASP_MIN_WIDTH / GRASP_WIDTH_TASKS / DEX_GRASP_MIN_FLEX."""
        c = s.contacts
        if self.name == "dex_grasp":
            flex = float(np.mean(s.grip[DEX_FLEX] / DEX_FLEX_CLOSED))
            return bool(c["hand"] >= 2 and flex >= DEX_GRASP_MIN_FLEX)
        apart = s.grip[0] > GRASP_MIN_WIDTH if self.name in GRASP_WIDTH_TASKS else True
        return bool(c["left"] and c["right"] and apart)

    def privileged(self, s: SceneState) -> np.ndarray:
        c = s.contacts
        flags = [float(c["left"]), float(c["right"]), float(c["obj_goal"])] if self.name != "dex_grasp" else [
            float(c["hand"]), float(c["obj_table"]), float(s.obj_pos[2] - s.obj_init[2])]
        return np.concatenate([s.tcp, s.tcp_vel, s.grip, s.obj_pos, s.obj_quat, s.obj_vel, self.goal_pos(s),
                               s.obj_pos - s.tcp, flags]).astype(np.float32)

    def privileged_names(self, n_grip: int) -> tuple[str, ...]:
        grip = ("gripper_width",) if n_grip == 1 else tuple(f"leap_joint{i}" for i in range(16))
        flags = ("contact_left", "contact_right", "contact_goal") if self.name != "dex_grasp" else (
            "hand_contacts", "contact_table", "lift_height")
        xyz = lambda p: (f"{p}_x", f"{p}_y", f"{p}_z")  # noqa: E731
        return (xyz("tcp") + xyz("tcp_v") + grip + xyz("obj") + ("obj_qw", "obj_qx", "obj_qy", "obj_qz")
                + xyz("obj_v") + xyz("goal") + xyz("obj_rel") + flags)


TASK_LOGIC = {
    "pick_place": TaskLogic("pick_place", "banana", (0.5, -0.1), 0.10),
    "pick_insert": TaskLogic("pick_insert", "toast", (0.5, -0.12), 0.08),
    "dex_grasp": TaskLogic("dex_grasp", "can", (0.5, 0.0), 0.10, hand_rand=0.04),
}
