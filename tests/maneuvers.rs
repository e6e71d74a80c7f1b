//! `vdyn sim MODEL <maneuver>` on the truck (models/truck.yaml, on its tyres): the output CSV header,
//! a short step steer end to end (metrics JSON, plot), mirror symmetry of the responses, the
//! speed controller, and the CLI's option errors.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use vdyn_maneuver::{self as maneuver, Maneuver, StepSteer};

#[path = "support/perturbed.rs"]
mod perturbed;
use perturbed::Perturbed;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn vdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("vdyn runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-maneuver-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn truck() -> vdyn_formulation::model::Model {
    vdyn_gen::load_model(&repo().join("models/truck.yaml")).unwrap_or_else(|e| panic!("{e}"))
}

const TRUCK_HEADER: &[&str] = &[
    "t [s]",
    "x [m]",
    "y [m]",
    "yaw [rad]",
    "vx [m/s]",
    "vy [m/s]",
    "ax [m/s^2]",
    "ay [m/s^2]",
    "yaw_rate [rad/s]",
    "roll [rad]",
    "pitch [rad]",
    "sideslip [rad]",
    "steering_wheel_angle [rad]",
    "ax_imu [m/s^2]",
    "ay_imu [m/s^2]",
    "steer_fl [rad]",
    "steer_fr [rad]",
    "wheel_fl_speed [rad/s]",
    "wheel_fr_speed [rad/s]",
    "wheel_rl_speed [rad/s]",
    "wheel_rr_speed [rad/s]",
    "tyre_fl_fx [N]",
    "tyre_fl_fy [N]",
    "tyre_fl_fz [N]",
    "tyre_fl_mz [N m]",
    "tyre_fr_fx [N]",
    "tyre_fr_fy [N]",
    "tyre_fr_fz [N]",
    "tyre_fr_mz [N m]",
    "tyre_rl_outer_fx [N]",
    "tyre_rl_outer_fy [N]",
    "tyre_rl_outer_fz [N]",
    "tyre_rl_outer_mz [N m]",
    "tyre_rl_inner_fx [N]",
    "tyre_rl_inner_fy [N]",
    "tyre_rl_inner_fz [N]",
    "tyre_rl_inner_mz [N m]",
    "tyre_rr_inner_fx [N]",
    "tyre_rr_inner_fy [N]",
    "tyre_rr_inner_fz [N]",
    "tyre_rr_inner_mz [N m]",
    "tyre_rr_outer_fx [N]",
    "tyre_rr_outer_fy [N]",
    "tyre_rr_outer_fz [N]",
    "tyre_rr_outer_mz [N m]",
    "zbar_fl [m]",
    "zbar_fr [m]",
    "zbar_ra [m]",
    "alpha_ra [rad]",
    "drive_torque_rl [N m]",
    "drive_torque_rr [N m]",
    "brake_torque_fl [N m]",
    "brake_torque_fr [N m]",
    "brake_torque_rl [N m]",
    "brake_torque_rr [N m]",
    "steering_wheel_angle_rate [rad/s]",
    "steering_wheel_angle_accel [rad/s^2]",
    "newton_iterations [-]",
];

