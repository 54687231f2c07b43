"""Typed configuration of the agent, the proposal temperature schedule and the minibatch mix."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class BetaConfig:
    """Action-proposal temperature schedule (IBRL softmax(β·Q)); see docs/rl.md for the choice."""

    beta0: float = 50.0
    """Initial β (SimLauncher appendix: 50; 10 for Dex Grasp; TaskSpec.beta0)."""
    anneal_steps: int = 20_000
    """Env steps over which 1/β goes to 0; from then on the proposal is argmax (β = ∞)."""
    kind: str = "inverse_linear"
    """'inverse_linear' (1/β falls linearly to 0), 'exponential' (β grows ×beta_growth), or 'constant'."""
    beta_growth: float = 100.0
    """For 'exponential': β reaches beta0·beta_growth at anneal_steps, then jumps to ∞."""


ACTOR_OBJECTIVES = ("sac", "crr")
"""Values of ``AgentConfig.actor_objective``."""


@dataclass(frozen=True)
class AgentConfig:
    """SAC/RLPD agent with gripper critic and IBRL proposals (paper §III + appendix, RLPD, HIL-SERL)."""

    num_critics: int = 10
    """Critic ensemble size (RLPD: 10)."""
    target_subset: int = 2
    """Critics in the random min-subset (drawn without replacement) for the TD target (RLPD: 2)."""
    critic_hidden: tuple[int, ...] = (256, 256)
    """Hidden widths of each critic MLP (RLPD: 256-256)."""
    critic_layer_norm: bool = True
    """LayerNorm in the critics (RLPD)."""
    critic_state_trunk: int | None = None
    """Per-critic state bottleneck width before the action joins (DrQ-v2/RLPD-pixels use 50); None: off."""
    actor_hidden: tuple[int, ...] = (256, 256)
    """Hidden widths of the actor MLP."""
    actor_init_std: float | None = 0.3
    """Initial policy std (last layer scaled to a≈0, log σ bias = log of this); None: default init (σ≈1).
    0.3: exploration still solves the toy task (tests/rl/test_learning.py) while a fresh actor no longer
    commands near-uniform ±1 steps; see TanhGaussianActor._small_init."""
    gamma: float = 0.97
    """Discount (SimLauncher appendix)."""
    tau: float = 0.005
    """Polyak rate of the target networks."""
    lr: float = 3e-4
    """Adam learning rate of actor, critics, gripper critic and temperature."""
    actor_lr: float | None = 3e-5
    """Adam learning rate of the actor alone (None: ``lr``). 3e-5 (10x below the critics') so a BC-initialised
    actor drifts slower than the critic learns; at 3e-4 every actor update phase in the probes fell below BC
    (docs/rl.md "Cold start")."""
    batch_size: int = 256
    """Minibatch size per gradient step."""
    utd: int = 1
    """Update-to-data ratio: critic minibatches per ``Agent.update`` call (actor updated once per call)."""
    init_temperature: float = 1e-2
    """Initial entropy temperature α (auto-tuned)."""
    target_entropy: float | None = None
    """SAC target entropy; None → −|A_c|/2 over the continuous dims."""
    backup_entropy: bool = False
    """Subtract α·log π on the RL branch of the TD target (SAC soft backup). Off by default, as SERL/HIL-SERL's
    SAC: with a sparse {0, 1} reward discounted over ~50-100 steps, the −α·log π ≈ −0.015 per step summed over
    the horizon outweighed the success signal in the critic (probe p1, docs/rl.md "Cold start")."""
    gripper_critics: int = 2
    """Ensemble size of the discrete gripper critic (small, as HIL-SERL's grasp critic)."""
    gripper_hidden: tuple[int, ...] = (256, 256)
    """Hidden widths of the gripper critic."""
    grasp_penalty: float = -0.02
    """Added to the gripper critic's reward for a gripper command that pays (``grasp_penalty_on``; HIL-SERL: −0.02),
    so an untrained gripper critic learns that 'stay' is the default and opening mid-carry costs something."""
    grasp_penalty_on: str = "command"
    """Which gripper commands pay ``grasp_penalty``: 'command' = every command other than stay (an "open" sent while
    already open pays too), or 'toggle' = only a command that changes the gripper's state, judged from the
    finger width in the state as HIL-SERL's env wrapper does (close while open wider than
    ``GRIPPER_OPEN_FRACTION`` of full, open while narrower); docs/rl.md, "Seventh round"."""
    gripper_epsilon: float = 0.02
    """ε-greedy exploration of the gripper when acting stochastically (a uniformly random open/stay/close).
    0.02, not 0.1: at 10 Hz a random command in every 10th step opens the gripper during a 40-step carry with
    probability 1 − (1 − 0.1/3)^40 ≈ 74 %. Measured on pick_place, same runs with only ε changed (probes
    p14/p15, docs/rl.md): training-episode success 9/25 → 23/34 (seed 0) and 18/30 → 17/29 (seed 1), 49 % →
    63 % pooled; evaluation trials unchanged within noise."""
    rl_enabled: bool = True
    """False for the plain BC method: no updates, the BC policy acts."""
    proposal_q: str = "min"
    """Q used to score proposals: 'min' over the critic ensemble (pessimistic, as the TD target and IBRL's
    ensemble min: actions far from the data, where critics disagree, score lower), 'mean', or 'min_advantage'
    (a_rl scored by its smallest advantage over a_bc across the ensemble: the RL action replaces the BC action
    only where every critic prefers it; Agent._score)."""
    proposal_margin: float = 0.0
    """How much the RL action's score must exceed the BC action's before it counts as better: the softmax
    (and the argmax of deterministic acting) sees Q(s, a_rl) − margin against Q(s, a_bc). 0: IBRL's
    rule. Why: a gripper command's value gap is often one discount step (≈ (1 − γ)·Q ≈ 0.01), below the
    critics' error, so near-ties went to the critic's noise and closed the gripper early (docs/rl.md,
    "Tenth round"). Not applied to the bootstrap proposal (the TD target keeps the max)."""
    action_proposal: bool = True
    """IBRL action proposal: choose between a_rl and a_bc by softmax(β·Q)."""
    bootstrap_proposal: bool = True
    """IBRL bootstrap proposal: TD target max over {a_rl(s'), a_bc(s')}."""
    beta: BetaConfig = field(default_factory=BetaConfig)
    """Action-proposal temperature schedule."""
    actor_bc_init_steps: int = 2000
    """Warm start: regress the RL actor's mean onto the BC policy on the demo states for this many steps before
    acting (0: off; needs a BC policy). See simlauncher/rl/warm_start.py and docs/rl.md "Cold start"."""
    actor_q_std_penalty: float = 0.0
    """The actor maximises mean − κ·std over the critic ensemble (κ = this; 0: RLPD's plain mean). κ > 0 keeps
    the actor where the critics agree, i.e. near the data they were trained on, while they are young."""
    actor_bc_weight: float = 0.0
    """Weight w of a behaviour-cloning anchor in the actor loss, TD3+BC-style (Fujimoto & Gu 2021): the loss is
    (α log π − Q)/mean|Q| + w·‖tanh μ(s) − a_bc(s)‖² with a_bc from the frozen BC policy, so the Q term is
    scale-free and w trades improvement against staying near the pre-trained policy (TD3+BC's α = 2.5 is
    w = 0.4). 0: off (plain SAC/RLPD actor). Ignored by methods without a BC policy (RLPD)."""
    actor_bc_filter: bool = False
    """Apply the BC anchor only on states where the critic ensemble's min scores a_bc at least as high as the
    actor's mean action (Q-filter, Nair et al. 2018): the actor may leave the BC policy only where it looks
    better."""
    actor_objective: str = "sac"
    """'sac': the actor maximises Q − α log π through the critic (RLPD/SAC). 'crr': advantage-filtered behaviour
    cloning of the batch's stored actions, CRR-binary (Wang et al. 2020): maximise log π(a|s) where
    Q(s, a) > Q(s, a_π) (ensemble mean, one sample a_π ~ π), so the actor only moves towards actions that
    were taken (demos, real rollouts, R) and scored better than its own — it never follows the critic's
    extrapolation off the data, the mechanism that broke the 'sac' actor in docs/rl.md "Fourth round"."""
    actor_residual_scale: float = 0.0
    """> 0: the RL actor is a bounded residual on the BC policy, a = clip(a_bc(s) + scale·r(s), −1, 1), with r the
    tanh-Gaussian's sample in [−1, 1] (residual policy learning: Silver et al. 2018, Johannink et al. 2019;
    bounded as in Policy Decorator, Yuan et al. 2024). No update can move the actor more than ``scale`` per
    dimension from the BC action, the drift that broke every learning actor on dex_grasp (docs/rl.md "Fourth
    round"), and the critics are trained on executed actions inside that band. It starts at the BC action (the
    actor's small last-layer init), so ``actor_bc_init_steps`` is not run; log π and the entropy target are
    the residual's. 0: a free actor (RLPD/SAC). Ignored without a BC policy; not with the 'crr' objective."""
    time_limit_is_failure: bool = False
    """Treat a truncated row (the episode hit its time limit, or the sim diverged) as the end of the task: no
    bootstrap from s', as HIL-SERL's FrankaEnv does (``done`` at ``max_episode_length``). False: bootstrap
    through time limits (the infinite-horizon reading, Pardo et al. 2018). Why it matters here: with sparse
    rewards, bootstrapping through the timeout of a failed episode never grounds its value, so a gripper
    state that only ends in failures (closed on nothing) keeps the value its neighbours have, and "stay now,
    open later" costs only one factor γ (docs/rl.md, "Tenth round")."""
    mc_lower_bound: bool = True
    """Lower-bound TD targets by the row's Monte-Carlo return-to-go where its episode terminated (demo bags,
    ended online episodes): y = max(r + γ v(s'), G). See targets.mc_lower_bound."""
    cql_weight: float = 0.0
    """Weight of the conservative penalty in the critic losses (CQL(H), Kumar et al. 2020; see
    simlauncher/rl/conservative.py): Q is pushed down on uniform and policy actions and up on the stored ones,
    so the critics rank actions near the data instead of extrapolating flat. Applied to the continuous critics
    and (discrete CQL) the gripper critic, unless ``gripper_cql_weight`` sets the gripper critic's own. 0: off
    (RLPD). The Q scale here is [0, 1] (sparse success reward), against CQL's tens to hundreds, so useful
    weights are far below CQL's 5."""
    gripper_cql_weight: float | None = None
    """Weight of the discrete CQL penalty on the gripper critic alone (None: ``cql_weight``). Why separate: the
    offline warm start sees only the demos' gripper commands, and the gripper critic extrapolates the others
    upward — after it, SimLauncher's pick_insert critic preferred "close" on 85 % of the approach states where
    the demos kept the gripper open, and the step-0 agent fell to 10 % against its BC's 90 % (docs/results.md,
    "Twentieth round"). With the Cal-QL floor the penalty only pulls unseen commands down to the demo's return,
    so under ``proposal_margin`` the BC's command keeps the step."""
    cql_samples: int = 4
    """Uniform and policy action samples per state (N each) in the CQL log-sum-exp (CQL: 10; 4 keeps the
    extra critic forward at 8 × the batch on the 2-core CPU)."""
    cql_batch: int | None = 64
    """Rows of each minibatch the penalty is estimated on (the first k; the mixed sampler shuffles the
    sources together, so they are a random subset); None: all. 64 of 256 with 4 + 4 samples keeps the extra
    critic forward at 2 × the batch: on the full batch one update took ≈ 0.7 s on the loaded 2-core VM (probe q1's
    1000 offline updates took ~12 min at load 3, docs/rl.md "Sixth round")."""
    cql_calibrated: bool = True
    """Cal-QL (Nakamoto et al. 2023): floor the policy samples' Q at the row's Monte-Carlo return where it is
    known, so the penalty never pushes Q below what the behaviour achieved."""
    actor_update_after: int = 20_000
    """Critic-only updates before the actor (and temperature) start learning: the critics first evaluate the
    BC-initialised behaviour policy, then the actor improves on them (0: actor from the first update). Only
    applies when the actor starts as the BC policy (a BC policy exists, and ``actor_bc_init_steps`` > 0 or
    ``actor_residual_scale`` > 0). 20 000 (the
    β anneal length): in every run so far the actor's own updates lowered success — probes p3-p6 after 1500
    updates, and the ROS end-to-end run after 3000 (running success 80 % → 35 %; docs/results.md) — while the
    frozen BC-initialised actor, chosen against the BC action by the critic, rose above BC."""
    offline_updates: int = 1000
    """Warm start: agent updates on the demo buffers only (the method's mix without R) before acting (0: off)."""

    def __post_init__(self) -> None:
        if self.actor_objective not in ACTOR_OBJECTIVES:
            raise ValueError(f"actor_objective must be one of {ACTOR_OBJECTIVES}, got {self.actor_objective!r}")
        if not 0.0 <= self.actor_residual_scale <= 2.0:
            raise ValueError(f"actor_residual_scale must be in [0, 2] (a fraction of the [-1, 1] action range), "
                             f"got {self.actor_residual_scale}")
        if self.actor_residual_scale > 0 and self.actor_objective == "crr":
            raise ValueError("actor_objective 'crr' clones stored actions, which a residual bounded around the BC "
                             "action cannot represent: use actor_residual_scale=0 with 'crr'")
        if self.gripper_cql_weight is not None and self.gripper_cql_weight < 0:
            raise ValueError(f"gripper_cql_weight must be ≥ 0 or None (use cql_weight), got {self.gripper_cql_weight}")
        if self.cql_weight < 0 or self.cql_samples < 1 or (self.cql_batch is not None and self.cql_batch < 1):
            raise ValueError(f"cql_weight must be ≥ 0, cql_samples and cql_batch ≥ 1, got {self.cql_weight}, "
                             f"{self.cql_samples} and {self.cql_batch}")


@dataclass(frozen=True)
class MixConfig:
    """Fractions of each buffer in every minibatch (exact counts, interleaved)."""

    fractions: tuple[tuple[str, float], ...] = (("sim", 0.25), ("real", 0.25), ("online", 0.5))
    """(buffer name, fraction) pairs summing to 1; names: 'sim' (D_sim), 'real' (D_real / demos), 'online' (R)."""
    append_success_to_real: bool = True
    """Append successful online episodes to D_real (SimLauncher §III)."""

    def __post_init__(self) -> None:
        total = sum(f for _, f in self.fractions)
        if abs(total - 1.0) > 1e-6 or any(f < 0 for _, f in self.fractions):
            raise ValueError(f"mix fractions must be ≥ 0 and sum to 1, got {self.fractions}")

    def as_dict(self) -> dict[str, float]:
        return {k: f for k, f in self.fractions if f > 0}


def agent_fields() -> set[str]:
    """The names an agent override may set (every ``AgentConfig`` field)."""
    from dataclasses import fields

    return {f.name for f in fields(AgentConfig)}


def parse_agent_overrides(items) -> dict:
    """``AgentConfig`` field overrides from ``FIELD=VALUE`` items, values read as YAML (lists become tuples).

    ``items`` is a list (``simlauncher train --agent A --agent B``) or one string of comma-separated items (the
    learner's and actor's ``agent_overrides`` ROS parameter: ``proposal_margin=0.02,gripper_epsilon=0.1``; a
    list value keeps its commas, ``critic_hidden=[128,128]``). Raises ValueError naming the bad item."""
    import re

    import yaml

    if isinstance(items, str):  # split only at commas that start a new FIELD=
        items = [s for s in re.split(r",\s*(?=[A-Za-z_]\w*\s*=)", items.strip()) if s.strip()]
    known, out = agent_fields(), {}
    for item in items:
        key, sep, raw = (s.strip() for s in item.partition("="))
        if not sep or key not in known:
            raise ValueError(f"agent overrides are FIELD=VALUE with FIELD one of {', '.join(sorted(known))}; "
                             f"got {item!r}")
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError as exc:
            raise ValueError(f"agent override {item!r}: the value is not valid YAML ({exc})") from None
        if isinstance(value, str):  # YAML 1.1 reads '3e-5' (no dot) as a string
            try:
                value = float(value)
            except ValueError:
                pass
        out[key] = tuple(value) if isinstance(value, list) else value
    return out
