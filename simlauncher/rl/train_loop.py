"""In-process RL training on the sim env: ``run_training(cfg) -> TrainResults`` (also the experiment runner's entry).

One control step: obs → masked images (``simlauncher.masking.apply_mask``) → frozen-encoder state →
ActionProposal (RL vs BC) → env.step → the transition goes to R (and to the EpisodeCollector that
appends successful episodes to D_real) → UTD minibatches with exact mix counts → ``agent.update``.
Each frame is encoded once: s' of step t is reused as s of step t+1.
"""
from __future__ import annotations

import json
import os
import shutil
import sys
import time
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Callable

import numpy as np
import torch

from simlauncher.machine import machine_info, utc_now
from simlauncher.masking import masked_images
from simlauncher.nn.encoder import EncoderConfig, ImageEncoder
from simlauncher.nn.features import FeatureExtractor
from simlauncher.rl.agent import Agent
from simlauncher.rl.arrays import load_npz, save_npz_atomic
from simlauncher.rl.bc_io import load_bc_export
from simlauncher.rl.buffers import EpisodeCollector, MixedSampler, ReplayBuffer
from simlauncher.rl.config import AgentConfig, BetaConfig, MixConfig
from simlauncher.rl.methods import method_config, needs_bc
from simlauncher.rl.proposal import ActionProposal, BetaSchedule
from simlauncher.rl.evaluation import EVAL_SEED, run_trials
from simlauncher.rl.train_log import EVAL_COLUMNS, EpisodeLog, read_csv, write_csv_atomic
from simlauncher.rl.warm_start import warm_start
from simlauncher.task_spec import TaskSpec, get_task


@dataclass(frozen=True)
class TrainConfig:
    """One in-process training run."""

    task: str = "pick_place"
    """Task name (simlauncher.task_spec)."""
    method: str = "simlauncher"
    """simlauncher | ibrl | rlpd | no_sim_demo | no_real_demo | no_action_proposal | bc."""
    profile: str = "real"
    """Sim profile the RL runs in ('real' = the reality-gap stand-in for the real robot)."""
    seed: int = 0
    """Seed of env, agent, sampler and proposal."""
    steps: int = 10_000
    """Total env steps (a resumed run continues up to this number)."""
    image_size: int = 128
    """Rendered image size (the encoder resizes to its own input size)."""
    sim_demos: tuple[str, ...] = ()
    """Bag paths/globs for D_sim."""
    real_demos: tuple[str, ...] = ()
    """Bag paths/globs for D_real (SimLauncher) or the human demos (IBRL / RLPD)."""
    bc: str | None = None
    """BC export file (frozen encoder + BC head) from pre-training."""
    encoder: str | None = None
    """BC export whose encoder is used when ``bc`` is not given (e.g. RLPD)."""
    random_encoder: bool = False
    """Allow a randomly initialised encoder when neither bc nor encoder is given (tests, debugging)."""
    out_dir: str = "runs/train/run"
    """Run folder: episodes.csv, curve.png, checkpoints."""
    warmup_steps: int = 500
    """Online transitions in R before the first update."""
    utd: int = 1
    """Update-to-data ratio (critic minibatches per env step)."""
    batch_size: int = 256
    """Minibatch size."""
    beta_anneal_steps: int = 20_000
    """Env steps over which the proposal β goes from β0 to ∞."""
    buffer_capacity: int = 100_000
    """Capacity of R and of D_real (which grows with successes)."""
    checkpoint_every: int = 2000
    """Env steps between checkpoints (also one at the end)."""
    log_window: int = 20
    """Episodes in the running success rate / length."""
    resume: bool = True
    """Continue from the latest checkpoint in out_dir when there is one."""
    agent_overrides: dict = field(default_factory=dict)
    """AgentConfig field overrides (e.g. smaller networks for tests, warm-start settings for probes)."""
    progress: bool = False
    """Show tqdm bars for the warm start (the episode log is the progress of the online phase)."""
    eval_every: int = 0
    """Env steps between evaluation trials of the current policy (and one before the first step); 0: none.
    Deterministic, on the held-out scenes of simlauncher/rl/evaluation.py, outside the env-step budget."""
    eval_trials: int = 20
    """Episodes per evaluation (paper Table I: 20 trials)."""


