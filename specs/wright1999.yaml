# The four-link leg of Wright (1999), "Derivation of Equations of Motion for a Four Link Robotic
# Leg for a Walking Vehicle", J. Arkansas Acad. Sci. 53.
#
# Units: SI throughout (m, kg, kg·m², rad, s, N). The schema is documented in docs/spec.md.
# Frames (docs/spec.md, "Frames"): inertial E1 forward, E2 right, E3 down (gravity +g·E3); body
# frame e0 at the body's centre of mass; link frames e1..e4 as in eqs 13 and 15. The printed
# paper is damaged and partly wrong: every correction below is listed in docs/errata.md.
# The paper gives no parameter values and no law for its spring foot: every value below and
# the foot's spring and damper are this project's (errata E46).
name: wright1999
description: >-
  Four-link bottom-mounted leg (shoulder yaw, hip, knee, spring foot) on a moving body,
  Wright (1999), with the paper's formulas as corrected against the Newton–Euler reference.

parameters:
  L1: { value: 0.08, unit: m, doc: "Length of link 1 (shoulder yaw), along e11" }
  L2: { value: 0.30, unit: m, doc: "Length of link 2 (thigh)" }
  L3: { value: 0.30, unit: m, doc: "Length of link 3 (shank)" }
  L4: { value: 0.10, unit: m, doc: "Length of link 4 (spring foot), joint to tip" }
  x_C1: { value: 0.04, unit: m, doc: "Centre of mass of link 1 from joint 1, along e11" }
  x_C2: { value: 0.15, unit: m, doc: "Centre of mass of link 2 from joint 2, along e21" }
  x_C3: { value: 0.14, unit: m, doc: "Centre of mass of link 3 from joint 3, along e31" }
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
    com: [x_C2, 0, 0]
    mass: m2
    inertia: [I2_11, I2_22, I2_33]
    limits: [q_min, q_max]
  - name: knee
    axis: [0, 0, 1]
    tip: [L3, 0, 0]
    com: [x_C3, 0, 0]
    mass: m3
    inertia: [I3_11, I3_22, I3_33]
    limits: [q_min, q_max]
  - name: foot                     # the spring foot; its tip touches the ground
    axis: [0, 0, 1]
    tip: [L4, 0, 0]
    com: [x_C4, 0, 0]
    mass: m4
    inertia: [I4_11, I4_22, I4_33]
    limits: [q_min, q_max]
    spring: { stiffness: k_foot, rest_angle: q4_rest, damping: c_foot }

# Inputs of the inverse kinematics (eq 43), besides the built-in state. Its branch logic (which
# knee, which azimuth, reach checks) is in leg-kernel's `ik` module; the formulas are here.
inputs:
  target: { size: 3, doc: "X_d: the foot-tip target relative to the shoulder, body components, m" }
  target_foot_angle: { doc: "The foot's global angle q2 + q3 + q4 to reach, rad" }
  signed_reach: { doc: "The signed horizontal reach r of the target in the leg's plane, m" }
  wrist: { size: 2, doc: "[ρ1, ρ2]: the ankle (joint 4) in the leg's plane, down and out, m" }
  knee_solution: { size: 2, doc: "[cos q3, sin q3] of the chosen knee solution" }
  foothold: { size: 3, doc: "R_d: the foothold, inertial components, m (eq 40)" }
  body_position: { size: 3, doc: "R0: the body's centre of mass, inertial components, m (eq 40)" }

