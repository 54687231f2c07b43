"""The shipped stacks carry each task's recipe, and `make demo`'s pieces that run without ROS: its stages refuse
mixed inputs, its results come from the actor's CSVs and the evaluation JSONs (stacks run in tests/system)."""
import csv
import json
from argparse import Namespace
from pathlib import Path

import pytest
import yaml

from simlauncher import demo

ROOT = Path(__file__).resolve().parents[2]
PATHS = {"bc_policy", "sim_demos", "real_demos", "run_dir", "max_env_steps", "max_episodes"}


def _node_params(stack: str) -> dict[str, dict]:
    data = yaml.safe_load((ROOT / "configs" / "stacks" / stack).read_text())
    return {n["name"]: {k: v for k, v in n.get("params", {}).items() if k not in PATHS} for n in data["nodes"]}


def test_demo_stack_is_the_recipe_stack_but_for_paths_and_budget():
    assert _node_params("pick_place_sim.yaml") == _node_params("pick_place_recipe_sim.yaml")
    learner = _node_params("pick_place_sim.yaml")["learner"]
    assert learner["agent_overrides"] == _node_params("pick_place_sim.yaml")["actor"]["agent_overrides"]


@pytest.mark.parametrize("hardware, recipe", [("pick_place_franka.yaml", "pick_place_recipe_sim.yaml"),
                                              ("dex_grasp_franka_leap.yaml", "dex_grasp_recipe_sim.yaml")])
def test_hardware_stacks_train_with_the_recipe_agent_settings(hardware, recipe):
    agent = ("agent_overrides", "warmup_steps", "utd", "seed", "method")
    hw, sim = _node_params(hardware), _node_params(recipe)
    for node in ("learner", "actor"):
        assert {k: hw[node].get(k) for k in agent} == {k: sim[node].get(k) for k in agent}, node


def test_the_shipped_launch_bc_is_the_default_and_loads():
    from simlauncher.rl.bc_io import load_bc_export
    from simlauncher.task_spec import get_task

    a = demo._parse([])
    assert a.bc_export == "" and a.sim_demos == 100 and a.rl_steps == 5000
    load_bc_export(ROOT / "artifacts" / "pick_place" / "launch_bc_policy.rec", get_task("pick_place"))


def _args(src: Path) -> Namespace:
    return Namespace(task="pick_place", train_bc=False, bc_export=str(src))


def test_stage_bc_copies_the_export_and_refuses_a_run_dir_made_with_another(tmp_path):
    src, other = tmp_path / "a.rec", tmp_path / "b.rec"
    src.write_bytes(b"first export")
    other.write_bytes(b"another export")
    art = tmp_path / "run" / "artifacts" / "pick_place"
    export = demo.stage_bc(_args(src), art, tmp_path)
    assert export.read_bytes() == b"first export"
    assert demo.stage_bc(_args(src), art, tmp_path) == export  # resumed: same export, kept
    with pytest.raises(SystemExit, match="--fresh"):
        demo.stage_bc(_args(other), art, tmp_path)
    assert export.read_bytes() == b"first export"  # nothing overwritten
    with pytest.raises(SystemExit, match="does not exist"):
        demo.stage_bc(_args(tmp_path / "missing.rec"), tmp_path / "run2", tmp_path)


def _write_episodes(path: Path, rows: list[tuple[int, int, float]]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["episode", "env_steps", "wall_s", "success", "length", "success_rate_20"])
        for i, (steps, success, rate) in enumerate(rows):
            w.writerow([i, steps, 0.0, success, 50, rate])


def test_results_count_env_steps_across_a_resumed_actor_and_carry_the_evaluations(tmp_path):
    run, art = tmp_path / "run", tmp_path / "run" / "artifacts" / "pick_place"
    # a second actor session (after Ctrl-C and a rerun) counts its env steps from 0 again
    _write_episodes(run / "rl" / "actor" / "episodes.csv", [(50, 1, 1.0), (120, 0, 0.5), (60, 1, 1.0), (110, 1, 1.0)])
    _write_episodes(art / "real_demos" / "episodes.csv", [(50, 1, 1.0), (150, 0, 0.5), (200, 1, 0.67)])
    evals = {"bc": {"success_rate": 0.95}, "agent": {"success_rate": 1.0}}
    res = demo.write_results(run, art, evals)
    assert res["rl_env_steps"] == 230 and res["rl_episodes"] == 4 and res["rl_training_successes"] == 3
    assert res["rl_training_success_last_20"] == 0.75  # over both sessions (the second one's own column says 1.0)
    assert res["dreal_yield"] == pytest.approx(0.667) and res["dreal_rollouts"] == 3
    assert res["eval_bc_success"] == 0.95 and res["eval_agent_success"] == 1.0
    assert json.loads((run / "results.json").read_text()) == res
    assert (run / "learning_curve.png").stat().st_size > 0
