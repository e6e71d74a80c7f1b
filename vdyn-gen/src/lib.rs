//! vdyn-gen: the compiler. YAML model -> validated [`vdyn_runtime::model::Model`] ->
//! kinematic tree (petgraph) -> sparsity analysis -> emitters.

pub mod analysis;
pub mod codegen;
pub mod fmu;
pub mod model_file;
pub mod report;

pub use analysis::Analysis;
pub use model_file::{load_model, load_model_str, ModelFileError, Place};