# Named intermediate formulas (eqs 19, 20, 22-39). Rust expression syntax; the built-in names
# (q1, qd2, e11, x2, Omega3, I4, A40, ...) are listed in docs/spec.md.
definitions:
  # Eq 19: sines and cosines of the joint angles and of their sums (errata E13-E15: S3, C3,
  # S4, C4, S34, C34, α22, β13 and β23 are reconstructed, the text lacks or garbles them).
  S2: { value: sin(q2), eq: "19" }
  C2: { value: cos(q2), eq: "19" }
  S3: { value: sin(q3), eq: "19" }
  C3: { value: cos(q3), eq: "19" }
  S4: { value: sin(q4), eq: "19" }
  C4: { value: cos(q4), eq: "19" }
  S23: { value: sin(q2 + q3), eq: "19" }
  C23: { value: cos(q2 + q3), eq: "19" }
  S34: { value: sin(q3 + q4), eq: "19", doc: "Not in the text; needed by gamma_12, gamma_22" }
  C34: { value: cos(q3 + q4), eq: "19" }
  S234: { value: sin(q2 + q3 + q4), eq: "19" }
  C234: { value: cos(q2 + q3 + q4), eq: "19" }
  alpha_11: { value: x_C2 * S2, eq: "19" }
  alpha_12: { value: x_C3 * S23, eq: "19" }
  alpha_13: { value: x_C4 * S234, eq: "19" }
  alpha_21: { value: x_C2 * C2, eq: "19" }
  alpha_22: { value: x_C3 * C23, eq: "19" }
  alpha_23: { value: x_C4 * C234, eq: "19" }
  beta_11: { value: L2 * S2, eq: "19" }
  beta_12: { value: L3 * S23, eq: "19" }
  beta_13: { value: L4 * S234, eq: "19" }
  beta_21: { value: L2 * C2, eq: "19" }
  beta_22: { value: L3 * C23, eq: "19" }
  beta_23: { value: L4 * C234, eq: "19" }
  # The γ definitions are lost in the text; this reading reproduces H and A (errata E16).
  gamma_11: { value: L3 * S4, eq: "19" }
  gamma_12: { value: L2 * S34, eq: "19" }
  gamma_13: { value: L2 * S3, eq: "19" }
  gamma_14: { value: L4, eq: "19" }
  gamma_21: { value: L3 * C4, eq: "19" }
  gamma_22: { value: L2 * C34, eq: "19" }
  gamma_23: { value: L2 * C3, eq: "19" }
  # Eq 20.
  J1: { value: I4_33 + m4 * x_C4.powi(2), eq: "20" }
  J2: { value: J1 + I3_33 + m3 * x_C3.powi(2), eq: "20" }
  J3: { value: J2 + I2_33 + m2 * x_C2.powi(2), eq: "20" }
  K1: { value: 2 * (I2_11 - I2_22) * S2 * C2, eq: "20" }
  K2: { value: 2 * (I3_11 - I3_22) * S23 * C23, eq: "20" }
  K3: { value: 2 * (I4_11 - I4_22) * S234 * C234, eq: "20" }

  # Eq 21, the mass matrix entries, grouped as printed (errata E17-E21: index shifts in h11,
  # h22, h23 and h24; h34's I1 and h44's I4,23 are OCR of J1 and I4,33).
  h11:
    eq: "21"
    value: >-
      I1_11 + I2_11 * C2.powi(2) + I2_22 * S2.powi(2) + m2 * alpha_11.powi(2)
      + I3_11 * C23.powi(2) + I3_22 * S23.powi(2) + m3 * (beta_11 + alpha_12).powi(2)
      + I4_11 * C234.powi(2) + I4_22 * S234.powi(2) + m4 * (beta_11 + beta_12 + alpha_13).powi(2)
  h22:
    eq: "21"
    value: J3 + m3 * (L2.powi(2) + 2 * x_C3 * gamma_23) + m4 * (L2.powi(2) + L3.powi(2) + 2 * (L3 * gamma_23 + x_C4 * (gamma_22 + gamma_21)))
  h23: { value: J2 + m4 * L3.powi(2) + (m3 * x_C3 + m4 * L3) * gamma_23 + m4 * x_C4 * (2 * gamma_21 + gamma_22), eq: "21" }
  h24: { value: J1 + m4 * x_C4 * (gamma_21 + gamma_22), eq: "21" }
  h33: { value: J2 + m4 * (L3.powi(2) + 2 * x_C4 * gamma_21), eq: "21" }
  h34: { value: J1 + m4 * x_C4 * gamma_21, eq: "21" }
  h44: { value: J1, eq: "21", doc: "Printed as I4,33 + m4 x_C4², which is J1" }

  # Eq 22, the velocity terms. Row 1 is dh11/dq_k, rows 2-4 the Christoffel symbols
  # (errata E11, E22-E31: the K signs, ½ where the OCR shows ¼ and ⅕, the m4 L3 γ13 parts, the
  # ankle-rate terms, b45-b47).
  b12: { value: -(K1 + K2 + K3) + 2 * m2 * alpha_11 * alpha_21 + 2 * m3 * (beta_11 + alpha_12) * (beta_21 + alpha_22) + 2 * m4 * (beta_11 + beta_12 + alpha_13) * (beta_21 + beta_22 + alpha_23), eq: "22" }
  b13: { value: -(K2 + K3) + 2 * m3 * (beta_11 + alpha_12) * alpha_22 + 2 * m4 * (beta_11 + beta_12 + alpha_13) * (beta_22 + alpha_23), eq: "22" }
  b14: { value: -K3 + 2 * m4 * (beta_11 + beta_12 + alpha_13) * alpha_23, eq: "22" }
  b21: { value: (K1 + K2 + K3) / 2 - m2 * alpha_11 * alpha_21 - m3 * (beta_11 + alpha_12) * (beta_21 + alpha_22) - m4 * (beta_11 + beta_12 + alpha_13) * (beta_21 + beta_22 + alpha_23), eq: "22" }
  b26: { value: -2 * ((m3 * x_C3 + m4 * L3) * gamma_13 + m4 * x_C4 * gamma_12), eq: "22", doc: "Coefficient of qd2 qd3 (printed label b28)" }
  b27: { value: -((m3 * x_C3 + m4 * L3) * gamma_13 + m4 * x_C4 * gamma_12), eq: "22", doc: "Coefficient of qd3²" }
  b2_24: { value: -2 * m4 * x_C4 * (gamma_11 + gamma_12), eq: "22", doc: "Missing in the paper" }
  b2_34: { value: -2 * m4 * x_C4 * (gamma_11 + gamma_12), eq: "22", doc: "Missing in the paper" }
  b2_44: { value: -m4 * x_C4 * (gamma_11 + gamma_12), eq: "22", doc: "Missing in the paper" }
  b31: { value: (K2 + K3) / 2 - m3 * (beta_11 + alpha_12) * alpha_22 - m4 * (beta_11 + beta_12 + alpha_13) * (beta_22 + alpha_23), eq: "22" }
  b35: { value: (m3 * x_C3 + m4 * L3) * gamma_13 + m4 * x_C4 * gamma_12, eq: "22", doc: "Coefficient of qd2² (printed label b33)" }
  b3_24: { value: -2 * m4 * x_C4 * gamma_11, eq: "22", doc: "Missing in the paper" }
  b3_34: { value: -2 * m4 * x_C4 * gamma_11, eq: "22", doc: "Missing in the paper" }
  b3_44: { value: -m4 * x_C4 * gamma_11, eq: "22", doc: "Missing in the paper" }
  b41: { value: K3 / 2 - m4 * (beta_11 + beta_12 + alpha_13) * alpha_23, eq: "22" }
  b45: { value: m4 * x_C4 * (gamma_11 + gamma_12), eq: "22", doc: "Coefficient of qd2² (printed label b41)" }
  b46: { value: 2 * m4 * x_C4 * gamma_11, eq: "22" }
  b47: { value: m4 * x_C4 * gamma_11, eq: "22", doc: "Coefficient of qd3² (printed label b41)" }

  # Eq 24, the gravity matrix's entries (errata E34-E38: −g1 in row 1, g2 printed as a second
  # g1, mass-index shifts in g1, g2, g4, g5).
  g1: { value: m2 * alpha_11 + m3 * (beta_11 + alpha_12) + m4 * (beta_11 + beta_12 + alpha_13), eq: "24" }
  g2: { value: -(m2 * alpha_21 + m3 * (beta_21 + alpha_22) + m4 * (beta_21 + beta_22 + alpha_23)), eq: "24" }
  g3: { value: m3 * alpha_12 + m4 * (beta_12 + alpha_13), eq: "24" }
  g4: { value: -(m3 * alpha_22 + m4 * (beta_22 + alpha_23)), eq: "24" }
  g5: { value: m4 * alpha_13, eq: "24" }
  g6: { value: -m4 * alpha_23, eq: "24" }

  # Eq 23, the ground-force map entries (errata E32: the sign of a_1). The paper uses the name
  # a1 here and for the shoulder's acceleration of eq 26; the spec writes a_1 and a1 (E33).
  a_1: { value: beta_11 + beta_12 + beta_13, eq: "23" }
  a_2: { value: gamma_11 + gamma_12, eq: "23" }
  a_3: { value: gamma_21 + gamma_22 + gamma_14, eq: "23" }
  a_4: { value: gamma_11, eq: "23" }
  a_5: { value: gamma_21 + gamma_14, eq: "23" }
  a_6: { value: gamma_14, eq: "23" }

  # Eqs 25-39, the body-motion terms, in vector form (body components).
  a1: { value: "r0dd + cross(alpha0, X0) + cross(omega0, cross(omega0, X0))", eq: "26", doc: "Acceleration of the shoulder" }
  r1: { value: xc1, doc: "Centre of mass of link 1 from the shoulder" }
  r2: { value: x1 + xc2 }
  r3: { value: x1 + x2 + xc3 }
  r4: { value: x1 + x2 + x3 + xc4 }
  p1: { value: "a1 + cross(alpha0, r1) + cross(omega0, cross(omega0, r1)) + 2 * cross(omega0, cross(Omega1, xc1))", eq: "27" }
  p2: { value: "a1 + cross(alpha0, r2) + cross(omega0, cross(omega0, r2)) + 2 * cross(omega0, cross(Omega1, r2) + cross(Omega2, xc2))", eq: "28" }
  p3:
    eq: "29"
    value: >-
      a1 + cross(alpha0, r3) + cross(omega0, cross(omega0, r3))
      + 2 * cross(omega0, cross(Omega1, r3) + cross(Omega2, x2 + xc3) + cross(Omega3, xc3))
  p4:
    eq: "30"
    value: >-
      a1 + cross(alpha0, r4) + cross(omega0, cross(omega0, r4))
      + 2 * cross(omega0, cross(Omega1, r4) + cross(Omega2, x2 + x3 + xc4) + cross(Omega3, x3 + xc4) + cross(Omega4, xc4))
  # Inertia tensors in body components, and the joint angular velocities relative to the body.
  I1b: { value: transpose(A10) * I1 * A10 }
  I2b: { value: transpose(A20) * I2 * A20 }
  I3b: { value: transpose(A30) * I3 * A30 }
  I4b: { value: transpose(A40) * I4 * A40 }
  W1: { value: Omega1 }
  W2: { value: W1 + Omega2 }
  W3: { value: W2 + Omega3 }
  W4: { value: W3 + Omega4 }
  # Eqs 31-34 (errata E39, E40: α0 in the first slot and ω0 in the others, where the text shows
  # one symbol throughout each equation; I4 in eq 34): the
  # brackets (ω×I − I×ω)·v are the rates of a body-fixed tensor, written ω×(I v) − I (ω×v).
  Q1: { value: "I1b * (alpha0 + cross(omega0, W1)) + cross(omega0, I1b * (omega0 + W1)) - I1b * cross(omega0, omega0 + W1) + cross(W1, I1b * omega0) - I1b * cross(W1, omega0)", eq: "31" }
  Q2: { value: "I2b * (alpha0 + cross(omega0, W2)) + cross(omega0, I2b * (omega0 + W2)) - I2b * cross(omega0, omega0 + W2) + cross(W2, I2b * omega0) - I2b * cross(W2, omega0)", eq: "32" }
  Q3: { value: "I3b * (alpha0 + cross(omega0, W3)) + cross(omega0, I3b * (omega0 + W3)) - I3b * cross(omega0, omega0 + W3) + cross(W3, I3b * omega0) - I3b * cross(W3, omega0)", eq: "33" }
  Q4: { value: "I4b * (alpha0 + cross(omega0, W4)) + cross(omega0, I4b * (omega0 + W4)) - I4b * cross(omega0, omega0 + W4) + cross(W4, I4b * omega0) - I4b * cross(W4, omega0)", eq: "34" }
  # Eqs 35-38: the body-motion moments about joints 1-4 (errata E41: p3 in eq 35).
  d1: { value: "-Q1 - Q2 - Q3 - Q4 - m1 * cross(r1, p1) - m2 * cross(r2, p2) - m3 * cross(r3, p3) - m4 * cross(r4, p4)", eq: "35" }
  d2: { value: "-Q2 - Q3 - Q4 - m2 * cross(xc2, p2) - m3 * cross(x2 + xc3, p3) - m4 * cross(x2 + x3 + xc4, p4)", eq: "36" }
  d3: { value: "-Q3 - Q4 - m3 * cross(xc3, p3) - m4 * cross(x3 + xc4, p4)", eq: "37" }
  d4: { value: "-Q4 - m4 * cross(xc4, p4)", eq: "38" }

  # The matrices of eq 18 and the ground force in foot components.
  H: { value: mass_matrix }
  B: { value: velocity_matrix }
  v: { value: velocity_products }
  n: { value: gravity_direction }
  G: { value: gravity_matrix }
  A: { value: ground_force_map }
  d: { value: body_motion_terms }
  F_G: { value: A40 * fg, doc: "The ground force in foot-frame components" }

  # Absolute angular velocities and accelerations, and centre-of-mass accelerations (eq 9
  # differentiated twice), for the joint wrenches (eqs 1-8).
  w1: { value: omega0 + Omega1 }
  w2: { value: w1 + Omega2 }
  w3: { value: w2 + Omega3 }
  w4: { value: w3 + Omega4 }
  wd1: { value: "alpha0 + z1 * qdd1 + cross(omega0, Omega1)" }
  wd2: { value: "wd1 + z2 * qdd2 + cross(w1, Omega2)" }
  wd3: { value: "wd2 + z3 * qdd3 + cross(w2, Omega3)" }
  wd4: { value: "wd3 + z4 * qdd4 + cross(w3, Omega4)" }
  aj2: { value: "a1 + cross(wd1, x1) + cross(w1, cross(w1, x1))", doc: "Acceleration of joint 2" }
  aj3: { value: "aj2 + cross(wd2, x2) + cross(w2, cross(w2, x2))" }
  aj4: { value: "aj3 + cross(wd3, x3) + cross(w3, cross(w3, x3))" }
  ac1: { value: "a1 + cross(wd1, xc1) + cross(w1, cross(w1, xc1))" }
  ac2: { value: "aj2 + cross(wd2, xc2) + cross(w2, cross(w2, xc2))" }
  ac3: { value: "aj3 + cross(wd3, xc3) + cross(w3, cross(w3, xc3))" }
  ac4: { value: "aj4 + cross(wd4, xc4) + cross(w4, cross(w4, xc4))" }
  gvec: { value: g * E3, doc: "Gravity, body components" }
  foot_tip: { value: x1 + x2 + x3 + x4 }
  # Eqs 1 and 3: F_i, the force link i−1 (the body for i = 1) applies to link i, from
  # F_i − F_{i+1} + G_i = m_i dv_i/dt with G_i = m_i g E3 and, for the foot, F_G in place of −F5.
  F4: { value: "m4 * (ac4 - gvec) - fg", eq: "1" }
  F3: { value: "m3 * (ac3 - gvec) + F4", eq: "3" }
  F2: { value: "m2 * (ac2 - gvec) + F3", eq: "3" }
  F1: { value: "m1 * (ac1 - gvec) + F2", eq: "3" }
  # d(I_i·ω_i)/dt of eqs 2 and 4, in body components: I_i turns with ω_i.
  Ldot1: { value: "I1b * wd1 + cross(w1, I1b * w1)", eq: "4" }
  Ldot2: { value: "I2b * wd2 + cross(w2, I2b * w2)", eq: "4" }
  Ldot3: { value: "I3b * wd3 + cross(w3, I3b * w3)", eq: "4" }
  Ldot4: { value: "I4b * wd4 + cross(w4, I4b * w4)", eq: "2" }
  # Eqs 5-8: τ_i, the moment about joint i that link i−1 applies to link i (eqs 2 and 4 with
  # the constraint forces eliminated). Eq 7 as corrected (errata E4: m4, G4 and x_C4 in its
  # third bracket, −F_G).
  tau_4: { value: "Ldot4 + cross(xc4, m4 * (ac4 - gvec)) - cross(x4, fg)", eq: "5" }
  tau_3: { value: "Ldot3 + Ldot4 + cross(xc3, m3 * (ac3 - gvec)) + cross(x3 + xc4, m4 * (ac4 - gvec)) - cross(x3 + x4, fg)", eq: "6" }
  tau_2:
    eq: "7"
    value: >-
      Ldot2 + Ldot3 + Ldot4 + cross(xc2, m2 * (ac2 - gvec)) + cross(x2 + xc3, m3 * (ac3 - gvec))
      + cross(x2 + x3 + xc4, m4 * (ac4 - gvec)) - cross(x2 + x3 + x4, fg)
  tau_1:
    eq: "8"
    value: >-
      Ldot1 + Ldot2 + Ldot3 + Ldot4 + cross(xc1, m1 * (ac1 - gvec)) + cross(x1 + xc2, m2 * (ac2 - gvec))
      + cross(x1 + x2 + xc3, m3 * (ac3 - gvec)) + cross(x1 + x2 + x3 + xc4, m4 * (ac4 - gvec))
      - cross(x1 + x2 + x3 + x4, fg)
  # Eq 43, evaluated with atan2 (errata E43).
  rho_1: { value: target_3 - L1 - L4 * cos(target_foot_angle), eq: "43" }
  rho_2: { value: signed_reach - L4 * sin(target_foot_angle), eq: "43" }
  ankle_d2: { value: rho_1.powi(2) + rho_2.powi(2), doc: "Squared distance of the ankle from the hip" }
  psi_rate: { value: (omega0_2 * sin(phi) + omega0_3 * cos(phi)) / cos(theta), eq: "12", doc: "ψ̇ from ω0" }

