"""In-process training loop on the real sim env: demo bags in, CSV/PNG out, checkpoint and resume."""
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np

from simlauncher.testing.artifacts import record_random_bags
import pytest

from simlauncher.nn.encoder import EncoderConfig, ImageEncoder
from simlauncher.nn.heads import BCHead
from simlauncher.rl.bc_io import load_bc_export, save_bc_export
from simlauncher.rl.train_log import EpisodeLog
from simlauncher.rl.train_loop import (MACHINE_LOG, MissingInput, TrainConfig, load_checkpointed_run, log_machine,
                                       read_machine_log, run_training)
from simlauncher.rl import train_cli
from simlauncher.task_spec import get_task

SMALL = dict(num_critics=4, critic_hidden=(32,), actor_hidden=(32,), gripper_hidden=(32,),
             offline_updates=3, actor_bc_init_steps=5)  # the warm start runs, small
EP_LEN = 12


def _env_factory(seed):
    from sim_node.env import SimLauncherEnv

    return gym.wrappers.TimeLimit(SimLauncherEnv("pick_place", profile="real", image_size=32, seed=seed), EP_LEN)


def _record_bags(root, n, seed, success=False):
    return record_random_bags(root, n, seed, success)


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    root = tmp_path_factory.mktemp("rl_inputs")
    task = get_task("pick_place")
    enc = ImageEncoder(EncoderConfig(num_cameras=2, input_size=32, feature_dim=16))
    bc = save_bc_export(root / "bc.rec", enc, BCHead(32 + task.proprio_dim, task, (32,)), task)
    return {"bc": str(bc), "sim": _record_bags(root / "sim", 2, 0), "real": _record_bags(root / "real", 2, 1)}


def test_bc_export_roundtrip(inputs):
    enc, bc = load_bc_export(inputs["bc"], get_task("pick_place"))
    a = bc.act(np.zeros((3, 36), np.float32))
    assert a.shape == (3, 4) and set(np.unique(a[:, 3])) <= {-1.0, 0.0, 1.0} and enc.out_dim == 32
    with pytest.raises(ValueError, match="dex_grasp"):
        load_bc_export(inputs["bc"], get_task("dex_grasp"))


def test_simlauncher_trains_checkpoints_and_resumes(inputs, tmp_path):
    cfg = TrainConfig(task="pick_place", method="simlauncher", steps=30, bc=inputs["bc"], sim_demos=(inputs["sim"],),
                      real_demos=(inputs["real"],), out_dir=str(tmp_path / "run"), warmup_steps=8, batch_size=16,
                      checkpoint_every=20, agent_overrides=SMALL, buffer_capacity=1000)
    r1 = run_training(cfg, _env_factory)
    assert r1.env_steps == 30 and r1.episodes == 2 and r1.updates == 3 + 30 - 8 + 1  # offline + online
    assert r1.buffer_sizes == {"sim": 10, "real": 10, "online": 30}
    assert os.path.isfile(r1.png) and open(r1.csv).read().count("\n") == 3
    from dataclasses import replace

    # The episode cut by the budget at step 30 is not logged; the resumed run starts a fresh one (30..42).
    r2 = run_training(replace(cfg, steps=45), _env_factory)
    assert r2.env_steps == 45 and r2.updates == r1.updates + 15 and r2.buffer_sizes["online"] == 45
    assert r2.episodes == 3
    assert r2.wall_s > r1.wall_s  # wall time adds up over the resume
    # Each start says where it ran: the first from step 0, the resume from its checkpoint at 30.
    starts = read_machine_log(tmp_path / "run")
    assert [m["env_step"] for m in starts] == [0, 30]
    assert all({"cpu", "torch_cpu_capability", "dnnl_max_cpu_isa", "started_utc"} <= set(m) for m in starts)
    loaded = load_checkpointed_run(tmp_path / "run")  # what analysis scripts (docs/results/probes) read
    assert loaded.env_step == 45 and len(loaded.buffers["online"]) == 45 and loaded.cfg.steps == 45
    with pytest.raises(FileNotFoundError, match="latest.json"):
        load_checkpointed_run(tmp_path / "nothing_here")


def test_machine_log_reader_skips_a_torn_line_and_reads_a_missing_log_as_empty(tmp_path):
    assert read_machine_log(tmp_path) == []
    log_machine(tmp_path, 0)
    with open(tmp_path / MACHINE_LOG, "a") as f:
        f.write('{"started_utc": "2026-')  # a start killed while it wrote its line
    log_machine(tmp_path, 500)
    assert [m["env_step"] for m in read_machine_log(tmp_path)] == [0, 500]


