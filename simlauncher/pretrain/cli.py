"""``simlauncher pretrain state|collect|dagger|render|bc|eval`` — each stage resumable, with a progress bar.

Options are generated from each stage's config dataclass (flag = field name with dashes; help = the
field's docstring), so the CLI and the code cannot drift apart. Nested PPO/SAC/augmentation fields are
flattened as ``--ppo-<field>`` / ``--sac-<field>`` / ``--augment-<field>``. The state stage's options are its
algorithm's: demo-seeded SAC by default, ``state --algo ppo`` swaps them for PPO's (``pretrain state --algo ppo
--help`` lists them).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from simlauncher.nn.augment import AugmentConfig
from simlauncher.pretrain.bc import BCConfig
from simlauncher.config_docs import add_dataclass_args, dataclass_from_args
from simlauncher.pretrain.collect import CollectConfig, RenderConfig
from simlauncher.pretrain.dagger import DaggerConfig
from simlauncher.pretrain.evaluate import EvalConfig
from simlauncher.pretrain.state_policy import PPOConfig
from simlauncher.pretrain.state_sac import SACConfig, SACTrainConfig
from simlauncher.pretrain.state_train import StateTrainConfig


_NESTED = {PPOConfig: "ppo", SACConfig: "sac", AugmentConfig: "augment"}
STATE_ALGOS = {"ppo": StateTrainConfig, "sac": SACTrainConfig}


def _add_fields(parser: argparse.ArgumentParser, cls) -> None:
    add_dataclass_args(parser, cls, nested=_NESTED)


def _build(cls, ns: argparse.Namespace):
    return dataclass_from_args(cls, ns, nested=_NESTED)


DEFAULT_STATE_ALGO = "sac"
"""Demo-seeded SAC reaches every task's target with two seeds (docs/results.md, "pick_place state policy on the
current sim" and "State policies for pick_insert and dex_grasp"); PPO from a plain reset learns pick_place on some
seeds only (seed 0 at 2 ms physics: 98 %; seed 1: no grasp in 300k) and no upright-object task."""


def _parser(algo: str = DEFAULT_STATE_ALGO) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="simlauncher pretrain", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="stage", required=True)
    s = sub.add_parser("state", help="privileged state policy: demo-seeded SAC (default) or PPO; stores hybrid episodes")
    s.add_argument("--algo", choices=sorted(STATE_ALGOS), default=DEFAULT_STATE_ALGO,
                   help="'sac' (off-policy, seeded with scripted-expert demos: every task) or 'ppo' (on-policy from "
                        "a plain reset: pick_place, with more failures in its hybrid episodes); the options below "
                        "are this algorithm's")
    s.add_argument("--run-dir", required=True, help="output directory (resumed when it has checkpoints)")
    s.add_argument("--env-factory", default="", help="'module:function' env factory (default: sim_node.env.SimLauncherEnv)")
    _add_fields(s, STATE_ALGOS.get(algo, StateTrainConfig))
    c = sub.add_parser("collect", help="roll out the state policy or scripted expert; store state bags")
    c.add_argument("--out", required=True, help="directory of state bags (resumed: complete bags count)")
    _add_fields(c, CollectConfig)
    d = sub.add_parser("dagger", help="the BC drives the twin, the scripted expert labels its states; store state bags "
                                      "(render them, then `bc` on demos + these)")
    d.add_argument("--out", required=True, help="directory of state bags (resumed: complete bags count)")
    _add_fields(d, DaggerConfig)
    r = sub.add_parser("render", help="post-render state bags (set_state + render, camera jitter, masking) into image bags")
    r.add_argument("sources", nargs="+", help="state bags, folders of bags or globs (hybrid: <state run>/hybrid)")
    r.add_argument("--out", required=True, help="directory of rendered bags (resumed: existing bags are skipped)")
    _add_fields(r, RenderConfig)
    b = sub.add_parser("bc", help="visuomotor BC from rendered bags; exports <run-dir>/bc_policy.rec")
    b.add_argument("sources", nargs="+", help="rendered bags, folders of bags or globs")
    b.add_argument("--run-dir", required=True, help="output directory (resumed when it has checkpoints)")
    _add_fields(b, BCConfig)
    e = sub.add_parser("eval", help="success rate of a BC export or state policy over seeded episodes")
    e.add_argument("--out", default="", help="write the summary JSON here")
    _add_fields(e, EvalConfig)
    for sp in (s, b):
        sp.add_argument("--no-resume", action="store_true", help="start over even if the run directory has checkpoints")
    return p


def _run(ns: argparse.Namespace) -> dict:
    if ns.stage == "state":
        from simlauncher.pretrain.envs import resolve_factory

        if ns.algo == "sac":
            from simlauncher.pretrain.state_sac import train_state_sac

            return train_state_sac(_build(SACTrainConfig, ns), ns.run_dir, resolve_factory(ns.env_factory),
                                   resume=not ns.no_resume)
        from simlauncher.pretrain.state_train import train_state_policy

        cfg = _build(StateTrainConfig, ns)
        return train_state_policy(cfg, ns.run_dir, resolve_factory(ns.env_factory), resume=not ns.no_resume)
    if ns.stage == "collect":
        from simlauncher.pretrain.collect import collect_demos

        return collect_demos(_build(CollectConfig, ns), ns.out)
    if ns.stage == "dagger":
        from simlauncher.pretrain.dagger import collect_dagger

        return collect_dagger(_build(DaggerConfig, ns), ns.out)
    if ns.stage == "render":
        from simlauncher.pretrain.collect import render_demos

        return render_demos(_build(RenderConfig, ns), ns.sources, ns.out)
    if ns.stage == "bc":
        from simlauncher.pretrain.bc import train_bc

        return train_bc(_build(BCConfig, ns), ns.sources, ns.run_dir, resume=not ns.no_resume)
    from simlauncher.pretrain.evaluate import evaluate

    cfg = _build(EvalConfig, ns)
    if not cfg.policy:
        raise ValueError("--policy is required: a BC export / run dir, or a state checkpoint with --kind state")
    return evaluate(cfg, ns.out or None)


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    # Two passes: the state stage's options depend on --algo (PPO and SAC configs share field names).
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--algo", default=DEFAULT_STATE_ALGO)
    ns = _parser(pre.parse_known_args(argv)[0].algo).parse_args(argv)
    try:
        result = _run(ns)
    except KeyboardInterrupt:
        print("interrupted; rerun the same command to resume", file=sys.stderr)
        return 130
    except Exception as exc:  # user-facing: one clear line, not a traceback, for known input problems
        from msgs_py.errors import DecodeError
        from simlauncher.pretrain.runs import RunConfigMismatch
        from simlauncher.pretrain.storage import StorageError

        if isinstance(exc, (DecodeError, StorageError, RunConfigMismatch, FileNotFoundError, ValueError)):
            print(f"simlauncher pretrain {ns.stage}: error: {exc}", file=sys.stderr)
            return 2
        raise
    print(json.dumps(result, indent=2, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
