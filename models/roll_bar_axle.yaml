# yaml-language-server: $schema=../docs/model.schema.json
# Roll-bar axle: one axle of a vehicle seen from behind. The chassis (600 kg) rolls on a
# revolute joint about the x axis through the ground point [0, 0, 0.6] (its COM on the roll
# axis: gravity makes no roll moment); two unsprung masses (40 kg each) on vertical prismatic
# joints of the chassis at y = ±0.8 m, 0.3 m below the roll axis (coordinates z_l, z_r:
# suspension travel, relative to the chassis); a linear spring (30 kN/m) and damper
# (2 kN s/m) on each travel; the tyres as vertical point springs (250 kN/m) from the ground
# to the wheel centres; and an anti-roll bar coupling z_l and z_r (torsional rate
# 12 kN m/rad, lever arms 0.25 m, motion ratios 0.9: r = 3.6 rad/m, a rate of
# 2 k r² = 311 kN/m per side against opposite travel, none against equal travel).
# The numbers put the model in static equilibrium at q = 0: the suspension springs carry no
# preload (the pivot holds the chassis), each tyre carries its wheel:
#   tyre free length = 0.3 + m_wheel g / k_t = 0.3 + 40 * 9.81 / 250000 = 0.3015696 m.
# Used for: the anti-roll bar element (generated == generic, C == Rust, roll stiffness).
vdyn: 1
name: roll_bar_axle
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
  - {name: bar, type: anti_roll_bar, stiffness: 12000.0, damping: 40.0,
     left: {coordinate: z_l, lever_arm: 0.25, motion_ratio: 0.9},
     right: {coordinate: z_r, lever_arm: 0.25, motion_ratio: 0.9}}
