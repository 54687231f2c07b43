# Dex Grasp (Franka + LEAP hand, 14-D continuous action, no gripper critic) under the evaluation protocol of
# reduced_cpu_eval: 3000 env steps, 3 seeds, evaluation trials every 1000 steps. Inputs from
#   scripts/prep_task_inputs.sh dex_grasp runs/pre2/s19_dex_seed1_bc10 1500
# (D_sim: 100 success-only rollouts of the SAC state policy, post-rendered; BC 1500 steps; D_real: 20
# successful BC rollouts in `real`; 20 stand-in human demos in `real`). docs/results.md "Dex Grasp".
#   simlauncher experiment configs/experiments/reduced_cpu_dex.yaml
name: reduced_cpu_dex
description: dex_grasp, 3 seeds, 3000 steps, SimLauncher / IBRL / RLPD / BC with evaluation trials every 1000 steps.
out_dir: runs/experiments/reduced_cpu_dex
results_dir: docs/results/reduced_cpu_dex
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
  eval_every: 1000
  eval_trials: 20
tasks:
  dex_grasp:
    sim_bc: runs/exp/dex_grasp/bc_sim/bc_policy.rec
    human_bc: runs/exp/dex_grasp/bc_human.rec
    sim_demos: runs/exp/dex_grasp/dsim
    real_demos: runs/exp/dex_grasp/dreal
    human_demos: runs/exp/dex_grasp/human0
groups:
  - name: main
    methods: [simlauncher, ibrl, rlpd, bc]
    seeds: [0, 1, 2]
