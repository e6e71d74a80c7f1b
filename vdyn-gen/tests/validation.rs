//! Every kind of mistake in a model file is an error (never a panic) that names the place
//! (`file:line:column` of the offending value, or the key path) and the names involved.

mod common;

use common::{position_of, Scratch};
use vdyn_formulation::model::ForceKind;
use vdyn_gen::{load_model, ModelFileError};

/// A valid model using every joint kind but macro and most force kinds; the cases below
/// break it one mistake at a time.
const BASE: &str = "\
vdyn: 1
name: test_car
inputs:
  - {name: drive_torque, unit: N m}
  - {name: steering, unit: rad}
signals:
  - {name: steer_gain, from: steering, gain: 0.05}
bodies:
  - {name: chassis, mass: 1000.0, com: [0, 0, 0.5], inertia: [400, 1200, 1400, 0, 0, 0]}
  - {name: knuckle, mass: 20.0, inertia: [0.5, 0.5, 0.5, 0, 0, 0]}
  - {name: wheel, mass: 15.0, inertia: [0.6, 1.0, 0.6, 0, 0, 0]}
  - {name: arm, mass: 5.0, inertia: [0.1, 0.1, 0.1, 0, 0, 0]}
joints:
  - {name: float, type: free, parent: ground, child: chassis, coordinates: [x, y, z, roll, pitch, yaw]}
  - {name: susp, type: prismatic, parent: chassis, child: knuckle, origin: [1, 0.8, 0], axis: [0, 0, 1], coordinates: [zs]}
  - {name: spin, type: revolute, parent: knuckle, child: wheel, axis: [0, 1, 0], coordinates: [phi]}
  - {name: hinge, type: revolute, parent: chassis, child: arm, origin: [-1, 0, 0], axis: [1, 0, 0], coordinates: [psi]}
forces:
  - {name: spring, type: coordinate_spring, coordinate: zs, stiffness: 30000.0}
  - {name: damper, type: coordinate_damper, coordinate: zs, damping: 2000.0}
  - {name: drive, type: wheel_torque, wheel: wheel, input: drive_torque}
  - {name: link, type: point_spring_damper, a: {body: knuckle, point: [0, 0, 0]}, b: {body: arm, point: [0, 0, 0]}, stiffness: 1000.0, free_length: 2.0}
  - {name: drag, type: aero, body: chassis, point: [0, 0, 1], cd: 0.3, area: 2.2}
road: {type: flat, mu: 0.9}
";

/// A valid model with a macro-joint whose table has a coordinate and a rheonomic signal.
const MACRO: &str = "\
vdyn: 1
name: macro_car
inputs:
  - {name: steering, unit: rad}
signals:
  - {name: steer, from: steering, gain: 0.05}
bodies:
  - {name: chassis, mass: 1000.0, inertia: [400, 1200, 1400, 0, 0, 0]}
  - {name: knuckle, mass: 20.0, inertia: [0.5, 0.5, 0.5, 0, 0, 0]}
joints:
  - {name: float, type: free, parent: ground, child: chassis, coordinates: [x, y, z, roll, pitch, yaw]}
  - {name: corner, type: macro, parent: chassis, child: knuckle, coordinates: [zbar], rheonomic: steer,
     table: tables/corner.csv}
forces:
  - {name: spring, type: coordinate_spring, coordinate: zbar, force: {table: tables/spring.csv}}
";

/// A 3 x 3 grid in (zbar, steer), first variable slowest.
fn corner_csv() -> String {
    let mut text = String::from("# test corner\nzbar,steer,x,y,z,ax,ay,az\n");
    for zbar in [-0.1, 0.0, 0.1] {
        for steer in [-0.5, 0.0, 0.5] {
            text.push_str(&format!("{zbar},{steer},1.2,0.8,{zbar},0,0,{steer}\n"));
        }
    }
    text
}

const SPRING_CSV: &str = "deflection,force\n-0.1,-3000\n0.0,0\n0.1,3000\n0.2,7000\n";

fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

/// Writes `yaml` (and `files`) into a scratch folder and loads it; the load must fail.
fn load_error(yaml: &str, files: &[(&str, &str)]) -> (ModelFileError, String) {
    let scratch = Scratch::new("validation");
    for (name, text) in files {
        scratch.write(name, text);
    }
    let path = scratch.write("model.yaml", yaml);
    match load_model(&path) {
        Ok(_) => panic!("the model loaded but should not have:\n{yaml}"),
        Err(e) => {
            let text = e.to_string();
            (e, text)
        }
    }
}

