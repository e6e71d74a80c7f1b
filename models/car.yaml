# yaml-language-server: $schema=../docs/model.schema.json
# A ~1500 kg front-engined, front-wheel-drive C-segment hatchback (VW Golf VII / Ford Focus III
# class): McPherson struts at the front (steered), a multi-link rear, coil springs, dampers and
# bump stops at every corner, front and rear anti-roll bars, 205/60 R15 tyres. 14 degrees of
# freedom: the free chassis (6), four suspension travels z̄ (4; the front steer is a rheonomic
# signal), four wheel spins (4).
#
# Numbers: published class data where it exists (mass, wheelbase, tracks, CoG, aero), plausible
# values elsewhere; models/README.md ("The passenger car") gives the reasoning line of each.
# The tables and every derived number here (spring rates and preloads, motion ratios, bar
# rates) come from models/tools/make_car_tables.py (parameters in models/tools/car_params.py).
#
# Frames (ISO 8855: x forward, y left, z up; SI units, radians), as the truck's:
# - chassis frame: origin on the ground below the front axle centre with the car at design ride
#   height at rest on its tyres. The whole car's CoG is then at [-1.0548, 0, 0.55].
# - knuckle / carrier frames: at the wheel centres, at z̄ = 0 and zero steer at
#   [0, ±0.7745, 0.29143] front and [-2.637, ±0.760, 0.29879] rear (loaded radius = 0.3135 m
#   less 22.1 / 14.7 mm of tyre deflection at 4414.5 / 2943.0 N on 200 kN/m), axes along the
#   chassis' (no static camber or toe).
# - wheel frames: at the wheel centres, spin axis +y on both sides (forward rolling positive).
vdyn: 1
name: car
gravity: [0, 0, -9.81]
# dt = 1 ms as the truck's; 6 Newton iterations bound the real-time step.
integrator: {dt: 0.001, max_iterations: 6, tolerance: 1.0e-9}

inputs:
  - {name: steering_wheel_angle, unit: rad}   # positive = steer left (ISO 8855)
  - {name: drive_torque_fl, unit: N m}        # front-wheel drive: torque at each front hub
  - {name: drive_torque_fr, unit: N m}
  - {name: brake_torque_fl, unit: N m}        # signed hub torque, negative brakes forward rolling
  - {name: brake_torque_fr, unit: N m}
  - {name: brake_torque_rl, unit: N m}
  - {name: brake_torque_rr, unit: N m}

bodies:
  # Sprung mass = 1500 kg test mass - 156 kg unsprung (2 x 44 front, 2 x 34 rear). COM: the
  # car's CoG [-1.0548, 0, 0.55] less the unsprung moments. Inertia from radii of gyration of a
  # C-segment body (k_x 0.55, k_y 1.25, k_z 1.28 m); symmetric, Ixz unknown and set to 0.
  - name: chassis
    mass: 1344.0
    com: [-1.04381, 0.0, 0.57964]
    inertia: [400.0, 2100.0, 2200.0, 0, 0, 0]
  # Front knuckle group: knuckle, hub, caliper, halves of the lower arm, drive shaft, strut and
  # tie rod (6 + 2.5 + 3.5 + 2.5 + 3 + 4 + 0.5 kg); COM 40 mm inboard of the wheel centre.
  - name: knuckle_fl
    mass: 22.0
    com: [0.0, -0.04, 0.0]
    inertia: [0.3, 0.3, 0.2, 0, 0, 0]
  - name: knuckle_fr
    mass: 22.0
    com: [0.0, 0.04, 0.0]
    inertia: [0.3, 0.3, 0.2, 0, 0, 0]
  # Front wheel: 15x6 steel rim 7.5 kg + 205/60 R15 tyre 8 kg + vented disc 6.5 kg; spin
  # inertia 8 x 0.27² + 7.5 x 0.17² + 6.5 x 0.10² ≈ 0.9 kg m².
  - name: wheel_fl
    mass: 22.0
    com: [0.0, 0.0, 0.0]
    inertia: [0.5, 0.9, 0.5, 0, 0, 0]
  - name: wheel_fr
    mass: 22.0
    com: [0.0, 0.0, 0.0]
    inertia: [0.5, 0.9, 0.5, 0, 0, 0]
  # Rear carrier: upright, hub, caliper, halves of the five links, spring and damper
  # (4 + 2 + 2.5 + 3 + 2.5 kg); COM 40 mm inboard.
  - name: carrier_rl
    mass: 14.0
    com: [0.0, -0.04, 0.0]
    inertia: [0.2, 0.2, 0.15, 0, 0, 0]
  - name: carrier_rr
    mass: 14.0
    com: [0.0, 0.04, 0.0]
    inertia: [0.2, 0.2, 0.15, 0, 0, 0]
  # Rear wheel: rim 7.5 + tyre 8 + solid disc 4.5 kg.
  - name: wheel_rl
    mass: 20.0
    com: [0.0, 0.0, 0.0]
    inertia: [0.45, 0.8, 0.45, 0, 0, 0]
  - name: wheel_rr
    mass: 20.0
    com: [0.0, 0.0, 0.0]
    inertia: [0.45, 0.8, 0.45, 0, 0, 0]

