//! The model format's reference, generated from the schema structs ([`crate::schema`]): the
//! JSON Schema (`docs/model.schema.json`, for editors' YAML language servers) and the Markdown
//! reference (`docs/model-format.md`), both checked in and tested for freshness
//! (`tests/reference.rs`). The Markdown is written from the JSON Schema alone, by walking it
//! from the root: a key added to a schema struct with its doc comment appears in both without
//! touching this file.
//!
//! Conventions read from a field's doc comment (its JSON Schema `description`): a sentence
//! `Unit: ….` becomes `x-unit`, `Default: ….` the JSON Schema `default` when the value is JSON
//! or in backticks (`Default: \`linear\`.`), `x-default` (text) otherwise.

use schemars::generate::SchemaSettings;
use schemars::transform::{transform_subschemas, Transform};
use schemars::Schema;
use serde_json::{Map, Value};

use crate::schema::ModelFile;

/// Where the checked-in files live, relative to the workspace root.
pub const JSON_SCHEMA_PATH: &str = "docs/model.schema.json";
pub const MARKDOWN_PATH: &str = "docs/model-format.md";

/// The command that rewrites both files.
pub const REFRESH_COMMAND: &str = "cargo run --release -p vdyn-model --example model_reference";

/// The JSON Schema of a model file (draft 7: what YAML language servers read best).
pub fn json_schema() -> Value {
    let generator = SchemaSettings::draft07()
        .with_transform(UnitsAndDefaults)
        .into_generator();
    let mut schema = generator.into_root_schema_for::<ModelFile>();
    schema.insert(
        "$comment".into(),
        Value::String(format!(
            "Generated from vdyn-model/src/schema.rs by `{REFRESH_COMMAND}`; do not edit."
        )),
    );
    schema.to_value()
}

/// [`json_schema`] as the checked-in text (pretty, one trailing newline).
pub fn json_schema_text() -> String {
    let mut text = serde_json::to_string_pretty(&json_schema()).unwrap_or_default();
    text.push('\n');
    text
}

/// Lifts the `Unit:` and `Default:` sentences of descriptions into keywords.
#[derive(Debug, Clone)]
struct UnitsAndDefaults;

impl Transform for UnitsAndDefaults {
    fn transform(&mut self, schema: &mut Schema) {
        if let Some(Value::String(description)) = schema.get("description").cloned() {
            if let Some(unit) = sentence(&description, "Unit:") {
                schema.insert("x-unit".into(), Value::String(unit));
            }
            if let Some(default) = sentence(&description, "Default:") {
                let string = schema
                    .get("type")
                    .is_some_and(|t| t.to_string().contains("string"))
                    || schema.get("enum").is_some();
                match default_value(&default, string) {
                    Some(value) => schema.insert("default".into(), value),
                    None => schema.insert("x-default".into(), Value::String(default)),
                };
            }
        }
        transform_subschemas(self, schema);
    }
}

/// Where the sentence `marker …` is in a description: (marker start, value start, value end,
/// sentence end). The sentence ends at a `.` followed by whitespace or the end.
fn sentence_span(description: &str, marker: &str) -> Option<(usize, usize, usize, usize)> {
    let start = description.find(marker)?;
    let value_start = start + marker.len();
    let bytes = description.as_bytes();
    let mut value_end = description.len();
    for i in value_start..bytes.len() {
        if bytes[i] == b'.' && bytes.get(i + 1).is_none_or(|c| c.is_ascii_whitespace()) {
            value_end = i;
            break;
        }
    }
    let end = (value_end + 1).min(description.len());
    Some((start, value_start, value_end, end))
}

/// The text after `marker` up to the end of its sentence, if the description has one.
fn sentence(description: &str, marker: &str) -> Option<String> {
    let (_, a, b, _) = sentence_span(description, marker)?;
    let text = description[a..b]
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    (!text.is_empty()).then_some(text)
}

/// A default written as JSON (`0.001`, `false`, `[0, 0, -9.81]`), or in backticks: a JSON
/// value, or a string where the key is one (`` `linear` ``); `None`: prose (`min(5 mm,
/// length/4)`, `` `{type: flat, mu: 1}` `` YAML that is not JSON).
fn default_value(text: &str, string: bool) -> Option<Value> {
    match text.strip_prefix('`').and_then(|t| t.strip_suffix('`')) {
        Some(inner) => serde_json::from_str(inner)
            .ok()
            .or_else(|| string.then(|| Value::String(inner.to_string()))),
        None => serde_json::from_str(text).ok(),
    }
}

