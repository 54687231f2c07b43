"""A suite's input preparation: the commands that build its artifacts, run before any training run.

A suite's ``tasks:`` name the artifacts (BC exports, demo folders) each method reads; its ``prepare:`` list says
which command makes which of them, so ``simlauncher experiment <suite.yaml>`` on a fresh clone builds its inputs
first and then trains:

```yaml
prepare:
  - task: pick_place
    provides: [sim_demos, human_demos, sim_bc]      # artifact roles of tasks.pick_place
    run: docs/results/probes/place_round22.sh inputs bc
```
A step is skipped when every role it provides already matches an existing path, so a rerun (or a machine that
holds the inputs) goes straight to the runs; a step that is run must leave all of them behind, or the suite stops
with the step's log. Steps run in order, one at a time (each input command uses the cores its own way), with
``bash -c`` from the current directory; their output goes to the terminal and to ``<out_dir>/prepare/``.
Before any run starts, every selected run's input globs must match something (``missing_inputs``): a run never
starts on a typo and fails an hour later.
"""
from __future__ import annotations

import glob
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable, Iterable

from simlauncher.experiments.suite import INPUT_FIELDS, PrepareStep, RunSpec, Suite, as_globs


class PrepareError(RuntimeError):
    """A preparation step failed or did not make what it provides; the message names the step and its log."""


def _artifacts(suite: Suite) -> dict:
    return suite.source.get("tasks") or {}


def exists(pattern: str) -> bool:
    """True when the path or glob matches at least one existing file or folder."""
    return bool(glob.glob(pattern))


def missing_roles(suite: Suite, step: PrepareStep) -> list[str]:
    """The roles of ``step`` whose paths do not exist yet."""
    art = _artifacts(suite)[step.task]
    return [r for r in step.provides if not all(exists(p) for p in as_globs(art[r], f"tasks.{step.task}.{r}"))]


def steps_for(suite: Suite, runs: Iterable[RunSpec]) -> list[PrepareStep]:
    """The suite's steps for the tasks of ``runs`` (all steps of those tasks, in suite order)."""
    tasks = {r.task for r in runs}
    return [s for s in suite.prepare if s.task in tasks]


def _tee(cmd: str, log_path: Path, out=None) -> int:
    """Run ``cmd`` with bash, copying its output (stdout and stderr) to ``out`` (the current stdout) and ``log_path``."""
    out = out or sys.stdout   # looked up per call: a stdout redirected after import (a test's capture) is honoured
    log_path.parent.mkdir(parents=True, exist_ok=True)
    with open(log_path, "ab") as log, subprocess.Popen(["bash", "-c", cmd], stdout=subprocess.PIPE,
                                                       stderr=subprocess.STDOUT) as proc:
        for chunk in iter(lambda: proc.stdout.read1(4096), b""):  # read1: progress bars pass through as they come
            log.write(chunk)
            log.flush()
            out.write(chunk.decode(errors="replace"))
            out.flush()
        return proc.wait()


def run_prepare(suite: Suite, runs: list[RunSpec], log: Callable[[str], None] = print,
                execute: Callable[[str, Path], int] = _tee) -> list[PrepareStep]:
    """Run the pending steps for ``runs``' tasks, in order; returns the steps that ran.

    Raises ``PrepareError`` when a step exits non-zero or leaves one of its roles missing."""
    ran = []
    for i, step in enumerate(steps_for(suite, runs)):
        missing = missing_roles(suite, step)
        if not missing:
            log(f"prepare [{step.label}]: present, skipped")
            continue
        log_path = suite.out_dir / "prepare" / f"{i:02d}_{step.task}.log"
        log(f"prepare [{step.label}]: {', '.join(missing)} missing; running `{step.run}` (log {log_path})")
        t0 = time.perf_counter()
        rc = execute(step.run, log_path)
        if rc != 0:
            raise PrepareError(f"prepare step [{step.label}] `{step.run}` exited with {rc}; see {log_path}. Fix the "
                               f"cause and rerun the suite: finished steps and runs are kept")
        still = missing_roles(suite, step)
        if still:
            art = _artifacts(suite)[step.task]
            raise PrepareError(f"prepare step [{step.label}] `{step.run}` finished but did not make "
                               + "; ".join(f"{r} ({art[r]})" for r in still)
                               + f"; see {log_path}, and check the step's command against tasks.{step.task}")
        log(f"prepare [{step.label}]: done in {(time.perf_counter() - t0) / 60:.1f} min")
        ran.append(step)
    return ran


def missing_inputs(suite: Suite, runs: list[RunSpec]) -> list[str]:
    """One line per input glob of ``runs`` that matches nothing, naming the runs and the step that would make it."""
    makers = {}
    for step in suite.prepare:
        for role in step.provides:
            for p in as_globs(_artifacts(suite)[step.task][role], f"tasks.{step.task}.{role}"):
                makers.setdefault(p, step.run)
    lacking: dict[tuple[str, str], list[str]] = {}   # (TrainConfig field, glob) -> the runs that read it
    for r in runs:
        for fld in INPUT_FIELDS:
            for p in as_globs(getattr(r.config, fld) or (), f"{r.run_id} {fld}"):
                if not exists(p):
                    lacking.setdefault((fld, p), []).append(r.run_id)
    lines = []
    for (fld, path), ids in lacking.items():
        hint = f"made by the prepare step `{makers[path]}`" if path in makers else \
            "no prepare step makes it: build it (the suite file's header) or fix the path under tasks:"
        lines.append(f"{fld} {path} matches nothing ({len(ids)} run(s), e.g. {ids[0]}); {hint}")
    return lines
