"""Scripted privileged experts: phase machines on simulator state (object poses, contacts).

``human_like=True`` is a labelled *stand-in teleoperator*: slower, noisy, with occasional pauses,
so baselines that need "20 human demos" have demos with human-like imperfection.
"""
from __future__ import annotations

import numpy as np

from sim_node import mjcf
from simlauncher.task_spec import GRIPPER_CLOSE, GRIPPER_OPEN, GRIPPER_STAY

# Dex grasp closing posture (rad) per LEAP joint: MCP/PIP/DIP flexion of index, middle, thumb.
DEX_CLOSED = np.zeros(16)
DEX_CLOSED[[0, 4, 8]] = 1.75
DEX_CLOSED[[2, 6, 10]] = 0.5
DEX_CLOSED[[3, 7, 11]] = 0.3
DEX_CLOSED[[13, 14, 15]] = (1.75, 0.5, 0.3)


FUNNEL_SLOPE = 2.0
"""Height above the grasp point per metre of xy error in the 'funnel' approach (2: a 45°-ish cone, steep
enough that the open fingers clear the toast's 2.2 cm top while still 1 cm off)."""
FUNNEL_CLOSE_M = 0.006
"""'funnel' / 'funnel_slot': close once the TCP is this close to the grasp point (3-D distance). The expert gets
there with its own controller; a DAgger labeller may widen it (``close_radius_m``) to where a student's close
already grasps."""
SLOT_FUNNEL_SLOPE = 3.0
"""'funnel_slot': height above the insertion point per metre of xy error between where the held toast would
enter and the slot (the toast's bottom reaches the slot mouth 4.2 cm above the insertion point). Chosen on
30 scenes outside the evaluation set (seeds 90000+k): slopes 2 / 3 / 5 insert 30 / 29 / 25 of 30 in `real`
(73 / 81 / 110 steps on average; docs/results/probes/insert_slot/slope_sweep.py; 3 and 5: 30 of 30 in `twin`).
A steeper cone turns the `real` arm's ~1 cm xy oscillation (command latency) into height swings, and it never
settles within the release tolerance."""
SLOT_CLEAR_Z_M = 0.21
"""'funnel_slot': below this TCP height (toast bottom < 2 cm above the toaster's top) a held toast that is
not yet over the slot (xy error > SLOT_OVER_M) is only raised: a sideways carry would hit the toaster."""
SLOT_RELEASE_XY_M = 0.008
"""'funnel_slot': release only this close in xy (inside the slot its walls hold the toast within 1 cm; the
`real` arm's xy oscillates by ~1 cm with the command latency)."""
SLOT_RELEASE_ABOVE_M = 0.005
"""'funnel_slot': release once the TCP is less than this above the insertion height (and within
SLOT_RELEASE_XY_M in xy)."""
SLOT_OVER_M = 0.02
"""'funnel_slot': xy error under which the toast counts as over the slot (the funnel then governs the height)."""
APPROACHES = ("phased", "funnel", "funnel_slot")
"""How the gripper tasks' expert reaches the grasp point (and, 'funnel_slot', the goal). 'phased': hover 10 cm
above, then descend (two phases switched by tolerances and timeouts). 'funnel': one Markov rule, the target
height above the grasp point grows with the xy error (see ``ScriptedExpert._funnel``), so the command is a
function of the observable state alone — what a BC policy, which cannot see the expert's phase, can imitate.
'funnel_slot': 'funnel', and the lift / carry / lower phases after the grasp replaced by the same kind of rule
over the goal (``ScriptedExpert._slot_funnel``): the sixth round's BC lowered the toast while still 1.2 cm
off, because the phased expert lowers on a tolerance-or-timeout switch it cannot see."""
RELABEL_TASKS = {"pick_insert": ("funnel_slot",)}
"""What ``ScriptedExpert.label`` can relabel: the task's approaches that give one command per observable state in
every phase ('funnel' still lifts and carries on timeouts; 'funnel_slot''s carry rule is pick_insert's)."""


def check_relabel(task: str, approach: str) -> None:
    """Raise ``ValueError`` unless ``ScriptedExpert.label`` can relabel ``task`` with ``approach``."""
    if approach not in RELABEL_TASKS.get(task, ()):
        raise ValueError(f"the scripted expert relabels {RELABEL_TASKS} (task: approaches Markov in every phase), "
                         f"not {task!r} with approach {approach!r}")


