//! `vdyn init`: every template writes a model that validates and runs with the generic solver
//! and the generated code, equal (a step steer for the car and the truck, a free run for the
//! quarter car) from its own folder, with the format's JSON Schema beside it, and existing files are kept unless `--force`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn vdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(args)
        .output()
        .expect("vdyn runs")
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vdyn-init-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn ok(out: &Output, what: &str) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(
        out.status.success(),
        "{what} failed: {stderr}\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    stderr
}

/// Writes `template` into a fresh folder, loads the model from there (its tables and tyre
/// must be found relative to it) and runs `run` on it with the generic solver.
fn init_and_run(template: &str, model_file: &str, run: &[&str]) {
    let dir = fresh_dir(template);
    ok(
        &vdyn(&["init", template, dir.to_str().unwrap()]),
        "vdyn init",
    );
    let model = dir.join(model_file);
    let loaded = vdyn_model::load_model(&model)
        .unwrap_or_else(|e| panic!("`vdyn init {template}` wrote an invalid model: {e}"));
    assert!(loaded.nq() > 0);
    // Run from another working directory: the paths must resolve against the model's folder.
    let mut args = vec!["sim", model.to_str().unwrap()];
    args.extend_from_slice(run);
    args.extend_from_slice(&["--solver", "generic", "-o"]);
    let csv = dir.join("run.csv");
    args.push(csv.to_str().unwrap());
    let out = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(&args)
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    let report = ok(&out, &format!("{template}: vdyn sim"));
    assert!(report.contains("0 steps not converged"), "{report}");
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert!(rows > 100, "{template}: {rows} rows");
    // the editor's schema beside the model, named by its first line
    let text = std::fs::read_to_string(&model).unwrap();
    assert!(
        text.starts_with("# yaml-language-server: $schema=model.schema.json\n"),
        "{text}"
    );
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("model.schema.json")).unwrap())
            .expect("the schema is JSON");
    assert_eq!(schema["title"], "vdyn model file");
    // The second command of the README: the same run on generated code (the checked-in
    // module of the template's structure, with the file's numbers), equal to the generic run.
    let generated = dir.join("run_generated.csv");
    let mut args: Vec<&str> = vec!["sim", model.to_str().unwrap()];
    args.extend_from_slice(run);
    args.extend_from_slice(&["--solver", "generated", "-o", generated.to_str().unwrap()]);
    let out = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(&args)
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    let report = ok(&out, &format!("{template}: vdyn sim --solver generated"));
    assert!(report.contains("(generated solver)"), "{report}");
    let read = |p: &Path| -> Vec<Vec<f64>> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .skip(1)
            .filter(|l| !l.starts_with('#'))
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let (a, b) = (read(&csv), read(&generated));
    assert_eq!(a.len(), b.len());
    let mut worst = 0.0_f64;
    for (x, y) in a.iter().zip(&b) {
        for (u, v) in x.iter().zip(y) {
            worst = worst.max((u - v).abs() / (1.0 + v.abs()));
        }
    }
    assert!(worst <= 1e-6, "{template}: generated vs generic {worst:e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn init_car_writes_a_model_that_runs_a_step_steer() {
    init_and_run(
        "car",
        "car.yaml",
        &["step-steer", "--speed", "80", "--swa", "30"],
    );
}

#[test]
fn init_truck_writes_a_model_that_runs_a_step_steer() {
    init_and_run(
        "truck",
        "truck.yaml",
        &["step-steer", "--speed", "80", "--swa", "30"],
    );
}

#[test]
fn init_quarter_car_writes_a_model_that_runs_free() {
    init_and_run(
        "quarter-car",
        "quarter_car.yaml",
        &["free", "--duration", "1"],
    );
}

#[test]
fn init_refuses_to_overwrite_without_force() {
    let dir = fresh_dir("force");
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("quarter_car.yaml");
    std::fs::write(&model, "mine").unwrap();
    let out = vdyn(&["init", "quarter-car", dir.to_str().unwrap()]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("--force") && stderr.contains("quarter_car.yaml"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&model).unwrap(), "mine");
    ok(
        &vdyn(&["init", "quarter-car", dir.to_str().unwrap(), "--force"]),
        "vdyn init --force",
    );
    let written = std::fs::read_to_string(&model).unwrap();
    assert!(
        written.starts_with(
            "# yaml-language-server: $schema=model.schema.json\n# Written by `vdyn init quarter-car`"
        ),
        "{written}"
    );
    let _ = std::fs::remove_dir_all(Path::new(&dir));
}
