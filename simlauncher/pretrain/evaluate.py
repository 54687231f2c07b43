"""``pretrain eval``: success rate of a BC export (or a state-policy checkpoint) over seeded episodes.

BC policies see what the real pipeline feeds the actor: RGB masked with the sim's ground-truth
segmentation through ``simlauncher.masking.apply_mask`` (the tracker's stand-in in simulation).
Episode k resets with seed ``seed * 1_000_003 + k`` (simlauncher.rl.evaluation), so two policies are compared on the same scenes.
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

from simlauncher.masking import apply_mask
from simlauncher.pretrain.envs import resolve_factory
from simlauncher.rl.evaluation import run_trials


@dataclass(frozen=True)
class EvalConfig:
    """One evaluation."""

    policy: str = ""
    """BC export / BC run dir, or a state-policy checkpoint / run dir (``--kind state``)."""
    kind: str = "bc"
    """'bc' (visuomotor, masked images) or 'state' (privileged state policy)."""
    task: str = "pick_place"
    """Task id."""
    profile: str = "twin"
    """'twin' or 'real' (the reality-gap profile)."""
    episodes: int = 20
    """Seeded episodes."""
    seed: int = 12345
    """Base seed (distinct from collection seeds 0.. so evaluation scenes are held out)."""
    image_size: int = 128
    """Render resolution (the encoder resizes to its input size)."""
    env_factory: str = ""
    """'module:function' env factory; empty = sim_node.env.SimLauncherEnv."""


def eval_actor(cfg: EvalConfig):
    """``act(obs) -> action`` for ``cfg.policy``: a BC export fed masked images, or a state policy."""
    if cfg.kind == "bc":
        from simlauncher.pretrain.bc import BCActor

        bc = BCActor(cfg.policy, cfg.task)

        def act(obs):
            masked = {c: apply_mask(obs["images"][c], obs["masks"][c]) for c in obs["images"]}
            return bc.act({"images": masked, "proprio": obs["proprio"]})
        return act
    if cfg.kind == "state":
        from simlauncher.pretrain.state_train import load_state_policy

        return load_state_policy(cfg.policy).act
    raise ValueError(f"unknown policy kind {cfg.kind!r}; use 'bc' or 'state'")


def evaluate(cfg: EvalConfig, out: str | Path | None = None, progress: bool = True) -> dict:
    """Run ``cfg.episodes`` episodes; returns (and optionally writes as JSON) success rate and lengths."""
    import torch

    torch.set_num_threads(1)
    act = eval_actor(cfg)
    env = resolve_factory(cfg.env_factory)(cfg.task, profile=cfg.profile, image_size=cfg.image_size,
                                           render=cfg.kind == "bc", seed=cfg.seed)
    t0 = time.time()
    res = run_trials(env, act, cfg.episodes, base=cfg.seed,
                     desc=f"eval {cfg.kind} {cfg.task}/{cfg.profile}" if progress else None)
    summary = {"policy": str(cfg.policy), "kind": cfg.kind, "task": cfg.task, "profile": cfg.profile,
               "episodes": cfg.episodes, "seed": cfg.seed, "success_rate": res["success_rate"],
               "successes": res["successes"], "mean_length": res["mean_length"], "wall_s": time.time() - t0}
    if out is not None:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        Path(out).write_text(json.dumps(summary, indent=2) + "\n")
    return summary
