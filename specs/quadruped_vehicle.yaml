# A quadruped: four of the mammal-style leg of quadruped.yaml (hip abduction, hip flexion,
# knee) on a 9 kg trunk (docs/spec.md, "Vehicles"). The body's values are this project's.
#
# Frames: the body frame is URDF's, x forward, y left, z up, at the trunk's centre of mass;
# the world's z is up. quadruped.yaml is a right front leg written in a frame with x forward,
# y right and z down, its abduction joint at (0.19, 0.05, 0) there: mounted turned half a turn
# about x it is the right front leg (RF), and moved 0.38 m back the right hind one (RH). The
# left legs are the right ones reflected in the sagittal plane.
vehicle:
  name: quadruped_vehicle
  description: Four mammal-style legs on a 9 kg trunk.
  body:
    mass: 9.0
    com: [0.01, 0.0, 0.005]
    inertia:
      - [0.050, 0.001, 0.002]
      - [0.001, 0.120, 0.0005]
      - [0.002, 0.0005, 0.140]
  gravity: [0, 0, -9.81]
  legs:
    - name: RF
      spec: quadruped.yaml
      origin: { rpy: [3.141592653589793, 0, 0] }
    - name: RH
      spec: quadruped.yaml
      origin: { xyz: [-0.38, 0, 0], rpy: [3.141592653589793, 0, 0] }
    - { name: LF, mirror: RF }
    - { name: LH, mirror: RH }
