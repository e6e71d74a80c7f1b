//! The lints of a model file (DESIGN §7a): each fires on a variant of a bundled model made
//! to trigger it (one key changed, written with the models' tables and tyres into a temp
//! folder), names the line and column of that key, stays silent when allowed, and stays
//! silent on every bundled model (`models/*.yaml`, whatever the folder holds).

use std::path::{Path, PathBuf};

use vdyn_formulation::lint::LintName;
use vdyn_model::lint::{lint_model, LintReport, Linter};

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

/// A copy of models/ in a fresh temp folder (tables and tyres beside the YAML).
fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-lints-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    copy_dir(&models_dir(), &dir);
    dir
}

/// Writes `model`'s text with `from` replaced by `to` (exactly once) as `variant.yaml`.
fn variant(dir: &Path, model: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(dir.join(model)).unwrap();
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "`{from}` once in {model}");
        text = text.replace(from, to);
    }
    let path = dir.join("variant.yaml");
    std::fs::write(&path, text).unwrap();
    path
}

fn lint(path: &Path) -> LintReport {
    let model = vdyn_model::load_model(path).expect("the variant loads");
    let linter = Linter::read(path).expect("the variant lints");
    lint_model(&linter, &model, 0.0)
}

/// `path:line:column` of the first occurrence of `needle` in the file (1-based).
fn place_of(path: &Path, needle: &str) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    for (i, line) in text.lines().enumerate() {
        if let Some(c) = line.find(needle) {
            return format!("{}:{}:{}", path.display(), i + 1, c + 1);
        }
    }
    panic!("`{needle}` not in {}", path.display())
}

fn names(report: &LintReport) -> Vec<LintName> {
    report.lints.iter().map(|l| l.name).collect()
}

fn fired(report: &LintReport, name: LintName) -> Vec<String> {
    report
        .lints
        .iter()
        .filter(|l| l.name == name)
        .map(|l| l.to_string())
        .collect()
}

#[test]
fn every_bundled_model_is_silent_and_vehicles_report_their_settled_state() {
    let mut vehicles = 0;
    for entry in std::fs::read_dir(models_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let report = lint(&path);
        assert!(
            report.lints.is_empty(),
            "{}:\n{}",
            path.display(),
            report.text()
        );
        if let Some(settled) = &report.settled {
            let settled = settled.as_ref().expect("a bundled vehicle settles");
            vehicles += 1;
            assert!(!settled.ride_heights.is_empty() && !settled.wheel_loads.is_empty());
            let text = report.text();
            assert!(text.contains("settled ride heights") && text.contains("settled wheel loads"));
        }
    }
    assert!(vehicles >= 1, "the truck at least");
}

