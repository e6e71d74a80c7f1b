//! `vdyn sim` prints the lints (DESIGN §7a) on standard error: the file's and the settled
//! state's before the run, with the settled ride heights and wheel loads, and the run-time
//! ones after it; a settle that fails names the lints as its likely cause. The mistakes of
//! issue 12: a steering `gain: 16` (a ratio for a gain), and a COM in millimetres.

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

/// The truck with `from` replaced by `to`, beside a copy of the models' tables and tyres.
fn truck_variant(tag: &str, from: &str, to: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("vdyn-sim-lints-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    copy_dir(&repo().join("models"), &dir);
    let text = std::fs::read_to_string(dir.join("truck.yaml")).unwrap();
    assert_eq!(text.matches(from).count(), 1);
    let path = dir.join("variant.yaml");
    std::fs::write(&path, text.replace(from, to)).unwrap();
    (dir, path)
}

#[test]
fn a_steering_gain_of_16_is_named_before_the_run_and_its_tables_after() {
    let (dir, path) = truck_variant(
        "gain",
        "{name: steer_fl, from: steering_wheel_angle, table: tables/truck_steer_left.csv}",
        "{name: steer_fl, from: steering_wheel_angle, gain: 16}",
    );
    let out = vdyn(&[
        "sim",
        path.to_str().unwrap(),
        "step-steer",
        "--speed",
        "40",
        "--swa",
        "4",
        "--solver",
        "generic",
        "-o",
        dir.join("run.csv").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    let ratio = lines
        .iter()
        .position(|l| l.contains("warning[steering_ratio]: signals[0].gain: signal `steer_fl`"))
        .unwrap_or_else(|| panic!("{err}"));
    let heights = lines
        .iter()
        .position(|l| l.starts_with("settled ride heights"))
        .unwrap_or_else(|| panic!("{err}"));
    assert!(
        lines[heights + 1].starts_with("settled wheel loads (N): tyre_fl"),
        "{err}"
    );
    let table = lines
        .iter()
        .position(|l| l.contains("warning[table_range]: joints[1].table: table of `susp_fl`"))
        .unwrap_or_else(|| panic!("{err}"));
    // The file's lints before the run's summary, the table's after it.
    let summary = lines
        .iter()
        .position(|l| l.contains("table evaluations outside their range"))
        .unwrap_or_else(|| panic!("{err}"));
    assert!(
        ratio < heights && heights < summary && summary < table,
        "{err}"
    );
    assert!(lines[table].contains("`steer_fl` reached"), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_com_in_millimetres_fails_the_settle_with_the_lint_as_its_likely_cause() {
    let (dir, path) = truck_variant(
        "mm",
        "com: [-0.94494, 0.0, 0.77434]",
        "com: [-944.94, 0.0, 774.34]",
    );
    let out = vdyn(&[
        "sim",
        path.to_str().unwrap(),
        "step-steer",
        "--speed",
        "80",
        "--swa",
        "22",
        "--solver",
        "generic",
        "-o",
        dir.join("run.csv").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    let error = err
        .lines()
        .position(|l| l.starts_with("error: ") && l.contains("settle"))
        .unwrap_or_else(|| panic!("{err}"));
    let rest = err.lines().skip(error).collect::<Vec<_>>().join("\n");
    assert!(
        rest.contains("likely cause (the model's lints):")
            && rest.contains("warning[length_millimetres]: bodies[0].com: body `chassis`"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
