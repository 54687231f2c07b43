"""Typed configuration of the learner node (built from ROS parameters)."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class LearnerConfig:
    """Everything the learner node needs; each field is a ROS parameter of the same name."""

    task: str = "pick_place"
    """Task id (pick_place, pick_insert, dex_grasp)."""
    method: str = "simlauncher"
    """Method preset: simlauncher, ibrl, rlpd, no_sim_demo, no_real_demo, no_action_proposal, bc."""
    bc_policy: str = ""
    """Path to the pre-trained BC export: its encoder is the frozen feature extractor, its head the BC proposer."""
    sim_demos: list[str] = field(default_factory=list)
    """Bag paths or globs loaded into D_sim at start (comma-separated on the command line)."""
    real_demos: list[str] = field(default_factory=list)
    """Bag paths or globs loaded into D_real (real BC rollouts for SimLauncher, human demos for IBRL/RLPD)."""
    run_dir: str = "runs/learner"
    """Checkpoints, journal, stats CSV."""
    utd: float = 1.0
    """Gradient updates per online env step (update-to-data ratio)."""
    warmup_steps: int = 200
    """Online env steps before updates start."""
    publish_every: int = 20
    """Publish policy weights every this many updates."""
    checkpoint_every_s: float = 60.0
    """Write a full checkpoint (agent, optimisers, buffers) this often; the journal covers the gap."""
    replay_capacity: int = 100_000
    """Capacity of the online replay buffer R."""
    real_growth_capacity: int = 50_000
    """Free rows in D_real beyond the loaded demos, for successful online episodes appended to it (paper)."""
    lockstep: bool = True
    """Publish pace records so lock-step actors keep updates per env step at `utd` on any machine."""
    max_lag_steps: int = 10
    """Lock-step: env steps an actor may run ahead of the updates it is owed."""
    resume: bool = True
    """Resume from run_dir/checkpoint when it exists."""
    seed: int = 0
    """Seed of sampling and network initialisation."""
    offline_updates: int = -1
    """Warm start: agent updates on the demo buffers before the first weights go out (-1: the method's default,
    AgentConfig.offline_updates; 0: none). See simlauncher/rl/warm_start.py."""
    actor_bc_init_steps: int = -1
    """Warm start: steps distilling the BC policy into the RL actor (-1: the method's default; 0: none)."""
    agent_overrides: str = ""
    """AgentConfig overrides, comma-separated FIELD=VALUE as for `simlauncher train --agent` (e.g.
    proposal_margin=0.02,gripper_epsilon=0.1: the pick_place recipe, configs/experiments/best_recipes.yaml).
    Learner and actor must get the same: the learner sends its overrides with the weights and the actor
    rejects weights trained under others."""
    nice: int = 10
    """Niceness added to the training thread at start (0: unchanged). Training is throughput work; the
    10 Hz control path (sim or robot driver, mask tracker, actor) on the same machine must preempt it.
    Linux gives a nice-10 task ~1/9 of a nice-0 task's share while both run, and all the CPU otherwise.
    DDS threads and the weights publisher keep their priority, so weights still leave promptly."""
    updates_per_tick: int = 4
    """Updates done per timer callback (between callbacks the node handles incoming messages)."""
