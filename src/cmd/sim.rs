//! `vdyn sim` (PLACEHOLDER: being written).

use super::CmdError;

#[derive(clap::Args)]
pub struct SimArgs {
    /// The input file.
    pub file: std::path::PathBuf,
}

pub fn run(_args: &SimArgs) -> Result<(), CmdError> {
    Err("not built yet".into())
}
