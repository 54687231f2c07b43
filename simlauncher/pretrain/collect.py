"""``pretrain collect`` and ``pretrain render``: sim demos as MCAP episode bags.

collect: roll out a policy (the privileged state policy, or ``sim_node``'s scripted expert — the
documented alternative source) in non-rendering envs and store each episode as an un-rendered state bag;
``--success-only`` keeps only successes (and counts the rest).
render: post-render state bags — ``env.set_state(s)`` + ``env.render_observation()`` per step — with a
per-episode random camera pose (``camera_jitter``) and the background masked by ground-truth segmentation
through ``simlauncher.masking.apply_mask``, into bags with the live recorder's topics and types. Hybrid
demos (stored during ``pretrain state``) and collected demos go through the same path (Takeaway 3).
Both use ``workers`` spawn processes, each with its own env (and renderer).
"""
from __future__ import annotations

import math
import multiprocessing as mp
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from simlauncher.masking import apply_mask
from simlauncher.pretrain.envs import default_env_factory, resolve_factory
from simlauncher.pretrain.episodes import SimEpisode, run_episode, write_episode_bag


@dataclass(frozen=True)
class CollectConfig:
    """What ``pretrain collect`` rolls out."""

    task: str = "pick_place"
    """Task id."""
    profile: str = "twin"
    """Sim profile of the rollouts (twin for sim demos; real for the stand-in human demos)."""
    source: str = "expert"
    """'expert', 'expert_human' (scripted expert, human_like=True) or a state-policy checkpoint/run dir."""
    episodes: int = 100
    """Episodes to keep."""
    success_only: bool = True
    """Keep only successful episodes (failures are counted, not stored)."""
    expert_approach: str = "phased"
    """How the scripted expert reaches the grasp point (gripper tasks): 'phased' (hover, then descend) or
    'funnel' (a Markov rule a BC policy can imitate) or 'funnel_slot' (also Markov over the goal;
    sim_node.expert.APPROACHES)."""
    action_noise: float = 0.0
    """Std of Gaussian noise added to the *executed* continuous action dims (clipped to [-1, 1]) while the
    stored label stays the source's action (DART, Laskey et al. 2017): the demos then cover the states a BC
    policy drifts into, each labelled with the correction. 0: plain demos. The gripper command is not
    perturbed."""
    max_attempts_factor: float = 3.0
    """Give up after episodes × factor rollouts (a bad source must not loop forever)."""
    seed: int = 0
    """Episode k is reset with seed ``seed * 1_000_003 + k``."""
    workers: int = 2
    """Spawn processes (each its own env); 2 = both cores of the reference machine."""
    env_factory: str = ""
    """'module:function' env factory; empty = sim_node.env.SimLauncherEnv."""
    expert_factory: str = ""
    """'module:function(env, task, rng, human_like) -> act(obs)'; empty = sim_node.expert.ScriptedExpert."""
    object_start_scale: float = 1.0
    """Draw the object's start in a square this many times the task's (sim_node.env.EnvConfig.object_start_scale):
    > 1 puts demos beyond the edges of the square the evaluation and `real` use. 1: the task's square."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.object_start_scale) and self.object_start_scale > 0):
            raise ValueError(f"object_start_scale must be a finite number > 0, got {self.object_start_scale}")
        if self.object_start_scale != 1.0 and self.env_factory:
            raise ValueError("object_start_scale sets the default sim env's start square; a custom env_factory "
                             f"({self.env_factory!r}) must set its own, so leave object_start_scale at 1")


@dataclass(frozen=True)
class RenderConfig:
    """How ``pretrain render`` turns state bags into image bags."""

    task: str = "pick_place"
    """Task id (bags of another task are rejected)."""
    profile: str = "twin"
    """Sim profile used for rendering (lighting/colours of that profile)."""
    image_size: int = 128
    """Rendered square resolution (the encoder resizes to 64²)."""
    jitter_pos_m: float = 0.01
    """Per-episode camera position randomisation, ± metres (small, as the paper's camera randomisation)."""
    jitter_angle_deg: float = 2.0
    """Per-episode camera orientation randomisation, ± degrees."""
    success_only: bool = False
    """Render only successful episodes (counted skips)."""
    seed: int = 0
    """Render of episode k resets the env (camera jitter draw) with ``seed * 1_000_003 + k``."""
    workers: int = 2
    """Spawn processes, each with its own renderer."""
    env_factory: str = ""
    """'module:function' env factory; empty = sim_node.env.SimLauncherEnv."""


def _expert_policy(cfg: CollectConfig, env, rng):
    human = cfg.source == "expert_human"
    if cfg.expert_factory:
        return resolve_factory(cfg.expert_factory)(env, cfg.task, rng, human)
    from sim_node.expert import ScriptedExpert

    expert = ScriptedExpert(cfg.task, human_like=human, rng=rng, approach=cfg.expert_approach)  # fresh per episode
    return lambda obs: expert.act(env)  # the expert reads privileged sim state from the env itself


def _noise(cfg: CollectConfig, seed: int):
    """DART perturbation of the executed action (``CollectConfig.action_noise``), seeded per episode; None: off."""
    if cfg.action_noise <= 0:
        return None
    from simlauncher.task_spec import get_task

    n_cont = get_task(cfg.task).continuous_dim
    rng = np.random.default_rng([seed, 0xDA27])  # its own stream: the expert's rng draws stay as without noise

    def perturb(action: np.ndarray) -> np.ndarray:
        out = action.copy()
        out[:n_cont] = np.clip(out[:n_cont] + rng.normal(0.0, cfg.action_noise, n_cont), -1.0, 1.0)
        return out

    return perturb


def _collect_env(cfg: CollectConfig):
    """The rollout env (no rendering: ``pretrain render`` draws the images later, from the stored states)."""
    if cfg.object_start_scale == 1.0:
        return resolve_factory(cfg.env_factory)(cfg.task, profile=cfg.profile, render=False, seed=cfg.seed)
    from sim_node.env import EnvConfig

    return default_env_factory(cfg.task, profile=cfg.profile, render=False, seed=cfg.seed,
                               config=EnvConfig(object_start_scale=cfg.object_start_scale))


def _collect_worker(args) -> tuple[list[str], int, int]:
    cfg, out_dir, indices, stop_after = args
    import torch

    torch.set_num_threads(1)
    env = _collect_env(cfg)
    state_policy = None
    if cfg.source not in ("expert", "expert_human"):
        from simlauncher.pretrain.state_train import load_state_policy

        state_policy = load_state_policy(cfg.source)
    saved, failed, attempts = [], 0, 0
    for k in indices:
        if len(saved) >= stop_after:
            break
        attempts += 1
        seed = cfg.seed * 1_000_003 + int(k)
        rng = np.random.default_rng(seed)
        act = state_policy.act if state_policy is not None else _expert_policy(cfg, env, rng)
        meta = {"source": cfg.source, "profile": cfg.profile}
        if cfg.action_noise > 0:
            meta["action_noise"] = cfg.action_noise
        if cfg.expert_factory:
            meta["expert_factory"] = cfg.expert_factory
        if cfg.object_start_scale != 1.0:
            meta["object_start_scale"] = cfg.object_start_scale
        ep = run_episode(env, cfg.task, act, seed, meta, perturb=_noise(cfg, seed))
        if cfg.success_only and not ep.success:
            failed += 1
            continue
        path = Path(out_dir) / f"ep_{int(k):06d}"
        if path.exists():
            shutil.rmtree(path)  # a half-written bag from an interrupted run (the reader would reject it)
        ep.save(path)
        saved.append(str(path))
    return saved, failed, attempts


def _shard_pool(worker, jobs: list, n_workers: int, progress_desc: str, total: int):
    from tqdm import tqdm

    bar = tqdm(total=total, desc=progress_desc, unit="ep")
    results = []
    if n_workers <= 1:
        for job in jobs:
            results.append(worker(job))
            bar.update(len(results[-1][0]))
    else:
        with mp.get_context("spawn").Pool(n_workers) as pool:
            for res in pool.imap_unordered(worker, jobs):
                results.append(res)
                bar.update(len(res[0]))
    bar.close()
    return results


def collect_demos(cfg: CollectConfig, out_dir: str | Path) -> dict:
    """Collect ``cfg.episodes`` state bags into ``out_dir``; resumable (existing complete bags count)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    done = sorted(p for p in out.glob("ep_*") if (p / "metadata.yaml").is_file())
    need = cfg.episodes - len(done)
    if need <= 0:
        return {"saved": len(done), "new": 0, "failed": 0, "attempts": 0}
    max_k = int(cfg.episodes * cfg.max_attempts_factor)
    start = max((int(p.name[3:]) + 1 for p in done), default=0)
    workers = max(1, min(cfg.workers, need))
    # Worker w tries indices start+w, start+w+workers, ...; each stops after its share of successes.
    share = [need // workers + (1 if w < need % workers else 0) for w in range(workers)]
    jobs = [(cfg, str(out), list(range(start + w, start + max_k, workers)), share[w]) for w in range(workers)]
    results = _shard_pool(_collect_worker, jobs, workers, f"collect {cfg.task}", need)
    new = sum(len(r[0]) for r in results)
    failed, attempts = sum(r[1] for r in results), sum(r[2] for r in results)
    if len(done) + new < cfg.episodes:
        print(f"collect: only {len(done) + new}/{cfg.episodes} episodes kept after {attempts} attempts "
              f"({failed} failures discarded); the source succeeds too rarely — raise --max-attempts-factor or improve it")
    return {"saved": len(done) + new, "new": new, "failed": failed, "attempts": attempts}


def render_episode(env, ep: SimEpisode, seed: int) -> list[dict]:
    """Masked frames of every stored state: reset (draws the camera jitter), then set_state + render."""
    env.reset(seed=int(seed))
    frames = []
    for state in ep.sim_states:
        env.set_state(state)
        obs = env.render_observation()
        frames.append({cam: apply_mask(obs["images"][cam], obs["masks"][cam]) for cam in obs["images"]})
    return frames


def _render_worker(args) -> tuple[list[str], int, int]:
    cfg, jobs = args
    env = resolve_factory(cfg.env_factory)(cfg.task, profile=cfg.profile, image_size=cfg.image_size, render=True,
                                           camera_jitter=(cfg.jitter_pos_m, cfg.jitter_angle_deg), seed=cfg.seed)
    written, skipped, frames = [], 0, 0
    for src, dst, k in jobs:
        ep = SimEpisode.load(src, cfg.task)
        if cfg.success_only and not ep.success:
            skipped += 1
            continue
        images = render_episode(env, ep, cfg.seed * 1_000_003 + k)
        frames += len(images) * len(images[0])
        if Path(dst).exists():
            shutil.rmtree(dst)
        write_episode_bag(dst, ep, images, {"rendered": True, "camera_jitter": [cfg.jitter_pos_m, cfg.jitter_angle_deg],
                                            "render_profile": cfg.profile, "image_size": cfg.image_size,
                                            "source_bag": str(src)})
        written.append(dst)
    return written, skipped, frames


def render_demos(cfg: RenderConfig, sources: list[str | Path], out_dir: str | Path) -> dict:
    """Post-render every state bag in ``sources`` into ``out_dir`` (same names); resumable."""
    from msgs_py.bag_io import find_bags

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    bags = find_bags(sources)
    todo = [(str(b), str(out / b.name), k) for k, b in enumerate(bags) if not (out / b.name / "metadata.yaml").is_file()]
    workers = max(1, min(cfg.workers, len(todo)))
    jobs = [(cfg, todo[w::workers]) for w in range(workers)] if todo else []
    results = _shard_pool(_render_worker, jobs, workers, f"render {cfg.task}", len(todo)) if jobs else []
    return {"found": len(bags), "already_rendered": len(bags) - len(todo), "rendered": sum(len(r[0]) for r in results),
            "skipped_failed": sum(r[1] for r in results), "frames": sum(r[2] for r in results)}