class ScriptedExpert:
    """Call ``act(env)`` once per step after ``env.reset()``; ``reset()`` between episodes."""

    def __init__(self, task: str, human_like: bool = False, rng: np.random.Generator | None = None,
                 approach: str = "phased", close_radius_m: float = FUNNEL_CLOSE_M):
        if task not in ("pick_place", "pick_insert", "dex_grasp"):
            raise ValueError(f"no scripted expert for task {task!r}")
        if approach not in APPROACHES:
            raise ValueError(f"approach must be one of {APPROACHES}, got {approach!r}")
        self.task, self.human_like, self.approach = task, human_like, approach
        self.close_radius_m = close_radius_m
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.reset()

    def reset(self) -> None:
        self.phase, self.count, self.pause = 0, 0, 0
        self.offset = np.zeros(3)

    def label(self, env) -> np.ndarray:
        """The expert's command at a state someone else drove the robot into (DAgger relabelling).

        ``act`` advances its phase on its own commands; under another driver the phase is first re-read from
        the scene: an object held (``logic.grasped``) before the expert closed, or still held after its release,
        means carry; an object no longer held while carrying (dropped, or the close missed) means approach
        again, gripper open. Only an approach that is Markov in every phase relabels (``RELABEL_TASKS``)."""
        check_relabel(self.task, self.approach)
        held = env.logic.grasped(env.scene_state())
        if held and (self.phase < 2 or self.phase >= 7):  # closed before the expert would, or never let go
            self.phase, self.count = 3, 0
        elif not held and (3 <= self.phase <= 5 or (self.phase == 2 and self.count >= 4)):
            self.phase, self.count = 0, 0  # where ``act`` would start carrying, but nothing is held
        return self.act(env)

    # --- helpers -----------------------------------------------------------------------------
    def _move(self, env, target, gain=0.6) -> np.ndarray:
        # Proportional gain < 1: stays stable with one step of command latency (the ``real`` profile).
        speed = 0.85 if self.human_like else 1.0
        d = (np.asarray(target) - env.data.site_xpos[env.tcp_site]) / env.cfg.max_step_m
        return np.clip(gain * d, -speed, speed)

    def _near(self, env, target, tol=0.006) -> bool:
        return bool(np.linalg.norm(np.asarray(target) - env.data.site_xpos[env.tcp_site]) < tol)

    def _next(self) -> None:
        self.phase += 1
        self.count = 0

    def act(self, env) -> np.ndarray:
        if self.human_like and self.pause > 0:
            self.pause -= 1
            return np.zeros(env.task_spec.action_dim)
        a = {"pick_place": self._pick_place, "pick_insert": self._pick_insert, "dex_grasp": self._dex}[self.task](env)
        self.count += 1
        if self.human_like:
            n = env.task_spec.continuous_dim
            a[:3] = np.clip(a[:3] + self.rng.normal(0, 0.12, 3), -1, 1)
            if self.rng.random() < 0.05:
                self.pause = int(self.rng.integers(1, 4))
            del n
        return a.astype(np.float32)

    # --- gripper tasks -----------------------------------------------------------------------
    def _gripper_action(self, move, grip) -> np.ndarray:
        return np.concatenate([move, [grip]])

    def _pick_place(self, env) -> np.ndarray:
        s = env.scene_state()
        goal = env.logic.goal()
        return self._pick_and(env, s, s.obj_pos + np.array([0, 0, 0.0]), goal + np.array([0, 0, 0.06]), lift_z=0.16,
                              release_z_slack=0.0)

    def _pick_insert(self, env) -> np.ndarray:
        s = env.scene_state()
        grasp = s.obj_pos + np.array([0, 0, mjcf.TOAST_HALF[2] - 0.022])
        goal = env.logic.goal()
        above = np.array([goal[0], goal[1], mjcf.TOASTER_HEIGHT + 0.016 + 0.01])
        return self._pick_and(env, s, grasp, above, lift_z=0.25, release_z_slack=0.0)

    def _pick_and(self, env, s, grasp, place, lift_z, release_z_slack) -> np.ndarray:
        tcp = env.data.site_xpos[env.tcp_site]
        if self.phase <= 1 and self.approach in ("funnel", "funnel_slot"):
            return self._funnel(env, tcp, grasp)
        if 3 <= self.phase <= 5 and self.approach == "funnel_slot":
            return self._slot_funnel(env, s, tcp, place, lift_z)
        p = self.phase
        if p == 0:  # above the object, gripper open
            t = grasp + np.array([0, 0, 0.1])
            if self._near(env, t, 0.01) or self.count > 40:
                self._next()
            return self._gripper_action(self._move(env, t), GRIPPER_OPEN)
        if p == 1:  # descend to the grasp point
            if self._near(env, grasp, 0.005) or self.count > 25:
                self._next()
            return self._gripper_action(self._move(env, grasp), GRIPPER_OPEN)
        if p == 2:  # close and wait for the fingers to settle
            if self.count >= 4:
                self.offset = s.obj_pos - tcp  # object position relative to the TCP once held
                self._next()
            return self._gripper_action(np.zeros(3), GRIPPER_CLOSE)
        if p == 3:  # lift
            t = np.array([tcp[0], tcp[1], lift_z])
            if tcp[2] > lift_z - 0.02 or self.count > 20:
                self._next()
            return self._gripper_action(self._move(env, t), GRIPPER_STAY)
        obj_rel = s.obj_pos - tcp
        above = np.array([place[0] - obj_rel[0], place[1] - obj_rel[1], lift_z])
        if p == 4:  # carry above the goal, correcting for where the object sits in the hand
            if self._near(env, above, 0.006) or (self.count > 30 and self._near(env, above, 0.012)):
                self._next()
            return self._gripper_action(self._move(env, above), GRIPPER_STAY)
        down = np.array([above[0], above[1], place[2]])
        if p == 5:  # lower onto / into the goal
            if self._near(env, down, 0.005) or self.count > 30:
                self._next()
            return self._gripper_action(self._move(env, down, gain=0.4), GRIPPER_STAY)
        if p == 6:  # release
            if self.count >= 3:
                self._next()
            return self._gripper_action(np.zeros(3), GRIPPER_OPEN)
        return self._gripper_action(self._move(env, np.array([tcp[0], tcp[1], place[2] + 0.08])), GRIPPER_OPEN)

    def _funnel(self, env, tcp, grasp) -> np.ndarray:
        """Markov approach ('funnel'): aim at FUNNEL_SLOPE × (xy error) above the grasp point, capped at 10 cm,
        gripper open; within ``close_radius_m`` (6 mm) of the grasp point go to the closing phase. Far away it
        rises to 10 cm, and it descends as it centres, never below the cone — no hidden phase, no timeout."""
        err_xy = float(np.linalg.norm(grasp[:2] - tcp[:2]))
        if self._near(env, grasp, self.close_radius_m):
            self.phase, self.count = 2, 0
            return self._gripper_action(np.zeros(3), GRIPPER_CLOSE)
        target = grasp + np.array([0.0, 0.0, min(0.1, FUNNEL_SLOPE * err_xy)])
        return self._gripper_action(self._move(env, target), GRIPPER_OPEN)

    def _slot_funnel(self, env, s, tcp, place, lift_z) -> np.ndarray:
        """Markov carry-and-lower ('funnel_slot'), the held toast's counterpart of ``_funnel``: aim the TCP where
        the toast sits over the goal (corrected for where it is held), at SLOT_FUNNEL_SLOPE × (xy error) above
        the insertion height, capped at ``lift_z``; below SLOT_CLEAR_Z_M and not yet over the goal, rise
        only. Less than SLOT_RELEASE_ABOVE_M above the insertion height and within SLOT_RELEASE_XY_M in xy, go to
        the release phase. No phase or timeout switches the descent, so the same image never carries both "hold
        up here" and "go down"."""
        obj_rel = s.obj_pos - tcp
        over = np.array([place[0] - obj_rel[0], place[1] - obj_rel[1]])
        err_xy = float(np.linalg.norm(over - tcp[:2]))
        down = np.array([over[0], over[1], place[2]])
        if tcp[2] - down[2] < SLOT_RELEASE_ABOVE_M and err_xy < SLOT_RELEASE_XY_M:
            self.phase, self.count = 6, 0
            return self._gripper_action(np.zeros(3), GRIPPER_OPEN)
        if err_xy > SLOT_OVER_M and tcp[2] < SLOT_CLEAR_Z_M:
            target = np.array([tcp[0], tcp[1], lift_z])
        else:
            target = np.array([over[0], over[1], min(lift_z, place[2] + SLOT_FUNNEL_SLOPE * err_xy)])
        return self._gripper_action(self._move(env, target), GRIPPER_STAY)

    # --- dex grasp ---------------------------------------------------------------------------
    def _hand_delta(self, env, target) -> np.ndarray:
        idx = env.ctl_idx
        return np.clip((target[idx] - env.hand_target[idx]) / env.cfg.max_hand_step_rad, -1, 1)

    def _dex(self, env) -> np.ndarray:
        s = env.scene_state()
        top = s.obj_pos + np.array([0, 0, mjcf.CAN_HALF_HEIGHT + 0.006])
        open_ = np.zeros(16)
        p = self.phase
        if p == 0:
            t = top + np.array([0, 0, 0.08])
            if self._near(env, t, 0.01) or self.count > 40:
                self._next()
            return np.concatenate([self._move(env, t), self._hand_delta(env, open_)])
        if p == 1:
            if self._near(env, top, 0.005) or self.count > 25:
                self._next()
            return np.concatenate([self._move(env, top), self._hand_delta(env, open_)])
        if p == 2:
            # Action noise (real profile) keeps the targets from landing exactly on the posture.
            done = np.allclose(env.hand_target[env.ctl_idx], DEX_CLOSED[env.ctl_idx], atol=0.08)
            if (done and self.count > 12) or self.count > 25:
                self.offset = top.copy()  # lift straight up from where the grasp closed
                self._next()
            return np.concatenate([self._move(env, top), self._hand_delta(env, DEX_CLOSED)])
        t = np.array([self.offset[0], self.offset[1], s.obj_init[2] + mjcf.CAN_HALF_HEIGHT + 0.15])
        return np.concatenate([self._move(env, t), self._hand_delta(env, DEX_CLOSED)])


