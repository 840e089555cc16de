# A humanoid's leg with a toe joint, seven joints, written in a URDF's frames: the pelvis frame
# is x forward, y left, z up, gravity is along -z, and each joint is placed by its `origin` in
# the previous link's frame. The limit of what tests/tests/joint_counts.rs exercises (2 to 7).
name: seven_joints
description: hip yaw, roll, pitch, knee, ankle pitch, roll and a toe joint; z-up pelvis frame.

parameters:
  hip_width: { value: 0.09, unit: m }
  thigh: { value: 0.36, unit: m }
  shank: { value: 0.35, unit: m }
  ankle_height: { value: 0.06, unit: m }
  toe: { value: 0.12, unit: m }
  m_thigh: { value: 3.2, unit: kg }
  m_shank: { value: 1.9, unit: kg }
  g: { value: 9.81, unit: m/s² }

body:
  gravity: [0, 0, -g]

links:
  - name: hip_yaw
    origin: { xyz: [0.0, hip_width, -0.05] }
    axis: [0, 0, 1]
    mass: 0.8
    com: [0.0, 0.0, -0.03]
    inertia:
      - [0.0012, 0.0, 0.0001]
      - [0.0, 0.0011, 0.0]
      - [0.0001, 0.0, 0.0009]
    limits: [-0.8, 0.8]
  - name: hip_roll
    origin: { xyz: [0.0, 0.0, -0.06], rpy: [0.0, 0.0, pi / 36] }
    axis: [1, 0, 0]
    mass: 1.1
    com: [0.01, 0.0, -0.01]
    inertia:
      - [0.0016, 0.0, 0.0]
      - [0.0, 0.0019, 0.0002]
      - [0.0, 0.0002, 0.0014]
    limits: [-0.5, 0.6]
  - name: hip_pitch
    origin: { xyz: [0.0, 0.0, 0.0] }
    axis: [0, 1, 0]
    mass: m_thigh
    com: [0.005, 0.01, -thigh / 2]
    inertia:
      - [0.041, 0.0002, 0.0011]
      - [0.0002, 0.042, 0.0005]
      - [0.0011, 0.0005, 0.0045]
    limits: [-1.8, 0.6]
  - name: knee
    origin: { xyz: [0.0, 0.0, -thigh], rpy: [0.0, pi / 90, 0.0] }
    axis: [0, 1, 0]
    mass: m_shank
    com: [0.0, 0.0, -0.16]
    inertia:
      - [0.022, 0.0, 0.0004]
      - [0.0, 0.022, 0.0]
      - [0.0004, 0.0, 0.0021]
    limits: [0.0, 2.4]
  - name: ankle_pitch
    origin: { xyz: [0.0, 0.0, -shank] }
    axis: [0, 1, 0]
    mass: 0.3
    com: [0.0, 0.0, 0.0]
    inertia:
      - [0.0002, 0.0, 0.0]
      - [0.0, 0.0002, 0.0]
      - [0.0, 0.0, 0.0002]
    limits: [-1.0, 0.7]
  - name: ankle_roll
    origin: { xyz: [0.0, 0.0, 0.0] }
    axis: [1, 0, 0]
    mass: 0.9
    com: [0.03, 0.0, -0.04]
    inertia:
      - [0.0011, 0.0, 0.0003]
      - [0.0, 0.0032, 0.0]
      - [0.0003, 0.0, 0.0036]
    limits: [-0.4, 0.4]
  - name: toe
    origin: { xyz: [0.1, 0.0, -ankle_height] }
    axis: [0, 1, 0]
    tip: [toe / 2, 0.0, 0.0]
    mass: 0.15
    com: [0.04, 0.0, 0.0]
    inertia:
      - [0.0001, 0.0, 0.0]
      - [0.0, 0.0002, 0.0]
      - [0.0, 0.0, 0.0002]
    limits: [-0.5, 1.0]
