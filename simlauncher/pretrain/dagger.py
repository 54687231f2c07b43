"""``pretrain dagger``: the visuomotor BC drives the twin, the privileged expert labels every state it reaches.

DAgger (Ross, Gordon & Bagnell 2011), one round per call: the student (a BC export, fed masked images as in
``pretrain eval``) executes its own actions, and the stored action at each state is the scripted expert's
command there (``ScriptedExpert.label``, which re-reads its phase from the scene). The output is state bags in
``pretrain collect``'s format — failures kept, since the states a failing student reaches are the point — so
``pretrain render`` draws them with fresh camera jitter and ``pretrain bc`` trains on them next to the demos
(``--init-from`` fine-tunes the student itself). An extension of the paper's pre-training (it distils by BC
only): sim time, no robot time.
"""
from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from simlauncher.pretrain.collect import _shard_pool
from simlauncher.pretrain.envs import resolve_factory
from simlauncher.pretrain.episodes import SimEpisode, run_episode


@dataclass(frozen=True)
class DaggerConfig:
    """One DAgger round: who drives, who labels, where."""

    policy: str = ""
    """The student: a BC export (bc_policy.rec) or BC run dir."""
    task: str = "pick_insert"
    """Task id (the scripted expert relabels pick_insert's 'funnel_slot'; sim_node.expert.RELABEL_TASKS)."""
    profile: str = "twin"
    """Sim profile of the rollouts: the twin the demos came from (a profile name or YAML path)."""
    episodes: int = 100
    """Episodes to store (every one, successful or not)."""
    expert_approach: str = "funnel_slot"
    """The labelling expert's approach (one Markov in every phase: sim_node.expert.RELABEL_TASKS)."""
    relabel_gripper: bool = True
    """Store the expert's gripper command too. False: the stored gripper command is the one the student executed,
    and only the arm motion is relabelled — the expert closes within 6 mm of the grasp point, pick_insert's
    student on the way down (median 1.9 cm, thirtieth round), so at the student's closing states the expert's
    gripper label says "open"."""
    label_close_radius_m: float = 0.006
    """The labelling expert closes within this distance of the grasp point (sim_node.expert.FUNNEL_CLOSE_M, 6 mm,
    where its own controller gets; pick_insert's student starts its close 1.9 cm off (median), and the reward pays
    a close within 1.5 cm, sim_node.tasks.CLOSE_RADIUS)."""
    end_at_release: bool = False
    """End each episode at the first step the object is no longer held after a grasp (a release or a drop): what
    follows is a failed insertion's or a drop's aftermath, labelled "approach again" (on pick_insert's latency-1
    twin 2789 of the student's 13 363 steps, thirtieth round)."""
    expert_mix: float = 0.0
    """Probability per step that the expert's own command is executed instead of the student's (DAgger's β;
    0: the student drives throughout)."""
    image_size: int = 128
    """Render size of the student's observations: the one its demos were rendered at."""
    jitter_pos_m: float = 0.01
    """Per-episode camera position randomisation of the student's views, ± metres (as ``pretrain render``)."""
    jitter_angle_deg: float = 2.0
    """Per-episode camera orientation randomisation, ± degrees."""
    seed: int = 100
    """Episode k resets with ``seed * 1_000_003 + k``: keep it apart from the demos' collection seeds and the
    evaluation's 12345."""
    workers: int = 1
    """Spawn processes, each with its own renderer and copy of the student."""
    env_factory: str = ""
    """'module:function' env factory; empty = sim_node.env.SimLauncherEnv."""
    expert_factory: str = ""
    """'module:function(env, task, rng, human_like) -> label(obs)' of a Markov expert; empty =
    ``ScriptedExpert(...).label``."""

    def __post_init__(self) -> None:
        if not 0.0 <= self.expert_mix <= 1.0:
            raise ValueError(f"expert_mix must be a probability in [0, 1], got {self.expert_mix}")
        if not self.expert_factory:
            from sim_node.expert import check_relabel

            check_relabel(self.task, self.expert_approach)


def _labeller(cfg: DaggerConfig, env, rng):
    """``label(obs)``: the Markov expert's command at the env's current state."""
    if cfg.expert_factory:
        return resolve_factory(cfg.expert_factory)(env, cfg.task, rng, False)
    from sim_node.expert import ScriptedExpert

    expert = ScriptedExpert(cfg.task, rng=rng, approach=cfg.expert_approach,
                            close_radius_m=cfg.label_close_radius_m)  # fresh per episode
    return lambda obs: expert.label(env)


