"""Action proposal probabilities and β schedule."""
import math

import numpy as np
import pytest
import torch

from simlauncher.rl.agent import Agent
from simlauncher.nn.heads import BCHead, BCPolicy, gripper_index
from simlauncher.rl.config import AgentConfig, BetaConfig
from simlauncher.rl.proposal import ActionProposal, BetaSchedule, proposal_probs
from simlauncher.rl.toy import toy_task


def test_probs_match_hand_softmax():
    q, beta = np.array([0.30, 0.32]), 50.0
    e_rl, e_bc = math.exp(50 * 0.30), math.exp(50 * 0.32)
    p = proposal_probs(q, beta)
    assert np.allclose(p, [e_rl / (e_rl + e_bc), e_bc / (e_rl + e_bc)])
    assert np.allclose(proposal_probs(np.array([1000.0, 1001.0]), 10.0), [1 / (1 + math.e ** 10), 1 - 1 / (1 + math.e ** 10)])


def test_infinite_beta_is_argmax():
    assert proposal_probs(np.array([0.1, 0.2]), math.inf).tolist() == [0.0, 1.0]
    assert proposal_probs(np.array([0.2, 0.2]), math.inf).tolist() == [1.0, 0.0]


def test_beta_schedule_end_points():
    for kind in ("inverse_linear", "exponential"):
        s = BetaSchedule(BetaConfig(beta0=50.0, anneal_steps=1000, kind=kind))
        assert s(0) == 50.0
        assert s(999) > s(500) > s(1) > 50.0
        assert math.isinf(s(1000)) and math.isinf(s(10**9))
    assert BetaSchedule(BetaConfig(beta0=10.0, anneal_steps=100, kind="inverse_linear"))(50) == 20.0
    assert BetaSchedule(BetaConfig(beta0=7.0, kind="constant"))(10**9) == 7.0


def test_action_proposal_uses_agent_q_and_reports_source():
    task = toy_task(gripper=True)
    bc = BCPolicy(BCHead(3, task, hidden=(16,)))
    agent = Agent(AgentConfig(num_critics=4, critic_hidden=(16,), actor_hidden=(16,), gripper_hidden=(16,)), task, 3, bc)
    prop = ActionProposal(agent, bc, BetaSchedule(BetaConfig(beta0=50.0, anneal_steps=100)), seed=0)
    s = np.array([0.3, -0.2, 0.0], dtype=np.float32)
    agent.num_updates = 1  # the critic has been trained at least once: proposals are scored by Q
    res = prop.propose(s, env_step=0)
    a_rl = agent.act(s, deterministic=True)
    a_bc = bc.act(s[None])[0]
    st = torch.as_tensor(s)[None]
    q = agent.q_value(torch.cat([st, st]), torch.as_tensor(np.stack([a_rl, a_bc]))).double().numpy()
    det = prop.propose(s, env_step=0, deterministic=True)
    assert np.allclose(det.q, q, atol=1e-6)
    assert det.probs.tolist() in ([1.0, 0.0], [0.0, 1.0])
    assert res.source in ("rl", "bc") and math.isclose(res.probs.sum(), 1.0)
    expected = a_rl if det.source == "rl" else a_bc
    assert np.allclose(det.action, expected)
    assert res.action.shape == (3,) and res.action[2] in (-1.0, 0.0, 1.0)


def test_untrained_critic_lets_the_pretrained_policy_act():
    task = toy_task(gripper=True)
    bc = BCPolicy(BCHead(3, task, hidden=(16,)))
    agent = Agent(AgentConfig(num_critics=4, critic_hidden=(16,), actor_hidden=(16,), gripper_hidden=(16,)), task, 3, bc)
    prop = ActionProposal(agent, bc, BetaSchedule(BetaConfig(beta0=50.0, anneal_steps=100)), seed=0)
    s = np.array([0.3, -0.2, 0.0], dtype=np.float32)
    res = prop.propose(s, env_step=0)
    assert agent.num_updates == 0 and res.source == "bc" and res.probs.tolist() == [0.0, 1.0]
    assert np.allclose(res.action, bc.act(s[None])[0])


