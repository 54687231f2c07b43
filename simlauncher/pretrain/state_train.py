"""``simlauncher pretrain state``: train the privileged state policy with PPO, resumably.

The loop steps ``num_envs`` non-rendering sim envs in lock-step, runs PPO every ``rollout_steps``
decisions, logs to the run directory, checkpoints every ``checkpoint_every`` updates (non-pickle msgs_py record files)
and, all through training, stores ``hybrid_episodes`` env-0 episodes as MuJoCo states spaced uniformly
in env steps (paper Takeaway 3: "hybrid" demos, rendered afterwards by ``pretrain render``).
"""
from __future__ import annotations

import dataclasses
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from simlauncher.pretrain.envs import EnvFactory, default_env_factory, state_vector
from simlauncher.pretrain.episodes import EpisodeRecorder
from simlauncher.pretrain.runs import RunDir
from simlauncher.pretrain.state_policy import ActorCritic, PPOConfig, RunningNorm, gae, ppo_update, to_env_action
from simlauncher.pretrain.storage import StorageError, load_arrays, save_arrays
from simlauncher.task_spec import TaskSpec, get_task

CKPT_KIND = "state_policy_checkpoint"


@dataclass(frozen=True)
class StateTrainConfig:
    """One state-policy training run."""

    task: str = "pick_place"
    """Task id (simlauncher.task_spec)."""
    profile: str = "twin"
    """Sim profile trained in (the paper pre-trains in the nominal twin)."""
    total_env_steps: int = 400_000
    """Budget in control steps summed over envs."""
    seed: int = 0
    """Seed of torch and of env resets (env i, episode k gets seed*100003 + i*10007 + k)."""
    checkpoint_every: int = 20
    """PPO updates between checkpoints (and curve redraws)."""
    hybrid_episodes: int = 200
    """Env-0 episodes stored as sim states, uniformly over training (0 = none)."""
    success_window: int = 100
    """Finished episodes in the moving success-rate window."""
    ppo: PPOConfig = field(default_factory=PPOConfig)
    """PPO hyper-parameters."""


class EnvPool:
    """``n`` envs stepped in lock-step with action repeat and auto-reset; tracks finished episodes."""

    def __init__(self, factory: EnvFactory, cfg, num_envs: int | None = None, action_repeat: int | None = None):
        # ``cfg`` needs task/profile/seed; the counts default to PPO's (state_sac passes its own).
        self.cfg = cfg
        n = num_envs if num_envs is not None else cfg.ppo.num_envs
        self.action_repeat = action_repeat if action_repeat is not None else cfg.ppo.action_repeat
        self.envs = [factory(cfg.task, profile=cfg.profile, render=False, seed=cfg.seed * 100003 + i) for i in range(n)]
        self.episode_idx = np.zeros(n, np.int64)
        self.obs = np.stack([state_vector(self._reset(i)) for i in range(n)])
        self.returns = np.zeros(n)
        self.max_stage = np.zeros(n, np.int64)  # furthest dense-reward stage reached this episode (diagnostics)
        self.finished: list[tuple[bool, float, int]] = []  # (success, dense return, furthest stage)
        self.recorder: EpisodeRecorder | None = None
        self._want_record: dict | None = None
        self._done_recording = None
        self.env_steps = 0

    def _reset(self, i: int) -> dict:
        seed = self.cfg.seed * 100003 + i * 10007 + int(self.episode_idx[i])
        obs, _ = self.envs[i].reset(seed=seed)
        return obs

    def start_recording(self, meta: dict) -> None:
        """Record env 0's *next* episode (it starts at the next reset)."""
        if self.recorder is None and self._done_recording is None:
            self._want_record = meta

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, list]:
        """Returns next obs (post-reset), summed dense reward, terminated, done, final obs per env."""
        n = len(self.envs)
        rew, term, done = np.zeros(n, np.float32), np.zeros(n, bool), np.zeros(n, bool)
        finals: list = [None] * n
        for i, env in enumerate(self.envs):
            for _ in range(self.action_repeat):
                obs, _r, terminated, truncated, info = env.step(actions[i])
                self.env_steps += 1
                rew[i] += float(info.get("dense_reward", _r))
                self.max_stage[i] = max(self.max_stage[i], int(info.get("stage", 0)))
                if i == 0 and self.recorder is not None:
                    self.recorder.step(env, obs, actions[i], _r, terminated, truncated, info)
                if terminated or truncated:
                    term[i], done[i] = bool(terminated), True
                    self.finished.append((bool(info.get("success", False)), self.returns[i] + rew[i], int(self.max_stage[i])))
                    break
            self.returns[i] += rew[i]
            if done[i]:
                finals[i] = state_vector(obs)
                self.returns[i], self.max_stage[i] = 0.0, 0
                self.episode_idx[i] += 1
                obs = self._reset(i)
                if i == 0:
                    self._roll_recorder(env, obs)
            self.obs[i] = state_vector(obs)
        return self.obs.copy(), rew, term, done, finals

    def _roll_recorder(self, env, obs: dict) -> None:
        if self.recorder is not None:
            self._done_recording = self.recorder.finish()
            self.recorder = None
        meta = self._want_record
        if meta is not None and self._done_recording is None:
            self.recorder = EpisodeRecorder(self.cfg.task, {**meta, "seed": self.cfg.seed * 100003 + int(self.episode_idx[0])})
            self.recorder.start(env, obs)
            self._want_record = None

    def pop_recorded(self):
        ep, self._done_recording = self._done_recording, None
        return ep


