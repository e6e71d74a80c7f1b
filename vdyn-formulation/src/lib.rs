//! vdyn-formulation: the semi-recursive formulation generic over the scalar and the generic
//! (reference) f64 solver built on it. Models arrive as plain data ([`model::Model`]); it knows
//! nothing of YAML or of code generation. Linked by the maneuvers (`vdyn-maneuver`), the model
//! loader (`vdyn-model`), the compiler (`vdyn-gen`, which traces this code over its symbolic
//! scalar) and the CLI; never by generated code, which links `vdyn-runtime` alone.
//!
//! The formulation: the model's numbers and tables ([`context`], [`signal`]), joints and
//! macro-joints ([`joint`]), the forward pass ([`kinematics`]), the mass matrix
//! ([`mass_matrix`]), the force elements with their tangents ([`forces`]), the vehicle's roles
//! ([`vehicle`]), its settled initial state ([`initial_state`]) and the output channels
//! ([`outputs`]), physics the compiler, `vdyn bench` and the maneuvers share.
//!
//! The generic solver: [`data::Data`] (workspace), [`evaluate::evaluate`] (`M`, `Q`, `K`, `C`),
//! [`integrator::step`] (trapezoidal rule + Newton, through the runtime's
//! [`step_driver::trapezoidal_step`]), [`settle::settle`] (static equilibrium) and
//! [`GenericSimulation`] (the [`Dynamics`] of a [`model::Model`]).
//!
//! The runtime's modules are re-exported under their own names (`vdyn_formulation::tyre` is
//! `vdyn_runtime::tyre`), so users of the formulation name everything through this crate.
//!
//! `DESIGN §N` in this crate's comments means section N of docs/DESIGN.md; `seed eq. N` an
//! equation of Parra et al., IEEE Access 8 (2020).

pub use vdyn_runtime::{
    contact, enveloping, error, events, linear_solve, physical, road, sample, scalar, step_driver,
    table, table_data, tyre, tyre_force,
};

pub mod context;
pub mod data;
pub mod dynamics;
pub mod energy;
pub mod evaluate;
pub mod forces;
pub mod initial_state;
pub mod integrator;
pub mod joint;
pub mod kinematics;
pub mod lint;
pub mod mass_matrix;
pub mod math;
pub mod model;
pub mod outputs;
pub mod settle;
pub mod signal;
pub mod spatial;
pub mod vehicle;
pub mod vehicle_outputs;

pub use data::Data;
pub use dynamics::{Dynamics, GenericSimulation};
pub use error::SolverError;
pub use evaluate::{evaluate, evaluate_force_element};
pub use integrator::{step, State, StepReport};
pub use scalar::Scalar;
pub use settle::{settle, SettleOptions, Settled};
pub use signal::InputSample;

pub use nalgebra;
