# Golden fixture: a planar two-link arm hanging below the body, about the body's e02 axis.
name: arm
parameters:
  l1: { value: 0.5, unit: m, doc: "Upper link length" }
  lc1: { value: 0.2, unit: m }
  lc2: { value: 0.3, unit: m }
  m1: { value: 2.0, unit: kg }
  m2: { value: 1.0, unit: kg }
  i2: { value: 0.03, unit: kg·m² }
  g: { value: 9.81, unit: m/s² }
body:
  gravity: g
  shoulder: [0, 0, 0]
links:
  - rotation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    axis: [0, 0, 1]
    tip: [l1, 0, 0]
    com: [lc1, 0, 0]
    mass: m1
    inertia: [0.01, 0.05, 0.05]
  - axis: [0, 0, 1]
    tip: [0.6, 0, 0]
    com: [lc2, 0, 0]
    mass: m2
    inertia: [0.005, i2, i2]
definitions:
  h12: { value: i2 + m2 * (lc2.powi(2) + l1 * lc2 * cos(q2)), eq: "textbook" }
outputs:
  mass_matrix:
    doc: "The 2×2 mass matrix."
    value:
      - [0.05 + i2 + m1 * lc1.powi(2) + m2 * (l1.powi(2) + lc2.powi(2) + 2 * l1 * lc2 * cos(q2)), h12]
      - [h12, i2 + m2 * lc2.powi(2)]
  gravity_terms:
    doc: "Gravity torques."
    value: "[g * ((m1 * lc1 + m2 * l1) * sin(q1) + m2 * lc2 * sin(q1 + q2)), g * m2 * lc2 * sin(q1 + q2)]"
  foot_position:
    value: x1 + x2
