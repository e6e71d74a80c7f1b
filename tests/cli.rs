//! The `vdyn` command end to end: `eval` against hand-derived matrices, `sim` against closed-form
//! motions, input replay, and errors that name the file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

#[path = "support/data.rs"]
mod data;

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

/// `vdyn args...` writing into a pipe whose reader has already gone (a `| head` that has
/// exited): every write to standard output fails with a broken pipe.
fn vdyn_into_closed_pipe(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(args)
        .current_dir(repo())
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .expect("vdyn runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "vdyn failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

fn matrix(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

/// Reads a `vdyn sim` CSV: header and rows of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn eval_pendulum_matches_hand_derivation() {
    // models/pendulum.yaml: bob of 1 kg, COM 1 m below the hinge, Iyy = 0.004, hinge about y.
    // Rotating by θ about +y moves the bob to (−sin θ, 0, −cos θ): M = m l² + Iyy,
    // Q = −m g l sin θ (no velocity term for one revolute joint).
    let dir = scratch("pendulum");
    let theta: f64 = 0.7;
    let state = write(
        &dir,
        "s.json",
        &format!(r#"{{"t": 0.0, "q": [{theta}], "qd": [1.3], "inputs": {{}}}}"#),
    );
    let v = json(&vdyn(&["eval", "models/pendulum.yaml", "--state", &state]));
    assert_eq!(v["coordinates"], serde_json::json!(["theta"]));
    let m = matrix(&v["M"]);
    assert!((m[0][0] - 1.004).abs() < 1e-14, "M = {m:?}");
    let q = v["Q"][0].as_f64().unwrap();
    assert!((q + 9.81 * theta.sin()).abs() < 1e-12, "Q = {q}");
    assert_eq!(matrix(&v["K"]), vec![vec![0.0]]);
    assert_eq!(matrix(&v["C"]), vec![vec![0.0]]);
}

#[test]
fn eval_quarter_car_spring_and_damper_tangents() {
    // The suspension spring and damper act on z_wheel; the tyre point spring (vertical, below
    // the wheel centre) adds k_t to K of both coordinates, since its length changes with both.
    let dir = scratch("quarter");
    let state = write(&dir, "s.json", r#"{"q": [0.01, -0.02], "qd": [0.1, 0.2]}"#);
    let v = json(&vdyn(&[
        "eval",
        "models/quarter_car.yaml",
        "--state",
        &state,
    ]));
    let k = matrix(&v["K"]);
    let c = matrix(&v["C"]);
    let (ks, kt, cs) = (20000.0, 200000.0, 1500.0);
    let expected_k = [[kt, kt], [kt, ks + kt]];
    for i in 0..2 {
        for j in 0..2 {
            assert!((k[i][j] - expected_k[i][j]).abs() < 1e-6 * kt, "K = {k:?}");
        }
    }
    assert!(
        (c[1][1] - cs).abs() < 1e-9 && c[0][0].abs() < 1e-9,
        "C = {c:?}"
    );
    // Tyre: length s = 0.6 + 0.01 − 0.3 − 0.02 = 0.29 m, force k_t (s0 − s) pushing up.
    // Q_body = −(m_b + m_w) g + F_t (both masses ride on z_body);
    // Q_wheel = −m_w g − (F0 + k_s z_w) − c_s ż_w + F_t.
    let q: Vec<f64> = v["Q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let f_tyre = kt * (0.321582 - 0.29);
    let q_body = -440.0 * 9.81 + f_tyre;
    let q_wheel = -40.0 * 9.81 - (3924.0 + ks * -0.02) - cs * 0.2 + f_tyre;
    assert!(
        (q[0] - q_body).abs() < 1e-9 * f_tyre,
        "Q = {q:?}, expected {q_body}"
    );
    assert!(
        (q[1] - q_wheel).abs() < 1e-9 * f_tyre,
        "Q = {q:?}, expected {q_wheel}"
    );
}

#[test]
fn eval_rejects_wrong_state_sizes_and_unknown_inputs() {
    let dir = scratch("bad-state");
    let state = write(&dir, "s.json", r#"{"q": [0.0, 1.0], "qd": [0.0, 0.0]}"#);
    let out = vdyn(&["eval", "models/pendulum.yaml", "--state", &state]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("s.json") && err.contains("`q` has 2 values") && err.contains("theta"),
        "{err}"
    );

    let state = write(
        &dir,
        "i.json",
        r#"{"q": [0.0], "qd": [0.0], "inputs": {"throttle": 1}}"#,
    );
    let out = vdyn(&["eval", "models/pendulum.yaml", "--state", &state]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("`throttle` is not an input"),
        "{err}"
    );

    let state = write(&dir, "syntax.json", "{\"q\": [0.0,\n \"qd\": [0.0]}");
    let out = vdyn(&["eval", "models/pendulum.yaml", "--state", &state]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("syntax.json:2:"),
        "{err}"
    );
}

#[test]
fn eval_of_an_invalid_model_names_file_line_and_column() {
    let dir = scratch("bad-model");
    let model = write(
        &dir,
        "bad.yaml",
        "vdyn: 1\nname: bad\nbodies:\n  - {name: b, mass: -1.0, com: [0, 0, 0], inertia: [1, 1, 1, 0, 0, 0]}\n\
         joints:\n  - {name: j, type: revolute, parent: ground, child: b, axis: [0, 1, 0], coordinates: [q]}\n",
    );
    let state = write(&dir, "s.json", r#"{"q": [0.0], "qd": [0.0]}"#);
    let out = vdyn(&["eval", &model, "--state", &state]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("bad.yaml:4:"), "{err}");
    assert!(err.contains("mass"), "{err}");
}

#[test]
fn sim_writes_units_and_settles_the_quarter_car() {
    let dir = scratch("sim-quarter");
    let state = write(&dir, "s.json", r#"{"q": [0.05, 0.0], "qd": [0.0, 0.0]}"#);
    let out_csv = dir.join("run.csv");
    let out = vdyn(&[
        "sim",
        "models/quarter_car.yaml",
        "free",
        "--duration",
        "6",
        "--state",
        &state,
        "-o",
        out_csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = read_csv(&out_csv);
    assert_eq!(
        header,
        [
            "t [s]",
            "z_body [m]",
            "z_wheel [m]",
            "z_body_rate [m/s]",
            "z_wheel_rate [m/s]",
            "newton_iterations [-]"
        ]
    );
    assert_eq!(rows.len(), 6001);
    assert!((rows[6000][0] - 6.0).abs() < 1e-12);
    // Released 5 cm above equilibrium, the damped quarter car returns to q = 0 (the model is
    // in static equilibrium there) within 0.1 mm after 6 s.
    let last = &rows[6000];
    assert!(last[1].abs() < 1e-4 && last[2].abs() < 1e-4, "{last:?}");
    assert!(rows[1..].iter().all(|r| r[5] >= 1.0 && r[5] <= 4.0));
    let summary = String::from_utf8_lossy(&out.stderr);
    assert!(summary.contains("Newton iterations per step"), "{summary}");
}

/// `--output-rate` keeps the rows nearest each 1/rate and always the last: the free run's
/// rows are the same numbers as every-step rows, one in ten at 100 Hz, plus the end at
/// 1.2345 s (not a multiple of 10 ms); a rate that is not positive is refused.
#[test]
fn sim_output_rate_decimates_rows_and_keeps_the_last() {
    let dir = scratch("output-rate");
    let state = write(&dir, "s.json", r#"{"q": [0.05, 0.0], "qd": [0.0, 0.0]}"#);
    let run = |extra: &[&str], name: &str| {
        let csv = dir.join(name);
        let mut args = vec![
            "sim",
            "models/quarter_car.yaml",
            "free",
            "--duration",
            "1.2345",
            "--state",
            &state,
            "-o",
            csv.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let out = vdyn(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        read_csv(&csv).1
    };
    let every = run(&[], "every.csv");
    let decimated = run(&["--output-rate", "100"], "decimated.csv");
    assert_eq!(every.len(), 1236);
    assert_eq!(decimated.len(), 125);
    for (k, row) in decimated[..124].iter().enumerate() {
        assert_eq!(row, &every[10 * k], "row {k}");
    }
    assert_eq!(decimated.last(), every.last());
    let out = vdyn(&[
        "sim",
        "models/quarter_car.yaml",
        "free",
        "--duration",
        "1",
        "--output-rate",
        "0",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--output-rate"));
}

#[test]
fn sim_replays_inputs_into_a_wheel_torque() {
    // A wheel (Iyy = 2) on a revolute joint from the ground, driven by a replayed torque
    // T(t) = 4 t: ω(t) = ∫ T/I = t², exactly integrated by the trapezoidal rule.
    let dir = scratch("sim-replay");
    let model = write(
        &dir,
        "wheel.yaml",
        "vdyn: 1\nname: wheel\ngravity: [0, 0, -9.81]\ninputs:\n  - {name: torque, unit: N m}\n\
         bodies:\n  - {name: wheel, mass: 30.0, com: [0, 0, 0], inertia: [1.2, 2.0, 1.2, 0, 0, 0]}\n\
         joints:\n  - {name: spin, type: revolute, parent: ground, child: wheel, axis: [0, 1, 0], coordinates: [phi]}\n\
         forces:\n  - {name: drive, type: wheel_torque, wheel: wheel, input: torque}\n",
    );
    let inputs = write(&dir, "inputs.csv", "t,torque [N m]\n0,0\n10,40\n");
    let out_csv = dir.join("run.csv");
    let out = vdyn(&[
        "sim",
        &model,
        "free",
        "--duration",
        "2",
        "--inputs",
        &inputs,
        "-o",
        out_csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = read_csv(&out_csv);
    assert_eq!(header[1], "phi [rad]");
    assert_eq!(header[2], "phi_rate [rad/s]");
    for r in rows.iter().step_by(250) {
        let t = r[0];
        assert!((r[2] - t * t).abs() < 1e-9, "t = {t}: ω = {}", r[2]);
    }

    let bad = write(&dir, "bad.csv", "t,torq\n0,0\n1,1\n");
    let out = vdyn(&["sim", &model, "free", "--duration", "1", "--inputs", &bad]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("bad.csv:1") && err.contains("`torq`"),
        "{err}"
    );
}

#[test]
fn sim_reports_a_diverging_model_instead_of_writing_nans() {
    // A spring of absurd stiffness with a large step: the Newton iteration blows up; vdyn says
    // which step failed and exits non-zero.
    let dir = scratch("sim-diverge");
    let model = write(
        &dir,
        "stiff.yaml",
        "vdyn: 1\nname: stiff\nintegrator: {dt: 10.0, max_iterations: 50, tolerance: 1.0e-12}\n\
         bodies:\n  - {name: b, mass: 1.0, com: [0, 0, -1], inertia: [0.1, 0.1, 0.1, 0, 0, 0]}\n\
         joints:\n  - {name: j, type: revolute, parent: ground, child: b, axis: [0, 1, 0], coordinates: [q]}\n\
         forces:\n  - {name: s, type: point_spring_damper, a: {body: ground, point: [3, 0, 0]},\n     \
         b: {body: b, point: [0, 0, -1]}, stiffness: 1.0e30, free_length: 0.1}\n",
    );
    let out_csv = dir.join("run.csv");
    let out = vdyn(&[
        "sim",
        &model,
        "free",
        "--duration",
        "100",
        "-o",
        out_csv.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(err.contains("step 1 "), "{err}");
    let text = std::fs::read_to_string(&out_csv).unwrap();
    assert!(!text.to_lowercase().contains("nan"), "{text}");
}

#[test]
fn output_into_a_closed_pipe_ends_quietly() {
    let dir = scratch("closed-pipe");
    let state = write(
        &dir,
        "s.json",
        r#"{"t": 0, "q": [0.5], "qd": [0], "inputs": {}}"#,
    );
    let slips = write(
        &dir,
        "slips.csv",
        "Fz,kappa,alpha,gamma,phit,Vx\n4000,0.05,0.02,0,0,16.7\n5000,0.1,0,0,0,16.7\n",
    );
    let tir = data::data_path("tyres/MagicFormula61_Parameters.tir");
    let runs: [Vec<&str>; 5] = [
        vec!["eval", "models/pendulum.yaml", "--state", &state],
        vec!["sim", "models/pendulum.yaml", "free", "--duration", "2"],
        vec!["tyre", tir.to_str().unwrap(), "--input", &slips],
        vec!["bench", "models/pendulum.yaml", "--steps", "50", "--json"],
        vec!["bench", "models/pendulum.yaml", "--steps", "50"],
    ];
    for args in &runs {
        let out = vdyn_into_closed_pipe(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe") && !err.contains("error"),
            "{args:?}: {err}"
        );
        assert!(out.status.success(), "{args:?}: {:?} {err}", out.status);
    }
}

#[test]
fn impossible_combinations_are_usage_errors_with_exit_status_2() {
    for args in [
        // a maneuver's option with another maneuver
        &[
            "sim",
            "models/truck.yaml",
            "coast-down",
            "--speed",
            "80",
            "--swa",
            "22",
        ][..],
        // inputs are replayed by `replay` and `free`, not by a step steer
        &[
            "sim",
            "models/truck.yaml",
            "step-steer",
            "--speed",
            "80",
            "--swa",
            "22",
            "--inputs",
            "in.csv",
        ][..],
        // a maneuver starts from its own settled state
        &[
            "sim",
            "models/truck.yaml",
            "ramp-steer",
            "--speed",
            "50",
            "--state",
            "s.json",
        ][..],
        // a required option missing
        &["sim", "models/truck.yaml", "step-steer", "--swa", "22"][..],
        &["sim", "models/pendulum.yaml", "free"][..],
        // no run at all
        &["sim", "models/pendulum.yaml"][..],
        // the old spelling
        &[
            "sim",
            "models/truck.yaml",
            "--maneuver",
            "step-steer",
            "--speed",
            "80",
        ][..],
    ] {
        let out = vdyn(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("Usage:"), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn every_maneuver_option_names_its_unit() {
    for (run, units) in [
        ("coast-down", &["km/h", "s"][..]),
        ("step-steer", &["km/h", "deg", "deg/s", "s"][..]),
        ("ramp-steer", &["km/h", "deg/s"][..]),
        ("sine-sweep", &["km/h", "deg", "Hz"][..]),
        ("j-turn", &["km/h", "deg", "deg/s", "s"][..]),
        ("sine-with-dwell", &["km/h", "deg", "Hz", "s"][..]),
        ("brake", &["km/h", "m/s²", "deg", "s"][..]),
        ("replay", &["km/h"][..]),
        ("free", &["s"][..]),
    ] {
        let out = vdyn(&["sim", "models/truck.yaml", run, "--help"]);
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{run}");
        for unit in units {
            assert!(
                help.contains(&format!(", {unit}")),
                "{run}: no {unit} in\n{help}"
            );
        }
    }
}
