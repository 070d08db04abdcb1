//! `hashi vehicle FILE | --preset NAME [--json]` and `hashi vehicle --list`: a vehicle's natural
//! frequencies on a rigid road with a label for each mode, damping ratios, static wheel loads and
//! gross weight.

use std::path::PathBuf;

use anyhow::{Result, bail};
use hashi_engine::core::vehicle::PRESETS;
use hashi_engine::vehicle::{VehicleSource, describe_vehicle, preset_records};

/// Arguments of `hashi vehicle`.
#[derive(clap::Args, Debug)]
pub struct VehicleArguments {
    /// A vehicle file (TOML).
    #[arg(conflicts_with_all = ["preset", "list"])]
    file: Option<PathBuf>,
    /// A preset vehicle instead of a file (see --list).
    #[arg(long, value_name = "NAME", conflicts_with = "list")]
    preset: Option<String>,
    /// List the presets.
    #[arg(long)]
    list: bool,
    /// Print one JSON object on standard output instead of a table.
    #[arg(long)]
    json: bool,
}

/// Runs `hashi vehicle`.
pub fn run(arguments: &VehicleArguments) -> Result<()> {
    if arguments.list {
        if arguments.json {
            println!("{}", serde_json::to_string_pretty(&preset_records())?);
        } else {
            for info in PRESETS {
                println!("{:<26} {}", info.name, info.summary);
            }
        }
        return Ok(());
    }
    let source = match (&arguments.file, &arguments.preset) {
        (Some(file), None) => VehicleSource::File(file),
        (None, Some(name)) => VehicleSource::Preset(name),
        _ => bail!("give a vehicle file or --preset NAME (or --list)"),
    };
    let description = describe_vehicle(source)?;
    if arguments.json {
        println!("{}", serde_json::to_string_pretty(&description.report())?);
    } else {
        print!("{}", hashi_output::terminal::vehicle_table(&description));
    }
    Ok(())
}
