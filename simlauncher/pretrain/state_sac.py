"""``simlauncher pretrain state --algo sac``: demo-seeded SAC on the privileged state (attempt 15+).

Why a second algorithm (docs/pretrain.md "Attempt 15+"): PPO learns pick_place, but on the upright toast and
can its exploration never finds the grasp (attempts 7-14: 0-3 % accidental grasps, 0 % success). Off-policy RL
with scripted-expert demonstrations in every minibatch removes that exploration problem: the critics see
complete successful episodes from the first update on, and the actor starts as behaviour cloning of them.

The recipe is RLPD (Ball et al. 2023) on state: symmetric sampling (``demo_fraction`` demo rows, the rest
online), a small LayerNorm critic ensemble with a random-subset min target, and the dense shaped reward of the
env. It reuses the project's RL core — ``simlauncher.rl.agent.Agent`` (its gripper critic takes the binary
gripper; the LEAP hand joints are continuous dims), ``ReplayBuffer``, ``MixedSampler`` and the Monte-Carlo lower
bound on the TD target (``AgentConfig.mc_lower_bound``: demo rows know their return-to-go) — with an
``AgentConfig`` for state RL: no action/bootstrap proposal, no BC policy, actor from the first update.

Warm start, before the first online step: ``offline_updates`` agent updates on the demos, then ``bc_steps`` of
behaviour cloning of the actor's mean onto the demo actions (the gripper is chosen by the gripper critic's
argmax). After every agent update (offline and online) two demo losses take one step each on the demo rows of
the minibatch: BC of the actor (``bc_weight``, TD3+BC-like; 10 keeps the deterministic policy from swinging) and DQfD's large-margin loss for the gripper
critic (``grip_margin``). Without them plain RLPD lost the BC start within 10k steps (attempt 15a: 5/10 → 0/10).

Inputs are scaled by fixed physical ranges per state name (``StateScaler``), not running statistics: PPO's
normaliser had seen no contact/velocity variation before the first touch (std ~0), so the first contact hit
its ±10 clip exactly where precision matters.

Run directory: as PPO's (config.json, log.jsonl, curves.png, checkpoints/ckpt_*.rec with ``meta["algo"] ==
"sac"``, hybrid/ episodes) plus ``replay.npz`` (the online buffer at the newest checkpoint, for resuming) and
``warm_start.json`` (demo count, warm-start losses and eval, seconds).
Demos are re-collected on resume (seeded, a few seconds), not stored.
"""
from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from simlauncher.nn.heads import gripper_index
from simlauncher.pretrain.envs import EnvFactory, default_env_factory, state_vector
from simlauncher.pretrain.runs import RunDir
from simlauncher.pretrain.state_train import CKPT_KIND, EnvPool, _drop_hybrid_after, _window_metrics
from simlauncher.pretrain.storage import StorageError, load_arrays, save_arrays
from simlauncher.rl.agent import Agent
from simlauncher.rl.buffers import EpisodeCollector, MixedSampler, ReplayBuffer, episode_mc_returns
from simlauncher.rl.config import AgentConfig
from simlauncher.rl.evaluation import run_trials
from simlauncher.task_spec import TaskSpec, get_task

DEMO_SEED = 4242
"""Demo episode k resets with ``DEMO_SEED * 1_000_003 + k``: disjoint from training, checkpoint-eval and
``pretrain eval`` (base 12345) seeds."""
CHECK_SEED = 99991
"""Checkpoint evaluation episode k resets with ``CHECK_SEED * 1_000_003 + k``."""


