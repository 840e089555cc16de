# The quadruped leg of quadruped.yaml driven through gearboxes, as a real one is: each joint's
# motor rotor spins N times faster than the joint on the link before it (the full rotor model:
# its gyroscopic coupling with that link's rotation is in every output), and each joint has
# viscous and (smooth) Coulomb friction. Values of the size of a small quadruped's actuators
# (rotor 3.3e-5 kg·m², 6:1 and 9:1 gears). Actuators: docs/spec.md, "Actuators".
#
# A mammal-style leg, as in common quadrupeds: hip abduction about the body's forward axis
# (e01), then hip flexion and knee flexion about the abducted lateral axis. The abduction link
# carries the hip flexion joint 8 cm outboard; centres of mass sit off the link axes and the
# inertia tensors are full. Kinematics only: the dynamics are derived (form = derived).
# Units: SI. Frames and schema: docs/spec.md.
name: quadruped_geared
description: Quadruped leg (hip abduction, hip flexion, knee flexion) with geared motors and joint friction.

parameters:
  hip_offset: { value: 0.08, unit: m, doc: "Abduction axis to hip flexion joint, outboard (e12)" }
  thigh: { value: 0.22, unit: m }
  shank: { value: 0.22, unit: m }
  m_hip: { value: 0.55, unit: kg }
  m_thigh: { value: 0.9, unit: kg }
  m_shank: { value: 0.15, unit: kg }
  g: { value: 9.81, unit: m/s² }
  rotor: { value: 3.3e-5, unit: kg·m², doc: "Each motor's rotor about its spin axis" }
  hip_gear: { value: 6.0, doc: "Gear ratio of the hip motors" }
  knee_gear: { value: 9.0, doc: "Gear ratio of the knee motor (a belt after the gearbox)" }
  viscous: { value: 0.02, unit: N·m·s/rad }
  coulomb: { value: 0.25, unit: N·m }
  kt: { value: 0.068, unit: N·m/A, doc: "Motor torque constant" }

body:
  gravity: g
  shoulder: [0.19, 0.05, 0.0]      # the abduction joint, from the body's centre of mass

links:
  - name: hip_abduction            # the body frame itself at q1 = 0; turns about e01
    axis: [1, 0, 0]
    tip: [0, hip_offset, 0]
    com: [0.005, 0.045, 0.002]
    mass: m_hip
    inertia:
      - [0.00040, 0.00002, 0.00001]
      - [0.00002, 0.00030, 0.00003]
      - [0.00001, 0.00003, 0.00045]
    actuator: { gear_ratio: hip_gear, rotor_inertia: rotor, rotor_model: full, viscous: viscous, coulomb: coulomb, coulomb_law: tanh, coulomb_epsilon: 0.05, torque_constant: kt }
    limits: [-0.8, 0.8]
  - name: hip_flexion              # e21 down, e22 forward, e23 = e12 (the lateral axis)
    rotation: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    axis: [0, 0, 1]
    tip: [thigh, 0, 0]
    com: [0.03, 0.0, 0.018]        # thigh mass lies towards the hip and outboard
    mass: m_thigh
    inertia:
      - [0.00060, 0.00010, 0.00004]
      - [0.00010, 0.00520, 0.00002]
      - [0.00004, 0.00002, 0.00530]
    actuator: { gear_ratio: hip_gear, rotor_inertia: rotor, rotor_model: full, viscous: viscous, coulomb: coulomb, coulomb_law: tanh, coulomb_epsilon: 0.05, torque_constant: kt }
    limits: [-2.5, 2.5]
  - name: knee
    axis: [0, 0, 1]
    tip: [shank, 0, 0]
    com: [0.09, 0.004, 0.0]
    mass: m_shank
    inertia:
      - [0.00004, 0.00001, 0.0]
      - [0.00001, 0.00080, 0.0]
      - [0.0, 0.0, 0.00082]
    actuator: { gear_ratio: knee_gear, rotor_inertia: rotor, rotor_model: full, viscous: viscous, coulomb: coulomb, coulomb_law: tanh, coulomb_epsilon: 0.05, torque_constant: kt }
    limits: [-2.8, -0.1]
