//! One file per `vdyn` subcommand.

pub mod bench;
pub mod eval;
pub mod maneuver;
pub mod sim;
pub mod tire;

/// An error of a subcommand, rendered by `main` as `error: ...`.
pub type CmdError = Box<dyn std::error::Error>;
