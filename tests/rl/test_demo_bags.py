"""Demo bags for D_sim / D_real: read the same way by the learner node and the training loop, with a warning
where a buffer meant for successes holds failed episodes."""
from simlauncher.rl.demo_bags import read_demo_episodes
from simlauncher.task_spec import get_task
from simlauncher.testing.artifacts import record_random_bags

TASK = get_task("pick_place")


def test_failed_episodes_are_read_and_named_to_the_caller_that_expects_successes(tmp_path):
    record_random_bags(tmp_path / "real" / "bags", 2, seed=0, success=True)
    record_random_bags(tmp_path / "real" / "bags_failed", 1, seed=1, success=False)
    warnings = []
    eps = read_demo_episodes([str(tmp_path / "real")], TASK, "real", warnings.append)  # the folder: both subfolders
    assert len(eps) == 3 and sum(e.success for e in eps) == 2
    assert len(warnings) == 1 and "D_real holds 1 failed episodes of 3" in warnings[0] and "bags/" in warnings[0]
    assert len(read_demo_episodes([str(tmp_path / "real" / "bags")], TASK, "real", warnings.append)) == 2
    assert len(warnings) == 1  # successes only: nothing to say
    assert len(read_demo_episodes([str(tmp_path / "real")], TASK, "sim")) == 3  # no warn given: a hybrid set


def test_no_patterns_give_no_episodes():
    assert read_demo_episodes([], TASK, "real", warn=lambda m: None) == []
