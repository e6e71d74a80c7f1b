//! The YAML tyre entry: `side`, `contact`, `use_mode` and their mistakes, located.

mod common;

use common::{models_dir, position_of, Scratch};
use vdyn_formulation::model::{ContactMethod, ForceKind, TyreSide};
use vdyn_formulation::tyre::UseMode;
use vdyn_gen::load_model;

fn yaml(tyre: &str) -> String {
    format!(
        "\
vdyn: 1
name: tyre_test
bodies:
  - {{name: hub, mass: 50.0, inertia: [1, 1, 1, 0, 0, 0]}}
  - {{name: wheel, mass: 20.0, inertia: [0.8, 1.2, 0.8, 0, 0, 0]}}
joints:
  - {{name: heave, type: prismatic, parent: ground, child: hub, axis: [0, 0, 1], coordinates: [z]}}
  - {{name: spin, type: revolute, parent: hub, child: wheel, axis: [0, 1, 0], coordinates: [phi]}}
forces:
  - {{name: tyre, type: tyre, wheel: wheel, tir: t.tir{tyre}}}
"
    )
}

fn load(
    tyre: &str,
) -> (
    Result<vdyn_formulation::model::Model, String>,
    String,
    Scratch,
) {
    let scratch = Scratch::new("tyre");
    let tir = std::fs::read_to_string(models_dir().join("tyres/truck_195_75R16C.tir")).unwrap();
    scratch.write("t.tir", &tir);
    let text = yaml(tyre);
    let path = scratch.write("model.yaml", &text);
    (load_model(&path).map_err(|e| e.to_string()), text, scratch)
}

#[test]
fn tyre_keys_and_defaults() {
    let (model, _, _s) = load("");
    let model = model.unwrap_or_else(|e| panic!("{e}"));
    let ForceKind::Tyre(t) = &model.forces[0].kind else {
        panic!()
    };
    assert_eq!(t.side, TyreSide::Left);
    assert_eq!(t.contact, ContactMethod::SinglePoint);
    assert_eq!(t.use_mode, UseMode::from_code(211).unwrap());
    let (model, _, _s) = load(", side: right, contact: enveloping, use_mode: 112");
    let model = model.unwrap_or_else(|e| panic!("{e}"));
    let ForceKind::Tyre(t) = &model.forces[0].kind else {
        panic!()
    };
    assert_eq!(t.side, TyreSide::Right);
    assert_eq!(t.contact, ContactMethod::Enveloping);
    assert_eq!(t.use_mode, UseMode::from_code(112).unwrap());
}

#[test]
fn tyre_mistakes_are_located() {
    for (extra, needle, names) in [
        (
            ", side: middle",
            "middle",
            &["forces[0].side", "left", "right"][..],
        ),
        (
            ", contact: patch",
            "patch",
            &["forces[0].contact", "single_point", "enveloping"][..],
        ),
        (
            ", use_mode: 131",
            "131",
            &["forces[0].use_mode", "3 digits"][..],
        ),
    ] {
        let (model, text, _s) = load(extra);
        let message = model.expect_err("must not load");
        let (line, column) = position_of(&text, needle);
        assert!(
            message.contains(&format!("model.yaml:{line}:{column}: ")),
            "expected {line}:{column}: {message}"
        );
        for name in names {
            assert!(message.contains(name), "`{name}` not in {message}");
        }
    }
}