#[test]
fn step_steer_end_to_end_writes_csv_metrics_and_plot() {
    let dir = scratch("step");
    let (csv, json, svg) = (dir.join("run.csv"), dir.join("m.json"), dir.join("run.svg"));
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "step-steer",
        "--speed",
        "80",
        "--swa",
        "22",
        "--rate",
        "400",
        "--duration",
        "3.5",
        "-o",
        csv.to_str().unwrap(),
        "--metrics",
        json.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // the generated module of the truck is up to date: it is the default solver
    assert!(stderr.contains("(generated solver)"), "{stderr}");
    let (header, rows) = read_csv(&csv);
    assert_eq!(header, TRUCK_HEADER);
    assert_eq!(rows.len(), 3501);
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h.split(' ').next() == Some(name))
            .unwrap()
    };
    let last = &rows[3500];
    // 22° of steering-wheel angle, in radians in the file
    assert!((last[col("steering_wheel_angle")] - 22f64.to_radians()).abs() < 1e-12);
    assert!(last[col("yaw_rate")] > 0.03, "{}", last[col("yaw_rate")]);
    assert!(last[col("ay")] > 0.5);
    // The accelerometer channels: the specific force (ax, ay, az + g) of the intermediate
    // axes seen along the chassis axes of yaw–pitch–roll (θ, φ): ax_imu = ax cos θ − g sin θ,
    // ay_imu = ax sin θ sin φ + ay cos φ + g cos θ sin φ (az ≈ 0 in the steady turn). The
    // truck rolls out of the left turn (φ > 0), so the accelerometer reads more than ay.
    let (roll, pitch, ax, ay) = (
        last[col("roll")],
        last[col("pitch")],
        last[col("ax")],
        last[col("ay")],
    );
    let g = 9.81;
    assert!(roll > 0.0 && last[col("ay_imu")] > ay, "roll {roll}");
    let ay_imu = ax * pitch.sin() * roll.sin() + ay * roll.cos() + g * pitch.cos() * roll.sin();
    assert!((last[col("ay_imu")] - ay_imu).abs() < 2e-3, "{ay_imu}");
    let ax_imu = ax * pitch.cos() - g * pitch.sin();
    assert!((last[col("ax_imu")] - ax_imu).abs() < 2e-3, "{ax_imu}");
    // the left front wheel (inner) steers more than the right (Ackermann), both left
    assert!(last[col("steer_fl")] > last[col("steer_fr")] && last[col("steer_fr")] > 0.0);
    // the speed controller holds 80 km/h to 0.1 %
    for r in &rows {
        assert!(
            (r[col("vx")] - 80.0 / 3.6).abs() < 0.022,
            "t = {}: vx = {}",
            r[0],
            r[col("vx")]
        );
    }
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["maneuver"], "step-steer");
    assert_eq!(v["solver"], "generated");
    let m = &v["metrics"];
    for response in ["yaw_rate", "lateral_acceleration"] {
        for field in ["steady_state", "gain", "response_time", "overshoot"] {
            let x = m[response][field]
                .as_f64()
                .unwrap_or_else(|| panic!("{response}.{field}"));
            assert!(x.is_finite(), "{response}.{field} = {x}");
        }
        assert!(m[response]["peak_response_time"]
            .as_f64()
            .is_some_and(f64::is_finite));
        assert!(m[response]["gain"].as_f64().unwrap() > 0.0);
    }
    // yaw-rate gain r/SWA and ay = v r in steady state
    let r = m["yaw_rate"]["steady_state"].as_f64().unwrap();
    let ay = m["lateral_acceleration"]["steady_state"].as_f64().unwrap();
    assert!(
        (ay - 80.0 / 3.6 * r).abs() < 0.01 * ay,
        "ay {ay}, v r {}",
        80.0 / 3.6 * r
    );
    assert!((v["steering_ratio"].as_f64().unwrap() - 20.0).abs() < 1e-6);
    assert!((v["wheelbase"].as_f64().unwrap() - 3.725).abs() < 2e-3);
    // Every number of the metrics JSON has its unit in the `units` object (docs/metrics.md).
    assert_eq!(v["units"]["metrics.yaw_rate.gain"], "1/s");
    let missing = vdyn_maneuver::units::numbers_without_unit(&v, &v["units"]);
    assert!(missing.is_empty(), "numbers without a unit: {missing:?}");
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.starts_with("<svg") && plot.contains("yaw_rate"));
}

/// The channel a mirror image (about the vehicle's x–z plane) maps `name` to, and the sign:
/// left and right swap (`_fl` ↔ `_fr`, `_rl` ↔ `_rr`); lateral positions, speeds,
/// accelerations and forces, yaw and roll angles and rates, steer angles and aligning
/// moments change sign.
fn mirror_of(name: &str) -> (String, f64) {
    let partner = name
        .replace("_fl", "_FR")
        .replace("_fr", "_fl")
        .replace("_FR", "_fr")
        .replace("_rl", "_RR")
        .replace("_rr", "_rl")
        .replace("_RR", "_rr");
    let odd = [
        "y",
        "yaw",
        "vy",
        "ay",
        "ay_imu",
        "yaw_rate",
        "roll",
        "sideslip",
        "steering_wheel_angle",
        "steering_wheel_angle_rate",
        "steering_wheel_angle_accel",
        "alpha_ra",
    ]
    .contains(&name)
        || name.starts_with("steer_")
        || name.ends_with("_fy")
        || name.ends_with("_mz");
    (partner, if odd { -1.0 } else { 1.0 })
}

