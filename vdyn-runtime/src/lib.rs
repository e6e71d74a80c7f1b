//! vdyn-runtime: what every vdyn model links against. It knows nothing of YAML or of code
//! generation: models arrive as plain data ([`model::Model`]).
//!
//! The generic (reference) solver: [`data::Data`] (workspace), [`evaluate::evaluate`]
//! (`M`, `Q`, `K`, `C`), [`integrator::step`] (trapezoidal rule + Newton) and
//! [`settle::settle`] (static equilibrium).

pub mod contact;
pub mod context;
pub mod data;
pub mod dynamics;
pub mod energy;
pub mod enveloping;
pub mod error;
pub mod evaluate;
pub mod forces;
pub mod integrator;
pub mod joint;
pub mod kinematics;
pub mod linear_solve;
pub mod maneuver;
pub mod mass_matrix;
pub mod math;
pub mod metrics;
pub mod model;
pub mod replay;
pub mod road;
pub mod scalar;
pub mod settle;
pub mod signal;
pub mod spatial;
pub mod table;
pub mod tyre;
pub mod tyre_force;

pub use data::Data;
pub use dynamics::{Dynamics, GenericSimulation};
pub use error::SolverError;
pub use evaluate::{evaluate, evaluate_force_element};
pub use integrator::{step, State, StepReport};
pub use scalar::Scalar;
pub use settle::{settle, SettleOptions, Settled};
pub use signal::InputSample;

pub use nalgebra;
