//! The limits suite (issue 11 item 7), end to end on the `vdyn` binary, release mode: hard
//! maneuvers on the truck must run to their end (or, once vehicle events exist, to a named
//! event), never stop on a matrix failure, leave their rows on disk and no NaN in them. The
//! first case is the one that failed before issue 11: a step steer at 120 km/h with 270° at
//! the wheel, which stopped at 4.6 s with a singular mass matrix (the rear axle's macro-joint
//! table clamped: zero slopes, an empty column of `M`) and wrote no CSV; it now rolls over
//! and stops at that event.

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

/// The truck at 120 km/h with 270° at the wheel rolls over (it lifts its front left tyre
/// first): by default the run stops at the rollover event, a successful run that ended early,
/// its rows up to the event on disk; with `--stop-on none` it goes on to the end of the
/// maneuver or to the Cardan singularity of the chassis angles, never to a matrix failure.
fn step_steer_120_kmh_270_deg(solver: &str, stop_on: Option<&str>) {
    let dir = scratch(&format!("{solver}-{}", stop_on.unwrap_or("default")));
    let csv = dir.join("run.csv");
    let metrics = dir.join("run.json");
    let mut args = vec![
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
    ];
    if let Some(s) = stop_on {
        args.extend(["--stop-on", s]);
    }
    let out = vdyn(&args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{solver}: {stderr}");
    assert!(!stderr.contains("singular matrix"), "{solver}: {stderr}");
    assert!(!stderr.contains("is singular"), "{solver}: {stderr}");

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&metrics).unwrap()).unwrap();
    assert_eq!(json["failed"], false, "{json}");
    assert_eq!(json["unconverged_steps"], 0, "{json}");
    let t_stop = json["t_stop"].as_f64().unwrap();
    let events = json["events"].as_array().expect("an events list");
    let first = |kind: &str| events.iter().find(|e| e["kind"] == kind);
    let lift_of = |tyre: &str| {
        events
            .iter()
            .find(|e| e["kind"] == "wheel_lift" && e["element"] == tyre)
            .and_then(|e| e["t_start"].as_f64())
            .unwrap_or_else(|| panic!("no wheel lift of {tyre}: {json}"))
    };
    let rollover = first("rollover").unwrap_or_else(|| panic!("no rollover: {json}"));
    let t_rollover = rollover["t_start"].as_f64().unwrap();
    // The inner (left) side of the left turn lifts, the rear axle's tyres first (its roll
    // stiffness is the larger), the front left last (at 4.40 s): the whole left side in the
    // air is the rollover, held up to 50 ms after the front left's load went to zero.
    let t_front = lift_of("tyre_fl");
    for rear in ["tyre_rl_outer", "tyre_rl_inner"] {
        assert!(lift_of(rear) < t_front, "{json}");
    }
    assert!(
        t_front < t_rollover && t_rollover <= t_front + 0.0515,
        "{json}"
    );
    assert!(
        stderr.contains("event wheel_lift of `tyre_fl` at t = "),
        "{stderr}"
    );
    assert!(stderr.contains("event rollover at t = "), "{stderr}");

    let text = std::fs::read_to_string(&csv).unwrap();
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
    let roll = header.iter().position(|h| h == "roll [rad]").unwrap();
    let max_roll = rows.iter().map(|r| r[roll].abs()).fold(0.0, f64::max);
    match stop_on {
        None => {
            // Stopped at the rollover, the run's last row is the event's state.
            assert_eq!(json["stopped_at_event"], "rollover", "{json}");
            assert!((t_stop - t_rollover).abs() < 1e-9, "{json}");
            let reason = json["stop_reason"].as_str().unwrap();
            assert!(reason.starts_with("rollover at t = "), "{reason}");
            assert!(
                text.lines()
                    .last()
                    .unwrap()
                    .starts_with("# stopped: rollover at t = "),
                "{}",
                text.lines().last().unwrap()
            );
            assert!(
                stderr.contains("stopped at the event: rollover"),
                "{stderr}"
            );
            assert!(reason.contains("every tyre of one side lifted"), "{reason}");
            // On two wheels, still far from the 45° of a rollover by roll angle.
            assert!(max_roll > 0.1, "max |roll| {max_roll} rad");
            assert!(max_roll < 45f64.to_radians(), "max |roll| {max_roll} rad");
        }
        Some(_) => {
            // Past the rollover: to the end of the maneuver, or to the singularity event.
            assert!(t_stop > t_rollover, "{json}");
            match json["stopped_at_event"].as_str() {
                None => assert!(!text.contains("# stopped"), "{solver}"),
                Some(kind) => {
                    assert_eq!(kind, "cardan_singularity", "{json}");
                    assert!(first("cardan_singularity").is_some(), "{json}");
                    assert!(
                        text.lines()
                            .last()
                            .unwrap()
                            .starts_with("# stopped: cardan_singularity at t = "),
                        "{solver}"
                    );
                }
            }
            // The truck goes over (|roll| far past 45°) and the step goes on: the rear axle
            // leaves its table, counted by name, and the table continues linearly; some steps
            // at the limit need substeps, each reported.
            assert!(max_roll > 60f64.to_radians(), "max |roll| {max_roll} rad");
            assert!(
                json["table_range_exits"]["axle_r"].as_u64().unwrap() > 0,
                "{json}"
            );
            assert!(json["recovered_steps"].as_u64().unwrap() > 0, "{json}");
            assert!(stderr.contains("steps recovered by substeps"), "{stderr}");
            assert!(stderr.contains("axle_r: "), "{stderr}");
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn step_steer_120_kmh_270_deg_stops_at_rollover_generated() {
    step_steer_120_kmh_270_deg("generated", None);
}

#[test]
fn step_steer_120_kmh_270_deg_stops_at_rollover_generic() {
    step_steer_120_kmh_270_deg("generic", None);
}

#[test]
fn step_steer_120_kmh_270_deg_without_stop_never_fails_generated() {
    step_steer_120_kmh_270_deg("generated", Some("none"));
}