@dataclass(frozen=True)
class SACConfig:
    """Learner hyper-parameters of demo-seeded SAC on state (RLPD on state, sized for one shared CPU core)."""

    num_critics: int = 2
    """Critic ensemble size. 2 (not RLPD's 10): every critic costs ~2 ms per update on one core here."""
    target_subset: int = 2
    """Critics in the min-subset of the TD target (clipped double Q with 2)."""
    hidden: tuple[int, ...] = (256, 256)
    """Hidden widths of actor, critics and gripper critic."""
    batch_size: int = 128
    """Minibatch rows per update (demo_fraction of them from the demos)."""
    updates_per_step: float = 0.5
    """Agent updates per env step (UTD). 0.5: an update (~10 ms) costs ~3 env steps, so UTD 1 would spend 3/4
    of the wall clock in the learner."""
    demo_fraction: float = 0.5
    """Share of demo rows in every minibatch (RLPD symmetric sampling: 0.5)."""
    lr: float = 3e-4
    """Adam learning rate of actor, critics and temperature."""
    gamma: float = 0.97
    """Discount per control step (the project's RL default; horizon ~33 steps, the expert needs 35-50)."""
    tau: float = 0.005
    """Polyak rate of the target networks."""
    reward_scale: float = 0.1
    """Multiplier on the dense reward before storage (success pays up to ~150: keeps Q near O(10))."""
    init_temperature: float = 0.01
    """Initial entropy temperature α (auto-tuned towards −|A_c|/2)."""
    actor_init_std: float = 0.3
    """Initial policy σ (before the BC warm start sets the mean)."""
    gripper_epsilon: float = 0.01
    """ε-greedy exploration of the gripper command when acting stochastically. 0.01, not the RL default 0.1:
    a random 'open' in 3 % of carry steps dropped the toast in most training episodes (attempt 15a)."""
    bc_weight: float = 10.0
    """Weight of a behaviour-cloning loss ‖tanh μ(s) − a‖² on the demo rows of each minibatch, stepped after
    every agent update with the actor's own Adam (so it adds to the SAC actor loss like TD3+BC's term).
    10: dex_grasp 100 % with seeds 0 and 1, pick_insert 100 % (runs 19-21); at 2 (runs 15b-18, ≈ TD3+BC's
    α = 2.5 at |Q| ≈ 5) dex_grasp's deterministic policy swung 36-100 % between checkpoints. 0: plain RLPD,
    which lost the BC start (attempt 15a)."""
    grip_margin: float = 0.5
    """DQfD large-margin loss on the demo rows for the gripper critic: Q(s, a_demo) ≥ Q(s, a) + margin for
    the other commands (scaled-reward units; 0: off). Keeps the demo's close/open where the demos are."""
    grasp_penalty: float = 0.0
    """Gripper-critic reward for a non-'stay' command. 0: the dense reward already pays the open hand on the way
    in, and the expert demos command 'open' on every approach step."""


@dataclass(frozen=True)
class SACTrainConfig:
    """One demo-seeded SAC state-policy run (``pretrain state --algo sac``)."""

    task: str = "pick_insert"
    """Task id (simlauncher.task_spec)."""
    profile: str = "twin"
    """Sim profile trained in (demos are collected there too)."""
    total_env_steps: int = 200_000
    """Budget in control steps summed over envs (demo and warm-start steps not counted)."""
    seed: int = 0
    """Seed of torch and of env resets (as PPO: env i, episode k gets seed*100003 + i*10007 + k)."""
    num_envs: int = 2
    """Envs stepped in lock-step (one batched actor forward per step)."""
    demo_episodes: int = 30
    """Successful scripted-expert episodes in the demo buffer (collected at start, seeds DEMO_SEED)."""
    expert_factory: str = ""
    """'module:function(env, task, rng, human_like) -> act(obs)'; empty = sim_node.expert.ScriptedExpert."""
    offline_updates: int = 1000
    """Warm start: agent updates on the demos alone before acting (fits critics and gripper critic)."""
    bc_steps: int = 1000
    """Warm start: behaviour-cloning steps of the actor's mean onto the demo actions (after offline_updates)."""
    bc_lr: float = 1e-3
    """Adam learning rate of the BC warm start (its own optimiser)."""
    learning_starts: int = 1000
    """Online transitions before the first online update."""
    replay_capacity: int = 300_000
    """Online replay size (rows; float32 states: 300k × 60-d dex states × 2 ≈ 144 MB)."""
    checkpoint_every: int = 10_000
    """Env steps between checkpoints (with replay save, checkpoint eval and a curve redraw)."""
    log_every: int = 1_000
    """Env steps between log lines."""
    eval_episodes: int = 10
    """Deterministic episodes (seeds CHECK_SEED) run at each checkpoint and logged as ``eval_success`` (0: off)."""
    hybrid_episodes: int = 100
    """Env-0 episodes stored as sim states, uniformly over training (0 = none)."""
    success_window: int = 100
    """Finished training episodes in the moving success-rate window."""
    sac: SACConfig = field(default_factory=SACConfig)
    """Learner hyper-parameters."""


