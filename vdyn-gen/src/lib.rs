//! vdyn-gen: the compiler. YAML model -> validated [`vdyn_runtime::model::Model`] ->
//! kinematic tree (petgraph) -> sparsity analysis -> emitters.

pub mod analysis;
pub mod codegen;
pub mod fmu;
pub mod report;

pub use analysis::Analysis;
// The model-file loader is its own crate (vdyn-model), re-exported for the compiler's callers.
pub use vdyn_model::{self as model_file, load_model, load_model_str, ModelFileError, Place};
