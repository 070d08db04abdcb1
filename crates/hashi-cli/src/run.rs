//! `hashi run SCENARIO [--out DIR] [--json] [--no-plots] [--npy] [--vtk [DIR]]`: a coupled
//! vehicle-bridge transit; `--vtk` adds the animated deformed bridge with the vehicles as
//! markers for ParaView (`DIR/transit.pvd`, default DIR = the output folder's `paraview/`).

use std::path::PathBuf;

use anyhow::{Context, Result};
use hashi_engine::input::scenario::load_scenario;
use hashi_engine::transit_run::{Recording, RunError, prepare_bridge_observed, run_transit_recorded};
use hashi_output::output_folder::FolderLock;
use hashi_output::run_folder::{write_run_folder, write_run_manifest, write_run_mode_plots};
use hashi_output::tables::write_histories_npy;
use hashi_output::vtk::{TransitVtkOptions, write_transit};

use crate::table;

/// Mode shapes drawn into a run's plots.
const MODE_PLOTS: usize = 4;

/// Arguments of `hashi run`.
#[derive(clap::Args, Debug)]
pub struct RunArguments {
    /// The scenario file (TOML).
    scenario: PathBuf,
    /// Output folder (default: out/<scenario name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the summary as JSON on standard output.
    #[arg(long)]
    json: bool,
    /// Do not write the plots (DIR/plots/*.png and *.svg).
    #[arg(long)]
    no_plots: bool,
    /// Also write the histories as NPY arrays: DIR/histories/time_s.npy and one NAME.npy per
    /// column of histories.csv (float64; `numpy.load`).
    #[arg(long)]
    npy: bool,
    /// Write the deformed bridge and the vehicles over time for ParaView: VTK_DIR/transit.pvd
    /// (default VTK_DIR: the output folder's paraview/). Put it after the scenario.
    #[arg(long, value_name = "VTK_DIR", num_args = 0..=1)]
    vtk: Option<Option<PathBuf>>,
    /// With --vtk: at most this many frames per second of simulated time.
    #[arg(long, value_name = "FPS", default_value_t = 25.0)]
    vtk_fps: f64,
    /// With --vtk: at most this many frames.
    #[arg(long, value_name = "N", default_value_t = 500)]
    vtk_max_frames: usize,
}

