"""Agent: update runs on every method, checkpoints round-trip exactly, policy arrays, bad input."""
import numpy as np
import pytest
import torch

from simlauncher.nn.heads import BCHead, BCPolicy
from simlauncher.rl.agent import Agent, _to_tensors
from simlauncher.rl.arrays import load_npz, save_npz_atomic
from simlauncher.rl.config import AgentConfig
from simlauncher.rl.methods import METHODS, method_config
from simlauncher.rl.toy import toy_task
from simlauncher.task_spec import get_task

SMALL = dict(num_critics=4, critic_hidden=(32,), actor_hidden=(32,), gripper_hidden=(32,), batch_size=16)


def _batch(d, a, n=16, seed=0):
    rng = np.random.default_rng(seed)
    act = rng.uniform(-1, 1, (n, a)).astype(np.float32)
    act[:, -1] = rng.integers(-1, 2, n)
    return dict(state=rng.standard_normal((n, d)), action=act, reward=rng.integers(0, 2, n).astype(np.float32),
                terminated=rng.integers(0, 2, n).astype(bool), truncated=np.zeros(n, bool),
                next_state=rng.standard_normal((n, d)))


@pytest.mark.parametrize("method", [m for m in METHODS if m != "bc"])
def test_update_runs_for_every_method(method):
    task = get_task("pick_place")
    cfg, _ = method_config(method, task, **SMALL, utd=3)
    agent = Agent(cfg, task, 12, BCPolicy(BCHead(12, task, (16,))))
    m = agent.update([_batch(12, 4, seed=i) for i in range(cfg.utd)])
    assert all(np.isfinite(v) for v in m.values()) and agent.num_updates == 1
    if cfg.bootstrap_proposal:
        assert 0.0 <= m["bc_target_frac"] <= 1.0


def test_dex_grasp_has_no_gripper_critic_and_uses_full_subset():
    task = get_task("dex_grasp")
    cfg, _ = method_config("rlpd", task, critic_hidden=(32,), actor_hidden=(32,))
    assert cfg.target_subset == 10 and cfg.beta.beta0 == 10.0
    agent = Agent(cfg, task, 30)
    assert agent.grip is None and agent.target_entropy == -14 / 2
    agent.update([_batch(30, 14)])
    assert agent.act(np.zeros(30, np.float32)).shape == (14,)


def test_checkpoint_roundtrip_gives_identical_actions(tmp_path):
    task = get_task("pick_place")
    cfg, _ = method_config("simlauncher", task, **SMALL)
    bc = BCPolicy(BCHead(12, task, (16,)))
    a = Agent(cfg, task, 12, bc, seed=1)
    for i in range(3):
        a.update([_batch(12, 4, seed=i)])
    save_npz_atomic(tmp_path / "ckpt.npz", a.state_arrays(), {"step": 3})
    arrays, meta = load_npz(tmp_path / "ckpt.npz")
    b = Agent(cfg, task, 12, bc, seed=99)
    b.load_state_arrays(arrays)
    assert meta == {"step": 3} and b.num_updates == 3
    s = np.random.default_rng(5).standard_normal(12).astype(np.float32)
    assert np.array_equal(a.act(s, deterministic=True), b.act(s, deterministic=True))
    torch.manual_seed(0)
    sa = a.act(s)
    torch.manual_seed(0)
    assert np.array_equal(sa, b.act(s))  # same stochastic draw too (generator state restored)
    torch.manual_seed(1)  # actor noise comes from the global torch RNG; the subset draw from the agent's
    ma = a.update([_batch(12, 4, seed=9)])
    torch.manual_seed(1)
    mb = b.update([_batch(12, 4, seed=9)])
    assert ma == pytest.approx(mb)  # optimiser moments and temperature restored as well


