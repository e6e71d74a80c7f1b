//! vdyn-runtime: the small runtime that generated code links (crate `vdyn-generated` and every
//! module vdyn-gen emits). It knows nothing of models, YAML or code generation and depends on
//! no other vdyn crate.
//!
//! What it holds: the [`Scalar`] trait, tables ([`table`], their data files [`table_data`]),
//! tyres ([`tyre`], the Magic Formula generic over the scalar, and the contact element
//! [`tyre_force`]), roads ([`road`], [`contact`], [`enveloping`]), the [`Dynamics`] interface
//! and its helpers ([`dynamics`]), the step inputs ([`InputSample`]), the Newton step written
//! once in [`step_driver::trapezoidal_step`] for the generic solver and every generated module
//! (its [`StepReport`], the dense LU of [`linear_solve`]), and [`SolverError`]. Its C twin is
//! `c/` (`vdyn_step.c`, `vdyn_settle.c`, the tables, tyres and roads in C).
//!
//! The simulation around a generated module's kernels (settings, state, step, `Dynamics`) is
//! written once, generic over the model, in [`compiled`].
//!
//! The formulation generic over the scalar and the generic solver built on it are crate
//! `vdyn-formulation`, which depends on this one.
//!
//! `DESIGN §N` in this crate's comments means section N of docs/DESIGN.md; `seed eq. N` an
//! equation of Parra et al., IEEE Access 8 (2020).

pub mod compiled;
pub mod contact;
pub mod dynamics;
pub mod enveloping;
pub mod error;
pub mod events;
pub mod files;
pub mod linear_solve;
pub mod parameter_values;
pub mod physical;
pub mod road;
pub mod sample;
pub mod scalar;
pub mod step_driver;
pub mod table;
pub mod table_data;
pub mod tyre;
pub mod tyre_force;

pub use dynamics::Dynamics;
pub use error::SolverError;
pub use sample::InputSample;
pub use scalar::Scalar;
pub use step_driver::StepReport;

pub use nalgebra;