/// Runs `hashi run`.
pub fn run(arguments: &RunArguments) -> Result<()> {
    let scenario = load_scenario(&arguments.scenario)?;
    let file = arguments.scenario.display().to_string();
    let started = std::time::Instant::now();
    let mut bars = crate::progress::Bars::new();
    let bridge = prepare_bridge_observed(&scenario, &mut bars).with_context(|| file.clone());
    bars.finish();
    let bridge = bridge?;
    let prepare_seconds = started.elapsed().as_secs_f64();
    let started = std::time::Instant::now();
    // The VTK animation reads every modal history; the folder's files only the outputs'.
    let recording = if arguments.vtk.is_some() { Recording::Everything } else { Recording::Outputs };
    let outcome = match run_transit_recorded(&bridge, &scenario, recording, &mut bars) {
        Ok(outcome) => outcome,
        // A located input error names the file already.
        Err(RunError::Input(error)) => return Err(error.into()),
        Err(error) => return Err(anyhow::Error::new(error).context(file.clone())),
    };
    bars.finish();
    let transit_seconds = started.elapsed().as_secs_f64();

    let stem = arguments.scenario.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into());
    let directory = arguments.out.clone().unwrap_or_else(|| PathBuf::from("out").join(stem));
    // Taken once the transit has succeeded (a failed run leaves no folder behind) and held until
    // everything is written: a second process writing the folder meanwhile is refused.
    let _lock = FolderLock::acquire(&directory)?;
    let started = std::time::Instant::now();
    let written = write_run_folder(&directory, &outcome, &[arguments.scenario.as_path()], !arguments.no_plots)?;
    let (text, mut plots, mut files) = (written.summary_json, written.plots, written.files);
    if !arguments.no_plots {
        // The first retained modes as 3-D views (plots/mode_01 ...).
        let modes = write_run_mode_plots(&directory, &scenario.bridge, &bridge, MODE_PLOTS)?;
        files.extend(modes.iter().cloned());
        plots.extend(modes);
    }
    if arguments.npy {
        files.extend(write_histories_npy(&directory.join("histories"), &outcome)?);
    }
    let summary = &outcome.summary;
    let animation = match &arguments.vtk {
        Some(vtk_directory) => {
            let vtk_directory = vtk_directory.clone().unwrap_or_else(|| directory.join("paraview"));
            let options =
                TransitVtkOptions { frames_per_second: arguments.vtk_fps, max_frames: arguments.vtk_max_frames };
            Some(write_transit(&vtk_directory, &scenario, &bridge, &outcome, &options).with_context(|| file.clone())?)
        }
        None => None,
    };
    // The ParaView collection inside the run folder is the run's; a folder elsewhere is not listed.
    files
        .extend(animation.iter().map(|written| written.collection.clone()).filter(|path| path.starts_with(&directory)));
    write_run_manifest(&directory, summary, &files)?;
    let write_seconds = started.elapsed().as_secs_f64();
    if arguments.json {
        println!("{text}");
    } else {
        println!("{}", if summary.title.is_empty() { file.clone() } else { summary.title.clone() });
        println!(
            "{} modes (up to {:.2} Hz), {} steps of {:.2e} s",
            summary.modes, summary.highest_mode_hz, summary.steps, summary.time_step_s
        );
        if let Some(reason) = &summary.settings.modes.reason {
            println!("modes: {reason}");
        }
        let rows: Vec<Vec<String>> = summary
            .outputs
            .iter()
            .map(|(name, output)| {
                vec![
                    name.clone(),
                    output.quantity.clone(),
                    summary.units.get(name).copied().unwrap_or("-").to_string(),
                    table::number(Some(output.max_dynamic)),
                    table::number(Some(output.min_dynamic)),
                    table::number(output.static_extreme),
                    table::number(output.dynamic_extreme),
                    table::number(output.dif),
                    table::number(output.impact_factor),
                    table::number(output.rms),
                    table::number(output.vl_db),
                ]
            })
            .collect();
        println!();
        println!(
            "{}",
            table::aligned(
                &[
                    "output",
                    "quantity",
                    "unit",
                    "max",
                    "min",
                    "static",
                    "dynamic",
                    "DIF",
                    "impact factor",
                    "RMS",
                    "VL dB"
                ],
                &rows
            )
        );
        let rows: Vec<Vec<String>> = summary
            .wheels
            .iter()
            .map(|wheel| {
                vec![
                    format!("{} {}", wheel.vehicle, wheel.tyre_name),
                    table::number(Some(wheel.static_load_n)),
                    table::number(Some(wheel.max_load_n)),
                    table::number(Some(wheel.min_load_n)),
                    table::number(wheel.dlc),
                    wheel.lift_off_steps.to_string(),
                    table::number(Some(wheel.airborne_time_s)),
                ]
            })
            .collect();
        println!();
        println!(
            "{}",
            table::aligned(
                &["tyre", "static load N", "max load N", "min load N", "DLC", "tension steps", "airborne s"],
                &rows
            )
        );
        if summary.contact.tension {
            println!(
                "\nevery figure above is affected by tension (contact `{}`: a tyre pulled where it would lift off); \
                 rerun with [analysis] tyre_contact = \"unilateral\"",
                summary.contact.model
            );
        }
        println!();
        for warning in &summary.warnings {
            println!("warning: {warning}");
        }
        println!(
            "bridge (assembly, checks, modes, static factor) {prepare_seconds:.3} s; transit and outputs {transit_seconds:.3} s"
        );
        let npy = if arguments.npy { " and histories/*.npy" } else { "" };
        println!("wrote {}/summary.json, histories.csv{npy}", directory.display());
        if !plots.is_empty() {
            println!(
                "wrote {} plots into {}/plots (files written in {write_seconds:.3} s)",
                plots.len(),
                directory.display()
            );
        }
        if let Some(animation) = &animation {
            println!(
                "wrote {} frames (every {} steps) into {}",
                animation.steps.len(),
                animation.steps.get(1).copied().unwrap_or(1),
                animation.collection.display()
            );
        }
    }
    Ok(())
}
