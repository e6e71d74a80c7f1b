//! `vdyn sim --params PARAMS.yaml`: numbers of the model file overridden for one run (a
//! parameter study without editing the model). The file is a YAML (or JSON) mapping from a key
//! path of the model file to a number or a list of numbers:
//!
//! ```yaml
//! spring_fl.stiffness: 30000        # the element named spring_fl, its key `stiffness`
//! bodies.chassis.mass: 5200         # a path from a top-level key, items named by `name`
//! chassis.com: [0.1, 0, 0.9]        # a whole list
//! chassis.inertia.2: 4100           # one entry of a list, by index
//! gravity: [0, 0, -9.80665]
//! ```
//!
//! A path starts with a top-level key of the model file or with the name of a body, joint,
//! force, signal or input; a list item is named by its `name` or by its index. The key must
//! be a number (or a list of as many numbers) in the model file: anything else is an error
//! naming the key. The changed model is loaded as the file would be (every check of the
//! loader applies), and both solvers run it: the generated module still fits when only
//! numbers changed (its structure fingerprint, DESIGN §5), with the changed numbers as its
//! run-time parameters.

use std::path::Path;

use serde_json::Value;
use vdyn_formulation::model::Model;

use super::CmdError;

/// The lists whose items a path may name directly (`spring_fl.stiffness`).
const NAMED_LISTS: [&str; 5] = ["bodies", "joints", "forces", "signals", "inputs"];

/// The model file at `path`, with the numbers of the parameter file `params` (if any) in
/// place of its own.
pub fn load_model(path: &Path, params: Option<&Path>) -> Result<Model, CmdError> {
    // the file as written first: its own errors with its own lines and columns
    let model = vdyn_model::load_model(path)?;
    let Some(params) = params else {
        return Ok(model);
    };
    let read = |p: &Path| std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()));
    let overrides = parse_overrides(&read(params)?)
        .map_err(|e| format!("--params {}: {e}", params.display()))?;
    // untyped, a YAML 1.1 `y` would read as `true` (the coordinate named `y`): only `true`
    // and `false` are booleans here; the typed loader reads the rest as it reads the file
    let options = serde_saphyr::options! { strict_booleans: true };
    let mut document: Value = serde_saphyr::from_str_with_options(&read(path)?, options)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    for (key, value) in &overrides {
        apply(&mut document, key, value)
            .map_err(|e| format!("--params {}: `{key}`: {e}", params.display()))?;
    }
    // JSON is YAML: the changed document goes through the model loader unchanged
    let text = serde_json::to_string_pretty(&document)?;
    let base_dir = path.parent().unwrap_or(Path::new("."));
    vdyn_model::load_model_str(&text, path, base_dir).map_err(|e| {
        format!(
            "{} with the numbers of --params {}: {e}",
            path.display(),
            params.display()
        )
        .into()
    })
}

/// The `(key path, value)` pairs of a parameter file, in file order.
pub fn parse_overrides(text: &str) -> Result<Vec<(String, Value)>, String> {
    let value: Value = serde_saphyr::from_str(text).map_err(|e| e.to_string())?;
    let Value::Object(map) = value else {
        return Err("expected a mapping from model keys to numbers".into());
    };
    map.into_iter()
        .map(|(key, value)| {
            let numeric = match &value {
                Value::Number(_) => true,
                Value::Array(items) => items.iter().all(Value::is_number) && !items.is_empty(),
                _ => false,
            };
            if numeric {
                Ok((key, value))
            } else {
                Err(format!(
                    "`{key}`: expected a number or a list of numbers, not {value}"
                ))
            }
        })
        .collect()
}

/// Sets the number (or list of numbers) at `key` of the model document to `value`.
pub fn apply(document: &mut Value, key: &str, value: &Value) -> Result<(), String> {
    let segments: Vec<&str> = key.split('.').collect();
    if segments.iter().any(|s| s.is_empty()) {
        return Err("empty segment in the key path".into());
    }
    let mut at = start(document, segments[0])?;
    for (depth, segment) in segments.iter().enumerate().skip(1) {
        let here = segments[..depth].join(".");
        at = step(at, segment).map_err(|e| format!("{e} under `{here}`"))?;
    }
    match (&*at, value) {
        (Value::Number(_), Value::Number(_)) => {}
        (Value::Array(old), Value::Array(new))
            if old.len() == new.len() && old.iter().all(Value::is_number) => {}
        (Value::Array(old), Value::Array(new)) if old.iter().all(Value::is_number) => {
            return Err(format!(
                "the model has {} numbers here, the parameter file {}",
                old.len(),
                new.len()
            ))
        }
        (old, _) => {
            return Err(format!(
                "the model has {old} here, not a number (or list of numbers) of the same shape"
            ))
        }
    }
    *at = value.clone();
    Ok(())
}

