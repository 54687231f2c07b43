"""``simlauncher experiment``: run a suite YAML (resumable run by run), or prepare its inputs.

  simlauncher experiment <suite.yaml> [--workers 2] [--only main pick_place] [--dry-run] [--report-only] [--no-prepare | --prepare-only]
  simlauncher experiment rollouts --bc <export> --out <dir> [--successes 20 --profile real ...]   (D_real)
  simlauncher experiment head-bc <bags...> --encoder <export> --out <file.rec>                    (IBRL's BC)
  simlauncher experiment eval-learner --learner <learner run_dir> [--trials 20 --out F.json]  (a ROS run's agent)

First the suite's ``prepare:`` commands build the inputs its runs lack (skipped where they exist), and every run's
inputs are checked; then the runs. After the runs (and with --report-only, at any time, also while runs are going), the suite's CSVs, PNG
learning curves and ``summary.md`` tables are written under the suite's ``results_dir``.
"""
from __future__ import annotations

import argparse
import json
import sys

from simlauncher.config_docs import add_dataclass_args, dataclass_from_args
from simlauncher.experiments.artifacts import HeadBCConfig, RolloutConfig
from simlauncher.experiments.learner_eval import LearnerEvalConfig
from simlauncher.experiments.prepare import PrepareError


def _add_fields(p: argparse.ArgumentParser, cls) -> None:
    """One flag per dataclass field (help = the field's docstring), so CLI and config cannot drift."""
    add_dataclass_args(p, cls)


def _build(cls, ns):
    return dataclass_from_args(cls, ns)


def _suite_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="simlauncher experiment", description=__doc__.split("\n\n")[0],
                                epilog="subcommands: `rollouts` (D_real from BC rollouts), `head-bc` (IBRL's BC head "
                                       "on the frozen sim encoder), `eval-learner` (evaluation trials of a learner "
                                       "node's checkpoint); `simlauncher experiment rollouts --help`.")
    p.add_argument("suite", help="suite YAML (configs/experiments/*.yaml)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: the suite's `workers`, 2)")
    p.add_argument("--only", nargs="*", default=[], help="run only runs whose id contains every one of these substrings")
    p.add_argument("--dry-run", action="store_true", help="list the runs and whether each is done; run nothing")
    p.add_argument("--report-only", action="store_true", help="only export CSVs, PNGs and summary.md from what exists")
    inputs = p.add_mutually_exclusive_group()
    inputs.add_argument("--no-prepare", action="store_true",
                        help="do not run the suite's `prepare:` commands; stop if a run's inputs are missing")
    inputs.add_argument("--prepare-only", action="store_true",
                        help="build the selected runs' missing inputs with the `prepare:` commands, check them, and stop")
    return p


def _run_suite(argv: list[str]) -> int:
    from simlauncher.experiments.analysis import export
    from simlauncher.experiments.runner import is_done, run_suite, select
    from simlauncher.experiments.suite import load_suite

    a = _suite_parser().parse_args(argv)
    suite = load_suite(a.suite)
    if a.dry_run:
        _print_plan(suite, select(suite, a.only), is_done)
        return 0
    failed = 0
    if not a.report_only:
        _prepare_inputs(suite, select(suite, a.only), run=not a.no_prepare)
        if a.prepare_only:
            print("inputs ready; run the same command without --prepare-only to train")
            return 0
        results = run_suite(suite, a.workers, a.only)
        failed = sum(not r.get("ok") for r in results)
    print(json.dumps(export(suite), indent=2))
    return 1 if failed else 0


def _print_plan(suite, runs, is_done) -> None:
    from simlauncher.experiments.prepare import missing_roles, steps_for

    for step in steps_for(suite, runs):
        missing = missing_roles(suite, step)
        print(f"{'pending' if missing else 'present'} prepare [{step.label}]  `{step.run}`")
    for r in runs:
        print(f"{'done   ' if is_done(r) else 'pending'} {r.run_id}  ({r.config.steps} steps)")


def _prepare_inputs(suite, runs, run: bool) -> None:
    """Build the runs' missing inputs with the suite's prepare steps (unless ``run`` is False), then check them."""
    from simlauncher.experiments.prepare import missing_inputs, run_prepare

    if run:
        run_prepare(suite, runs)
    lacking = missing_inputs(suite, runs)
    if lacking:
        raise FileNotFoundError(f"{len(lacking)} input path(s) of the selected runs do not exist; no run was started:\n  "
                                + "\n  ".join(lacking))


def _sub_parser(name: str, cls, help_: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=f"simlauncher experiment {name}", description=help_)
    _add_fields(p, cls)
    return p


def _rollouts(argv: list[str]) -> int:
    from simlauncher.experiments.artifacts import collect_bc_rollouts

    p = _sub_parser("rollouts", RolloutConfig, "BC-policy rollouts in a sim profile; successes become D_real bags")
    p.add_argument("--out", required=True, help="directory of D_real bags (resumed)")
    p.add_argument("--env-factory", default="", help="'module:function' env factory (tests); default SimLauncherEnv")
    ns = p.parse_args(argv)
    print(json.dumps(collect_bc_rollouts(_build(RolloutConfig, ns), ns.out, ns.env_factory), indent=2))
    return 0


def _head_bc(argv: list[str]) -> int:
    from simlauncher.experiments.artifacts import train_head_bc

    p = _sub_parser("head-bc", HeadBCConfig, "BC head on a frozen encoder's features (IBRL's human-demo BC)")
    p.add_argument("sources", nargs="+", help="demo bags, folders or globs")
    p.add_argument("--out", required=True, help="output BC export file (.rec)")
    ns = p.parse_args(argv)
    print(json.dumps(train_head_bc(_build(HeadBCConfig, ns), ns.sources, ns.out), indent=2))
    return 0


def _eval_learner(argv: list[str]) -> int:
    from simlauncher.experiments.learner_eval import evaluate_learner

    p = _sub_parser("eval-learner", LearnerEvalConfig, "evaluation trials of the agent in a learner node's checkpoint, "
                    "on the scenes of `simlauncher train`'s evaluations (deterministic, as the actor's eval mode)")
    p.add_argument("--out", default=None, help="also write the summary to this JSON file")
    ns = p.parse_args(argv)
    if not ns.learner:
        p.error("--learner is required (the learner node's run_dir)")
    print(json.dumps(evaluate_learner(_build(LearnerEvalConfig, ns), ns.out), indent=2))
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    handler = {"rollouts": _rollouts, "head-bc": _head_bc, "eval-learner": _eval_learner}.get(argv[0] if argv else "", _run_suite)
    if handler is not _run_suite:
        argv = argv[1:]
    try:
        return handler(argv)
    except KeyboardInterrupt:
        print("simlauncher experiment: interrupted; rerun the same command to resume", file=sys.stderr)
        return 130
    except (ValueError, FileNotFoundError, PrepareError) as exc:  # SuiteError, MissingInput, bad bags: one clear message
        print(f"simlauncher experiment: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
