"""Pure sim tests (no ROS): determinism, success detection, experts, profiles, state round trips."""
from __future__ import annotations

import mujoco
import numpy as np
import pytest

import sim_node  # noqa: F401
from sim_node import mjcf
from sim_node.env import SimLauncherEnv, make_vector_env
from sim_node.expert import ScriptedExpert, run_episode
from sim_node.profiles import ProfileError, load_profile, profile_from_dict

TASKS = ("pick_place", "pick_insert", "dex_grasp")


def _rollout(env, seed, steps=15):
    env.reset(seed=seed)
    ex = ScriptedExpert(env.task_spec.name)
    out = []
    for _ in range(steps):
        o, *_ = env.step(ex.act(env))
        out.append(o["privileged"])
    return np.stack(out)


@pytest.mark.parametrize("task", TASKS)
def test_seeded_determinism(task):
    a = _rollout(SimLauncherEnv(task, render=False, seed=5), seed=11)
    b = _rollout(SimLauncherEnv(task, render=False, seed=99), seed=11)
    np.testing.assert_array_equal(a, b)
    c = _rollout(SimLauncherEnv(task, render=False), seed=12)
    assert not np.allclose(a[0], c[0]), "different seeds must randomise the scene"


def test_observation_layout_and_masks():
    env = SimLauncherEnv("pick_place", image_size=64, seed=0)
    obs, info = env.reset(seed=0)
    assert set(obs["images"]) == {"front", "side"} and obs["images"]["front"].shape == (64, 64, 3)
    assert obs["images"]["front"].dtype == np.uint8 and obs["masks"]["side"].dtype == np.uint8
    for m in obs["masks"].values():
        assert set(np.unique(m)) <= {0, 255} and 0.01 < (m > 0).mean() < 0.6
    assert obs["proprio"].shape == (4,) and obs["proprio"].dtype == np.float32
    assert obs["privileged"].shape == (len(env.privileged_names()),)
    assert env.observation_space.contains(obs)
    assert info["success"] is False and "dense_reward" in info
    assert "images" not in SimLauncherEnv("dex_grasp", render=False).reset(seed=0)[0]


def _set_obj(env, pos, grip_open=True):
    q = env.obj_qadr
    env.data.qpos[q:q + 3] = pos
    env.data.qpos[q + 3:q + 7] = (1, 0, 0, 0)
    env.data.qvel[:] = 0
    if not env.dex:
        env.data.qpos[env.finger_qadr] = mjcf.FINGER_MAX if grip_open else 0.0
    mujoco.mj_forward(env.model, env.data)


def test_success_detection_pick_place():
    env = SimLauncherEnv("pick_place", render=False, seed=0)
    env.reset(seed=0)
    _set_obj(env, (0.5, 0.2, 0.05 + 0.018 - 1e-4))
    assert env.success()
    _set_obj(env, (0.5, 0.2, 0.05 + 0.018 - 1e-4), grip_open=False)
    assert not env.success(), "gripper must be open"
    _set_obj(env, (0.5, -0.1, 0.018 - 1e-4))
    assert not env.success(), "banana on the table is not on the scale"


def test_success_detection_pick_insert():
    env = SimLauncherEnv("pick_insert", render=False, seed=0)
    env.reset(seed=0)
    x, y = mjcf.TOASTER_POS
    z = mjcf.SLOT_FLOOR + mjcf.TOAST_HALF[2]
    _set_obj(env, (x, y + mjcf.SLOT_Y[0], z))
    assert env.success()
    _set_obj(env, (x, y + mjcf.SLOT_Y[1], z))
    assert not env.success(), "wrong slot"
    _set_obj(env, (x, y + mjcf.SLOT_Y[0], mjcf.TOASTER_HEIGHT + mjcf.TOAST_HALF[2]))
    assert not env.success(), "not deep enough"


def test_success_detection_dex_and_state_roundtrip():
    env = SimLauncherEnv("dex_grasp", render=False, seed=0)
    ex = ScriptedExpert("dex_grasp")
    ok, _ = run_episode(env, ex, seed=4)
    assert ok
    state = env.get_state()
    other = SimLauncherEnv("dex_grasp", render=False, seed=1)
    other.set_state(state)
    assert other.success()
    np.testing.assert_array_equal(other.get_state(), state)
    _set_obj(other, other.obj_init + np.array([0.15, 0.0, 0.1]))  # in the air, not held
    assert not other.success()


