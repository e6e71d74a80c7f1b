//! Writes the model format's reference from the schema code: `docs/model.schema.json` and
//! `docs/model-format.md` (`vdyn_model::reference`), which `tests/reference.rs` checks are
//! fresh. Run from anywhere: `cargo run --release -p vdyn-model --example model_reference`.

use std::path::Path;

use vdyn_model::reference;

fn main() -> std::io::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for (path, text) in [
        (reference::JSON_SCHEMA_PATH, reference::json_schema_text()),
        (reference::MARKDOWN_PATH, reference::markdown()),
    ] {
        std::fs::write(root.join(path), text)?;
        println!("wrote {path}");
    }
    Ok(())
}