/// The description without the sentences the table shows in their own columns.
fn prose(description: &str) -> String {
    let mut text = description.to_string();
    for marker in ["Unit:", "Default:"] {
        if let Some((start, _, _, end)) = sentence_span(&text, marker) {
            text.replace_range(start..end, "");
        }
    }
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The Markdown reference (`docs/model-format.md`), from [`json_schema`].
pub fn markdown() -> String {
    let schema = json_schema();
    let definitions = schema
        .get("definitions")
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default();
    // Sections in the order the root's walk first meets them, with every key path that leads
    // to each.
    let mut order: Vec<(String, Vec<String>)> = vec![("ModelFile".into(), vec![String::new()])];
    collect_paths(&schema, "", &definitions, &mut order);

    let mut out = String::new();
    let title = schema
        .get("title")
        .and_then(Value::as_str)
        .unwrap_or("vdyn model file");
    out.push_str(&format!("# The {title} format\n\n"));
    out.push_str(&format!(
        "<!-- Generated from vdyn-model/src/schema.rs by `{REFRESH_COMMAND}`; do not edit. -->\n\n"
    ));
    out.push_str(&prose(text(&schema, "description")));
    out.push_str("\n\n");
    out.push_str(EDITORS);
    out.push_str("## Contents\n\n");
    for (name, paths) in &order {
        out.push_str(&format!(
            "- [{}](#{})\n",
            section_title(name, paths),
            anchor(name)
        ));
    }
    out.push('\n');
    for (name, paths) in &order {
        let def = if name == "ModelFile" {
            &schema
        } else {
            match definitions.get(name) {
                Some(d) => d,
                None => continue,
            }
        };
        out.push_str(&format!(
            "<a id=\"{}\"></a>\n\n## {}\n\n",
            anchor(name),
            section_title(name, paths)
        ));
        if name != "ModelFile" {
            let description = prose(text(def, "description"));
            if !description.is_empty() {
                out.push_str(&description);
                out.push_str("\n\n");
            }
        }
        object_table(&mut out, def);
        kinds(&mut out, def);
    }
    out
}

const EDITORS: &str = "## Editor support\n\n\
The JSON Schema of the format, [`model.schema.json`](model.schema.json), is generated from the \
same code as this page. A YAML language server (for example redhat's `yaml-language-server`, \
used by the VS Code YAML extension, Neovim, Helix and others) gives completion, hover \
documentation and errors from it when the model file's first line names it:\n\n\
```yaml\n\
# yaml-language-server: $schema=../docs/model.schema.json\n\
```\n\n\
(the path is relative to the YAML file; the bundled `models/*.yaml` start with this line). \
The schema checks keys, types, required keys per `type`, enumerations and simple bounds; the \
loader (`vdyn eval`, `vdyn sim`, `vdyn-gen`) checks everything else (names that resolve, the \
joint tree, tables, inertia) and reports each mistake with file:line:column.\n\n";

fn text<'a>(value: &'a Value, key: &str) -> &'a str {
    value.get(key).and_then(Value::as_str).unwrap_or("")
}

fn anchor(name: &str) -> String {
    name.to_lowercase()
}

fn section_title(name: &str, paths: &[String]) -> String {
    if name == "ModelFile" {
        return "Top level".into();
    }
    let keys: Vec<String> = paths.iter().map(|p| format!("`{p}`")).collect();
    format!("{} ({name})", keys.join(", "))
}

/// The definition a property refers to (through `$ref`, `allOf`, `anyOf` with null, array
/// items), with `[]` for each list level on the way.
fn referenced(property: &Value) -> Option<(String, String)> {
    if let Some(r) = property.get("$ref").and_then(Value::as_str) {
        return Some((r.rsplit('/').next()?.to_string(), String::new()));
    }
    for key in ["allOf", "anyOf", "oneOf"] {
        if let Some(list) = property.get(key).and_then(Value::as_array) {
            for v in list {
                if let Some(found) = referenced(v) {
                    return Some(found);
                }
            }
        }
    }
    if let Some(items) = property.get("items") {
        if items.is_object() {
            let (name, suffix) = referenced(items)?;
            return Some((name, format!("[]{suffix}")));
        }
    }
    None
}

