//! `hashi vehicle FILE | --preset NAME [--json]` and `hashi vehicle --list`: a vehicle's natural
//! frequencies on a rigid road with a label for each mode, damping ratios, static wheel loads and
//! gross weight.

use std::path::PathBuf;

use anyhow::{Result, bail};
use hashi_engine::core::vehicle::PRESETS;
use hashi_engine::vehicle::{VehicleDescription, VehicleSource, describe_vehicle};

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
            let presets: Vec<_> =
                PRESETS.iter().map(|p| serde_json::json!({ "name": p.name, "summary": p.summary })).collect();
            println!("{}", serde_json::to_string_pretty(&presets)?);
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
    let VehicleDescription { vehicle, assembled, modes } = describe_vehicle(source)?;
    let labels: Vec<String> = modes.labels.iter().map(|label| label.text.clone()).collect();
    let loads = assembled.static_wheel_loads_n();
    if arguments.json {
        let object = serde_json::json!({
            "name": vehicle.name,
            "description": vehicle.description,
            "dofs": assembled.dofs.iter().map(|d| d.name.clone()).collect::<Vec<_>>(),
            "frequencies_hz": modes.frequencies_hz,
            "mode_labels": labels,
            "damping_ratios": modes.damping_ratios,
            "damped_frequencies_hz": modes.damped_frequencies_hz,
            "tyres": assembled.tyres.iter().map(|t| t.name.clone()).collect::<Vec<_>>(),
            "static_wheel_loads_n": loads,
            "gross_weight_n": assembled.gross_weight_n,
        });
        println!("{}", serde_json::to_string_pretty(&object)?);
        return Ok(());
    }
    println!("{}", vehicle.name);
    if !vehicle.description.is_empty() {
        println!("{}", vehicle.description);
    }
    println!(
        "{} DOFs: {}",
        assembled.dof_count(),
        assembled.dofs.iter().map(|d| d.name.as_str()).collect::<Vec<_>>().join(", ")
    );
    println!();
    println!("{:>5}  {:>12}  {:>9}  motion", "mode", "frequency Hz", "damping");
    for mode in 0..modes.count() {
        println!(
            "{:>5}  {:>12.4}  {:>8.3}%  {}",
            mode + 1,
            modes.frequencies_hz[mode],
            100.0 * modes.damping_ratios[mode],
            labels[mode]
        );
    }
    println!();
    println!("{:<28} {:>10} {:>10}  static load kN", "tyre", "x m", "y m");
    for tyre in &assembled.tyres {
        println!("{:<28} {:>10.3} {:>10.3}  {:>14.3}", tyre.name, tyre.x_m, tyre.y_m, tyre.static_load_n / 1e3);
    }
    println!("gross weight: {:.3} kN", assembled.gross_weight_n / 1e3);
    Ok(())
}
