//! The `vehicle:` block: names resolved to the roles, unknown names and roles that do not fit
//! the model reported at their place in the file.

use std::path::Path;

use vdyn_formulation::model::Model;
use vdyn_formulation::vehicle::{BrakeRole, SuspensionCorner, Vehicle, WheelRole};

use crate::{load_model_str, ModelFileError};

/// A chassis on a free joint, a swing-arm corner (revolute) and a prismatic corner, each with
/// a wheel; `vehicle` is appended as the last line.
fn with_vehicle(vehicle: &str) -> Result<Model, ModelFileError> {
    let text = format!(
        "vdyn: 1\nname: corners\n\
         inputs:\n  - {{name: handwheel, unit: rad}}\n  - {{name: bremse_l, unit: N m}}\n  - {{name: torque_r, unit: N m}}\n\
         bodies:\n  - {{name: hull, mass: 100.0, inertia: [10, 10, 10, 0, 0, 0]}}\n\
         \x20 - {{name: arm_l, mass: 5.0, inertia: [1, 1, 1, 0, 0, 0]}}\n\
         \x20 - {{name: hub_r, mass: 5.0, inertia: [1, 1, 1, 0, 0, 0]}}\n\
         \x20 - {{name: rad_l, mass: 5.0, inertia: [1, 1, 1, 0, 0, 0]}}\n\
         \x20 - {{name: rad_r, mass: 5.0, inertia: [1, 1, 1, 0, 0, 0]}}\n\
         joints:\n  - {{name: float, type: free, parent: ground, child: hull, coordinates: [x, y, z, a, b, c]}}\n\
         \x20 - {{name: swing_l, type: revolute, parent: hull, child: arm_l, axis: [1, 0, 0], coordinates: [phi_l]}}\n\
         \x20 - {{name: slide_r, type: prismatic, parent: hull, child: hub_r, axis: [0, 0, 1], coordinates: [s_r]}}\n\
         \x20 - {{name: spin_l, type: revolute, parent: arm_l, child: rad_l, axis: [0, 1, 0], coordinates: [w_l]}}\n\
         \x20 - {{name: spin_r, type: revolute, parent: hub_r, child: rad_r, axis: [0, 1, 0], coordinates: [w_r]}}\n\
         forces:\n  - {{name: brake_l, type: wheel_torque, wheel: rad_l, input: bremse_l}}\n\
         \x20 - {{name: drive_r, type: wheel_torque, wheel: rad_r, input: torque_r}}\n\
         {vehicle}\n"
    );
    load_model_str(&text, Path::new("corners.yaml"), Path::new("."))
}

/// The line of the `vehicle:` block in [`with_vehicle`]'s text.
const LINE: u64 = 22;

