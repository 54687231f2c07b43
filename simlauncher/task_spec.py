"""What each task looks like from the outside: cameras, action layout, proprio layout, limits.

Pure data shared by sim_node, the drivers, the actor, the learner and pre-training, so that every
layer agrees on the meaning of each action and proprio dimension. Physics and scene details live in
``sim_node``; method hyper-parameters that the paper sets per task live here too (β0, target subset).
"""
from __future__ import annotations

from dataclasses import dataclass, field

ARM_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
GRIPPER_JOINT = "panda_finger_width"  # total opening of the Franka Hand, metres
GRIPPER_MAX_WIDTH = 0.08
"""Full opening of the Franka Hand (m; Franka's datasheet, = 2 x sim_node.mjcf.FINGER_MAX)."""
GRIPPER_OPEN_FRACTION = 0.95
"""Wider than this fraction of GRIPPER_MAX_WIDTH counts as open (HIL-SERL's grasp-penalty wrapper uses 0.95)."""
LEAP_JOINTS = tuple(f"leap_joint{i}" for i in range(16))
GRIPPER_ACTION = "gripper"
# Discrete gripper action, as HIL-SERL's grasp critic: index -> command value in the action vector.
GRIPPER_CLOSE, GRIPPER_STAY, GRIPPER_OPEN = -1.0, 0.0, 1.0
GRIPPER_VALUES = (GRIPPER_CLOSE, GRIPPER_STAY, GRIPPER_OPEN)


@dataclass(frozen=True)
class TaskSpec:
    """The external contract of one task."""

    name: str
    """Task id used on the command line and in configs."""
    cameras: tuple[str, ...]
    """Camera names, in the order the encoder stacks them."""
    continuous_actions: tuple[str, ...]
    """Names of continuous action dims, each normalised to [-1, 1]."""
    has_gripper: bool
    """True when the last action entry is the discrete gripper command in {-1, 0, +1}."""
    proprio: tuple[str, ...]
    """Names of the proprioceptive vector entries, in order."""
    max_episode_steps: int
    """Time limit in control steps (10 Hz); hitting it is truncation, not termination."""
    beta0: float
    """Initial action-proposal temperature β (SimLauncher appendix: 50; 10 for Dex Grasp)."""
    target_subset: int
    """Critics in the random min-subset for the TD target (RLPD: 2; SimLauncher uses 10 for Dex Grasp)."""
    controlled_hand_joints: tuple[str, ...] = field(default=())
    """LEAP joints driven by the policy (the other 5 are frozen), empty for gripper tasks."""

    @property
    def action_names(self) -> tuple[str, ...]:
        """Names of every entry of the flat action vector (command message layout)."""
        return self.continuous_actions + ((GRIPPER_ACTION,) if self.has_gripper else ())

    @property
    def action_dim(self) -> int:
        return len(self.action_names)

    @property
    def continuous_dim(self) -> int:
        return len(self.continuous_actions)

    @property
    def proprio_dim(self) -> int:
        return len(self.proprio)


TCP_XYZ = ("tcp_dx", "tcp_dy", "tcp_dz")
# The 5 frozen LEAP joints (paper: 11 of 16 controlled). Default: the ring finger (joints 8-11) and the
# index-finger abduction (joint 1); configurable in sim_node's task config.
DEFAULT_FROZEN_LEAP = ("leap_joint1", "leap_joint8", "leap_joint9", "leap_joint10", "leap_joint11")
DEFAULT_CONTROLLED_LEAP = tuple(j for j in LEAP_JOINTS if j not in DEFAULT_FROZEN_LEAP)

TASKS: dict[str, TaskSpec] = {
    # The two Franka-gripper tasks share cameras, action and proprio layout (paper Table: same observation
    # and action); only the scene differs, and that lives in sim_node.
    **{name: TaskSpec(
        name=name,
        cameras=("front", "side"),
        continuous_actions=TCP_XYZ,
        has_gripper=True,
        proprio=("tcp_x", "tcp_y", "tcp_z", GRIPPER_JOINT),
        max_episode_steps=150,
        beta0=50.0,
        target_subset=2,
    ) for name in ("pick_place", "pick_insert")},
    "dex_grasp": TaskSpec(
        name="dex_grasp",
        cameras=("front",),
        continuous_actions=TCP_XYZ + tuple(f"d_{j}" for j in DEFAULT_CONTROLLED_LEAP),
        has_gripper=False,
        proprio=("tcp_x", "tcp_y", "tcp_z") + LEAP_JOINTS,
        max_episode_steps=100,
        beta0=10.0,
        target_subset=10,
        controlled_hand_joints=DEFAULT_CONTROLLED_LEAP,
    ),
}


def get_task(name: str) -> TaskSpec:
    """Look a task up by name; unknown names get an error listing the known ones."""
    try:
        return TASKS[name]
    except KeyError:
        raise ValueError(f"unknown task {name!r}; known tasks: {', '.join(sorted(TASKS))}") from None


def build_proprio(task: TaskSpec, joint_names: list[str] | tuple[str, ...], joint_positions, tcp_xyz) -> "np.ndarray":
    """Assemble the proprio vector of ``task`` from a joint state and the TCP position.

    The one place that maps robot messages to the policy's proprio input: the actor (live topics),
    the bag reader (recorded topics) and the sim env all call it, so train and deploy agree.
    """
    import numpy as np

    lookup = dict(zip(joint_names, np.asarray(joint_positions, dtype=np.float64)))
    out = np.empty(task.proprio_dim, dtype=np.float32)
    for i, name in enumerate(task.proprio):
        if name in ("tcp_x", "tcp_y", "tcp_z"):
            out[i] = float(tcp_xyz["xyz".index(name[-1])])
        elif name in lookup:
            out[i] = lookup[name]
        else:
            raise KeyError(f"task {task.name!r} needs joint {name!r} in the joint state; got {sorted(lookup)}")
    return out
