"""Evaluation trials for the agent a learner node trained over ROS, on the in-process runs' scenes.

``simlauncher train`` evaluates its agent every ``eval_every`` steps on 20 held-out scenes (rl/evaluation.py);
a run over ROS has only its training episodes, which carry exploration. This reads the learner's last
checkpoint (``run_dir/checkpoint``: networks and ``learner.json`` with the node's config), builds the acting
policy exactly as the actor node does (``actor_node.policy.ActorPolicy``: the same BC export, method and
``agent_overrides``), and runs the same deterministic trials — argmax over Q, the actor's mean action — on the
same scenes in a sim profile. The number is then comparable with the evaluation column of an in-process run.
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from simlauncher.masking import masked_images
from simlauncher.rl.evaluation import EVAL_SEED, run_trials
from simlauncher.task_spec import get_task


@dataclass(frozen=True)
class LearnerEvalConfig:
    """``evaluate_learner``: evaluation trials of a learner checkpoint's agent."""

    learner: str = ""
    """The learner node's run_dir (holds ``checkpoint/agent.slrc`` and ``checkpoint/learner.json``)."""
    trials: int = 20
    """Evaluation episodes, scene k = ``eval_scene_seed(k)`` (the in-process runs' 20 scenes)."""
    profile: str = "real"
    """Sim profile that plays the robot (`real`: the reality gap, as in issue 9's tables)."""
    image_size: int = 64
    """Render size; the sim node's ``image_size`` in the stack the learner trained with."""
    env_factory: str = ""
    """'module:function' env factory (tests); empty = sim_node.env.SimLauncherEnv."""


def learner_policy(learner_dir: str | Path):
    """(``ActorPolicy`` holding the checkpoint's weights, the learner's state dict) for ``learner_dir``."""
    from actor_node.policy import ActorPolicy
    from learner_node.checkpoint import load_agent_checkpoint

    arrays, state = load_agent_checkpoint(Path(learner_dir))
    cfg = state.get("config") or {}
    missing = [k for k in ("task", "method", "bc_policy") if not cfg.get(k)]
    if missing:
        raise ValueError(f"{learner_dir}: learner.json has no {missing} in its config (a checkpoint from before "
                         "the config was recorded); it cannot say which policy to build")
    policy = ActorPolicy(get_task(cfg["task"]), cfg["method"], cfg["bc_policy"], seed=int(cfg.get("seed", 0)),
                         agent_overrides=cfg.get("agent_overrides", ""))
    # "updates": the agent's own count (offline warm-start updates included), as the weights records carry it
    policy.load_weights(arrays, {"version": state.get("version", 0), "env_steps": state.get("env_steps", 0),
                                 "updates": int(np.asarray(arrays["num_updates"]).reshape(()))})
    return policy, state


def evaluate_learner(cfg: LearnerEvalConfig, out: str | Path | None = None, progress: bool = True) -> dict:
    """Run ``cfg.trials`` deterministic episodes of the learner's agent; returns (and writes) the summary."""
    import torch

    from actor_node.observation import Observation
    from simlauncher.pretrain.envs import resolve_factory

    torch.set_num_threads(1)
    policy, state = learner_policy(cfg.learner)
    task = state["config"]["task"]

    def act(obs: dict):
        return policy.act(Observation(0, masked_images(obs), obs["proprio"], False, 0), "eval")[0]

    env = resolve_factory(cfg.env_factory)(task, profile=cfg.profile, image_size=cfg.image_size, render=True,
                                           seed=EVAL_SEED)
    t0 = time.time()
    try:
        res = run_trials(env, act, cfg.trials, desc=f"eval learner {task}/{cfg.profile}" if progress else None)
    finally:
        if hasattr(env, "close"):
            env.close()
    summary = {"learner": str(cfg.learner), "task": task, "method": state["config"]["method"],
               "agent_overrides": state["config"].get("agent_overrides", ""), "env_steps": state.get("env_steps"),
               "updates": state.get("updates"), "weights_version": state.get("version"), "profile": cfg.profile,
               **res, "wall_s": round(time.time() - t0, 1)}
    if out is not None:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        Path(out).write_text(json.dumps(summary, indent=2) + "\n")
    return summary
