import json

import numpy as np
import pytest
import torch

import toy_env
from simlauncher.nn.augment import AugmentConfig
from simlauncher.pretrain.bc import BCConfig, load_bc_policy, train_bc
from simlauncher.pretrain.collect import CollectConfig, collect_demos
from simlauncher.pretrain.dagger import DaggerConfig, collect_dagger
from simlauncher.pretrain.episodes import SimEpisode

TOY = toy_env.CONFIG
TINY_BC = dict(batch_size=32, input_size=32, feature_dim=32, head_hidden=(64, 64), log_every=25, checkpoint_every=50,
               augment=AugmentConfig(shift_pad=0, brightness=0, contrast=0, saturation=0))


@pytest.fixture(scope="module")
def student(demos, tmp_path_factory):
    """A tiny, undertrained BC on the toy demos: it drives, imperfectly."""
    run = tmp_path_factory.mktemp("student") / "bc"
    train_bc(BCConfig(steps=50, **TINY_BC), [demos / "bags"], run, progress=False)
    return run


def _dagger(student, **kw) -> DaggerConfig:
    return DaggerConfig(policy=str(student / "bc_policy.rec"), task="pick_place", episodes=2, image_size=32, seed=0,
                        expert_factory="toy_env:make_expert", **TOY, **kw)


def test_dagger_stores_the_students_states_with_the_experts_labels(student, tmp_path):
    stats = collect_dagger(_dagger(student), tmp_path / "dagger")
    assert stats["saved"] == 2 and stats["pairs"] > 0
    collect_demos(CollectConfig(episodes=2, workers=1, success_only=False, expert_factory="toy_env:make_expert", **TOY),
                  tmp_path / "expert")
    env = toy_env.make("pick_place")
    ep = SimEpisode.load(tmp_path / "dagger" / "ep_000000", "pick_place")
    expert = SimEpisode.load(tmp_path / "expert" / "ep_000000", "pick_place")
    assert ep.meta["source"] == "dagger" and ep.meta["student"].endswith("bc_policy.rec")
    np.testing.assert_array_equal(ep.sim_states[0], expert.sim_states[0])  # same scene; the student then leads off
    n = min(len(ep), len(expert))
    assert not np.allclose(ep.sim_states[1:n + 1, :3], expert.sim_states[1:n + 1, :3])
    for state, label in zip(ep.sim_states[:-1], ep.actions):
        env.set_state(state)  # every stored action is the expert's at the state the student reached
        np.testing.assert_array_equal(label, toy_env.expert_action(env))
    assert collect_dagger(_dagger(student), tmp_path / "dagger")["new"] == 0  # resumed: nothing redone


def test_dagger_with_the_expert_always_driving_is_plain_collection(student, tmp_path):
    collect_dagger(_dagger(student, expert_mix=1.0), tmp_path / "mix1")
    collect_demos(CollectConfig(episodes=2, workers=1, success_only=False, expert_factory="toy_env:make_expert", **TOY),
                  tmp_path / "expert")
    for k in range(2):
        a = SimEpisode.load(tmp_path / "mix1" / f"ep_{k:06d}", "pick_place")
        b = SimEpisode.load(tmp_path / "expert" / f"ep_{k:06d}", "pick_place")
        np.testing.assert_array_equal(a.sim_states, b.sim_states)
        np.testing.assert_array_equal(a.actions, b.actions)


def test_dagger_without_gripper_relabelling_keeps_the_students_gripper_commands(student, tmp_path):
    from simlauncher.pretrain.evaluate import EvalConfig, eval_actor

    collect_dagger(_dagger(student, relabel_gripper=False), tmp_path / "arm_only")
    ep = SimEpisode.load(tmp_path / "arm_only" / "ep_000000", "pick_place")
    assert ep.meta["relabel_gripper"] is False
    act = eval_actor(EvalConfig(policy=str(student / "bc_policy.rec"), task="pick_place"))
    env = toy_env.make("pick_place")
    env.reset(seed=ep.meta["seed"])  # the student's camera jitter
    for state, label in zip(ep.sim_states[:-1], ep.actions):
        env.set_state(state)
        np.testing.assert_array_equal(label[:3], toy_env.expert_action(env)[:3])  # the arm: the expert's
        assert label[3] == act(env.render_observation())[3]  # the gripper: what the student commanded there


def test_dagger_refuses_bad_settings():
    with pytest.raises(ValueError, match="expert_mix"):
        DaggerConfig(policy="p.rec", expert_mix=1.5, expert_factory="toy_env:make_expert")
    with pytest.raises(ValueError, match="relabels"):
        DaggerConfig(policy="p.rec", task="pick_insert", expert_approach="phased")
    with pytest.raises(ValueError, match="relabels"):
        DaggerConfig(policy="p.rec", task="dex_grasp")
    with pytest.raises(ValueError, match="--policy is required"):
        collect_dagger(DaggerConfig(expert_factory="toy_env:make_expert", **TOY), "/tmp/unused")


def test_bc_init_from_starts_at_the_other_runs_weights(demos, student, tmp_path):
    train_bc(BCConfig(steps=0, init_from=str(student), **TINY_BC), [demos / "bags"], tmp_path / "ft", progress=False)
    x = torch.rand(3, load_bc_policy(student)[1].head.state_dim)
    torch.testing.assert_close(load_bc_policy(tmp_path / "ft")[1].act_tensor(x), load_bc_policy(student)[1].act_tensor(x),
                               rtol=0, atol=0)
    with pytest.raises(FileNotFoundError, match="no BC training checkpoint"):
        train_bc(BCConfig(steps=1, init_from=str(tmp_path / "nothing"), **TINY_BC), [demos / "bags"], tmp_path / "ft2",
                 progress=False)


