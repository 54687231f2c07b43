"""``SimLauncherEnv``: the MuJoCo digital twin of the three tasks as a seeded gymnasium env.

One implementation behind two faces: pre-training and in-process RL use this class directly;
``sim_node.node`` wraps it behind the robot interface. Control at 10 Hz: a Δxyz TCP command
(scaled by ``max_step_m``) moves an operational-space controller target (orientation fixed,
pointing down), physics runs ``n_substeps`` of 2 ms, the gripper is {-1 close, 0 stay, +1 open} and
LEAP joints take Δ position targets (scaled by ``max_hand_step_rad``).
"""
from __future__ import annotations

import dataclasses
import os
from collections import deque
from dataclasses import dataclass
from pathlib import Path

# Offscreen rendering on CPU-only machines needs EGL (Mesa); must be set before mujoco is imported.
os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym  # noqa: E402
import mujoco  # noqa: E402
import numpy as np

from simlauncher.task_spec import (ARM_JOINTS, DEFAULT_FROZEN_LEAP, GRIPPER_JOINT, LEAP_JOINTS, TCP_XYZ,
                                   TaskSpec, build_proprio, get_task)
from sim_node import mjcf
from sim_node.controller import OperationalSpaceController, OSCGains
from sim_node.profiles import Profile, load_profile
from sim_node.render import SceneRenderer
from sim_node.tasks import TASK_LOGIC, SceneState, TaskLogic

STATE_VERSION = 1.0
_TASK_CODE = {"pick_place": 1.0, "pick_insert": 2.0, "dex_grasp": 3.0}


@dataclass(frozen=True)
class EnvConfig:
    max_step_m: float = 0.03
    """TCP displacement for action = 1 (m per 0.1 s control step)."""
    max_hand_step_rad: float = 0.2
    """LEAP joint target change for action = 1 (rad per step)."""
    control_dt: float = 0.1
    """Control period (s): 10 Hz as in the paper."""
    physics_dt: float = 0.001
    """Physics substep (s). 1 ms: at 2 ms a banana dropped onto the scale's edge could penetrate it by cm and
    diverge (MuJoCo auto-reset; 3/40 noisy-expert episodes in `real`, up to 1/3 of early RL episodes); 1 ms
    gave 0/40 and 24 vs 16/40 successes for the same noisy expert (docs/sim.md), for ~+3 ms physics per step."""
    torque_every: int = 4
    """Substeps per controller update (4 x 1 ms = 250 Hz torque loop, as at 2 ms physics before): the Python
    OSC update is most of the physics cost (`simlauncher bench sim` physics_only p50: 2.6 ms vs 4.0 ms at 2
    substeps, docs/bench/sim.md); 4 kept 0/40 diverged episodes in scripts/sim_divergence_probe.py (docs/sim.md)."""
    workspace_low: tuple[float, float, float] = (0.28, -0.32, 0.012)
    """Lower corner of the TCP workspace box (m, base frame)."""
    workspace_high: tuple[float, float, float] = (0.75, 0.32, 0.5)
    """Upper corner of the TCP workspace box (m)."""
    max_target_lead_m: float = 0.06
    """The controller target never leads the TCP by more than this (no wind-up against contacts)."""
    settle_s: float = 0.4
    """Physics time run at reset so objects and arm come to rest."""
    menagerie_path: str | None = None
    """A mujoco_menagerie checkout: its Panda (+ LEAP right hand for dex_grasp) replaces the built-in robot."""
    rgb_samples: int | None = None
    """Multisampling of the RGB pass: None = the MJCF's 4 (what pre-training saw); 0 makes RGB ~3x cheaper, aliased."""
    render_masks: bool = True
    """Render the ground-truth masks with the images (False: ``obs["masks"]`` is empty; ~25 % cheaper step)."""
    object_start_scale: float = 1.0
    """Half-width of the object's start square as a multiple of the task's ``rand_xy`` (sim_node.tasks). > 1 draws
    the twin's demo scenes beyond the square the evaluation (and the `real` world) uses, so that square's edges lie
    inside what a BC trained on them has seen (pick_insert's launch BC fails mostly on the edges: docs/results.md,
    "Twenty-first round")."""

    def __post_init__(self) -> None:
        if not (np.isfinite(self.object_start_scale) and self.object_start_scale > 0):
            raise ValueError(f"object_start_scale must be a finite number > 0, got {self.object_start_scale}")