joints:
  - {name: chassis, type: free, parent: ground, child: chassis,
     coordinates: [x, y, z, alpha, beta, gamma]}
  # McPherson struts as macro-joints in (z̄, steer), tables from a Newton solve of the linkage
  # (lower arm, strut through the top mount, tie rod): camber gain -2.33°/100 mm, bump steer
  # 0.49° toe-out/100 mm (roll understeer), kinematic roll centre 101 mm above the ground.
  - {name: susp_fl, type: macro, parent: chassis, child: knuckle_fl,
     coordinates: [zbar_fl], rheonomic: steer_fl, table: tables/car_front_left.csv}
  - {name: susp_fr, type: macro, parent: chassis, child: knuckle_fr,
     coordinates: [zbar_fr], rheonomic: steer_fr, table: tables/car_front_right.csv}
  # Multi-link rear (its two-wishbone equivalent with a toe link): camber gain -0.52°/100 mm,
  # 0.30° toe-in/100 mm of jounce (roll understeer), roll centre 63 mm above the ground.
  - {name: susp_rl, type: macro, parent: chassis, child: carrier_rl,
     coordinates: [zbar_rl], table: tables/car_rear_left.csv}
  - {name: susp_rr, type: macro, parent: chassis, child: carrier_rr,
     coordinates: [zbar_rr], table: tables/car_rear_right.csv}
  - {name: spin_fl, type: revolute, parent: knuckle_fl, child: wheel_fl,
     origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [phi_fl]}
  - {name: spin_fr, type: revolute, parent: knuckle_fr, child: wheel_fr,
     origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [phi_fr]}
  - {name: spin_rl, type: revolute, parent: carrier_rl, child: wheel_rl,
     origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [phi_rl]}
  - {name: spin_rr, type: revolute, parent: carrier_rr, child: wheel_rr,
     origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [phi_rr]}

signals:
  # Steering: 15:1 overall on centre, 50 % Ackermann, ±8 rad of steering-wheel angle.
  - {name: steer_fl, from: steering_wheel_angle, table: tables/car_steer_left.csv}
  - {name: steer_fr, from: steering_wheel_angle, table: tables/car_steer_right.csv}