class StatePolicy:
    """A trained privileged policy: observation dict → env action (for collection and evaluation)."""

    def __init__(self, model: ActorCritic, norm: RunningNorm, task: TaskSpec):
        self.model, self.norm, self.task = model.eval(), norm, task

    @torch.no_grad()
    def act(self, obs: dict, deterministic: bool = True) -> np.ndarray:
        x = torch.from_numpy(self.norm(state_vector(obs))[None])
        raw, _ = self.model.sample(x, deterministic)
        return to_env_action(raw[0].numpy(), self.task)


def _checkpoint_arrays(model, opt, norm) -> dict[str, np.ndarray]:
    arrays = {f"model.{k}": v.detach().numpy() for k, v in model.state_dict().items()}
    for i, p in enumerate(model.parameters()):
        st = opt.state.get(p, {})
        for k in ("exp_avg", "exp_avg_sq", "step"):
            if k in st:
                arrays[f"opt.{i}.{k}"] = np.asarray(st[k].detach().numpy() if torch.is_tensor(st[k]) else st[k])
    arrays.update({"norm.mean": norm.mean, "norm.var": norm.var, "norm.count": np.asarray([norm.count])})
    return arrays


def _restore(arrays: dict, model, opt, norm) -> None:
    model.load_state_dict({k[6:]: torch.from_numpy(v) for k, v in arrays.items() if k.startswith("model.")})
    for i, p in enumerate(model.parameters()):
        if f"opt.{i}.exp_avg" in arrays:
            opt.state[p] = {k: torch.tensor(arrays[f"opt.{i}.{k}"]) if k == "step" else torch.from_numpy(arrays[f"opt.{i}.{k}"].copy())
                            for k in ("step", "exp_avg", "exp_avg_sq")}
    norm.mean, norm.var, norm.count = arrays["norm.mean"], arrays["norm.var"], float(np.asarray(arrays["norm.count"]).reshape(-1)[0])


def load_state_policy(path: str | Path) -> StatePolicy:
    """Load a state-policy checkpoint (``ckpt_*.rec``) or a run directory (its newest checkpoint)."""
    path = Path(path)
    if path.is_dir():
        latest = RunDir.__new__(RunDir)
        latest.path = path
        ckpt = latest.latest_checkpoint()
        if ckpt is None:
            raise StorageError(f"{path}: no checkpoints/ckpt_*.rec in this run directory; run `pretrain state` first")
        path = ckpt
    arrays, meta = load_arrays(path, expect_kind=CKPT_KIND)
    if meta.get("algo", "ppo") == "sac":  # same file kind, other networks (simlauncher.pretrain.state_sac)
        from simlauncher.pretrain.state_sac import sac_policy_from_checkpoint

        return sac_policy_from_checkpoint(arrays, meta)
    task = get_task(meta["task"])
    model = ActorCritic(int(meta["obs_dim"]), task, PPOConfig(**meta["ppo"]))
    norm = RunningNorm(int(meta["obs_dim"]))
    _restore(arrays, model, torch.optim.Adam(model.parameters()), norm)
    return StatePolicy(model, norm, task)


