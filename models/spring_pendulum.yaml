# yaml-language-server: $schema=../docs/model.schema.json
# Spring pendulum: an arm hinged about y with a torsional spring, and a bob sliding along the
# arm on a linear spring. Gravity and springs only, no dampers: a conservative system whose
# total energy (kinetic + gravity + spring) the trapezoidal rule must conserve.
# Used for: the energy-conservation test, K against finite differences of Q.
vdyn: 1
name: spring_pendulum
gravity: [0, 0, -9.81]
bodies:
  - name: arm
    mass: 0.5
    com: [0, 0, -0.25]
    inertia: [0.0105, 0.0105, 0.0001, 0, 0, 0]   # 0.5 m rod
  - name: bob
    mass: 1.0
    com: [0, 0, 0]
    inertia: [0.001, 0.001, 0.001, 0, 0, 0]
joints:
  - {name: hinge, type: revolute, parent: ground, child: arm,
     origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [theta]}
  - {name: slide, type: prismatic, parent: arm, child: bob,
     origin: [0, 0, -0.5], axis: [0, 0, -1], coordinates: [r]}
forces:
  - {name: slide_spring, type: coordinate_spring, coordinate: r, stiffness: 200.0}
  - {name: hinge_spring, type: coordinate_spring, coordinate: theta, stiffness: 5.0}