@dataclass
class TrainResults:
    """What a run returns to its caller (experiment runner, CLI)."""

    env_steps: int
    episodes: int
    updates: int
    success_rate: float
    """Running success rate over the last ``log_window`` episodes at the end."""
    mean_length: float
    csv: str
    png: str | None
    checkpoint: str | None
    wall_s: float
    buffer_sizes: dict
    buffer_memory_bytes: int
    evals: list = field(default_factory=list)
    """Evaluation rows (env_step, updates, trials, successes, success_rate, mean_length); empty without eval_every."""


class MissingInput(ValueError):
    """A method needs an input (BC export, demos, encoder) that the config does not give."""


def _load_episodes(globs: tuple[str, ...], task: TaskSpec, name: str, what: str) -> list:
    from simlauncher.rl.demo_bags import read_demo_episodes

    # D_real: successes only (a warning names failed ones); a hybrid D_sim holds failures on purpose
    warn = (lambda msg: print(f"warning: {msg}", file=sys.stderr)) if name == "real" else None
    episodes = read_demo_episodes(list(globs), task, name, warn)
    if not episodes:
        raise MissingInput(f"{what}: no episode bags match {list(globs)}")
    return episodes


def _encoder_and_bc(cfg: TrainConfig, task: TaskSpec, agent_cfg: AgentConfig):
    if needs_bc(agent_cfg) and not cfg.bc:
        raise MissingInput(f"method {cfg.method!r} needs a BC policy: pass --bc <bc export> (from `simlauncher pretrain bc`)")
    if cfg.bc:
        encoder, bc = load_bc_export(cfg.bc, task)
        return encoder, bc if needs_bc(agent_cfg) else None
    if cfg.encoder:
        return load_bc_export(cfg.encoder, task)[0], None
    if not cfg.random_encoder:
        raise MissingInput("no encoder: pass --bc or --encoder <bc export>, or --random-encoder for a debugging run")
    torch.manual_seed(cfg.seed)
    return ImageEncoder(EncoderConfig(num_cameras=len(task.cameras))), None


def _demo_buffers(cfg: TrainConfig, task: TaskSpec, mix: MixConfig, ext: FeatureExtractor,
                  gamma: float) -> dict[str, ReplayBuffer]:
    fr = mix.as_dict()
    bufs: dict[str, ReplayBuffer] = {}
    for name, globs, flag in (("sim", cfg.sim_demos, "--sim-demos"), ("real", cfg.real_demos, "--real-demos")):
        if fr.get(name, 0) == 0:
            continue
        if not globs:
            raise MissingInput(f"method {cfg.method!r} samples {fr[name]:.0%} from {name!r} demos: pass {flag} <bag glob>")
        eps = _load_episodes(globs, task, name, flag)
        cap = sum(e.num_steps for e in eps) + (cfg.buffer_capacity if name == "real" and mix.append_success_to_real else 0)
        bufs[name] = ReplayBuffer.from_episodes(eps, ext, capacity=cap, name=f"D_{name}", gamma=gamma)
    return bufs


def _default_env_factory(cfg: TrainConfig):
    def make(seed: int):
        os.environ.setdefault("MUJOCO_GL", "egl")
        from sim_node.env import SimLauncherEnv

        return SimLauncherEnv(cfg.task, profile=cfg.profile, image_size=cfg.image_size, render=True, seed=seed)
    return make


def obs_to_state(obs: dict, ext: FeatureExtractor) -> np.ndarray:
    """Mask each camera image with its mask (when the obs carries masks) and encode: the policy input."""
    return ext.obs_to_state({"images": masked_images(obs), "proprio": obs["proprio"]})


