# yaml-language-server: $schema=../docs/model.schema.json
# Prismatic twin of macro_linear.yaml: the same 10 kg block on a prismatic joint along
# (0.6, 0, 0.8) through the origin, the same spring and damper, in gravity.
vdyn: 1
name: prismatic_line
gravity: [0, 0, -9.81]
bodies:
  - name: block
    mass: 10.0
    com: [0, 0, 0]
    inertia: [0.2, 0.3, 0.4, 0, 0, 0]
joints:
  - {name: line, type: prismatic, parent: ground, child: block, coordinates: [s],
     origin: [0, 0, 0], axis: [0.6, 0, 0.8]}
forces:
  - {name: spring, type: coordinate_spring, coordinate: s, stiffness: 1000.0}
  - {name: damper, type: coordinate_damper, coordinate: s, damping: 20.0}
