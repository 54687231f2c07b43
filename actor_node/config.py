"""Typed configuration of the actor node (built from ROS parameters)."""
from __future__ import annotations

from dataclasses import dataclass

from simlauncher.realtime import check_priorities

MODES = ("train", "eval", "collect", "teleop")
CONTROLS = ("lockstep", "wallclock")


@dataclass
class ActorConfig:
    """Everything the actor node needs; each field is a ROS parameter of the same name."""

    task: str = "pick_place"
    """Task id (pick_place, pick_insert, dex_grasp)."""
    robot: str = "robot"
    """Robot namespace whose topics the actor reads and commands."""
    method: str = "simlauncher"
    """RL method preset (simlauncher, ibrl, rlpd, no_sim_demo, no_real_demo, no_action_proposal, bc)."""
    mode: str = "train"
    """train: explore + proposal; eval: deterministic; collect: BC rollouts, keep successes; teleop: record human demos."""
    control: str = "lockstep"
    """lockstep: act on each complete observation of the sim (equal stamps); wallclock: 10 Hz timer, newest parts."""
    rate_hz: float = 10.0
    """Control rate in wall-clock mode (paper: 10 Hz); also sets the staleness limit (1.5 periods)."""
    assembly: str = "exact"
    """exact: act on each observation whose parts share one stamp (sim; cameras in sync mode) as soon as it
    is complete; latest: a rate_hz timer takes the newest part of each stream (unsynchronised sensors)."""
    bc_policy: str = ""
    """Path to the pre-trained BC export (frozen encoder + BC head); required except in teleop mode."""
    run_dir: str = "runs/actor"
    """Where bags, the episode CSV and logs go."""
    image_topic: str = "image_masked"
    """Which image stream is the policy input: image_masked (mask tracker) or image_raw."""
    record: bool = True
    """Record every episode to an MCAP bag under run_dir/bags."""
    wait_for_weights: bool = True
    """In train/eval mode, hold until the learner's first weights arrive (the learner defines the networks)."""
    transitions_per_message: int = 1
    """Transitions per record sent to the learner (1 keeps latency low at 10 Hz)."""
    max_pending_batches: int = 5000
    """Unacknowledged transition records kept for resend; when full the actor holds the robot."""
    resend_after_s: float = 2.0
    """Resend a transition record not acknowledged within this time (learner restarts)."""
    max_episode_steps: int = 0
    """Time limit in control steps (0: the task's TaskSpec.max_episode_steps); reaching it truncates."""
    max_episodes: int = 0
    """Stop after this many episodes (0: run until Ctrl-C)."""
    max_env_steps: int = 0
    """Stop at the end of the episode in which this actor session's env steps reach this count (0: no limit);
    issue 9's budget is 15 000 (25 robot-minutes at 10 Hz). The episode running then is finished, not cut."""
    collect_successes: int = 20
    """collect mode: stop after this many successful BC rollouts (paper: 20 real rollouts)."""
    seed: int = 0
    """Seed of the exploration and proposal sampling."""
    agent_overrides: str = ""
    """AgentConfig overrides, comma-separated FIELD=VALUE as for `simlauncher train --agent` (e.g.
    proposal_margin=0.02,gripper_epsilon=0.1: the pick_place recipe, configs/experiments/best_recipes.yaml).
    Learner and actor must get the same: the learner sends its overrides with the weights and the actor
    rejects weights trained under others."""
    demo_source: str = ""
    """Label written into every bag's metadata (e.g. human_teleop, scripted_teleop_standin); empty: the mode."""
    actor_id: str = ""
    """Unique id of this actor session (empty: robot name + random suffix); sequence numbers are per id."""
    drain_timeout_s: float = 10.0
    """When the actor stops by itself (max_episodes, collect target), wait up to this long for the learner to
    acknowledge the transitions still pending (resending them), so the last episode is not lost (0: exit at
    once; what stays unacknowledged is counted in actor_summary.json)."""
    command_delay_ms: float = 0.0
    """Wall-clock mode: publish each command this long after its observation's stamp (0: as soon as it is
    computed). With a sim or trigger-stamped cameras on a regular tick grid, commands then leave on that
    grid whatever the jitter before them; must exceed the sensor's publish delay plus the step's worst case
    (a later command goes out at once and counts as command_late)."""
    realtime_priority: int = 0
    """SCHED_FIFO priority 1-99 for the control thread and the command deadline thread (the weight loader
    one below); 0: normal scheduling. Needs CAP_SYS_NICE. Lets the 10 Hz loop preempt training and other jobs."""
    realtime_worker_priority: int = 10
    """With realtime_priority > 0: SCHED_FIFO priority for the node's other threads (DDS receive/event, bag
    writer), below the control thread's and above any normal job such as the learner; 0: they keep normal
    scheduling. Idle A/B (docs/bench/system.md, fifth set): actor period p99 3.0-14.7 ms (5 runs) -> 0.8-1.8 ms (7 runs)."""

    def __post_init__(self) -> None:
        check_priorities(self.realtime_priority, self.realtime_worker_priority)
        if self.max_episodes < 0 or self.max_env_steps < 0:
            raise ValueError(f"max_episodes and max_env_steps must be ≥ 0 (0: no limit), got "
                             f"{self.max_episodes} and {self.max_env_steps}")
        if self.drain_timeout_s < 0:
            raise ValueError(f"drain_timeout_s must be ≥ 0, got {self.drain_timeout_s}")
        if not 0.0 <= self.command_delay_ms < 1000.0:
            raise ValueError(f"command_delay_ms must be in [0, 1000), got {self.command_delay_ms}")
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {self.mode!r}")
        if self.control not in CONTROLS:
            raise ValueError(f"control must be one of {CONTROLS}, got {self.control!r}")
        if self.assembly not in ("exact", "latest"):
            raise ValueError(f"assembly must be exact or latest, got {self.assembly!r}")
        if self.image_topic not in ("image_masked", "image_raw"):
            raise ValueError(f"image_topic must be image_masked or image_raw, got {self.image_topic!r}")
        if self.mode != "teleop" and not self.bc_policy:
            raise ValueError("bc_policy is required (path to the pre-trained BC export: `simlauncher pretrain bc`)")
