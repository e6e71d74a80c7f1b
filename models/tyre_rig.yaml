# yaml-language-server: $schema=../docs/model.schema.json
# Tyre rig: the truck's tyre (models/tyres/truck_195_75R16C.tir, Magic Formula 6.1) with
# enveloping contact and slip relaxation, rolling free over a cleat: the cleat test used to
# check enveloping tyre models (a 20 mm x 50 mm cleat across the road, crossed at 40 km/h).
# A heavy carriage (2000 kg, so the speed stays nearly constant) on a prismatic x joint from
# the ground, a corner mass (400 kg) free vertically on it, and the wheel (20 kg, spin
# inertia 1.2 kg m²) spinning about y. At q = 0 the wheel centre is at the loaded radius
# 0.349 m - 12.9 mm (static load 4120 N on the file's 320 kN/m), the cleat 2 m ahead.
# Start rolling: q̇ = [11.111 m/s, 0, 11.111 / 0.3361 rad/s].
# Used for: generated == generic with every road feature the generated Rust has and C lacks
# (enveloping contact, relaxation states in the generated State, a procedural road).
vdyn: 1
name: tyre_rig
gravity: [0, 0, -9.81]
integrator: {dt: 0.001, max_iterations: 30, tolerance: 1.0e-9}
bodies:
  - name: carriage
    mass: 2000.0
    com: [0, 0, 0]
    inertia: [100, 100, 100, 0, 0, 0]
  - name: corner
    mass: 400.0
    com: [0, 0, 0]
    inertia: [10, 10, 10, 0, 0, 0]
  - name: wheel
    mass: 20.0
    com: [0, 0, 0]
    inertia: [0.8, 1.2, 0.8, 0, 0, 0]
joints:
  - {name: slide, type: prismatic, parent: ground, child: carriage,
     origin: [0, 0, 0], axis: [1, 0, 0], coordinates: [x]}
  - {name: heave, type: prismatic, parent: carriage, child: corner,
     origin: [0, 0, 0.3361], axis: [0, 0, 1], coordinates: [z]}
  - {name: spin, type: revolute, parent: corner, child: wheel,
     origin: [0, 0, 0], axis: [0, 1, 0], coordinates: [phi]}
forces:
  - {name: tyre, type: tyre, wheel: wheel, tir: tyres/truck_195_75R16C.tir, side: left,
     contact: enveloping, relaxation: true}
road: {type: cleat, x0: 2.0, length: 0.05, height: 0.02}
