# pick_place's best recipe (docs/results.md "Where each task stands") over ROS: the four processes of
# pick_place_sim.yaml with issue 9's inputs and budget instead of the demo's small ones.
#   inputs:  docs/results/probes/place_round22.sh inputs bc dreal   (D_sim, the seed-1 launch BC, its D_real)
#   run:     simlauncher up configs/stacks/pick_place_recipe_sim.yaml      (stops by itself at 15 000 env steps)
#   then:    simlauncher experiment eval-learner --learner runs/ros_recipe/pick_place/learner --out F.json
# The agent settings are the in-process probe runs' (place_round22.sh sl_S: warm-up 500 steps, UTD 1,
# proposal_margin 0.02, gripper ε 0.1); learner and actor must carry the same agent_overrides.
name: pick_place_recipe_sim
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
      bc_policy: runs/bcvar/s1/bc_policy.rec
      sim_demos: runs/exp/pick_place/dsim
      real_demos: runs/exp/pick_place_sel/sel_s1
      run_dir: runs/ros_recipe/pick_place/learner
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
      bc_policy: runs/bcvar/s1/bc_policy.rec
      run_dir: runs/ros_recipe/pick_place/actor
      max_env_steps: 15000
      agent_overrides: "gripper_epsilon=0.1,proposal_margin=0.02"
      seed: 0
