"""Evaluation trials during training: the current policy acts deterministically on held-out scenes.

The paper's Table I reports, per task, the earliest checkpoint at which SimLauncher succeeds in 20 of 20
evaluation trials. Training episodes are a poor stand-in: they carry exploration noise and the proposal's
soft choice (β < ∞). Here every method is evaluated on the *same* scenes (episode k resets with seed
``EVAL_SEED * 1_000_003 + k``, the scenes of ``simlauncher pretrain eval``), so methods are compared pairwise
on identical initial conditions, with the actor's mean action and the proposal's argmax over Q (β = ∞).
Trials run on a separate env and take no env steps from the training budget (on a robot they cost
robot time; the robot-time axis of the curves counts training episodes only).
"""
from __future__ import annotations

from typing import Callable

import numpy as np

EVAL_SEED = 12345
"""Base seed of the evaluation scenes (= EvalConfig.seed of `pretrain eval`, distinct from training seeds)."""


def eval_scene_seed(k: int, base: int = EVAL_SEED) -> int:
    """Reset seed of evaluation episode ``k``."""
    return base * 1_000_003 + k


def run_trials(env, act: Callable[[dict], np.ndarray], trials: int, base: int = EVAL_SEED,
               desc: str | None = None, per_trial: bool = False) -> dict:
    """``trials`` episodes of ``act(obs) -> action`` on ``env``, episode k on scene ``eval_scene_seed(k, base)``;
    returns successes, success rate and mean length (and with ``per_trial`` each episode's success, in scene
    order). ``desc``: show a progress bar with this label. The one episode loop behind evaluation trials,
    ``pretrain eval`` and the SAC state policy's checkpoint evaluation."""
    if trials <= 0:
        raise ValueError(f"evaluation needs at least one trial, got {trials}")
    from tqdm import tqdm

    results = [run_trial(env, act, eval_scene_seed(k, base)) for k in tqdm(range(trials), desc=desc, disable=desc is None)]
    successes = sum(s for s, _ in results)
    summary = {"trials": trials, "successes": successes, "success_rate": successes / trials,
               "mean_length": float(np.mean([n for _, n in results]))}
    return {**summary, "per_trial": [s for s, _ in results]} if per_trial else summary


def run_trial(env, act: Callable[[dict], np.ndarray], seed: int) -> tuple[int, int]:
    """One episode of ``act`` from ``env.reset(seed=seed)`` to its end; returns (success 0/1, length in steps).
    Success is the env's ``info["success"]``, or termination where the env does not report it."""
    obs, _ = env.reset(seed=seed)
    n, done, info, term = 0, False, {}, False
    while not done:
        obs, _, term, trunc, info = env.step(act(obs))
        n, done = n + 1, term or trunc
    return int(bool(info.get("success", term))), n
