"""End to end on the real MuJoCo env (tiny): 2 spawn workers, records beside each CSV, resume run by run,
tables/PNGs, and the CLI."""
import json
import os

import yaml

from simlauncher.experiments import cli
from simlauncher.experiments.analysis import export
from simlauncher.experiments.runner import is_done, run_suite
from simlauncher.experiments.suite import parse_suite

SMALL = dict(num_critics=4, critic_hidden=(32,), actor_hidden=(32,), gripper_hidden=(32,),
             offline_updates=3, actor_bc_init_steps=5)  # the warm start runs, small


def _suite_data(tmp_path, artifacts, steps=24, t2=True):
    return {"name": "tiny", "out_dir": str(tmp_path / "runs"), "results_dir": str(tmp_path / "results"), "workers": 2,
            "env_factory": "tests.experiments.tiny_env:make", "reset_s": 5.0,
            "train": {"steps": steps, "warmup_steps": 8, "batch_size": 16, "checkpoint_every": 12,
                      "buffer_capacity": 500, "agent_overrides": SMALL},
            "tasks": {"pick_place": artifacts},
            "groups": [{"name": "main", "methods": ["simlauncher", "rlpd"], "seeds": [0]}]
            + ([{"name": "t2", "methods": ["rlpd"], "variant": "sim", "inputs": {"real_demos": "sim_demos"}, "seeds": [0]}] if t2 else [])}


def test_suite_runs_in_parallel_records_and_resumes(tmp_path, artifacts):
    suite = parse_suite(_suite_data(tmp_path, artifacts, t2=False))
    logs = []
    results = run_suite(suite, log=logs.append)  # 2 spawn workers
    assert len(results) == 2 and all(r["ok"] for r in results), results
    assert all(is_done(r) for r in suite.runs)
    run = suite.runs[0]
    meta = json.loads(open(os.path.join(run.config.out_dir, "run.json")).read())
    assert meta["seed"] == 0 and meta["config"]["method"] == "simlauncher" and meta["git_commit"]
    assert {"platform", "cpu_count", "cpu", "torch_cpu_capability", "dnnl_max_cpu_isa", "torch"} <= set(meta["machine"])
    assert "finished_utc" in meta
    assert any("[2/2] done" in line for line in logs)
    assert run_suite(suite, log=logs.append) == [] and "2 already done" in logs[-1]  # nothing reruns

    # A larger budget reruns the selected runs, each resuming from its own checkpoint (updates keep
    # counting); a new group's run starts from scratch. workers=1 runs in this process (no spawn).
    before = json.loads(open(os.path.join(run.config.out_dir, "result.json")).read())
    longer = parse_suite(_suite_data(tmp_path, artifacts, steps=36))
    again = {r["run_id"]: r for r in run_suite(longer, workers=1, only=["simlauncher"], log=logs.append)}
    assert again["main/pick_place/simlauncher/seed0"]["env_steps"] == 36
    assert again["main/pick_place/simlauncher/seed0"]["updates"] == before["updates"] + 12
    run_suite(parse_suite(_suite_data(tmp_path, artifacts, steps=24)), workers=1, only=["t2"], log=logs.append)

    # Under the 36-step config only simlauncher is finished: it alone enters tables and curves; the
    # others (24 steps so far) are listed as unfinished, their CSVs still copied.
    out = export(longer)
    summary = open(out["summary"]).read()
    assert "Table I analog" in summary and "| main | pick_place | simlauncher |" in summary
    assert "| main | pick_place | rlpd |" not in summary and "main/pick_place/rlpd/seed0 (24 steps logged)" in summary
    assert "t2/pick_place/rlpd:sim/seed0" in summary
    assert [os.path.basename(p) for p in out["pngs"]] == ["main_pick_place.png"] and os.path.getsize(out["pngs"][0]) > 0
    assert os.path.isfile(tmp_path / "results/main/pick_place/simlauncher/seed0/episodes.csv")
    assert os.path.isfile(tmp_path / "results/main/pick_place/simlauncher/seed0/run.json")


def test_a_failing_run_is_reported_and_others_finish(tmp_path, artifacts):
    data = _suite_data(tmp_path, {**artifacts, "human_demos": str(tmp_path / "no_such_bags/*")}, steps=12)
    data["groups"] = [{"name": "main", "methods": ["rlpd", "bc"], "seeds": [0]}]
    suite = parse_suite(data)
    res = {r["run_id"]: r for r in run_suite(suite, workers=1, log=lambda _: None)}
    assert not res["main/pick_place/rlpd/seed0"]["ok"] and "no bag" in res["main/pick_place/rlpd/seed0"]["error"]
    assert res["main/pick_place/bc/seed0"]["ok"]
    assert os.path.isfile(tmp_path / "runs/main/pick_place/rlpd/seed0/error.json")


def test_cli_dry_run_and_errors(tmp_path, artifacts, capsys):
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(_suite_data(tmp_path, artifacts)))
    assert cli.main([str(path), "--dry-run"]) == 0
    assert "pending main/pick_place/simlauncher/seed0" in capsys.readouterr().out
    path.write_text("name: x\ngroups: [{name: g, methods: [sac]}]\n")
    assert cli.main([str(path)]) == 2 and "unknown method 'sac'" in capsys.readouterr().err
    assert cli.main([str(tmp_path / "missing.yaml")]) == 2
