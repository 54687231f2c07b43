"""Evaluation trials: one episode loop, scenes fixed by the base seed, per-trial outcomes on request."""
import numpy as np

from simlauncher.rl.evaluation import run_trials
from tests.experiments.tiny_env import EP_LEN, make


def test_trials_repeat_on_their_scenes_and_report_each_outcome_in_order():
    env = make("pick_place", render=False, seed=0)
    still = lambda obs: np.zeros(4, np.float32)  # noqa: E731 — never grasps: every trial times out
    try:
        res = run_trials(env, still, 3, base=5000, per_trial=True)
        plain = run_trials(env, still, 3, base=5000)
    finally:
        env.close()
    assert res["per_trial"] == [0, 0, 0] and res["successes"] == 0 and res["mean_length"] == EP_LEN
    assert "per_trial" not in plain and {k: v for k, v in res.items() if k != "per_trial"} == plain
