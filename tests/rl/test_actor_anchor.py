"""The actor's BC anchor (TD3+BC-style) keeps an updated actor near the BC policy; the Q-filter lifts it where
the critics prefer the actor's action."""
import numpy as np
import torch

from simlauncher.nn.heads import BCHead, BCPolicy
from simlauncher.rl.agent import Agent
from simlauncher.rl.methods import method_config
from simlauncher.rl.warm_start import distill_bc_into_actor
from simlauncher.task_spec import get_task

SMALL = dict(num_critics=4, critic_hidden=(32,), actor_hidden=(64, 64), gripper_hidden=(32,), batch_size=64,
             actor_lr=3e-3, actor_update_after=0)
D = 12


def _agent(method="simlauncher", **overrides):
    task = get_task("pick_place")
    torch.manual_seed(5)
    cfg, _ = method_config(method, task, **{**SMALL, **overrides})
    bc = BCPolicy(BCHead(D, task, (16,))) if method != "rlpd" else None
    return Agent(cfg, task, D, bc)


def _batch(rng, n=64):
    act = rng.uniform(-1, 1, (n, 4)).astype(np.float32)
    act[:, -1] = rng.integers(-1, 2, n)
    return {"state": rng.standard_normal((n, D)).astype(np.float32), "action": act,
            "reward": (rng.random(n) < 0.1).astype(np.float32), "terminated": np.zeros(n, np.float32),
            "next_state": rng.standard_normal((n, D)).astype(np.float32)}


def _drift_from_bc(agent, states):
    s = torch.as_tensor(states)
    return (agent.act_tensor(s, True)[:, :3] - agent.bc.act_tensor(s)[:, :3]).pow(2).mean().item()


def _train(agent, steps=150, seed=0):
    rng = np.random.default_rng(seed)
    states = rng.standard_normal((256, D)).astype(np.float32)
    distill_bc_into_actor(agent, states, steps=300, batch_size=64)
    metrics = {}
    for _ in range(steps):
        metrics = agent.update([_batch(rng)])
    return _drift_from_bc(agent, states), metrics


def test_bc_anchor_keeps_the_updated_actor_near_the_bc_policy():
    free, _ = _train(_agent(actor_bc_weight=0.0))
    anchored, metrics = _train(_agent(actor_bc_weight=5.0))
    assert anchored < free / 3, (anchored, free)
    assert metrics["actor_bc_kept"] == 1.0 and np.isfinite(metrics["actor_bc_mse"])


class _FixedCritic(torch.nn.Module):
    """Q(s, a) = sign · ‖a − a_bc(s)‖²: sign −1 makes the BC action optimal, +1 makes any other action better."""

    def __init__(self, bc, sign, n=4):
        super().__init__()
        self.bc, self.sign, self.n, self.w = bc, sign, n, torch.nn.Parameter(torch.zeros(()))

    def forward(self, state, action, members=None):
        q = self.sign * (action - self.bc.act_tensor(state)[:, :3]).pow(2).sum(-1) + self.w
        return q.unsqueeze(0).expand(self.n if members is None else len(members), -1)


def test_q_filter_anchors_only_where_the_critic_prefers_the_bc_action():
    for sign, expected in ((-1.0, 1.0), (+1.0, 0.0)):
        agent = _agent(actor_bc_weight=1.0, actor_bc_filter=True)
        agent.critic = _FixedCritic(agent.bc, sign)
        _, metrics = agent._bc_anchor(torch.as_tensor(np.random.default_rng(1).standard_normal((32, D)),
                                                      dtype=torch.float32))
        assert metrics["actor_bc_kept"] == expected


def test_methods_without_a_bc_policy_run_the_plain_actor_objective():
    agent = _agent("rlpd", actor_bc_weight=1.0)
    assert agent.actor_bc_weight == 0.0
    metrics = agent.update([_batch(np.random.default_rng(2))])
    assert "actor_bc_mse" not in metrics and np.isfinite(metrics["actor_loss"])