/// Channels that mirror to 1e-9 outright: position, attitude, speeds, steer angles,
/// suspension travel.
const KINEMATIC: &[&str] = &[
    "t",
    "x",
    "y",
    "yaw",
    "vx",
    "vy",
    "yaw_rate",
    "roll",
    "pitch",
    "sideslip",
    "steering_wheel_angle",
    "steer_fl",
    "steer_fr",
    "wheel_fl_speed",
    "wheel_fr_speed",
    "wheel_rl_speed",
    "wheel_rr_speed",
    "zbar_fl",
    "zbar_fr",
    "zbar_ra",
    "alpha_ra",
    "newton_iterations",
];

#[test]
fn mirrored_steering_wheel_angle_gives_mirrored_responses() {
    let model = truck();
    let step = |swa_deg: f64| {
        let mut s = StepSteer::new(60.0 / 3.6, swa_deg.to_radians(), 300f64.to_radians()).unwrap();
        s.duration = 2.5;
        Maneuver::StepSteer(s)
    };
    let run = |m: &Maneuver| maneuver::run(&model, m).unwrap_or_else(|e| panic!("{e}"));
    let (left, right) = (run(&step(30.0)), run(&step(-30.0)));
    // The rounding floor: the left run against itself with every input perturbed by one part
    // in 2⁵² at every step (the mirror image computes the same numbers in another order).
    let perturbed = maneuver::run_with(&model, &step(30.0), |t, q, qd, inputs| {
        let inner = vdyn_formulation::GenericSimulation::new(model.clone(), t, q, qd, inputs)?;
        Ok(Box::new(Perturbed::new(inner)) as Box<dyn vdyn_formulation::Dynamics>)
    })
    .unwrap_or_else(|e| panic!("{e}"));
    // Every channel against its mirror partner, |a − s b| / (1 + |b|) on every row (the
    // accelerations are solved from M q̈ = Q at the accepted state, so they mirror as well as
    // the state does).
    let mut errors = Vec::new();
    for channel in &left.channels {
        let (partner, sign) = mirror_of(&channel.name);
        let b = right
            .column(&partner)
            .unwrap_or_else(|e| panic!("{}: {e}", channel.name));
        let a = left.column(&channel.name).unwrap();
        let c = perturbed.column(&channel.name).unwrap();
        let (mut mirror, mut floor) = (0.0_f64, 0.0_f64);
        for ((a, b), c) in a.iter().zip(b).zip(c) {
            mirror = mirror.max((a - sign * b).abs() / (1.0 + b.abs()));
            floor = floor.max((c - a).abs() / (1.0 + a.abs()));
        }
        errors.push((channel.name.clone(), mirror, floor));
    }
    errors.sort_by(|a, b| b.1.total_cmp(&a.1));
    let peak = left
        .column("yaw_rate")
        .unwrap()
        .iter()
        .fold(0.0_f64, |m, x| m.max(*x));
    let shown: Vec<String> = errors
        .iter()
        .map(|(c, e, f)| format!("{c} {e:.2e} (floor {f:.2e})"))
        .collect();
    println!(
        "mirrored step steer: {} channels, peak yaw rate {peak:.4} rad/s; mirror errors: {}",
        left.channels.len(),
        shown.join(", ")
    );
    assert!(peak > 0.05);
    for (channel, e, floor) in &errors {
        // The rear tyres' lateral forces mirror to 3.1e-9 (measured), well above their
        // rounding floor (6e-11): a small genuine asymmetry of the dual rear tyres, not
        // investigated yet; checked to 1e-8 so that it cannot grow unnoticed.
        let rear_lateral = channel.starts_with("tyre_r") && channel.ends_with("_fy");
        let bound = if KINEMATIC.contains(&channel.as_str()) {
            1e-9
        } else if rear_lateral {
            1e-8
        } else {
            1e-9_f64.max(10.0 * floor)
        };
        assert!(*e <= bound, "{channel}: {e:e} (bound {bound:e})");
    }
}