def _object_xy_option(options: dict | None) -> np.ndarray | None:
    """``reset(options=...)``'s object start, checked: two finite numbers, or None when not given."""
    unknown = set(options or {}) - {"object_xy"}
    if unknown:
        raise ValueError(f"reset options {sorted(unknown)} are not known; the only one is 'object_xy': (x, y) in metres")
    if not options or options.get("object_xy") is None:
        return None
    xy = np.asarray(options["object_xy"], dtype=float)
    if xy.shape != (2,) or not np.all(np.isfinite(xy)):
        raise ValueError(f"reset option object_xy must be two finite numbers (x, y) in metres, got {options['object_xy']!r}")
    return xy


def _camera_jitter_rotation(rng, deg: float) -> np.ndarray:
    q = np.empty(4)
    mujoco.mju_euler2Quat(q, np.deg2rad(rng.uniform(-deg, deg, 3)), "xyz")
    return q


class SimLauncherEnv(gym.Env):
    """Gymnasium env of one SimLauncher task in one reality-gap profile."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, task: str, profile: str | Path | Profile = "twin", image_size: int = 128, render: bool = True,
                 camera_jitter: tuple[float, float] | dict | None = None, seed: int | None = None,
                 frozen_joints: tuple[str, ...] | None = None, config: EnvConfig | None = None):
        self.base_spec = get_task(task)
        self.cfg = config or EnvConfig()
        self.profile = profile if isinstance(profile, Profile) else load_profile(profile)
        self.logic: TaskLogic = TASK_LOGIC[task]
        self.dex = task == "dex_grasp"
        self.spec_ = self._make_spec(frozen_joints)
        self.image_size, self.render_enabled = int(image_size), bool(render)
        self.camera_jitter = _parse_jitter(camera_jitter)
        self.model, self.scene = self._build_model(task)
        self.data = mujoco.MjData(self.model)
        self._index_model()
        self._apply_profile()
        self.ctrl = OperationalSpaceController(self.model, "tcp", self.arm_dadr, mjcf.PANDA_HOME,
                                               OSCGains(**dataclasses.asdict(self.profile.controller)), self.arm_qadr)
        self.n_substeps = int(round(self.cfg.control_dt / self.cfg.physics_dt))
        self.renderer = SceneRenderer(self.model, self.scene, self.image_size, self.cfg.rgb_samples) if self.render_enabled else None
        self.render_masks = bool(self.cfg.render_masks)
        """Whether observations carry masks; the node switches it with the segmentation subscribers."""
        self._build_spaces()
        self._rng = np.random.default_rng(seed)
        self._reset_internal(self._rng)

    # --- construction ------------------------------------------------------------------------
    def _build_model(self, task: str):
        if self.cfg.menagerie_path:
            from sim_node.menagerie import build_model
            return build_model(task, self.base_spec.cameras, self.cfg.physics_dt, self.cfg.menagerie_path)
        xml, scene = mjcf.build_task_xml(task, self.base_spec.cameras, self.cfg.physics_dt)
        return mujoco.MjModel.from_xml_string(xml), scene

    def _make_spec(self, frozen) -> TaskSpec:
        if not self.dex or frozen is None:
            return self.base_spec
        unknown = sorted(set(frozen) - set(LEAP_JOINTS))
        if unknown:
            raise ValueError(f"frozen_joints has unknown joint names {unknown}; use names from {LEAP_JOINTS[0]}..{LEAP_JOINTS[-1]}")
        controlled = tuple(j for j in LEAP_JOINTS if j not in frozen)
        return dataclasses.replace(self.base_spec, continuous_actions=TCP_XYZ + tuple(f"d_{j}" for j in controlled),
                                   controlled_hand_joints=controlled)

    @property
    def task_spec(self) -> TaskSpec:
        """The task contract as this env implements it (differs from the default only in frozen joints)."""
        return self.spec_

    def _index_model(self) -> None:
        m = self.model
        self.tcp_site = m.site("tcp").id
        self.obj_body = m.body(self.logic.obj_body).id
        self.obj_qadr = m.jnt_qposadr[m.body_jntadr[self.obj_body]]
        self.obj_dadr = m.jnt_dofadr[m.body_jntadr[self.obj_body]]
        self.arm_qadr = np.array([m.jnt_qposadr[m.joint(j).id] for j in ARM_JOINTS])
        self.arm_dadr = np.array([m.jnt_dofadr[m.joint(j).id] for j in ARM_JOINTS])
        self.arm_act = np.array([m.actuator(f"tau{i + 1}").id for i in range(len(ARM_JOINTS))])
        if self.dex:
            self.hand_qadr = np.array([m.jnt_qposadr[m.joint(j).id] for j in LEAP_JOINTS])
            self.hand_act = np.array([m.actuator(f"leap_act{k}").id for k in range(16)])
            self.hand_lo, self.hand_hi = np.array(mjcf.LEAP_LIMITS).T
            self.ctl_idx = np.array([LEAP_JOINTS.index(j) for j in self.spec_.controlled_hand_joints], dtype=int)
        else:
            self.finger_qadr = np.array([m.jnt_qposadr[m.joint(f"panda_finger_joint{k}").id] for k in (1, 2)])
            self.finger_act = m.actuator("finger").id
        self._geom_sets()
        self.cam_ids = [m.camera(c).id for c in self.base_spec.cameras]
        self.cam_pos0 = m.cam_pos[self.cam_ids].copy()
        self.cam_quat0 = m.cam_quat[self.cam_ids].copy()

    def _geom_sets(self) -> None:
        m = self.model
        body_of = m.geom_bodyid
        self.obj_geoms = np.flatnonzero(body_of == self.obj_body)
        names = [m.body(b).name for b in range(m.nbody)]
        robot_bodies = [b for b, n in enumerate(names) if n.startswith(("panda_", "leap_"))]
        self.robot_geoms = np.flatnonzero(np.isin(body_of, robot_bodies))
        gid = lambda n: m.geom(n).id  # noqa: E731
        self.table_geom = gid("table")
        self.left_pad = gid("left_pad") if not self.dex else -1
        self.right_pad = gid("right_pad") if not self.dex else -1
        goal = {"pick_place": ["scale_plate"], "pick_insert": [], "dex_grasp": []}[self.logic.name]
        self.goal_geoms = np.array([gid(n) for n in goal], dtype=int)
        leap_bodies = [b for b, n in enumerate(names) if n.startswith("leap_")]
        self.hand_geoms = np.flatnonzero(np.isin(body_of, leap_bodies))

    def _apply_profile(self) -> None:
        m, p = self.model, self.profile
        m.geom_friction[self.obj_geoms, 0] *= p.physics.friction_scale
        m.body_mass[self.obj_body] *= p.physics.object_mass_scale
        m.body_inertia[self.obj_body] *= p.physics.object_mass_scale
        m.dof_damping[self.arm_dadr] = p.physics.arm_damping
        if not self.dex:
            m.actuator_gainprm[self.finger_act, 0] = p.physics.finger_kp
            m.actuator_biasprm[self.finger_act, 1] = -p.physics.finger_kp
        self._apply_visual(p.visual)

    def _apply_visual(self, v) -> None:
        m = self.model
        m.light_diffuse[0] = v.light_diffuse
        m.vis.headlight.diffuse[:] = v.headlight
        t = self.table_geom
        m.geom_rgba[t] = v.table_rgba
        if not v.table_texture:
            m.geom_matid[t] = -1
        link_rgba = np.array([0.92, 0.92, 0.95, 1.0])
        for g in self.robot_geoms:
            if np.allclose(m.geom_rgba[g], link_rgba):
                m.geom_rgba[g] = v.robot_rgba
        for body, rgba in v.object_rgba.items():
            try:
                b = m.body(body).id
            except KeyError:
                continue  # colours of other tasks' objects
            m.geom_rgba[m.geom_bodyid == b] = rgba

    def _build_spaces(self) -> None:
        s = self.spec_
        low = np.full(s.action_dim, -1.0, np.float32)
        self.action_space = gym.spaces.Box(low, -low, dtype=np.float32)
        spaces = {"proprio": gym.spaces.Box(-np.inf, np.inf, (s.proprio_dim,), np.float32),
                  "privileged": gym.spaces.Box(-np.inf, np.inf, (len(self.privileged_names()),), np.float32)}
        if self.render_enabled:
            hw = (self.image_size, self.image_size)
            spaces["images"] = gym.spaces.Dict({c: gym.spaces.Box(0, 255, hw + (3,), np.uint8) for c in s.cameras})
            if self.cfg.render_masks:
                spaces["masks"] = gym.spaces.Dict({c: gym.spaces.Box(0, 255, hw, np.uint8) for c in s.cameras})
        self.observation_space = gym.spaces.Dict(spaces)

    def privileged_names(self) -> tuple[str, ...]:
        return self.logic.privileged_names(16 if self.dex else 1)

    # --- reset -------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Gymnasium reset. ``options={"object_xy": (x, y)}`` places the object there (metres, world frame)
        instead of drawing it from the start square; the rest of the scene is the seed's as without it (the
        draw is still made), so a probe can sweep the object over a grid with everything else fixed."""
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self._reset_internal(self._rng, _object_xy_option(options))
        return self._observation(), self._info(False)

    def _reset_internal(self, rng: np.random.Generator, object_xy: np.ndarray | None = None) -> None:
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        d.qpos[self.arm_qadr] = mjcf.PANDA_HOME
        r = self.logic.rand_xy * self.cfg.object_start_scale
        xy = np.asarray(self.logic.nominal_xy) + rng.uniform(-r, r, 2)
        xy = xy if object_xy is None else object_xy
        q = self.obj_qadr
        z0 = m.body_pos[self.obj_body][2]
        d.qpos[q:q + 3] = (xy[0], xy[1], z0)
        d.qpos[q + 3:q + 7] = (1, 0, 0, 0)
        self._randomise_cameras(rng)
        mujoco.mj_forward(m, d)
        self.quat_des = np.empty(4)
        mujoco.mju_mat2Quat(self.quat_des, d.site_xmat[self.tcp_site])
        hand_off = rng.uniform(-1, 1, 3) * self.logic.hand_rand
        self.tcp_target = d.site_xpos[self.tcp_site].copy() + hand_off
        self.grip_target = mjcf.FINGER_MAX
        if self.dex:
            self.hand_target = np.zeros(16)
        else:
            d.qpos[self.finger_qadr] = mjcf.FINGER_MAX
        self._pending = deque(np.zeros(self.spec_.action_dim) for _ in range(self.profile.latency_steps))
        self._simulate(int(round(self.cfg.settle_s / self.cfg.physics_dt)))
        self.obj_init = d.xpos[self.obj_body].copy()
        self.steps = 0
        self._last_action = np.zeros(self.spec_.action_dim)

    def _randomise_cameras(self, rng) -> None:
        m = self.model
        pos_j, deg_j = self.camera_jitter
        for k, (cid, cam) in enumerate(zip(self.cam_ids, self.base_spec.cameras)):
            off = self.profile.camera_offsets.get(cam)
            pos = self.cam_pos0[k] + (np.asarray(off.pos) if off else 0.0) + rng.uniform(-pos_j, pos_j, 3)
            q = self.cam_quat0[k].copy()
            if off:
                qo = np.empty(4)
                mujoco.mju_euler2Quat(qo, np.deg2rad(off.euler_deg), "xyz")
                mujoco.mju_mulQuat(q, q.copy(), qo)
            if deg_j > 0:
                mujoco.mju_mulQuat(q, q.copy(), _camera_jitter_rotation(rng, deg_j))
            m.cam_pos[cid], m.cam_quat[cid] = pos, q

    # --- step --------------------------------------------------------------------------------
    def step(self, action):
        return self._control_period(self._validate_action(action), count=True)

    def hold(self):
        """One control period with a zero command (watchdog / no command yet): the robot holds its pose.

        Not an episode step: ``steps`` (``episode_step``, the time limit) counts executed commands, as the
        Franka driver counts accepted commands (franka_driver/core.py); physics still runs for the period."""
        return self._control_period(np.zeros(self.spec_.action_dim), count=False)

    def _control_period(self, a: np.ndarray, count: bool):
        if self.profile.latency_steps:
            self._pending.append(a)
            a = self._pending.popleft()
        self._apply_action(a)
        unstable = self._simulate(self.n_substeps)
        self.steps += int(count)
        self._last_action = a
        s = self.scene_state()
        success = self.logic.success(s) and not unstable
        info = self._info(success, s)
        info["sim_unstable"] = unstable
        # MuJoCo resets the state itself after a diverged step; the episode cannot go on from there, and
        # the divergence is the simulator's fault, not a terminal state: truncate it.
        truncated = (self.steps >= self.spec_.max_episode_steps and not success) or unstable
        return self._observation(), float(success), success, truncated, info

    def _validate_action(self, action) -> np.ndarray:
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape[0] != self.spec_.action_dim:
            raise ValueError(f"action has {a.shape[0]} entries; task {self.spec_.name!r} expects {self.spec_.action_dim}: {self.spec_.action_names}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action contains NaN/inf: {a.tolist()}")
        return np.clip(a, -1.0, 1.0)

    def _apply_action(self, a: np.ndarray) -> None:
        n = self.spec_.continuous_dim
        cont = a[:n].copy()
        std = self.profile.noise.action_std
        if std > 0:
            cont = np.clip(cont + self._rng.normal(0, std, n), -1, 1)
        tcp = self.data.site_xpos[self.tcp_site]
        tgt = self.tcp_target + cont[:3] * self.cfg.max_step_m
        lead = self.cfg.max_target_lead_m
        tgt = np.clip(tgt, tcp - lead, tcp + lead)
        self.tcp_target = np.clip(tgt, self.cfg.workspace_low, self.cfg.workspace_high)
        if self.dex:
            i = self.ctl_idx
            self.hand_target[i] = np.clip(self.hand_target[i] + cont[3:] * self.cfg.max_hand_step_rad, self.hand_lo[i], self.hand_hi[i])
        else:
            g = a[-1]
            if g < -0.5:
                self.grip_target = 0.0
            elif g > 0.5:
                self.grip_target = mjcf.FINGER_MAX

    def _simulate(self, n: int) -> bool:
        """Run n physics substeps; True when MuJoCo flagged a divergence (and reset the state) meanwhile."""
        m, d = self.model, self.data
        if self.dex:
            d.ctrl[self.hand_act] = self.hand_target
        else:
            d.ctrl[self.finger_act] = self.grip_target
        every = max(1, self.cfg.torque_every)
        diverged_before = self._divergence_count()
        for k in range(n):
            if k % every == 0:
                d.ctrl[self.arm_act] = self.ctrl.torques(d, self.tcp_target, self.quat_des)
            mujoco.mj_step(m, d)
        # mj_step leaves kinematics/contacts at the start of the last substep; recompute them for qpos
        # so observations, success and a later set_state()+render agree exactly.
        mujoco.mj_forward(m, d)
        return self._divergence_count() > diverged_before

    def _divergence_count(self) -> int:
        """MuJoCo's counters of NaN/huge qpos/qvel/qacc (each one triggered an automatic state reset)."""
        w = self.data.warning
        return int(sum(w[i].number for i in (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
                                             mujoco.mjtWarning.mjWARN_BADQACC)))

    # --- observation -------------------------------------------------------------------------
    def scene_state(self) -> SceneState:
        d = self.data
        vel = np.empty(6)
        mujoco.mj_objectVelocity(self.model, d, mujoco.mjtObj.mjOBJ_SITE, self.tcp_site, vel, 0)
        q, v = self.obj_qadr, self.obj_dadr
        return SceneState(tcp=d.site_xpos[self.tcp_site].copy(), tcp_vel=vel[3:].copy(), grip=self._grip_reading(),
                          obj_pos=d.qpos[q:q + 3].copy(), obj_quat=d.qpos[q + 3:q + 7].copy(), obj_vel=d.qvel[v:v + 3].copy(),
                          obj_init=getattr(self, "obj_init", d.qpos[q:q + 3].copy()), contacts=self._contacts())

    def _grip_reading(self) -> np.ndarray:
        if self.dex:
            return self.data.qpos[self.hand_qadr].copy()
        return np.array([self.data.qpos[self.finger_qadr].sum()])

    def _contacts(self) -> dict:
        d = self.data
        g = d.contact.geom[: d.ncon] if d.ncon else np.zeros((0, 2), int)
        obj = np.isin(g, self.obj_geoms)
        other = np.where(obj[:, 0], g[:, 1], g[:, 0])[obj.any(axis=1)]
        return {"left": bool(np.any(other == self.left_pad)), "right": bool(np.any(other == self.right_pad)),
                "obj_goal": bool(np.isin(other, self.goal_geoms).any()), "obj_table": bool(np.any(other == self.table_geom)),
                "hand": int(np.isin(other, self.hand_geoms).sum())}

    def _observation(self) -> dict:
        obs = {"proprio": self.proprio(), "privileged": self.logic.privileged(self.scene_state())}
        if self.render_enabled:
            obs.update(self.render_observation())
        return obs

    def proprio(self) -> np.ndarray:
        xyz, _ = self.tcp_pose()
        return build_proprio(self.spec_, self.joint_names(), self.joint_positions(), xyz)

    def render_observation(self) -> dict:
        """Render images and ground-truth masks for the current (possibly restored) state."""
        if self.renderer is None:
            self.renderer = SceneRenderer(self.model, self.scene, self.image_size, self.cfg.rgb_samples)
        images, masks = self.renderer.render(self.data, self.base_spec.cameras, masks=self.render_masks)
        std = self.profile.noise.image_std
        if std > 0:
            for c in images:
                noisy = images[c].astype(np.float32) + self._rng.normal(0, std, images[c].shape)
                images[c] = np.clip(noisy, 0, 255).astype(np.uint8)
        return {"images": images, "masks": masks}

    def render_masks_now(self) -> dict:
        """Ground-truth masks of the current state alone (no RGB, no image noise drawn)."""
        if self.renderer is None:
            self.renderer = SceneRenderer(self.model, self.scene, self.image_size, self.cfg.rgb_samples)
        return self.renderer.render_masks(self.data, self.base_spec.cameras)

    def _info(self, success: bool, s: SceneState | None = None) -> dict:
        s = s or self.scene_state()
        steps_left = self.spec_.max_episode_steps - self.steps
        return {"success": bool(success), "dense_reward": self.logic.dense_reward(s, success, steps_left),
                "grasped": self.logic.grasped(s), "stage": self.logic.stage(s)[0], "episode_step": self.steps}

    # --- robot interface helpers (node) ------------------------------------------------------
    def joint_names(self) -> tuple[str, ...]:
        return ARM_JOINTS + (LEAP_JOINTS if self.dex else (GRIPPER_JOINT,))

    def joint_positions(self) -> np.ndarray:
        q = np.concatenate([self.data.qpos[self.arm_qadr], self._grip_reading()])
        std = self.profile.noise.proprio_std
        return q + (self._rng.normal(0, std, q.shape) if std > 0 else 0.0)

    def tcp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """TCP position (with sensor noise) and orientation (wxyz) in the base frame."""
        d = self.data
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, d.site_xmat[self.tcp_site])
        std = self.profile.noise.proprio_std
        xyz = d.site_xpos[self.tcp_site] + (self._rng.normal(0, std, 3) if std > 0 else 0.0)
        return xyz.copy(), quat

    def success(self) -> bool:
        return self.logic.success(self.scene_state())

    # --- state save / restore ----------------------------------------------------------------
    _SPEC = mujoco.mjtState.mjSTATE_INTEGRATION

    def get_state(self) -> np.ndarray:
        """Full MuJoCo integration state + scene randomisation + controller targets, as float64."""
        m, d = self.model, self.data
        phys = np.empty(mujoco.mj_stateSize(m, self._SPEC))
        mujoco.mj_getState(m, d, phys, self._SPEC)
        hand = self.hand_target if self.dex else np.zeros(0)
        pend = np.concatenate(list(self._pending)) if self._pending else np.zeros(0)
        return np.concatenate([[STATE_VERSION, self.steps, phys.size, _TASK_CODE[self.spec_.name]], phys, m.cam_pos[self.cam_ids].ravel(),
                               m.cam_quat[self.cam_ids].ravel(), self.tcp_target, self.quat_des, [self.grip_target],
                               hand, self.obj_init, pend])

    def set_state(self, state: np.ndarray) -> None:
        st = np.asarray(state, dtype=np.float64)
        if st.ndim != 1 or st.size < 4 or st[0] != STATE_VERSION:
            raise ValueError("state is not a SimLauncherEnv.get_state() vector of this version")
        if st[3] != _TASK_CODE[self.spec_.name]:
            raise ValueError(f"state was saved from another task; this env ({self.spec_.name}) expects its own states")
        n = int(st[2])
        expect = 4 + n + 7 * len(self.cam_ids) + 8 + (16 if self.dex else 0) + 3 + self.profile.latency_steps * self.spec_.action_dim
        if n != mujoco.mj_stateSize(self.model, self._SPEC) or st.size != expect:
            raise ValueError(f"state has {st.size} values, this env ({self.spec_.name}, {self.profile.name}) expects {expect}")
        self._unpack_state(st, n)

    def _unpack_state(self, st: np.ndarray, n: int) -> None:
        m, d, k = self.model, self.data, len(self.cam_ids)
        self.steps = int(st[1])
        i = 4
        mujoco.mj_setState(m, d, st[i:i + n], self._SPEC)
        i += n
        m.cam_pos[self.cam_ids] = st[i:i + 3 * k].reshape(k, 3)
        i += 3 * k
        m.cam_quat[self.cam_ids] = st[i:i + 4 * k].reshape(k, 4)
        i += 4 * k
        self.tcp_target, self.quat_des = st[i:i + 3].copy(), st[i + 3:i + 7].copy()
        self.grip_target = float(st[i + 7])
        i += 8
        if self.dex:
            self.hand_target = st[i:i + 16].copy()
            i += 16
        self.obj_init = st[i:i + 3].copy()
        i += 3
        a = self.spec_.action_dim
        self._pending = deque(st[i + j * a:i + (j + 1) * a].copy() for j in range(self.profile.latency_steps))
        mujoco.mj_forward(m, d)

    def close(self) -> None:
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None


