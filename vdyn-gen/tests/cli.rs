//! The `vdyn-gen` command: `--report` output, exit codes, errors on stderr.

mod common;

use std::process::Command;

fn vdyn_gen(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vdyn-gen"))
        .args(args)
        .output()
        .expect("run vdyn-gen");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn report_prints_coordinates_patterns_counts_and_order() {
    let path = common::models_dir().join("floating_tree.yaml");
    let (code, out, err) = vdyn_gen(&[path.to_str().unwrap(), "--report"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("    8  psi              hinge"), "{out}");
    assert!(out.contains("M (mass matrix): nnz 77"), "{out}");
    assert!(
        out.contains("elimination order (leaves first): [7, 6, 8, 0, 1, 2, 3, 4, 5]"),
        "{out}"
    );
    assert!(
        out.contains("nnz: M 77, K 4, C 4, T 79, L 44 (fill-in 0)"),
        "{out}"
    );
    // The spy plot of M: row 8 (psi) is coupled to the base and itself only.
    assert!(out.contains("8  ■ ■ ■ ■ ■ ■ · · ■"), "{out}");
}

#[test]
fn invalid_model_exits_non_zero_with_the_place_on_stderr() {
    let scratch = common::Scratch::new("cli");
    let text = std::fs::read_to_string(common::models_dir().join("pendulum.yaml")).unwrap();
    let bad = text.replace("axis: [0, 1, 0]", "axis: [0, 0, 0]");
    let path = scratch.write("bad.yaml", &bad);
    let (line, column) = common::position_of(&bad, "[0, 0, 0], coordinates");
    let (code, out, err) = vdyn_gen(&[path.to_str().unwrap(), "--report"]);
    assert_ne!(code, 0);
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains(&format!("bad.yaml:{line}:{column}: joints[0].axis")),
        "{err}"
    );
}

#[test]
fn emission_flags_without_report_are_refused_not_ignored() {
    let path = common::models_dir().join("pendulum.yaml");
    let p = path.to_str().unwrap();
    for args in [
        vec![p, "-o", "somewhere"],
        vec![p, "--emit", "rust"],
        vec![p],
    ] {
        let (code, out, err) = vdyn_gen(&args);
        assert_ne!(code, 0, "{args:?}");
        assert!(out.is_empty());
        assert!(
            err.contains("code emission comes with the compiler issue"),
            "{err}"
        );
    }
}
