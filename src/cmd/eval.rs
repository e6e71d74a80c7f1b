//! `vdyn eval` (PLACEHOLDER: being written).

use super::CmdError;

#[derive(clap::Args)]
pub struct EvalArgs {
    /// The input file.
    pub file: std::path::PathBuf,
}

pub fn run(_args: &EvalArgs) -> Result<(), CmdError> {
    Err("not built yet".into())
}
