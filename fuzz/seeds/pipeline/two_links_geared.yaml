name: geared
parameters:
  L: { value: 0.3, unit: m }
  N: { value: 6.0 }
body:
  gravity: 9.81
  shoulder: [0.2, 0, 0]
links:
  - name: hip
    axis: [0, 0, 1]
    tip: [L, 0, 0]
    com: [0.1, 0, 0]
    mass: 1.0
    inertia: [0.001, 0.01, 0.01]
    actuator: { gear_ratio: N, rotor_inertia: 3e-5, rotor_model: full, viscous: 0.02, coulomb: 0.2, coulomb_law: tanh, coulomb_epsilon: 0.05 }
  - name: knee
    axis: [0, 1, 0]
    tip: [0.2, 0, 0]
    com: [0.1, 0, 0]
    mass: 0.2
    inertia: [0.0001, 0.001, 0.001]
    actuator: { gear_ratio: 9, armature: 0.003, viscous: 0.05, coulomb: 0.3, torque_constant: 0.07 }