class _Run:
    """Everything one training run holds; methods are the loop's steps."""

    def __init__(self, cfg: TrainConfig, env_factory: Callable | None):
        self.wall_before, self.t_start = 0.0, time.perf_counter()  # wall time of earlier invocations (resumes)
        torch.set_num_threads(1)
        self.cfg, self.task = cfg, get_task(cfg.task)
        overrides = dict(utd=cfg.utd, batch_size=cfg.batch_size, **cfg.agent_overrides)
        self.agent_cfg, self.mix = method_config(cfg.method, self.task, **overrides)
        self.agent_cfg = _with_beta(self.agent_cfg, cfg.beta_anneal_steps)
        encoder, self.bc = _encoder_and_bc(cfg, self.task, self.agent_cfg)
        self.ext = FeatureExtractor(encoder, self.task)
        self.out = Path(cfg.out_dir)
        self.buffers = _demo_buffers(cfg, self.task, self.mix, self.ext, self.agent_cfg.gamma)
        self.buffers["online"] = ReplayBuffer(cfg.buffer_capacity, self.ext.state_dim, self.task.action_dim, name="R")
        if self.mix.append_success_to_real and "real" not in self.buffers:
            self.buffers["real"] = ReplayBuffer(cfg.buffer_capacity, self.ext.state_dim, self.task.action_dim, name="D_real")
        self.agent = Agent(self.agent_cfg, self.task, self.ext.state_dim, self.bc, seed=cfg.seed) if self.agent_cfg.rl_enabled else None
        self.sampler = MixedSampler(self.buffers, self.mix.as_dict(), cfg.batch_size, seed=cfg.seed)
        use_prop = self.agent_cfg.action_proposal and self.agent is not None
        self.proposal = ActionProposal(self.agent, self.bc if use_prop else None, BetaSchedule(self.agent_cfg.beta), cfg.seed)
        # evaluation has its own proposal (own RNG), so trials never shift the training run's random stream
        self.eval_proposal = ActionProposal(self.agent, self.bc if use_prop else None, BetaSchedule(self.agent_cfg.beta))
        self.evals: list[dict] = []
        self.eval_env = None
        self.collector = EpisodeCollector(self.buffers.get("real") if self.mix.append_success_to_real else None,
                                          online=self.buffers["online"], gamma=self.agent_cfg.gamma)
        self.log = EpisodeLog(self.out / "episodes.csv", cfg.log_window)
        self.env_step, self.episode_id, self.metrics = 0, 0, {}
        self.env_factory = env_factory or _default_env_factory(cfg)

    # ---------------------------------------------------------------- acting
    def act(self, state: np.ndarray) -> tuple[np.ndarray, str]:
        if self.agent is None:
            return self.bc.act(state[None])[0], "bc"
        res = self.proposal.propose(state, self.env_step)
        return res.action, res.source

    def run_episode(self, env) -> None:
        obs, _ = env.reset(seed=self.cfg.seed * 100_003 + self.episode_id)
        state, n, bc_steps, success = obs_to_state(obs, self.ext), 0, 0, False
        done = False
        while not done and self.env_step < self.cfg.steps:
            action, source = self.act(state)
            obs, reward, term, trunc, info = env.step(action)
            next_state = obs_to_state(obs, self.ext)
            row = (state, action, reward, term, trunc, next_state, self.episode_id)
            if not info.get("sim_unstable"):  # a diverged step: MuJoCo reset the state, s' is not its outcome
                self.collector.add(*row, online_index=self.buffers["online"].add(*row))
            state, n, self.env_step = next_state, n + 1, self.env_step + 1
            bc_steps += source == "bc"
            success, done = bool(info.get("success", term)), term or trunc
            self.maybe_update()
            if self.cfg.eval_every and self.env_step % self.cfg.eval_every == 0:
                self.evaluate()
            if self.env_step % self.cfg.checkpoint_every == 0:
                self.checkpoint()
        if done:  # an episode cut by the step budget is not logged (it neither succeeded nor timed out)
            self.collector.end_episode(success)
            self.log.add(self.env_step, success, n, bc_steps / max(n, 1), self.updates, self.metrics)
        self.collector.discard()
        self.episode_id += 1

    def evaluate(self) -> dict:
        """``eval_trials`` deterministic episodes of the current policy on a separate env (evaluation.py)."""
        if self.eval_env is None:
            self.eval_env = self.env_factory(EVAL_SEED)
        row = {"env_step": self.env_step, "updates": self.updates,
               **run_trials(self.eval_env, self.eval_act, self.cfg.eval_trials)}
        self.evals.append(row)
        return row

    def eval_act(self, obs: dict) -> np.ndarray:
        state = obs_to_state(obs, self.ext)
        if self.agent is None:
            return self.bc.act(state[None])[0]
        return self.eval_proposal.propose(state, self.env_step, deterministic=True).action

    def maybe_update(self) -> None:
        if self.agent is None or len(self.buffers["online"]) < self.cfg.warmup_steps or not self.sampler.ready():
            return
        self.metrics = self.agent.update(self.sampler.sample_utd(self.agent_cfg.utd))

    @property
    def wall_s(self) -> float:
        """Wall time of the run so far, over every invocation (a resumed run keeps counting)."""
        return self.wall_before + time.perf_counter() - self.t_start

    @property
    def updates(self) -> int:
        return self.agent.num_updates if self.agent is not None else 0

    # ---------------------------------------------------------------- checkpoints
    def checkpoint(self) -> Path:
        ck = self.out / f"ckpt-{self.env_step:09d}"
        ck.mkdir(parents=True, exist_ok=True)
        if self.agent is not None:
            save_npz_atomic(ck / "agent.npz", self.agent.state_arrays())
        self.buffers["online"].save(ck / "online.npz")
        if self.mix.append_success_to_real:
            self.buffers["real"].save(ck / "real.npz")
        save_npz_atomic(ck / "loop.npz", {}, {"env_step": self.env_step, "episode_id": self.episode_id,
                                                 "episodes": len(self.log.rows), "config": _jsonable(self.cfg),
                                                 "wall_s": self.wall_s})
        self.log.write_csv()
        if self.cfg.eval_every:
            write_csv_atomic(self.out / "evals.csv", EVAL_COLUMNS, self.evals)
        _write_json_atomic(self.out / "latest.json", {"checkpoint": ck.name})  # the commit point
        for old in self.out.glob("ckpt-*"):
            if old != ck and old.is_dir():
                shutil.rmtree(old)
        return ck

    def resume(self) -> bool:
        ck = latest_checkpoint(self.out)
        if not (self.cfg.resume and ck is not None):
            return False
        _, loop = load_npz(ck / "loop.npz")
        saved = loop["config"]
        if (saved["task"], saved["method"]) != (self.cfg.task, self.cfg.method):
            raise ValueError(f"{self.out} holds a {saved['task']}/{saved['method']} run; use another --out or --no-resume")
        if self.agent is not None:
            self.agent.load_state_arrays(load_npz(ck / "agent.npz")[0])
        self.buffers["online"] = ReplayBuffer.load(ck / "online.npz")
        if self.mix.append_success_to_real:
            self.buffers["real"] = ReplayBuffer.load(ck / "real.npz")
        self.sampler.buffers, self.collector.real = self.buffers, self.buffers.get("real") if self.mix.append_success_to_real else None
        self.collector.online = self.buffers["online"]
        self.env_step, self.episode_id = int(loop["env_step"]), int(loop["episode_id"])
        self.wall_before = float(loop.get("wall_s", 0.0))  # checkpoints before this field existed: 0
        rows = EpisodeLog.read_csv(self.log.csv_path)[: int(loop["episodes"])] if self.log.csv_path.is_file() else []
        self.log = EpisodeLog(self.log.csv_path, self.cfg.log_window, rows)
        evals = self.out / "evals.csv"  # rows past the checkpoint belong to the lost tail: they are redone
        self.evals = [r for r in read_csv(evals) if r["env_step"] <= self.env_step] if evals.is_file() else []
        torch.manual_seed(self.cfg.seed + self.env_step)  # fresh, reproducible noise after a resume
        return True


