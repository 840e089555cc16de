# A quadruped leg as a URDF describes it before its fixed joints are merged: the bodies right
# after each revolute joint are 1 g motor rotors and brackets (the 2 kg drive housings hang off
# fixed joints, and the foot is a frame). The chain is the same as specs/quadruped.yaml's. Its
# torques are milli-newton-metres: `check` must sample ground forces and body accelerations
# scaled to such a leg (a fixed 500 N buries H q̈ under the rounding of the ground force's
# torque). Units: SI. Schema: docs/spec.md.
name: light_links
description: Quadruped leg whose joint bodies weigh 1 g each (unmerged URDF links).

parameters:
  hip_offset: { value: 0.08, unit: m }
  thigh: { value: 0.213, unit: m }
  shank: { value: 0.213, unit: m }
  m_link: { value: 0.001, unit: kg, doc: "Each joint body: a rotor and its bracket" }
  g: { value: 9.81, unit: m/s² }

body:
  gravity: g
  shoulder: [0.1881, 0.04675, 0.0]

links:
  - name: hip_abduction
    axis: [1, 0, 0]
    tip: [0, hip_offset, 0]
    com: [0.0, 0.01, 0.0]
    mass: m_link
    inertia: [1.0e-7, 1.0e-7, 1.0e-7]
  - name: hip_flexion
    rotation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    axis: [0, 0, 1]
    tip: [thigh, 0, 0]
    com: [0.01, 0.0, 0.0]
    mass: m_link
    inertia: [1.0e-7, 1.0e-7, 1.0e-7]
  - name: knee
    axis: [0, 0, 1]
    tip: [shank, 0, 0]
    com: [0.01, 0.0, 0.0]
    mass: m_link
    inertia: [1.0e-7, 1.0e-7, 1.0e-7]
