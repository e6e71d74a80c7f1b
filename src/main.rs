//! `vdyn`: run vehicle models. `vdyn eval` prints a model's matrices at a state, `vdyn sim`
//! integrates it, `vdyn tire` evaluates a tyre property file.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cmd;
// Wired into the maneuver subcommands by the lead.
#[allow(dead_code)]
mod plot;

#[derive(Parser)]
#[command(name = "vdyn", version, about = "Real-time multibody vehicle dynamics")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print M, Q, K and C of a model at a given state, as JSON.
    Eval(cmd::eval::EvalArgs),
    /// Simulate a model and write a CSV of its coordinates.
    Sim(cmd::sim::SimArgs),
    /// Evaluate a tyre property file (.tir) on rows of slips and loads.
    Tire(cmd::tire::TireArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Eval(args) => cmd::eval::run(args),
        Command::Sim(args) => cmd::sim::run(args),
        Command::Tire(args) => cmd::tire::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