fn macro_files() -> Vec<(&'static str, String)> {
    vec![
        ("tables/corner.csv", corner_csv()),
        ("tables/spring.csv", SPRING_CSV.to_string()),
    ]
}

fn load_macro_error(yaml: &str, replace: &[(&str, &str)]) -> (ModelFileError, String) {
    let mut files = macro_files();
    for (name, text) in replace {
        files.retain(|(n, _)| n != name);
        files.push((name, text.to_string()));
    }
    let borrowed: Vec<(&str, &str)> = files.iter().map(|(n, t)| (*n, t.as_str())).collect();
    load_error(yaml, &borrowed)
}

/// The error is at the line and column where `needle` starts in `yaml`, the message leads
/// with `model.yaml:line:column:`, and it names every one of `names`.
fn assert_at(error: &ModelFileError, text: &str, yaml: &str, needle: &str, names: &[&str]) {
    let (line, column) = position_of(yaml, needle);
    assert_eq!(
        error.place.line_column,
        Some((line, column)),
        "expected {line}:{column} (`{needle}`), got: {text}"
    );
    assert!(
        text.contains(&format!("model.yaml:{line}:{column}: ")),
        "message does not lead with the place: {text}"
    );
    for name in names {
        assert!(
            text.contains(name),
            "message does not name `{name}`: {text}"
        );
    }
}

/// Like `assert_at`, for errors whose column is the parser's (start of a mapping): the
/// line only.
fn assert_at_line(error: &ModelFileError, text: &str, line: u64, names: &[&str]) {
    assert_eq!(error.line(), Some(line), "expected line {line}: {text}");
    assert!(
        text.contains(&format!("model.yaml:{line}:")),
        "message does not lead with the place: {text}"
    );
    for name in names {
        assert!(
            text.contains(name),
            "message does not name `{name}`: {text}"
        );
    }
}

#[test]
fn the_base_models_are_valid() {
    let scratch = Scratch::new("base");
    let path = scratch.write("model.yaml", BASE);
    let model = load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.nq(), 9);
    assert_eq!(model.coordinate_index("psi"), Some(8));
    for (name, text) in macro_files() {
        scratch.write(name, &text);
    }
    let path = scratch.write("macro.yaml", MACRO);
    let model = load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.nq(), 7);
}

// ---- YAML syntax, truncation, unknown keys, unknown types -------------------------------

#[test]
fn syntax_error_is_located() {
    let yaml = replace_once(
        BASE,
        "axis: [0, 1, 0], coordinates: [phi]}",
        "axis: [0, 1, 0, coordinates: [phi]}",
    );
    let (e, text) = load_error(&yaml, &[]);
    // The parser reports the unbalanced flow sequence on the spin joint's line or after it.
    let (line, _) = position_of(&yaml, "name: spin");
    let found = e.line().unwrap_or_else(|| panic!("no location: {text}"));
    assert!(found >= line, "{text}");
    assert!(text.contains(&format!("model.yaml:{found}:")), "{text}");
}

#[test]
fn truncated_file_inside_a_mapping_is_located() {
    let cut = BASE.find("stiffness: 30000.0").expect("in BASE");
    let yaml = &BASE[..cut];
    let (e, text) = load_error(yaml, &[]);
    let (line, _) = position_of(yaml, "name: spring");
    assert!(e.line().is_some_and(|l| l >= line), "{text}");
    assert!(text.contains("model.yaml:"), "{text}");
}

#[test]
fn truncated_file_missing_sections_names_the_section() {
    let cut = BASE.find("joints:").expect("in BASE");
    let (e, text) = load_error(&BASE[..cut], &[]);
    assert!(e.line().is_some(), "{text}");
    assert!(text.contains("joints"), "{text}");
}

#[test]
fn empty_file_is_an_error() {
    let (_, text) = load_error("", &[]);
    assert!(
        text.starts_with(&std::env::temp_dir().display().to_string()),
        "{text}"
    );
    assert!(text.contains("model.yaml"), "{text}");
}

#[test]
fn unknown_top_level_key() {
    let yaml = replace_once(BASE, "road: {type: flat", "roads: {type: flat");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(&e, &text, &yaml, "roads", &["roads"]);
}

#[test]
fn unknown_joint_key() {
    let yaml = replace_once(BASE, "axis: [1, 0, 0]", "axes: [1, 0, 0]");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(&e, &text, &yaml, "axes", &["axes"]);
}

