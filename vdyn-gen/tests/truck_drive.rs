//! The truck on its tyres (tyre issue item 7): models/truck.yaml through the loader, run by the
//! generic solver. Static deflection by hand, standstill, straight running at 80 km/h and
//! mirrored steering.

use std::path::PathBuf;

use vdyn_formulation::model::Model;
use vdyn_formulation::{settle, step, Data, InputSample, SettleOptions, State};
use vdyn_gen::load_model;

const G: f64 = 9.81;
const TEST_MASS: f64 = 3267.0;
const WHEELBASE: f64 = 3.725;
const FRONT_AXLE_TO_COG: f64 = 1.162;
/// Tyre vertical stiffness of models/tyres/truck_195_75R16C.tir (linear: Q_FZ2 = 0).
const TYRE_STIFFNESS: f64 = 320_000.0;
const UNLOADED_RADIUS: f64 = 0.349;

fn truck() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/truck.yaml");
    load_model(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn coordinate(model: &Model, name: &str) -> usize {
    model
        .coordinate_index(name)
        .unwrap_or_else(|| panic!("no coordinate {name}"))
}

fn input(model: &Model, name: &str) -> usize {
    model
        .input_index(name)
        .unwrap_or_else(|| panic!("no input {name}"))
}

/// Chassis heave, roll, pitch and the suspension coordinates free; x, y, yaw and the spins
/// held (at rest the tyres' tangential forces are viscous: no static stiffness there).
fn settled(model: &Model, data: &mut Data, qd: &[f64], inputs: &[InputSample]) -> Vec<f64> {
    let nq = model.nq();
    let mut free = vec![false; nq];
    for name in [
        "z", "alpha", "beta", "zbar_fl", "zbar_fr", "zbar_ra", "alpha_ra",
    ] {
        free[coordinate(model, name)] = true;
    }
    let s = settle(
        model,
        data,
        &vec![0.0; nq],
        qd,
        inputs,
        &free,
        &SettleOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    s.q.as_slice().to_vec()
}

#[test]
fn settles_on_its_springs_and_tyres_as_computed_by_hand() {
    let model = truck();
    let mut data = Data::new(&model).unwrap();
    let inputs = vec![InputSample::default(); model.inputs.len()];
    let q = settled(&model, &mut data, &vec![0.0; model.nq()], &inputs);
    // By hand (models/README.md "Static loads"): front tyre 3267 x 9.81 x 2.563 / 3.725 / 2
    // = 11025.8 N, rear tyre 3267 x 9.81 x 1.162 / 3.725 / 4 = 2499.4 N; deflections
    // 11025.8 / 320000 = 34.456 mm and 2499.4 / 320000 = 7.811 mm. The spring tables carry
    // these loads at z̄ = 0 (front F(0) = 15992.6 N x 0.65 + 630.6 N unsprung weight = 11025.8
    // N; rear 7035.0 N + 302 kg x 9.81 = 9997.7 N), so z̄ = 0 and the wheel centres sit at
    // 0.349 - 0.034456 = 0.314544 m (front) and 0.349 - 0.007811 = 0.341189 m (rear), against
    // the chassis' design 0.3145 and 0.3412: the chassis rises 0.044 mm at the front axle and
    // sinks 0.011 mm at the rear.
    let front_load = TEST_MASS * G * (WHEELBASE - FRONT_AXLE_TO_COG) / WHEELBASE / 2.0;
    let rear_load = TEST_MASS * G * FRONT_AXLE_TO_COG / WHEELBASE / 4.0;
    let front_deflection = front_load / TYRE_STIFFNESS;
    let rear_deflection = rear_load / TYRE_STIFFNESS;
    let front_rise = (UNLOADED_RADIUS - front_deflection) - 0.3145;
    let rear_rise = (UNLOADED_RADIUS - rear_deflection) - 0.3412;
    for (i, slot) in data.tyres.iter().enumerate() {
        let expected = if i < 2 {
            front_deflection
        } else {
            rear_deflection
        };
        let o = &slot.output;
        println!(
            "{}: deflection {:.6} mm (hand {:.6} mm), Fz {:.3} N",
            model.forces[slot.force].name,
            o.penetration * 1e3,
            expected * 1e3,
            o.fz
        );
        assert!((o.penetration - expected).abs() < 1e-6, "{}", o.penetration);
    }
    let z = q[coordinate(&model, "z")];
    let pitch = q[coordinate(&model, "beta")];
    // chassis z at the front axle (the frame origin), and at the rear axle z - L·sin(β)
    let rear_height = z - WHEELBASE * pitch.sin();
    println!(
        "chassis: z {:.6} mm (hand {:.6}), at the rear axle {:.6} mm (hand {:.6}), zbar_fl {:.3e}, zbar_ra {:.3e}",
        z * 1e3,
        front_rise * 1e3,
        rear_height * 1e3,
        rear_rise * 1e3,
        q[coordinate(&model, "zbar_fl")],
        q[coordinate(&model, "zbar_ra")]
    );
    // The tyre deflections are statically determined (to 0.1 µm above). The heights differ
    // from the hand values by ~0.1 mm: the tyres' side forces at zero slip (ply steer and
    // conicity, Fy(α = 0) ≈ 0.022 Fz, mirrored left/right) push on the front track change
    // (−6.4 mm per 100 mm of travel) and move z̄_fl by ~0.13 mm. Required: within 1 mm.
    assert!((z - front_rise).abs() < 0.5e-3);
    assert!((rear_height - rear_rise).abs() < 0.5e-3);
    for name in ["zbar_fl", "zbar_fr", "zbar_ra"] {
        assert!(q[coordinate(&model, name)].abs() < 0.5e-3, "{name}");
    }
}

#[test]
fn stands_still_for_ten_seconds() {
    let model = truck();
    let mut data = Data::new(&model).unwrap();
    let nq = model.nq();
    let inputs = vec![InputSample::default(); model.inputs.len()];
    let q0 = settled(&model, &mut data, &vec![0.0; nq], &inputs);
    let mut state = State::initial(&model, &mut data, 0.0, &q0, &vec![0.0; nq], &inputs).unwrap();
    let (x, y, yaw) = (
        coordinate(&model, "x"),
        coordinate(&model, "y"),
        coordinate(&model, "gamma"),
    );
    let mut worst_iterations = 0;
    for _ in 0..10_000 {
        let report = step(&model, &mut data, &mut state, &inputs).unwrap();
        assert!(report.converged);
        worst_iterations = worst_iterations.max(report.iterations);
    }
    let drift = (state.q[x] - q0[x]).hypot(state.q[y] - q0[y]);
    let moved = (0..nq)
        .map(|k| (state.q[k] - q0[k]).abs())
        .fold(0.0, f64::max);
    println!(
        "standstill 10 s: drift {drift:.3e} m, yaw {:.3e} rad, largest coordinate change {moved:.3e}, at most {worst_iterations} iterations",
        state.q[yaw]
    );
    assert!(state.q.iter().all(|v| v.is_finite()));
    assert!(drift < 1e-3);
    assert!(moved < 1e-3);
}

/// Forward speed of the chassis (its frame origin) along its own x axis, from q and q̇.
fn forward_speed(model: &Model, state: &State) -> f64 {
    let yaw = state.q[coordinate(model, "gamma")];
    let (vx, vy) = (
        state.qd[coordinate(model, "x")],
        state.qd[coordinate(model, "y")],
    );
    vx * yaw.cos() + vy * yaw.sin()
}

/// Runs the truck from a settled straight-ahead state at `speed` for `duration`, with a PI
/// controller on the rear drive torques holding the speed and the steering-wheel angle
/// `steer(t)` (value, rate, acceleration). Returns the states every 10 ms.
fn drive(
    model: &Model,
    speed: f64,
    duration: f64,
    steer: impl Fn(f64) -> InputSample,
) -> Vec<State> {
    let nq = model.nq();
    let mut data = Data::new(model).unwrap();
    let mut qd = vec![0.0; nq];
    qd[coordinate(model, "x")] = speed;
    // wheel spin at free rolling on the static loaded radii (κ = 0 at the contact point)
    let front_rl = UNLOADED_RADIUS - TEST_MASS * G * 2.563 / WHEELBASE / 2.0 / TYRE_STIFFNESS;
    let rear_rl = UNLOADED_RADIUS - TEST_MASS * G * 1.162 / WHEELBASE / 4.0 / TYRE_STIFFNESS;
    for (name, r) in [
        ("phi_fl", front_rl),
        ("phi_fr", front_rl),
        ("phi_rl", rear_rl),
        ("phi_rr", rear_rl),
    ] {
        qd[coordinate(model, name)] = speed / r;
    }
    let mut inputs = vec![InputSample::default(); model.inputs.len()];
    let q0 = settled(model, &mut data, &qd, &inputs);
    let mut state = State::initial(model, &mut data, 0.0, &q0, &qd, &inputs).unwrap();
    let (drive_rl, drive_rr) = (
        input(model, "drive_torque_rl"),
        input(model, "drive_torque_rr"),
    );
    let swa = input(model, "steering_wheel_angle");
    // feed-forward: rolling resistance 0.009 R0 m g + drag ½ ρ cd A v² on the rear radius
    let feed_forward =
        0.009 * UNLOADED_RADIUS * TEST_MASS * G + 0.5 * 1.204 * 0.7 * 3.8 * speed * speed * rear_rl;
    let (kp, ki) = (3000.0, 1500.0);
    let mut integral = 0.0;
    let dt = model.integrator.dt;
    let steps = (duration / dt).round() as usize;
    let mut states = Vec::new();
    for n in 0..steps {
        let error = speed - forward_speed(model, &state);
        integral += error * dt;
        let torque = 0.5 * (feed_forward + kp * error + ki * integral);
        inputs[drive_rl] = InputSample::constant(torque);
        inputs[drive_rr] = InputSample::constant(torque);
        inputs[swa] = steer(state.t + dt);
        let report = step(model, &mut data, &mut state, &inputs).unwrap_or_else(|e| panic!("{e}"));
        assert!(report.converged, "t = {}: {report:?}", state.t);
        if (n + 1) % 10 == 0 {
            states.push(state.clone());
        }
    }
    states
}

#[test]
fn straight_ahead_at_80_kmh_keeps_its_lane() {
    let model = truck();
    let speed = 80.0 / 3.6;
    let states = drive(&model, speed, 10.0, |_| InputSample::default());
    let y = coordinate(&model, "y");
    let lateral = states.iter().map(|s| s.q[y].abs()).fold(0.0, f64::max);
    let last = states.last().unwrap();
    let speed_error = forward_speed(&model, last) - speed;
    let distance = last.q[coordinate(&model, "x")];
    println!(
        "80 km/h, 10 s: largest |y| {lateral:.3e} m, distance {distance:.3} m, final speed error {speed_error:.3e} m/s"
    );
    assert!(lateral < 1e-3);
    assert!(speed_error.abs() < 0.05);
    assert!((distance - 10.0 * speed).abs() < 1.0);
}

#[test]
fn mirrored_steering_gives_mirrored_responses() {
    let model = truck();
    let speed = 60.0 / 3.6;
    // 1 rad steering-wheel amplitude at 0.5 Hz (about 2.9° of wheel steer)
    let sine = |sign: f64| {
        move |t: f64| {
            let w = std::f64::consts::PI;
            InputSample {
                value: sign * (w * t).sin(),
                rate: sign * w * (w * t).cos(),
                accel: -sign * w * w * (w * t).sin(),
            }
        }
    };
    let left = drive(&model, speed, 2.0, sine(1.0));
    let right = drive(&model, speed, 2.0, sine(-1.0));
    let c = |name: &str| coordinate(&model, name);
    let even = ["x", "z", "beta", "zbar_ra"];
    let odd = ["y", "alpha", "gamma", "alpha_ra"];
    let swapped = [
        ("zbar_fl", "zbar_fr"),
        ("phi_fl", "phi_fr"),
        ("phi_rl", "phi_rr"),
    ];
    let mut worst: f64 = 0.0;
    let mut largest_y: f64 = 0.0;
    for (a, b) in left.iter().zip(&right) {
        for name in even {
            worst = worst.max((a.q[c(name)] - b.q[c(name)]).abs());
        }
        for name in odd {
            worst = worst.max((a.q[c(name)] + b.q[c(name)]).abs());
        }
        for (l, r) in swapped {
            worst = worst.max((a.q[c(l)] - b.q[c(r)]).abs());
        }
        largest_y = largest_y.max(a.q[c("y")].abs());
    }
    println!("mirrored steering, 2 s: largest |y| {largest_y:.4} m, mirror error {worst:.3e}");
    assert!(
        largest_y > 0.05,
        "the steering should move the truck sideways"
    );
    assert!(worst < 1e-9);
}
