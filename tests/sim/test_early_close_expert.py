"""EarlyCloseExpert: recovery demos (a premature close high above the object, then the expert's reopening)."""
from __future__ import annotations

import numpy as np
import pytest

from sim_node.env import SimLauncherEnv
from sim_node.expert import EARLY_CLOSE_MIN_HEIGHT_M, EarlyCloseExpert
from simlauncher.task_spec import GRIPPER_CLOSE

WIDTH = -1  # panda_finger_width, the last proprio entry of the gripper tasks


def _episode(env, seed):
    obs, _ = env.reset(seed=seed)
    expert = EarlyCloseExpert(env.task_spec.name, np.random.default_rng(seed))
    log = []  # (close commanded, TCP height above the object, finger width after the step)
    for _ in range(env.task_spec.max_episode_steps):
        height = env.data.site_xpos[env.tcp_site][2] - env.scene_state().obj_pos[2]
        a = expert.act(env)
        obs, _, term, trunc, info = env.step(a)
        log.append((bool(np.isclose(a[-1], GRIPPER_CLOSE)), height, float(obs["proprio"][WIDTH])))
        if term or trunc:
            break
    return expert, log, bool(info["success"])


@pytest.mark.parametrize("task, seed", [("pick_place", 2), ("pick_place", 8), ("pick_insert", 2)])
def test_injected_close_shuts_the_fingers_high_up_and_the_episode_still_succeeds(task, seed):
    env = SimLauncherEnv(task, render=False, seed=0)
    expert, log, success = _episode(env, seed)
    assert expert.inject and expert.injected >= 2  # these seeds draw an injection (rng.random() < 0.5)
    first = next(i for i, (close, _, _) in enumerate(log) if close)
    assert log[first][1] > EARLY_CLOSE_MIN_HEIGHT_M
    shut = [w for _, _, w in log[first:first + expert.injected + 1]]
    assert min(shut) < 0.01  # closed on nothing
    reopened = next(i for i in range(first + 1, len(log)) if not log[i][0])
    assert max(w for _, _, w in log[reopened:reopened + 3]) > 0.07  # the expert's "open" reopens it
    assert success


def test_episodes_without_an_injection_are_the_plain_expert():
    env = SimLauncherEnv("pick_place", render=False, seed=0)
    expert, log, success = _episode(env, 0)  # rng.random() = 0.64: no injection
    assert not expert.inject and expert.injected == 0 and success


def test_refuses_the_dexterous_hand():
    with pytest.raises(ValueError, match="parallel-gripper"):
        EarlyCloseExpert("dex_grasp", np.random.default_rng(0))
