name: two
parameters:
  L: { value: 0.3, unit: m }
  m: { value: 1.0, unit: kg }
  k: { value: 12.0 }
body:
  gravity: 9.81
  shoulder: [0.1, 0, 0]
links:
  - name: hip
    rotation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    axis: [0, 0, 1]
    tip: [L, 0, 0]
    com: [0.1, 0, 0]
    mass: m
    inertia: [0.001, 0.01, 0.01]
    limits: [-1.5, 1.5]
  - name: foot
    axis: [0, 1, 0]
    tip: [0.1, 0, 0]
    com: [0.05, 0, 0]
    mass: 0.2
    inertia: [0.0001, 0.001, 0.001]
    spring: { stiffness: k, rest_angle: 0.3, damping: 0.1 }
definitions:
  a: L * m + sin(q1)
outputs:
  extra:
    doc: "x"
    value: "[a, cos(q2) * k]"
