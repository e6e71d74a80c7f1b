//! Roles, not names (DESIGN §2 `vehicle:`): a vehicle whose parts break every naming
//! convention runs the maneuvers through its `vehicle:` block exactly as the truck does
//! through the convention; every suspension coordinate's travel (prismatic too) and every
//! input is a channel; a run's CSV replays the run; a missing role says which key declares it.

use std::path::{Path, PathBuf};

use vdyn_formulation::model::Model;
use vdyn_maneuver::input_replay::InputReplay;

use vdyn_formulation::dynamics::{Dynamics, GenericSimulation};
use vdyn_maneuver::{
    output_channel_names, run, run_streaming, Brake, CsvSink, Maneuver, ManeuverRun, StepSteer,
};

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../models")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-roles-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn truck_text() -> String {
    std::fs::read_to_string(models().join("truck.yaml")).unwrap()
}

fn load(text: &str, name: &str) -> Result<Model, vdyn_model::ModelFileError> {
    vdyn_model::load_model_str(text, Path::new(name), &models())
}

/// The truck with every input renamed against the convention (`handwheel`,
/// `torque_rear_left`, `bremse_fl`, …) and its `vehicle:` block naming them.
fn renamed_truck() -> String {
    let mut text = truck_text();
    let start = text
        .find("\nvehicle:")
        .expect("the truck declares its roles");
    text.truncate(start + 1);
    for (old, new) in [
        ("steering_wheel_angle", "handwheel"),
        ("drive_torque_rl", "torque_rear_left"),
        ("drive_torque_rr", "torque_rear_right"),
        ("brake_torque_fl", "bremse_fl"),
        ("brake_torque_fr", "bremse_fr"),
        ("brake_torque_rl", "bremse_rl"),
        ("brake_torque_rr", "bremse_rr"),
    ] {
        text = text.replace(old, new);
    }
    text.push_str(
        "vehicle:\n  chassis: chassis\n  steering: {input: handwheel, signals: [steer_fl, steer_fr]}\n  \
         drive: [torque_rear_left, torque_rear_right]\n  \
         brakes: [bremse_fl, bremse_fr, bremse_rl, bremse_rr]\n  \
         suspension: {fl: zbar_fl, fr: zbar_fr, rear: [zbar_ra, alpha_ra]}\n",
    );
    text
}

/// The channel of the renamed truck that holds the truck's channel `name`.
fn renamed(name: &str) -> String {
    name.replace("steering_wheel_angle_rate", "handwheel_rate")
        .replace("steering_wheel_angle_accel", "handwheel_accel")
        .replace("drive_torque_rl", "torque_rear_left")
        .replace("drive_torque_rr", "torque_rear_right")
        .replace("brake_torque_", "bremse_")
}

/// Every channel of `a` equals its namesake in `b` bit for bit (`rename` maps a name of `a`
/// to `b`'s).
fn assert_same_run(a: &ManeuverRun, b: &ManeuverRun, rename: impl Fn(&str) -> String) {
    assert_eq!(a.steps, b.steps);
    for c in &a.channels {
        let x = a.column(&c.name).unwrap();
        let y = b
            .column(&rename(&c.name))
            .unwrap_or_else(|e| panic!("{}: {e}", c.name));
        assert_eq!(x.len(), y.len(), "channel {}", c.name);
        if let Some(k) = (0..x.len()).find(|&k| x[k].to_bits() != y[k].to_bits()) {
            panic!(
                "channel {}: row {k} (t = {}) {} != {}",
                c.name, a.columns[0][k], x[k], y[k]
            );
        }
    }
}

