"""Experiment inputs that pre-training does not produce: D_real (BC rollouts in `real`) and IBRL's human-BC.

* ``collect_bc_rollouts``: the sim-pretrained BC policy acts in the `real` profile (the stand-in for the
  physical robot) on masked images, exactly as the actor would; successful episodes are written as
  image bags (the same topics as live recording, plus sim states), failures are counted (paper §III-C:
  D_real = 20 *successful* BC rollouts on the real robot).
* ``train_head_bc``: IBRL's BC proposer trained on the 20 human demos. The paper's protocol keeps one
  frozen encoder for all methods, so the head is fit on the sim-pretrained encoder's features of the
  human demos (encoder frozen, features computed once, no image augmentation — it would be a no-op
  on cached features), and exported with that same encoder via ``save_bc_export``.
"""
from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from simlauncher.masking import masked_images
from simlauncher.task_spec import get_task


@dataclass(frozen=True)
class RolloutConfig:
    """``collect_bc_rollouts``: BC policy rollouts kept as D_real."""

    bc: str = ""
    """BC export (bc_policy.rec) or BC run dir that acts."""
    task: str = "pick_place"
    """Task id."""
    profile: str = "real"
    """Sim profile that plays the physical robot."""
    successes: int = 20
    """Successful episodes to keep (paper: 20)."""
    max_attempts: int = 200
    """Stop after this many rollouts even if fewer succeeded (a weak policy must not loop forever)."""
    image_size: int = 64
    """Render size (the frames stored in the bags)."""
    seed: int = 777
    """Episode k resets with seed ``seed * 1_000_003 + k`` (distinct from demo and evaluation seeds)."""


def _rollout(env, actor, task: str, seed: int):
    from simlauncher.pretrain.episodes import EpisodeRecorder

    obs, _ = env.reset(seed=seed)
    base = getattr(env, "unwrapped", env)  # get_state lives on the sim env, not on gymnasium wrappers
    rec = EpisodeRecorder(task, {"source": "bc_rollout", "seed": int(seed)})
    rec.start(base, obs)
    frames = [masked_images(obs)]
    while True:
        action = np.asarray(actor.act({"images": frames[-1], "proprio": obs["proprio"]}), np.float32)
        obs, reward, term, trunc, info = env.step(action)
        rec.step(base, obs, action, reward, term, trunc, info)
        frames.append(masked_images(obs))
        if term or trunc:
            return rec.finish(), frames


def collect_bc_rollouts(cfg: RolloutConfig, out: str | Path, env_factory: str = "", progress: bool = True) -> dict:
    """Roll the BC policy out until ``cfg.successes`` successes (or ``max_attempts``); resumable by bag count."""
    from tqdm import tqdm

    from simlauncher.pretrain.bc import BCActor
    from simlauncher.pretrain.envs import resolve_factory
    from simlauncher.pretrain.episodes import write_episode_bag

    torch.set_num_threads(1)
    if not cfg.bc:
        raise ValueError("rollouts need --bc <BC export or run dir> (from `simlauncher pretrain bc`)")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    state_path = out / "rollouts.json"
    done = json.loads(state_path.read_text()) if state_path.is_file() else {"attempts": 0, "kept": [], "lengths": []}
    actor = BCActor(cfg.bc, cfg.task)
    env = resolve_factory(env_factory)(cfg.task, profile=cfg.profile, image_size=cfg.image_size, render=True, seed=cfg.seed)
    t0 = time.time()
    bar = tqdm(total=cfg.successes, initial=len(done["kept"]), desc=f"bc rollouts {cfg.task}/{cfg.profile}", disable=not progress)
    while len(done["kept"]) < cfg.successes and done["attempts"] < cfg.max_attempts:
        k = done["attempts"]
        ep, frames = _rollout(env, actor, cfg.task, cfg.seed * 1_000_003 + k)
        if ep.success:
            name = f"ep_{k:06d}"
            write_episode_bag(out / name, ep, frames, {"source": "bc_rollout", "profile": cfg.profile})
            done["kept"].append(name)
            bar.update(1)
        done["attempts"], done["lengths"] = k + 1, done["lengths"] + [len(ep)]
        state_path.write_text(json.dumps(done))  # after the bag: a crash re-runs at most one episode
    bar.close()
    if hasattr(env, "close"):
        env.close()
    return {"out": str(out), "successes": len(done["kept"]), "attempts": done["attempts"],
            "success_rate": len(done["kept"]) / max(done["attempts"], 1), "mean_length": float(np.mean(done["lengths"] or [0])),
            "wall_s": time.time() - t0, "config": asdict(cfg)}


