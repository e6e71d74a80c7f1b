# yaml-language-server: $schema=../docs/model.schema.json
# Steered knuckle: a heaving chassis carrying a knuckle on a two-variable macro-joint (wheel
# travel zbar and a rheonomic steer signal from a steering-map table), a wheel spinning on it,
# a progressive table spring and a digressive table damper on zbar, a drive torque.
# Used for: generated == generic with tables (macro-joint, signal map, force laws) and the
# steer rate terms e, ė (DESIGN §3).
vdyn: 1
name: steered_knuckle
gravity: [0, 0, -9.81]
integrator: {dt: 0.001, max_iterations: 4, tolerance: 1.0e-9}
inputs:
  - {name: steering_wheel_angle, unit: rad}
  - {name: drive_torque, unit: N m}
bodies:
  - name: chassis
    mass: 300.0
    com: [0.0, 0.0, 0.1]
    inertia: [60, 120, 150, 0, 0, 0]
  - name: knuckle
    mass: 15.0
    com: [0.0, 0.05, 0.0]
    inertia: [0.3, 0.2, 0.3, 0.01, 0, 0]
  - name: wheel
    mass: 20.0
    com: [0, 0, 0]
    inertia: [0.8, 1.4, 0.8, 0, 0, 0]
signals:
  - {name: steer_fl, from: steering_wheel_angle, table: tables/steer_ratio.csv}
joints:
  - {name: heave, type: prismatic, parent: ground, child: chassis,
     origin: [0, 0, 0.5], axis: [0, 0, 1], coordinates: [z]}
  - {name: susp_fl, type: macro, parent: chassis, child: knuckle, coordinates: [zbar],
     rheonomic: steer_fl, table: tables/knuckle_steer.csv}
  - {name: spin_fl, type: revolute, parent: knuckle, child: wheel,
     origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [phi]}
forces:
  - {name: spring_fl, type: coordinate_spring, coordinate: zbar, motion_ratio: 0.8,
     force: {table: tables/progressive_spring.csv}}
  - {name: damper_fl, type: coordinate_damper, coordinate: zbar, motion_ratio: 0.8,
     force: {table: tables/digressive_damper.csv}}
  - {name: ground_spring, type: point_spring_damper, a: {body: ground, point: [0, 0.7, 0.0]},
     b: {body: wheel, point: [0, 0, 0]}, stiffness: 40000.0, damping: 100.0,
     free_length: 0.3}
  - {name: drive, type: wheel_torque, wheel: wheel, input: drive_torque}
