//! The model format's reference (`docs/model.schema.json`, `docs/model-format.md`) is fresh,
//! the JSON Schema accepts every bundled model and rejects what the loader rejects, and the
//! per-type key lists of the schema (`schema::{JOINT,FORCE,ROAD}_KINDS`) are the loader's.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde_json::Value;
use vdyn_model::reference;
use vdyn_model::schema::{
    ElementKind, FORCE_COMMON, FORCE_KINDS, JOINT_COMMON, JOINT_KINDS, ROAD_COMMON, ROAD_KINDS,
};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn the_checked_in_reference_is_fresh() {
    for (path, text) in [
        (reference::JSON_SCHEMA_PATH, reference::json_schema_text()),
        (reference::MARKDOWN_PATH, reference::markdown()),
    ] {
        let on_disk = std::fs::read_to_string(root().join(path)).unwrap_or_default();
        assert!(
            on_disk == text,
            "{path} is stale (the schema code changed): regenerate it with `{}`",
            reference::REFRESH_COMMAND
        );
    }
}

fn validator() -> jsonschema::Validator {
    jsonschema::validator_for(&reference::json_schema()).expect("the schema compiles")
}

/// YAML as an editor's language server sees it: the YAML 1.2 core schema, where only
/// `true`/`false` are booleans (a coordinate named `y` is a string, as the loader reads it).
fn yaml_to_json(text: &str) -> Value {
    let options = serde_saphyr::options! { strict_booleans: true };
    serde_saphyr::from_str_with_options::<Value>(text, options).expect("YAML")
}

fn errors(validator: &jsonschema::Validator, instance: &Value) -> Vec<String> {
    validator
        .iter_errors(instance)
        .map(|e| format!("{}: {e}", e.instance_path()))
        .collect()
}