def _parse_jitter(j) -> tuple[float, float]:
    """``camera_jitter``: None, (pos_m, angle_deg) or {"pos_m": .., "angle_deg": ..}."""
    if j is None:
        return 0.0, 0.0
    if isinstance(j, dict):
        unknown = set(j) - {"pos_m", "angle_deg"}
        if unknown:
            raise ValueError(f"camera_jitter has unknown keys {sorted(unknown)}; use pos_m and angle_deg")
        j = (j.get("pos_m", 0.0), j.get("angle_deg", 0.0))
    pos, deg = (float(x) for x in j)
    if pos < 0 or deg < 0 or not np.isfinite(pos + deg):
        raise ValueError(f"camera_jitter ranges must be finite and >= 0, got pos_m={pos}, angle_deg={deg}")
    return pos, deg


class VectorSimEnv:
    """``n`` state-only envs stepped together with auto-reset (for privileged-state RL)."""

    def __init__(self, task: str, n: int, profile="twin", seed: int = 0):
        self.envs = [SimLauncherEnv(task, profile, render=False, seed=seed + i) for i in range(n)]
        self.num_envs = n
        self.action_dim = self.envs[0].task_spec.action_dim
        self.state_dim = len(self.envs[0].privileged_names())

    def reset(self) -> np.ndarray:
        return np.stack([e.reset()[0]["privileged"] for e in self.envs])

    def step(self, actions: np.ndarray):
        """Returns (privileged obs, sparse reward, terminated, truncated, info) with arrays in ``info``
        (``dense_reward``, ``success``, ``final_obs``: the last obs of episodes that just ended)."""
        obs, rew, dense, term, trunc, final = [], [], [], [], [], []
        for env, a in zip(self.envs, np.asarray(actions)):
            o, r, te, tr, info = env.step(a)
            final.append(o["privileged"])
            if te or tr:
                o, _ = env.reset()
            obs.append(o["privileged"])
            rew.append(r)
            dense.append(info["dense_reward"])
            term.append(te)
            trunc.append(tr)
        info = {"dense_reward": np.array(dense, np.float32), "success": np.array(term), "final_obs": np.stack(final)}
        return np.stack(obs), np.array(rew, np.float32), np.array(term), np.array(trunc), info


def make_vector_env(task: str, n: int, profile="twin", seed: int = 0) -> VectorSimEnv:
    return VectorSimEnv(task, n, profile, seed)