def test_state_rerender_matches():
    env = SimLauncherEnv("pick_insert", image_size=48, camera_jitter=(0.02, 2.0), seed=0)
    env.reset(seed=3)
    for _ in range(5):
        obs, *_ = env.step(np.array([0.3, 0.2, -0.5, 0.0]))
    state = env.get_state()
    fresh = SimLauncherEnv("pick_insert", image_size=48, render=False, seed=9)
    fresh.set_state(state)
    again = fresh.render_observation()
    for cam in ("front", "side"):
        np.testing.assert_array_equal(again["images"][cam], obs["images"][cam])
        np.testing.assert_array_equal(again["masks"][cam], obs["masks"][cam])
    with pytest.raises(ValueError, match="another task"):
        SimLauncherEnv("pick_place", render=False).set_state(state)


@pytest.mark.parametrize("task", TASKS)
def test_expert_success_rate_twin(task):
    env = SimLauncherEnv(task, render=False, seed=0)
    ex = ScriptedExpert(task)
    wins = [run_episode(env, ex, seed=1000 + s)[0] for s in range(20)]
    assert np.mean(wins) >= 0.9, f"{task}: expert success {np.mean(wins):.2f} over 20 seeds"


def test_funnel_expert_inserts_and_its_approach_depends_on_the_state_alone():
    env = SimLauncherEnv("pick_insert", render=False, seed=0)
    wins = [run_episode(env, ScriptedExpert("pick_insert", approach="funnel"), seed=1000 + s)[0] for s in range(10)]
    assert np.mean(wins) >= 0.9, f"funnel expert success {np.mean(wins):.2f} over 10 seeds"
    # Markov: an expert that has been acting for 10 steps and a fresh one command the same at the same state
    # (the phased expert's hover/descend switch would differ: it depends on its step counter and history)
    env.reset(seed=3)
    walked = ScriptedExpert("pick_insert", approach="funnel")
    for _ in range(10):
        env.step(walked.act(env))
    assert walked.phase <= 1, "reached the grasp within 10 steps; pick another state"
    np.testing.assert_array_equal(walked.act(env), ScriptedExpert("pick_insert", approach="funnel").act(env))
    with pytest.raises(ValueError, match="approach"):
        ScriptedExpert("pick_insert", approach="teleport")


@pytest.mark.parametrize("profile", ["twin", "real"])
def test_funnel_slot_expert_inserts_and_its_carry_depends_on_the_state_alone(profile):
    env = SimLauncherEnv("pick_insert", profile=profile, render=False, seed=0)
    wins = [run_episode(env, ScriptedExpert("pick_insert", approach="funnel_slot"), seed=1000 + s)[0]
            for s in range(10)]
    assert np.mean(wins) >= 0.8, f"funnel_slot expert success {np.mean(wins):.2f} over 10 seeds in {profile}"
    # Markov after the grasp: an expert 15 steps into its lift/carry and a fresh one told only that the toast
    # is held (phase 3) command the same; the phased expert's lift/carry/lower switches depend on its counters
    env.reset(seed=3)
    walked = ScriptedExpert("pick_insert", approach="funnel_slot")
    for _ in range(80):  # the grasp closes within ~20 steps (funnel approach); bounded so a regression fails
        if walked.phase >= 3:
            break
        env.step(walked.act(env))
    assert walked.phase >= 3, "the funnel_slot expert did not grasp within 80 steps"
    for _ in range(15):
        env.step(walked.act(env))
    assert 3 <= walked.phase <= 5, "released within 15 steps of the grasp; pick another state"
    held = ScriptedExpert("pick_insert", approach="funnel_slot")
    held.phase = 3
    np.testing.assert_array_equal(walked.act(env), held.act(env))


def test_profiles_differ_in_images_and_dynamics():
    twin = SimLauncherEnv("pick_place", "twin", image_size=64, seed=0)
    real = SimLauncherEnv("pick_place", "real", image_size=64, seed=0)
    ot, _ = twin.reset(seed=2)
    orl, _ = real.reset(seed=2)
    diff = np.abs(ot["images"]["front"].astype(int) - orl["images"]["front"].astype(int)).mean()
    assert diff > 10, f"twin and real images differ by only {diff:.1f} grey levels"
    a = np.array([1.0, 0.0, 0.0, 0.0])
    for _ in range(3):
        pt, *_ = twin.step(a)
        pr, *_ = real.step(a)
    # one step of latency + softer gains: the real TCP lags behind the twin's
    assert pt["privileged"][0] - pr["privileged"][0] > 0.01


