# First RL round on pick_insert, now that a visuomotor BC inserts (docs/results.md "Where the pick_insert BC
# fails": the funnel-expert BC at 128², 25 % in twin, 20 % in real). Inputs, all at 128² (the BC's input size):
#   D_sim   = 100 funnel-expert demos (pretrain collect --expert-approach funnel, seed 0)
#   sim-BC  = bc_funnel128_3000 (3000 steps, 128² recipe)
#   D_real  = 20 successful sim-BC rollouts in `real` (experiment rollouts --image-size 128)
#   human   = 20 stand-in human demos in `real` (expert_human, funnel approach, seed 7) + a human-BC head on the
#             frozen sim encoder (experiment head-bc)
# Agent defaults; the protocol of reduced_cpu_eval (evaluation trials every 1000 steps). Commands: docs/results.md.
#   simlauncher experiment configs/experiments/reduced_cpu_insert.yaml
name: reduced_cpu_insert
description: pick_insert, 3000 steps, SimLauncher / IBRL / RLPD (seeds 0-2) and SimLauncher w/o sim demos (seed 0), evaluation trials every 1000 steps.
out_dir: runs/experiments/reduced_cpu_insert
results_dir: docs/results/reduced_cpu_insert
workers: 2
reset_s: 10.0
control_hz: 10.0
train:
  profile: real
  steps: 3000
  image_size: 128
  utd: 1
  batch_size: 256
  warmup_steps: 500
  checkpoint_every: 500
  eval_every: 1000
  eval_trials: 20
tasks:
  pick_insert:
    sim_bc: runs/exp/pick_insert/bc_funnel128_3000/bc_policy.rec
    human_bc: runs/exp/pick_insert/bc_human_funnel.rec
    sim_demos: runs/exp/pick_insert/dfunnel128
    real_demos: runs/exp/pick_insert/dreal_funnel
    human_demos: runs/exp/pick_insert/human0_funnel128
    # Takeaway 3: the SAC state policy's 100 hybrid episodes (runs/pre2/s17_pi_seed1/hybrid: stored uniformly over its
    # training, 68 successful), rendered: pretrain render runs/pre2/s17_pi_seed1/hybrid --out runs/exp/pick_insert/dhybrid128 --task pick_insert --image-size 128
    sim_demos_hybrid: runs/exp/pick_insert/dhybrid128
groups:
  - name: main
    methods: [simlauncher, ibrl, rlpd]
    seeds: [0]
  # w/o sim demos first: does D_sim (twin, 25 % of every batch) hold SimLauncher's gripper critic back
  # in `real`? (docs/results.md, "Sixth round": gripper_source probe)
  - name: ablations
    methods: [no_sim_demo]
    seeds: [0]
  - name: seeds
    methods: [simlauncher, ibrl, rlpd]
    seeds: [1, 2]
  # SimLauncher with the 20 human demos in place of D_real (the sim-BC's own successes): is it the timing in the
  # `real` data that IBRL's gripper critic has and SimLauncher's lacks? (docs/results.md, "Sixth round")
  - name: human_dreal
    methods: [simlauncher]
    variant: human-dreal
    inputs: {real_demos: human_demos}
    seeds: [0]
  # Takeaway 3 (paper §IV): hybrid D_sim (failures included) in place of the 100 success-only funnel demos
  - name: takeaway3
    methods: [simlauncher]
    variant: hybrid
    inputs: {sim_demos: sim_demos_hybrid}
    seeds: [0, 1]