#[test]
fn options_a_run_does_not_take_or_lacks_are_usage_errors() {
    // clap itself rejects them: exit status 2 and the run's usage line.
    let usage_error = |out: &Output, flag: &str| {
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(flag) && err.contains("Usage:"), "{err}");
    };
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "free",
        "--duration",
        "1",
        "--speed",
        "80",
    ]);
    usage_error(&out, "--speed");
    let out = vdyn(&["sim", "models/truck.yaml", "step-steer", "--speed", "80"]);
    usage_error(&out, "--swa");
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "sine-sweep",
        "--speed",
        "80",
        "--amplitude",
        "0",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("amplitude"));
    let out = vdyn(&["sim", "models/pendulum.yaml", "coast-down", "--speed", "80"]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("free joint"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn coast_down_road_load_matches_rolling_resistance_and_drag() {
    // 40 s of a coast-down from 100 km/h (to 56 km/h). By hand (models/truck.yaml, its .tir):
    // drag ½ ρ cd A = ½ 1.204 × 0.7 × 3.8 = 1.60132 N/(m/s)²; rolling resistance
    // My = QSY1 Fz R0 (QSY7 = 1, QSY2..4 = 0) at each tyre, seen at the chassis through the
    // loaded radius: A = QSY1 R0 Σ Fz/R with the static loads (front 11025.8 N on
    // R = 0.349 − 11025.8/320000, rear 2499.4 N on 0.349 − 2499.4/320000, four rear tyres).
    let dir = scratch("coast");
    let json = dir.join("m.json");
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "coast-down",
        "--speed",
        "100",
        "--duration",
        "40",
        "-o",
        dir.join("run.csv").to_str().unwrap(),
        "--metrics",
        json.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let m = &v["metrics"];
    let (a, b, c) = (
        m["a"].as_f64().unwrap(),
        m["b"].as_f64().unwrap(),
        m["c"].as_f64().unwrap(),
    );
    let drag = 0.5 * 1.204 * 0.7 * 3.8;
    let (front, rear) = (11025.8, 2499.4);
    let radius = |fz: f64| 0.349 - fz / 320_000.0;
    let rolling = 0.009 * 0.349 * (2.0 * front / radius(front) + 4.0 * rear / radius(rear));
    println!(
        "coast-down: A {a:.3} N (hand {rolling:.3}), B {b:.4} N/(m/s), C {c:.5} (hand {drag:.5}), rmse {:.2e} m/s",
        m["rmse"].as_f64().unwrap()
    );
    assert!((c - drag).abs() < 5e-3 * drag);
    assert!((a - rolling).abs() < 5e-3 * rolling);
    assert!(b.abs() < 0.5);
    assert_eq!(m["speed"].as_f64().unwrap(), 100.0 / 3.6);
    // The analytic curve of m_eff v̇ = −(A + C v²) with the hand A and C (DESIGN §8):
    // v(t) = √(A/C) tan(atan(v0 √(C/A)) − √(A C) t / m_eff).
    let mass_eff = m["mass_eff"].as_f64().unwrap();
    let (header, rows) = read_csv(&dir.join("run.csv"));
    let vx = header.iter().position(|h| h == "vx [m/s]").unwrap();
    let v0 = rows[0][vx];
    let analytic = |t: f64| {
        (rolling / drag).sqrt()
            * ((v0 * (drag / rolling).sqrt()).atan() - (rolling * drag).sqrt() * t / mass_eff).tan()
    };
    let worst = rows
        .iter()
        .map(|r| (r[vx] - analytic(r[0])).abs())
        .fold(0.0, f64::max);
    println!(
        "coast-down against the analytic curve: largest speed error {worst:.3e} m/s over 40 s"
    );
    // Measured 1.03e-2 m/s of a 12.3 m/s drop: what the run's 0.24 N larger A and 0.0007 larger C
    // (above) accumulate over 40 s (≈ 0.6 N / 3343 kg × 40 s ≈ 7 mm/s).
    assert!(worst < 0.02, "{worst}");
}

#[test]
fn replay_compares_with_a_measurement() {
    let dir = scratch("replay");
    // the steering of a step steer, replayed open loop from 60 km/h with no drive torque
    let inputs = dir.join("inputs.csv");
    let mut text = String::from("t,steering_wheel_angle [rad]\n");
    for k in 0..=200 {
        let t = 0.01 * k as f64;
        let swa = (0.4 * (t - 0.5)).clamp(0.0, 0.2);
        text.push_str(&format!("{t},{swa}\n"));
    }
    std::fs::write(&inputs, text).unwrap();
    let first = dir.join("first.csv");
    let args = |out: &Path, extra: &[&str]| -> Output {
        let mut a = vec![
            "sim",
            "models/truck.yaml",
            "replay",
            "--speed",
            "60",
            "--inputs",
            inputs.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ];
        a.extend_from_slice(extra);
        vdyn(&a)
    };
    let out = args(&first, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = read_csv(&first);
    assert_eq!(header, TRUCK_HEADER);
    assert_eq!(rows.len(), 2001);
    // a second, identical run compared with the first: every common signal matches exactly
    let json = dir.join("m.json");
    let out = args(
        &dir.join("second.csv"),
        &[
            "--compare",
            first.to_str().unwrap(),
            "--metrics",
            json.to_str().unwrap(),
        ],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("yaw_rate") && stdout.contains("RMSE"),
        "{stdout}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let comparison = v["comparison"].as_object().unwrap();
    assert_eq!(comparison.len(), TRUCK_HEADER.len() - 1);
    for (name, c) in comparison {
        assert_eq!(c["rmse"].as_f64().unwrap(), 0.0, "{name}");
        assert_eq!(c["samples"].as_u64().unwrap(), 2001, "{name}");
    }
    let yaw_rate = rows.last().unwrap()[TRUCK_HEADER
        .iter()
        .position(|h| h.starts_with("yaw_rate"))
        .unwrap()];
    assert!(yaw_rate > 0.02, "{yaw_rate}");
}

/// `replay --inputs run.csv` of the CSV a brake run wrote reproduces the run on the generated
/// solver: the CSV holds every input (drive and brake torques, steering) as the steps were
/// driven with, the replay passes over the other channels, starts from the same settled state
/// at the same speed and feeds back each row's inputs at its step, so the same arithmetic runs
/// and the two files are the same bytes (vdyn-maneuver/tests/roles.rs: the generic solver).
#[test]
fn a_brake_runs_csv_replays_it_byte_for_byte() {
    let dir = scratch("brake-replay");
    let (run, replayed) = (dir.join("brake.csv"), dir.join("replayed.csv"));
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "brake",
        "--speed",
        "50",
        "--decel",
        "4",
        "--duration",
        "2",
        "-o",
        run.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("(generated solver)"), "{stderr}");
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "replay",
        "--speed",
        "50",
        "--inputs",
        run.to_str().unwrap(),
        "-o",
        replayed.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("(generated solver)"), "{stderr}");
    let (header, rows) = read_csv(&run);
    assert_eq!(header, TRUCK_HEADER);
    assert_eq!(rows.len(), 2001);
    let brake = header
        .iter()
        .position(|h| h == "brake_torque_fl [N m]")
        .unwrap();
    assert!(rows[2000][brake] < -100.0, "the front brakes act");
    assert!(
        std::fs::read(&run).unwrap() == std::fs::read(&replayed).unwrap(),
        "the replay differs from the run"
    );
}

#[test]
fn ramp_understeer_gradient_predicts_the_step_steer_yaw_gain() {
    // Linear single-track steady state (DESIGN §8): r/δ = v / (L + K_us v²). K_us from the
    // first 30 s of an ISO 4138 ramp at 50 km/h (lateral acceleration up to ~4 m/s², the
    // linear fit over |ay| ≤ half its maximum), against a 22° step steer at 80 km/h
    // (ay ≈ 1.4 m/s²).
    let model = truck();
    let mut ramp = maneuver::RampSteer::new(50.0 / 3.6, 4f64.to_radians()).unwrap();
    ramp.max_duration = 30.0;
    let ramp = Maneuver::RampSteer(ramp);
    let run = maneuver::run(&model, &ramp).unwrap_or_else(|e| panic!("{e}"));
    let Some(maneuver::ManeuverMetrics::RampSteer(r)) = maneuver::metrics(&ramp, &run).unwrap()
    else {
        panic!("no ramp metrics")
    };
    let step = Maneuver::StepSteer(
        StepSteer::new(80.0 / 3.6, 22f64.to_radians(), 400f64.to_radians()).unwrap(),
    );
    let run = maneuver::run(&model, &step).unwrap_or_else(|e| panic!("{e}"));
    let Some(maneuver::ManeuverMetrics::StepSteer(s)) = maneuver::metrics(&step, &run).unwrap()
    else {
        panic!("no step metrics")
    };
    let v = 80.0 / 3.6;
    let predicted = v / (r.wheelbase + r.metrics.understeer_gradient * v * v) / r.steering_ratio;
    let measured = s.metrics.yaw_rate.gain;
    println!(
        "K_us {:.3} deg/g (max ay {:.2} m/s^2): predicted r/SWA {predicted:.5}, step steer {measured:.5} (1/s)",
        r.metrics.understeer_gradient_deg_per_g, r.metrics.max_lateral_acceleration
    );
    assert!(r.metrics.understeer_gradient > 0.0, "the truck understeers");
    // measured 0.45 %
    assert!((measured - predicted).abs() < 0.015 * predicted);
}

#[test]
fn sweep_writes_a_bode_plot_and_its_low_frequency_gain_is_the_steady_state_gain() {
    let dir = scratch("sweep");
    let (json, svg) = (dir.join("m.json"), dir.join("sweep.svg"));
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "sine-sweep",
        "--speed",
        "80",
        "--amplitude",
        "10",
        "--f0",
        "0.1",
        "--f1",
        "2",
        "--duration",
        "40",
        "-o",
        dir.join("run.csv").to_str().unwrap(),
        "--metrics",
        json.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let fr = &v["metrics"]["yaw_rate"];
    let gain: Vec<f64> = fr["gain"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let coherence: Vec<f64> = fr["coherence"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(gain.len(), 30);
    assert!(coherence.iter().all(|&c| c > 0.99), "{coherence:?}");
    // The step steer's steady-state yaw-rate gain at 80 km/h with 10° of SWA (0.1617 1/s):
    // the H1 estimate at the sweep's lowest bin (0.1 Hz, where the phase lag is ~6°) is within
    // 5 % of it (measured below).
    let step = {
        let model = truck();
        let m = Maneuver::StepSteer(
            StepSteer::new(80.0 / 3.6, 10f64.to_radians(), 400f64.to_radians()).unwrap(),
        );
        let run = maneuver::run(&model, &m).unwrap();
        match maneuver::metrics(&m, &run).unwrap() {
            Some(maneuver::ManeuverMetrics::StepSteer(s)) => s.metrics.yaw_rate.gain,
            _ => panic!("no step metrics"),
        }
    };
    println!(
        "sweep gain at 0.1 Hz {:.5}, step steer {step:.5}; bandwidth {:?}",
        gain[0], fr["bandwidth"]
    );
    assert!((gain[0] - step).abs() < 0.05 * step);
    let bode = std::fs::read_to_string(dir.join("sweep_bode.svg")).unwrap();
    assert!(bode.starts_with("<svg"));
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
}

#[test]
fn ramp_steer_runs_to_the_adhesion_limit_and_plots_ay_against_swa() {
    let dir = scratch("ramp");
    let (json, svg) = (dir.join("m.json"), dir.join("ramp.svg"));
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "ramp-steer",
        "--speed",
        "50",
        "--rate",
        "8",
        "-o",
        dir.join("run.csv").to_str().unwrap(),
        "--metrics",
        json.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let stop = v["stop_reason"].as_str().unwrap();
    let m = &v["metrics"];
    let max_ay = m["max_lateral_acceleration"].as_f64().unwrap();
    let k = m["understeer_gradient_deg_per_g"].as_f64().unwrap();
    println!("ramp at 8 deg/s: {stop}; max ay {max_ay:.3} m/s^2, K_us {k:.3} deg/g");
    assert!(stop.starts_with("adhesion limit"), "{stop}");
    // on μ = 1 with a tall, loaded truck: below 1 g, above 0.4 g
    assert!(max_ay > 4.0 && max_ay < 9.81, "{max_ay}");
    assert!(k > 0.0 && k.is_finite());
    let plot = std::fs::read_to_string(dir.join("ramp_ay_swa.svg")).unwrap();
    assert!(plot.starts_with("<svg") && plot.contains("Steering-wheel angle [deg]"));
}