#[test]
fn key_of_another_joint_type() {
    let yaml = replace_once(BASE, "child: chassis,", "child: chassis, axis: [0, 0, 1],");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "[0, 0, 1],",
        &["joints[0].axis", "float", "axis"],
    );
}

#[test]
fn key_of_another_force_type() {
    let yaml = replace_once(
        BASE,
        "input: drive_torque}",
        "input: drive_torque, stiffness: 5.0}",
    );
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "5.0}",
        &["forces[2].stiffness", "drive", "stiffness"],
    );
}

#[test]
fn unknown_joint_type() {
    let yaml = replace_once(
        BASE,
        "type: revolute, parent: knuckle",
        "type: revolut, parent: knuckle",
    );
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "revolut,",
        &["joints[2].type", "spin", "`revolut`"],
    );
}

#[test]
fn unknown_force_type() {
    let yaml = replace_once(BASE, "type: aero", "type: aerodynamic");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "aerodynamic",
        &["forces[4].type", "drag", "`aerodynamic`"],
    );
}

#[test]
fn unknown_road_type() {
    let yaml = replace_once(BASE, "type: flat", "type: cobblestones");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "cobblestones",
        &["road.type", "cobblestones"],
    );
}

#[test]
fn unsupported_format_version() {
    let yaml = replace_once(BASE, "vdyn: 1", "vdyn: 2");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(&e, &text, &yaml, "2", &["vdyn", "version 2"]);
}

#[test]
fn missing_model_file_names_the_file() {
    let scratch = Scratch::new("missing");
    let path = scratch.dir.join("nowhere.yaml");
    let e = load_model(&path).expect_err("no file");
    let text = e.to_string();
    assert!(
        text.contains("nowhere.yaml") && text.contains("cannot read"),
        "{text}"
    );
}

// ---- names ---------------------------------------------------------------------------

#[test]
fn missing_names_of_every_kind() {
    let cases = [
        ("{name: arm, mass: 5.0,", "{mass: 5.0,"),
        ("{name: hinge, type: revolute,", "{type: revolute,"),
        ("{name: drag, type: aero,", "{type: aero,"),
        ("{name: steering, unit: rad}", "{unit: rad}"),
        ("{name: steer_gain, from: steering,", "{from: steering,"),
    ];
    for (from, to) in cases {
        let yaml = replace_once(BASE, from, to);
        let (e, text) = load_error(&yaml, &[]);
        let (line, _) = position_of(&yaml, to);
        assert_at_line(&e, &text, line, &["missing field `name`"]);
    }
}

#[test]
fn empty_name() {
    let yaml = replace_once(BASE, "{name: arm, mass: 5.0,", "{name: '', mass: 5.0,");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "'',",
        &["bodies[3].name", "body needs a name"],
    );
}

#[test]
fn non_identifier_name() {
    let yaml = replace_once(BASE, "{name: drag,", "{name: drag force,");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "drag force",
        &["forces[4].name", "`drag force`"],
    );
}

#[test]
fn ground_is_not_a_body_name() {
    let yaml = replace_once(BASE, "{name: arm, mass: 5.0,", "{name: ground, mass: 5.0,");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "ground, mass",
        &["bodies[3].name", "ground"],
    );
}

#[test]
fn duplicate_names_of_every_kind() {
    let cases = [
        ("{name: arm, mass: 5.0,", "{name: wheel, mass: 5.0,", "wheel, mass: 5.0", "bodies[3].name", "body name `wheel`"),
        ("{name: hinge,", "{name: spin,", "spin, type: revolute, parent: chassis", "joints[3].name", "joint name `spin`"),
        ("{name: damper,", "{name: spring,", "spring, type: coordinate_damper", "forces[1].name", "force name `spring`"),
        ("{name: steering, unit: rad}", "{name: drive_torque, unit: rad}", "drive_torque, unit: rad", "inputs[1].name", "input name `drive_torque`"),
        (
            "  - {name: steer_gain, from: steering, gain: 0.05}\n",
            "  - {name: steer_gain, from: steering, gain: 0.05}\n  - {name: steer_gain, from: steering, gain: 0.5}\n",
            "steer_gain, from: steering, gain: 0.5",
            "signals[1].name",
            "signal name `steer_gain`",
        ),
    ];
    for (from, to, needle, key_path, names) in cases {
        let yaml = replace_once(BASE, from, to);
        let (e, text) = load_error(&yaml, &[]);
        assert_at(
            &e,
            &text,
            &yaml,
            needle,
            &[key_path, names, "first defined at line"],
        );
    }
}