def expert_action(env, expert: ScriptedExpert | None = None) -> np.ndarray:
    """One expert action for ``env`` (keeps a per-env expert attached when none is given)."""
    if expert is None:
        expert = getattr(env, "_default_expert", None)
        if expert is None or env.steps == 0:
            expert = ScriptedExpert(env.task_spec.name)
            env._default_expert = expert
    return expert.act(env)


def run_episode(env, expert: ScriptedExpert, seed: int | None = None) -> tuple[bool, int]:
    """Roll out ``expert`` for one episode; returns (success, steps)."""
    env.reset(seed=seed)
    expert.reset()
    for t in range(env.task_spec.max_episode_steps):
        _, _, term, trunc, info = env.step(expert.act(env))
        if term or trunc:
            return bool(info["success"]), t + 1
    return False, env.task_spec.max_episode_steps


EARLY_CLOSE_SHARE = 0.5
"""Share of ``EarlyCloseExpert`` episodes with an injected early close (half: the demos keep as many plain
approaches as recoveries)."""
EARLY_CLOSE_MIN_HEIGHT_M = 0.05
"""An injected close starts only with the TCP this far above the object centre: the "first close > 5 cm above
the banana" that began 9 of the 12 failures of the 15 000-step pick_place agents (docs/rl.md, seventh round)."""
EARLY_CLOSE_STEPS = (2, 5)
"""Injected close commands, drawn from [low, high): two or more steps shut the fingers completely (the agent's
fingers were shut two steps after its close)."""
EARLY_CLOSE_START = (2, 12)
"""Approach step, drawn from [low, high), from which the injection may start (the agent's came at step 13 at the
latest)."""


