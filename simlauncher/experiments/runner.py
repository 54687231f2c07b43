"""Run a suite: every pending run in a pool of spawn workers, resumable run by run.

A run is *done* when its folder holds ``result.json`` written for the same config; otherwise it is
(re)started and ``run_training`` resumes from the run's own latest checkpoint. So an interrupted suite
picks up where it stopped, at two levels: finished runs are skipped, unfinished ones continue from
their last checkpoint. Beside each run's CSV, ``run.json`` records the config, seed, git commit and
machine (platform, cpu count, torch version).
"""
from __future__ import annotations

import dataclasses
import json
import multiprocessing as mp
import os
import subprocess
import time
import traceback
from pathlib import Path
from typing import Callable

from simlauncher.experiments.suite import RunSpec, Suite
from simlauncher.machine import machine_info, utc_now

RESULT = "result.json"
META = "run.json"


def git_commit(cwd: str | Path = ".") -> str:
    """HEAD commit of the tree the suite runs from ('unknown' outside git), '+dirty' if it has changes."""
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=cwd, capture_output=True, text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=cwd,
                               capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return (sha or "unknown") + ("+dirty" if sha and dirty else "")


def config_json(cfg) -> dict:
    """A TrainConfig as plain JSON (tuples → lists), the form compared on resume."""
    return json.loads(json.dumps(dataclasses.asdict(cfg), default=str))


def is_done(spec: RunSpec) -> bool:
    """True when the run finished with exactly this config."""
    path = Path(spec.config.out_dir) / RESULT
    if not path.is_file():
        return False
    try:
        return json.loads(path.read_text()).get("config") == config_json(spec.config)
    except (OSError, ValueError):
        return False  # a torn/corrupt result file: rerun (the run itself resumes from its checkpoint)


def _write_json(path: Path, obj: dict) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(obj, indent=2, default=str) + "\n")
    os.replace(tmp, path)


class EnvFactory:
    """Picklable ``seed -> env`` built from a 'module:function' spec (tests use tiny envs this way)."""

    def __init__(self, spec: str, task: str, profile: str, image_size: int):
        self.spec, self.task, self.profile, self.image_size = spec, task, profile, image_size

    def __call__(self, seed: int):
        from simlauncher.pretrain.envs import resolve_factory

        return resolve_factory(self.spec)(self.task, profile=self.profile, image_size=self.image_size, seed=seed)


def run_one(spec: RunSpec, env_factory_spec: str = "", commit: str = "unknown") -> dict:
    """Train one run (resuming from its checkpoint) and write ``run.json`` + ``result.json``; never raises."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    import torch

    from simlauncher.rl.train_loop import run_training

    torch.set_num_threads(1)  # one core per worker (2 workers = the 2 cores, DESIGN.md §4)
    out = Path(spec.config.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    meta = {"run_id": spec.run_id, "group": spec.group, "task": spec.task, "method": spec.method,
            "variant": spec.variant, "seed": spec.seed, "config": config_json(spec.config), "git_commit": commit,
            "machine": machine_info(), "started_utc": utc_now()}
    _write_json(out / META, meta)
    cfg = spec.config
    factory = EnvFactory(env_factory_spec, cfg.task, cfg.profile, cfg.image_size) if env_factory_spec else None
    t0 = time.perf_counter()
    try:
        res = dataclasses.asdict(run_training(cfg, factory))
    except Exception as exc:  # one failed run must not take the suite down; it is reported and retried next time
        err = {"run_id": spec.run_id, "error": f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc()}
        _write_json(out / "error.json", err)
        return {"run_id": spec.run_id, "ok": False, "error": err["error"]}
    res.update(run_id=spec.run_id, ok=True, config=meta["config"], session_wall_s=time.perf_counter() - t0)
    (out / "error.json").unlink(missing_ok=True)
    _write_json(out / META, {**meta, "finished_utc": utc_now(),
                             "session_wall_s": res["session_wall_s"]})
    _write_json(out / RESULT, res)
    return res


def _worker(args) -> dict:
    spec, factory, commit = args
    print(f"[start] {spec.run_id} ({spec.config.steps} env steps)", flush=True)
    return run_one(spec, factory, commit)


def select(suite: Suite, only: list[str] | None = None) -> list[RunSpec]:
    """Runs whose id contains every substring in ``only`` (all runs when empty)."""
    return [r for r in suite.runs if all(s in r.run_id for s in (only or []))]


def run_suite(suite: Suite, workers: int | None = None, only: list[str] | None = None,
              log: Callable[[str], None] = print) -> list[dict]:
    """Run every pending run of ``suite`` (filtered by ``only``); returns one summary per run started."""
    runs = select(suite, only)
    pending = [r for r in runs if not is_done(r)]
    log(f"suite {suite.name}: {len(runs)} runs, {len(runs) - len(pending)} already done, {len(pending)} to run")
    if not pending:
        return []
    commit, n = git_commit(), max(1, min(workers or suite.workers, len(pending)))
    jobs = [(r, suite.env_factory, commit) for r in pending]
    results, t0 = [], time.perf_counter()
    if n == 1:
        it = map(_worker, jobs)
        return _collect(it, len(jobs), t0, log, results)
    with mp.get_context("spawn").Pool(n, maxtasksperchild=1) as pool:  # fresh process per run: no state leaks
        try:
            return _collect(pool.imap_unordered(_worker, jobs), len(jobs), t0, log, results)
        except KeyboardInterrupt:
            pool.terminate()
            log("interrupted: finished runs are kept, unfinished ones resume from their checkpoints")
            raise


def _collect(it, total: int, t0: float, log, results: list) -> list[dict]:
    for k, res in enumerate(it, 1):
        results.append(res)
        if res.get("ok"):
            log(f"[{k}/{total}] done {res['run_id']}: {res['env_steps']} steps, {res['episodes']} episodes, "
                f"success(last 20) {res['success_rate']:.0%}, {res['session_wall_s'] / 60:.1f} min "
                f"(suite {(time.perf_counter() - t0) / 60:.1f} min)")
        else:
            log(f"[{k}/{total}] FAILED {res['run_id']}: {res['error']} (see its error.json; rerun the suite to retry)")
    return results