def agent_config(sac: SACConfig) -> AgentConfig:
    """The project's AgentConfig, set for state RL from demos (no proposals, no BC policy, no warm-start
    gating). Built with ``replace`` on the default so fields added to AgentConfig later keep their defaults."""
    hidden = tuple(sac.hidden)
    return dataclasses.replace(
        AgentConfig(), num_critics=sac.num_critics, target_subset=min(sac.target_subset, sac.num_critics),
        critic_hidden=hidden, actor_hidden=hidden, gripper_hidden=hidden, critic_layer_norm=True,
        critic_state_trunk=None, actor_init_std=sac.actor_init_std, gamma=sac.gamma, tau=sac.tau, lr=sac.lr,
        actor_lr=None, batch_size=sac.batch_size, utd=1, init_temperature=sac.init_temperature,
        gripper_epsilon=sac.gripper_epsilon, grasp_penalty=sac.grasp_penalty, action_proposal=False,
        bootstrap_proposal=False, actor_bc_init_steps=0, actor_update_after=0, offline_updates=0,
        mc_lower_bound=True, rl_enabled=True)


# --- fixed input scaling ------------------------------------------------------------------------------

_POS_CENTRE = {"x": 0.5, "y": 0.0, "z": 0.2}  # workspace centre (m); positions span ~±0.2 m around it


def _scale_rule(name: str) -> tuple[float, float]:
    """(offset, scale) of one state entry by its name: ``(x - offset) / scale`` lands in about [-1.5, 1.5]."""
    if name in ("panda_finger_width", "gripper_width"):
        return 0.04, 0.04  # 0-8 cm stroke
    if name.startswith("leap_joint"):
        return 0.8, 0.8  # 0-1.75 rad flexion
    if "_v_" in name:
        return 0.0, 0.2  # m/s; the expert moves at ≤ 0.2
    if name.startswith("obj_rel_"):
        return 0.0, 0.1
    if name.startswith("obj_q"):
        return 0.0, 1.0  # unit quaternion
    if name.startswith("contact_"):
        return 0.5, 0.5  # {0, 1} → {-1, 1}
    if name == "hand_contacts":
        return 1.5, 1.5
    if name == "lift_height":
        return 0.0, 0.05
    if name[-2:] in ("_x", "_y", "_z"):
        return _POS_CENTRE[name[-1]], 0.15
    return 0.0, 1.0


class StateScaler:
    """Fixed per-entry affine scaling of the state vector, from the names of proprio + privileged entries;
    entries without a name (other envs) pass through unscaled. Clipped to ±10 like PPO's normaliser."""

    def __init__(self, offset: np.ndarray, scale: np.ndarray):
        self.offset, self.scale = np.asarray(offset, np.float32), np.asarray(scale, np.float32)

    @classmethod
    def for_env(cls, env, task: TaskSpec, dim: int) -> "StateScaler":
        names = list(task.proprio) + list(env.privileged_names() if hasattr(env, "privileged_names") else ())
        rules = [_scale_rule(n) for n in names[:dim]] + [(0.0, 1.0)] * max(0, dim - len(names))
        return cls(np.array([r[0] for r in rules]), np.array([r[1] for r in rules]))

    def __call__(self, x: np.ndarray) -> np.ndarray:
        return np.clip((np.asarray(x, np.float32) - self.offset) / self.scale, -10.0, 10.0).astype(np.float32)