#[test]
fn duplicate_coordinate_names() {
    let yaml = replace_once(BASE, "coordinates: [psi]", "coordinates: [phi]");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "phi]}\nforces",
        &["joints[3].coordinates[0]", "`phi`", "hinge", "spin"],
    );
}

#[test]
fn duplicate_key_in_a_mapping() {
    let yaml = replace_once(
        BASE,
        "{name: drag, type: aero,",
        "{name: drag, name: drag2, type: aero,",
    );
    let (e, text) = load_error(&yaml, &[]);
    let (line, _) = position_of(&yaml, "drag2");
    assert_at_line(&e, &text, line, &["name"]);
}

// ---- references ------------------------------------------------------------------------

#[test]
fn unknown_references() {
    let cases = [
        // (from, to, needle, key path, names)
        (
            "parent: chassis, child: knuckle",
            "parent: chasis, child: knuckle",
            "chasis",
            "joints[1].parent",
            "`chasis`",
        ),
        (
            "child: wheel, axis",
            "child: wheels, axis",
            "wheels",
            "joints[2].child",
            "`wheels`",
        ),
        (
            "coordinate: zs, stiffness",
            "coordinate: zz, stiffness",
            "zz",
            "forces[0].coordinate",
            "`zz`",
        ),
        (
            "input: drive_torque}",
            "input: drive_torq}",
            "drive_torq}",
            "forces[2].input",
            "`drive_torq`",
        ),
        (
            "from: steering,",
            "from: steer,",
            "steer,",
            "signals[0].from",
            "`steer`",
        ),
        (
            "a: {body: knuckle,",
            "a: {body: knukle,",
            "knukle",
            "forces[3].a.body",
            "`knukle`",
        ),
        (
            "body: chassis, point: [0, 0, 1]",
            "body: chasis, point: [0, 0, 1]",
            "chasis",
            "forces[4].body",
            "`chasis`",
        ),
        (
            "wheel: wheel, input",
            "wheel: whee, input",
            "whee,",
            "forces[2].wheel",
            "`whee`",
        ),
    ];
    for (from, to, needle, key_path, name) in cases {
        let yaml = replace_once(BASE, from, to);
        let (e, text) = load_error(&yaml, &[]);
        assert_at(&e, &text, &yaml, needle, &[key_path, name, "known"]);
    }
}

#[test]
fn unknown_rheonomic_signal() {
    let yaml = replace_once(MACRO, "rheonomic: steer,", "rheonomic: steering_signal,");
    let (e, text) = load_macro_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "steering_signal",
        &[
            "joints[1].rheonomic",
            "corner",
            "`steering_signal`",
            "steer",
        ],
    );
}

#[test]
fn ground_where_a_body_is_needed() {
    let yaml = replace_once(
        BASE,
        "body: chassis, point: [0, 0, 1]",
        "body: ground, point: [0, 0, 1]",
    );
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "ground, point: [0, 0, 1]",
        &["forces[4].body", "drag", "ground"],
    );
}

#[test]
fn point_spring_damper_on_one_body() {
    let yaml = replace_once(BASE, "b: {body: arm,", "b: {body: knuckle,");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "knuckle, point: [0, 0, 0]}, stiffness",
        &["forces[3].b.body", "link", "knuckle"],
    );
}

#[test]
fn wheel_torque_needs_a_revolute_wheel() {
    let yaml = replace_once(BASE, "wheel: wheel, input", "wheel: knuckle, input");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "knuckle, input",
        &["forces[2].wheel", "drive", "`susp`", "revolute"],
    );
}

#[test]
fn tyre_property_file_must_exist() {
    let tyre = "  - {name: tyre, type: tyre, wheel: wheel, tir: tyres/missing.tir}\n";
    let yaml = replace_once(BASE, "road:", &format!("{tyre}road:"));
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "tyres/missing.tir",
        &["forces[5].tir", "tyre", "tyres/missing.tir"],
    );
}

