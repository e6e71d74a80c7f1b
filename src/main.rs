//! `vdyn`: run vehicle models. `vdyn init` writes a starting model, `vdyn eval` prints a model's matrices at a state, `vdyn sim`
//! integrates it (a free run or a maneuver), `vdyn tyre` (alias `tire`) evaluates a tyre
//! property file, `vdyn bench` times the generic and the generated step.
//!
//! `DESIGN §N` in this crate's comments means section N of docs/DESIGN.md.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod c_models;
mod cmd;
mod plot;

#[derive(Parser)]
#[command(name = "vdyn", version, about = "Real-time multibody vehicle dynamics")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Time the generic and the generated step of a model (µs per step, ratio, real-time factor).
    Bench(cmd::bench::BenchArgs),
    /// Print M, Q, K and C of a model at a given state, as JSON.
    Eval(cmd::eval::EvalArgs),
    /// Write a starting model (car, truck or quarter-car) with its tables and tyre into DIR.
    Init(cmd::init::InitArgs),
    /// Simulate a model: a free run (its coordinates) or a maneuver (the vehicle channels).
    Sim(cmd::sim::SimArgs),
    /// Evaluate a tyre property file (.tir) on rows of slips and loads.
    #[command(alias = "tire")]
    Tyre(cmd::tyre::TyreArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Bench(args) => cmd::bench::run(args),
        Command::Eval(args) => cmd::eval::run(args),
        Command::Init(args) => cmd::init::run(args),
        Command::Sim(args) => cmd::sim::run(args),
        Command::Tyre(args) => cmd::tyre::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // `vdyn ... | head`: the reader closed the pipe; nothing went wrong.
        Err(e) if cmd::is_closed_pipe(e.as_ref()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    /// clap checks the definition of the command line only in debug builds: check it here,
    /// where the tests run in release.
    #[test]
    fn the_command_line_is_well_formed() {
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }
}
