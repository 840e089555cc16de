# The paper's leg (specs/wright1999.yaml) with centres of mass off the link axes and full
# inertia tensors. The paper's simplifications no longer hold (H loses its zero block, see
# docs/errata.md), so this spec carries no formulas: the dynamics are derived from the
# kinematics (form = derived). Units: SI. Frames and schema: docs/spec.md.
name: wright1999_offaxis
description: >-
  Wright (1999)'s four-link leg with off-axis centres of mass and full inertia tensors,
  dynamics derived by leg-codegen.

parameters:
  L1: { value: 0.08, unit: m, doc: "Length of link 1 (shoulder yaw), along e11" }
  L2: { value: 0.30, unit: m, doc: "Length of link 2 (thigh)" }
  L3: { value: 0.30, unit: m, doc: "Length of link 3 (shank)" }
  L4: { value: 0.10, unit: m, doc: "Length of link 4 (spring foot), joint to tip" }
  x_C1: { value: 0.04, unit: m, doc: "Centre of mass of link 1 from joint 1, along e11" }
  x_C2: { value: 0.15, unit: m, doc: "Centre of mass of link 2 from joint 2, along e21" }
  x_C3: { value: 0.14, unit: m, doc: "Centre of mass of link 3 from joint 3, along e31" }
  y_C3: { value: 0.012, unit: m, doc: "Centre of mass of link 3 off its axis, along e32" }
  z_C3: { value: 0.02, unit: m, doc: "Centre of mass of link 3 out of the leg's plane, along e33" }
  z_C2: { value: -0.015, unit: m, doc: "Centre of mass of link 2 out of the leg's plane, along e23" }
  I2_12: { value: 0.0003, unit: kg·m² }
  I3_13: { value: 0.00004, unit: kg·m² }
  I3_23: { value: -0.00002, unit: kg·m² }
  I4_12: { value: 0.00001, unit: kg·m² }
  x_C4: { value: 0.05, unit: m, doc: "Centre of mass of link 4 from joint 4, along e41" }
  m1: { value: 0.6, unit: kg, doc: "Mass of link 1" }
  m2: { value: 1.5, unit: kg, doc: "Mass of link 2" }
  m3: { value: 0.9, unit: kg, doc: "Mass of link 3" }
  m4: { value: 0.2, unit: kg, doc: "Mass of link 4" }
  # Principal moments of inertia about each link's centre of mass, in the link frame:
  # I_i,11 about the link axis e_i1, I_i,22 about e_i2, I_i,33 about the joint axis e_i3.
  I1_11: { value: 0.0003, unit: kg·m² }
  I1_22: { value: 0.0004, unit: kg·m² }
  I1_33: { value: 0.00045, unit: kg·m² }
  I2_11: { value: 0.0004, unit: kg·m² }
  I2_22: { value: 0.0112, unit: kg·m² }
  I2_33: { value: 0.0114, unit: kg·m² }
  I3_11: { value: 0.0002, unit: kg·m² }
  I3_22: { value: 0.0068, unit: kg·m² }
  I3_33: { value: 0.0069, unit: kg·m² }
  I4_11: { value: 0.00002, unit: kg·m² }
  I4_22: { value: 0.00017, unit: kg·m² }
  I4_33: { value: 0.00018, unit: kg·m² }
  X0_1: { value: 0.25, unit: m, doc: "Shoulder from the body's centre of mass, forward (e01)" }
  X0_2: { value: 0.15, unit: m, doc: "Shoulder from the body's centre of mass, right (e02)" }
  X0_3: { value: 0.05, unit: m, doc: "Shoulder from the body's centre of mass, down (e03)" }
  g: { value: 9.81, unit: m/s², doc: "Gravitational acceleration, along E3" }
  k_foot: { value: 12.0, unit: N·m/rad, doc: "Foot spring stiffness" }
  q4_rest: { value: 0.3, unit: rad, doc: "Foot spring rest angle" }
  c_foot: { value: 0.02, unit: N·m·s/rad, doc: "Foot damper" }
  q_min: { value: -3.141592653589793, unit: rad, doc: "Lower joint limit (none given: the whole circle)" }
  q_max: { value: 3.141592653589793, unit: rad, doc: "Upper joint limit (none given: the whole circle)" }

body:
  gravity: g                       # along the inertial E3 axis (down)
  shoulder: [X0_1, X0_2, X0_3]     # X0, body components

# The chain from the shoulder to the foot. For each link: `rotation` is A_{i,i-1} at q_i = 0
# (rows: this link's unit vectors in the previous frame's components; default identity), `axis`
# the joint axis in this link's frame, `tip` the next joint (or the foot tip) and `com` the
# centre of mass from this link's joint, both in this link's frame.
links:
  - name: shoulder_yaw             # eq 13: e11 = e03 (down), joint 1 turns about e11
    rotation: [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]
    axis: [1, 0, 0]
    tip: [L1, 0, 0]
    com: [x_C1, 0, 0]
    mass: m1
    inertia: [I1_11, I1_22, I1_33]   # diagonal; a full 3×3 list is accepted too
    limits: [q_min, q_max]           # the paper gives no joint limits: the whole circle
  - name: hip                      # eq 15: turns about e23 = e13
    axis: [0, 0, 1]
    tip: [L2, 0, 0]
    com: [x_C2, 0, z_C2]
    mass: m2
    inertia: [[I2_11, I2_12, 0], [I2_12, I2_22, 0], [0, 0, I2_33]]
    limits: [q_min, q_max]
  - name: knee
    axis: [0, 0, 1]
    tip: [L3, 0, 0]
    com: [x_C3, y_C3, z_C3]
    mass: m3
    inertia: [[I3_11, 0, I3_13], [0, I3_22, I3_23], [I3_13, I3_23, I3_33]]
    limits: [q_min, q_max]
  - name: foot                     # the spring foot; its tip touches the ground
    axis: [0, 0, 1]
    tip: [L4, 0, 0]
    com: [x_C4, 0, 0]
    mass: m4
    inertia: [[I4_11, I4_12, 0], [I4_12, I4_22, 0], [0, 0, I4_33]]
    limits: [q_min, q_max]
    spring: { stiffness: k_foot, rest_angle: q4_rest, damping: c_foot }