#[test]
fn tyre_is_parsed_with_its_path_resolved() {
    let scratch = Scratch::new("tyre");
    scratch.write("tyres/test.tir", "[MODEL]\nFITTYP = 61\n");
    let tyre =
        "  - {name: tyre, type: tyre, wheel: wheel, tir: tyres/test.tir, offset: [0, 0.1, 0]}\n";
    let path = scratch.write(
        "model.yaml",
        &replace_once(BASE, "road:", &format!("{tyre}road:")),
    );
    let model = load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    let ForceKind::Tyre(tyre) = &model.forces[5].kind else {
        panic!("tyre expected");
    };
    assert_eq!(tyre.wheel, 2);
    assert_eq!(tyre.spin_joint, 2);
    assert_eq!(tyre.tir, scratch.dir.join("tyres/test.tir"));
    assert_eq!(tyre.offset, nalgebra::Vector3::new(0.0, 0.1, 0.0));
}

// ---- the tree ------------------------------------------------------------------------

#[test]
fn cycle_is_found() {
    let yaml = replace_once(
        BASE,
        "parent: chassis, child: knuckle",
        "parent: wheel, child: knuckle",
    );
    let (e, text) = load_error(&yaml, &[]);
    assert!(e.line().is_some(), "{text}");
    for name in ["cycle", "knuckle", "wheel", "ground"] {
        assert!(text.contains(name), "{text}");
    }
}

#[test]
fn self_loop_is_found() {
    let yaml = replace_once(
        BASE,
        "parent: chassis, child: knuckle",
        "parent: knuckle, child: knuckle",
    );
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "knuckle, origin",
        &["joints[1].child", "susp", "knuckle", "itself"],
    );
}

#[test]
fn orphan_body() {
    let yaml = replace_once(
        BASE,
        "joints:\n",
        "  - {name: spare, mass: 10.0, inertia: [1, 1, 1, 0, 0, 0]}\njoints:\n",
    );
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "spare",
        &["bodies[4]", "`spare`", "no parent joint"],
    );
}

#[test]
fn body_with_two_parent_joints() {
    let yaml = replace_once(BASE, "child: arm,", "child: wheel,");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "wheel, origin: [-1",
        &["joints[3].child", "`wheel`", "`spin`", "`hinge`"],
    );
}

#[test]
fn no_joint_on_the_ground() {
    let yaml = replace_once(
        BASE,
        "parent: ground, child: chassis",
        "parent: arm, child: chassis",
    );
    let (e, text) = load_error(&yaml, &[]);
    assert!(e.line().is_some(), "{text}");
    assert!(
        text.contains("joints") && text.contains("parent: ground"),
        "{text}"
    );
}

// ---- coordinates per joint type ------------------------------------------------------------

#[test]
fn wrong_number_of_coordinates() {
    let cases = [
        (
            "[x, y, z, roll, pitch, yaw]",
            "[x, y, z, roll, pitch]",
            "[x, y, z, roll, pitch]",
            "joints[0].coordinates",
            "float",
            "6 coordinates",
        ),
        (
            "coordinates: [phi]",
            "coordinates: [phi, phi2]",
            "[phi, phi2]",
            "joints[2].coordinates",
            "spin",
            "1 coordinate",
        ),
        (
            "coordinates: [zs]",
            "coordinates: []",
            "[]}",
            "joints[1].coordinates",
            "susp",
            "found 0",
        ),
    ];
    for (from, to, needle, key_path, joint, expected) in cases {
        let yaml = replace_once(BASE, from, to);
        let (e, text) = load_error(&yaml, &[]);
        assert_at(&e, &text, &yaml, needle, &[key_path, joint, expected]);
    }
}

#[test]
fn macro_joint_coordinate_count() {
    let yaml = replace_once(
        MACRO,
        "coordinates: [zbar], rheonomic: steer,",
        "coordinates: [zbar, a, b],",
    );
    let (e, text) = load_macro_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "[zbar, a, b]",
        &["joints[1].coordinates", "corner", "1 or 2"],
    );
}

#[test]
fn macro_joint_with_two_coordinates_and_a_signal() {
    let yaml = replace_once(
        MACRO,
        "coordinates: [zbar], rheonomic",
        "coordinates: [zbar, alpha], rheonomic",
    );
    let (e, text) = load_macro_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "steer,\n",
        &["joints[1].rheonomic", "corner", "at most 2"],
    );
}

// ---- numbers -----------------------------------------------------------------------------

