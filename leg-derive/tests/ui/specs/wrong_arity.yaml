name: bad
parameters:
  L: { value: 0.3, unit: m }
  m: { value: 1.0, unit: kg }
body:
  gravity: 9.81
  shoulder: [0, 0, 0]
links:
  - axis: [0, 0, 1]
    tip: [L, 0, 0]
    com: [0.1, 0, 0]
    mass: m
    inertia: [0.001, 0.01, 0.01]
outputs:
  torque: "[atan2(m)]"
