//! A step steer on a vehicle without tyres or gravity: nothing acts on the chassis, so the run
//! keeps its speed exactly and the output header is the vehicle's channels.

use nalgebra::{Matrix3, Vector3};
use vdyn_formulation::model::{
    Body, Force, ForceKind, Input, IntegratorSettings, Joint, JointKind, Model, ModelError,
};
use vdyn_formulation::road::RoadConfig;
use vdyn_maneuver::{channels, run, Maneuver, StepSteer, Vehicle};

/// A chassis on a free joint with two wheels on revolute joints (no tyres), one driven,
/// one braked, in zero gravity (the fixture of `vdyn_formulation::vehicle`'s tests, with one free
/// joint).
fn toy() -> Result<Model, ModelError> {
    let body = |name: &str, mass: f64| Body {
        name: name.into(),
        mass,
        com: Vector3::zeros(),
        inertia: Matrix3::identity() * mass * 0.1,
    };
    let bodies = vec![
        body("chassis", 1000.0),
        body("wheel_r", 20.0),
        body("wheel_l", 20.0),
    ];
    let spin = |parent, child, y: f64, first| Joint {
        name: format!("spin_{child}"),
        parent: Some(parent),
        child,
        kind: JointKind::Revolute {
            origin: Vector3::new(0.0, y, 0.0),
            axis: Vector3::y(),
        },
        first_coordinate: first,
    };
    let joints = vec![
        Joint {
            name: "chassis".into(),
            parent: None,
            child: 0,
            kind: JointKind::Free,
            first_coordinate: 0,
        },
        spin(0, 1, -0.8, 6),
        spin(0, 2, 0.8, 7),
    ];
    let inputs = ["steering_wheel_angle", "brake_torque_r", "drive_torque_l"]
        .iter()
        .map(|n| Input {
            name: (*n).into(),
            unit: "rad".into(),
        })
        .collect();
    let torque = |name: &str, joint, input| Force {
        name: name.into(),
        kind: ForceKind::WheelTorque { joint, input },
    };
    Model::new(
        "toy",
        Vector3::zeros(),
        IntegratorSettings::default(),
        inputs,
        Vec::new(),
        bodies,
        joints,
        Vec::new(),
        vec![torque("brake_r", 1, 1), torque("drive_l", 2, 2)],
        RoadConfig::flat(1.0),
    )
}

/// Without tyres or gravity nothing acts on the chassis: a step steer keeps the initial
/// speed exactly, the controller stays at zero torque and the steering channel is the
/// program's.
#[test]
fn a_step_steer_on_a_vehicle_without_tyres_keeps_its_speed() {
    let model = toy().unwrap();
    let mut step = StepSteer::new(10.0, 0.2, 1.0).unwrap();
    step.duration = 1.5;
    let m = Maneuver::StepSteer(step);
    let r = run(&model, &m).unwrap();
    let header: Vec<String> = channels(&model, &Vehicle::from_model(&model).unwrap())
        .iter()
        .map(|c| c.header())
        .collect();
    assert_eq!(header.last().unwrap(), "newton_iterations [-]");
    // the 15 vehicle channels, no steer columns (no steered knuckles), two wheel speeds,
    // the two inputs besides the steering (a channel already)
    assert_eq!(header.len(), 20);
    assert_eq!(header[17], "brake_torque_r [rad]");
    assert_eq!(header[18], "drive_torque_l [rad]");
    assert_eq!(header[12], "steering_wheel_angle [rad]");
    assert_eq!(header[13], "ax_imu [m/s^2]");
    assert_eq!(header[14], "ay_imu [m/s^2]");
    assert_eq!(header[15], "wheel_r_speed [rad/s]");
    assert_eq!(header[16], "wheel_l_speed [rad/s]");
    assert_eq!(r.steps, 1500);
    let (t, vx, swa) = (
        r.column("t").unwrap(),
        r.column("vx").unwrap(),
        r.column("steering_wheel_angle").unwrap(),
    );
    assert_eq!(t.len(), 1501);
    for k in 0..t.len() {
        assert!((vx[k] - 10.0).abs() < 1e-9, "t = {}: vx = {}", t[k], vx[k]);
        // (the row time is the integrator's accumulated t, the program is sampled at n dt)
        assert!((swa[k] - step.steering(t[k]).value).abs() < 1e-12);
    }
    assert!(r
        .column("yaw_rate")
        .unwrap()
        .iter()
        .all(|x| x.abs() < 1e-12));
    assert!((r.column("x").unwrap()[1500] - 15.0).abs() < 1e-8);
    assert_eq!(r.wheelbase, None);
}
