# yaml-language-server: $schema=../docs/model.schema.json
# Simple pendulum: one revolute joint about the y axis, a 1 kg bob 1 m below the hinge,
# gravity only. Small-angle period 2π sqrt(I_O / (m g l)) with I_O = m l² + Iyy.
# Used for: loader smoke test, analysis (nq = 1), Pinocchio cross-check, energy check.
vdyn: 1
name: pendulum
gravity: [0, 0, -9.81]
integrator: {dt: 0.001, max_iterations: 4, tolerance: 1.0e-9}
bodies:
  - name: bob
    mass: 1.0
    com: [0, 0, -1.0]
    inertia: [0.004, 0.004, 0.004, 0, 0, 0]   # solid sphere, radius 0.1 m
joints:
  - {name: hinge, type: revolute, parent: ground, child: bob,
     origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [theta]}