#[test]
fn the_block_declares_the_roles_by_name() {
    let model = with_vehicle(
        "vehicle: {chassis: hull, steering: {input: handwheel, ratio: 17.5}, drive: torque_r, \
         brakes: [bremse_l], wheels: {rad_l: [], rad_r: []}, \
         suspension: {left: phi_l, right: [s_r]}}",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let r = &model.roles;
    assert_eq!(r.chassis, Some(0));
    let steering = r.steering.as_ref().unwrap();
    assert_eq!((steering.input, steering.ratio), (0, Some(17.5)));
    assert_eq!(r.drive, Some(vec![2]));
    assert_eq!(
        r.brakes,
        Some(vec![BrakeRole {
            input: 1,
            wheel: None
        }])
    );
    assert_eq!(
        r.wheels,
        Some(vec![
            WheelRole {
                body: 3,
                tyres: Some(vec![])
            },
            WheelRole {
                body: 4,
                tyres: Some(vec![])
            }
        ])
    );
    let corner = |corner: &str, coordinates: Vec<usize>| SuspensionCorner {
        corner: corner.into(),
        coordinates,
    };
    assert_eq!(
        r.suspension,
        Some(vec![corner("left", vec![6]), corner("right", vec![7])])
    );
    let v = Vehicle::from_model(&model).unwrap();
    assert_eq!(v.brake_inputs, vec![(1, 0)]);
    assert_eq!(v.driven_wheels, vec![1]);
    assert_eq!(v.suspension, vec![6, 7]);

    // without the block: the revolute swing arm and the prismatic slide are the suspension,
    // the names give no steering, drive or brake
    let v = Vehicle::from_model(&with_vehicle("").unwrap()).unwrap();
    assert_eq!(v.suspension, vec![6, 7]);
    assert!(v.steering_input.is_none() && v.drive_inputs.is_empty() && v.brake_inputs.is_empty());
    // a plain list of coordinates: each its own corner
    let model = with_vehicle("vehicle: {suspension: [s_r]}").unwrap();
    assert_eq!(model.roles.suspension, Some(vec![corner("s_r", vec![7])]));
}

#[test]
fn unknown_names_and_misfits_are_reported_at_their_place() {
    let error = |vehicle: &str| with_vehicle(vehicle).unwrap_err().to_string();
    let e = error("vehicle: {chassis: body}");
    assert_eq!(
        e,
        format!(
            "corners.yaml:{LINE}:20: vehicle.chassis: vehicle: unknown body `body` \
             (known bodies: hull, arm_l, hub_r, rad_l, rad_r)"
        )
    );
    let e = error("vehicle: {drive: [torque_r, torque_l]}");
    assert!(
        e.starts_with(&format!("corners.yaml:{LINE}:29: vehicle.drive: "))
            && e.contains("unknown input `torque_l`"),
        "{e}"
    );
    // a single name takes the place of its key's value
    let e = error("vehicle: {steering: {input: handwheel, signals: steer}}");
    assert!(
        e.starts_with(&format!("corners.yaml:{LINE}:"))
            && e.contains("vehicle.steering.signals: vehicle: unknown signal `steer`"),
        "{e}"
    );
    let e = error("vehicle: {suspension: {fl: [zbar_fl]}}");
    assert!(
        e.starts_with(&format!("corners.yaml:{LINE}:29: vehicle.suspension"))
            && e.contains("unknown coordinate `zbar_fl`"),
        "{e}"
    );
    let e = error("vehicle: {brakes: {bremse_l: rad_x}}");
    assert!(e.contains("unknown body `rad_x`"), "{e}");
    let e = error("vehicle: {wheels: {rad_l: [tyre_l]}}");
    assert!(e.contains("unknown force `tyre_l`"), "{e}");
    let e = error("vehicle: {sprung: hull}");
    assert!(
        e.starts_with(&format!("corners.yaml:{LINE}:")) && e.contains("sprung"),
        "{e}"
    );
    // names that exist but do not fit the role, at the role's key
    let e = error("vehicle: {chassis: arm_l}");
    assert_eq!(
        e,
        format!(
            "corners.yaml:{LINE}:20: vehicle.chassis: vehicle: body `arm_l` hangs on \
             joint `swing_l`, which is not a `free` joint on the ground"
        )
    );
    let e = error("vehicle: {suspension: {left: w_l}}");
    assert!(
        e.starts_with(&format!("corners.yaml:{LINE}:23: vehicle.suspension: "))
            && e.contains("`w_l` is not a suspension coordinate"),
        "{e}"
    );
    let e = error("vehicle: {wheels: [rad_l]}");
    assert!(
        e.contains("force `drive_r` acts on `rad_r`, which `vehicle.wheels` does not list"),
        "{e}"
    );
    let e = error("vehicle: {drive: [handwheel]}");
    assert!(
        e.contains("`handwheel` drives no `wheel_torque` element"),
        "{e}"
    );
    let e = error("vehicle: {steering: {input: handwheel, ratio: -16}}");
    assert!(e.contains("vehicle.steering.ratio"), "{e}");
}