# --- the policy as pretrain eval / collect see it --------------------------------------------------------

class SACStatePolicy:
    """A trained SAC state policy: observation dict → env action (the interface of state_train.StatePolicy)."""

    def __init__(self, agent: Agent, scaler: StateScaler, task: TaskSpec):
        self.agent, self.scaler, self.task = agent, scaler, task

    def act(self, obs: dict, deterministic: bool = True) -> np.ndarray:
        return self.agent.act(self.scaler(state_vector(obs)), deterministic).astype(np.float32)


def _sac_config_from_meta(d: dict) -> SACConfig:
    return SACConfig(**{**d, "hidden": tuple(d["hidden"])})


def sac_policy_from_checkpoint(arrays: dict, meta: dict) -> SACStatePolicy:
    """Rebuild the policy from a checkpoint's arrays/meta (called by ``state_train.load_state_policy``)."""
    task = get_task(meta["task"])
    agent = Agent(agent_config(_sac_config_from_meta(meta["sac"])), task, int(meta["obs_dim"]))
    agent.load_policy_arrays(arrays)
    return SACStatePolicy(agent, StateScaler(arrays["scaler.offset"], arrays["scaler.scale"]), task)


# --- demos and warm start --------------------------------------------------------------------------------

def collect_demo_buffer(cfg: SACTrainConfig, env_factory: EnvFactory, scaler: StateScaler) -> tuple[ReplayBuffer, dict]:
    """Roll the scripted expert out until ``demo_episodes`` successes (at most 3× as many tries); every
    successful episode goes into a buffer of scaled states with scaled dense rewards and MC returns-to-go."""
    from simlauncher.pretrain.collect import CollectConfig, _expert_policy

    task = get_task(cfg.task)
    env = env_factory(cfg.task, profile=cfg.profile, render=False, seed=DEMO_SEED)
    ccfg = CollectConfig(task=cfg.task, profile=cfg.profile, source="expert", expert_factory=cfg.expert_factory)
    episodes, tries = [], 0
    while len(episodes) < cfg.demo_episodes and tries < 3 * cfg.demo_episodes:
        seed = DEMO_SEED * 1_000_003 + tries
        tries += 1
        act = _expert_policy(ccfg, env, np.random.default_rng(seed))
        ep = _rollout(env, act, seed, task.max_episode_steps)
        if ep["success"]:
            episodes.append(ep)
    if not episodes:
        # ValueError: the CLI prints it as one line (a broken --expert-factory or profile is an input problem)
        raise ValueError(f"the scripted expert succeeded in 0/{tries} {cfg.task} episodes in {cfg.profile!r}: "
                         "no demos to seed SAC with")
    buf = ReplayBuffer(sum(len(e["action"]) for e in episodes), scaler.offset.shape[0], task.action_dim,
                       np.float32, "demos")
    for i, e in enumerate(episodes):
        rew = np.asarray(e["reward"], np.float32) * cfg.sac.reward_scale
        s = scaler(np.stack(e["state"]))
        buf.add_batch(s[:-1], np.stack(e["action"]), rew, e["terminated"], e["truncated"], s[1:], -1 - i,
                      episode_mc_returns(rew, e["terminated"], cfg.sac.gamma))
    return buf, {"demo_episodes": len(episodes), "demo_tries": tries, "demo_steps": len(buf)}


