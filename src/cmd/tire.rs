//! `vdyn tire` (PLACEHOLDER: being written).

use super::CmdError;

#[derive(clap::Args)]
pub struct TireArgs {
    /// The input file.
    pub file: std::path::PathBuf,
}

pub fn run(_args: &TireArgs) -> Result<(), CmdError> {
    Err("not built yet".into())
}
