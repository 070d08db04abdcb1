//! `hashi report DIR`: writes DIR/report.html for a run folder (`hashi run`) or a study folder
//! (`hashi mcs`).

use std::path::PathBuf;

use anyhow::Result;

/// Arguments of `hashi report`.
#[derive(clap::Args, Debug)]
pub struct ReportArguments {
    /// The output folder of `hashi run` or `hashi mcs` (holding summary.json).
    directory: PathBuf,
}

/// Runs `hashi report`.
pub fn run(arguments: &ReportArguments) -> Result<()> {
    // Not while a run writes the folder (nothing is cleared: the report adds a file).
    let _lock = hashi_output::output_folder::FolderLock::acquire_existing(&arguments.directory)?;
    let path = hashi_output::report::write_report(&arguments.directory)?;
    println!("wrote {}", path.display());
    Ok(())
}
