# SimLauncher on the real Franka (Pick and Place): sim_node is replaced by the Franka driver and two
# camera nodes; everything downstream (mask tracker, actor, learner) is unchanged because the drivers
# speak exactly sim_node's robot interface. `simlauncher up configs/stacks/pick_place_franka.yaml`.
# Before the first run: docs/hardware.md (FCI, RT kernel, static IP, camera calibration).
name: pick_place_franka
grace_s: 8
nodes:
  - name: franka
    script: simlauncher-franka
    params:
      task: pick_place
      backend: panda            # 'fake' for a dry run without the arm
      robot_ip: 172.16.0.2
      max_step_m: 0.03          # = sim_node EnvConfig.max_step_m
      workspace_min: [0.30, -0.30, 0.02]
      workspace_max: [0.75, 0.30, 0.40]
      home_xyz: [0.5, 0.0, 0.3]
  - name: cam_front
    script: simlauncher-camera
    params: {camera: front, source: realsense, device: "", width: 128, height: 128, sync_topic: joint_states}
  - name: cam_side
    script: simlauncher-camera
    params: {camera: side, source: opencv, device: /dev/video2, width: 128, height: 128, sync_topic: joint_states}
  - name: masks
    script: simlauncher-mask-tracker
    params: {robot: robot, cameras: "front,side", backend: opencv, realtime_priority: 20}
  - name: learner
    script: simlauncher-learner
    params:
      task: pick_place
      method: simlauncher
      bc_policy: runs/real/artifacts/pick_place/bc_policy.rec
      sim_demos: runs/real/artifacts/pick_place/sim_demos
      real_demos: runs/real/artifacts/pick_place/real_demos/bags   # successes only: the collect mode writes failures to real_demos/bags_failed
      run_dir: runs/real/learner
      utd: 1.0
      warmup_steps: 500
      agent_overrides: "gripper_epsilon=0.1,proposal_margin=0.02"   # the recipe's settings (pick_place_recipe_sim.yaml); the actor's must match
      seed: 0
  - name: actor
    script: simlauncher-actor
    params:
      task: pick_place
      method: simlauncher
      mode: train
      control: wallclock        # real robot: 10 Hz timer (no lock-step)
      realtime_priority: 20     # SCHED_FIFO control thread (needs CAP_SYS_NICE; warns and runs normally without)
      command_delay_ms: 25      # commands leave on the camera tick grid, stamp + 25 ms (docs/bench/system.md)
      bc_policy: runs/real/artifacts/pick_place/bc_policy.rec
      run_dir: runs/real/actor
      max_env_steps: 15000      # issue 9's budget: the actor stops at the end of that episode
      agent_overrides: "gripper_epsilon=0.1,proposal_margin=0.02"
      seed: 0