def _collect_rollout(pool: EnvPool, model: ActorCritic, norm: RunningNorm, cfg: StateTrainConfig):
    T, n = cfg.ppo.rollout_steps, cfg.ppo.num_envs
    buf = {k: [] for k in ("obs", "raw", "logp", "val", "rew", "next_val", "done")}
    task = get_task(cfg.task)
    for _ in range(T):
        norm.update(pool.obs)
        x = torch.from_numpy(norm(pool.obs))
        with torch.no_grad():
            raw, logp = model.sample(x)
            val = model.value(x)
        nobs, rew, term, done, finals = pool.step(to_env_action(raw.numpy(), task))
        boot = np.stack([f if f is not None else o for f, o in zip(finals, nobs)])
        with torch.no_grad():
            nv = model.value(torch.from_numpy(norm(boot))).numpy() * (1.0 - term)
        for k, v in zip(buf, (x.numpy(), raw.numpy(), logp.numpy(), val.numpy(), rew * cfg.ppo.reward_scale, nv, done)):
            buf[k].append(v)
    out = {k: np.stack(v).astype(np.float32) for k, v in buf.items()}
    adv, ret = gae(out["rew"], out["val"], out["next_val"], out["done"], cfg.ppo.gamma, cfg.ppo.gae_lambda)
    flat = lambda a: torch.from_numpy(a.reshape(T * n, *a.shape[2:]))  # noqa: E731
    return {"obs": flat(out["obs"]), "raw": flat(out["raw"]), "logp": flat(out["logp"]), "adv": flat(adv), "ret": flat(ret)}


def _drop_hybrid_after(hybrid_dir: Path, keep: int) -> None:
    """A resumed run restarts at its checkpoint: hybrid episodes saved after it (index >= ``keep``) belong
    to the discarded future, as the truncated log lines do, and would collide with the re-recorded ones."""
    for d in hybrid_dir.glob("ep_*"):
        if d.name[3:].isdigit() and int(d.name[3:]) >= keep:
            shutil.rmtree(d)


def _window_metrics(window: list[tuple[bool, float, int]]) -> dict[str, float]:
    """Success rate, mean dense return and, per stage k >= 1, the fraction of episodes that reached it."""
    stages = np.array([k for _, _, k in window])
    out = {"success_rate": float(np.mean([s for s, _, _ in window])), "dense_return": float(np.mean([r for _, r, _ in window]))}
    out.update({f"reached_stage{k}": float(np.mean(stages >= k)) for k in range(1, int(stages.max()) + 1)})
    return out


def train_state_policy(cfg: StateTrainConfig, run_dir: str | Path, env_factory: EnvFactory = default_env_factory,
                       resume: bool = True, progress: bool = True) -> dict:
    """Train (or resume) a state policy; returns final metrics. Checkpoints land in ``run_dir/checkpoints``."""
    from tqdm import tqdm

    torch.set_num_threads(1)
    torch.manual_seed(cfg.seed)
    run = RunDir(run_dir, cfg, "state", resume=resume)
    task = get_task(cfg.task)
    pool = EnvPool(env_factory, cfg)
    obs_dim = pool.obs.shape[1]
    model = ActorCritic(obs_dim, task, cfg.ppo)
    opt = torch.optim.Adam(model.parameters(), lr=cfg.ppo.lr, eps=1e-5)
    norm = RunningNorm(obs_dim)
    meta_base = {"task": cfg.task, "obs_dim": obs_dim, "ppo": dataclasses.asdict(cfg.ppo), "profile": cfg.profile}
    env_steps, updates, hybrid_saved = 0, 0, 0
    ckpt = run.latest_checkpoint() if resume else None
    if ckpt is not None:
        arrays, meta = load_arrays(ckpt, expect_kind=CKPT_KIND)
        if meta.get("algo", "ppo") != "ppo":
            raise StorageError(f"{ckpt}: a {meta['algo']!r} state checkpoint; resume it with `pretrain state --algo {meta['algo']}`")
        _restore(arrays, model, opt, norm)
        env_steps, updates, hybrid_saved = int(meta["env_steps"]), int(meta["updates"]), int(meta["hybrid_saved"])
        run.truncate_log(env_steps)
        torch.manual_seed(cfg.seed + updates)  # a resumed run is reseeded, not bit-identical
    per_update = cfg.ppo.num_envs * cfg.ppo.rollout_steps * cfg.ppo.action_repeat
    hybrid_dir = run.path / "hybrid"
    _drop_hybrid_after(hybrid_dir, hybrid_saved)
    start_time, start_steps = time.time(), env_steps
    bar = tqdm(total=cfg.total_env_steps, initial=env_steps, desc=f"state {cfg.task}", disable=not progress, unit="step")
    metrics: dict = {}
    while env_steps < cfg.total_env_steps:
        if cfg.hybrid_episodes and env_steps >= hybrid_saved * cfg.total_env_steps / cfg.hybrid_episodes:
            pool.start_recording({"source": "hybrid", "profile": cfg.profile, "train_env_steps": env_steps})
        pool.env_steps = env_steps
        batch = _collect_rollout(pool, model, norm, cfg)
        env_steps = pool.env_steps
        metrics = ppo_update(model, opt, batch, cfg.ppo)
        updates += 1
        ep = pool.pop_recorded()
        if ep is not None and hybrid_saved < cfg.hybrid_episodes:
            ep.save(hybrid_dir / f"ep_{hybrid_saved:05d}")
            hybrid_saved += 1
        window = pool.finished[-cfg.success_window:]
        if window:
            metrics.update(_window_metrics(window))
        metrics["env_steps_per_s"] = (env_steps - start_steps) / max(time.time() - start_time, 1e-9)
        run.log(env_steps, **metrics)
        bar.update(env_steps - bar.n)
        bar.set_postfix(success=f"{metrics.get('success_rate', 0):.2f}", ret=f"{metrics.get('dense_return', 0):.1f}",
                        grasp=f"{metrics.get('reached_stage1', 0):.2f}")
        if updates % cfg.checkpoint_every == 0 or env_steps >= cfg.total_env_steps:
            save_arrays(run.checkpoint_path(env_steps), CKPT_KIND, _checkpoint_arrays(model, opt, norm),
                        {**meta_base, "env_steps": env_steps, "updates": updates, "hybrid_saved": hybrid_saved,
                         "success_rate": metrics.get("success_rate")})
            run.plot(f"state policy — {cfg.task} ({cfg.profile})")
    bar.close()
    return {"env_steps": env_steps, "updates": updates, "hybrid_saved": hybrid_saved, **metrics,
            "wall_s": time.time() - start_time}


