//! vdyn-model: the YAML model file (DESIGN §2): reading it ([`schema`]), checking it and
//! building the runtime model ([`build`]), and its errors with file:line:column ([`error`]).
//! [`load_model`] is what `vdyn eval`, `vdyn sim` and the compiler (`vdyn-gen`) call to read
//! a model; it needs only `vdyn-formulation`, so reading YAML does not link the compiler.

pub mod build;
pub mod error;
pub mod inertia;
pub mod schema;
mod topology;

use std::path::Path;

use vdyn_formulation::model::Model;

pub use error::{ModelFileError, Place};

/// Reads, checks and builds a model. Relative paths in the file (tables, `.tir` files) are
/// relative to the file's folder.
pub fn load_model(path: &Path) -> Result<Model, ModelFileError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        ModelFileError::new(
            path,
            Place::key_path(""),
            format!("cannot read the model file: {e}"),
        )
        .with_cause(e)
    })?;
    let base_dir = path.parent().unwrap_or(Path::new("."));
    load_model_str(&text, path, base_dir)
}

/// Checks and builds a model from YAML text. `path_for_messages` names the file in errors;
/// `base_dir` is where relative table and `.tir` paths start.
pub fn load_model_str(
    text: &str,
    path_for_messages: &Path,
    base_dir: &Path,
) -> Result<Model, ModelFileError> {
    let options = serde_saphyr::options! { with_snippet: false };
    let file: schema::ModelFile = serde_saphyr::from_str_with_options(text, options)
        .map_err(|e| ModelFileError::from_yaml(path_for_messages, &e))?;
    let builder = build::Builder {
        file: path_for_messages,
        base_dir,
    };
    build::build(&builder, file)
}
