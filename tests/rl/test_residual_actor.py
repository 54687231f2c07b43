"""Residual actor (``actor_residual_scale``): the RL action is the BC action plus a bounded learned residual."""
import numpy as np
import pytest
import torch

from simlauncher.nn.heads import BCHead, BCPolicy
from simlauncher.rl.agent import Agent
from simlauncher.rl.config import AgentConfig
from simlauncher.rl.methods import method_config
from simlauncher.rl.warm_start import warm_start
from simlauncher.task_spec import get_task

SMALL = dict(num_critics=4, target_subset=2, critic_hidden=(32,), actor_hidden=(32,), batch_size=32, offline_updates=0)
D = 10


def _agent(task_name="dex_grasp", method="simlauncher", **overrides):
    task = get_task(task_name)
    torch.manual_seed(0)
    cfg, _ = method_config(method, task, **SMALL, **overrides)
    return Agent(cfg, task, D, BCPolicy(BCHead(D, task, (16,))), seed=0)


def _batch(agent, n=32, seed=0):
    rng = np.random.default_rng(seed)
    a = agent.task.action_dim
    return dict(state=rng.standard_normal((n, D)), action=rng.uniform(-1, 1, (n, a)).astype(np.float32),
                reward=rng.integers(0, 2, n).astype(np.float32), terminated=rng.integers(0, 2, n).astype(bool),
                truncated=np.zeros(n, bool), next_state=rng.standard_normal((n, D)))


def _gap(agent, states, deterministic):
    return (agent.act_tensor(states, deterministic)[:, : agent.ac] - agent.bc.act_tensor(states)[:, : agent.ac]).abs()


def test_residual_actor_starts_at_the_bc_action_without_distillation():
    agent = _agent(actor_residual_scale=0.1)
    logs = []
    out = warm_start(agent, {}, {"sim": 0.5, "real": 0.5, "online": 0.0}, 32, log=logs.append)
    assert "actor_bc_mse" not in out and "no distillation" in logs[0]
    s = torch.randn(64, D)
    assert _gap(agent, s, deterministic=True).max().item() < 1e-3


def test_residual_actor_never_leaves_the_band_around_the_bc_action():
    # A learning rate 300x the default's pushes the free actor far within 200 updates; the residual cannot follow.
    bounded = _agent(actor_residual_scale=0.1, actor_update_after=0, actor_lr=1e-2)
    free = _agent(actor_update_after=0, actor_lr=1e-2, actor_bc_init_steps=0)
    for i in range(200):
        for agent in (bounded, free):
            agent.update([_batch(agent, seed=i)])
    s = torch.randn(256, D)
    for deterministic in (True, False):
        assert _gap(bounded, s, deterministic).max().item() <= 0.1 + 1e-5
    assert _gap(free, s, deterministic=True).max().item() > 0.3
    assert _gap(bounded, s, deterministic=True).max().item() > 0.01  # the residual did learn something


def test_residual_actor_acts_the_same_through_the_proposal_path():
    agent = _agent(actor_residual_scale=0.2, actor_update_after=0, actor_lr=1e-2)
    for i in range(20):
        agent.update([_batch(agent, seed=i)])
    s = torch.randn(1, D)
    a_bc = agent.bc.act_tensor(s)
    a, q = agent.act_and_score(s, a_bc, deterministic=True)
    assert torch.allclose(a, agent.act_tensor(s, True), atol=1e-6)
    assert torch.allclose(q, agent.q_value(torch.cat([s, s]), torch.cat([a, a_bc])), atol=1e-5)


def test_gripper_task_keeps_its_gripper_critic_with_a_residual_actor():
    agent = _agent("pick_place", actor_residual_scale=0.1, actor_update_after=0)
    m = agent.update([_batch(agent, seed=1)])
    assert all(np.isfinite(v) for v in m.values())
    a = agent.act_tensor(torch.randn(8, D), deterministic=True)
    assert a.shape == (8, 4) and set(a[:, 3].tolist()) <= {-1.0, 0.0, 1.0}


def test_methods_without_a_bc_policy_ignore_the_residual():
    task = get_task("dex_grasp")
    cfg, _ = method_config("rlpd", task, **SMALL, actor_residual_scale=0.1)
    agent = Agent(cfg, task, D)
    assert agent.residual_scale == 0.0
    agent.update([_batch(agent)])


@pytest.mark.parametrize("kwargs, message", [
    (dict(actor_residual_scale=-0.1), "actor_residual_scale must be in"),
    (dict(actor_residual_scale=3.0), "actor_residual_scale must be in"),
    (dict(actor_residual_scale=0.1, actor_objective="crr"), "cannot represent"),
])
def test_bad_residual_settings_get_clear_errors(kwargs, message):
    with pytest.raises(ValueError, match=message):
        AgentConfig(**kwargs)
