# The paper's walking vehicle: a body carrying six copies of the paper's leg (Wright 1999), three
# down each side. The paper derives one leg on a moving body and names "the total vehicle
# design" as the next step; this is that vehicle, floating, for the whole-body kernels
# (docs/spec.md, "Vehicles"). The body's values are this project's (the paper gives none).
#
# Frames: the vehicle's body frame is URDF's, x forward, y left, z up, at the body's centre of
# mass; the world's z is up. The paper's leg is written in its own frame (x forward, y right,
# z down), so each right leg is mounted turned half a turn about x (rpy [π, 0, 0]); its spec's
# shoulder X0 = (0.25, 0.15, 0.05) then sits forward, to the right and 5 cm below the centre of
# mass. The left legs are the right ones reflected in the sagittal plane.
vehicle:
  name: hexapod
  description: Six of the paper's four-link legs on a 8 kg body, the paper's walking vehicle.
  body:
    mass: 8.0
    com: [0, 0, 0]
    inertia: [0.1133, 0.3333, 0.4333]   # a 0.7 × 0.4 × 0.1 m box, about its centre
  gravity: [0, 0, -9.81]
  legs:
    - name: RF
      spec: wright1999.yaml
      origin: { xyz: [0, 0, 0], rpy: [3.141592653589793, 0, 0] }
    - name: RM
      spec: wright1999.yaml
      origin: { xyz: [-0.25, 0, 0], rpy: [3.141592653589793, 0, 0] }
    - name: RH
      spec: wright1999.yaml
      origin: { xyz: [-0.5, 0, 0], rpy: [3.141592653589793, 0, 0] }
    - { name: LF, mirror: RF }
    - { name: LM, mirror: RM }
    - { name: LH, mirror: RH }