def _rollout(env, act, seed: int, max_steps: int) -> dict:
    obs, _ = env.reset(seed=int(seed))
    ep = {"state": [state_vector(obs)], "action": [], "reward": [], "terminated": [], "truncated": [], "success": False}
    for _ in range(max_steps):
        a = np.asarray(act(obs), np.float32)
        obs, r, term, trunc, info = env.step(a)
        for k, v in (("state", state_vector(obs)), ("action", a), ("reward", float(info.get("dense_reward", r))),
                     ("terminated", bool(term)), ("truncated", bool(trunc))):
            ep[k].append(v)
        ep["success"] = ep["success"] or bool(info.get("success", False))
        if term or trunc:
            break
    return ep


def bc_init_actor(agent: Agent, demos: ReplayBuffer, steps: int, batch_size: int, lr: float, seed: int) -> float:
    """Regress tanh(μ(s)) onto the demos' continuous actions (log σ keeps its head); returns the last MSE.
    A separate Adam: the RL optimiser's moments start clean."""
    rng = np.random.default_rng(seed)
    opt = torch.optim.Adam(agent.actor.parameters(), lr=lr)
    loss = torch.tensor(float("nan"))
    for _ in range(steps):
        rows = demos.get(rng.integers(0, len(demos), batch_size))
        mean, _ = agent.actor.net(torch.from_numpy(rows["state"].astype(np.float32))).chunk(2, dim=-1)
        loss = F.mse_loss(torch.tanh(mean), torch.from_numpy(rows["action"][:, : agent.ac]))
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
    return float(loss.item())


def demo_regulariser_step(agent: Agent, rows: dict, bc_weight: float, grip_margin: float) -> dict[str, float]:
    """After an agent update: BC of the actor and the DQfD margin of the gripper critic on demo ``rows``,
    each stepped with the agent's own optimiser (shared Adam moments: the step adds to the RL loss's)."""
    s = torch.from_numpy(np.asarray(rows["state"], np.float32))
    a = torch.from_numpy(np.asarray(rows["action"], np.float32))
    out = {}
    if bc_weight > 0:
        mean, _ = agent.actor.net(s).chunk(2, dim=-1)
        bc = F.mse_loss(torch.tanh(mean), a[:, : agent.ac])
        agent.actor_opt.zero_grad(set_to_none=True)
        (bc_weight * bc).backward()
        agent.actor_opt.step()
        out["demo_bc_mse"] = bc.item()
    if agent.grip is not None and grip_margin > 0:
        q = agent.grip(s)  # [E, B, 3]
        idx = gripper_index(a[:, agent.ac])
        margin = grip_margin * (1.0 - F.one_hot(idx, q.shape[-1]).float())
        q_demo = q.gather(2, idx.view(1, -1, 1).expand(q.shape[0], -1, 1)).squeeze(-1)
        loss = ((q + margin).max(-1).values - q_demo).mean()
        agent.grip_opt.zero_grad(set_to_none=True)
        loss.backward()
        agent.grip_opt.step()
        out["demo_grip_margin_loss"] = loss.item()
    return out


def evaluate_policy(policy: SACStatePolicy, env, episodes: int, base_seed: int = CHECK_SEED) -> float:
    """Deterministic success rate over ``episodes`` seeded episodes (the checkpoint curve ``eval_success``)."""
    return run_trials(env, lambda obs: policy.act(obs, True), episodes, base=base_seed)["success_rate"]


# --- training ----------------------------------------------------------------------------------------------