#[test]
fn degrees_in_a_macro_tables_az_column_are_named_at_the_table_key() {
    let dir = scratch("degrees");
    let table = dir.join("tables/truck_front_left.csv");
    let text = std::fs::read_to_string(&table).unwrap();
    let mut out = String::new();
    let mut columns: Vec<String> = Vec::new();
    for line in text.lines() {
        if line.starts_with('#') {
            out.push_str(line);
        } else if columns.is_empty() {
            columns = line.split(',').map(str::to_string).collect();
            out.push_str(line);
        } else {
            let cells: Vec<String> = line
                .split(',')
                .zip(&columns)
                .map(|(v, c)| match c.as_str() {
                    "ax" | "ay" | "az" => format!("{}", v.parse::<f64>().unwrap().to_degrees()),
                    _ => v.to_string(),
                })
                .collect();
            out.push_str(&cells.join(","));
        }
        out.push('\n');
    }
    std::fs::write(dir.join("tables/degrees.csv"), out).unwrap();
    let path = variant(
        &dir,
        "truck.yaml",
        &[(
            "table: tables/truck_front_left.csv",
            "table: tables/degrees.csv",
        )],
    );
    let report = lint(&path);
    let lints = fired(&report, LintName::AngleDegrees);
    assert!(!lints.is_empty(), "{}", report.text());
    let at = place_of(&path, "tables/degrees.csv");
    assert!(
        lints[0].starts_with(&format!("{at}: warning[angle_degrees]: joints[1].table: ")),
        "{lints:?}"
    );
    assert!(lints.iter().any(|l| l.contains("column `az`")), "{lints:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_steering_ratio_written_as_a_gain_is_named_with_its_inverse() {
    let dir = scratch("ratio");
    let path = variant(
        &dir,
        "truck.yaml",
        &[(
            "{name: steer_fl, from: steering_wheel_angle, table: tables/truck_steer_left.csv}",
            "{name: steer_fl, from: steering_wheel_angle, gain: 16}",
        )],
    );
    let report = lint(&path);
    let lints = fired(&report, LintName::SteeringRatio);
    assert_eq!(lints.len(), 1, "{}", report.text());
    let at = place_of(&path, "16}");
    assert!(
        lints[0].starts_with(&format!("{at}: warning[steering_ratio]: signals[0].gain: ")),
        "{lints:?}"
    );
    assert!(lints[0].contains("signal `steer_fl`") && lints[0].contains("0.0625"));

    // Silenced for the file, or for the signal alone.
    let path = variant(
        &dir,
        "truck.yaml",
        &[
            (
                "{name: steer_fl, from: steering_wheel_angle, table: tables/truck_steer_left.csv}",
                "{name: steer_fl, from: steering_wheel_angle, gain: 16}",
            ),
            (
                "road: {type: flat, mu: 1.0}",
                "road: {type: flat, mu: 1.0}\nlint: {allow: [steering_ratio]}",
            ),
        ],
    );
    assert!(fired(&lint(&path), LintName::SteeringRatio).is_empty());
    let path = variant(
        &dir,
        "truck.yaml",
        &[(
            "{name: steer_fl, from: steering_wheel_angle, table: tables/truck_steer_left.csv}",
            "{name: steer_fl, from: steering_wheel_angle, gain: 16, allow_lints: [steering_ratio]}",
        )],
    );
    assert!(fired(&lint(&path), LintName::SteeringRatio).is_empty());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_com_in_millimetres_is_named_and_is_the_settle_failures_likely_cause() {
    let dir = scratch("mm");
    let path = variant(
        &dir,
        "truck.yaml",
        &[(
            "com: [-0.94494, 0.0, 0.77434]",
            "com: [-944.94, 0.0, 774.34]",
        )],
    );
    let report = lint(&path);
    let lints = fired(&report, LintName::LengthMillimetres);
    assert_eq!(lints.len(), 1, "{}", report.text());
    let at = place_of(&path, "[-944.94");
    assert!(
        lints[0].starts_with(&format!(
            "{at}: warning[length_millimetres]: bodies[0].com: "
        )),
        "{lints:?}"
    );
    assert!(lints[0].contains("body `chassis`") && lints[0].contains("millimetres"));
    // The settle fails (or settles far off); either way the cause is named.
    match &report.settled {
        Some(Err(e)) => {
            assert!(
                e.contains("likely cause") && e.contains("length_millimetres"),
                "{e}"
            )
        }
        other => panic!(
            "expected a settle failure, got {:?}",
            other.as_ref().map(|s| s.is_ok())
        ),
    }

    // A small body's COM in millimetres stays under 50 m but far outside the vehicle.
    let path = variant(
        &dir,
        "truck.yaml",
        &[(
            "    mass: 35.0\n    com: [0.0, -0.05, 0.0]",
            "    mass: 35.0\n    com: [0.0, -50.0, 0.0]",
        )],
    );
    let report = lint(&path);
    let lints = fired(&report, LintName::LengthMillimetres);
    assert_eq!(lints.len(), 1, "{}", report.text());
    assert!(lints[0].contains("body `knuckle_fl`") && lints[0].contains("outside the vehicle"));
    let at = place_of(&path, "[0.0, -50.0");
    assert!(lints[0].starts_with(&format!("{at}: ")), "{lints:?}");
    // Silenced on the body.
    let path = variant(
        &dir,
        "truck.yaml",
        &[(
            "    mass: 35.0\n    com: [0.0, -0.05, 0.0]",
            "    mass: 35.0\n    com: [0.0, -50.0, 0.0]\n    allow_lints: [length_millimetres]",
        )],
    );
    assert!(fired(&lint(&path), LintName::LengthMillimetres).is_empty());
    let _ = std::fs::remove_dir_all(dir);
}

/// The front springs as linear coil-overs with a preload `preload` (N at the spring).
fn linear_front_springs(preload: f64) -> Vec<(String, String)> {
    ["fl", "fr"]
        .iter()
        .map(|c| {
            (
                format!(
                    "{{name: spring_{c}, type: coordinate_spring, coordinate: zbar_{c}, motion_ratio: 0.65,\n     force: {{table: tables/truck_front_spring.csv}}}}"
                ),
                format!(
                    "{{name: spring_{c}, type: coordinate_spring, coordinate: zbar_{c}, motion_ratio: 0.65,\n     stiffness: 142000.0, preload: {preload}}}"
                ),
            )
        })
        .collect()
}

fn edits(pairs: &[(String, String)]) -> Vec<(&str, &str)> {
    pairs
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect()
}

#[test]
fn a_preload_of_the_wrong_sign_settles_on_the_bump_stops_and_off_design() {
    let dir = scratch("preload");
    // The right preload (README: 15992.6 N) is silent.
    let right = linear_front_springs(15992.6);
    let report = lint(&variant(&dir, "truck.yaml", &edits(&right)));
    assert!(report.lints.is_empty(), "{}", report.text());

    let wrong = linear_front_springs(-15992.6);
    let path = variant(&dir, "truck.yaml", &edits(&wrong));
    let report = lint(&path);
    let stops = fired(&report, LintName::StopEngaged);
    assert_eq!(stops.len(), 2, "{}", report.text());
    let at = place_of(&path, "{name: bump_fl");
    assert!(
        stops[0].starts_with(&format!("{at}: warning[stop_engaged]: forces[2]: ")),
        "{stops:?}"
    );
    assert!(stops[0].contains("bump (jounce) stop") && stops[0].contains("wrong sign"));
    let heights = fired(&report, LintName::RideHeight);
    assert_eq!(heights.len(), 2, "{}", report.text());
    assert!(heights[0].contains("wheel `wheel_fl`"), "{heights:?}");
    let at = place_of(&path, "name: wheel_fl");
    assert!(heights[0].starts_with(&format!("{at}: ")), "{heights:?}");

    // 80 % of the preload: 35 mm low, off design but not on the stops.
    let soft = linear_front_springs(0.8 * 15992.6);
    let report = lint(&variant(&dir, "truck.yaml", &edits(&soft)));
    assert_eq!(
        names(&report),
        vec![LintName::RideHeight, LintName::RideHeight],
        "{}",
        report.text()
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_tyre_loaded_beyond_its_tir_range_is_named_at_its_tir_key() {
    let dir = scratch("fzmax");
    let tir = std::fs::read_to_string(dir.join("tyres/truck_195_75R16C.tir")).unwrap();
    let line = tir.lines().find(|l| l.starts_with("FZMAX")).unwrap();
    std::fs::write(
        dir.join("tyres/light.tir"),
        tir.replace(line, "FZMAX                    =    5000"),
    )
    .unwrap();
    let path = variant(
        &dir,
        "truck.yaml",
        &[(
            "{name: tyre_fl, type: tyre, wheel: wheel_fl, tir: tyres/truck_195_75R16C.tir, side: left}",
            "{name: tyre_fl, type: tyre, wheel: wheel_fl, tir: tyres/light.tir, side: left}",
        )],
    );
    let report = lint(&path);
    let lints = fired(&report, LintName::TyreLoad);
    assert_eq!(lints.len(), 1, "{}", report.text());
    let at = place_of(&path, "tyres/light.tir");
    assert!(
        lints[0].starts_with(&format!("{at}: warning[tyre_load]: forces[13].tir: ")),
        "{lints:?}"
    );
    assert!(lints[0].contains("FZMAX = 5000 N"), "{lints:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn an_unknown_lint_name_in_an_allow_list_is_an_error_at_its_line() {
    let dir = scratch("unknown");
    let path = variant(
        &dir,
        "pendulum.yaml",
        &[("vdyn: 1", "vdyn: 1\nlint: {allow: [angle_degree]}")],
    );
    let e = Linter::read(&path).err().expect("an unknown lint");
    let at = place_of(&path, "angle_degree]");
    assert!(
        e.to_string()
            .starts_with(&format!("{at}: lint.allow: unknown lint `angle_degree`")),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
