"""Reading evaluation CSVs back, alone and pooled over seeds (the issue #9 probe tables and plots), and an actor
node's episodes as training rows."""
from pathlib import Path

import numpy as np
import pytest

from simlauncher.rl.train_log import (COLUMNS, EVAL_COLUMNS, eval_success, eval_success_over_seeds, first_full_success,
                                     write_csv_atomic)


def _evals(path, rates):
    rows = [dict(env_step=1000 * i, updates=1000 + 500 * i, trials=20, successes=round(20 * r), success_rate=r,
                 mean_length=80.0) for i, r in enumerate(rates)]
    return write_csv_atomic(path, EVAL_COLUMNS, rows)


def test_eval_success_reads_percent_by_env_step(tmp_path):
    assert eval_success(_evals(tmp_path / "evals.csv", [0.1, 0.75, 1.0])) == {0: 10.0, 1000: 75.0, 2000: 100.0}


def test_pooling_keeps_only_the_steps_every_seed_reached(tmp_path):
    done = _evals(tmp_path / "s0.csv", [0.5, 0.6, 0.7, 0.8])
    stopped = _evals(tmp_path / "s1.csv", [0.3, 0.4])
    steps, success = eval_success_over_seeds([done, stopped])
    assert steps == [0, 1000]
    assert success == [[50.0, 60.0], [30.0, 40.0]]


def test_pooling_runs_without_a_common_step_is_an_error_that_names_them(tmp_path):
    empty = tmp_path / "empty.csv"
    write_csv_atomic(empty, EVAL_COLUMNS, [])
    with pytest.raises(ValueError, match="share no evaluation step"):
        eval_success_over_seeds([_evals(tmp_path / "s0.csv", [0.5]), empty])
    with pytest.raises(ValueError, match="share no evaluation step"):
        eval_success_over_seeds([])


def test_first_full_success_is_the_earliest_step_at_100_percent_or_none():
    assert first_full_success({2000: 100.0, 0: 95.0, 1000: 100.0}) == 1000
    assert first_full_success({0: 95.0, 1000: 99.9}) is None


def test_actor_node_episodes_read_as_training_rows(tmp_path):
    """The CSV the actor node writes (its own writer, not a copy of its format) reads back in the training columns."""
    from actor_node.config import ActorConfig
    from actor_node.core import ActorCore
    from actor_node.observation import Observation
    from simlauncher.rl.train_log import read_actor_episodes
    from simlauncher.task_spec import get_task

    class Policy:
        version = -1

        def load_weights(self, arrays, meta):
            self.version = meta["version"]

        def act(self, obs, mode):
            return np.zeros(4, np.float32), "bc"

    img = np.zeros((8, 8, 3), np.uint8)
    obs = lambda k, ok=False: Observation(1000 + k, {"front": img, "side": img}, np.zeros(4, np.float32), ok, k)  # noqa: E731
    core = ActorCore(ActorConfig(bc_policy="unused", run_dir=str(tmp_path), record=False,
                                  max_episode_steps=3), get_task("pick_place"), Policy())
    core.offer_weights({}, {"version": 0})
    for ok in (True, False):   # a success at step 3, then a time-out at step 3
        core.start_episode(obs(0))
        for k in range(1, 4):
            core.on_observation(obs(k, ok and k == 3))
    rows = read_actor_episodes(tmp_path / "episodes.csv")
    assert [r["env_step"] for r in rows] == [3, 6] and [r["success"] for r in rows] == [1, 0]
    assert rows[-1]["success_rate"] == 0.5 and rows[-1]["mean_length"] == 3.0 and rows[0]["bc_frac"] == 1.0
    with pytest.raises(ValueError, match="not an actor episodes.csv"):
        read_actor_episodes(Path(write_csv_atomic(tmp_path / "train.csv", COLUMNS, [{"episode": 0}])))
