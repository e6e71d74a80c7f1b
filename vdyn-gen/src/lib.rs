//! vdyn-gen: the compiler. YAML model -> validated [`vdyn_formulation::model::Model`] ->
//! kinematic tree (petgraph) -> sparsity analysis -> emitters.
//!
//! `DESIGN §N` in this crate's comments means section N of docs/DESIGN.md; `seed eq. N` an
//! equation of Parra et al., IEEE Access 8 (2020).

pub mod analysis;
pub mod codegen;
pub mod fmu;
pub mod report;

pub use analysis::Analysis;
// The model-file loader is its own crate (vdyn-model), re-exported for the compiler's callers.
pub use vdyn_model::{self as model_file, load_model, load_model_str, ModelFileError, Place};
