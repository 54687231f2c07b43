# pick_insert's best recipe (docs/results.md "Where each task stands") over ROS: the four processes of
# pick_place_sim.yaml with the twentieth round's inputs and issue 9's budget.
#   inputs:  docs/results/probes/insert_round19.sh dlat bclat_0 bclat_1, then insert_round20.sh launch (the
#            latency-1 twin demos, the BC on them, the launch selection and D_real; twenty-fifth round, "Inputs rebuilt")
#   run:     simlauncher up configs/stacks/pick_insert_recipe_sim.yaml      (stops by itself at 15 000 env steps)
#   then:    simlauncher experiment eval-learner --learner runs/ros_recipe/pick_insert/learner --image-size 128
# The agent settings are the in-process probe runs' (insert_round20.sh gcql: warm-up 500 steps, UTD 1,
# gripper ε 0.1, proposal_margin 0.02, gripper CQL 0.5, 128² images); learner and actor must carry the same agent_overrides.
name: pick_insert_recipe_sim
grace_s: 20
env:
  MUJOCO_GL: egl
nodes:
  - name: sim
    script: simlauncher-sim
    params: {task: pick_insert, profile: real, mode: lockstep, image_size: 128, seed: 0}
  - name: masks
    script: simlauncher-mask-tracker
    params: {robot: robot, cameras: "front,side", backend: ground_truth, lock_step: true}
  - name: learner
    script: simlauncher-learner
    params:
      task: pick_insert
      method: simlauncher
      bc_policy: runs/exp/pick_insert/bc_slotlat128_s0/bc_policy.rec
      sim_demos: runs/exp/pick_insert/dslot_lat1_128
      real_demos: runs/exp/pick_insert_sel19/sel_0
      run_dir: runs/ros_recipe/pick_insert/learner
      utd: 1.0
      warmup_steps: 500
      agent_overrides: "gripper_epsilon=0.1,proposal_margin=0.02,gripper_cql_weight=0.5"
      seed: 0
  - name: actor
    script: simlauncher-actor
    params:
      task: pick_insert
      method: simlauncher
      mode: train
      control: lockstep
      bc_policy: runs/exp/pick_insert/bc_slotlat128_s0/bc_policy.rec
      run_dir: runs/ros_recipe/pick_insert/actor
      max_env_steps: 15000
      agent_overrides: "gripper_epsilon=0.1,proposal_margin=0.02,gripper_cql_weight=0.5"
      seed: 0