def test_checkpoint_scalars_stored_as_shape_1_load_too():
    """Record files (msgs_py.records) keep 0-d arrays as [1]; the agent must take its scalars either way."""
    task = get_task("pick_place")
    cfg, _ = method_config("simlauncher", task, **SMALL)
    a = Agent(cfg, task, 12, BCPolicy(BCHead(12, task, (16,))), seed=1)
    a.update([_batch(12, 4, seed=0)])
    arrays = {k: (v.reshape(1) if np.asarray(v).ndim == 0 else v) for k, v in a.state_arrays().items()}
    b = Agent(cfg, task, 12, BCPolicy(BCHead(12, task, (16,))), seed=2)
    b.load_state_arrays(arrays)
    assert b.num_updates == 1 and b.log_alpha.shape == () and float(b.log_alpha) == float(a.log_alpha)
    b.update([_batch(12, 4, seed=1)])  # the restored Adam steps are scalars again


def test_policy_arrays_move_actor_critics_and_gripper_critic():
    task = get_task("pick_place")
    cfg, _ = method_config("rlpd", task, **SMALL)
    a, b = Agent(cfg, task, 12, seed=0), Agent(cfg, task, 12, seed=1)
    arrays = a.policy_arrays()
    assert {k.split(".")[0] for k in arrays} == {"actor", "critic", "grip"}
    b.load_policy_arrays(arrays)
    s = torch.randn(5, 12)
    act = a.act_tensor(s, True)
    assert torch.equal(act, b.act_tensor(s, True)) and torch.equal(a.q_value(s, act), b.q_value(s, act))
    arrays["critic.net.net.0.weight"] = np.zeros((1, 2))
    with pytest.raises(ValueError, match="critic.net.net.0.weight"):
        b.load_policy_arrays(arrays)


def test_bad_inputs_get_clear_errors():
    task = get_task("pick_place")
    cfg, _ = method_config("simlauncher", task, **SMALL)
    with pytest.raises(ValueError, match="BC policy"):
        Agent(cfg, task, 12)
    agent = Agent(method_config("rlpd", task, **SMALL)[0], task, 12)
    with pytest.raises(ValueError, match=r"float32\[12\]"):
        agent.act(np.zeros(11, np.float32))
    with pytest.raises(KeyError, match="next_state"):
        agent.update([{"state": np.zeros((2, 12))}])
    with pytest.raises(ValueError, match="unknown method"):
        method_config("sac", task)


def test_gripper_critic_learns_terminal_values():
    """With terminated=1 everywhere the gripper target is r (+ penalty); Q(s, a_g) must fit it per action."""
    task = get_task("pick_place")
    cfg, _ = method_config("rlpd", task, **SMALL, grasp_penalty=-0.1, lr=3e-3)
    agent = Agent(cfg, task, 4, seed=0)
    s = np.eye(4, dtype=np.float32)[[0, 0, 0]]
    act = np.array([[0, 0, 0, -1], [0, 0, 0, 0], [0, 0, 0, 1]], np.float32)
    batch = dict(state=s, action=act, reward=np.array([1.0, 0.0, 0.0]), terminated=np.ones(3, bool),
                 truncated=np.zeros(3, bool), next_state=s)
    for _ in range(300):
        agent.update([batch])
    q = agent.grip(torch.as_tensor(s[:1])).mean(0)[0].detach()
    assert q.numpy() == pytest.approx([0.9, 0.0, -0.1], abs=0.05)
    assert agent.act(s[0], deterministic=True)[-1] == -1.0


def test_actor_log_prob_matches_the_sampled_log_prob():
    from simlauncher.nn.heads import TanhGaussianActor

    actor = TanhGaussianActor(6, 3, (16,), init_std=0.3)
    s = torch.randn(32, 6)
    a, logp = actor(s)
    assert torch.allclose(actor.log_prob(s, a), logp, atol=2e-3)


