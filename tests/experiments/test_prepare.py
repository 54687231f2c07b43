"""A suite's `prepare:` steps: they build missing inputs before any run, are skipped where the inputs exist, and a
step that fails or makes nothing stops the suite with its log, before any run starts."""
import os
from pathlib import Path

import pytest
import yaml

from simlauncher.experiments import cli
from simlauncher.experiments.prepare import PrepareError, missing_inputs, run_prepare
from simlauncher.experiments.suite import SuiteError, parse_suite

SMALL = dict(num_critics=4, critic_hidden=(32,), actor_hidden=(32,), gripper_hidden=(32,),
             offline_updates=3, actor_bc_init_steps=5)


def _moved(artifacts: dict, dest: Path) -> tuple[dict, str]:
    """The fixture's artifacts as they would be after a command copies their folder to ``dest``, and that command."""
    src = Path(artifacts["sim_bc"]).parent
    moved = {k: str(dest / Path(v).relative_to(src)) for k, v in artifacts.items()}
    return moved, f"mkdir -p {dest.parent} && cp -r {src} {dest} && echo copied the inputs"


def _suite(tmp_path, tasks_art: dict, prepare: list, methods=("bc",)) -> dict:
    return {"name": "prep", "out_dir": str(tmp_path / "runs"), "results_dir": str(tmp_path / "results"),
            "workers": 1, "env_factory": "tests.experiments.tiny_env:make",
            "train": {"steps": 12, "warmup_steps": 8, "batch_size": 16, "checkpoint_every": 12,
                      "buffer_capacity": 500, "agent_overrides": SMALL},
            "tasks": {"pick_place": tasks_art}, "prepare": prepare,
            "groups": [{"name": "main", "methods": list(methods), "seeds": [0]}]}


def test_missing_inputs_are_built_once_then_the_suite_trains(tmp_path, artifacts, capsys):
    art, cmd = _moved(artifacts, tmp_path / "made" / "inputs")
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(_suite(tmp_path, art, [{"task": "pick_place", "provides": ["sim_bc"], "run": cmd}])))
    assert cli.main([str(path), "--dry-run"]) == 0
    assert "pending prepare [pick_place: sim_bc]" in capsys.readouterr().out

    assert cli.main([str(path), "--prepare-only"]) == 0
    out = capsys.readouterr().out
    assert "sim_bc missing; running" in out and "copied the inputs" in out  # the command's own output is shown
    assert os.path.isfile(art["sim_bc"]) and not (tmp_path / "runs/main").exists()

    assert cli.main([str(path)]) == 0
    assert "present, skipped" in capsys.readouterr().out
    assert os.path.isfile(tmp_path / "runs/main/pick_place/bc/seed0/result.json")
    assert "copied the inputs" in (tmp_path / "runs/prepare/00_pick_place.log").read_text()

    assert cli.main([str(path)]) == 0  # a rerun finds the inputs and the run, and builds nothing again
    out = capsys.readouterr().out
    assert "present, skipped" in out and "1 already done" in out


def test_a_failing_step_stops_the_suite_before_any_run(tmp_path, artifacts, capsys):
    art, _ = _moved(artifacts, tmp_path / "made" / "inputs")
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(_suite(tmp_path, art, [{"task": "pick_place", "provides": ["sim_bc"],
                                                           "run": "echo no GPU here >&2; exit 3"}])))
    assert cli.main([str(path)]) == 2
    err = capsys.readouterr().err
    assert "exited with 3" in err and "00_pick_place.log" in err
    assert "no GPU here" in (tmp_path / "runs/prepare/00_pick_place.log").read_text()  # stderr is logged too
    assert not (tmp_path / "runs/main").exists()


def test_a_step_that_makes_nothing_names_what_it_left_missing(tmp_path, artifacts):
    art, _ = _moved(artifacts, tmp_path / "made" / "inputs")
    suite = parse_suite(_suite(tmp_path, art, [{"task": "pick_place", "provides": ["sim_bc", "human_demos"],
                                                "run": "true"}]))
    with pytest.raises(PrepareError, match=r"did not make sim_bc \(.*bc.rec\); human_demos"):
        run_prepare(suite, list(suite.runs), log=lambda _: None)


def test_steps_run_in_order_and_only_where_their_inputs_are_missing(tmp_path, artifacts):
    art, _ = _moved(artifacts, tmp_path / "made" / "inputs")
    art = {**art, "sim_bc": artifacts["sim_bc"]}  # present already
    steps = [{"task": "pick_place", "provides": ["sim_bc"], "run": "first"},
             {"task": "pick_place", "provides": ["real_demos", "human_demos"], "run": "second"}]
    suite = parse_suite(_suite(tmp_path, art, steps))
    ran = []

    def execute(cmd, log_path):  # stands in for bash: makes what the second step provides
        ran.append(cmd)
        for key in ("real_demos", "human_demos"):
            Path(art[key].replace("*", "0")).mkdir(parents=True)
        return 0

    assert [s.run for s in run_prepare(suite, list(suite.runs), log=lambda _: None, execute=execute)] == ["second"]
    assert ran == ["second"]


def test_without_prepare_missing_inputs_are_listed_with_their_maker(tmp_path, artifacts, capsys):
    art, cmd = _moved(artifacts, tmp_path / "made" / "inputs")
    data = _suite(tmp_path, art, [{"task": "pick_place", "provides": ["sim_bc"], "run": cmd}], methods=("bc", "rlpd"))
    lines = missing_inputs(parse_suite(data), list(parse_suite(data).runs))
    assert any(line.startswith("bc ") and "made by the prepare step `mkdir" in line for line in lines)
    assert any(line.startswith("real_demos ") and "no prepare step makes it" in line for line in lines)
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    assert cli.main([str(path), "--no-prepare"]) == 2
    assert "no run was started" in capsys.readouterr().err and not (tmp_path / "runs").exists()


@pytest.mark.parametrize("prepare, match", [
    ({"task": "pick_place", "provides": ["sim_bc"]}, "exactly the keys task, provides and run"),
    ({"task": "dex_grasp", "provides": ["sim_bc"], "run": "x"}, r"prepare\[0\].task: 'dex_grasp' has no entry"),
    ({"task": "pick_place", "provides": ["sim_bcc"], "run": "x"}, r"\['sim_bcc'\] are not artifacts of tasks.pick_place"),
    ({"task": "pick_place", "provides": [], "run": "x"}, "non-empty list"),
    ({"task": "pick_place", "provides": ["sim_bc"], "run": " "}, "expected a shell command"),
])
def test_malformed_prepare_steps_are_refused(tmp_path, artifacts, prepare, match):
    with pytest.raises(SuiteError, match=match):
        parse_suite(_suite(tmp_path, artifacts, [prepare]))
