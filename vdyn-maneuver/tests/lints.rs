//! The run-time lints (DESIGN §7a, `vdyn_maneuver::lint`): a table left during a run is named
//! with the values reached against its range, a constant-speed maneuver whose speed is not
//! held is named with the error, a tyre loaded beyond its `.tir`'s FZMAX during a run is
//! named at its `tir:` key; all silent on short step steers of every bundled vehicle. Runs
//! are short (under 1.5 s of simulated time).

use std::path::{Path, PathBuf};

use vdyn_formulation::lint::LintName;
use vdyn_maneuver::{self as maneuver, Maneuver, StepSteer};
use vdyn_model::lint::{Lint, Linter};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../models")
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-run-lints-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    copy_dir(&models_dir(), &dir);
    dir
}

fn variant(dir: &Path, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(dir.join("truck.yaml")).unwrap();
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "`{from}` once");
        text = text.replace(from, to);
    }
    let path = dir.join("variant.yaml");
    std::fs::write(&path, text).unwrap();
    path
}

fn place_of(path: &Path, needle: &str) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    for (i, line) in text.lines().enumerate() {
        if let Some(c) = line.find(needle) {
            return format!("{}:{}:{}", path.display(), i + 1, c + 1);
        }
    }
    panic!("`{needle}` not in {}", path.display())
}

/// A step steer of `swa_deg` at `kmh`, steering at 0.1 s, `duration` s long, and its
/// run-time lints placed in the file.
fn step_steer_lints(path: &Path, kmh: f64, swa_deg: f64, duration: f64) -> Vec<Lint> {
    let model = vdyn_model::load_model(path).unwrap_or_else(|e| panic!("{e}"));
    let mut step = StepSteer::new(kmh / 3.6, swa_deg.to_radians(), 400f64.to_radians()).unwrap();
    step.t_start = 0.1;
    step.duration = duration;
    let maneuver = Maneuver::StepSteer(step);
    let run = maneuver::run(&model, &maneuver).unwrap_or_else(|e| panic!("{e}"));
    let linter = Linter::read(path).unwrap();
    linter.place(&maneuver::lint::run_findings(&model, &maneuver, &run))
}

fn of(lints: &[Lint], name: LintName) -> Vec<String> {
    lints
        .iter()
        .filter(|l| l.name == name)
        .map(|l| l.to_string())
        .collect()
}

#[test]
fn short_step_steers_of_every_bundled_vehicle_are_silent() {
    let mut runs = 0;
    for entry in std::fs::read_dir(models_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let model = vdyn_model::load_model(&path).unwrap_or_else(|e| panic!("{e}"));
        let Ok(vehicle) = maneuver::Vehicle::from_model(&model) else {
            continue;
        };
        if vehicle.require_steering("step-steer").is_err()
            || vehicle.require_drive("step-steer").is_err()
        {
            continue;
        }
        let lints = step_steer_lints(&path, 80.0, 22.0, 1.5);
        assert!(lints.is_empty(), "{}: {lints:#?}", path.display());
        runs += 1;
    }
    assert!(runs >= 1, "the truck at least");
}

#[test]
fn a_steering_gain_of_16_names_the_tables_left_and_the_range_reached() {
    let dir = scratch("gain");
    let path = variant(
        &dir,
        &[(
            "{name: steer_fl, from: steering_wheel_angle, table: tables/truck_steer_left.csv}",
            "{name: steer_fl, from: steering_wheel_angle, gain: 16}",
        )],
    );
    let lints = step_steer_lints(&path, 40.0, 4.0, 0.4);
    let tables = of(&lints, LintName::TableRange);
    let at = place_of(&path, "tables/truck_front_left.csv");
    let knuckle = tables
        .iter()
        .find(|l| l.contains("table of `susp_fl`"))
        .unwrap_or_else(|| panic!("{lints:#?}"));
    assert!(
        knuckle.starts_with(&format!("{at}: warning[table_range]: joints[1].table: ")),
        "{knuckle}"
    );
    // 16 × 4° = 1.117 rad of steer against the table's ±0.75.
    assert!(
        knuckle.contains("`steer_fl` reached")
            && knuckle.contains("1.117")
            && knuckle.contains("-0.750000 .. 0.750000"),
        "{knuckle}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_speed_not_held_is_named_with_the_maneuver_and_the_error() {
    let dir = scratch("speed");
    // Drag far beyond what the drive torque limit can balance at 80 km/h.
    let path = variant(&dir, &[("cd: 0.7, area: 3.8", "cd: 40.0, area: 3.8")]);
    let lints = step_steer_lints(&path, 80.0, 1.0, 1.2);
    let speed = of(&lints, LintName::SpeedNotHeld);
    assert_eq!(speed.len(), 1, "{lints:#?}");
    assert!(
        speed[0].contains("warning[speed_not_held]: step-steer: the speed was not held"),
        "{}",
        speed[0]
    );
    // Silenced for the file.
    let path = variant(
        &dir,
        &[
            ("cd: 0.7, area: 3.8", "cd: 40.0, area: 3.8"),
            (
                "road: {type: flat, mu: 1.0}",
                "road: {type: flat, mu: 1.0}\nlint: {allow: [speed_not_held]}",
            ),
        ],
    );
    assert!(of(
        &step_steer_lints(&path, 80.0, 1.0, 1.2),
        LintName::SpeedNotHeld
    )
    .is_empty());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_tyre_loaded_beyond_fzmax_during_a_run_is_named_at_its_tir_key() {
    let dir = scratch("fz");
    let tir = std::fs::read_to_string(dir.join("tyres/truck_195_75R16C.tir")).unwrap();
    let line = tir.lines().find(|l| l.starts_with("FZMAX")).unwrap();
    // Above the static 11026 N, below the outer front tyre's load in the turn.
    std::fs::write(
        dir.join("tyres/narrow.tir"),
        tir.replace(line, "FZMAX                    =    12000"),
    )
    .unwrap();
    let path = variant(
        &dir,
        &[(
            "{name: tyre_fr, type: tyre, wheel: wheel_fr, tir: tyres/truck_195_75R16C.tir, side: right}",
            "{name: tyre_fr, type: tyre, wheel: wheel_fr, tir: tyres/narrow.tir, side: right}",
        )],
    );
    let lints = step_steer_lints(&path, 80.0, 22.0, 1.2);
    let loads = of(&lints, LintName::TyreLoad);
    assert_eq!(loads.len(), 1, "{lints:#?}");
    let at = place_of(&path, "tyres/narrow.tir");
    assert!(
        loads[0].starts_with(&format!(
            "{at}: warning[tyre_load]: forces[14].tir: tyre `tyre_fr` during step-steer"
        )),
        "{}",
        loads[0]
    );
    assert!(loads[0].contains("FZMAX = 12000 N"), "{}", loads[0]);
    let _ = std::fs::remove_dir_all(dir);
}