/// The value a path's first segment names: a top-level key, or a named item of one of
/// [`NAMED_LISTS`].
fn start<'a>(document: &'a mut Value, segment: &str) -> Result<&'a mut Value, String> {
    let Value::Object(top) = document else {
        return Err("the model file is not a mapping".into());
    };
    if top.contains_key(segment) {
        return top
            .get_mut(segment)
            .ok_or_else(|| format!("no key `{segment}`"));
    }
    let mut found = Vec::new();
    for list in NAMED_LISTS {
        if let Some(Value::Array(items)) = top.get(list) {
            if items.iter().any(|item| named(item, segment)) {
                found.push(list);
            }
        }
    }
    match found.as_slice() {
        [list] => match top.get_mut(*list) {
            Some(Value::Array(items)) => items
                .iter_mut()
                .find(|item| named(item, segment))
                .ok_or_else(|| format!("no item `{segment}`")),
            _ => Err(format!("no list `{list}`")),
        },
        [] => Err(format!(
            "the model has no top-level key and no body, joint, force, signal or input named \
             `{segment}`"
        )),
        lists => Err(format!(
            "`{segment}` names items of {}: start the path with the list (`{}.{segment}`)",
            lists.join(" and "),
            lists[0]
        )),
    }
}

/// One step down a path: a key of a mapping, or an item of a list by `name` or index.
fn step<'a>(at: &'a mut Value, segment: &str) -> Result<&'a mut Value, String> {
    match at {
        Value::Object(map) => {
            let keys: Vec<String> = map.keys().cloned().collect();
            map.get_mut(segment)
                .ok_or_else(|| format!("no key `{segment}` (keys: {})", keys.join(", ")))
        }
        Value::Array(items) => {
            if let Ok(index) = segment.parse::<usize>() {
                let n = items.len();
                return items
                    .get_mut(index)
                    .ok_or_else(|| format!("index {index} out of a list of {n}"));
            }
            items
                .iter_mut()
                .find(|item| named(item, segment))
                .ok_or_else(|| format!("no item named `{segment}`"))
        }
        other => Err(format!("`{segment}`: {other} has no keys")),
    }
}

fn named(item: &Value, name: &str) -> bool {
    item.get("name").and_then(Value::as_str) == Some(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn document() -> Value {
        serde_saphyr::from_str(
            "name: m\ngravity: [0, 0, -9.81]\nbodies:\n  - {name: body, mass: 400.0, \
             com: [0, 0, 0]}\nforces:\n  - {name: spring, type: coordinate_spring, \
             stiffness: 20000.0}\n",
        )
        .unwrap()
    }

    #[test]
    fn a_path_names_an_element_or_a_top_level_key_and_sets_its_number() {
        let mut d = document();
        apply(&mut d, "spring.stiffness", &Value::from(30000.0)).unwrap();
        apply(&mut d, "bodies.body.com.2", &Value::from(0.1)).unwrap();
        apply(&mut d, "gravity", &serde_json::json!([0, 0, -9.8])).unwrap();
        assert_eq!(d["forces"][0]["stiffness"], 30000.0);
        assert_eq!(d["bodies"][0]["com"][2], 0.1);
        assert_eq!(d["gravity"][2], -9.8);
    }

    #[test]
    fn the_model_file_through_the_overrides_path_is_the_model_file() {
        let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let params = std::env::temp_dir().join(format!("vdyn-params-{}.yaml", std::process::id()));
        std::fs::write(&params, "{}\n").unwrap();
        for name in ["truck", "steered_knuckle", "tyre_rig"] {
            let path = root.join(format!("models/{name}.yaml"));
            let plain = format!("{:?}", load_model(&path, None).unwrap());
            let through = format!("{:?}", load_model(&path, Some(&params)).unwrap());
            let first = plain
                .bytes()
                .zip(through.bytes())
                .position(|(a, b)| a != b)
                .unwrap_or(plain.len().min(through.len()));
            let around =
                |s: &str| s[first.saturating_sub(200)..(first + 200).min(s.len())].to_string();
            assert!(
                plain == through,
                "{name}: {}\n  vs\n{}",
                around(&plain),
                around(&through)
            );
        }
        let _ = std::fs::remove_file(&params);
    }

    #[test]
    fn an_unknown_or_non_numeric_key_is_an_error_naming_it() {
        let mut d = document();
        let e = apply(&mut d, "spring.stifness", &Value::from(1.0)).unwrap_err();
        assert!(
            e.contains("no key `stifness`") && e.contains("stiffness"),
            "{e}"
        );
        let e = apply(&mut d, "sprung.stiffness", &Value::from(1.0)).unwrap_err();
        assert!(e.contains("`sprung`"), "{e}");
        let e = apply(&mut d, "spring.type", &Value::from(1.0)).unwrap_err();
        assert!(e.contains("not a number"), "{e}");
        let e = apply(&mut d, "gravity", &serde_json::json!([0, -9.8])).unwrap_err();
        assert!(e.contains("3 numbers"), "{e}");
        assert!(parse_overrides("spring.stiffness: soft").is_err());
    }
}
