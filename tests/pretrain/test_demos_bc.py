import shutil

import numpy as np
import pytest
import torch

import toy_env
from msgs_py.bag_io import read_episode_bag
from msgs_py.errors import BagError
from simlauncher.masking import apply_mask
from simlauncher.nn.augment import AugmentConfig
from simlauncher.pretrain.bc import BCActor, BCConfig, export_bc_checkpoint, load_bc_policy, load_demo_dataset, train_bc
from simlauncher.pretrain.collect import CollectConfig, RenderConfig, collect_demos, render_demos, render_episode
from simlauncher.pretrain.episodes import SimEpisode, run_episode
from simlauncher.rl.bc_io import load_bc_export
from simlauncher.task_spec import get_task

TOY = toy_env.CONFIG


def test_demo_bags_round_trip_identical_arrays(demos):
    src = SimEpisode.load(demos / "states" / "ep_000000", "pick_place")
    ep = read_episode_bag(demos / "bags" / "ep_000000", get_task("pick_place"))
    np.testing.assert_array_equal(ep.sim_states, src.sim_states)
    np.testing.assert_array_equal(ep.actions, src.actions)
    np.testing.assert_array_equal(ep.proprio, src.proprio)
    np.testing.assert_array_equal(ep.terminated, src.terminated)
    assert ep.success and set(ep.images) == {"front", "side"} and ep.images["front"].dtype == np.uint8
    # Rendered frames are the masked re-render of the stored states.
    env = toy_env.make("pick_place", image_size=32, camera_jitter=(2, 0))
    frames = render_episode(env, src, 0 * 1_000_003 + 0)
    np.testing.assert_array_equal(ep.images["side"], np.stack([f["side"] for f in frames]))


def test_resume_collect_and_render_do_not_redo_work(demos):
    assert collect_demos(CollectConfig(episodes=4, workers=1, expert_factory="toy_env:make_expert", **TOY), demos / "states")["new"] == 0
    assert render_demos(RenderConfig(image_size=32, workers=1, **TOY), [demos / "states"], demos / "bags")["rendered"] == 0


def test_post_rendering_reproduces_live_frame_in_the_sim():
    from sim_node.env import SimLauncherEnv

    env = SimLauncherEnv("pick_place", image_size=48, render=True, seed=0)
    expert = __import__("sim_node.expert", fromlist=["ScriptedExpert"]).ScriptedExpert("pick_place")
    live = []
    ep = run_episode(env, "pick_place", lambda obs: (live.append(obs), expert.act(env))[1], seed=3, max_steps=6)
    for t, state in enumerate(ep.sim_states[:6]):
        env.set_state(state)
        again = env.render_observation()
        for cam in ("front", "side"):
            np.testing.assert_array_equal(again["images"][cam], live[t]["images"][cam])
            np.testing.assert_array_equal(apply_mask(again["images"][cam], again["masks"][cam]),
                                          apply_mask(live[t]["images"][cam], live[t]["masks"][cam]))