#[test]
fn non_finite_numbers() {
    let cases = [
        (
            "mass: 20.0",
            "mass: .nan",
            ".nan",
            "bodies[1].mass",
            "knuckle",
        ),
        (
            "axis: [0, 1, 0]",
            "axis: [0, .inf, 0]",
            "[0, .inf, 0]",
            "joints[2].axis[1]",
            "spin",
        ),
        (
            "stiffness: 30000.0",
            "stiffness: -.inf",
            "-.inf",
            "forces[0].stiffness",
            "spring",
        ),
        (
            "name: test_car\n",
            "name: test_car\ngravity: [0, 0, .NaN]\n",
            "[0, 0, .NaN]",
            "gravity[2]",
            "gravity",
        ),
        ("mu: 0.9", "mu: .inf", ".inf}", "road.mu", "road"),
    ];
    for (from, to, needle, key_path, owner) in cases {
        let yaml = replace_once(BASE, from, to);
        let (e, text) = load_error(&yaml, &[]);
        assert_at(
            &e,
            &text,
            &yaml,
            needle,
            &[key_path, owner, "not a finite number"],
        );
    }
}

#[test]
fn mass_must_be_positive() {
    for bad in ["0.0", "-5.0"] {
        let yaml = replace_once(BASE, "mass: 5.0", &format!("mass: {bad}"));
        let (e, text) = load_error(&yaml, &[]);
        assert_at(
            &e,
            &text,
            &yaml,
            &format!("{bad}, inertia: [0.1"),
            &["bodies[3].mass", "`arm`", "positive"],
        );
    }
}

#[test]
fn number_of_the_wrong_type() {
    let yaml = replace_once(BASE, "mass: 5.0", "mass: heavy");
    let (e, text) = load_error(&yaml, &[]);
    let (line, _) = position_of(&yaml, "heavy");
    assert_at_line(&e, &text, line, &[]);
}

#[test]
fn inertia_not_positive_definite() {
    let yaml = replace_once(
        BASE,
        "[400, 1200, 1400, 0, 0, 0]",
        "[400, 1200, 1400, 900, 0, 0]",
    );
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "[400, 1200, 1400, 900",
        &["bodies[0].inertia", "chassis", "positive definite"],
    );
}

#[test]
fn inertia_breaks_the_triangle_inequality() {
    let yaml = replace_once(
        BASE,
        "[400, 1200, 1400, 0, 0, 0]",
        "[400, 1200, 2000, 0, 0, 0]",
    );
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "[400, 1200, 2000",
        &["bodies[0].inertia", "chassis", "triangle inequality"],
    );
}

#[test]
fn inertia_needs_six_entries() {
    let yaml = replace_once(BASE, "[400, 1200, 1400, 0, 0, 0]", "[400, 1200, 1400]");
    let (e, text) = load_error(&yaml, &[]);
    let (line, _) = position_of(&yaml, "[400, 1200, 1400]");
    assert_at_line(&e, &text, line, &["6"]);
}

#[test]
fn zero_axis() {
    let yaml = replace_once(BASE, "axis: [0, 1, 0]", "axis: [0, 0, 0]");
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "[0, 0, 0], coordinates: [phi]",
        &["joints[2].axis", "spin", "zero"],
    );
}

#[test]
fn missing_axis() {
    let yaml = replace_once(BASE, "axis: [0, 1, 0], ", "");
    let (e, text) = load_error(&yaml, &[]);
    let (line, _) = position_of(&yaml, "name: spin");
    assert_at_line(
        &e,
        &text,
        line,
        &["joints[2]", "spin", "missing key `axis`"],
    );
}

#[test]
fn integrator_settings_are_checked() {
    let yaml = replace_once(
        BASE,
        "name: test_car\n",
        "name: test_car\nintegrator: {dt: -0.001}\n",
    );
    let (e, text) = load_error(&yaml, &[]);
    assert_at(&e, &text, &yaml, "-0.001", &["integrator.dt", "positive"]);
}

#[test]
fn spring_with_both_stiffness_and_table() {
    let yaml = replace_once(
        MACRO,
        "force: {table: tables/spring.csv}",
        "stiffness: 1.0, force: {table: tables/spring.csv}",
    );
    let (e, text) = load_macro_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "1.0, force",
        &["forces[0].stiffness", "spring", "not both"],
    );
}

// ---- table files -------------------------------------------------------------------------

/// The error is at the YAML `table:` value and names the CSV file (and its row, if given).
fn assert_table_error(
    yaml: &str,
    replace: &[(&str, &str)],
    needle: &str,
    csv: &str,
    extra: &[&str],
) {
    let (e, text) = load_macro_error(yaml, replace);
    let mut names = vec![csv];
    names.extend_from_slice(extra);
    assert_at(&e, &text, yaml, needle, &names);
    assert!(e.cause.is_some(), "the table error is kept as the cause");
}