# --- diagnostics: what does the policy actually do? ---------------------------------------------------

def stage_trace(policy: StatePolicy, env, seed: int, deterministic: bool = True) -> dict:
    """One episode: the dense-reward stage per control step ("S" on success), its furthest stage and outcome.

    The first thing to read when training success stays low (docs/pretrain.md): the stage string tells a
    policy hovering before the grasp ("000…") from one losing the object while carrying ("1122…0000").
    """
    obs, _ = env.reset(seed=seed)
    stages, info = [], {}
    for _ in range(policy.task.max_episode_steps):
        obs, _r, term, trunc, info = env.step(policy.act(obs, deterministic))
        stages.append("S" if info.get("success") else str(info.get("stage", 0)))
        if term or trunc:
            break
    reached = max((int(c) for c in stages if c != "S"), default=0)
    return {"seed": seed, "success": bool(info.get("success", False)), "steps": len(stages), "max_stage": reached,
            "stages": run_length("".join(stages))}


def run_length(s: str) -> str:
    """``"000112S"`` -> ``"0x3 1x2 2 S"``: a 150-step stage string on one readable line."""
    out, i = [], 0
    while i < len(s):
        j = i
        while j < len(s) and s[j] == s[i]:
            j += 1
        out.append(s[i] if j - i == 1 else f"{s[i]}x{j - i}")
        i = j
    return " ".join(out)


def main(argv: list[str] | None = None) -> int:
    """``python -m simlauncher.pretrain.state_train RUN_OR_CKPT --task T``: print one stage trace per episode."""
    import argparse
    import json

    p = argparse.ArgumentParser(description="Roll out a state policy and print the dense-reward stage per step.")
    p.add_argument("policy", help="state run directory or ckpt_*.rec")
    p.add_argument("--task", default=None, help="task id (default: the checkpoint's)")
    p.add_argument("--profile", default="twin", help="sim profile")
    p.add_argument("--episodes", type=int, default=10, help="episodes (seeds 1000 + k: not the training seeds)")
    p.add_argument("--stochastic", action="store_true", help="sample actions as in training (default: the mean)")
    ns = p.parse_args(argv)
    try:
        policy = load_state_policy(ns.policy)
    except StorageError as exc:
        print(f"error: {exc}")
        return 2
    env = default_env_factory(ns.task or policy.task.name, profile=ns.profile, render=False, seed=0)
    traces = [stage_trace(policy, env, 1000 + k, not ns.stochastic) for k in range(ns.episodes)]
    for t in traces:
        print(json.dumps(t))
    print(json.dumps({"success_rate": float(np.mean([t["success"] for t in traces])),
                      "max_stage_counts": np.bincount([t["max_stage"] for t in traces]).tolist()}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
