"""A tiny reach-and-grasp env with the SimLauncherEnv interface, for fast pipeline tests.

Not a stand-in for the MuJoCo twin's physics: it exists so the PPO, collection, post-rendering and BC
code paths can be tested in milliseconds. TCP moves by ``0.05 * action`` per step in a unit box; the
object sits at a random position; success = TCP within 0.08 of the object with the gripper closed.
Images are drawn deterministically from the state (object = red square, TCP = blue square, grey
background that the ground-truth mask removes), shifted by the per-episode camera jitter.
"""
from __future__ import annotations

import numpy as np

from simlauncher.task_spec import get_task


class ToyReachEnv:
    def __init__(self, task="pick_place", profile="twin", image_size=32, render=True, camera_jitter=None, seed=None):
        self.spec_ = get_task(task)
        self.task, self.profile, self.size, self.render_enabled = task, profile, image_size, render
        self.camera_jitter = camera_jitter
        self.rng = np.random.default_rng(seed)
        self.max_steps = 30
        self.state = np.zeros(8)  # tcp xyz, obj xyz, gripper width, t
        self.shift = np.zeros(2, int)

    # --- gymnasium-like API -------------------------------------------------------------------------
    def reset(self, seed=None, options=None):
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.state = np.concatenate([np.full(3, 0.5), self.rng.uniform(0.1, 0.9, 3), [1.0], [0.0]])
        j = int(self.camera_jitter[0]) if self.camera_jitter else 0  # (pos, deg): pos read as pixels
        self.shift = self.rng.integers(-j, j + 1, 2) if j else np.zeros(2, int)
        return self._obs(), {}

    def step(self, action):
        action = np.asarray(action, np.float32)
        if action.shape != (self.spec_.action_dim,):
            raise ValueError(f"action shape {action.shape}, expected ({self.spec_.action_dim},)")
        s = self.state
        s[:3] = np.clip(s[:3] + 0.05 * np.clip(action[:3], -1, 1), 0.0, 1.0)
        if self.spec_.has_gripper and action[3] != 0:
            s[6] = 1.0 if action[3] > 0 else 0.0
        s[7] += 1
        dist = float(np.linalg.norm(s[:3] - s[3:6]))
        success = dist < 0.08 and s[6] < 0.5
        truncated = (not success) and s[7] >= self.max_steps
        dense = -dist + (1.0 if success else 0.0) + (0.1 * (1 - s[6]) if dist < 0.15 else 0.0)
        return self._obs(), float(success), success, truncated, {"success": success, "dense_reward": dense}

    def get_state(self):
        return self.state.copy()

    def set_state(self, state):
        self.state = np.asarray(state, np.float64).copy()

    def render_observation(self):
        return self._obs(force_render=True)

    def close(self):
        pass

    # --- internals ------------------------------------------------------------------------------------
    def _obs(self, force_render=False):
        s = self.state
        obs = {"proprio": np.asarray([*s[:3], s[6]], np.float32)[: self.spec_.proprio_dim],
               "privileged": np.asarray(s[3:6], np.float32)}
        if self.render_enabled or force_render:
            obs["images"], obs["masks"] = {}, {}
            for k, cam in enumerate(self.spec_.cameras):
                img, mask = self._draw(axes=(0, 1) if k == 0 else (0, 2))
                obs["images"][cam], obs["masks"][cam] = img, mask
        return obs

    def _draw(self, axes):
        n = self.size
        img = np.full((n, n, 3), 90, np.uint8)
        mask = np.zeros((n, n), np.uint8)
        for pos, colour in ((self.state[3:6], (220, 40, 40)), (self.state[:3], (40, 40, 220 if self.state[6] > 0.5 else 120))):
            r, c = (np.asarray(pos)[list(axes)] * (n - 5)).astype(int) + 2 + self.shift
            r0, c0 = np.clip([r - 2, c - 2], 0, n), np.clip([r + 3, c + 3], 0, n)
            img[r0[0]:c0[0], r0[1]:c0[1]] = colour
            mask[r0[0]:c0[0], r0[1]:c0[1]] = 255
        return img, mask


CONFIG = dict(env_factory="toy_env:make")
"""Config kwargs that swap the MuJoCo twin for this env (``CollectConfig(**CONFIG)``, ...)."""


def make(task, **kwargs):
    return ToyReachEnv(task, **kwargs)


def expert_action(env: ToyReachEnv) -> np.ndarray:
    """Scripted expert for the toy env: move to the object, close when near."""
    s = env.state
    delta = np.clip((s[3:6] - s[:3]) / 0.05, -1, 1)
    close = np.linalg.norm(s[3:6] - s[:3]) < 0.06
    return np.asarray([*delta, -1.0 if close else 0.0], np.float32)


def make_expert(env, task, rng, human_like=False):
    """Expert factory in the shape ``pretrain collect --expert-factory`` takes."""
    return lambda obs: expert_action(env)
