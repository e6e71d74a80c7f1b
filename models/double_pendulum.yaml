# yaml-language-server: $schema=../docs/model.schema.json
# Double pendulum: two uniform 1 m rods (1 kg each) hinged about y, the second at the tip of
# the first. Gravity only, no springs or dampers: a conservative chaotic system.
# Used for: a dense 2x2 mass matrix (ancestor coupling), Pinocchio cross-check, energy check.
vdyn: 1
name: double_pendulum
gravity: [0, 0, -9.81]
bodies:
  - name: upper
    mass: 1.0
    com: [0, 0, -0.5]
    inertia: [0.08334, 0.08334, 0.0005, 0, 0, 0]  # rod m L²/12 about x and y, thin about z
  - name: lower
    mass: 1.0
    com: [0, 0, -0.5]
    inertia: [0.08334, 0.08334, 0.0005, 0, 0, 0]
joints:
  - {name: shoulder, type: revolute, parent: ground, child: upper,
     origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [theta1]}
  - {name: elbow, type: revolute, parent: upper, child: lower,
     origin: [0, 0, -1.0], axis: [0, 1, 0], coordinates: [theta2]}