class _Learner:
    """Agent + buffers + counters of one run, with checkpoint save/restore."""

    def __init__(self, cfg: SACTrainConfig, task: TaskSpec, scaler: StateScaler, demos: ReplayBuffer):
        self.cfg, self.task, self.scaler, self.demos = cfg, task, scaler, demos
        self.dim = scaler.offset.shape[0]
        self.agent = Agent(agent_config(cfg.sac), task, self.dim, seed=cfg.seed)
        self.online = ReplayBuffer(cfg.replay_capacity, self.dim, task.action_dim, np.float32, "online")
        self.env_steps = self.updates = self.hybrid_saved = self.next_episode_id = 0

    def sampler(self, seed: int) -> MixedSampler:
        f = self.cfg.sac.demo_fraction
        return MixedSampler({"demos": self.demos, "online": self.online}, {"demos": f, "online": 1.0 - f},
                            self.cfg.sac.batch_size, seed=seed)

    def meta(self) -> dict:
        return {"algo": "sac", "task": self.cfg.task, "obs_dim": self.dim, "profile": self.cfg.profile,
                "sac": dataclasses.asdict(self.cfg.sac), "env_steps": self.env_steps, "updates": self.updates,
                "hybrid_saved": self.hybrid_saved, "next_episode_id": self.next_episode_id}

    def save(self, run: RunDir, extra: dict) -> None:
        self.online.save(run.path / "replay.npz")  # first: a checkpoint never points at a missing replay
        arrays = {**self.agent.state_arrays(), "scaler.offset": self.scaler.offset, "scaler.scale": self.scaler.scale}
        # Record files store 0-d arrays as [1]; the names let restore() give back the shapes the agent expects.
        scalars = sorted(k for k, v in arrays.items() if np.ndim(v) == 0)
        save_arrays(run.checkpoint_path(self.env_steps), CKPT_KIND, arrays, {**self.meta(), **extra, "scalars": scalars})

    def restore(self, run: RunDir, ckpt: Path) -> None:
        arrays, meta = load_arrays(ckpt, expect_kind=CKPT_KIND)
        if meta.get("algo", "ppo") != "sac":
            raise StorageError(f"{ckpt}: a PPO state checkpoint; resume it without --algo sac (or use a new --run-dir)")
        # (checkpoints written before "scalars" existed: the agent's 0-d entries are these)
        scalars = set(meta.get("scalars") or [k for k in arrays if k in ("log_alpha", "num_updates") or k.endswith(".step")])
        arrays = {k: (np.asarray(v).reshape(()) if k in scalars else v) for k, v in arrays.items()}
        self.agent.load_state_arrays(arrays)
        self.env_steps, self.updates = int(meta["env_steps"]), int(meta["updates"])
        self.hybrid_saved, self.next_episode_id = int(meta["hybrid_saved"]), int(meta["next_episode_id"])
        replay = run.path / "replay.npz"
        if not replay.is_file():
            raise StorageError(f"{replay}: missing; the run cannot resume its replay (pass --no-resume to start over)")
        self.online = ReplayBuffer.load(replay)


def _warm_start(learner: _Learner, progress: bool) -> dict:
    """Offline agent updates on the demos, then BC of the actor's mean (module docstring)."""
    from tqdm import tqdm

    cfg = learner.cfg
    demo_only = MixedSampler({"demos": learner.demos}, {"demos": 1.0}, cfg.sac.batch_size, seed=cfg.seed)
    m: dict = {}
    for _ in tqdm(range(cfg.offline_updates), desc="offline updates on demos", disable=not progress, leave=False):
        batch = demo_only.sample()
        m = learner.agent.update([batch])
        demo_regulariser_step(learner.agent, batch, cfg.sac.bc_weight, cfg.sac.grip_margin)
    mse = bc_init_actor(learner.agent, learner.demos, cfg.bc_steps, cfg.sac.batch_size, cfg.bc_lr, cfg.seed) \
        if cfg.bc_steps > 0 else float("nan")
    return {"warm_q_mean": m.get("q_mean", float("nan")), "warm_bc_mse": mse}


