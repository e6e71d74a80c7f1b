//! The limits suite (issue 11 item 7), end to end on the `vdyn` binary, release mode: hard
//! maneuvers on the truck must run to their end (or, once vehicle events exist, to a named
//! event), never stop on a matrix failure, leave their rows on disk and no NaN in them. The
//! first case is the one that failed before issue 11: a step steer at 120 km/h with 270° at
//! the wheel, which stopped at 4.6 s with a singular mass matrix (the rear axle's macro-joint
//! table clamped: zero slopes, an empty column of `M`) and wrote no CSV.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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
    let dir = std::env::temp_dir().join(format!("vdyn-limits-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The CSV's header and rows (comment lines, `# stopped: …`, left out).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap_or_else(|e| panic!("{v:?}: {e}")))
                .collect()
        })
        .collect();
    (header, rows)
}

fn step_steer_120_kmh_270_deg(solver: &str) {
    let dir = scratch(solver);
    let csv = dir.join("run.csv");
    let metrics = dir.join("run.json");
    let out = vdyn(&[
        "sim",
        "models/truck.yaml",
        "step-steer",
        "--speed",
        "120",
        "--swa",
        "270",
        "--solver",
        solver,
        "-o",
        csv.to_str().unwrap(),
        "--metrics",
        metrics.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{solver}: {stderr}");
    assert!(!stderr.contains("singular"), "{solver}: {stderr}");

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert_eq!(json["failed"], false, "{json}");
    assert_eq!(json["unconverged_steps"], 0, "{json}");
    let t_stop = json["t_stop"].as_f64().unwrap();
    // The maneuver's own end (settle, steady run-in, the step and its response window).
    assert!(t_stop > 5.0, "t_stop {t_stop}");
    // The rear axle leaves its table: counted by name, and the step goes on linearly.
    let axle_exits = json["table_range_exits"]["axle_r"].as_u64().unwrap();
    assert!(axle_exits > 0, "{json}");
    // Some steps at the limit need substeps; each is reported.
    assert!(json["recovered_steps"].as_u64().unwrap() > 0, "{json}");
    assert!(stderr.contains("steps recovered by substeps"), "{stderr}");
    assert!(stderr.contains("axle_r: "), "{stderr}");

    let (header, rows) = read_csv(&csv);
    assert_eq!(header[0], "t [s]");
    assert!(
        rows.iter().flatten().all(|v| v.is_finite()),
        "{solver}: NaN in the CSV"
    );
    let last = rows.last().unwrap()[0];
    assert!(
        (last - t_stop).abs() < 1e-9,
        "last row {last}, t_stop {t_stop}"
    );
    // It is a limit maneuver indeed: the truck rolls far (a rollover event will stop it here
    // once vehicle events exist, issue 11 item 4).
    let roll = header.iter().position(|h| h == "roll [rad]").unwrap();
    let max_roll = rows.iter().map(|r| r[roll].abs()).fold(0.0, f64::max);
    assert!(max_roll > 0.3, "max |roll| {max_roll} rad");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn step_steer_120_kmh_270_deg_runs_to_its_end_generated() {
    step_steer_120_kmh_270_deg("generated");
}

#[test]
fn step_steer_120_kmh_270_deg_runs_to_its_end_generic() {
    step_steer_120_kmh_270_deg("generic");
}
