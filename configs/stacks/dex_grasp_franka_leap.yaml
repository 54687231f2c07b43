# SimLauncher on the real Franka + LEAP hand (Dex Grasp). The hand driver publishes its 16 joints on
# /robot/hand/joint_states; the Franka driver appends them to /robot/joint_states so one message with
# one stamp per control step carries arm + hand (as sim_node publishes it). The camera re-stamps its
# newest frame with each joint_states stamp. `simlauncher up configs/stacks/dex_grasp_franka_leap.yaml`.
name: dex_grasp_franka_leap
grace_s: 8
nodes:
  - name: leap_hand
    script: simlauncher-leap-hand
    params:
      task: dex_grasp
      port: /dev/ttyUSB0        # `python -m leap_hand_driver.emulator --link /tmp/leap_pty` for a dry run
      max_hand_step_rad: 0.2    # = sim_node EnvConfig.max_hand_step_rad
      frozen_joints: [leap_joint1, leap_joint8, leap_joint9, leap_joint10, leap_joint11]
      frozen_positions: [0.0, 0.0, 0.0, 0.0, 0.0]
  - name: franka
    script: simlauncher-franka
    params:
      task: dex_grasp
      backend: panda
      robot_ip: 172.16.0.2
      max_step_m: 0.03
      reset_random_xyz: [0.04, 0.04, 0.04]   # paper Table 1: hand ±4 cm xyz
      hand_joint_states_topic: /robot/hand/joint_states
  - name: cam_front
    script: simlauncher-camera
    params: {camera: front, source: realsense, device: "", width: 128, height: 128, sync_topic: joint_states}
  - name: masks
    script: simlauncher-mask-tracker
    params: {robot: robot, cameras: "front", backend: opencv, realtime_priority: 20}
  - name: learner
    script: simlauncher-learner
    params:
      task: dex_grasp
      method: simlauncher
      bc_policy: runs/real/artifacts/dex_grasp/bc_policy.rec
      sim_demos: runs/real/artifacts/dex_grasp/sim_demos
      real_demos: runs/real/artifacts/dex_grasp/real_demos/bags   # successes only: the collect mode writes failures to real_demos/bags_failed
      run_dir: runs/real/learner
      utd: 1.0
      warmup_steps: 500
      agent_overrides: "actor_update_after=1000,actor_residual_scale=0.05"   # the recipe's settings (dex_grasp_recipe_sim.yaml); the actor's must match
      seed: 0
  - name: actor
    script: simlauncher-actor
    params:
      task: dex_grasp
      method: simlauncher
      mode: train
      control: wallclock        # real robot: 10 Hz timer (no lock-step)
      realtime_priority: 20     # SCHED_FIFO control thread (needs CAP_SYS_NICE; warns and runs normally without)
      command_delay_ms: 25      # commands leave on the camera tick grid, stamp + 25 ms (docs/bench/system.md)
      bc_policy: runs/real/artifacts/dex_grasp/bc_policy.rec
      run_dir: runs/real/actor
      max_env_steps: 15000      # issue 9's budget: the actor stops at the end of that episode
      agent_overrides: "actor_update_after=1000,actor_residual_scale=0.05"
      seed: 0