def _with_beta(agent_cfg: AgentConfig, anneal_steps: int) -> AgentConfig:
    return replace(agent_cfg, beta=BetaConfig(beta0=agent_cfg.beta.beta0, anneal_steps=anneal_steps,
                                              kind=agent_cfg.beta.kind))


def _jsonable(cfg: TrainConfig) -> dict:
    return json.loads(json.dumps(asdict(cfg), default=str))


def _write_json_atomic(path: Path, obj: dict) -> None:
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(obj))
    os.replace(tmp, path)


def latest_checkpoint(out: Path) -> Path | None:
    """The checkpoint directory ``out/latest.json`` names (its commit point), or None when there is none."""
    latest = out / "latest.json"
    return out / json.loads(latest.read_text())["checkpoint"] if latest.is_file() else None


def saved_config(out: str | Path) -> tuple[Path, dict]:
    """(latest checkpoint directory, the TrainConfig it saved, as plain JSON) of the run in ``out``."""
    out = Path(out)
    ck = latest_checkpoint(out)
    if ck is None:
        raise FileNotFoundError(f"{out}: no latest.json — not a training run directory, or no checkpoint yet")
    return ck, load_npz(ck / "loop.npz")[1]["config"]


def load_checkpointed_run(out: str | Path) -> "_Run":
    """The run in ``out`` as its latest checkpoint left it (config, agent, buffers), for analysis scripts."""
    out = Path(out)
    _, saved = saved_config(out)
    names = {f.name for f in fields(TrainConfig)}
    cfg = TrainConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in saved.items() if k in names})
    run = _Run(replace(cfg, out_dir=str(out), resume=True), None)
    if not run.resume():
        raise FileNotFoundError(f"{out}: the checkpoint named in latest.json could not be loaded")
    return run