class EarlyCloseExpert:
    """Recovery demos for a gripper critic: the scripted expert, except that in ``EARLY_CLOSE_SHARE`` of the
    episodes it commands "close" during the approach, high above the object, for a few steps and then carries
    on. Its approach phases command "open" at every step, so the fingers reopen and the episode goes on to the
    grasp; the recorded actions are the executed ones (the close included). A demo buffer then holds "open"
    in closed-on-nothing states that plain demos never visit, each followed by a success — the states where
    the 15 000-step agents' gripper critic preferred "stay" (docs/rl.md, seventh round)."""

    def __init__(self, task: str, rng: np.random.Generator, human_like: bool = False):
        if task not in ("pick_place", "pick_insert"):
            raise ValueError(f"EarlyCloseExpert is for the parallel-gripper tasks (pick_place, pick_insert), "
                             f"not {task!r}")
        self.expert = ScriptedExpert(task, human_like=human_like, rng=rng)
        self.inject = bool(rng.random() < EARLY_CLOSE_SHARE)
        self.start = int(rng.integers(*EARLY_CLOSE_START))
        self.remaining = int(rng.integers(*EARLY_CLOSE_STEPS))
        self.t = 0
        self.injected = 0
        """Close commands injected so far this episode."""

    def act(self, env) -> np.ndarray:
        a = self.expert.act(env)
        if self.inject and self.remaining > 0 and self.t >= self.start and self._in_injection_window(env):
            a[-1] = GRIPPER_CLOSE
            self.remaining -= 1
            self.injected += 1
        self.t += 1
        return a

    def _in_injection_window(self, env) -> bool:
        """Starts only during the hover approach; continues while the TCP stays high above the object."""
        if self.injected == 0 and self.expert.phase != 0:  # only during the hover approach
            return False
        return bool(env.data.site_xpos[env.tcp_site][2] - env.scene_state().obj_pos[2] > EARLY_CLOSE_MIN_HEIGHT_M)


def early_close_expert(env, task: str, rng: np.random.Generator, human_like: bool = False):
    """``pretrain collect --expert-factory sim_node.expert:early_close_expert``: ``EarlyCloseExpert`` per episode."""
    expert = EarlyCloseExpert(task, rng, human_like=human_like)
    return lambda obs: expert.act(env)
