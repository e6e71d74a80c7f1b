//! vdyn-runtime: what every vdyn model links against. It knows nothing of YAML or of code
//! generation: models arrive as plain data ([`model::Model`]).

pub mod metrics;
pub mod model;
pub mod replay;
pub mod table;

pub use nalgebra;
