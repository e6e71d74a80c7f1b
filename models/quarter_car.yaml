# yaml-language-server: $schema=../docs/model.schema.json
# Quarter car: sprung mass (400 kg) on a vertical prismatic joint from the ground, unsprung
# mass (40 kg) on a vertical prismatic joint below it (coordinate = suspension travel, relative
# to the body), a linear suspension spring and damper on that travel, and the tyre as a linear
# vertical point spring between the road (ground) and the wheel centre.
# The numbers put the model in static equilibrium at q = 0:
#   spring preload = m_body g = 3924 N;  tyre free length = 0.3 + (m_body + m_wheel) g / k_t.
# Natural frequencies (uncoupled estimates): body sqrt(k_s k_t/(k_s+k_t)/m_b)/2π ≈ 1.07 Hz,
# wheel sqrt((k_s+k_t)/m_w)/2π ≈ 11.8 Hz.
# Used for: hand-checked sparsity patterns, quarter-car frequency check, Pinocchio cross-check.
vdyn: 1
name: quarter_car
gravity: [0, 0, -9.81]
integrator: {dt: 0.001, max_iterations: 4, tolerance: 1.0e-9}
bodies:
  - name: body
    mass: 400.0
    com: [0, 0, 0]
    inertia: [100, 100, 100, 0, 0, 0]
  - name: wheel
    mass: 40.0
    com: [0, 0, 0]
    inertia: [1.2, 2.0, 1.2, 0, 0, 0]
joints:
  - {name: heave, type: prismatic, parent: ground, child: body,
     origin: [0, 0, 0.6], axis: [0, 0, 1], coordinates: [z_body]}
  - {name: suspension, type: prismatic, parent: body, child: wheel,
     origin: [0, 0, -0.3], axis: [0, 0, 1], coordinates: [z_wheel]}
forces:
  - {name: spring, type: coordinate_spring, coordinate: z_wheel, stiffness: 20000.0,
     preload: 3924.0}
  - {name: damper, type: coordinate_damper, coordinate: z_wheel, damping: 1500.0}
  - {name: tyre, type: point_spring_damper, a: {body: ground, point: [0, 0, 0]},
     b: {body: wheel, point: [0, 0, 0]}, stiffness: 200000.0, damping: 0.0,
     free_length: 0.321582}