def test_crr_actor_clones_only_the_stored_actions_the_critic_prefers():
    """Two stored actions per state, terminal rewards 1 (x = +0.6) and 0 (x = −0.6): once the critic has fitted
    them, the CRR actor's mean moves to +0.6 — a plain BC actor on the same batch would sit at the average, 0."""
    task = get_task("pick_place")
    cfg, _ = method_config("rlpd", task, **SMALL, lr=3e-3, actor_lr=3e-3, actor_objective="crr")
    agent = Agent(cfg, task, 4, seed=0)
    s = np.repeat(np.eye(4, dtype=np.float32)[:1], 32, 0)
    act = np.zeros((32, 4), np.float32)
    act[:16, 0], act[16:, 0] = 0.6, -0.6
    batch = dict(state=s, action=act, reward=np.r_[np.ones(16), np.zeros(16)].astype(np.float32),
                 terminated=np.ones(32, bool), truncated=np.zeros(32, bool), next_state=s)
    for _ in range(400):
        m = agent.update([batch])
    assert 0.0 < m["crr_kept"] <= 0.6  # only (some of) the rewarded half is cloned
    assert agent.act(s[0], deterministic=True)[0] == pytest.approx(0.6, abs=0.1)
    with pytest.raises(ValueError, match="actor_objective"):
        Agent(method_config("rlpd", task, **SMALL, actor_objective="ppo")[0], task, 4)


def test_toggle_grasp_penalty_charges_only_commands_that_change_the_gripper():
    task = get_task("pick_place")
    state_dim = 5 + task.proprio_dim
    agent = Agent(AgentConfig(num_critics=2, critic_hidden=(16,), actor_hidden=(16,), gripper_hidden=(16,),
                              grasp_penalty_on="toggle", bootstrap_proposal=False), task, state_dim)
    state = torch.zeros(6, state_dim)
    state[:3, -1] = 0.08  # fully open
    state[3:, -1] = 0.02  # closed on an object
    a_idx = torch.tensor([0, 1, 2, 0, 1, 2])  # close, stay, open, for an open then a closed gripper
    assert agent._penalised_commands(state, a_idx).tolist() == [True, False, False, False, False, True]
    command = Agent(AgentConfig(num_critics=2, critic_hidden=(16,), actor_hidden=(16,), gripper_hidden=(16,),
                                bootstrap_proposal=False), task, state_dim)
    assert command._penalised_commands(state, a_idx).tolist() == [True, False, True, True, False, True]


def test_toggle_grasp_penalty_needs_the_finger_width_in_the_proprio():
    with pytest.raises(ValueError, match="panda_finger_width"):
        Agent(AgentConfig(num_critics=2, critic_hidden=(16,), actor_hidden=(16,), gripper_hidden=(16,),
                          grasp_penalty_on="toggle", bootstrap_proposal=False), toy_task(gripper=True), 3)


@pytest.mark.parametrize("time_limit_is_failure", [False, True])
def test_a_time_limit_ends_the_task_only_when_configured(time_limit_is_failure):
    """Every row truncated, zero reward: with ``time_limit_is_failure`` the target is the reward alone (a failed
    trial's timeout is grounded at 0); without it the critics bootstrap from s' (γ·v ≠ 0). The gripper critic's
    target takes the same done mask (``Agent._done``)."""
    task = get_task("pick_place")
    cfg, _ = method_config("simlauncher", task, **SMALL, time_limit_is_failure=time_limit_is_failure,
                           mc_lower_bound=False, grasp_penalty=0.0)
    agent = Agent(cfg, task, 12, BCPolicy(BCHead(12, task, (16,))))
    batch = _batch(12, 4) | dict(reward=np.zeros(16, np.float32), terminated=np.zeros(16, bool),
                                 truncated=np.ones(16, bool))
    tb = _to_tensors(batch)
    m = agent._critic_step(tb)
    assert (m["target_mean"] == 0.0) == time_limit_is_failure
    assert bool(agent._done(tb).all()) == time_limit_is_failure


def test_time_limit_is_failure_needs_the_truncated_column():
    task = get_task("pick_place")
    cfg, _ = method_config("simlauncher", task, **SMALL, time_limit_is_failure=True)
    agent = Agent(cfg, task, 12, BCPolicy(BCHead(12, task, (16,))))
    batch = _batch(12, 4)
    del batch["truncated"]
    with pytest.raises(KeyError, match="truncated"):
        agent.update([batch])
