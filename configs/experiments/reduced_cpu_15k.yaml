# The issue's budget (15 000 env steps = 25 robot-minutes at 10 Hz) for SimLauncher (3 seeds), IBRL and RLPD
# (seed 0) on pick_place, `real` profile. Same inputs, networks and hyper-parameters as reduced_cpu_eval.yaml;
# only `steps` differs. Nothing in a run depends on its total length (β anneals over 20 000 env steps, the
# actor stays frozen until 20 000), so a run here is the reduced_cpu_eval run continued: the suite was started
# with those runs' step-3000 directories copied in, and each resumed from its checkpoint (docs/results.md).
#   simlauncher experiment configs/experiments/reduced_cpu_15k.yaml
name: reduced_cpu_15k
description: pick_place, 15 000 env steps, SimLauncher (seeds 0-2) / IBRL / RLPD (seed 0) with evaluation trials every 1000 steps.
out_dir: runs/experiments/reduced_cpu_15k
results_dir: docs/results/reduced_cpu_15k
workers: 2
reset_s: 10.0
control_hz: 10.0
train:
  profile: real
  steps: 15000
  image_size: 64
  utd: 1
  batch_size: 256
  warmup_steps: 500
  checkpoint_every: 500
  eval_every: 1000
  eval_trials: 20
  agent_overrides: {gripper_epsilon: 0.1}
tasks:
  pick_place:
    sim_bc: runs/exp/pick_place/bc_sim/bc_policy.rec
    human_bc: runs/exp/pick_place/bc_human.rec
    sim_demos: runs/exp/pick_place/dsim
    real_demos: runs/exp/pick_place/dreal
    human_demos: runs/exp/pick_place/human0
groups:
  - name: main
    methods: [simlauncher, ibrl, rlpd]
    seeds: [0]
  - name: seeds
    methods: [simlauncher]
    seeds: [1, 2]
  - name: baseline_seeds   # added in a later session: the baselines' seeds 1 and 2, continued the same way
    methods: [ibrl, rlpd]
    seeds: [1, 2]