def test_bc_overfits_a_handful_of_demos_and_exports(demos, tmp_path):
    cfg = BCConfig(steps=250, batch_size=32, input_size=32, feature_dim=32, head_hidden=(64, 64), log_every=50,
                   checkpoint_every=125, augment=AugmentConfig(shift_pad=0, brightness=0, contrast=0, saturation=0))
    out = train_bc(cfg, [demos / "bags"], tmp_path / "bc", progress=False)
    assert out["mse"] < 0.05 and out["gripper_acc"] > 0.95, out
    encoder, policy = load_bc_policy(tmp_path / "bc")
    assert encoder.cfg.input_size == 32 and policy.head.state_dim == encoder.out_dim + 4
    env = toy_env.make("pick_place", image_size=32)
    obs, _ = env.reset(seed=0)
    action = BCActor(tmp_path / "bc", "pick_place").act(obs)
    assert action.shape == (4,) and action[3] in (-1.0, 0.0, 1.0)
    # an intermediate checkpoint exports like the run's own export; the final one gives the same policy
    x = torch.rand(3, policy.head.state_dim)
    final = load_bc_export(export_bc_checkpoint(tmp_path / "bc", 250, tmp_path / "ck250.rec"), get_task("pick_place"))[1]
    torch.testing.assert_close(final.act_tensor(x), policy.act_tensor(x), rtol=0, atol=0)
    mid = load_bc_export(export_bc_checkpoint(tmp_path / "bc", 125, tmp_path / "ck125.rec"), get_task("pick_place"))[1]
    assert not torch.equal(mid.act_tensor(x), policy.act_tensor(x))
    with pytest.raises(FileNotFoundError, match="no checkpoint at step 99"):
        export_bc_checkpoint(tmp_path / "bc", 99, tmp_path / "ck99.rec")
    # several steps export the mean of their weights (tail averaging), every tensor of encoder and head
    task = get_task("pick_place")
    avg_path = export_bc_checkpoint(tmp_path / "bc", [125, 250], tmp_path / "avg.rec")
    (enc_a, pol_a), (enc_m, pol_m), (enc_f, pol_f) = (load_bc_export(p, task) for p in
                                                      (avg_path, tmp_path / "ck125.rec", tmp_path / "ck250.rec"))
    for avg, mid_m, fin_m in ((enc_a, enc_m, enc_f), (pol_a.head, pol_m.head, pol_f.head)):
        mid_sd, fin_sd = mid_m.state_dict(), fin_m.state_dict()
        for k, v in avg.state_dict().items():
            torch.testing.assert_close(v, (mid_sd[k] + fin_sd[k]) / 2)
    with pytest.raises(FileNotFoundError, match="no checkpoint at step 99"):
        export_bc_checkpoint(tmp_path / "bc", [125, 99], tmp_path / "avg99.rec")


def test_bad_bags_give_one_clear_error(demos, tmp_path):
    bad = tmp_path / "bags"
    shutil.copytree(demos / "bags" / "ep_000000", bad / "ep_000000")
    with pytest.raises(BagError, match="wrong_task|pick_insert"):
        load_demo_dataset([bad], get_task("pick_insert"))
    mcap = next((bad / "ep_000000").glob("*.mcap"))
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    with pytest.raises(BagError, match="ep_000000"):
        load_demo_dataset([bad], get_task("pick_place"))
    with pytest.raises(FileNotFoundError):
        load_demo_dataset([tmp_path / "nothing_here"], get_task("pick_place"))


def test_dart_collection_stores_the_expert_label_of_the_perturbed_trajectory(tmp_path):
    noisy = CollectConfig(episodes=2, workers=1, success_only=False, action_noise=0.5,
                          expert_factory="toy_env:make_expert", **TOY)
    collect_demos(noisy, tmp_path / "dart")
    collect_demos(CollectConfig(episodes=2, workers=1, success_only=False, expert_factory="toy_env:make_expert", **TOY),
                  tmp_path / "plain")
    env = toy_env.make("pick_place")
    dart = SimEpisode.load(tmp_path / "dart" / "ep_000000", "pick_place")
    plain = SimEpisode.load(tmp_path / "plain" / "ep_000000", "pick_place")
    assert dart.meta["action_noise"] == 0.5
    np.testing.assert_array_equal(dart.sim_states[0], plain.sim_states[0])  # same scene, then the noise leads off
    assert not np.allclose(dart.sim_states[1:4, :3], plain.sim_states[1:4, :3])
    for state, label in zip(dart.sim_states[:-1], dart.actions):
        env.set_state(state)  # every stored action is the expert's at the state the noisy rollout reached
        np.testing.assert_array_equal(label, toy_env.expert_action(env))


def test_collect_with_a_wider_start_square_records_it_and_refuses_a_custom_env(tmp_path):
    cfg = CollectConfig(task="pick_insert", episodes=1, workers=1, success_only=False, expert_approach="funnel_slot",
                        object_start_scale=1.25)
    collect_demos(cfg, tmp_path / "wide")
    assert SimEpisode.load(tmp_path / "wide" / "ep_000000", "pick_insert").meta["object_start_scale"] == 1.25
    with pytest.raises(ValueError, match="custom env_factory"):
        CollectConfig(object_start_scale=1.25, **TOY)
    with pytest.raises(ValueError, match="object_start_scale"):
        CollectConfig(object_start_scale=float("nan"))
