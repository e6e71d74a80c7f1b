# yaml-language-server: $schema=../docs/model.schema.json
# Driven cart: a cart on a prismatic rail sloping down along x with a wheel spinning about y,
# a drive torque input on the wheel, aerodynamic drag on the cart and a tether (point
# spring-damper) to the ground. Used for: generated == generic with inputs, the drag's |v| (sqrt) and standstill
# branch, a wheel torque, a ground-to-body point element.
vdyn: 1
name: driven_cart
gravity: [0, 0, -9.81]
integrator: {dt: 0.001, max_iterations: 4, tolerance: 1.0e-9}
inputs:
  - {name: drive_torque, unit: N m}
bodies:
  - name: cart
    mass: 20.0
    com: [0.1, 0.0, 0.2]
    inertia: [0.5, 0.8, 0.9, 0, 0.02, 0]
  - name: wheel
    mass: 2.0
    com: [0, 0, 0]
    inertia: [0.04, 0.07, 0.04, 0, 0, 0]
joints:
  - {name: rail, type: prismatic, parent: ground, child: cart,
     origin: [0, 0, 0.3], axis: [1, 0, -0.2], coordinates: [x]}
  - {name: axle, type: revolute, parent: cart, child: wheel,
     origin: [0.4, 0.0, -0.1], axis: [0, 1, 0], coordinates: [phi]}
forces:
  - {name: drive, type: wheel_torque, wheel: wheel, input: drive_torque}
  - {name: drag, type: aero, body: cart, point: [0.2, 0.0, 0.4], cd: 0.9, area: 0.5,
     air_density: 1.2}
  - {name: tether, type: point_spring_damper, a: {body: ground, point: [-1.0, 0.5, 0.3]},
     b: {body: cart, point: [0.0, 0.0, 0.2]}, stiffness: 500.0, damping: 5.0,
     free_length: 1.0}
