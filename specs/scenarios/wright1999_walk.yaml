# The paper's leg walking under its body (docs/simulation.md, "From the command line"): the
# scenario of leg-sim's `walk` example, for
#   leg-codegen simulate specs/wright1999.yaml specs/scenarios/wright1999_walk.yaml -o walk.jsonl --plot walk.svg
# The paper's world is z down: up is -z.
duration: 8.0                # 10 strides of 0.8 s
dt: 1.0e-4
integrator: rk4
log_every: 10                # a sample per millisecond
start:
  q: [1.5707963267948966, 0.6, -1.2, 0.3]   # hip and knee in the plane of travel
body:
  velocity: [0.3, 0.0, 0.0]  # m/s, world; level, at the origin
ground:
  # 1 mm above the foot tip at the start posture (its world position, from `simulate
  # --duration 0` at that q: [0.279552, 0.15, 0.720735]), so the stance foot carries load.
  point: [0.0, 0.0, 0.7197350178583676]
  normal: [0.0, 0.0, -1.0]
  stiffness: 2.0e4           # N/m
  damping: 300.0             # N·s/m
  friction: 0.8
  slip: 0.01                 # m/s
controller:
  gait:
    period: 0.8
    duty: 0.6
    height: 0.03             # m
    posture: [1.5707963267948966, 0.6, -1.2, 0.3]   # the foot at mid-stance
    kp: 400.0                # 1/s²
    kd: 40.0                 # 1/s
    driven: [true, true, true, false]   # the spring foot has no motor