#[test]
fn table_file_missing() {
    let yaml = replace_once(
        MACRO,
        "table: tables/corner.csv",
        "table: tables/nowhere.csv",
    );
    assert_table_error(
        &yaml,
        &[],
        "tables/nowhere.csv",
        "nowhere.csv",
        &["joints[1].table", "corner", "cannot read"],
    );
}

#[test]
fn table_file_unreadable() {
    // A folder where the file should be: it exists but cannot be read as a file.
    let yaml = replace_once(MACRO, "table: tables/corner.csv", "table: tables");
    assert_table_error(
        &yaml,
        &[],
        "tables}",
        "tables",
        &["joints[1].table", "cannot read"],
    );
}

#[test]
fn table_file_not_utf8() {
    let scratch = Scratch::new("binary");
    for (name, text) in macro_files() {
        scratch.write(name, &text);
    }
    std::fs::write(
        scratch.dir.join("tables/spring.csv"),
        b"deflection,force\n0,\xff\xfe\n1,2\n",
    )
    .unwrap();
    let path = scratch.write("model.yaml", MACRO);
    let e = load_model(&path).expect_err("binary table");
    let text = e.to_string();
    let (line, column) = position_of(MACRO, "tables/spring.csv");
    assert_eq!(e.place.line_column, Some((line, column)), "{text}");
    assert!(text.contains("spring.csv"), "{text}");
}

#[test]
fn table_file_non_numeric() {
    let csv = corner_csv().replace("-0.1,0.5,1.2", "-0.1,0.5,abc");
    assert_table_error(
        MACRO,
        &[("tables/corner.csv", &csv)],
        "tables/corner.csv",
        "corner.csv:5",
        &["abc", "joints[1].table"],
    );
}

#[test]
fn table_file_wrong_columns() {
    let csv = corner_csv().replace("zbar,steer,", "zbar,delta,");
    assert_table_error(
        MACRO,
        &[("tables/corner.csv", &csv)],
        "tables/corner.csv",
        "corner.csv:2",
        &["delta", "steer"],
    );
}

#[test]
fn spring_table_wrong_columns() {
    let csv = SPRING_CSV.replace("deflection,force", "travel,force");
    assert_table_error(
        MACRO,
        &[("tables/spring.csv", &csv)],
        "tables/spring.csv",
        "spring.csv:1",
        &["forces[0].force.table", "deflection", "travel"],
    );
}

#[test]
fn table_not_strictly_increasing() {
    let csv = "deflection,force\n-0.1,-3000\n0.0,0\n0.0,3000\n";
    assert_table_error(
        MACRO,
        &[("tables/spring.csv", csv)],
        "tables/spring.csv",
        "spring.csv:4",
        &["increasing"],
    );
}

#[test]
fn table_not_on_a_regular_grid() {
    let csv = "deflection,force\n-0.1,-3000\n0.0,0\n0.25,3000\n";
    assert_table_error(
        MACRO,
        &[("tables/spring.csv", csv)],
        "tables/spring.csv",
        "spring.csv:4",
        &["regular grid"],
    );
}

#[test]
fn signal_table_is_checked_with_its_columns() {
    let yaml = replace_once(MACRO, "gain: 0.05}", "table: tables/steer.csv}");
    let csv = "steering,steer\n-1,-0.05\n0,0\n1,0.05\n";
    // A valid signal table loads ...
    let scratch = Scratch::new("signal");
    for (name, text) in macro_files() {
        scratch.write(name, &text);
    }
    scratch.write("tables/steer.csv", csv);
    let path = scratch.write("model.yaml", &yaml);
    load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    // ... one with the wrong output column does not.
    let bad = csv.replace("steering,steer", "steering,angle");
    assert_table_error(
        &yaml,
        &[("tables/steer.csv", &bad)],
        "tables/steer.csv",
        "steer.csv:1",
        &["signals[0].table", "angle"],
    );
}

// ---- robustness ----------------------------------------------------------------------------

