//! `hashi ride RIDE [--out DIR] [--json]`: one vehicle alone on a rigid road at several speeds.

use std::path::PathBuf;

use anyhow::{Context, Result};
use hashi_engine::ride::{load_ride, run_ride};
use hashi_output::output_folder::FolderLock;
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
    let stem = arguments.ride.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "ride".into());
    let directory = arguments.out.clone().unwrap_or_else(|| PathBuf::from("out").join(stem));
    // Held until everything is written; an earlier ride's files are removed first.
    let _lock = FolderLock::acquire(&directory)?;
    let text = write_ride_folder(&directory, &ride, &summary, &outcomes)?;
    if arguments.json {
        println!("{text}");
        return Ok(());
    }
    println!("{}", if summary.title.is_empty() { file } else { summary.title.clone() });
    println!(
        "{:>9}  {:<22} {:>10} {:>10} {:>10} {:>7} {:>8}",
        "km/h", "tyre", "static N", "max N", "min N", "DLC", "f_dom Hz"
    );
    for run in &summary.runs {
        for wheel in &run.wheels {
            println!(
                "{:>9.2}  {:<22} {:>10.0} {:>10.0} {:>10.0} {:>7.4} {:>8.2}",
                run.speed_kmh,
                wheel.tyre,
                wheel.static_load_n,
                wheel.max_load_n,
                wheel.min_load_n,
                wheel.dlc.unwrap_or(f64::NAN),
                wheel.dominant_frequency_hz.unwrap_or(f64::NAN),
            );
        }
    }
    println!("wrote {} (summary.json, one histories CSV per speed)", directory.display());
    Ok(())
}
