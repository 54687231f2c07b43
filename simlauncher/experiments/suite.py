"""Experiment suites: one YAML → the list of training runs (``RunSpec``) it stands for.

A suite names, per task, its **artifacts** (pre-training outputs: BC exports, demo bag globs) and, per
group, which methods × seeds × tasks to run. Each method reads its inputs from fixed artifact *roles*
(below), so a YAML never has to repeat which demos SimLauncher or IBRL get; a group may re-point a role
(Takeaway 2: RLPD with sim demos instead of the human demos) under a variant label.

```yaml
name: reduced_cpu
out_dir: runs/experiments/reduced_cpu      # run folders (checkpoints, CSVs)
results_dir: docs/results/reduced_cpu      # committed CSVs, PNGs, tables
workers: 2
train: {steps: 3000, image_size: 64}       # TrainConfig fields shared by every run
tasks:
  pick_place:
    sim_bc: runs/exp/pick_place/bc_sim/bc_policy.rec
    human_bc: runs/exp/pick_place/bc_human/bc_policy.rec
    sim_demos: runs/exp/pick_place/dsim
    real_demos: runs/exp/pick_place/dreal
    human_demos: runs/exp/pick_place/human
groups:
  - name: main
    methods: [simlauncher, ibrl, rlpd, bc]
    seeds: [0, 1]
  - name: takeaway2
    tasks: [pick_place]
    methods: [rlpd]
    variant: sim100
    inputs: {real_demos: sim_demos}        # TrainConfig.real_demos <- artifact 'sim_demos'
  - name: insert
    tasks: [pick_insert]
    methods: [simlauncher, ibrl]
    train: {image_size: 128, agent_overrides: {proposal_margin: 0.02}}
    per_method:                            # TrainConfig fields for one method of the group (replace, not merge)
      simlauncher: {agent_overrides: {proposal_margin: 0.02, gripper_cql_weight: 0.5}}
```
A group's runs share the suite's `train`, then the group's, then `per_method[method]`; each level replaces the
fields it names (an `agent_overrides` mapping is replaced whole, so every level states all of its overrides).
An optional top-level `prepare:` list names the commands that build the artifacts (`- {task: pick_place, provides:
[sim_bc, sim_demos], run: "scripts/prep_task_inputs.sh pick_place expert"}`); `simlauncher experiment` runs those
whose artifacts are missing before the first run (simlauncher.experiments.prepare).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

from simlauncher.rl.config import agent_fields
from simlauncher.rl.methods import METHODS
from simlauncher.rl.train_loop import TrainConfig
from simlauncher.task_spec import TASKS

# method -> {TrainConfig input field: artifact role}. Every method uses the one sim-pretrained frozen
# encoder (paper §IV: same encoder and network sizes for all methods); IBRL's BC export carries that same
# encoder with a head trained on the human demos (simlauncher.experiments.artifacts.train_head_bc).
METHOD_INPUTS: dict[str, dict[str, str]] = {
    "simlauncher": {"bc": "sim_bc", "sim_demos": "sim_demos", "real_demos": "real_demos"},
    "no_sim_demo": {"bc": "sim_bc", "real_demos": "real_demos"},
    "no_real_demo": {"bc": "sim_bc", "sim_demos": "sim_demos"},
    "no_action_proposal": {"encoder": "sim_bc", "sim_demos": "sim_demos", "real_demos": "real_demos"},
    "ibrl": {"bc": "human_bc", "real_demos": "human_demos"},
    "rlpd": {"encoder": "sim_bc", "real_demos": "human_demos"},
    "bc": {"bc": "sim_bc"},
}
INPUT_FIELDS = ("bc", "encoder", "sim_demos", "real_demos")
_TRAIN_FIELDS = {f.name for f in dataclasses.fields(TrainConfig)}
_SUITE_ONLY = {"task", "method", "seed", "out_dir", "bc", "encoder", "sim_demos", "real_demos"}


class SuiteError(ValueError):
    """The suite YAML is malformed; the message names the key and what to write instead."""


@dataclass(frozen=True)
class RunSpec:
    """One training run of a suite."""

    group: str
    """Suite group name (main, ablations, takeaway2, ...)."""
    task: str
    """Task id."""
    method: str
    """Method name (simlauncher.rl.methods)."""
    variant: str
    """Label distinguishing runs of one method with re-pointed inputs ('' = default inputs)."""
    seed: int
    """Seed of the run."""
    config: TrainConfig
    """The full training config (out_dir = this run's folder)."""

    @property
    def label(self) -> str:
        """Curve label: method, plus the variant when there is one."""
        return f"{self.method}:{self.variant}" if self.variant else self.method

    @property
    def run_id(self) -> str:
        """Relative folder of the run: group/task/label/seed<n>."""
        return f"{self.group}/{self.task}/{self.label.replace(':', '-')}/seed{self.seed}"


@dataclass(frozen=True)
class PrepareStep:
    """One input command of a suite."""

    task: str
    """Task whose artifacts the command builds (a key of the suite's ``tasks:``)."""
    provides: tuple[str, ...]
    """Artifact roles of that task the command makes; the step is skipped when all of them exist."""
    run: str
    """Shell command (``bash -c``), run from the current directory."""

    @property
    def label(self) -> str:
        """Short name for logs: the task and the roles."""
        return f"{self.task}: {', '.join(self.provides)}"


def parse_prepare(items, tasks: dict) -> tuple[PrepareStep, ...]:
    """Validate a suite's ``prepare:`` list against its ``tasks:`` (every provided role must be an artifact)."""
    if items is None:
        return ()
    if not isinstance(items, list):
        raise SuiteError("prepare: expected a list of {task, provides, run} steps")
    steps = []
    for i, item in enumerate(items):
        where = f"prepare[{i}]"
        if not isinstance(item, dict) or set(item) != {"task", "provides", "run"}:
            raise SuiteError(f"{where}: each step is a mapping with exactly the keys task, provides and run")
        task, provides, run = item["task"], item["provides"], item["run"]
        if task not in tasks:
            raise SuiteError(f"{where}.task: {task!r} has no entry under `tasks:`")
        if not isinstance(provides, list) or not provides or not all(isinstance(r, str) for r in provides):
            raise SuiteError(f"{where}.provides: expected a non-empty list of artifact roles of tasks.{task}")
        unknown = [r for r in provides if r not in tasks[task]]
        if unknown:
            raise SuiteError(f"{where}.provides: {unknown} are not artifacts of tasks.{task} "
                             f"(it has {sorted(tasks[task])})")
        if not isinstance(run, str) or not run.strip():
            raise SuiteError(f"{where}.run: expected a shell command")
        steps.append(PrepareStep(str(task), tuple(provides), run))
    return tuple(steps)


@dataclass(frozen=True)
class Suite:
    """A parsed suite file."""

    name: str
    """Suite name (used in titles)."""
    out_dir: Path
    """Root of the run folders."""
    results_dir: Path
    """Root of the committed outputs (CSVs, PNGs, tables)."""
    workers: int
    """Parallel worker processes (spawn)."""
    runs: tuple[RunSpec, ...]
    """Every run, in suite order."""
    reset_s: float = 10.0
    """Assumed robot reset time per episode for the wall-clock axis (seconds; not measured, see results.md)."""
    control_hz: float = 10.0
    """Control rate of the robot clock (paper §IV: 10 Hz)."""
    env_factory: str = ""
    """'module:function(task, profile, image_size, seed) -> env' for tests; empty = SimLauncherEnv."""
    source: dict = field(default_factory=dict)
    """The raw YAML mapping (recorded beside each run)."""
    prepare: tuple[PrepareStep, ...] = ()
    """Input commands run before the runs (simlauncher.experiments.prepare), in suite order."""


def as_globs(value, where: str) -> tuple[str, ...]:
    """A path/glob or a list (or tuple) of them as a tuple; ``where`` names the key in the error."""
    if isinstance(value, str):
        return (value,)
    if isinstance(value, (list, tuple)) and all(isinstance(v, str) for v in value):
        return tuple(value)
    raise SuiteError(f"{where}: expected a path/glob or a list of them, got {value!r}")


def _inputs_for(task: str, method: str, artifacts: dict, repoint: dict, where: str) -> dict:
    roles = {**METHOD_INPUTS[method], **repoint}
    out = {}
    for fld, role in roles.items():
        if fld not in INPUT_FIELDS:
            raise SuiteError(f"{where}: inputs key {fld!r} is not one of {', '.join(INPUT_FIELDS)}")
        if role not in artifacts:
            raise SuiteError(f"{where}: method {method!r} needs artifact {role!r} for {fld}, but tasks.{task} "
                             f"has only {sorted(artifacts)}; add `{role}: <path>` under tasks.{task}")
        value = as_globs(artifacts[role], f"tasks.{task}.{role}")
        out[fld] = value if fld.endswith("_demos") else value[0]
    return out


def _train_kwargs(mapping, where: str) -> dict:
    if not isinstance(mapping, dict):
        raise SuiteError(f"{where}: expected a mapping of TrainConfig fields")
    bad = set(mapping) - (_TRAIN_FIELDS - _SUITE_ONLY)
    if bad:
        raise SuiteError(f"{where}: unknown or suite-managed TrainConfig fields {sorted(bad)}; "
                         f"allowed: {sorted(_TRAIN_FIELDS - _SUITE_ONLY)}")
    unknown = set(mapping.get("agent_overrides") or {}) - agent_fields()
    if unknown:
        raise SuiteError(f"{where}.agent_overrides: {sorted(unknown)} are not AgentConfig fields "
                         f"(simlauncher/rl/config.py); known: {', '.join(sorted(agent_fields()))}")
    return dict(mapping)


def _per_method_kwargs(mapping, methods: list, where: str) -> dict[str, dict]:
    """A group's ``per_method`` mapping: method → TrainConfig fields for that method's runs only."""
    if not isinstance(mapping, dict):
        raise SuiteError(f"{where}.per_method: expected a mapping of method -> TrainConfig fields")
    stray = set(mapping) - set(methods)
    if stray:
        raise SuiteError(f"{where}.per_method: {sorted(stray)} not in this group's methods {methods}")
    return {m: _train_kwargs(v or {}, f"{where}.per_method.{m}") for m, v in mapping.items()}


def _group_runs(g: dict, i: int, tasks: dict, train: dict, out_dir: Path) -> list[RunSpec]:
    where = f"groups[{i}]"
    if not isinstance(g, dict) or not g.get("name"):
        raise SuiteError(f"{where}: every group must be a mapping with a `name`")
    name = str(g["name"])
    methods, seeds = g.get("methods", []), g.get("seeds", [0])
    for m in methods:
        if m not in METHODS:
            raise SuiteError(f"{where}.methods: unknown method {m!r}; known: {', '.join(METHODS)}")
    if not methods or not isinstance(seeds, list) or not all(isinstance(s, int) for s in seeds):
        raise SuiteError(f"{where}: needs a non-empty `methods` list and a list of integer `seeds`")
    group_tasks = g.get("tasks", list(tasks))
    for t in group_tasks:
        if t not in tasks:
            raise SuiteError(f"{where}.tasks: task {t!r} has no entry under `tasks:`")
    variant, repoint = str(g.get("variant", "")), g.get("inputs", {}) or {}
    kwargs = {**train, **_train_kwargs(g.get("train", {}) or {}, f"{where}.train")}
    per_method = _per_method_kwargs(g.get("per_method", {}) or {}, methods, where)
    runs = []
    for seed in seeds:  # seed-major: an interrupted suite has every method of seed 0 before any of seed 1
        for task in group_tasks:
            for method in methods:
                inputs = _inputs_for(task, method, tasks[task], repoint, where)
                spec = RunSpec(name, task, method, variant, seed, TrainConfig())
                cfg = TrainConfig(task=task, method=method, seed=seed, out_dir=str(out_dir / spec.run_id), **inputs,
                                  **{**kwargs, **per_method.get(method, {})})
                runs.append(dataclasses.replace(spec, config=cfg))
    return runs


def parse_suite(data: dict, base: Path | None = None) -> Suite:
    """Validate a suite mapping (see the module docstring) into a ``Suite``."""
    if not isinstance(data, dict):
        raise SuiteError("suite file must be a YAML mapping with keys name, tasks, groups")
    unknown = set(data) - {"name", "out_dir", "results_dir", "workers", "train", "tasks", "groups", "reset_s",
                           "control_hz", "env_factory", "description", "prepare"}
    if unknown:
        raise SuiteError(f"unknown top-level keys {sorted(unknown)}")
    tasks = data.get("tasks") or {}
    for t, art in tasks.items():
        if t not in TASKS:
            raise SuiteError(f"tasks: unknown task {t!r}; known: {', '.join(sorted(TASKS))}")
        if not isinstance(art, dict):
            raise SuiteError(f"tasks.{t}: expected a mapping of artifact role -> path")
    groups = data.get("groups") or []
    if not groups:
        raise SuiteError("suite has no `groups:`; add at least one group with methods and seeds")
    name = str(data.get("name", "suite"))
    out_dir = Path(data.get("out_dir", f"runs/experiments/{name}"))
    results_dir = Path(data.get("results_dir", f"docs/results/{name}"))
    train = _train_kwargs(data.get("train", {}) or {}, "train")
    runs = [r for i, g in enumerate(groups) for r in _group_runs(g, i, tasks, train, out_dir)]
    ids = [r.run_id for r in runs]
    dup = {x for x in ids if ids.count(x) > 1}
    if dup:
        raise SuiteError(f"runs {sorted(dup)} appear twice; give one of the groups a distinct `variant`")
    return Suite(name, out_dir, results_dir, int(data.get("workers", 2)), tuple(runs),
                 float(data.get("reset_s", 10.0)), float(data.get("control_hz", 10.0)),
                 str(data.get("env_factory", "")), data, parse_prepare(data.get("prepare"), tasks))


def load_suite(path: str | Path) -> Suite:
    """Read and validate a suite YAML."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise SuiteError(f"suite file {path} does not exist")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise SuiteError(f"{path}: not valid YAML ({exc})") from None
    return parse_suite(data)