#[test]
fn declared_roles_under_other_names_run_as_the_convention_does() {
    let truck = load(&truck_text(), "truck.yaml").unwrap();
    // the renamed truck's own folder: its steer tables' first column names the input
    let dir = scratch("renamed");
    for sub in ["tables", "tyres"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        for entry in std::fs::read_dir(models().join(sub)).unwrap() {
            let path = entry.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap();
            let text = text.replace("steering_wheel_angle", "handwheel");
            std::fs::write(dir.join(sub).join(path.file_name().unwrap()), text).unwrap();
        }
    }
    let path = dir.join("renamed_truck.yaml");
    std::fs::write(&path, renamed_truck()).unwrap();
    let other = vdyn_model::load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    // without the block no role is found by name: the maneuvers would refuse the model
    let mut bare = renamed_truck();
    bare.truncate(bare.find("\nvehicle:").unwrap() + 1);
    let bare_path = dir.join("bare.yaml");
    std::fs::write(&bare_path, bare).unwrap();
    let e = vdyn_maneuver::run(
        &vdyn_model::load_model(&bare_path).unwrap(),
        &Maneuver::StepSteer(StepSteer::new(10.0, 0.1, 1.0).unwrap()),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("role `steering`") && e.contains("`vehicle: {steering: {input: <input>}}`"),
        "{e}"
    );

    let mut step = StepSteer::new(60.0 / 3.6, 40f64.to_radians(), 400f64.to_radians()).unwrap();
    step.duration = 1.5;
    let step = Maneuver::StepSteer(step);
    let (a, b) = (run(&truck, &step).unwrap(), run(&other, &step).unwrap());
    // the same physics through declared roles: every channel bit for bit; the renamed
    // truck's steering input is a channel of its own besides `steering_wheel_angle`
    assert_same_run(&a, &b, renamed);
    assert_eq!(
        b.column("handwheel").unwrap(),
        b.column("steering_wheel_angle").unwrap()
    );
    assert!(a.column("handwheel").is_err());
    assert!(b.column("yaw_rate").unwrap()[1500] > 0.05);
    assert_eq!(a.steering_ratio, b.steering_ratio);

    let mut brake = Brake::new(50.0 / 3.6, 4.0, None).unwrap();
    brake.max_duration = 2.5;
    let brake = Maneuver::Brake(brake);
    let (a, b) = (run(&truck, &brake).unwrap(), run(&other, &brake).unwrap());
    assert_same_run(&a, &b, renamed);
    let front = b.column("bremse_fl").unwrap();
    assert!(front.iter().any(|&t| t < -100.0), "the front brakes act");
}

/// A car on prismatic suspensions (no macro-joint), its inputs named against the
/// convention; `steering` is left out.
const PRISMATIC_CAR: &str = r#"
vdyn: 1
name: prismatic_car
inputs:
  - {name: torque_rear_left, unit: N m}
  - {name: torque_rear_right, unit: N m}
  - {name: bremse_fl, unit: N m}
  - {name: bremse_fr, unit: N m}
  - {name: bremse_rl, unit: N m}
  - {name: bremse_rr, unit: N m}
bodies:
  - {name: body, mass: 1400.0, com: [-1.2, 0, 0.55], inertia: [500, 2000, 2200, 0, 0, 0]}
  - {name: hub_fl, mass: 25.0, inertia: [0.5, 0.5, 0.5, 0, 0, 0]}
  - {name: hub_fr, mass: 25.0, inertia: [0.5, 0.5, 0.5, 0, 0, 0]}
  - {name: hub_rl, mass: 25.0, inertia: [0.5, 0.5, 0.5, 0, 0, 0]}
  - {name: hub_rr, mass: 25.0, inertia: [0.5, 0.5, 0.5, 0, 0, 0]}
  - {name: rad_fl, mass: 15.0, inertia: [0.5, 0.9, 0.5, 0, 0, 0]}
  - {name: rad_fr, mass: 15.0, inertia: [0.5, 0.9, 0.5, 0, 0, 0]}
  - {name: rad_rl, mass: 15.0, inertia: [0.5, 0.9, 0.5, 0, 0, 0]}
  - {name: rad_rr, mass: 15.0, inertia: [0.5, 0.9, 0.5, 0, 0, 0]}
joints:
  - {name: float, type: free, parent: ground, child: body, coordinates: [x, y, z, a, b, c]}
  - {name: slide_fl, type: prismatic, parent: body, child: hub_fl, origin: [0, 0.8, 0.32], axis: [0, 0, 1], coordinates: [s_fl]}
  - {name: slide_fr, type: prismatic, parent: body, child: hub_fr, origin: [0, -0.8, 0.32], axis: [0, 0, 1], coordinates: [s_fr]}
  - {name: slide_rl, type: prismatic, parent: body, child: hub_rl, origin: [-2.6, 0.8, 0.32], axis: [0, 0, 1], coordinates: [s_rl]}
  - {name: slide_rr, type: prismatic, parent: body, child: hub_rr, origin: [-2.6, -0.8, 0.32], axis: [0, 0, 1], coordinates: [s_rr]}
  - {name: spin_fl, type: revolute, parent: hub_fl, child: rad_fl, axis: [0, 1, 0], coordinates: [w_fl]}
  - {name: spin_fr, type: revolute, parent: hub_fr, child: rad_fr, axis: [0, 1, 0], coordinates: [w_fr]}
  - {name: spin_rl, type: revolute, parent: hub_rl, child: rad_rl, axis: [0, 1, 0], coordinates: [w_rl]}
  - {name: spin_rr, type: revolute, parent: hub_rr, child: rad_rr, axis: [0, 1, 0], coordinates: [w_rr]}
