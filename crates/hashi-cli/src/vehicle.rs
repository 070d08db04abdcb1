//! `hashi vehicle FILE | --preset NAME [--json]` (issue 3). Under construction.

use anyhow::{Result, bail};

/// Arguments of `hashi vehicle`.
#[derive(clap::Args, Debug)]
pub struct VehicleArguments {
    /// A vehicle file (TOML).
    file: Option<std::path::PathBuf>,
}

/// Runs `hashi vehicle`.
pub fn run(arguments: &VehicleArguments) -> Result<()> {
    bail!("hashi vehicle is not implemented yet ({:?})", arguments.file)
}
