"""`make demo`'s job end to end at a tiny size: every stage runs its real processes (D_sim collection and
rendering, the collect stack and the RL stack over DDS, both evaluations), writes its results, and a rerun
skips every finished stage."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from msgs_py.bag_io import find_bags

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
# the shipped launch BC (95 % alone), so that the collect stage finds its one success within a few episodes
TINY = ["--sim-demos", "2", "--real-rollouts", "1", "--rl-steps", "40", "--eval-trials", "1",
        "--learner-param", "offline_updates=5", "--learner-param", "actor_bc_init_steps=5",
        "--learner-param", "warmup_steps=20"]


def _demo(run: Path, *extra: str) -> str:
    proc = subprocess.run([sys.executable, "-m", "simlauncher.cli", "demo", "--run-dir", str(run), *TINY, *extra],
                          cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc.stdout


def test_demo_runs_every_stage_writes_results_and_resumes(tmp_path):
    run = tmp_path / "demo"
    _demo(run)
    res = json.loads((run / "results.json").read_text())
    assert res["rl_env_steps"] >= 40 and res["rl_episodes"] >= 1 and res["dreal_rollouts"] >= 1
    assert {"eval_bc_success", "eval_agent_success"} <= set(res)
    agent = json.loads((run / "eval_agent.json").read_text())
    assert agent["agent_overrides"] == "gripper_epsilon=0.1,proposal_margin=0.02"  # the recipe's, from the stack
    assert agent["env_steps"] == res["rl_env_steps"] and agent["trials"] == 1
    assert len(find_bags([run / "artifacts" / "pick_place" / "sim_demos"])) == 2
    assert len(find_bags([run / "artifacts" / "pick_place" / "real_demos" / "bags"])) == 1
    assert len(find_bags([run / "rl" / "actor" / "bags"])) == res["rl_episodes"]
    assert (run / "learning_curve.png").stat().st_size > 0

    again = _demo(run)
    assert again.count("skipping") == 4 and "evaluation:" not in again  # D_sim, BC, D_real, RL; evaluations kept
    assert json.loads((run / "results.json").read_text()) == res


def test_demo_refuses_an_unknown_learner_parameter(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "simlauncher.cli", "demo", "--run-dir", str(tmp_path),
                           "--learner-param", "ofline_updates=0"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode != 0 and "ofline_updates" in proc.stderr and "offline_updates" in proc.stderr
