//! No lost runs (issue 11 item 2), end to end on the `vdyn` binary: a `vdyn sim` run that
//! fails mid-way leaves the rows before the failing step in its CSV plus a final
//! `# stopped: <reason> at t = … s` comment line, writes the metrics JSON with the stop
//! reason, time and the failing step's diagnostics, and exits non-zero, on both solvers; a
//! finished run's CSV is exactly what the run's columns render to (the format before
//! streaming); our own readers take a file that ends with the comment line.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use vdyn_maneuver::{self as maneuver, Maneuver, StepSteer};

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
    let dir = std::env::temp_dir().join(format!("vdyn-stream-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

/// Recorded inputs that brake the front-left wheel with 1e30 N m from just after 0.1 s:
/// the first Newton correction of step 101 (t = 0.101 s at the truck's dt = 1 ms) is huge,
/// a divergence of the wheel's spin `phi_fl`.
fn write_brake_spike(dir: &Path) -> PathBuf {
    let path = dir.join("spike.csv");
    std::fs::write(
        &path,
        "t,brake_torque_fl [N m]\n0,0\n0.1,0\n0.1005,1e30\n0.3,1e30\n",
    )
    .unwrap();
    path
}

fn failing_replay_keeps_its_rows(solver: &str) {
    let dir = scratch(&format!("fail-{solver}"));
    let spike = write_brake_spike(&dir);
    let (csv_path, metrics_path) = (dir.join("run.csv"), dir.join("m.json"));
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "replay",
        "--inputs",
        path_str(&spike),
        "--speed",
        "30",
        "--solver",
        solver,
        "-o",
        path_str(&csv_path),
        "--metrics",
        path_str(&metrics_path),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success(),
        "{solver}: the run should fail: {err}"
    );
    assert!(err.contains("step 101"), "{solver}: {err}");

    let text = std::fs::read_to_string(&csv_path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // Header, the rows of t = 0 .. 0.100 s (101), the comment line.
    assert_eq!(lines.len(), 1 + 101 + 1, "{solver}: {} lines", lines.len());
    assert!(lines[0].starts_with("t [s],"), "{}", lines[0]);
    let last = lines[lines.len() - 1];
    assert!(
        last.starts_with("# stopped: step 101: Newton diverged")
            && last.ends_with(" at t = 0.101000 s"),
        "{solver}: {last}"
    );
    // A reader that skips `#` comments (pandas `comment='#'`) gets the 101 rows, in order.
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&csv_path)
        .unwrap();
    let t: Vec<f64> = reader
        .records()
        .map(|r| r.unwrap()[0].parse().unwrap())
        .collect();
    assert_eq!(t.len(), 101, "{solver}");
    for (k, tk) in t.iter().enumerate() {
        assert!(
            (tk - k as f64 * 1e-3).abs() < 1e-12,
            "{solver}: row {k}: t = {tk}"
        );
    }
    assert!(!text.to_lowercase().contains("nan"), "{solver}");

    let m = read_json(&metrics_path);
    assert_eq!(m["failed"], true, "{solver}: {m}");
    assert_eq!(m["solver"], solver, "{m}");
    assert_eq!(m["maneuver"], "replay", "{m}");
    assert_eq!(m["steps"], 100, "{solver}: {m}");
    assert!((m["t_stop"].as_f64().unwrap() - 0.101).abs() < 1e-12, "{m}");
    let reason = m["stop_reason"].as_str().unwrap();
    assert!(reason.starts_with("step 101: Newton diverged"), "{reason}");
    let d = &m["diagnostics"];
    assert_eq!(d["kind"], "diverged", "{solver}: {m}");
    assert_eq!(d["coordinate"], "phi_fl", "{solver}: {m}");
    assert!(d["iterations"].as_u64().is_some_and(|i| i >= 1), "{m}");
    assert!(
        d["residual_norm"].as_f64().is_some_and(|r| r > 1e10),
        "{solver}: {m}"
    );
}

#[test]
fn a_failing_replay_keeps_its_rows_on_the_generic_solver() {
    failing_replay_keeps_its_rows("generic");
}

#[test]
fn a_failing_replay_keeps_its_rows_on_the_generated_solver() {
    failing_replay_keeps_its_rows("generated");
}

#[test]
fn a_failing_free_run_keeps_its_rows_and_says_why() {
    // A spring of absurd stiffness with a large step: the first Newton step blows up.
    let dir = scratch("free-fail");
    let model = dir.join("stiff.yaml");
    std::fs::write(
        &model,
        "vdyn: 1\nname: stiff\nintegrator: {dt: 10.0, max_iterations: 50, tolerance: 1.0e-12}\n\
         bodies:\n  - {name: b, mass: 1.0, com: [0, 0, -1], inertia: [0.1, 0.1, 0.1, 0, 0, 0]}\n\
         joints:\n  - {name: j, type: revolute, parent: ground, child: b, axis: [0, 1, 0], coordinates: [q]}\n\
         forces:\n  - {name: s, type: point_spring_damper, a: {body: ground, point: [3, 0, 0]},\n     \
         b: {body: b, point: [0, 0, -1]}, stiffness: 1.0e30, free_length: 0.1}\n",
    )
    .unwrap();
    let (csv_path, metrics_path) = (dir.join("run.csv"), dir.join("m.json"));
    let out = vdyn(&[
        "sim",
        path_str(&model),
        "free",
        "--duration",
        "100",
        "-o",
        path_str(&csv_path),
        "--metrics",
        path_str(&metrics_path),
    ]);
    assert!(!out.status.success());
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    assert_eq!(lines[1], "0.0,0.0,0.0,0", "{text}");
    assert!(
        lines[2].starts_with("# stopped: step 1: ") && lines[2].ends_with(" at t = 10.000000 s"),
        "{text}"
    );
    let m = read_json(&metrics_path);
    assert_eq!(
        (m["failed"].clone(), m["steps"].clone()),
        (true.into(), 0.into()),
        "{m}"
    );
    assert_eq!(m["t_stop"], 10.0, "{m}");
    let d = &m["diagnostics"];
    assert_eq!(d["coordinate"], "q", "{m}");
    assert!(d["residual_norm"].as_f64().is_some(), "{m}");
    assert!(d["iterations"].as_u64().is_some(), "{m}");

    // A finished free run has no comment line and says so in its metrics.
    let out = vdyn(&[
        "sim",
        "models/pendulum.yaml",
        "free",
        "--duration",
        "0.01",
        "-o",
        path_str(&csv_path),
        "--metrics",
        path_str(&metrics_path),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!std::fs::read_to_string(&csv_path).unwrap().contains('#'));
    assert_eq!(read_json(&metrics_path)["failed"], false);
}

#[test]
fn a_finished_maneuver_csv_is_its_columns_as_before_and_readers_skip_the_comment() {
    let dir = scratch("finished");
    let csv_path = dir.join("step.csv");
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "step-steer",
        "--speed",
        "80",
        "--swa",
        "22",
        "--duration",
        "3",
        "--solver",
        "generic",
        "-o",
        path_str(&csv_path),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let streamed = std::fs::read(&csv_path).unwrap();

    // The CSV as `vdyn sim` wrote it before streaming: the run's columns rendered at the end.
    let model = vdyn_model::load_model(&repo().join("models/truck.yaml")).unwrap();
    // As the CLI converts its options: km/h times 1/3.6, degrees times π/180.
    let deg = std::f64::consts::PI / 180.0;
    let mut step = StepSteer::new(80.0 * (1.0 / 3.6), 22.0 * deg, 400.0 * deg).unwrap();
    step.duration = 3.0;
    let run = maneuver::run(&model, &Maneuver::StepSteer(step)).unwrap();
    let mut csv = csv::Writer::from_writer(Vec::new());
    csv.write_record(run.channels.iter().map(|c| c.header()))
        .unwrap();
    for i in 0..run.columns[0].len() {
        csv.write_record(run.columns.iter().map(|c| format!("{:?}", c[i])))
            .unwrap();
    }
    let before = csv.into_inner().unwrap();
    assert!(streamed == before, "the finished run's CSV changed");

    // `replay --inputs` and `--compare` take files that end with the stop comment (a failed
    // run's CSV is a measurement like any other).
    let inputs = dir.join("inputs.csv");
    std::fs::write(
        &inputs,
        "t,steering_wheel_angle [rad]\n0,0\n0.05,0.01\n# stopped: step 51: Newton diverged at t = 0.051000 s\n",
    )
    .unwrap();
    let mut measured = String::from_utf8(before).unwrap();
    measured.push_str("# stopped: step 101: Newton diverged at t = 0.101000 s\n");
    let measured_path = dir.join("measured.csv");
    std::fs::write(&measured_path, measured).unwrap();
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "replay",
        "--inputs",
        path_str(&inputs),
        "--speed",
        "80",
        "--solver",
        "generic",
        "--compare",
        path_str(&measured_path),
        "-o",
        path_str(&dir.join("replay.csv")),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("yaw_rate"));
}
