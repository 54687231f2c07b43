"""``simlauncher train``: in-process RL on the sim env (see simlauncher.rl.train_loop)."""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict

from simlauncher.rl import config
from simlauncher.rl.methods import METHODS
from simlauncher.rl.train_loop import MissingInput, TrainConfig, run_training
from simlauncher.task_spec import TASKS


def build_parser() -> argparse.ArgumentParser:
    d = TrainConfig()
    p = argparse.ArgumentParser(prog="simlauncher train", description="In-process RL training (RLPD / IBRL / SimLauncher) on the sim env.")
    p.add_argument("--task", default=d.task, choices=sorted(TASKS))
    p.add_argument("--method", default=d.method, choices=METHODS)
    p.add_argument("--profile", default=d.profile, help="sim profile to train in (default: real, the reality-gap stand-in)")
    p.add_argument("--seed", type=int, default=d.seed)
    p.add_argument("--steps", type=int, default=d.steps, help="total env steps")
    p.add_argument("--image-size", type=int, default=d.image_size)
    p.add_argument("--sim-demos", nargs="*", default=[], help="bag paths/globs for D_sim")
    p.add_argument("--real-demos", nargs="*", default=[], help="bag paths/globs for D_real (or human demos for ibrl/rlpd)")
    p.add_argument("--bc", default=None, help="BC export (frozen encoder + BC head) from pre-training")
    p.add_argument("--encoder", default=None, help="BC export whose encoder to use when --bc is not given")
    p.add_argument("--random-encoder", action="store_true", help="allow a random encoder (debugging only)")
    p.add_argument("--out", default=None, help="run folder (default runs/train/<task>_<method>_s<seed>)")
    p.add_argument("--warmup-steps", type=int, default=d.warmup_steps)
    p.add_argument("--utd", type=int, default=d.utd)
    p.add_argument("--batch-size", type=int, default=d.batch_size)
    p.add_argument("--beta-anneal-steps", type=int, default=d.beta_anneal_steps)
    p.add_argument("--buffer-capacity", type=int, default=d.buffer_capacity)
    p.add_argument("--checkpoint-every", type=int, default=d.checkpoint_every)
    p.add_argument("--eval-every", type=int, default=d.eval_every,
                   help="env steps between deterministic evaluation trials on held-out scenes (0: none; also one at step 0)")
    p.add_argument("--eval-trials", type=int, default=d.eval_trials, help="episodes per evaluation (paper: 20)")
    p.add_argument("--agent", action="append", default=[], metavar="FIELD=VALUE",
                   help="override an AgentConfig field, e.g. --agent offline_updates=2000 (repeatable; values parsed as YAML)")
    p.add_argument("--progress", action="store_true", help="progress bars for the warm start")
    p.add_argument("--no-resume", action="store_true", help="ignore an existing checkpoint in --out")
    return p


def config_from_args(a: argparse.Namespace) -> TrainConfig:
    out = a.out or f"runs/train/{a.task}_{a.method}_s{a.seed}"
    return TrainConfig(task=a.task, method=a.method, profile=a.profile, seed=a.seed, steps=a.steps, image_size=a.image_size,
                       sim_demos=tuple(a.sim_demos), real_demos=tuple(a.real_demos), bc=a.bc, encoder=a.encoder,
                       random_encoder=a.random_encoder, out_dir=out, warmup_steps=a.warmup_steps, utd=a.utd,
                       batch_size=a.batch_size, beta_anneal_steps=a.beta_anneal_steps,
                       buffer_capacity=a.buffer_capacity, checkpoint_every=a.checkpoint_every, resume=not a.no_resume,
                       agent_overrides=parse_agent_overrides(a.agent), progress=a.progress,
                       eval_every=a.eval_every, eval_trials=a.eval_trials)


def parse_agent_overrides(items: list[str]) -> dict:
    """['offline_updates=2000', 'critic_hidden=[128,128]'] → {'offline_updates': 2000, 'critic_hidden': (128, 128)}."""
    try:
        return config.parse_agent_overrides(items)
    except ValueError as exc:
        raise SystemExit(f"simlauncher train: --agent: {exc}") from None


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    try:
        results = run_training(config_from_args(args))
    except (MissingInput, FileNotFoundError) as exc:
        print(f"simlauncher train: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("simlauncher train: interrupted (the last checkpoint is kept; rerun to resume)", file=sys.stderr)
        return 130
    print(json.dumps(asdict(results), indent=2))
    return 0
