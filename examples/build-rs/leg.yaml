# A planar two-link leg hanging from the body: hip and knee about the body's e02 axis.
name: two_link
parameters:
  L1: { value: 0.3, unit: m }
  L2: { value: 0.3, unit: m }
  c1: { value: 0.15, unit: m }
  c2: { value: 0.12, unit: m }
  m1: { value: 1.2, unit: kg }
  m2: { value: 0.6, unit: kg }
  g: { value: 9.81, unit: m/s² }
body:
  gravity: g
  shoulder: [0, 0, 0]
links:
  # e11 = e03 (down), e13 = e02: the joints turn about the body's right axis.
  - rotation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    axis: [0, 0, 1]
    tip: [L1, 0, 0]
    com: [c1, 0, 0]
    mass: m1
    inertia: [0.001, 0.01, 0.01]
  - axis: [0, 0, 1]
    tip: [L2, 0, 0]
    com: [c2, 0, 0]
    mass: m2
    inertia: [0.0005, 0.005, 0.005]
outputs:
  gravity_torques:
    doc: "The joint torques that hold the leg still against gravity."
    value: "[dot(z1, cross(xc1, -m1 * g * E3) + cross(x1 + xc2, -m2 * g * E3)), dot(z2, cross(xc2, -m2 * g * E3))]"
