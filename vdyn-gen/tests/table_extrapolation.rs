//! The model option `extrapolate:` of tables in the printed code (DESIGN §3): the generated
//! Rust gives the table its mode and names it by its element in `for_each_table`; the C
//! printer writes `clamp` into the table's initialiser and refuses `error` (the C step cannot
//! stop on a table); the option is part of the plan fingerprint.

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
    let refused = emit_c(&error, "models/macro_linear.yaml").expect_err("C with an error table");
    let message = refused.to_string();
    assert!(
        message.contains("`line`") && message.contains("extrapolate: error"),
        "{message}"
    );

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