#[test]
fn truncated_model_files_are_errors_never_panics() {
    let scratch = Scratch::new("truncate");
    for (name, text) in macro_files() {
        scratch.write(name, &text);
    }
    // Every byte of the macro model, every third byte of the larger base model (some parser
    // errors take milliseconds to produce).
    for (base, name, stride) in [(BASE, "base.yaml", 3), (MACRO, "macro.yaml", 1)] {
        let mut errors = 0;
        let cuts = (0..base.len()).step_by(stride);
        let n = cuts.len();
        for cut in cuts {
            let path = scratch.write(name, &base[..cut]);
            match load_model(&path) {
                Ok(_) => {}
                Err(e) => {
                    errors += 1;
                    assert!(e.to_string().contains(name), "{e}");
                }
            }
        }
        // Only cuts that drop whole trailing entries of optional lists can still load.
        assert!(errors > n * 9 / 10, "{errors} of {n}");
    }
}

#[test]
fn truncated_table_files_are_errors_never_panics() {
    let scratch = Scratch::new("truncate_table");
    for (name, text) in macro_files() {
        scratch.write(name, &text);
    }
    let path = scratch.write("model.yaml", MACRO);
    let corner = corner_csv();
    let (line, column) = position_of(MACRO, "tables/corner.csv");
    for cut in 0..corner.len() {
        scratch.write("tables/corner.csv", &corner[..cut]);
        if let Err(e) = load_model(&path) {
            assert_eq!(e.place.line_column, Some((line, column)), "{e}");
            assert!(e.to_string().contains("corner.csv"), "{e}");
        }
    }
}

// ---- anti-roll bar ------------------------------------------------------------------------

/// BASE with an anti-roll bar between the suspension travel and the arm's hinge.
fn with_bar(bar: &str) -> String {
    replace_once(BASE, "road: {type", &format!("{bar}\nroad: {{type"))
}

const BAR: &str = "  - {name: roll_bar, type: anti_roll_bar, stiffness: 800.0, damping: 3.0,
     left: {coordinate: zs, lever_arm: 0.2}, right: {coordinate: psi, lever_arm: 0.3, motion_ratio: 0.5}}";

#[test]
fn anti_roll_bar_loads() {
    let scratch = Scratch::new("bar");
    let path = scratch.write("model.yaml", &with_bar(BAR));
    let model = load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    let ForceKind::AntiRollBar(bar) = &model.forces[5].kind else {
        panic!("{:?}", model.forces[5].kind)
    };
    assert_eq!(bar.coordinates, [6, 8]);
    assert_eq!((bar.stiffness, bar.damping), (800.0, 3.0));
    assert_eq!(bar.lever_arms, [0.2, 0.3]);
    assert_eq!(bar.motion_ratios, [1.0, 0.5]);
}

#[test]
fn anti_roll_bar_unknown_coordinate_is_located() {
    let yaml = with_bar(&replace_once(BAR, "coordinate: psi", "coordinate: zeta"));
    let (e, text) = load_error(&yaml, &[]);
    assert_at(&e, &text, &yaml, "zeta", &["roll_bar", "zeta", "zs", "psi"]);
}

#[test]
fn anti_roll_bar_on_one_coordinate_twice_is_an_error() {
    let yaml = with_bar(&replace_once(BAR, "coordinate: psi", "coordinate: zs "));
    let (e, text) = load_error(&yaml, &[]);
    assert_at(
        &e,
        &text,
        &yaml,
        "zs , lever_arm: 0.3",
        &["roll_bar", "zs", "two different"],
    );
}

#[test]
fn anti_roll_bar_negative_stiffness_is_located() {
    let yaml = with_bar(&replace_once(BAR, "stiffness: 800.0", "stiffness: -800.0"));
    let (e, text) = load_error(&yaml, &[]);
    assert_at(&e, &text, &yaml, "-800.0", &["roll_bar", "stiffness"]);
}

#[test]
fn anti_roll_bar_zero_lever_arm_and_missing_side_are_errors() {
    let yaml = with_bar(&replace_once(BAR, "lever_arm: 0.2", "lever_arm: 0.0"));
    let (e, text) = load_error(&yaml, &[]);
    assert_at(&e, &text, &yaml, "0.0}, right", &["roll_bar", "lever_arm"]);
    let yaml = with_bar(&replace_once(
        BAR,
        ", right: {coordinate: psi, lever_arm: 0.3, motion_ratio: 0.5}",
        "",
    ));
    let (_, text) = load_error(&yaml, &[]);
    assert!(
        text.contains("right") && text.contains("roll_bar"),
        "{text}"
    );
    // a key of another element type is refused
    let yaml = with_bar(&replace_once(BAR, "damping: 3.0", "free_length: 3.0"));
    let (e, text) = load_error(&yaml, &[]);
    assert_at(&e, &text, &yaml, "3.0,\n     left", &["free_length"]);
}