/// A record's properties in reading order: its required keys as declared (serde_json sorts
/// the others), then the rest alphabetically.
fn ordered_properties(def: &Value) -> Vec<(&String, &Value)> {
    let Some(properties) = def.get("properties").and_then(Value::as_object) else {
        return Vec::new();
    };
    let required: Vec<&str> = def
        .get("required")
        .and_then(Value::as_array)
        .map(|r| r.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let mut keys: Vec<(&String, &Value)> = Vec::new();
    for r in &required {
        if let Some((k, v)) = properties.get_key_value(*r) {
            keys.push((k, v));
        }
    }
    for (k, v) in properties {
        if !required.contains(&k.as_str()) {
            keys.push((k, v));
        }
    }
    keys
}

fn collect_paths(
    def: &Value,
    prefix: &str,
    definitions: &Map<String, Value>,
    order: &mut Vec<(String, Vec<String>)>,
) {
    for (key, property) in ordered_properties(def) {
        let Some((name, suffix)) = referenced(property) else {
            continue;
        };
        let path = if prefix.is_empty() {
            format!("{key}{suffix}")
        } else {
            format!("{prefix}.{key}{suffix}")
        };
        match order.iter_mut().find(|(n, _)| *n == name) {
            Some((_, paths)) => paths.push(path),
            None => {
                order.push((name.clone(), vec![path.clone()]));
                if let Some(sub) = definitions.get(&name) {
                    collect_paths(sub, &path, definitions, order);
                }
            }
        }
    }
}

/// A property's type in words: `number`, `string`, `3 numbers`, `list of [Body](#bodyfile)`.
fn type_name(property: &Value) -> String {
    if let Some(r) = property.get("$ref").and_then(Value::as_str) {
        let name = r.rsplit('/').next().unwrap_or(r);
        return format!("[{name}](#{})", anchor(name));
    }
    if let Some(c) = property.get("const") {
        return format!("`{c}`");
    }
    if let Some(values) = property.get("enum").and_then(Value::as_array) {
        let names: Vec<String> = values
            .iter()
            .filter(|v| !v.is_null())
            .map(|v| format!("`{}`", v.as_str().map_or(v.to_string(), str::to_string)))
            .collect();
        return names.join(" | ");
    }
    for key in ["allOf", "anyOf", "oneOf"] {
        if let Some(list) = property.get(key).and_then(Value::as_array) {
            let names: Vec<String> = list
                .iter()
                .filter(|v| v.get("type").and_then(Value::as_str) != Some("null"))
                .map(type_name)
                .collect();
            return names.join(" or ");
        }
    }
    let types: Vec<&str> = match property.get("type") {
        Some(Value::String(t)) => vec![t.as_str()],
        Some(Value::Array(ts)) => ts.iter().filter_map(Value::as_str).collect(),
        _ => vec![],
    };
    let types: Vec<&str> = types.into_iter().filter(|t| *t != "null").collect();
    match types.as_slice() {
        ["array"] => {
            let items = property.get("items").map(type_name).unwrap_or_default();
            let (min, max) = (
                property.get("minItems").and_then(Value::as_u64),
                property.get("maxItems").and_then(Value::as_u64),
            );
            match (min, max) {
                (Some(a), Some(b)) if a == b => format!("{a} {items}s"),
                _ => format!("list of {items}"),
            }
        }
        [t] => t.to_string(),
        [] => "any".into(),
        ts => ts.join(" or "),
    }
}

/// `> 0`, `≥ 1, ≤ 16` from the numeric keywords.
fn bounds(property: &Value) -> String {
    let mut parts = Vec::new();
    for (key, sign) in [
        ("exclusiveMinimum", ">"),
        ("minimum", "≥"),
        ("exclusiveMaximum", "<"),
        ("maximum", "≤"),
    ] {
        if let Some(v) = property.get(key) {
            parts.push(format!("{sign} {v}"));
        }
    }
    parts.join(", ")
}

fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

fn object_table(out: &mut String, def: &Value) {
    let properties = ordered_properties(def);
    if properties.is_empty() {
        return;
    }
    let required: Vec<&str> = def
        .get("required")
        .and_then(Value::as_array)
        .map(|r| r.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let kinds = def.get("x-kinds").and_then(Value::as_array);
    out.push_str("| Key | Type | Required | Default | Unit | Description |\n");
    out.push_str("| --- | --- | --- | --- | --- | --- |\n");
    for (key, property) in properties {
        let needed = if required.contains(&key.as_str()) {
            "yes".to_string()
        } else if let Some(kinds) = kinds {
            kinds_of_key(kinds, key)
        } else {
            "no".to_string()
        };
        let default = match (property.get("default"), property.get("x-default")) {
            (Some(v), _) => format!("`{}`", compact(v)),
            (None, Some(Value::String(t))) => t.clone(),
            _ => String::new(),
        };
        let mut ty = type_name(property);
        let b = bounds(property);
        if !b.is_empty() {
            ty = format!("{ty} ({b})");
        }
        out.push_str(&format!(
            "| `{key}` | {} | {} | {} | {} | {} |\n",
            cell(&ty),
            cell(&needed),
            cell(&default),
            cell(text(property, "x-unit")),
            cell(&prose(text(property, "description")))
        ));
    }
    out.push('\n');
}

/// In which types of a typed record a key is required, one of a choice, or optional.
fn kinds_of_key(kinds: &[Value], key: &str) -> String {
    let has = |kind: &Value, list: &str| {
        kind.get(list)
            .and_then(Value::as_array)
            .is_some_and(|l| l.iter().any(|k| k.as_str() == Some(key)))
    };
    let mut parts = Vec::new();
    for kind in kinds {
        let name = text(kind, "name");
        if has(kind, "required") {
            parts.push(format!("{name}: yes"));
        } else if has(kind, "one_of") {
            parts.push(format!("{name}: one of"));
        } else if has(kind, "optional") {
            parts.push(format!("{name}: no"));
        }
    }
    if parts.is_empty() {
        "no (every type)".into()
    } else {
        parts.join("; ")
    }
}

/// The per-type subsections of a typed record (`x-kinds`).
fn kinds(out: &mut String, def: &Value) {
    let Some(kinds) = def.get("x-kinds").and_then(Value::as_array) else {
        return;
    };
    for kind in kinds {
        out.push_str(&format!("### `type: {}`\n\n", text(kind, "name")));
        out.push_str(text(kind, "description"));
        out.push_str("\n\n");
        let list = |name: &str| -> Vec<String> {
            kind.get(name)
                .and_then(Value::as_array)
                .map(|l| {
                    l.iter()
                        .filter_map(Value::as_str)
                        .map(|k| format!("`{k}`"))
                        .collect()
                })
                .unwrap_or_default()
        };
        let (required, one_of, optional) = (list("required"), list("one_of"), list("optional"));
        if required.is_empty() && one_of.is_empty() && optional.is_empty() {
            out.push_str("- No keys besides the common ones.\n");
        }
        if !required.is_empty() {
            out.push_str(&format!("- Required: {}.\n", required.join(", ")));
        }
        if !one_of.is_empty() {
            out.push_str(&format!("- Exactly one of: {}.\n", one_of.join(", ")));
        }
        if !optional.is_empty() {
            out.push_str(&format!("- Optional: {}.\n", optional.join(", ")));
        }
        out.push('\n');
    }
}

/// JSON on one line with a space after commas (`[0, 0, -9.81]`).
fn compact(value: &Value) -> String {
    match value {
        Value::Array(items) => format!(
            "[{}]",
            items.iter().map(compact).collect::<Vec<_>>().join(", ")
        ),
        Value::String(s) if s.is_empty() => "\"\"".into(),
        Value::String(s) => s.clone(),
        v => v.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_and_default_sentences_are_read_and_stripped() {
        let d = "Time step; > 0.\nUnit: s. Default: 0.001.";
        assert_eq!(sentence(d, "Unit:").as_deref(), Some("s"));
        assert_eq!(sentence(d, "Default:").as_deref(), Some("0.001"));
        assert_eq!(prose(d), "Time step; > 0.");
        let d = "Flanks.\nUnit: m. Default: min(5 mm, length/4).";
        assert_eq!(
            sentence(d, "Default:").as_deref(),
            Some("min(5 mm, length/4)")
        );
        assert_eq!(default_value("min(5 mm, length/4)", false), None);
        assert_eq!(
            default_value("`[0, 0, -9.81]`", false),
            Some(serde_json::json!([0, 0, -9.81]))
        );
        assert_eq!(
            default_value("`linear`", true),
            Some(Value::String("linear".into()))
        );
        assert_eq!(default_value("`{type: flat, mu: 1}`", false), None);
        assert_eq!(
            default_value("1.206", false),
            Some(serde_json::json!(1.206))
        );
        assert_eq!(prose("No unit here."), "No unit here.");
    }

    #[test]
    fn defaults_land_in_the_schema() {
        let schema = json_schema();
        let air = &schema["definitions"]["ForceFile"]["properties"]["air_density"];
        assert_eq!(air["default"], serde_json::json!(1.206), "{air}");
        assert_eq!(air["x-unit"], "kg/m³", "{air}");
        let edge = &schema["definitions"]["RoadFile"]["properties"]["edge"];
        assert_eq!(edge["x-default"], "min(5 mm, length/4)", "{edge}");
    }
}
