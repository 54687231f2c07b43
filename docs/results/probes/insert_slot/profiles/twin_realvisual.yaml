# `twin` with the `real` lighting, colours and pixel noise (nineteenth round diagnostic)
name: twin_realvisual
physics:
  friction_scale: 1.0
  object_mass_scale: 1.0
  arm_damping: 1.0
  finger_kp: 1000.0
controller:
  kp_pos: 400.0
  kp_rot: 300.0
  damping_ratio: 1.0
  kp_null: 10.0
latency_steps: 0
noise:
  action_std: 0.0
  proprio_std: 0.0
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
camera_offsets:
  front:
    pos:
    - 0.0
    - 0.0
    - 0.0
    euler_deg:
    - 0.0
    - 0.0
    - 0.0
  side:
    pos:
    - 0.0
    - 0.0
    - 0.0
    euler_deg:
    - 0.0
    - 0.0
    - 0.0
