"""The system bench's arithmetic (actor_node/bench_system.py): period error, in-episode filtering, outliers."""
import numpy as np

from actor_node.bench_system import _results


def _run(late_at: int, late_ms: float, n: int = 300, reset_every: int = 150):
    stamps = np.arange(n, dtype=np.int64) * 100_000_000  # 10 Hz observation stamps (ns)
    arrivals = stamps + 25_000_000  # each command 25 ms after its observation
    arrivals[late_at] += int(late_ms * 1e6)
    lat = (arrivals - stamps) / 1e6
    resets = np.zeros(n, bool)
    resets[::reset_every] = True
    return _results(arrivals, lat, stamps, resets, {}, 0.0)


def test_one_late_command_shows_as_two_outlier_intervals_at_its_episode_step():
    res = _run(late_at=160, late_ms=12.0)
    assert [o["interval"] for o in res["outliers"]] == [159, 160]
    assert [o["episode_step"] for o in res["outliers"]] == [10, 11]
    assert res["outliers"][0]["latency_ms"] == 37.0 and res["outliers"][0]["error_ms"] == 12.0
    assert res["period_error_ms_p50"] == 0.0


def test_an_on_time_run_has_no_outliers_and_zero_in_episode_error():
    res = _run(late_at=0, late_ms=0.0)
    assert res["outliers"] == [] and res["period_error_in_episode_ms_p99"] == 0.0
