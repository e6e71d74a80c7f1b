//! `vdyn sim --solver generated|generic`: the generated code is the default when a module of
//! the model's structure is checked in, runs the model file's numbers (changed numbers need
//! no regeneration; `--params` changes them for a run) agreeing with the generic solver to
//! 1e-9, and a module of another structure is never used (`--solver generated` compiles the
//! model as it is now).

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn sim(model: &Path, extra: &[&str], out: &Path) -> (bool, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .arg("sim")
        .arg(model)
        .args(["free", "--duration", "1.5", "-o"])
        .arg(out)
        .args(extra)
        .output()
        .expect("vdyn runs");
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn rows(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .expect("csv")
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect()
}

#[test]
fn generated_is_the_default_and_equals_generic() {
    let dir = std::env::temp_dir().join(format!("vdyn-sim-solver-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch");
    let inputs = dir.join("inputs.csv");
    std::fs::write(
        &inputs,
        "t,steering_wheel_angle,drive_torque\n0,0,0\n0.2,0,0\n0.5,3.0,20\n1.5,3.0,20\n",
    )
    .expect("inputs");
    let state = dir.join("state.json");
    std::fs::write(
        &state,
        r#"{"t": 0.0, "q": [0.0, 0.02, 0.0], "qd": [0.0, 0.0, 5.0]}"#,
    )
    .expect("state");
    let model = repo().join("models/steered_knuckle.yaml");
    let args = [
        "--inputs",
        inputs.to_str().unwrap(),
        "--state",
        state.to_str().unwrap(),
    ];
    let (a, b) = (dir.join("default.csv"), dir.join("generic.csv"));
    let (ok, err) = sim(&model, &args, &a);
    assert!(ok, "{err}");
    assert!(err.contains("(generated solver)"), "{err}");
    let mut generic_args = args.to_vec();
    generic_args.extend(["--solver", "generic"]);
    let (ok, err) = sim(&model, &generic_args, &b);
    assert!(ok, "{err}");
    assert!(err.contains("(generic solver)"), "{err}");
    let (ra, rb) = (rows(&a), rows(&b));
    assert_eq!(ra.len(), rb.len());
    assert_eq!(ra.len(), 1501);
    let mut worst = 0.0_f64;
    for (x, y) in ra.iter().zip(&rb) {
        for (u, v) in x.iter().zip(y) {
            worst = worst.max((u - v).abs() / (1.0 + v.abs()));
        }
    }
    assert!(worst <= 1e-9, "generated vs generic: {worst:e}");

    // A model file changed in numbers only (a spring rate): the checked-in
    // module still fits its structure and runs with the file's numbers, as the generic
    // solver runs the changed file.
    let text = std::fs::read_to_string(&model).expect("model");
    let tables = repo().join("models/tables");
    let absolute = |t: &str| t.replace("tables/", &format!("{}/", tables.display()));
    let numbers = absolute(&text.replace("stiffness: 40000.0", "stiffness: 42000.0"));
    assert_ne!(numbers, absolute(&text), "the test changes a number");
    let renumbered = dir.join("renumbered.yaml");
    std::fs::write(&renumbered, numbers).expect("changed model");
    let (c, d) = (dir.join("numbers.csv"), dir.join("numbers_generic.csv"));
    let (ok, err) = sim(&renumbered, &args, &c);
    assert!(ok, "{err}");
    assert!(err.contains("(generated solver)"), "{err}");
    let (ok, err) = sim(&renumbered, &generic_args, &d);
    assert!(ok, "{err}");
    let (rc, rd) = (rows(&c), rows(&d));
    assert_eq!(rc.len(), rd.len());
    let mut worst = 0.0_f64;
    for (x, y) in rc.iter().zip(&rd) {
        for (u, v) in x.iter().zip(y) {
            worst = worst.max((u - v).abs() / (1.0 + v.abs()));
        }
    }
    assert!(
        worst <= 1e-9,
        "generated vs generic, changed numbers: {worst:e}"
    );
    // and the changed number is used: the run differs from the model file's
    assert_ne!(rc, ra, "the changed spring rate changes the run");

    // A structural change (a product of inertia that was exactly zero, folded into the
    // code): the generated module is not used, and the message says what to do.
    let changed = absolute(&text.replace(
        "inertia: [60, 120, 150, 0, 0, 0]",
        "inertia: [60, 120, 150, 0, 0, 1]",
    ));
    let restructured = dir.join("steered_knuckle.yaml");
    std::fs::write(&restructured, changed).expect("restructured model");
    let (ok, err) = sim(&restructured, &args, &dir.join("restructured.csv"));
    assert!(ok, "{err}");
    assert!(
        err.contains("another structure")
            && err.contains("regenerate")
            && err.contains("(generic solver)"),
        "{err}"
    );
    // `--solver generated` of a stale module: the model as it is now, compiled on demand
    // (vdyn-cache), never the stale module: it equals the generic solver on the changed model.
    let cache = dir.join("cache");
    let mut forced = args.to_vec();
    forced.extend([
        "--solver",
        "generated",
        "--cache-dir",
        cache.to_str().unwrap(),
    ]);
    let (ok, err) = sim(&restructured, &forced, &dir.join("forced.csv"));
    assert!(ok, "{err}");
    assert!(err.contains("compiled steered_knuckle into"), "{err}");
    let (ok, err) = sim(&restructured, &args, &dir.join("restructured.csv"));
    assert!(ok, "{err}");
    let (rf, rs) = (
        rows(&dir.join("forced.csv")),
        rows(&dir.join("restructured.csv")),
    );
    assert_eq!(rf.len(), rs.len());
    let mut worst = 0.0_f64;
    for (x, y) in rf.iter().zip(&rs) {
        for (u, v) in x.iter().zip(y) {
            worst = worst.max((u - v).abs() / (1.0 + v.abs()));
        }
    }
    assert!(worst <= 1e-9, "compiled vs generic: {worst:e}");

    // `--params`: the same numbers changed for one run, by key path, for both solvers
    let params = dir.join("params.yaml");
    std::fs::write(&params, "ground_spring.stiffness: 42000\n").expect("params");
    let (e, f) = (dir.join("params.csv"), dir.join("params_generic.csv"));
    let mut with_params = args.to_vec();
    with_params.extend(["--params", params.to_str().unwrap()]);
    let (ok, err) = sim(&model, &with_params, &e);
    assert!(ok, "{err}");
    assert!(err.contains("(generated solver)"), "{err}");
    assert_eq!(rows(&e), rc, "--params runs as the changed file does");
    let mut generic_params = with_params.clone();
    generic_params.extend(["--solver", "generic"]);
    let (ok, err) = sim(&model, &generic_params, &f);
    assert!(ok, "{err}");
    assert_eq!(rows(&f), rd, "--params with the generic solver");
    // an unknown key is an error naming it
    std::fs::write(&params, "ground_spring.stifness: 42000\n").expect("params");
    let (ok, err) = sim(&model, &with_params, &dir.join("bad.csv"));
    assert!(!ok);
    assert!(err.contains("stifness"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