fn bundled_models() -> Vec<PathBuf> {
    let mut models: Vec<PathBuf> = std::fs::read_dir(root().join("models"))
        .expect("models/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    models.sort();
    assert!(models.len() >= 5, "{models:?}");
    models
}

#[test]
fn every_bundled_model_validates_and_names_the_schema() {
    let validator = validator();
    for path in bundled_models() {
        let text = std::fs::read_to_string(&path).expect("readable");
        let errors = errors(&validator, &yaml_to_json(&text));
        assert!(errors.is_empty(), "{}: {errors:#?}", path.display());
        assert_eq!(
            text.lines().next(),
            Some("# yaml-language-server: $schema=../docs/model.schema.json"),
            "{}: the first line names the schema for editors",
            path.display()
        );
    }
}

const PENDULUM: &str = "vdyn: 1\nname: pendulum\n\
    bodies:\n  - {name: b, mass: 1.0, com: [0, 0, -1], inertia: [0.1, 0.1, 0.1, 0, 0, 0]}\n\
    joints:\n  - {name: j, type: revolute, parent: ground, child: b, axis: [0, 1, 0], coordinates: [q]}\n";

fn load(text: &str) -> Result<vdyn_formulation::model::Model, vdyn_model::ModelFileError> {
    vdyn_model::load_model_str(text, Path::new("m.yaml"), Path::new("."))
}

#[test]
fn a_misspelled_key_is_rejected_by_the_schema_and_the_loader() {
    let validator = validator();
    assert!(load(PENDULUM).is_ok());
    assert!(errors(&validator, &yaml_to_json(PENDULUM)).is_empty());
    for wrong in [
        PENDULUM.replace("name: pendulum", "nmae: pendulum"),
        PENDULUM.replace("mass: 1.0", "mas: 1.0"),
        format!("{PENDULUM}integrator: {{dt: 0.001, max_iteration: 3}}\n"),
        format!("{PENDULUM}road: {{type: flat, slop: 0.1}}\n"),
        // A key of another joint type.
        PENDULUM.replace("axis: [0, 1, 0]", "axis: [0, 1, 0], table: t.csv"),
        // A key of another force type.
        format!(
            "{PENDULUM}forces:\n  - {{name: s, type: coordinate_spring, coordinate: q, \
             stiffness: 1, cd: 0.3}}\n"
        ),
        // A value outside its enumeration.
        format!(
            "{PENDULUM}signals: []\ninputs: [{{name: u}}]\nforces: []\nroad: {{type: height_grid, \
             file: g.csv, interpolation: cubic}}\n"
        ),
    ] {
        assert!(load(&wrong).is_err(), "the loader accepts:\n{wrong}");
        assert!(
            !errors(&validator, &yaml_to_json(&wrong)).is_empty(),
            "the schema accepts:\n{wrong}"
        );
    }
    // A required key of the type is missing, or both of an exactly-one-of pair are given.
    for wrong in [
        PENDULUM.replace("axis: [0, 1, 0], ", ""),
        format!(
            "{PENDULUM}forces:\n  - {{name: s, type: coordinate_spring, coordinate: q, \
             stiffness: 1, force: {{table: s.csv}}}}\n"
        ),
        format!("{PENDULUM}inputs: [{{name: u}}]\nsignals: [{{name: s, from: u}}]\n"),
    ] {
        assert!(load(&wrong).is_err(), "the loader accepts:\n{wrong}");
        assert!(
            !errors(&validator, &yaml_to_json(&wrong)).is_empty(),
            "the schema accepts:\n{wrong}"
        );
    }
}

/// A key of the record's schema that a type does not accept, with a value of its type (a
/// number, a string, an enumeration's first value, three numbers).
fn foreign_key(properties: &serde_json::Map<String, Value>, allowed: &BTreeSet<&str>) -> String {
    for (key, p) in properties {
        if allowed.contains(key.as_str()) {
            continue;
        }
        let types = p["type"].to_string();
        if let Some(first) = p["enum"].get(0) {
            return format!("{key}: {first}");
        }
        if types.contains("array") {
            if p["maxItems"] == 3 {
                return format!("{key}: [0, 0, 1]");
            }
        } else if types.contains("number") || types.contains("integer") {
            return format!("{key}: 1");
        } else if types.contains("string") {
            return format!("{key}: x");
        }
    }
    panic!("no foreign key of a simple type among {properties:?}")
}

/// The keys the loader says a type accepts, from its error on a key of another type
/// ("`k` is not a key of this type (its keys: a, b, c)").
fn loader_keys(text: &str) -> BTreeSet<String> {
    let message = load(text).expect_err("a foreign key").to_string();
    let list = message
        .split("(its keys: ")
        .nth(1)
        .and_then(|rest| rest.split(')').next())
        .unwrap_or_else(|| panic!("not an unknown-key error: {message}"));
    list.split(", ").map(str::to_string).collect()
}

fn check_kinds(
    definition: &str,
    common: &[&'static str],
    kinds: &[ElementKind],
    model: impl Fn(&str, &str) -> String,
) {
    let schema = reference::json_schema();
    let properties = schema["definitions"][definition]["properties"]
        .as_object()
        .expect("properties")
        .clone();
    for kind in kinds {
        let allowed: BTreeSet<&str> = common.iter().copied().chain(kind.keys()).collect();
        for key in &allowed {
            assert!(
                properties.contains_key(*key),
                "{definition} type `{}`: `{key}` is not a field",
                kind.name
            );
        }
        let text = model(kind.name, &foreign_key(&properties, &allowed));
        let loader: BTreeSet<String> = loader_keys(&text);
        let schema: BTreeSet<String> = allowed.iter().map(|k| k.to_string()).collect();
        assert_eq!(
            loader, schema,
            "{definition} type `{}`: the loader's keys (left) are not the schema's \
             (vdyn-model/src/schema.rs {definition} kinds, right)",
            kind.name
        );
    }
}

#[test]
fn the_schema_types_take_the_keys_the_loader_takes() {
    check_kinds("JointFile", JOINT_COMMON, JOINT_KINDS, |kind, extra| {
        PENDULUM.replace(
            "type: revolute, parent: ground, child: b, axis: [0, 1, 0], coordinates: [q]",
            &format!("type: {kind}, parent: ground, child: b, coordinates: [q], {extra}"),
        )
    });
    check_kinds("ForceFile", FORCE_COMMON, FORCE_KINDS, |kind, extra| {
        format!("{PENDULUM}forces:\n  - {{name: f, type: {kind}, {extra}}}\n")
    });
    check_kinds("RoadFile", ROAD_COMMON, ROAD_KINDS, |kind, extra| {
        format!("{PENDULUM}road: {{type: {kind}, {extra}}}\n")
    });
    // Every type the loader knows is in the schema: an unknown type's error lists them.
    for (text, kinds) in [
        (
            PENDULUM.replace("type: revolute", "type: hinge"),
            JOINT_KINDS,
        ),
        (
            format!("{PENDULUM}forces:\n  - {{name: f, type: magnet}}\n"),
            FORCE_KINDS,
        ),
        (format!("{PENDULUM}road: {{type: ice}}\n"), ROAD_KINDS),
    ] {
        let message = load(&text).expect_err("unknown type").to_string();
        let listed: BTreeSet<&str> = message
            .split("(known types: ")
            .nth(1)
            .and_then(|rest| rest.split(')').next())
            .unwrap_or_else(|| panic!("{message}"))
            .split(", ")
            .collect();
        let ours: BTreeSet<&str> = kinds.iter().map(|k| k.name).collect();
        assert_eq!(
            listed, ours,
            "the loader's types (left), the schema's (right)"
        );
    }
}

#[test]
fn every_key_is_documented() {
    let schema = reference::json_schema();
    let mut missing = Vec::new();
    let mut check = |owner: &str, def: &Value| {
        if let Some(properties) = def["properties"].as_object() {
            for (key, p) in properties {
                if p["description"]
                    .as_str()
                    .is_none_or(|d| d.trim().is_empty())
                {
                    missing.push(format!("{owner}.{key}"));
                }
            }
        }
    };
    check("ModelFile", &schema);
    for (name, def) in schema["definitions"].as_object().expect("definitions") {
        check(name, def);
    }
    assert!(
        missing.is_empty(),
        "keys without a doc comment in vdyn-model/src/schema.rs: {missing:?}"
    );
}