forces:
  # --- Front: coil spring on the strut, motion ratio 0.9295 (strut compression per unit of
  # wheel travel at design). Wheel rate 31.3 kN/m (1.30 Hz ride with the tyre in series):
  # 36.26 kN/m at the spring; preload (4414.5 N tyre load - 428.1 N unsprung weight on z̄)
  # / 0.9295 = 4288.7 N.
  - {name: spring_fl, type: coordinate_spring, coordinate: zbar_fl, motion_ratio: 0.929498,
     stiffness: 36264.4, preload: 4288.74}
  - {name: spring_fr, type: coordinate_spring, coordinate: zbar_fr, motion_ratio: 0.929498,
     stiffness: 36264.4, preload: 4288.74}
  # Stops on the wheel travel: free within -90 .. +70 mm, progressive rubber beyond.
  - {name: bump_fl, type: coordinate_spring, coordinate: zbar_fl,
     force: {table: tables/car_front_bumpstop.csv}}
  - {name: bump_fr, type: coordinate_spring, coordinate: zbar_fr,
     force: {table: tables/car_front_bumpstop.csv}}
  # Strut dampers: digressive, rebound/bump 2.33; ζ ≈ 0.3 of the front corner.
  - {name: damper_fl, type: coordinate_damper, coordinate: zbar_fl, motion_ratio: 0.929498,
     force: {table: tables/car_front_damper.csv}}
  - {name: damper_fr, type: coordinate_damper, coordinate: zbar_fr, motion_ratio: 0.929498,
     force: {table: tables/car_front_damper.csv}}
  # Front anti-roll bar, drop links on the struts (0.95 of the wheel travel) on 0.20 m lever
  # arms: 947 N m/rad torsional rate (a ~19 mm solid bar), 51.3 kN m/rad of roll stiffness
  # (k r² t², r = 0.95/0.20), 65 % of the car's with the front springs' 37.6 kN m/rad.
  - {name: bar_f, type: anti_roll_bar, stiffness: 946.93,
     left: {coordinate: zbar_fl, lever_arm: 0.20, motion_ratio: 0.95},
     right: {coordinate: zbar_fr, lever_arm: 0.20, motion_ratio: 0.95}}

  # --- Rear: coil spring on the lower arm (0.6451 of the wheel travel at design). Wheel rate
  # 26.8 kN/m (1.50 Hz): 64.38 kN/m at the spring; preload (2943.0 N - 333.0 N) / 0.6451.
  - {name: spring_rl, type: coordinate_spring, coordinate: zbar_rl, motion_ratio: 0.645092,
     stiffness: 64384.3, preload: 4045.87}
  - {name: spring_rr, type: coordinate_spring, coordinate: zbar_rr, motion_ratio: 0.645092,
     stiffness: 64384.3, preload: 4045.87}
  # Stops: free within -90 .. +75 mm.
  - {name: bump_rl, type: coordinate_spring, coordinate: zbar_rl,
     force: {table: tables/car_rear_bumpstop.csv}}
  - {name: bump_rr, type: coordinate_spring, coordinate: zbar_rr,
     force: {table: tables/car_rear_bumpstop.csv}}
  # Dampers beside the springs on the lower arm (same motion ratio), ζ ≈ 0.3.
  - {name: damper_rl, type: coordinate_damper, coordinate: zbar_rl, motion_ratio: 0.645092,
     force: {table: tables/car_rear_damper.csv}}
  - {name: damper_rr, type: coordinate_damper, coordinate: zbar_rr, motion_ratio: 0.645092,
     force: {table: tables/car_rear_damper.csv}}
  # Rear anti-roll bar on the lower arms (0.60 of the wheel travel) on 0.18 m lever arms:
  # 396 N m/rad (a ~16 mm bar), 10.2 kN m/rad of roll stiffness with the springs' 31.0.
  - {name: bar_r, type: anti_roll_bar, stiffness: 396.48,
     left: {coordinate: zbar_rl, lever_arm: 0.18, motion_ratio: 0.60},
     right: {coordinate: zbar_rr, lever_arm: 0.18, motion_ratio: 0.60}}

  # --- Tyres: 205/60 R15, Magic Formula 6.1 with the example parameters of Pacejka's book
  # (models/tyres/car_205_60R15.tir, a byte copy of MFeval's PacejkaBook_Defaults.tir:
  # R0 0.3135 m, 200 kN/m, Fz0 4000 N). The file is a left tyre; right tyres mirror it.
  - {name: tyre_fl, type: tyre, wheel: wheel_fl, tir: tyres/car_205_60R15.tir, side: left}
  - {name: tyre_fr, type: tyre, wheel: wheel_fr, tir: tyres/car_205_60R15.tir, side: right}
  - {name: tyre_rl, type: tyre, wheel: wheel_rl, tir: tyres/car_205_60R15.tir, side: left}
  - {name: tyre_rr, type: tyre, wheel: wheel_rr, tir: tyres/car_205_60R15.tir, side: right}

  # --- Brakes: a signed hub torque per wheel from the caller (negative slows forward rolling).
  - {name: brake_fl, type: wheel_torque, wheel: wheel_fl, input: brake_torque_fl}
  - {name: brake_fr, type: wheel_torque, wheel: wheel_fr, input: brake_torque_fr}
  - {name: brake_rl, type: wheel_torque, wheel: wheel_rl, input: brake_torque_rl}
  - {name: brake_rr, type: wheel_torque, wheel: wheel_rr, input: brake_torque_rr}

  # --- Drive: front-wheel drive, torque at each front hub from the caller.
  - {name: drive_fl, type: wheel_torque, wheel: wheel_fl, input: drive_torque_fl}
  - {name: drive_fr, type: wheel_torque, wheel: wheel_fr, input: drive_torque_fr}

  # --- Aerodynamic drag: Cd 0.30, frontal area 2.19 m² (Golf VII class). Point: centroid of
  # the frontal area (0.70 m high), 0.3 m behind the CoG; ISO 2533 air at 20 °C.
  - {name: aero, type: aero, body: chassis, point: [-1.35, 0.0, 0.70], cd: 0.30, area: 2.19,
     air_density: 1.204}

road: {type: flat, mu: 1.0}
