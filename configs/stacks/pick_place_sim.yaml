# SimLauncher on the simulated robot: the MuJoCo twin in its `real` profile stands in for the physical
# world. Four separate ROS 2 processes; `simlauncher up configs/stacks/pick_place_sim.yaml`.
# Artifacts (BC policy, D_sim, D_real bags) are built by `make demo` / `simlauncher demo --prepare-only`.
# The agent settings are pick_place's best recipe (docs/results.md "Where each task stands"; place_round22.sh
# sl_S: warm-up 500 steps, UTD 1, proposal_margin 0.02, gripper ε 0.1); learner and actor carry the same
# agent_overrides. `make demo` sets the paths and the budget (max_env_steps) of its run.
name: pick_place_sim
grace_s: 20
env:
  MUJOCO_GL: egl
nodes:
  - name: sim
    script: simlauncher-sim
    params: {task: pick_place, profile: real, mode: lockstep, image_size: 64, seed: 0}
  - name: masks
    script: simlauncher-mask-tracker
    params: {robot: robot, cameras: "front,side", backend: ground_truth, lock_step: true}
  - name: learner
    script: simlauncher-learner
    params:
      task: pick_place
      method: simlauncher
      bc_policy: runs/demo/artifacts/pick_place/bc/bc_policy.rec
      sim_demos: runs/demo/artifacts/pick_place/sim_demos
      real_demos: runs/demo/artifacts/pick_place/real_demos/bags
      run_dir: runs/demo/rl/learner
      utd: 1.0
      warmup_steps: 500
      agent_overrides: "gripper_epsilon=0.1,proposal_margin=0.02"
      seed: 0
  - name: actor
    script: simlauncher-actor
    params:
      task: pick_place
      method: simlauncher
      mode: train
      control: lockstep
      bc_policy: runs/demo/artifacts/pick_place/bc/bc_policy.rec
      run_dir: runs/demo/rl/actor
      max_env_steps: 5000
      agent_overrides: "gripper_epsilon=0.1,proposal_margin=0.02"
      seed: 0