def test_missing_inputs_fail_clearly(inputs, tmp_path, capsys):
    with pytest.raises(MissingInput, match="--real-demos"):
        run_training(TrainConfig(method="rlpd", random_encoder=True, out_dir=str(tmp_path / "a")), _env_factory)
    with pytest.raises(MissingInput, match="--random-encoder"):
        run_training(TrainConfig(method="rlpd", real_demos=(inputs["real"],), out_dir=str(tmp_path / "b")), _env_factory)
    rc = train_cli.main(["--method", "ibrl", "--real-demos", inputs["real"], "--out", str(tmp_path / "c")])
    assert rc == 2 and "--bc" in capsys.readouterr().err


def test_bc_method_runs_policy_only(inputs, tmp_path):
    r = run_training(TrainConfig(method="bc", steps=EP_LEN, bc=inputs["bc"], out_dir=str(tmp_path / "bc")), _env_factory)
    assert r.updates == 0 and r.episodes == 1 and r.env_steps == EP_LEN


def _eval_cfg(inputs, tmp_path, name, **kw):
    base = dict(task="pick_place", method="simlauncher", steps=30, bc=inputs["bc"], sim_demos=(inputs["sim"],),
                real_demos=(inputs["real"],), out_dir=str(tmp_path / name), warmup_steps=8, batch_size=16,
                checkpoint_every=20, agent_overrides=SMALL, buffer_capacity=1000)
    return TrainConfig(**{**base, **kw})


def test_evaluation_trials_do_not_change_the_training_run(inputs, tmp_path):
    plain = run_training(_eval_cfg(inputs, tmp_path, "plain"), _env_factory)
    evaluated = run_training(_eval_cfg(inputs, tmp_path, "eval", eval_every=10, eval_trials=2), _env_factory)
    cols = ("env_step", "success", "length", "bc_frac", "q_mean")
    rows = [[{k: r[k] for k in cols} for r in EpisodeLog.read_csv(x.csv)] for x in (plain, evaluated)]
    assert rows[0] == rows[1]  # own env, own proposal RNG: trials leave no trace in training
    assert [e["env_step"] for e in evaluated.evals] == [0, 10, 20, 30] and plain.evals == []
    assert all(e["trials"] == 2 and 0 <= e["success_rate"] <= 1 for e in evaluated.evals)
    assert len(EpisodeLog.read_csv(os.path.join(os.path.dirname(evaluated.csv), "evals.csv"))) == 4


def test_bc_evaluations_repeat_exactly_on_the_held_out_scenes(inputs, tmp_path):
    r = run_training(TrainConfig(method="bc", steps=2 * EP_LEN, bc=inputs["bc"], out_dir=str(tmp_path / "bc"),
                                 eval_every=EP_LEN, eval_trials=2), _env_factory)
    assert len(r.evals) == 3
    assert len({(e["successes"], e["mean_length"]) for e in r.evals}) == 1  # same policy, same scenes


def test_resumed_run_keeps_the_evaluations_up_to_its_checkpoint(inputs, tmp_path):
    from dataclasses import replace

    cfg = _eval_cfg(inputs, tmp_path, "resume", steps=20, eval_every=10, eval_trials=1)
    assert [e["env_step"] for e in run_training(cfg, _env_factory).evals] == [0, 10, 20]
    assert [e["env_step"] for e in run_training(replace(cfg, steps=30), _env_factory).evals] == [0, 10, 20, 30]


def test_resumed_run_rewrites_its_earlier_rows_as_first_written(inputs, tmp_path):
    from dataclasses import replace

    cfg = _eval_cfg(inputs, tmp_path, "rewrite", steps=24, eval_every=12, eval_trials=1, checkpoint_every=12)
    run_training(cfg, _env_factory)
    out = tmp_path / "rewrite"
    before = {name: (out / name).read_text().splitlines() for name in ("episodes.csv", "evals.csv")}
    run_training(replace(cfg, steps=36), _env_factory)
    for name, lines in before.items():
        after = (out / name).read_text().splitlines()
        assert after[: len(lines)] == lines, name  # counts stay "12", not "12.0"
        assert len(after) > len(lines)
    first = EpisodeLog.read_csv(out / "episodes.csv")[0]
    assert isinstance(first["env_step"], int) and isinstance(first["success_rate"], float)
