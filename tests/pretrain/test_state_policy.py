import json

import numpy as np
import pytest

import toy_env
from simlauncher.pretrain.episodes import SimEpisode
from simlauncher.pretrain.state_policy import PPOConfig, gae
from simlauncher.pretrain.state_train import StateTrainConfig, load_state_policy, train_state_policy
from simlauncher.pretrain.storage import StorageError


def _cfg(steps):
    return StateTrainConfig(task="pick_place", total_env_steps=steps, hybrid_episodes=3, checkpoint_every=4,
                            ppo=PPOConfig(num_envs=8, rollout_steps=32, action_repeat=1, gamma=0.95))


def test_ppo_improves_on_short_budget_and_resumes(tmp_path):
    run = tmp_path / "state"
    train_state_policy(_cfg(6144), run, toy_env.make, progress=False)
    log = [json.loads(line) for line in (run / "log.jsonl").read_text().splitlines()]
    early = np.mean([r["dense_return"] for r in log[:3]])
    late = np.mean([r["dense_return"] for r in log[-3:]])
    assert late > early + 1.0, (early, late)
    assert (run / "curves.png").is_file() and (run / "config.json").is_file()
    # Resume: a longer budget continues from the last checkpoint instead of starting over.
    out = train_state_policy(_cfg(6144 + 1024), run, toy_env.make, progress=False)
    assert out["env_steps"] >= 6144 + 1024 and out["updates"] > len(log)
    policy = load_state_policy(run)
    env = toy_env.make("pick_place", render=False)
    obs, _ = env.reset(seed=1)
    assert policy.act(obs).shape == (4,)
    hybrid = sorted((run / "hybrid").iterdir())
    assert len(hybrid) == 3
    ep = SimEpisode.load(hybrid[0], "pick_place")
    assert ep.sim_states.shape[0] == len(ep) + 1 and ep.meta["source"] == "hybrid"


def test_gae_bootstraps_truncation_not_termination():
    rewards = np.array([[1.0], [1.0]], np.float32)
    values = np.zeros((2, 1), np.float32)
    next_values = np.array([[0.0], [5.0]], np.float32)  # step 1 truncated with V(final)=5
    dones = np.array([[0.0], [1.0]], np.float32)
    adv, ret = gae(rewards, values, next_values, dones, gamma=0.5, lam=1.0)
    assert ret[1, 0] == pytest.approx(1.0 + 0.5 * 5.0)
    assert ret[0, 0] == pytest.approx(1.0 + 0.5 * ret[1, 0])


def test_missing_or_corrupt_checkpoint_is_a_clear_error(tmp_path):
    with pytest.raises(StorageError, match="no checkpoints"):
        load_state_policy(tmp_path)
    bad = tmp_path / "ckpt_000000001.rec"
    bad.write_bytes(b"SLRC" + b"\0" * 10)
    with pytest.raises(StorageError, match=str(bad)):
        load_state_policy(bad)


# --- staged dense reward of the twin (sim_node.tasks) ------------------------------------------------

@pytest.mark.parametrize("task", ["pick_place", "pick_insert", "dex_grasp"])
def test_dense_reward_stages_follow_the_scripted_expert(task):
    from sim_node.env import SimLauncherEnv
    from sim_node.expert import ScriptedExpert
    from sim_node.tasks import N_STAGES

    env = SimLauncherEnv(task, render=False, seed=0)
    expert = ScriptedExpert(task)
    env.reset(seed=0)
    stages, rewards = [], []
    for _ in range(env.task_spec.max_episode_steps):
        _, _, term, trunc, info = env.step(expert.act(env))
        stages.append(info["stage"])
        rewards.append(info["dense_reward"])
        if term or trunc:
            break
    assert info["success"], "the scripted expert must succeed on seed 0"
    # Every stage is visited, first visits in order.
    first = [stages.index(k) for k in range(N_STAGES[task]) if k in stages]
    assert len(first) >= N_STAGES[task] - (task == "pick_insert") and first == sorted(first), stages
    assert all(0.0 <= r < 1.0 for r in rewards[:-1])
    # Success pays at least what staying one step short of it could still collect (it terminates).
    steps_left = env.task_spec.max_episode_steps - len(rewards)
    assert rewards[-1] >= 1.0 + steps_left