forces:
  - {name: k_fl, type: coordinate_spring, coordinate: s_fl, stiffness: 30000.0}
  - {name: k_fr, type: coordinate_spring, coordinate: s_fr, stiffness: 30000.0}
  - {name: k_rl, type: coordinate_spring, coordinate: s_rl, stiffness: 30000.0}
  - {name: k_rr, type: coordinate_spring, coordinate: s_rr, stiffness: 30000.0}
  - {name: c_fl, type: coordinate_damper, coordinate: s_fl, damping: 3000.0}
  - {name: c_fr, type: coordinate_damper, coordinate: s_fr, damping: 3000.0}
  - {name: c_rl, type: coordinate_damper, coordinate: s_rl, damping: 3000.0}
  - {name: c_rr, type: coordinate_damper, coordinate: s_rr, damping: 3000.0}
  - {name: t_fl, type: tyre, wheel: rad_fl, tir: tyres/truck_195_75R16C.tir, side: left}
  - {name: t_fr, type: tyre, wheel: rad_fr, tir: tyres/truck_195_75R16C.tir, side: right}
  - {name: t_rl, type: tyre, wheel: rad_rl, tir: tyres/truck_195_75R16C.tir, side: left}
  - {name: t_rr, type: tyre, wheel: rad_rr, tir: tyres/truck_195_75R16C.tir, side: right}
  - {name: m_rl, type: wheel_torque, wheel: rad_rl, input: torque_rear_left}
  - {name: m_rr, type: wheel_torque, wheel: rad_rr, input: torque_rear_right}
  - {name: b_fl, type: wheel_torque, wheel: rad_fl, input: bremse_fl}
  - {name: b_fr, type: wheel_torque, wheel: rad_fr, input: bremse_fr}
  - {name: b_rl, type: wheel_torque, wheel: rad_rl, input: bremse_rl}
  - {name: b_rr, type: wheel_torque, wheel: rad_rr, input: bremse_rr}
vehicle:
  drive: [torque_rear_left, torque_rear_right]
  brakes: {bremse_fl: rad_fl, bremse_fr: rad_fr, bremse_rl: rad_rl, bremse_rr: rad_rr}
"#;

#[test]
fn a_prismatic_suspension_has_its_travel_in_the_csv() {
    let model = load(PRISMATIC_CAR, "prismatic_car.yaml").unwrap_or_else(|e| panic!("{e}"));
    let mut brake = Brake::new(60.0 / 3.6, 5.0, None).unwrap();
    brake.max_duration = 2.0;
    let dir = scratch("prismatic");
    let csv = dir.join("run.csv");
    let mut sink = CsvSink::create(&csv).unwrap();
    let r = run_streaming(
        &model,
        &Maneuver::Brake(brake),
        |t, q, qd, inputs| {
            GenericSimulation::new(model.clone(), t, q, qd, inputs)
                .map(|s| Box::new(s) as Box<dyn Dynamics>)
        },
        &mut sink,
    )
    .unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    for column in [
        "s_fl [m]",
        "s_fr [m]",
        "s_rl [m]",
        "s_rr [m]",
        "torque_rear_left [N m]",
        "bremse_fl [N m]",
        "bremse_rr [N m]",
    ] {
        assert!(header.contains(column), "{column} missing from {header}");
    }
    // the corners settle under the weight (the springs have no preload: the hubs are pushed
    // up, q > 0 along the slides' +z, by some 0.1 m) and the body dives when braking: the
    // front corners compress further, the rear extend
    let (front, rear) = (r.column("s_fl").unwrap(), r.column("s_rl").unwrap());
    let n = front.len() - 1;
    assert!(
        front[0] > 0.05 && rear[0] > 0.05,
        "{} {}",
        front[0],
        rear[0]
    );
    assert!(
        front[n] > front[0] + 1e-3,
        "front {} -> {}",
        front[0],
        front[n]
    );
    assert!(rear[n] < rear[0] - 1e-3, "rear {} -> {}", rear[0], rear[n]);
    // straight-line braking of a symmetric car: left and right travel alike (to the mirror
    // tyres' rounding)
    let right = r.column("s_fr").unwrap();
    let asymmetry = front
        .iter()
        .zip(right)
        .fold(0.0_f64, |m, (l, r)| m.max((l - r).abs()));
    assert!(asymmetry < 1e-9, "{asymmetry:e}");

    // steering is neither declared nor named by the convention
    let e = run(
        &model,
        &Maneuver::StepSteer(StepSteer::new(10.0, 0.1, 1.0).unwrap()),
    )
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "step-steer needs the vehicle's steering input (role `steering`): declare it in the \
         model file as `vehicle: {steering: {input: <input>}}`, or name the input \
         `steering_wheel_angle`"
    );
}

