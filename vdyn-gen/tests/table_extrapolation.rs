//! The model option `extrapolate:` of tables in the printed code (DESIGN §3): the generated
//! Rust gives the table its mode and names it by its element in `for_each_table`; the C
//! printer writes `clamp` and `error` into the table's initialiser (the C step stops on an
//! `error` table's exit with `<M>_TABLE_RANGE`, naming it by `<m>_table_name`: behaviour in
//! tests/c_backend.rs) and compiles cleanly; the option is part of the plan fingerprint.

mod common;

use vdyn_gen::codegen::{emit_c, emit_rust, fingerprint};

fn macro_linear(extrapolate: Option<&str>) -> vdyn_formulation::model::Model {
    let dir = common::models_dir();
    let path = dir.join("macro_linear.yaml");
    let yaml = std::fs::read_to_string(&path).expect("yaml");
    let key = "table: tables/macro_linear.csv}";
    assert!(yaml.contains(key));
    let yaml = match extrapolate {
        Some(mode) => yaml.replace(
            key,
            &format!("table: tables/macro_linear.csv, extrapolate: {mode}}}"),
        ),
        None => yaml,
    };
    vdyn_gen::load_model_str(&yaml, &path, &dir).expect("model")
}

/// A model with a clamped force-law table: the spring of macro_linear as a table law.
fn steered_knuckle_with_clamped_spring() -> vdyn_formulation::model::Model {
    let dir = common::models_dir();
    let path = dir.join("steered_knuckle.yaml");
    let yaml = std::fs::read_to_string(&path).expect("yaml");
    let key = "force: {table: tables/progressive_spring.csv}";
    assert!(yaml.contains(key));
    let yaml = yaml.replace(
        key,
        "force: {table: tables/progressive_spring.csv, extrapolate: clamp}",
    );
    vdyn_gen::load_model_str(&yaml, &path, &dir).expect("model")
}

#[test]
fn the_printed_code_carries_each_tables_extrapolation() {
    let linear = macro_linear(None);
    let text = emit_rust(&linear, "models/macro_linear.yaml")
        .expect("emit")
        .module;
    assert!(text.contains("visit(\"line\", &p.line_table)"), "{text}");
    assert!(!text.contains("with_extrapolation"));
    assert_eq!(
        fingerprint(&macro_linear(Some("linear"))).unwrap(),
        fingerprint(&linear).unwrap()
    );

    let error = macro_linear(Some("error"));
    let text = emit_rust(&error, "models/macro_linear.yaml")
        .expect("emit")
        .module;
    assert!(
        text.contains(".with_extrapolation(Extrapolation::Error)"),
        "{text}"
    );
    assert_ne!(fingerprint(&error).unwrap(), fingerprint(&linear).unwrap());
    let c = emit_c(&error, "models/macro_linear.yaml").expect("C with an error table");
    assert_eq!(
        c.source.matches(".extrapolate = VDYN_TABLE_ERROR").count(),
        1,
        "{}",
        c.source
    );
    for wanted in [
        "#define MACRO_LINEAR_TABLE_RANGE 8",
        "#define MACRO_LINEAR_N_TABLES 1",
        "#define MACRO_LINEAR_TABLE_LINE 0",
        "unsigned long table_exits[1];",
        "const char *macro_linear_table_name(int k);",
    ] {
        assert!(c.header.contains(wanted), "{wanted}: {}", c.header);
    }
    assert!(c.source.contains("{\"line\"}"), "the table's element name");
    assert!(
        c.source.contains("table_exits[0] += "),
        "the kernels count per table"
    );
    compiles_strictly("macro_linear", &c);

    let clamped = steered_knuckle_with_clamped_spring();
    let text = emit_rust(&clamped, "models/steered_knuckle.yaml")
        .expect("emit")
        .module;
    assert_eq!(
        text.matches(".with_extrapolation(Extrapolation::Clamp)")
            .count(),
        1,
        "{text}"
    );
    let c = emit_c(&clamped, "models/steered_knuckle.yaml").expect("emit c");
    assert_eq!(
        c.source.matches(".extrapolate = VDYN_TABLE_CLAMP").count(),
        1
    );
}

/// The emitted files compile with `cc -std=c99 -Wall -Wextra -Werror -pedantic -O2`.
fn compiles_strictly(prefix: &str, c: &vdyn_gen::codegen::c_printer::CSources) {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let scratch = std::env::temp_dir().join(format!(
        "vdyn-table-extrapolation-{}-{prefix}",
        std::process::id()
    ));
    std::fs::create_dir_all(&scratch).expect("scratch");
    std::fs::write(scratch.join(format!("{prefix}.h")), &c.header).expect("header");
    std::fs::write(scratch.join(format!("{prefix}.c")), &c.source).expect("source");
    let mut files = vec![scratch.join(format!("{prefix}.c"))];
    if let Some(data) = &c.data {
        let path = scratch.join(format!("{prefix}_data.c"));
        std::fs::write(&path, data).expect("data");
        files.push(path);
    }
    let out = std::process::Command::new("cc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
            "-c",
        ])
        .arg("-I")
        .arg(&scratch)
        .arg("-I")
        .arg(root.join("vdyn-runtime/c"))
        .args(&files)
        .current_dir(&scratch)
        .output()
        .expect("run cc");
    let _ = std::fs::remove_dir_all(&scratch);
    assert!(
        out.status.success() && out.stderr.is_empty(),
        "cc: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