class StudentDriver:
    """Per step, ``label(obs)`` (called first) computes the expert's command and the student's; ``drive(obs)``
    returns the student's (or, with probability ``expert_mix``, the expert's)."""

    def __init__(self, labeller, student, cfg: DaggerConfig, rng: np.random.Generator):
        self.labeller, self.student, self.cfg, self.rng = labeller, student, cfg, rng
        self.expert_action: np.ndarray | None = None
        self.student_action: np.ndarray | None = None
        self.was_held = False

    def label(self, obs: dict) -> np.ndarray:
        self.expert_action = np.asarray(self.labeller(obs), np.float32)
        self.student_action = np.asarray(self.student(obs), np.float32)
        stored = self.expert_action.copy()
        if not self.cfg.relabel_gripper:
            stored[-1] = self.student_action[-1]  # the gripper is the action's last entry (TaskSpec layout)
        return stored

    def released(self, info: dict) -> bool:
        """True at a step where the object, held the step before, is not (``info["grasped"]`` from true to false);
        the episode stops at the first."""
        held = bool(info.get("grasped", False))
        let_go = self.was_held and not held
        self.was_held = held
        return let_go

    def drive(self, obs: dict) -> np.ndarray:
        if self.cfg.expert_mix > 0 and self.rng.random() < self.cfg.expert_mix:
            return self.expert_action
        return self.student_action


def _dagger_worker(args) -> tuple[list[str]]:
    cfg, out_dir, indices = args
    import torch

    from simlauncher.pretrain.evaluate import EvalConfig, eval_actor

    torch.set_num_threads(1)
    env = resolve_factory(cfg.env_factory)(cfg.task, profile=cfg.profile, image_size=cfg.image_size, render=True,
                                           camera_jitter=(cfg.jitter_pos_m, cfg.jitter_angle_deg), seed=cfg.seed)
    student = eval_actor(EvalConfig(policy=cfg.policy, task=cfg.task))
    saved = []
    for k in indices:
        seed = cfg.seed * 1_000_003 + int(k)
        rng = np.random.default_rng([seed, 0xDA66])
        driver = StudentDriver(_labeller(cfg, env, rng), student, cfg, rng)
        meta = {"source": "dagger", "profile": cfg.profile, "student": str(cfg.policy),
                "expert_approach": cfg.expert_approach, "expert_mix": cfg.expert_mix,
                "relabel_gripper": cfg.relabel_gripper, "label_close_radius_m": cfg.label_close_radius_m,
                "end_at_release": cfg.end_at_release}
        ep = run_episode(env, cfg.task, driver.label, seed, meta, drive=driver.drive,
                         stop=driver.released if cfg.end_at_release else None)
        path = Path(out_dir) / f"ep_{int(k):06d}"
        if path.exists():
            shutil.rmtree(path)  # a half-written bag from an interrupted run
        ep.save(path)
        saved.append(str(path))
    return (saved,)


def collect_dagger(cfg: DaggerConfig, out_dir: str | Path) -> dict:
    """Store ``cfg.episodes`` student-driven, expert-labelled state bags in ``out_dir``; resumable."""
    if not cfg.policy:
        raise ValueError("--policy is required: the student BC export (bc_policy.rec) or its run dir")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    todo = [k for k in range(cfg.episodes) if not (out / f"ep_{k:06d}" / "metadata.yaml").is_file()]
    workers = max(1, min(cfg.workers, len(todo)))
    # Chunks of 10 episodes (one env and student load each): the progress bar moves every minute or so.
    jobs = [(cfg, str(out), todo[i:i + 10]) for i in range(0, len(todo), 10)]
    results = _shard_pool(_dagger_worker, jobs, workers, f"dagger {cfg.task}", len(todo)) if jobs else []
    done = [SimEpisode.load(p, cfg.task) for p in sorted(out.glob("ep_*")) if (p / "metadata.yaml").is_file()]
    return {"saved": len(done), "new": sum(len(r[0]) for r in results),
            "student_success_rate": float(np.mean([e.success for e in done])) if done else 0.0,
            "pairs": int(sum(len(e) for e in done))}