@dataclass(frozen=True)
class HeadBCConfig:
    """``train_head_bc``: a BC head on a frozen encoder's features."""

    encoder: str = ""
    """BC export whose (frozen) encoder is used — the sim-pretrained one."""
    task: str = "pick_place"
    """Task id."""
    steps: int = 3000
    """Gradient steps (an MLP on cached features: thousands per second)."""
    batch_size: int = 256
    """Minibatch size."""
    lr: float = 3e-4
    """Adam learning rate (same as pretrain bc)."""
    weight_decay: float = 1e-4
    """AdamW weight decay (same as pretrain bc)."""
    gripper_weight: float = 1.0
    """Gripper cross-entropy weight (same as pretrain bc)."""
    head_hidden: tuple[int, ...] = (256, 256)
    """BCHead hidden sizes (same network size as the sim BC head)."""
    seed: int = 0
    """torch seed."""


def _demo_states(sources, task, encoder):
    from msgs_py.bag_io import find_bags, read_episode_bag
    from simlauncher.nn.features import FeatureExtractor

    bags = find_bags(list(sources))
    if not bags:
        raise FileNotFoundError(f"no episode bags match {list(sources)}")
    ext = FeatureExtractor(encoder, task)
    states, actions = [], []
    for p in bags:
        ep = read_episode_bag(p, task)
        st = ext.states({c: ep.images[c][:-1] for c in task.cameras}, ep.proprio[:-1])
        states.append(st)
        actions.append(np.asarray(ep.actions, np.float32))
    return torch.from_numpy(np.concatenate(states)), torch.from_numpy(np.concatenate(actions)), len(bags)


def train_head_bc(cfg: HeadBCConfig, sources, out: str | Path) -> dict:
    """Fit a BCHead on frozen-encoder states of the bags in ``sources``; export encoder + head to ``out``."""
    from simlauncher.nn.heads import BCHead, gripper_index
    from simlauncher.rl.bc_io import load_bc_export, save_bc_export

    torch.set_num_threads(1)
    torch.manual_seed(cfg.seed)
    if not cfg.encoder:
        raise ValueError("head BC needs --encoder <BC export> (the sim-pretrained encoder to keep frozen)")
    task = get_task(cfg.task)
    encoder, _ = load_bc_export(cfg.encoder, task)
    x, y, n_eps = _demo_states(sources, task, encoder)
    head = BCHead(x.shape[1], task, tuple(cfg.head_hidden))
    opt = torch.optim.AdamW(head.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    gen, t0, stats = torch.Generator().manual_seed(cfg.seed), time.time(), {}
    for _ in range(cfg.steps):
        idx = torch.randint(0, len(x), (min(cfg.batch_size, len(x)),), generator=gen)
        mean, logits = head(x[idx])
        loss = mse = F.mse_loss(mean, y[idx, : task.continuous_dim])
        stats = {"mse": float(mse.detach())}
        if logits is not None:
            tgt = gripper_index(y[idx, task.continuous_dim])
            ce = F.cross_entropy(logits, tgt)
            loss = loss + cfg.gripper_weight * ce
            stats.update(gripper_ce=float(ce.detach()), gripper_acc=float((logits.argmax(-1) == tgt).float().mean()))
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    meta = {"head_bc_config": json.loads(json.dumps(asdict(cfg))), "demos": n_eps, "pairs": int(len(x)),
            "frozen_encoder_from": str(cfg.encoder)}
    save_bc_export(out, encoder, head, task, meta)
    return {"export": str(out), "demos": n_eps, "pairs": int(len(x)), "steps": cfg.steps, **stats,
            "wall_s": time.time() - t0}
