# specs/quadruped.yaml written the way a URDF places joints: each link's `origin` (xyz, and rpy
# in radians, formulas of parameters allowed) in the previous link's frame, and gravity as a
# vector in a world whose z axis points up. The same leg in the same body frame:
# tests/tests/interface.rs checks that every output equals the original's, the attitude of this
# z-up world being the z-down world's rolled by π.
name: quadruped_urdf_style
description: specs/quadruped.yaml with URDF-style joint origins and gravity along -z.

parameters:
  hip_offset: { value: 0.08, unit: m }
  thigh: { value: 0.22, unit: m }
  shank: { value: 0.22, unit: m }
  m_hip: { value: 0.55, unit: kg }
  m_thigh: { value: 0.9, unit: kg }
  m_shank: { value: 0.15, unit: kg }
  g: { value: 9.81, unit: m/s² }

body:
  gravity: [0, 0, -g]

links:
  - name: hip_abduction
    origin: { xyz: [0.19, 0.05, 0.0] }
    axis: [1, 0, 0]
    com: [0.005, 0.045, 0.002]
    mass: m_hip
    inertia:
      - [0.00040, 0.00002, 0.00001]
      - [0.00002, 0.00030, 0.00003]
      - [0.00001, 0.00003, 0.00045]
    limits: [-0.8, 0.8]
  - name: hip_flexion              # x down, y forward, z lateral: Rz(-π/2)·Ry(-π/2)
    origin: { xyz: [0, hip_offset, 0], rpy: [0, -pi / 2, -pi / 2] }
    axis: [0, 0, 1]
    com: [0.03, 0.0, 0.018]
    mass: m_thigh
    inertia:
      - [0.00060, 0.00010, 0.00004]
      - [0.00010, 0.00520, 0.00002]
      - [0.00004, 0.00002, 0.00530]
    limits: [-2.5, 2.5]
  - name: knee
    origin: { xyz: [thigh, 0, 0] }
    axis: [0, 0, 1]
    tip: [shank, 0, 0]
    com: [0.09, 0.004, 0.0]
    mass: m_shank
    inertia:
      - [0.00004, 0.00001, 0.0]
      - [0.00001, 0.00080, 0.0]
      - [0.0, 0.0, 0.00082]
    limits: [-2.8, -0.1]
