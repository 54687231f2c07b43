# The reduced suite actually run on the 2-core development VM (docs/results.md, "RL experiments"), first
# version: the agent as it was before the warm start (the overrides below restore those settings; the sim ran
# 2 ms physics substeps then, 1 ms now, so a rerun gives close but not identical numbers).
# Same methods, inputs, networks and hyper-parameters as paper_full.yaml; fewer env steps and seeds,
# pick_place only, because a 15 000-step run costs ~25-30 min of one core here.
#   simlauncher experiment configs/experiments/reduced_cpu.yaml
name: reduced_cpu
description: pick_place only, 2 seeds, short budget (see docs/results.md for what was not run and why).
out_dir: runs/experiments/reduced_cpu
results_dir: docs/results/reduced_cpu
workers: 2
reset_s: 10.0
control_hz: 10.0
train:
  profile: real
  steps: 3000
  image_size: 64
  utd: 1
  batch_size: 256
  warmup_steps: 500
  checkpoint_every: 500
  agent_overrides: {actor_bc_init_steps: 0, offline_updates: 0, mc_lower_bound: false, backup_entropy: true,
                    actor_update_after: 0, actor_lr: null, gripper_epsilon: 0.1}
tasks:
  pick_place:
    sim_bc: runs/exp/pick_place/bc_sim/bc_policy.rec
    human_bc: runs/exp/pick_place/bc_human.rec
    sim_demos: runs/exp/pick_place/dsim
    real_demos: runs/exp/pick_place/dreal
    human_demos: runs/exp/pick_place/human0
    sim_demos_20: ["runs/exp/pick_place/dsim/ep_00000[0-9]*", "runs/exp/pick_place/dsim/ep_00001[0-9]*"]
groups:
  - name: main
    methods: [simlauncher, ibrl, rlpd, bc]
    seeds: [0, 1]
  - name: ablations
    methods: [no_sim_demo, no_real_demo, no_action_proposal]
    seeds: [0, 1]
  - name: takeaway2
    methods: [rlpd]
    variant: sim100
    inputs: {real_demos: sim_demos}
    seeds: [0, 1]
  - name: takeaway2
    methods: [rlpd]
    variant: sim20
    inputs: {real_demos: sim_demos_20}
    seeds: [0, 1]
