# The reduced suite with the agent's current defaults (warm start: actor distilled from the BC policy, 1000
# offline updates on the demo buffers, Monte-Carlo lower bound, critic-only phase; docs/rl.md "Cold start"),
# 1 ms physics. docs/results.md, "RL experiments".
# Same methods, inputs, networks and hyper-parameters as paper_full.yaml; fewer env steps and seeds,
# pick_place only, because a 15 000-step run costs ~25-30 min of one core here.
#   simlauncher experiment configs/experiments/reduced_cpu_warm.yaml
name: reduced_cpu_warm
description: pick_place only, 2 seeds, short budget, agent defaults with the warm start.
out_dir: runs/experiments/reduced_cpu_warm
results_dir: docs/results/reduced_cpu_warm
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
  # what the suite ran with (the default was raised to 20 000 afterwards, on the end-to-end run's evidence)
  agent_overrides: {actor_update_after: 3000, gripper_epsilon: 0.1}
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
    seeds: [0]