outputs:
  mass_matrix:
    eq: "21"
    doc: "The joint-space mass matrix H (symmetric positive definite; h12 = h13 = h14 = 0)."
    value:
      - [h11, 0, 0, 0]
      - [0, h22, h23, h24]
      - [0, h23, h33, h34]
      - [0, h24, h34, h44]
  velocity_products:
    eq: "22"
    doc: "The velocity-product vector v = (qd1², qd1 qd2, qd1 qd3, qd1 qd4, qd2², qd2 qd3, qd2 qd4, qd3², qd3 qd4, qd4²)."
    value: [qd1 * qd1, qd1 * qd2, qd1 * qd3, qd1 * qd4, qd2 * qd2, qd2 * qd3, qd2 * qd4, qd3 * qd3, qd3 * qd4, qd4 * qd4]
  velocity_matrix:
    eq: "22"
    doc: "The velocity matrix B (4×10), columns in the order of `velocity_products`."
    value:
      - [0, b12, b13, b14, 0, 0, 0, 0, 0, 0]
      - [b21, 0, 0, 0, 0, b26, b2_24, b27, b2_34, b2_44]
      - [b31, 0, 0, 0, b35, 0, b3_24, 0, b3_34, b3_44]
      - [b41, 0, 0, 0, b45, b46, 0, b47, 0, 0]
  velocity_terms:
    eq: "22"
    doc: "The velocity (Coriolis and centrifugal) torques B v."
    value: B * v
  gravity_direction:
    eq: "18"
    doc: "n: the components of E3 (down) along e13, e11, e12 (eq 18 prints them expanded for Euler angles; errata E12)."
    value: "[dot(E3, e13), dot(E3, e11), dot(E3, e12)]"
  gravity_matrix:
    eq: "24"
    doc: "The gravity matrix G (4×3), acting on n."
    value:
      - [-g1, 0, 0]
      - [0, g1, g2]
      - [0, g3, g4]
      - [0, g5, g6]
  gravity_terms:
    eq: "24"
    doc: "The gravity torques g G n."
    value: g * (G * n)
  ground_force_map:
    eq: "23"
    doc: "The ground-force map A (4×3), acting on F_G in foot-frame components: A F_G = Jᵀ F."
    value:
      - [0, 0, a_1]
      - [a_2, a_3, 0]
      - [a_4, a_5, 0]
      - [0, a_6, 0]
  ground_torques:
    eq: "23"
    doc: "The generalised ground force A F_G, with F_G in foot-frame components."
    value: A * fg_foot
  ground_torques_body:
    eq: "23"
    doc: "The generalised ground force A F_G, with the force in body components."
    value: A * F_G
  body_motion_terms:
    eq: "39"
    doc: "The body-motion torques d: the joint-axis components of d1..d4."
    value: "[dot(d1, e11), dot(d2, e23), dot(d3, e33), dot(d4, e43)]"
  inverse_dynamics:
    eq: "18"
    doc: "Inverse dynamics: the joint torques τ = H q̈ + B v + g G n − A F_G − d (ground force in body components)."
    value: H * qdd + B * v + g * (G * n) - A * F_G - d
  forward_dynamics:
    eq: "18"
    doc: "Forward dynamics: q̈ = H⁻¹ (τ − B v − g G n + A F_G + d), by an unrolled LDLᵀ solve that H's block structure reduces to one division and a 3×3 solve."
    value: solve(H, tau - B * v - g * (G * n) + A * F_G + d)
  mass_matrix_pivots:
    doc: "The pivots D of H = L D Lᵀ (the factorisation forward_dynamics uses): all positive exactly when H is positive definite."
    value: ldl_pivots(H)
  shoulder_force:
    eq: "3"
    doc: "The force the leg applies to the body at the shoulder, body components: −F1 of eq 3."
    value: -F1
  shoulder_torque:
    eq: "8"
    doc: "The torque the leg applies to the body about the shoulder point, body components (joint 1's motor reaction included): −τ1 of eq 8."
    value: -tau_1
  joint_wrenches:
    eq: "1-8"
    doc: "Row i: the force F_i (eqs 1, 3) and the moment τ_i about joint i (eqs 5-8) that link i−1 applies to link i, in link i's frame."
    value:
      - "concat(A10 * F1, A10 * tau_1)"
      - "concat(A20 * F2, A20 * tau_2)"
      - "concat(A30 * F3, A30 * tau_3)"
      - "concat(A40 * F4, A40 * tau_4)"
  spring_torque:
    doc: "The torque of the foot spring and damper in each joint (only the ankle has one)."
    value: [0, 0, 0, -k_foot * (q4 - q4_rest) - c_foot * qd4]
  shoulder_position:
    doc: "X0: the shoulder from the body frame's origin (body.shoulder), body components."
    value: "[X0_1, X0_2, X0_3]"
  foot_position:
    eq: "42"
    doc: "The foot tip relative to the shoulder, body components: eq 42's left side (errata E42: the printed product of A matrices is garbled)."
    value: "transpose(A10) * ([L1, 0, 0] + transpose(A21) * ([L2, 0, 0] + transpose(A32) * ([L3, 0, 0] + transpose(A43) * [L4, 0, 0])))"
  foot_frame:
    eq: "15"
    doc: "The foot frame: columns e41, e42, e43 in body components."
    value: transpose(A40)
  foot_jacobian:
    doc: "The foot Jacobian ∂(foot tip)/∂q (3×4), body components."
    value: transpose([cross(z1, foot_tip), cross(z2, x2 + x3 + x4), cross(z3, x3 + x4), cross(z4, x4)])
  body_rotation:
    eq: "11"
    doc: "A01: maps inertial components to body components."
    value: A01
  omega0_from_euler_rates:
    eq: "12"
    doc: "The body angular velocity ω0 (body components) from the Euler angles and their rates."
    value: [phi_d - psi_d * sin(theta), theta_d * cos(phi) + psi_d * sin(phi) * cos(theta), psi_d * cos(phi) * cos(theta) - theta_d * sin(phi)]
  alpha0_from_euler:
    eq: "12"
    doc: "The body angular acceleration α0 = dω0/dt from the Euler angles, rates and accelerations."
    value: ddt(omega0_from_euler_rates)
  euler_rates_from_omega0:
    eq: "12"
    doc: "Eq 12 inverted: the Euler-angle rates from ω0 (singular at θ = ±π/2)."
    value:
      - omega0_1 + psi_rate * sin(theta)
      - omega0_2 * cos(phi) - omega0_3 * sin(phi)
      - psi_rate
  foot_angle:
    eq: "43"
    doc: "The foot's angle q2 + q3 + q4 in the leg's plane, relative to the body (the paper's n_d3 is its cosine)."
    unchecked: "a definition (q2 + q3 + q4), not a quantity the reference computes; the inverse-kinematics round trips check it"
    value: q2 + q3 + q4
  foot_jacobian_dot_qd:
    doc: "J̇ q̇: the foot tip's acceleration at q̈ = 0 on a fixed body, body components (operational-space control)."
    value: ddt(foot_jacobian) * qd
  ik_target:
    unchecked: "a piece of the inverse kinematics (eq 40); tests/kinematics.rs checks it by round trips from footholds through the body pose"
    eq: "40"
    doc: "X_d = A01 (R_d − R0) − X0: the foothold from the shoulder, body components, for a body at R0 in its attitude."
    value: A01 * (foothold - body_position) - X0
  ik_azimuth:
    unchecked: "a piece of the inverse kinematics (eq 43); tests/kinematics.rs checks the whole by round trips through the forward kinematics"
    eq: "43"
    doc: "[r_xy, q1 (forward reach), q1 (reversed reach)]: the target's horizontal distance from the yaw axis and the two azimuths."
    value: "[sqrt(target_1.powi(2) + target_2.powi(2)), atan2(-target_1, target_2), atan2(target_1, -target_2)]"
  # sin² q3 in product form, not 1 − cos² q3 (errata E44): near the stretched or folded knee
  # 1 − cos² loses all its digits and the folded ankle (at the hip when L2 = L3) would be placed
  # ~L²ε/d off.
  ik_wrist:
    unchecked: "a piece of the inverse kinematics (eq 43); tests/kinematics.rs checks the whole by round trips through the forward kinematics"
    eq: "43"
    doc: "[ρ1, ρ2, cos q3, sin² q3]: the ankle in the leg's plane and the knee; sin² q3 < 0 when out of reach."
    value: "[rho_1, rho_2, (ankle_d2 - L2.powi(2) - L3.powi(2)) / (2 * L2 * L3), ((L2 + L3).powi(2) - ankle_d2) * (ankle_d2 - (L2 - L3).powi(2)) / (2 * L2 * L3).powi(2)]"
  ik_hip:
    unchecked: "a piece of the inverse kinematics (eq 43); tests/kinematics.rs checks the whole by round trips through the forward kinematics"
    eq: "43"
    doc: "q2 for the knee solution (cos q3, sin q3), by atan2 of the paper's ratio."
    value: "atan2((L3 * knee_solution_1 + L2) * wrist_2 - L3 * knee_solution_2 * wrist_1, (L3 * knee_solution_1 + L2) * wrist_1 + L3 * knee_solution_2 * wrist_2)"
  ik_reach:
    unchecked: "a piece of the inverse kinematics (eq 43); tests/kinematics.rs checks the whole by round trips through the forward kinematics"
    doc: "[L2 + L3, |L2 − L3|]: the largest and smallest distances of the ankle from the hip."
    value: "[L2 + L3, abs(L2 - L3)]"
