//! `hashi static FILE [--json] [--out DIR] [--vtk DIR]`: linear statics of a model or scenario file's
//! `[[load_cases]]` and `[[combinations]]` (self-weight, shell pressure, beam line loads, nodal
//! loads, settlements). Prints the named points' displacements and the reaction sums; with
//! `--out`, writes `DIR/results.json` (every result, with `schema_version` and `units`),
//! `DIR/points.csv`, `DIR/reactions.csv` and, for a scenario, `DIR/outputs.csv` (its
//! `[[outputs]]` under every case, as the transit defines them); with `--vtk`, the displaced shape of every case and
//! combination for ParaView (`DIR/static.pvd`, one `.vtu` each).

use std::path::PathBuf;

use anyhow::Result;
use hashi_engine::statics::{StaticFileError, run_static_file};
use hashi_output::output_folder::FolderLock;
use hashi_output::writers::write_atomically;

/// Arguments of `hashi static`.
#[derive(clap::Args, Debug)]
pub struct StaticArguments {
    /// The model or scenario file (TOML) with `[[load_cases]]`.
    file: PathBuf,
    /// Print the results as JSON on standard output (the content of results.json).
    #[arg(long)]
    json: bool,
    /// Output folder for results.json, points.csv and reactions.csv.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Folder for the displaced shapes in ParaView format (static.pvd, NAME.vtu per case and
    /// combination, groups.json).
    #[arg(long)]
    vtk: Option<PathBuf>,
}

/// Runs `hashi static`.
pub fn run(arguments: &StaticArguments) -> Result<()> {
    // An input error names its file, line and field already; a failed analysis gets the file.
    let run = match run_static_file(&arguments.file) {
        Ok(run) => run,
        Err(StaticFileError::Input(error)) => return Err(error.into()),
        Err(StaticFileError::Static(error)) => {
            return Err(anyhow::Error::from(error).context(arguments.file.display().to_string()));
        }
    };
    let results = &run.results;
    if let Some(directory) = &arguments.vtk {
        let _lock = FolderLock::acquire(directory)?;
        let written = hashi_output::vtk::write_static(directory, &run.bridge, results)?;
        eprintln!("wrote {} displaced shapes: {}", written.grids.len(), written.collection.display());
    }
    if let Some(directory) = &arguments.out {
        let _lock = FolderLock::acquire(directory)?;
        write_atomically(&directory.join("results.json"), serde_json::to_string_pretty(results)?.as_bytes())?;
        write_atomically(&directory.join("points.csv"), &hashi_output::tables::static_points_csv(results)?)?;
        write_atomically(&directory.join("reactions.csv"), &hashi_output::tables::static_reactions_csv(results)?)?;
        if results.results.iter().any(|result| !result.outputs.is_empty()) {
            write_atomically(&directory.join("outputs.csv"), &hashi_output::tables::static_outputs_csv(results)?)?;
        }
    }
    if arguments.json {
        println!("{}", serde_json::to_string_pretty(results)?);
        return Ok(());
    }
    println!("{} ({} equations)", results.title, results.equations);
    let header = ["result", "point", "ux (m)", "uy (m)", "uz (m)", "rx (rad)", "ry (rad)", "rz (rad)"];
    let rows: Vec<Vec<String>> = results
        .results
        .iter()
        .flat_map(|result| {
            result.points.iter().map(move |point| {
                let mut row = vec![result.name.clone(), point.name.clone()];
                row.extend(point.displacement_m.iter().chain(&point.rotation_rad).map(|v| format!("{v:.4e}")));
                row
            })
        })
        .collect();
    if !rows.is_empty() {
        println!("\n{}", crate::table::aligned(&header, &rows));
    }
    let header = ["result", "kind", "sum Rx (N)", "sum Ry (N)", "sum Rz (N)", "applied Fz (N)"];
    let rows: Vec<Vec<String>> = results
        .results
        .iter()
        .map(|result| {
            let mut row = vec![result.name.clone(), result.kind.to_string()];
            row.extend(result.reaction_sum_n.iter().map(|v| format!("{v:.4e}")));
            row.push(format!("{:.4e}", result.applied_sum_n[2]));
            row
        })
        .collect();
    println!("\n{}", crate::table::aligned(&header, &rows));
    let header = ["result", "output", "quantity", "value", "unit"];
    let rows: Vec<Vec<String>> = results
        .results
        .iter()
        .flat_map(|result| {
            result.outputs.iter().map(move |output| {
                let (value, quantity) = (format!("{:.4e}", output.value), output.quantity.to_string());
                vec![result.name.clone(), output.name.clone(), quantity, value, output.unit.to_string()]
            })
        })
        .collect();
    if !rows.is_empty() {
        println!("\nthe scenario's outputs, as the transit defines them:\n{}", crate::table::aligned(&header, &rows));
    }
    if !results.outputs_without_static_value.is_empty() {
        println!("no static value: {}", results.outputs_without_static_value.join(", "));
    }
    if let Some(directory) = &arguments.out {
        println!("\nwrote {}", directory.join("results.json").display());
    }
    Ok(())
}
