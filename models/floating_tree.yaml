# yaml-language-server: $schema=../docs/model.schema.json
# Floating tree: a free-floating base (6 coordinates) with two branches: a prismatic slider
# (offset, oblique axis) carrying a spinning disc, and a hinged arm. Off-diagonal inertias
# everywhere; a point spring-damper joins the two branches.
# Used for: the mass-matrix ancestor pattern, the lowest-common-ancestor rule (the spring
# between the branches touches neither the base's coordinates nor the disc's), M/Q checks
# against brute force, Pinocchio cross-check (free + prismatic + revolute).
vdyn: 1
name: floating_tree
gravity: [0, 0, -9.81]
bodies:
  - name: base
    mass: 50.0
    com: [0.1, -0.05, 0.2]
    inertia: [4.0, 6.0, 8.0, 0.3, -0.2, 0.1]
  - name: slider
    mass: 5.0
    com: [0.02, 0.0, -0.1]
    inertia: [0.20, 0.25, 0.15, 0.01, 0.0, -0.02]
  - name: disc
    mass: 2.0
    com: [0, 0, 0]
    inertia: [0.03, 0.05, 0.03, 0, 0.004, 0]
  - name: arm
    mass: 3.0
    com: [0, -0.3, 0]
    inertia: [0.10, 0.02, 0.11, 0.005, 0, 0.003]
joints:
  - {name: float, type: free, parent: ground, child: base,
     coordinates: [x, y, z, alpha, beta, gamma]}
  - {name: slide, type: prismatic, parent: base, child: slider,
     origin: [0.8, 0.4, -0.2], axis: [0.1, 0.2, 1.0], coordinates: [s]}
  - {name: spin, type: revolute, parent: slider, child: disc,
     origin: [0, 0.15, -0.3], axis: [0, 1, 0], coordinates: [phi]}
  - {name: hinge, type: revolute, parent: base, child: arm,
     origin: [-0.7, -0.4, -0.1], axis: [1, 0, 0.2], coordinates: [psi]}
forces:
  - {name: link, type: point_spring_damper, a: {body: slider, point: [0, -0.1, -0.2]},
     b: {body: arm, point: [0.1, -0.5, 0]}, stiffness: 3000.0, damping: 40.0,
     free_length: 0.9}
  - {name: slide_spring, type: coordinate_spring, coordinate: s, stiffness: 5000.0}
  - {name: slide_damper, type: coordinate_damper, coordinate: s, damping: 100.0}
