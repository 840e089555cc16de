# A planar three-link leg without a foot: hip, knee and ankle about the body's right axis (e02),
# hanging below the body. Kinematics only: `leg-codegen` derives the dynamics (form = derived).
# Units: SI. Frames and schema: docs/spec.md.
name: planar3
description: Planar three-link leg (hip, knee, ankle about the body's lateral axis), no foot spring.

parameters:
  L1: { value: 0.25, unit: m, doc: "Thigh length" }
  L2: { value: 0.25, unit: m, doc: "Shank length" }
  L3: { value: 0.12, unit: m, doc: "Lower-leg segment, ankle to tip" }
  c1: { value: 0.11, unit: m, doc: "Thigh centre of mass from the hip" }
  c2: { value: 0.10, unit: m, doc: "Shank centre of mass from the knee" }
  c3: { value: 0.05, unit: m, doc: "Segment centre of mass from the ankle" }
  m1: { value: 1.8, unit: kg }
  m2: { value: 0.7, unit: kg }
  m3: { value: 0.25, unit: kg }
  g: { value: 9.81, unit: m/s² }

body:
  gravity: g
  shoulder: [0.2, 0.12, 0.08]      # the hip, from the body's centre of mass (forward, right, down)

links:
  # e11 = e03 (down), e12 = e01 (forward), e13 = e02 (right): the joints turn about e02.
  - name: hip
    rotation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    axis: [0, 0, 1]
    tip: [L1, 0, 0]
    com: [c1, 0, 0]
    mass: m1
    inertia: [0.0012, 0.0105, 0.0105]
    limits: [-1.6, 1.6]
  - name: knee
    axis: [0, 0, 1]
    tip: [L2, 0, 0]
    com: [c2, 0, 0]
    mass: m2
    inertia: [0.0004, 0.0041, 0.0041]
    limits: [-2.6, 0.0]
  - name: ankle
    axis: [0, 0, 1]
    tip: [L3, 0, 0]
    com: [c3, 0, 0]
    mass: m3
    inertia: [0.00005, 0.0003, 0.0003]
    limits: [-1.0, 1.0]
