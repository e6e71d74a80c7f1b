# yaml-language-server: $schema=../docs/model.schema.json
# Roll-bar axle, point form: models/roll_bar_axle.yaml with its anti-roll bar given by its
# geometry (`type: anti_roll_bar` with `body: chassis` and drop-link points on the wheels)
# instead of coordinates and motion ratios. The wheels travel on vertical prismatic joints,
# so a drop-link point lifts 1:1 with its coordinate over the chassis: on lever arms of
# 0.25/0.9 m the bar is roll_bar_axle's (0.25 m, motion ratio 0.9, r = 3.6 rad/m); the
# drop-link points sit 50 mm ahead of, 20 mm inboard of and 10 mm below the wheel centres.
# Used for: the point form traced by the compiler (generated == generic, C == Rust) and
# equal to the coordinate form (vdyn-model/tests/point_anti_roll_bar.rs).
vdyn: 1
name: roll_bar_point
gravity: [0, 0, -9.81]
integrator: {dt: 0.001, max_iterations: 4, tolerance: 1.0e-9}
bodies:
  - name: chassis
    mass: 600.0
    com: [0, 0, 0]
    inertia: [250, 800, 800, 0, 0, 0]
  - name: wheel_l
    mass: 40.0
    com: [0, 0, 0]
    inertia: [1.2, 2.0, 1.2, 0, 0, 0]
  - name: wheel_r
    mass: 40.0
    com: [0, 0, 0]
    inertia: [1.2, 2.0, 1.2, 0, 0, 0]
joints:
  - {name: roll, type: revolute, parent: ground, child: chassis,
     origin: [0, 0, 0.6], axis: [1, 0, 0], coordinates: [phi]}
  - {name: suspension_l, type: prismatic, parent: chassis, child: wheel_l,
     origin: [0, 0.8, -0.3], axis: [0, 0, 1], coordinates: [z_l]}
  - {name: suspension_r, type: prismatic, parent: chassis, child: wheel_r,
     origin: [0, -0.8, -0.3], axis: [0, 0, 1], coordinates: [z_r]}
forces:
  - {name: spring_l, type: coordinate_spring, coordinate: z_l, stiffness: 30000.0}
  - {name: spring_r, type: coordinate_spring, coordinate: z_r, stiffness: 30000.0}
  - {name: damper_l, type: coordinate_damper, coordinate: z_l, damping: 2000.0}
  - {name: damper_r, type: coordinate_damper, coordinate: z_r, damping: 2000.0}
  - {name: tyre_l, type: point_spring_damper, a: {body: ground, point: [0, 0.8, 0]},
     b: {body: wheel_l, point: [0, 0, 0]}, stiffness: 250000.0, damping: 0.0,
     free_length: 0.3015696}
  - {name: tyre_r, type: point_spring_damper, a: {body: ground, point: [0, -0.8, 0]},
     b: {body: wheel_r, point: [0, 0, 0]}, stiffness: 250000.0, damping: 0.0,
     free_length: 0.3015696}
  - {name: bar, type: anti_roll_bar, stiffness: 12000.0, damping: 40.0, body: chassis,
     left: {body: wheel_l, point: [0.05, 0.02, -0.01], lever_arm: 0.2777777777777778},
     right: {body: wheel_r, point: [0.05, -0.02, -0.01], lever_arm: 0.2777777777777778}}
