# specs/quadruped.yaml's leg (a right front leg) reflected by hand in its frame's x–z plane:
# every y of a point negated, each fixed rotation A as S A S (S = diag(1, −1, 1)), the inertia
# products with one y index negated, and each axis a as −S a (an axis is a pseudovector). The
# vehicle tests compare a vehicle with these legs to one whose left legs are `mirror:`s.
name: quadruped_left
description: The quadruped leg, reflected by hand (a left front leg).

parameters:
  hip_offset: { value: 0.08, unit: m }
  thigh: { value: 0.22, unit: m }
  shank: { value: 0.22, unit: m }
  m_hip: { value: 0.55, unit: kg }
  m_thigh: { value: 0.9, unit: kg }
  m_shank: { value: 0.15, unit: kg }
  g: { value: 9.81, unit: m/s² }

body:
  gravity: g
  shoulder: [0.19, -0.05, 0.0]

links:
  - name: hip_abduction
    axis: [-1, 0, 0]
    tip: [0, -0.08, 0]
    com: [0.005, -0.045, 0.002]
    mass: m_hip
    inertia:
      - [0.00040, -0.00002, 0.00001]
      - [-0.00002, 0.00030, -0.00003]
      - [0.00001, -0.00003, 0.00045]
    limits: [-0.8, 0.8]
  - name: hip_flexion
    rotation: [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
    axis: [0, 0, -1]
    tip: [thigh, 0, 0]
    com: [0.03, 0.0, 0.018]
    mass: m_thigh
    inertia:
      - [0.00060, -0.00010, 0.00004]
      - [-0.00010, 0.00520, -0.00002]
      - [0.00004, -0.00002, 0.00530]
    limits: [-2.5, 2.5]
  - name: knee
    axis: [0, 0, -1]
    tip: [shank, 0, 0]
    com: [0.09, -0.004, 0.0]
    mass: m_shank
    inertia:
      - [0.00004, -0.00001, 0.0]
      - [-0.00001, 0.00080, 0.0]
      - [0.0, 0.0, 0.00082]
    limits: [-2.8, -0.1]