MACHINE_LOG = "machines.jsonl"
"""One line per start of a run (resumes included): the env step it started from and the machine it ran on."""


def log_machine(out: Path, env_step: int) -> None:
    """Append this process's machine record to ``out/machines.jsonl``: a run resumed elsewhere says so, and
    a seed whose numbers moved can be traced to a change of CPU or kernel setting (simlauncher.nn.encoder)."""
    record = {"started_utc": utc_now(), "env_step": env_step, **machine_info()}
    path = out / MACHINE_LOG
    # A start killed mid-write leaves a line without its newline: begin a fresh line so this record stays whole.
    torn = path.is_file() and path.stat().st_size > 0 and not path.read_bytes().endswith(b"\n")
    with open(path, "a") as f:
        f.write(("\n" if torn else "") + json.dumps(record) + "\n")


def read_machine_log(out: Path) -> list[dict]:
    """Every start recorded in ``out/machines.jsonl``, oldest first; [] for a run that predates the log. A line
    that does not parse (a start killed mid-write) is skipped rather than hiding the others."""
    path = Path(out) / MACHINE_LOG
    if not path.is_file():
        return []
    starts = []
    for line in path.read_text().splitlines():
        try:
            starts.append(json.loads(line))
        except json.JSONDecodeError:
            continue
    return starts


def run_training(cfg: TrainConfig, env_factory: Callable[[int], object] | None = None) -> TrainResults:
    """Train (or resume) one run; ``env_factory(seed) -> gymnasium env`` defaults to SimLauncherEnv."""
    run = _Run(cfg, env_factory)
    run.out.mkdir(parents=True, exist_ok=True)
    resumed = run.resume()
    log_machine(run.out, run.env_step)
    if not resumed and run.agent is not None:
        run.warm_start = warm_start(run.agent, run.buffers, run.mix.as_dict(), cfg.batch_size, cfg.seed,
                                    progress=cfg.progress)
    env = run.env_factory(cfg.seed + run.env_step)
    try:
        if cfg.eval_every and not run.evals:
            run.evaluate()  # the starting policy: what the robot does before any online learning
        while run.env_step < cfg.steps:
            run.run_episode(env)
    finally:
        for e in (env, run.eval_env):
            if hasattr(e, "close"):
                e.close()
    wall = run.wall_s  # training time; read before the checkpoint saves its own (so a resume never reports less)
    ck = run.checkpoint()
    png = run.log.plot(run.out / "curve.png", f"{cfg.task} / {cfg.method} (seed {cfg.seed})", run.evals)
    last = run.log.rows[-1] if run.log.rows else {"success_rate": 0.0, "mean_length": 0.0}
    return TrainResults(env_steps=run.env_step, episodes=len(run.log.rows), updates=run.updates,
                        success_rate=float(last["success_rate"]), mean_length=float(last["mean_length"]),
                        csv=str(run.log.csv_path), png=str(png) if png else None, checkpoint=str(ck),
                        wall_s=wall, buffer_sizes={k: len(b) for k, b in run.buffers.items()},
                        buffer_memory_bytes=sum(b.memory_bytes for b in run.buffers.values()), evals=run.evals)
