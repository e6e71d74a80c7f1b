//! vdyn-runtime: what every vdyn model links against. It knows nothing of YAML or of code
//! generation: models arrive as plain data ([`model::Model`]).
//!
//! What generated code links: tables ([`table`]), tyres ([`tyre`], the contact element
//! [`tyre_force`]), roads ([`road`], [`contact`], [`enveloping`]), the [`Dynamics`] interface
//! and its [`StepReport`]. The vehicle's roles ([`vehicle`]), its settled initial state
//! ([`initial_state`]) and the output channels ([`outputs`]) are physics the compiler,
//! `vdyn bench` and the maneuvers (crate `vdyn-maneuver`) share.
//!
//! The generic (reference) solver: [`data::Data`] (workspace), [`evaluate::evaluate`]
//! (`M`, `Q`, `K`, `C`), [`integrator::step`] (trapezoidal rule + Newton) and
//! [`settle::settle`] (static equilibrium). The Newton step itself is written once, in
//! [`step_driver::trapezoidal_step`], for the generic solver and every generated module (its C
//! twin is `c/vdyn_step.c`).
//!
//! `DESIGN §N` in this crate's comments means section N of docs/DESIGN.md; `seed eq. N` an
//! equation of Parra et al., IEEE Access 8 (2020).

pub mod contact;
pub mod context;
pub mod data;
pub mod dynamics;
pub mod energy;
pub mod enveloping;
pub mod error;
pub mod evaluate;
pub mod files;
pub mod forces;
pub mod initial_state;
pub mod integrator;
pub mod joint;
pub mod kinematics;
pub mod linear_solve;
pub mod mass_matrix;
pub mod math;
pub mod model;
pub mod outputs;
pub mod road;
pub mod scalar;
pub mod settle;
pub mod signal;
pub mod spatial;
pub mod step_driver;
pub mod table;
pub mod table_data;
pub mod tyre;
pub mod tyre_force;
pub mod vehicle;

pub use data::Data;
pub use dynamics::{Dynamics, GenericSimulation};
pub use error::SolverError;
pub use evaluate::{evaluate, evaluate_force_element};
pub use integrator::{step, State, StepReport};
pub use scalar::Scalar;
pub use settle::{settle, SettleOptions, Settled};
pub use signal::InputSample;

pub use nalgebra;
