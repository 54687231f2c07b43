# Recovery demos for the gripper critic (issue 9, after docs/rl.md's seventh round): SimLauncher on pick_place
# with D_sim from `EarlyCloseExpert` — the scripted expert, but half of the 100 episodes close the gripper on
# nothing high above the banana for 2-4 steps and then reopen — against the same agent with the plain expert
# D_sim (group `control`: same BC, D_real, settings and seed). The BC policy is not retrained: only the RL
# buffers change. Recovery with 3 seeds, the control with seed 0 (a 15 000-step run is ~40 min of one core on an
# idle machine; reduced_cpu_15k's SimLauncher seeds 0-2 are the older control). Inputs:
# scripts/prep_task_inputs.sh pick_place expert, with the shipped BC (artifacts/pick_place/bc_policy.rec) copied
# to $D/bc_sim/bc_policy.rec before its head-bc and rollouts steps (the current pipeline's own seed-0 BC
# succeeds 0/20 in `real`: docs/results.md, "Eleventh round"), then
#   P=".venv/bin/python -m simlauncher.cli pretrain"; D=runs/exp/pick_place
#   $P collect --out $D/states_recovery --task pick_place --source expert --expert-factory sim_node.expert:early_close_expert --episodes 100 --workers 1 --seed 0
#   $P render $D/states_recovery --out $D/dsim_recovery --task pick_place --image-size 64 --workers 1
#   simlauncher experiment configs/experiments/reduced_cpu_recovery.yaml
name: reduced_cpu_recovery
description: pick_place, 15 000 steps, SimLauncher with early-close recovery demos as D_sim against plain expert demos (seed 0), evaluation trials every 1000 steps.
out_dir: runs/experiments/reduced_cpu_recovery
results_dir: docs/results/reduced_cpu_recovery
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
  agent_overrides: {gripper_epsilon: 0.1}   # as reduced_cpu_15k
tasks:
  pick_place:
    sim_bc: runs/exp/pick_place/bc_sim/bc_policy.rec
    human_bc: runs/exp/pick_place/bc_human.rec
    sim_demos: runs/exp/pick_place/dsim
    real_demos: runs/exp/pick_place/dreal
    human_demos: runs/exp/pick_place/human0
    sim_demos_recovery: runs/exp/pick_place/dsim_recovery
groups:
  - name: control
    methods: [simlauncher]
    seeds: [0]
  - name: recovery
    methods: [simlauncher]
    variant: recovery
    inputs: {sim_demos: sim_demos_recovery}
    seeds: [0, 1, 2]