/// A run's CSV replays the run: brake on the truck (written at every step), then `replay` of
/// that CSV from the same speed.
///
/// Tolerance: none. The replay settles at the same speed with the same (zero) inputs, so it
/// starts from the same state; at every step time the file's rows hold the inputs the run was
/// driven with, printed in shortest round-trip form (`{:?}`), and the replay samples them at
/// the very times of the rows (the integrator's same accumulated `t`), so each input value is
/// the row's exactly (`w = 0`; at the end the last sample itself). The drive and brake torques
/// enter through their values only (the rate the replay's linear interpolation gives them is
/// read by no force law), so the same arithmetic runs and every channel is bit for bit the
/// same. A steering replay is not exact this way: a rheonomic knuckle reads the steering
/// rate and acceleration, which the file does not hold and the replay takes from the
/// segments' slopes.
#[test]
fn a_brake_runs_csv_replays_it_exactly() {
    let truck = load(&truck_text(), "truck.yaml").unwrap();
    let speed = 50.0 / 3.6;
    let mut brake = Brake::new(speed, 4.0, None).unwrap();
    brake.max_duration = 2.0;
    let dir = scratch("replay");
    let csv = dir.join("brake.csv");
    let mut sink = CsvSink::create(&csv).unwrap();
    let original = run_streaming(
        &truck,
        &Maneuver::Brake(brake),
        |t, q, qd, inputs| {
            GenericSimulation::new(truck.clone(), t, q, qd, inputs)
                .map(|s| Box::new(s) as Box<dyn Dynamics>)
        },
        &mut sink,
    )
    .unwrap();
    drop(sink);
    let names: Vec<&str> = truck.inputs.iter().map(|i| i.name.as_str()).collect();
    let outputs = output_channel_names(&truck);
    let outputs: Vec<&str> = outputs.iter().map(String::as_str).collect();
    let inputs = InputReplay::from_csv_with_outputs(&csv, &names, &outputs).unwrap();
    let replay = Maneuver::Replay(vdyn_maneuver::Replay { speed, inputs });
    let replayed = run(&truck, &replay).unwrap();
    assert_eq!(original.columns[0].len(), 2001);
    assert_same_run(&original, &replayed, str::to_string);
}

/// A steering run's CSV replays it exactly too: a rheonomic knuckle reads the steering rate
/// and acceleration besides its value, and the CSV holds them (`steering_wheel_angle_rate`,
/// `_accel`: the channels of every input that drives a signal), which the replay takes at
/// the rows in place of the segments' slope and 0. Without them the replay is off by the
/// slope's error (measured: 4e-3 of the peak yaw rate at 400 °/s).
#[test]
fn a_step_steers_csv_replays_it_exactly() {
    let truck = load(&truck_text(), "truck.yaml").unwrap();
    let speed = 60.0 / 3.6;
    let mut step = StepSteer::new(speed, 40f64.to_radians(), 400f64.to_radians()).unwrap();
    step.duration = 1.5;
    let csv = scratch("step-replay").join("step.csv");
    let mut sink = CsvSink::create(&csv).unwrap();
    let original = run_streaming(
        &truck,
        &Maneuver::StepSteer(step),
        |t, q, qd, inputs| {
            GenericSimulation::new(truck.clone(), t, q, qd, inputs)
                .map(|s| Box::new(s) as Box<dyn Dynamics>)
        },
        &mut sink,
    )
    .unwrap();
    drop(sink);
    let names: Vec<&str> = truck.inputs.iter().map(|i| i.name.as_str()).collect();
    let outputs = output_channel_names(&truck);
    let outputs: Vec<&str> = outputs.iter().map(String::as_str).collect();
    let inputs = InputReplay::from_csv_with_outputs(&csv, &names, &outputs).unwrap();
    let replayed = run(
        &truck,
        &Maneuver::Replay(vdyn_maneuver::Replay { speed, inputs }),
    )
    .unwrap();
    let accel = original.column("steering_wheel_angle_accel").unwrap();
    assert!(accel.iter().any(|a| a.abs() > 1.0), "the wheel accelerates");
    assert_same_run(&original, &replayed, str::to_string);
}
