# `twin` with one control period of command latency (latency_steps 1): a measurable quantity a digital twin can model; nineteenth round
name: twin_latency1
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
latency_steps: 1
noise:
  action_std: 0.0
  proprio_std: 0.0
  image_std: 0.0
visual:
  light_diffuse:
  - 0.7
  - 0.7
  - 0.7
  headlight:
  - 0.3
  - 0.3
  - 0.3
  table_rgba:
  - 1.0
  - 1.0
  - 1.0
  - 1.0
  table_texture: true
  robot_rgba:
  - 0.92
  - 0.92
  - 0.95
  - 1.0
  object_rgba:
    banana:
    - 0.95
    - 0.82
    - 0.2
    - 1.0
    scale:
    - 0.25
    - 0.25
    - 0.28
    - 1.0
    toast:
    - 0.82
    - 0.6
    - 0.32
    - 1.0
    toaster:
    - 0.75
    - 0.75
    - 0.78
    - 1.0
    can:
    - 0.8
    - 0.1
    - 0.1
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