def test_closing_pays_only_with_the_fingers_around_the_object():
    from sim_node.tasks import TASK_LOGIC, SceneState

    logic = TASK_LOGIC["pick_place"]
    no_contact = {"left": False, "right": False, "obj_goal": False, "obj_table": True, "hand": 0}

    def reward(tcp_offset, width):
        obj = np.array([0.5, -0.1, 0.018])
        s = SceneState(tcp=obj + tcp_offset, tcp_vel=np.zeros(3), grip=np.array([width]), obj_pos=obj,
                       obj_quat=np.array([1.0, 0, 0, 0]), obj_vel=np.zeros(3), obj_init=obj, contacts=no_contact)
        return logic.dense_reward(s, False)

    at, away = np.zeros(3), np.array([0.0, 0.0, 0.06])
    assert reward(at, 0.0) > reward(at, 0.08)
    assert reward(away, 0.0) == pytest.approx(reward(away, 0.08))
    assert reward(at, 0.08) > reward(away, 0.08) > reward(away * 5, 0.08) > 0.0  # signal across the workspace


def test_resume_drops_hybrid_episodes_saved_after_the_checkpoint(tmp_path):
    from simlauncher.pretrain.state_train import _drop_hybrid_after

    for k in range(5):
        (tmp_path / f"ep_{k:05d}").mkdir()
    _drop_hybrid_after(tmp_path, keep=3)  # the checkpoint had counted 3 saved episodes
    assert sorted(d.name for d in tmp_path.iterdir()) == ["ep_00000", "ep_00001", "ep_00002"]


def _scene(task, obj, tcp, grip, contacts, quat=(1.0, 0.0, 0.0, 0.0)):
    from sim_node.tasks import SceneState

    base = {"left": False, "right": False, "obj_goal": False, "obj_table": True, "hand": 0}
    obj = np.asarray(obj, float)
    return SceneState(tcp=np.asarray(tcp, float), tcp_vel=np.zeros(3), grip=np.asarray(grip, float), obj_pos=obj,
                      obj_quat=np.asarray(quat, float), obj_vel=np.zeros(3), obj_init=obj.copy(), contacts={**base, **contacts})


def test_closed_fingers_pressing_on_the_object_are_not_a_grasp():
    from sim_node.tasks import TASK_LOGIC

    logic = TASK_LOGIC["pick_insert"]
    toast = [0.5, -0.12, 0.045]
    pads = {"left": True, "right": True}
    assert not logic.grasped(_scene("pick_insert", toast, toast, [0.0], pads))  # attempt 7's fake grasp
    assert logic.grasped(_scene("pick_insert", toast, toast, [0.024], pads))  # the expert's grasp width
    dex = TASK_LOGIC["dex_grasp"]
    can, flexed, flat = [0.5, 0.0, 0.06], np.zeros(16), np.zeros(16)
    flexed[[0, 4, 13]] = 1.5
    assert not dex.grasped(_scene("dex_grasp", can, can, flat, {"hand": 3}))  # palm on the lid + a fingertip
    assert dex.grasped(_scene("dex_grasp", can, can, flexed, {"hand": 3}))


def test_both_pads_on_the_banana_count_as_a_grasp_at_any_width():
    # The width test is the toast's only: PPO on pick_place needs the narrow early touches (sim_node.tasks).
    from sim_node.tasks import TASK_LOGIC

    logic = TASK_LOGIC["pick_place"]
    banana = [0.5, 0.1, 0.02]
    assert logic.grasped(_scene("pick_place", banana, banana, [0.0], {"left": True, "right": True}))
    assert not logic.grasped(_scene("pick_place", banana, banana, [0.035], {"left": True}))


@pytest.mark.parametrize("task", ["pick_insert", "dex_grasp"])
def test_toppled_objects_pay_less_and_the_reach_comes_from_above(task):
    from sim_node.tasks import TASK_LOGIC

    logic = TASK_LOGIC[task]
    grip = [0.08] if task == "pick_insert" else np.zeros(16)
    obj = np.array([0.5, -0.05, 0.05])
    tipped = (np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0, 0.0)  # 90 deg about x: lying on its side
    upright = logic.dense_reward(_scene(task, obj, obj + [0, 0, 0.2], grip, {}), False)
    toppled = logic.dense_reward(_scene(task, obj, obj + [0, 0, 0.2], grip, {}, tipped), False)
    assert upright > 0.0 and toppled == pytest.approx(upright * 0.5, rel=0.2)
    # 6 cm to the side at grasp height pays less than 6 cm above the object's top: the fingers would sweep it over.
    top = logic.grasp_point(_scene(task, obj, obj, grip, {}))
    side = logic.dense_reward(_scene(task, obj, top + [0.06, 0, 0], grip, {}), False)
    above = logic.dense_reward(_scene(task, obj, top + [0, 0, 0.06], grip, {}), False)
    assert above > side


