//! insta snapshots of the emitted Rust (DESIGN §5) for the small models: a change to the
//! emitter shows up as a reviewed diff of `tests/snapshots/*.snap` (`cargo insta review`).
//! The truck's module is covered by the freshness test of `vdyn-generated`.

mod common;

fn emitted(file: &str) -> String {
    let path = common::models_dir().join(file);
    let model = vdyn_gen::load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    vdyn_gen::codegen::emit_rust(&model, &format!("models/{file}"))
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn pendulum_rust() {
    insta::assert_snapshot!(emitted("pendulum.yaml"));
}

#[test]
fn double_pendulum_rust() {
    insta::assert_snapshot!(emitted("double_pendulum.yaml"));
}

#[test]
fn spring_pendulum_rust() {
    insta::assert_snapshot!(emitted("spring_pendulum.yaml"));
}

#[test]
fn prismatic_line_rust() {
    insta::assert_snapshot!(emitted("prismatic_line.yaml"));
}

#[test]
fn quarter_car_rust() {
    insta::assert_snapshot!(emitted("quarter_car.yaml"));
}

#[test]
fn driven_cart_rust() {
    insta::assert_snapshot!(emitted("driven_cart.yaml"));
}

#[test]
fn floating_tree_rust() {
    insta::assert_snapshot!(emitted("floating_tree.yaml"));
}

#[test]
fn macro_linear_rust() {
    insta::assert_snapshot!(emitted("macro_linear.yaml"));
}
