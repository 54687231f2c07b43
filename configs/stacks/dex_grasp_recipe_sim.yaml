# dex_grasp's best recipe (docs/results.md "Where each task stands") over ROS: the sim node plays the Franka +
# LEAP hand (the same topics as dex_grasp_franka_leap.yaml's drivers), with the sixteenth round's inputs and
# issue 9's budget. The recipe's actor learns (a residual bounded to ±0.05 around the BC action), so the
# weights streamed to the actor change the acting policy itself, not only the proposal's choice.
#   inputs:  docs/results/probes/dex_round23.sh inputs (D_sim, BC seed 0 = the launch candidate 1), then its D_real:
#            simlauncher experiment rollouts --task dex_grasp --image-size 64 --successes 20 --max-attempts 40 \
#              --bc runs/exp/dex_grasp/bc_sim_s0/bc_policy.rec --out runs/exp/dex_grasp_sel/sel_1
#   run:     simlauncher up configs/stacks/dex_grasp_recipe_sim.yaml      (stops by itself at 15 000 env steps)
#   then:    simlauncher experiment eval-learner --learner runs/ros_recipe/dex_grasp/learner
# The agent settings are the in-process probe runs' (dex_round17.sh: warm-up 500 steps, UTD 1,
# actor_update_after 1000, actor_residual_scale 0.05, no proposal margin); learner and actor carry the same.
name: dex_grasp_recipe_sim
grace_s: 20
env:
  MUJOCO_GL: egl
nodes:
  - name: sim
    script: simlauncher-sim
    params: {task: dex_grasp, profile: real, mode: lockstep, image_size: 64, seed: 0}
  - name: masks
    script: simlauncher-mask-tracker
    params: {robot: robot, cameras: "front", backend: ground_truth, lock_step: true}
  - name: learner
    script: simlauncher-learner
    params:
      task: dex_grasp
      method: simlauncher
      bc_policy: runs/exp/dex_grasp/bc_sim_s0/bc_policy.rec
      sim_demos: runs/exp/dex_grasp/dsim
      real_demos: runs/exp/dex_grasp_sel/sel_1
      run_dir: runs/ros_recipe/dex_grasp/learner
      utd: 1.0
      warmup_steps: 500
      agent_overrides: "actor_update_after=1000,actor_residual_scale=0.05"
      seed: 0
  - name: actor
    script: simlauncher-actor
    params:
      task: dex_grasp
      method: simlauncher
      mode: train
      control: lockstep
      bc_policy: runs/exp/dex_grasp/bc_sim_s0/bc_policy.rec
      run_dir: runs/ros_recipe/dex_grasp/actor
      max_env_steps: 15000
      agent_overrides: "actor_update_after=1000,actor_residual_scale=0.05"
      seed: 0