def _step_envs(pool: EnvPool, learner: _Learner, collectors: list[EpisodeCollector], episode_ids: list[int]) -> None:
    """One lock-step env step with the stochastic policy; transitions go into the online buffer."""
    scaled = learner.scaler(pool.obs)
    actions = learner.agent.act_tensor(torch.from_numpy(scaled), deterministic=False).numpy().astype(np.float32)
    nobs, rew, term, done, finals = pool.step(actions)
    rew = rew * learner.cfg.sac.reward_scale
    for i in range(len(actions)):
        nxt = learner.scaler(finals[i] if done[i] else nobs[i])
        idx = learner.online.add(scaled[i], actions[i], rew[i], term[i], done[i] and not term[i], nxt, episode_ids[i])
        collectors[i].add(scaled[i], actions[i], rew[i], term[i], done[i] and not term[i], nxt, episode_ids[i], idx)
        if done[i]:
            collectors[i].end_episode(False)  # writes the MC returns-to-go of a terminated episode into R
            episode_ids[i] = learner.next_episode_id
            learner.next_episode_id += 1


def train_state_sac(cfg: SACTrainConfig, run_dir: str | Path, env_factory: EnvFactory = default_env_factory,
                    resume: bool = True, progress: bool = True) -> dict:
    """Train (or resume) a demo-seeded SAC state policy; returns final metrics."""
    from tqdm import tqdm

    torch.set_num_threads(1)
    torch.manual_seed(cfg.seed)
    run = RunDir(run_dir, cfg, "state", resume=resume)
    task = get_task(cfg.task)
    pool = EnvPool(env_factory, cfg, num_envs=cfg.num_envs, action_repeat=1)
    scaler = StateScaler.for_env(pool.envs[0], task, pool.obs.shape[1])
    t0 = time.time()
    demos, demo_info = collect_demo_buffer(cfg, env_factory, scaler)
    learner = _Learner(cfg, task, scaler, demos)
    ckpt = run.latest_checkpoint() if resume else None
    info: dict = {**demo_info, "demo_s": time.time() - t0}
    if ckpt is not None:
        learner.restore(run, ckpt)
        run.truncate_log(learner.env_steps)
    else:
        info.update(_warm_start(learner, progress))
    policy = SACStatePolicy(learner.agent, scaler, task)
    eval_env = env_factory(cfg.task, profile=cfg.profile, render=False, seed=CHECK_SEED) if cfg.eval_episodes else None
    if ckpt is None:
        if eval_env is not None:
            info["eval_success"] = evaluate_policy(policy, eval_env, cfg.eval_episodes)
        info["warm_start_s"] = time.time() - t0
        # The warm-start numbers are one-offs: a JSON file, not curves (one-point panels would crowd curves.png).
        (run.path / "warm_start.json").write_text(json.dumps(info, indent=2) + "\n")
        if "eval_success" in info:
            run.log(0, eval_success=info["eval_success"])
        learner.save(run, {"eval_success": info.get("eval_success")})  # ckpt_000000000: the warm-started policy
    print(f"state sac {cfg.task}: " + ", ".join(f"{k} {v:.3g}" for k, v in info.items()), flush=True)
    _drop_hybrid_after(run.path / "hybrid", learner.hybrid_saved)
    metrics = _train_loop(cfg, run, pool, learner, policy, eval_env, progress, tqdm)
    return {"env_steps": learner.env_steps, "updates": learner.updates, "hybrid_saved": learner.hybrid_saved,
            **info, **metrics, "wall_s": time.time() - t0}


def _online_updates(learner: _Learner, sampler: MixedSampler, n: int) -> dict:
    """``n`` agent updates, each followed by the demo losses on that minibatch's demo rows."""
    cfg, metrics = learner.cfg, {}
    for _ in range(n):
        batch = sampler.sample()
        step = learner.agent.update([batch])
        step.pop("bc_target_frac", None)  # always 0 here: no bootstrap proposal
        metrics.update(step)
        demo_rows = {k: v[batch["source"] == 0] for k, v in batch.items()}  # source 0 = "demos"
        metrics.update(demo_regulariser_step(learner.agent, demo_rows, cfg.sac.bc_weight, cfg.sac.grip_margin))
        learner.updates += 1
    return metrics