def test_a_released_toast_in_the_slot_stays_in_the_insert_stage():
    from sim_node import mjcf
    from sim_node.tasks import TASK_LOGIC

    logic = TASK_LOGIC["pick_insert"]
    goal = logic.goal()
    falling = goal + [0.0, 0.0, 0.04]  # bottom below the toaster top, nobody holds it
    k, _ = logic.stage(_scene("pick_insert", falling, falling + [0, 0, 0.08], [2 * mjcf.FINGER_MAX], {"obj_table": False}))
    assert k == 3
    held = logic.dense_reward(_scene("pick_insert", falling, falling, [0.024], {"left": True, "right": True, "obj_table": False}), False)
    released = logic.dense_reward(_scene("pick_insert", falling, falling + [0, 0, 0.08], [0.08], {"obj_table": False}), False)
    assert released > held  # opening over the slot is the step that finishes the task


def test_stage_trace_of_a_trained_toy_policy(tmp_path):
    from simlauncher.pretrain.state_train import run_length, stage_trace

    assert run_length("000112S") == "0x3 1x2 2 S" and run_length("") == ""
    train_state_policy(_cfg(512), tmp_path, toy_env.make, progress=False)
    trace = stage_trace(load_state_policy(tmp_path), toy_env.make("pick_place", render=False), seed=3)
    assert trace["steps"] >= 1 and trace["max_stage"] >= 0 and isinstance(trace["success"], bool)


def test_upright_objects_are_approached_with_an_open_hand():
    from sim_node.tasks import TASK_LOGIC

    logic = TASK_LOGIC["pick_insert"]
    toast = np.array([0.5, -0.12, 0.045])
    top = logic.grasp_point(_scene("pick_insert", toast, toast, [0.08], {}))
    far = top + [0.0, 0.0, 0.06]
    assert logic.dense_reward(_scene("pick_insert", toast, far, [0.08], {}), False) > \
        logic.dense_reward(_scene("pick_insert", toast, far, [0.0], {}), False)
    assert logic.dense_reward(_scene("pick_insert", toast, top, [0.0], {}), False) > \
        logic.dense_reward(_scene("pick_insert", toast, top, [0.08], {}), False)


def test_expert_start_curriculum_begins_some_episodes_near_the_grasp():
    from simlauncher.pretrain.envs import ExpertStartEnv
    from sim_node.env import SimLauncherEnv

    env = ExpertStartEnv(SimLauncherEnv("pick_insert", render=False, seed=0), prob=1.0)
    obs, _ = env.reset(seed=4)
    s = env.scene_state()
    assert env.steps > 0 and np.linalg.norm(s.tcp[:2] - s.obj_pos[:2]) < 0.03 and s.grip[0] > 0.07  # open, above it
    assert obs["privileged"].shape == (len(env.privileged_names()),)
    plain = ExpertStartEnv(SimLauncherEnv("pick_insert", render=False, seed=0), prob=0.0)
    plain.reset(seed=4)
    assert plain.steps == 0
    with pytest.raises(ValueError, match="probability"):
        ExpertStartEnv(plain.env, prob=1.5)


def test_the_2ms_training_factory_keeps_the_control_rate_and_the_task():
    from simlauncher.pretrain.envs import physics_2ms_env_factory
    from sim_node.env import SimLauncherEnv

    coarse = physics_2ms_env_factory("pick_place", render=False, seed=0)
    twin = SimLauncherEnv("pick_place", render=False, seed=0)
    assert coarse.model.opt.timestep == 0.002 and twin.model.opt.timestep == 0.001
    # same 10 Hz control step and 250 Hz torque loop: 50 substeps, a torque update every 2
    assert coarse.n_substeps * 0.002 == pytest.approx(0.1) and coarse.cfg.torque_every * 0.002 == pytest.approx(0.004)
    obs_c, _ = coarse.reset(seed=3)
    obs_t, _ = twin.reset(seed=3)
    assert obs_c["privileged"].shape == obs_t["privileged"].shape
    np.testing.assert_allclose(obs_c["privileged"][:3], obs_t["privileged"][:3], atol=0.005)  # same scene draw
