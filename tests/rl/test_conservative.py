"""CQL(H) / Cal-QL penalties: the maths by hand, the calibration floor, and what it does to a critic."""
import math

import numpy as np
import pytest
import torch

from simlauncher.rl import conservative
from simlauncher.rl.agent import Agent
from simlauncher.rl.config import AgentConfig
from simlauncher.rl.methods import method_config
from simlauncher.task_spec import get_task


def test_continuous_penalty_is_importance_weighted_logsumexp_minus_data_q():
    q_data = torch.tensor([[0.5]])
    q_rand, q_pi = torch.tensor([[[0.1, 0.2]]]), torch.tensor([[[0.4, 0.3]]])
    log_pi = torch.tensor([[1.0, -0.5]])
    got = conservative.continuous_penalty(q_data, q_rand, q_pi, log_pi, act_dim=3)
    d = 3 * math.log(2.0)  # −log of the uniform density on [-1, 1]^3
    want = math.log(math.exp(0.1 + d) + math.exp(0.2 + d) + math.exp(0.4 - 1.0) + math.exp(0.3 + 0.5)) - 0.5
    assert got.shape == (1,) and got.item() == pytest.approx(want, rel=1e-6)


def test_calibration_floors_policy_samples_at_the_mc_return_only_where_known():
    q_pi = torch.tensor([[[0.1, 0.9], [0.1, 0.9]]], requires_grad=True)
    mc = torch.tensor([0.5, -math.inf])  # row 0: a terminated episode with G = 0.5; row 1: unknown
    floored = conservative.calibrate(q_pi, mc)
    assert torch.allclose(floored, torch.tensor([[[0.5, 0.9], [0.1, 0.9]]]))
    floored.sum().backward()
    # below the floor the penalty no longer pushes Q(s, a_π) down (Cal-QL); above it and unknown rows it does
    assert q_pi.grad.tolist() == [[[0.0, 1.0], [1.0, 1.0]]]


def test_discrete_penalty_raises_the_taken_command_and_lowers_the_others():
    q_all = torch.zeros(2, 1, 3, requires_grad=True)
    pen = conservative.discrete_penalty(q_all, q_all[:, :, 2])  # the stored command: index 2
    assert pen.shape == (2,) and pen[0].item() == pytest.approx(math.log(3.0))
    pen.sum().backward()
    g = q_all.grad[0, 0]
    assert g[2] < 0 < g[0] and g[0] == pytest.approx(g[1])  # descent raises Q(s, 2), lowers Q(s, 0) and Q(s, 1)


def test_negative_weight_is_refused():
    with pytest.raises(ValueError, match="cql_weight"):
        AgentConfig(cql_weight=-1.0)
    with pytest.raises(ValueError, match="gripper_cql_weight"):
        AgentConfig(gripper_cql_weight=-0.1)


def _fixed_data(n=64, d=6, seed=0):
    """Every state's stored action is a fixed a* (+ gripper 'close'); reward 1, terminal: Q(s, a*) = 1."""
    rng = np.random.default_rng(seed)
    a_star = np.array([0.5, -0.5, 0.2, 1.0], np.float32)
    return dict(state=rng.standard_normal((n, d)).astype(np.float32), action=np.tile(a_star, (n, 1)),
                reward=np.ones(n, np.float32), terminated=np.ones(n, bool), truncated=np.zeros(n, bool),
                next_state=rng.standard_normal((n, d)).astype(np.float32)), a_star


def _action_gap(cql_weight: float, **agent) -> tuple[float, float]:
    """Train on the fixed data; return Q(s, a*) − mean Q(s, uniform a), for the continuous and gripper critics."""
    task = get_task("pick_place")
    cfg, _ = method_config("rlpd", task, num_critics=2, critic_hidden=(64, 64), actor_hidden=(32,),
                           gripper_hidden=(32,), cql_weight=cql_weight, actor_update_after=10_000, **agent)
    batch, a_star = _fixed_data()
    agent = Agent(cfg, task, 6, seed=0)
    agent.actor_update_after = 10_000  # RLPD has no BC warm start; keep the actor still, only critics differ
    for _ in range(300):
        agent.update([batch])
    s = torch.as_tensor(batch["state"])
    with torch.no_grad():
        q_star = agent.critic(s, torch.as_tensor(a_star[:3]).expand(len(s), 3)).mean()
        a_rand = torch.rand(len(s) * 8, 3, generator=torch.Generator().manual_seed(1)) * 2 - 1
        q_rand = agent.critic(s.repeat_interleave(8, 0), a_rand).mean()
        g = agent.grip(s).mean(0)  # [B, 3]; stored command +1.0 ('open') = index 2
        grip_gap = (g[:, 2] - g[:, :2].mean(1)).mean()
    return (q_star - q_rand).item(), grip_gap.item()


def test_cql_makes_the_critics_rank_the_stored_action_above_others():
    plain_gap, plain_grip = _action_gap(0.0)
    cql_gap, cql_grip = _action_gap(0.5)
    # Without the penalty nothing constrains Q off the stored action (it extrapolates ~flat); with it the
    # stored action is clearly the maximum, in both the continuous and the gripper critic.
    assert cql_gap > plain_gap + 0.2 and cql_gap > 0.3
    assert cql_grip > plain_grip + 0.2 and cql_grip > 0.3


def test_gripper_cql_weight_makes_only_the_gripper_critic_conservative():
    plain_gap, plain_grip = _action_gap(0.0)
    gap, grip = _action_gap(0.0, gripper_cql_weight=0.5)
    # the continuous critics train exactly as without a penalty; the gripper critic now ranks the stored command first
    assert gap == pytest.approx(plain_gap, abs=1e-6)
    assert grip > plain_grip + 0.2 and grip > 0.3
    # and it overrides cql_weight for the gripper critic: 0 switches the gripper penalty off under cql_weight 0.5
    _, grip_off = _action_gap(0.5, gripper_cql_weight=0.0)
    assert grip_off == pytest.approx(plain_grip, abs=1e-6)
