# yaml-language-server: $schema=../docs/model.schema.json
# Macro-joint with a linear table: a 10 kg block translating along the fixed direction
# (0.6, 0, 0.8) by its coordinate s (tables/macro_linear.csv), on a linear spring, in gravity.
# It must behave exactly as its prismatic twin, prismatic_line.yaml (DESIGN §8).
# Static equilibrium: s = -m g 0.8 / k = -0.07848 m, well inside the table's range [-1, 1].
vdyn: 1
name: macro_linear
gravity: [0, 0, -9.81]
bodies:
  - name: block
    mass: 10.0
    com: [0, 0, 0]
    inertia: [0.2, 0.3, 0.4, 0, 0, 0]
joints:
  - {name: line, type: macro, parent: ground, child: block, coordinates: [s],
     table: tables/macro_linear.csv}
forces:
  - {name: spring, type: coordinate_spring, coordinate: s, stiffness: 1000.0}
  - {name: damper, type: coordinate_damper, coordinate: s, damping: 20.0}
