//! `vdyn eval` against an independent oracle: Pinocchio's CRBA and nonLinearEffects, on every
//! bundled model whose joints Pinocchio has (revolute, prismatic, free as PX-PY-PZ-RX-RY-RZ).
//! The Python side is `tests/pinocchio_oracle.py`; its environment is made by
//! `tests/python-env.sh` (the README's test command runs it first).

use std::path::PathBuf;
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The Python with Pinocchio: `$VDYN_PYTHON`, else `target/pyenv/bin/python`.
fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("VDYN_PYTHON") {
        return PathBuf::from(p);
    }
    let p = repo().join("target/pyenv/bin/python");
    assert!(
        p.exists(),
        "no Python environment for the Pinocchio check at {}: run `bash tests/python-env.sh` first \
         (the README's test command does)",
        p.display()
    );
    p
}

fn bundled_models() -> Vec<PathBuf> {
    let mut models: Vec<PathBuf> = std::fs::read_dir(repo().join("models"))
        .expect("models/ exists")
        .map(|e| e.expect("readable models/ entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    models.sort();
    models
}

#[test]
fn mass_matrix_and_forces_agree_with_pinocchio() {
    let models = bundled_models();
    let output = Command::new(python())
        .arg(repo().join("tests/pinocchio_oracle.py"))
        .arg(env!("CARGO_BIN_EXE_vdyn"))
        .args(&models)
        .args(["--states", "25", "--tol", "1e-9"])
        .output()
        .expect("python runs");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    println!("{stdout}");
    assert!(
        output.status.success(),
        "Pinocchio oracle failed:\n{stdout}\n{stderr}"
    );
    let checked = stdout.lines().filter(|l| l.contains(" ok (tol")).count();
    assert!(
        checked >= 4,
        "expected at least 4 models checked against Pinocchio, got {checked}:\n{stdout}"
    );
    // The models every check relies on must be among them.
    for name in [
        "pendulum.yaml",
        "double_pendulum.yaml",
        "floating_tree.yaml",
    ] {
        assert!(
            stdout
                .lines()
                .any(|l| l.contains(name) && l.contains(" ok (tol")),
            "{name} was not checked against Pinocchio:\n{stdout}"
        );
    }
}