def _save_hybrid(pool: EnvPool, learner: _Learner, run: RunDir) -> None:
    ep = pool.pop_recorded()
    if ep is not None and learner.hybrid_saved < learner.cfg.hybrid_episodes:
        ep.save(run.path / "hybrid" / f"ep_{learner.hybrid_saved:05d}")
        learner.hybrid_saved += 1


def _train_loop(cfg, run, pool, learner, policy, eval_env, progress, tqdm) -> dict:
    sampler = learner.sampler(cfg.seed + learner.updates)
    collectors = [EpisodeCollector(None, learner.online, cfg.sac.gamma) for _ in pool.envs]
    episode_ids = list(range(learner.next_episode_id, learner.next_episode_id + len(pool.envs)))
    learner.next_episode_id += len(pool.envs)
    clock = (time.time(), learner.env_steps)
    credit, metrics, last_eval = 0.0, {}, float("nan")
    next_log = (learner.env_steps // cfg.log_every + 1) * cfg.log_every
    next_ckpt = (learner.env_steps // cfg.checkpoint_every + 1) * cfg.checkpoint_every
    bar = tqdm(total=cfg.total_env_steps, initial=learner.env_steps, desc=f"state sac {cfg.task}", disable=not progress,
               unit="step")
    while learner.env_steps < cfg.total_env_steps:
        if cfg.hybrid_episodes and learner.env_steps >= learner.hybrid_saved * cfg.total_env_steps / cfg.hybrid_episodes:
            pool.start_recording({"source": "hybrid", "profile": cfg.profile, "train_env_steps": learner.env_steps,
                                  "algo": "sac"})
        pool.env_steps = learner.env_steps
        _step_envs(pool, learner, collectors, episode_ids)
        learner.env_steps = pool.env_steps
        _save_hybrid(pool, learner, run)
        # Credit, not a modulo: UTD 0.5 with 2 envs is one update per lock-step; no backlog before learning_starts.
        credit = credit + len(pool.envs) * cfg.sac.updates_per_step if len(learner.online) >= cfg.learning_starts else 0.0
        metrics.update(_online_updates(learner, sampler, int(credit)))
        credit -= int(credit)
        done = learner.env_steps >= cfg.total_env_steps
        if learner.env_steps >= next_log or done:
            next_log += cfg.log_every
            is_ckpt = learner.env_steps >= next_ckpt or done
            if is_ckpt and eval_env is not None:
                last_eval = evaluate_policy(policy, eval_env, cfg.eval_episodes)
            _log_point(run, pool, learner, metrics, clock, last_eval if is_ckpt and eval_env else None, last_eval, bar)
            if is_ckpt:
                next_ckpt += cfg.checkpoint_every
                learner.save(run, {"success_rate": metrics.get("success_rate"), "eval_success": last_eval})
                run.plot(f"state policy (SAC + demos) — {cfg.task} ({cfg.profile})")
    bar.close()
    return {**metrics, **({} if np.isnan(last_eval) else {"eval_success": last_eval})}  # else keep the warm-start one


def _log_point(run: RunDir, pool: EnvPool, learner: _Learner, metrics: dict, clock: tuple, eval_success, last_eval: float,
               bar) -> None:
    """One log line (training-window rates, throughput; ``eval_success`` only on checkpoint lines, so the curve
    has no stale repeats) and the progress-bar postfix."""
    cfg = learner.cfg
    metrics.update(_window_metrics(pool.finished[-cfg.success_window:]) if pool.finished else {})
    metrics["env_steps_per_s"] = (learner.env_steps - clock[1]) / max(time.time() - clock[0], 1e-9)
    metrics["updates"] = float(learner.updates)
    run.log(learner.env_steps, **metrics, **({} if eval_success is None else {"eval_success": eval_success}))
    bar.update(learner.env_steps - bar.n)
    bar.set_postfix(success=f"{metrics.get('success_rate', 0):.2f}", grasp=f"{metrics.get('reached_stage1', 0):.2f}",
                    eval=f"{last_eval:.2f}")
