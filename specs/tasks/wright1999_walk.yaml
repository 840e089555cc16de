# A design task for the paper's leg (docs/design.md): the thigh and shank lengths that need the
# least RMS motor torque to walk the gait of specs/scenarios/wright1999_walk.yaml, carrying 20 N
# in stance.
#   leg-codegen design specs/wright1999.yaml specs/tasks/wright1999_walk.yaml -o best.yaml --plot design.svg
gait:
  period: 0.8                # s
  duty: 0.6
  speed: 0.3                 # m/s
  height: 0.03               # m
  posture: [1.5707963267948966, 0.6, -1.2, 0.3]   # the foot at mid-stance, with the spec's leg
  forward: [1.0, 0.0, 0.0]
  up: [0.0, 0.0, -1.0]       # the paper's world is z down
samples: 200
stance_force: [0.0, 0.0, -20.0]   # N, body components: the ground pushes the foot up
moving: [1, 2, 3]            # yaw, hip and knee place the foot; the spring foot keeps 0.3 rad
free:
  L2: [0.2, 0.4]
  L3: [0.2, 0.4]
objective: rms_torque
