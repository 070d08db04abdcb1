//! `hashi ride RIDE [--out DIR] [--json]`: one vehicle alone on a rigid road at several speeds.

use std::path::PathBuf;

use anyhow::{Context, Result};
use hashi_engine::ride::{load_ride, run_ride};
use hashi_output::output_folder::{FolderLock, default_folder};
use hashi_output::ride_folder::write_ride_folder;

/// Arguments of `hashi ride`.
#[derive(clap::Args, Debug)]
pub struct RideArguments {
    /// The ride file (TOML; see `crates/hashi-engine/src/ride.rs`).
    ride: PathBuf,
    /// Output folder (default: out/<ride name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the summary as JSON on standard output.
    #[arg(long)]
    json: bool,
}

/// Runs `hashi ride`.
pub fn run(arguments: &RideArguments) -> Result<()> {
    let ride = load_ride(&arguments.ride)?;
    let file = arguments.ride.display().to_string();
    let (summary, outcomes) = run_ride(&ride).with_context(|| file.clone())?;
    let directory = arguments.out.clone().unwrap_or_else(|| default_folder(&arguments.ride, "ride", ""));
    // Held until everything is written; an earlier ride's files are removed first.
    let _lock = FolderLock::acquire(&directory)?;
    let text = write_ride_folder(&directory, &ride, &summary, &outcomes)?;
    if arguments.json {
        println!("{text}");
        return Ok(());
    }
    print!("{}", hashi_output::terminal::ride_table(&summary, &file));
    println!("wrote {} (summary.json, one histories CSV per speed)", directory.display());
    Ok(())
}
