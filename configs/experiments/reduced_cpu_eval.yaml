# The warm-start comparison again, now with evaluation trials (TrainConfig.eval_every): every 1000 env steps
# (and at step 0) the current policy runs 20 deterministic episodes on the held-out scenes of
# simlauncher/rl/evaluation.py — the paper's "20 evaluation trials" for Table I. Agent defaults (the actor
# stays the distilled BC policy for the whole 3000 steps: actor_update_after 20 000). docs/results.md.
#   simlauncher experiment configs/experiments/reduced_cpu_eval.yaml
name: reduced_cpu_eval
description: pick_place, 3 seeds, 3000 steps, SimLauncher / IBRL / RLPD / BC with evaluation trials every 1000 steps.
out_dir: runs/experiments/reduced_cpu_eval
results_dir: docs/results/reduced_cpu_eval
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
  # what the suite ran with (the default became 0.02 afterwards, on probes p14/p15; docs/rl.md)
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
    methods: [simlauncher, ibrl, rlpd, bc]
    seeds: [0, 1, 2]
  - name: ablations
    methods: [no_sim_demo, no_real_demo, no_action_proposal]
    seeds: [0, 1, 2]