def test_profile_errors_name_the_field(tmp_path):
    import yaml

    data = yaml.safe_load(open(sim_node.profiles.PROFILE_DIR / "twin.yaml"))
    bad = dict(data, controller={**data["controller"], "kp_pos": "stiff"})
    with pytest.raises(ProfileError, match="controller.kp_pos"):
        profile_from_dict(bad)
    missing = {k: v for k, v in data.items() if k != "noise"}
    with pytest.raises(ProfileError, match="noise"):
        profile_from_dict(missing)
    with pytest.raises(ProfileError, match="unknown field"):
        profile_from_dict(dict(data, frictoin=1.0))
    p = tmp_path / "mine.yaml"
    p.write_text(yaml.safe_dump(dict(data, name="mine")))
    assert load_profile(p).name == "mine"
    with pytest.raises(ProfileError, match="not found"):
        load_profile("nope")
    with pytest.raises(ValueError, match="unknown task"):
        SimLauncherEnv("juggle")


def test_bad_actions_and_frozen_joints():
    env = SimLauncherEnv("dex_grasp", render=False, frozen_joints=("leap_joint12",))
    assert env.task_spec.action_dim == 3 + 15
    with pytest.raises(ValueError, match="expects 18"):
        env.step(np.zeros(4))
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.full(18, np.nan))
    with pytest.raises(ValueError, match="unknown joint"):
        SimLauncherEnv("dex_grasp", render=False, frozen_joints=("thumb",))


def test_workspace_box_and_vector_env():
    env = SimLauncherEnv("pick_place", render=False, seed=0)
    env.reset(seed=0)
    for _ in range(30):
        env.step(np.array([0.0, 0.0, -1.0, 0.0]))
    assert env.tcp_target[2] >= env.cfg.workspace_low[2] - 1e-9
    venv = make_vector_env("pick_place", 3)
    obs = venv.reset()
    assert obs.shape == (3, venv.state_dim)
    obs, rew, term, trunc, info = venv.step(np.zeros((3, venv.action_dim)))
    assert obs.shape == (3, venv.state_dim) and rew.shape == (3,) and info["dense_reward"].shape == (3,)


def test_a_diverged_physics_step_truncates_the_episode():
    """MuJoCo silently resets a diverged state; the env must not pass that off as the next state."""
    from sim_node.env import SimLauncherEnv

    env = SimLauncherEnv("pick_place", "twin", render=False, seed=0)
    env.reset(seed=0)
    env.data.qvel[:] = 1e12  # blow up the integrator
    _, reward, terminated, truncated, info = env.step(np.zeros(4, np.float32))
    assert info["sim_unstable"] and truncated and not terminated and reward == 0.0
    _, _, _, truncated, info = env.step(np.zeros(4, np.float32))
    assert not info["sim_unstable"]


def test_reset_places_the_object_where_asked_and_keeps_the_rest_of_the_seeds_scene():
    env = SimLauncherEnv("pick_insert", profile="real", render=False, seed=0, camera_jitter=(0.02, 2.0))
    env.reset(seed=3)
    drawn, cams = env.scene_state(), env.model.cam_pos.copy()
    env.reset(seed=3, options={"object_xy": (0.43, -0.05)})
    placed = env.scene_state()
    np.testing.assert_array_equal(env.model.cam_pos, cams)   # the cameras are the seed's draw either way
    env.reset(seed=4)
    assert not np.allclose(env.model.cam_pos, cams), "the jitter must differ between seeds for the check to mean much"
    env.reset(seed=3, options={"object_xy": (0.43, -0.05)})
    np.testing.assert_allclose(placed.obj_init[:2], (0.43, -0.05), atol=2e-3)   # settles where it was put
    assert not np.allclose(drawn.obj_init[:2], (0.43, -0.05), atol=1e-2)
    for bad in ({"object_xy": (0.4, float("nan"))}, {"object_xy": (0.4,)}, {"obj_xy": (0.4, 0.0)}):
        with pytest.raises(ValueError, match="object_xy"):
            env.reset(seed=3, options=bad)


def test_object_start_scale_widens_the_start_square_and_rejects_nonsense():
    from sim_node.env import EnvConfig

    def offsets(scale):
        env = SimLauncherEnv("pick_insert", render=False, seed=0, config=EnvConfig(object_start_scale=scale))
        starts = []
        for seed in range(12):
            env.reset(seed=seed)
            starts.append(env.scene_state().obj_init[:2])
        return np.abs(np.array(starts) - env.logic.nominal_xy).max(), env.logic.rand_xy

    plain, r = offsets(1.0)
    wide, _ = offsets(2.0)
    assert plain <= r + 2e-3 < wide <= 2 * r + 2e-3   # the same draws, twice as far from the centre
    for bad in (0.0, -1.0, float("inf")):
        with pytest.raises(ValueError, match="object_start_scale"):
            EnvConfig(object_start_scale=bad)