def test_a_run_started_before_a_config_field_existed_still_resumes(demos, tmp_path):
    train_bc(BCConfig(steps=50, **TINY_BC), [demos / "bags"], tmp_path / "old", progress=False)
    cfg_path = tmp_path / "old" / "config.json"
    record = json.loads(cfg_path.read_text())
    del record["config"]["init_from"]  # as written by the code before the field was added
    cfg_path.write_text(json.dumps(record))
    assert train_bc(BCConfig(steps=100, **TINY_BC), [demos / "bags"], tmp_path / "old", progress=False)["steps"] == 100
    from simlauncher.pretrain.runs import RunConfigMismatch

    with pytest.raises(RunConfigMismatch, match="init_from"):
        train_bc(BCConfig(steps=100, init_from="elsewhere", **TINY_BC), [demos / "bags"], tmp_path / "old", progress=False)


def _held_toast(env, expert):
    """Drive the pick_insert expert until it carries the toast (phase 3, lifted)."""
    for _ in range(120):
        env.step(expert.act(env))
        if expert.phase >= 3 and env.logic.grasped(env.scene_state()) and env.scene_state().obj_pos[2] > 0.1:
            return
    raise AssertionError("the expert never lifted the toast")


def test_label_repeats_the_experts_own_commands_along_its_rollout():
    from sim_node.env import SimLauncherEnv
    from sim_node.expert import ScriptedExpert

    env = SimLauncherEnv("pick_insert", render=False, seed=0)
    env.reset(seed=3)
    driver, labeller = (ScriptedExpert("pick_insert", approach="funnel_slot") for _ in range(2))
    done, info = False, {}
    while not done:
        action = driver.act(env)
        np.testing.assert_array_equal(labeller.label(env), action)
        _, _, term, trunc, info = env.step(action)
        done = term or trunc
    assert info["success"]


def test_label_after_a_drop_reapproaches_with_the_gripper_open():
    from sim_node.env import SimLauncherEnv
    from sim_node.expert import ScriptedExpert
    from simlauncher.task_spec import GRIPPER_OPEN, GRIPPER_STAY

    env = SimLauncherEnv("pick_insert", render=False, seed=0)
    env.reset(seed=3)
    expert = ScriptedExpert("pick_insert", approach="funnel_slot")
    _held_toast(env, expert)
    for _ in range(10):  # someone else opens the gripper: the toast falls
        env.step(np.array([0, 0, 0, GRIPPER_OPEN], np.float32))
    assert not env.logic.grasped(env.scene_state())
    assert expert.act(env)[3] == GRIPPER_STAY  # the phase machine alone would go on carrying nothing
    assert expert.label(env)[3] == GRIPPER_OPEN and expert.phase <= 2


def test_a_wider_close_radius_labels_close_where_the_expert_would_still_descend():
    from sim_node import mjcf
    from sim_node.env import SimLauncherEnv
    from sim_node.expert import ScriptedExpert
    from simlauncher.task_spec import GRIPPER_CLOSE, GRIPPER_OPEN

    env = SimLauncherEnv("pick_insert", render=False, seed=0)
    env.reset(seed=3)
    expert = ScriptedExpert("pick_insert", approach="funnel_slot")
    for _ in range(100):  # the expert's approach, slowed to a fifth once within 3 cm so it cannot jump past 15 mm
        s = env.scene_state()
        d = float(np.linalg.norm(s.tcp - (s.obj_pos + np.array([0, 0, mjcf.TOAST_HALF[2] - 0.022]))))
        if 0.006 < d < 0.015:
            break
        a = expert.act(env)
        env.step(np.array([*(a[:3] * (0.2 if d < 0.03 else 1.0)), GRIPPER_OPEN], np.float32))
    else:
        raise AssertionError("the expert's descent never passed between 6 and 15 mm of the grasp point")
    assert ScriptedExpert("pick_insert", approach="funnel_slot").label(env)[3] == GRIPPER_OPEN
    assert ScriptedExpert("pick_insert", approach="funnel_slot", close_radius_m=0.015).label(env)[3] == GRIPPER_CLOSE


def test_end_at_release_stops_at_the_first_let_go_after_a_grasp():
    from simlauncher.pretrain.dagger import StudentDriver
    from simlauncher.pretrain.episodes import run_episode

    driver = StudentDriver(None, None, DaggerConfig(policy="p.rec", end_at_release=True), np.random.default_rng(0))
    held = [False, True, True, False, True, False]
    assert [driver.released({"grasped": h}) for h in held] == [False, False, False, True, False, True]
    env = toy_env.make("pick_place")
    steps = iter(range(100))
    ep = run_episode(env, "pick_place", lambda obs: np.zeros(4, np.float32), seed=0, stop=lambda info: next(steps) == 2)
    assert len(ep) == 3 and len(ep.sim_states) == 4 and not ep.truncated[-1]


def test_init_optimizer_continues_the_runs_adam_instead_of_a_first_step_of_lr_everywhere(demos, student, tmp_path):
    source = load_bc_policy(student)[1].head.state_dict()

    def first_step_size(**kw) -> float:
        run = tmp_path / f"one_step_{len(kw)}"
        train_bc(BCConfig(steps=1, init_from=str(student), **TINY_BC, **kw), [demos / "bags"], run, progress=False)
        moved = load_bc_policy(run)[1].head.state_dict()
        return float(np.mean([(moved[k] - v).abs().mean().item() for k, v in source.items()]))

    fresh, continued = first_step_size(), first_step_size(init_optimizer=True)
    assert fresh > 1.5 * continued > 0, (fresh, continued)  # a fresh Adam's first step is ~lr on every weight
