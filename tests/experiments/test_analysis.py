"""Curve maths: step-function resampling, robot clock, seed statistics, the Table I threshold step."""
import math

import numpy as np

from simlauncher.experiments.analysis import on_grid, robot_seconds, seed_stats, threshold_step


def _rows(steps, rates, length=10):
    return [{"episode": i, "env_step": s, "success_rate": r, "mean_length": length} for i, (s, r) in enumerate(zip(steps, rates))]


def test_on_grid_is_a_step_function_with_nan_before_the_first_episode():
    g = on_grid(np.array([10.0, 20.0]), [0.5, 1.0], np.array([0, 9, 10, 15, 20, 99]))
    assert math.isnan(g[0]) and math.isnan(g[1]) and list(g[2:]) == [0.5, 0.5, 1.0, 1.0]


def test_robot_clock_counts_control_steps_and_resets():
    t = robot_seconds(_rows([100, 250], [0, 0]), control_hz=10.0, reset_s=5.0)
    assert list(t) == [15.0, 35.0]  # 10 s of steps + 1 reset, 25 s of steps + 2 resets


def test_seed_stats_mean_std_and_counts():
    per = {0: _rows([10, 20], [0.0, 1.0]), 1: _rows([15, 30], [0.5, 0.5])}
    m, s, n = seed_stats(per, np.array([12.0, 20.0, 30.0]), "success_rate")
    assert list(n) == [1, 2, 2] and m[0] == 0.0 and m[1] == 0.75 and abs(s[1] - 0.25) < 1e-12


def test_threshold_step_needs_every_seed():
    per = {0: _rows([10, 20, 30], [0.5, 1.0, 1.0]), 1: _rows([10, 25, 30], [0.0, 0.5, 1.0])}
    hit, best, at = threshold_step(per, 1.0, min_episodes=1)
    assert hit == 30.0 and best == 1.0 and at == 30.0


def test_threshold_step_waits_for_a_full_window_of_episodes():
    per = {0: _rows([10, 20, 30], [1.0, 1.0, 0.5])}  # 100 % after 1 and 2 episodes, then 50 %
    assert threshold_step(per, 1.0, min_episodes=3) == (None, 0.5, 30.0)
    assert threshold_step(per, 1.0, min_episodes=1)[0] == 10.0
    hit, best, at = threshold_step({0: _rows([10, 20], [0.2, 0.4])}, 1.0, min_episodes=1)
    assert hit is None and best == 0.4 and at == 20.0


def _evals(steps, rates):
    return [{"env_step": s, "trials": 20, "success_rate": r} for s, r in zip(steps, rates)]


def test_table_one_on_evaluation_trials_takes_the_first_checkpoint_at_100_percent():
    from simlauncher.experiments.analysis import eval_table, table_one

    evals = {("main", "pick_place", "simlauncher"): {0: _evals([0, 500, 1000], [0.5, 1.0, 1.0]),
                                                     1: _evals([0, 500, 1000], [0.4, 0.9, 1.0])},
             ("main", "pick_place", "ibrl"): {0: _evals([0, 500, 1000], [0.3, 0.6, 0.8]),
                                              1: _evals([0, 500, 1000], [0.3, 0.6, 0.6])}}
    table = table_one(evals, "main", evals=True)  # no 'episode' column needed: each row is already 20 trials
    assert "| pick_place | 1000 | 100 ± 0 % (n=2) | 70 ± 10 % (n=2) |" in table
    per_step = eval_table(evals, "main")
    assert "| 500 | 95 ± 5 % (n=2) | 60 ± 0 % (n=2) |" in per_step


def test_evaluation_curves_are_drawn_per_group_and_task(tmp_path):
    from simlauncher.experiments.analysis import plot_evals

    evals = {("main", "pick_place", "simlauncher"): {0: _evals([0, 500], [0.5, 1.0]), 1: _evals([0, 500], [0.4, 0.9])}}
    png = plot_evals(evals, "main", "pick_place", tmp_path / "e.png")
    assert png.is_file() and png.stat().st_size > 1000
    assert plot_evals(evals, "main", "dex_grasp", tmp_path / "none.png") is None
