"""Reading evaluation CSVs back, alone and pooled over seeds (the issue #9 probe tables and plots)."""
import pytest

from simlauncher.rl.train_log import (EVAL_COLUMNS, eval_success, eval_success_over_seeds, first_full_success,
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