def test_single_pass_scoring_matches_act_plus_q_value():
    task = toy_task(gripper=True)
    bc = BCPolicy(BCHead(3, task, hidden=(16,)))
    agent = Agent(AgentConfig(num_critics=4, critic_hidden=(16,), actor_hidden=(16,), gripper_hidden=(16,)), task, 3, bc)
    s = torch.randn(1, 3)
    a_bc = bc.act_tensor(s)
    a_rl, q = agent.act_and_score(s, a_bc, deterministic=True)
    assert torch.equal(a_rl, agent.act_tensor(s, True))
    assert torch.allclose(q, agent.q_value(torch.cat([s, s]), torch.cat([a_rl, a_bc])), atol=1e-6)


def test_min_advantage_takes_the_rl_action_only_where_every_critic_prefers_it():
    agent = Agent(AgentConfig(num_critics=2, critic_hidden=(16,), actor_hidden=(16,), proposal_q="min_advantage",
                              bootstrap_proposal=False), toy_task(gripper=False), 3)
    # member 1 prefers a_rl by 0.10, member 2 prefers a_bc by 0.02: a per-candidate min picks a_rl (0.36 > 0.30)
    split = torch.tensor([[0.40, 0.30], [0.36, 0.38]])
    assert proposal_probs(split.min(0).values.numpy(), math.inf).tolist() == [1.0, 0.0]
    score = agent._score(split)
    assert torch.allclose(score, torch.tensor([0.34 - 0.02, 0.34])) and score[0] < score[1]
    agreed = torch.tensor([[0.40, 0.30], [0.39, 0.38]])
    assert torch.allclose(agent._score(agreed)[0] - agent._score(agreed)[1], torch.tensor(0.01))


def test_min_advantage_scores_the_pair_from_both_critics():
    task = toy_task(gripper=True)
    bc = BCPolicy(BCHead(3, task, hidden=(16,)))
    cfg = AgentConfig(num_critics=4, critic_hidden=(16,), actor_hidden=(16,), gripper_hidden=(16,), proposal_q="min_advantage")
    agent = Agent(cfg, task, 3, bc)
    s = torch.randn(1, 3)
    a_bc = bc.act_tensor(s)
    a_rl, q = agent.act_and_score(s, a_bc, deterministic=True)
    with torch.no_grad():
        qc = agent.critic(torch.cat([s, s]), torch.cat([a_rl, a_bc])[:, :2])  # [E, 2]
        qg = agent.grip(s)[:, 0][:, gripper_index(torch.cat([a_rl, a_bc])[:, 2])]  # [E, 2]
    adv = 0.5 * ((qc[:, 0] - qc[:, 1]).min() + (qg[:, 0] - qg[:, 1]).min())
    assert torch.allclose(q[0] - q[1], adv, atol=1e-6)
    assert torch.allclose(q[1], 0.5 * (qc[:, 1].mean() + qg[:, 1].mean()), atol=1e-6)
    with pytest.raises(ValueError, match="act_and_score"):
        agent.q_value(s, a_bc)


def test_train_cli_help_lists_options(capsys):
    import pytest

    from simlauncher.rl import train_cli

    with pytest.raises(SystemExit) as e:
        train_cli.main(["--help"])
    out = capsys.readouterr().out
    assert e.value.code == 0 and "--sim-demos" in out and "--bc" in out and "--method" in out


def test_a_margin_hands_near_ties_to_the_bc_action_and_keeps_clear_wins_for_rl():
    """``proposal_margin``: the RL action is taken only where it beats a_bc by more than the margin."""
    task = toy_task(gripper=True)
    bc = BCPolicy(BCHead(3, task, hidden=(16,)))
    s = np.array([0.3, -0.2, 0.0], dtype=np.float32)
    picks = {}
    for margin in (0.0, 10.0, -10.0):
        agent = Agent(AgentConfig(num_critics=4, critic_hidden=(16,), actor_hidden=(16,), gripper_hidden=(16,),
                                  proposal_margin=margin), task, 3, bc, seed=0)
        agent.num_updates = 1
        prop = ActionProposal(agent, bc, BetaSchedule(BetaConfig(beta0=50.0, anneal_steps=100)), seed=0)
        res = prop.propose(s, env_step=0, deterministic=True)
        picks[margin] = (res.source, res.q)
    q = picks[0.0][1]
    assert picks[0.0][0] == ("rl" if q[0] >= q[1] else "bc")  # 0: plain argmax, IBRL's rule
    assert picks[10.0][0] == "bc" and picks[-10.0][0] == "rl"  # |Q| ≪ 10 for an untrained critic
    assert np.array_equal(picks[10.0][1], q)  # the reported Q values are the critics', not shifted
