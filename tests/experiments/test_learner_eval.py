"""Evaluation trials of a learner node's checkpoint: the policy built from it acts as the trained agent does,
on the in-process evaluation scenes; a missing checkpoint is a clear error."""
import json

import numpy as np
import pytest

from actor_node.observation import Observation
from learner_node.config import LearnerConfig
from learner_node.service import LearnerService
from simlauncher.experiments.cli import main as experiment_main
from simlauncher.experiments.learner_eval import LearnerEvalConfig, evaluate_learner, learner_policy
from simlauncher.rl.proposal import ActionProposal, BetaSchedule

OVERRIDES = "proposal_margin=0.02,gripper_epsilon=0.1"


@pytest.fixture(scope="module")
def learner(artifacts, tmp_path_factory):
    """A learner after its (small) warm start, checkpointed as the node does at shutdown."""
    run_dir = tmp_path_factory.mktemp("learner")
    cfg = LearnerConfig(bc_policy=artifacts["sim_bc"], sim_demos=[artifacts["sim_demos"]],
                        real_demos=[artifacts["real_demos"]], run_dir=str(run_dir), offline_updates=3,
                        actor_bc_init_steps=3, agent_overrides=OVERRIDES, seed=4)
    svc = LearnerService(cfg, log=lambda *_: None)
    svc.checkpoint()
    return svc, run_dir


def test_policy_from_the_checkpoint_acts_as_the_learners_agent(learner):
    svc, run_dir = learner
    policy, state = learner_policy(run_dir)
    assert state["config"]["agent_overrides"] == OVERRIDES and policy.agent.num_updates == svc.agent.num_updates > 0
    expected = ActionProposal(svc.agent, svc.bc, BetaSchedule(svc.agent_cfg.beta))
    rng = np.random.default_rng(0)
    for _ in range(5):
        images = {c: rng.integers(0, 255, (32, 32, 3), dtype=np.uint8) for c in svc.task.cameras}
        proprio = rng.normal(size=svc.task.proprio_dim).astype(np.float32)
        state_vec = svc.extractor.obs_to_state({"images": images, "proprio": proprio})
        want = expected.propose(state_vec, svc.env_steps, deterministic=True).action
        got = policy.act(Observation(0, images, proprio, False, 0), "eval")[0]
        np.testing.assert_allclose(got, want, atol=1e-6)


def test_eval_learner_runs_the_evaluation_scenes_and_writes_its_summary(learner, tmp_path):
    _, run_dir = learner
    cfg = LearnerEvalConfig(learner=str(run_dir), trials=2, env_factory="tests.experiments.tiny_env:make")
    first = evaluate_learner(cfg, progress=False)
    assert first["trials"] == 2 and first["method"] == "simlauncher" and first["agent_overrides"] == OVERRIDES
    assert first["mean_length"] > 0 and 0 <= first["success_rate"] <= 1
    out = tmp_path / "eval.json"
    assert experiment_main(["eval-learner", "--learner", str(run_dir), "--trials", "2",
                            "--env-factory", "tests.experiments.tiny_env:make", "--out", str(out)]) == 0
    again = json.loads(out.read_text())
    assert {k: again[k] for k in ("successes", "mean_length")} == {k: first[k] for k in ("successes", "mean_length")}


def test_a_run_dir_without_checkpoint_is_a_clear_error(tmp_path, capsys):
    with pytest.raises(FileNotFoundError, match="no learner checkpoint"):
        learner_policy(tmp_path)
    assert experiment_main(["eval-learner", "--learner", str(tmp_path)]) == 2
    assert "no learner checkpoint" in capsys.readouterr().err
