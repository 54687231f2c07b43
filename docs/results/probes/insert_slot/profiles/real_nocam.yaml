# `real` with its camera extrinsic offsets removed (nineteenth round diagnostic)
name: real_nocam
physics:
  friction_scale: 0.75
  object_mass_scale: 1.3
  arm_damping: 2.5
  finger_kp: 700.0
controller:
  kp_pos: 300.0
  kp_rot: 250.0
  damping_ratio: 0.8
  kp_null: 6.0
latency_steps: 1
noise:
  action_std: 0.05
  proprio_std: 0.002
  image_std: 4.0
visual:
  light_diffuse:
  - 0.85
  - 0.75
  - 0.6
  headlight:
  - 0.2
  - 0.2
  - 0.22
  table_rgba:
  - 0.75
  - 0.8
  - 0.85
  - 1.0
  table_texture: false
  robot_rgba:
  - 0.85
  - 0.86
  - 0.84
  - 1.0
  object_rgba:
    banana:
    - 0.9
    - 0.75
    - 0.25
    - 1.0
    scale:
    - 0.15
    - 0.16
    - 0.2
    - 1.0
    toast:
    - 0.72
    - 0.5
    - 0.26
    - 1.0
    toaster:
    - 0.6
    - 0.62
    - 0.66
    - 1.0
    can:
    - 0.7
    - 0.12
    - 0.15
    - 1.0
camera_offsets: {}
