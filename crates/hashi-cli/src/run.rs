//! `hashi run SCENARIO [--out DIR] [--json] [--no-plots] [--npy] [--vtk [DIR]] [--threads N]`: a coupled
//! vehicle-bridge transit; `--vtk` adds the animated deformed bridge with the vehicles as
//! markers for ParaView (`DIR/transit.pvd`, default DIR = the output folder's `paraview/`).

use std::path::PathBuf;

use anyhow::{Context, Result};
use hashi_engine::input::scenario::load_scenario;
use hashi_engine::transit_run::{Recording, RunError, prepare_bridge_observed, run_transit_recorded};
use hashi_output::output_folder::{FolderLock, default_folder};
use hashi_output::run_folder::{RunFiles, write_run_files};
use hashi_output::vtk::TransitVtkOptions;

use crate::progress::with_bars;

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
    /// Worker threads of the eigen-analysis (default 0: one per core, at most the core count).
    /// The results do not depend on it, bit for bit.
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

/// Runs `hashi run`.
pub fn run(arguments: &RunArguments) -> Result<()> {
    let scenario = load_scenario(&arguments.scenario)?;
    let file = arguments.scenario.display().to_string();
    let started = std::time::Instant::now();
    let threads = crate::worker_threads(arguments.threads);
    let bridge =
        hashi_engine::threads::on_threads(threads, || with_bars(|bars| prepare_bridge_observed(&scenario, bars)))?
            .with_context(|| file.clone())?;
    let prepare_seconds = started.elapsed().as_secs_f64();
    let started = std::time::Instant::now();
    // The VTK animation reads every modal history; the folder's files only the outputs'.
    let recording = if arguments.vtk.is_some() { Recording::Everything } else { Recording::Outputs };
    let outcome = match with_bars(|bars| run_transit_recorded(&bridge, &scenario, recording, bars)) {
        Ok(outcome) => outcome,
        // A located input error names the file already.
        Err(RunError::Input(error)) => return Err(error.into()),
        Err(error) => return Err(anyhow::Error::new(error).context(file.clone())),
    };
    let transit_seconds = started.elapsed().as_secs_f64();

    let directory = arguments.out.clone().unwrap_or_else(|| default_folder(&arguments.scenario, "run", ""));
    // Taken once the transit has succeeded (a failed run leaves no folder behind) and held until
    // everything is written: a second process writing the folder meanwhile is refused.
    let _lock = FolderLock::acquire(&directory)?;
    let started = std::time::Instant::now();
    let vtk_options = TransitVtkOptions { frames_per_second: arguments.vtk_fps, max_frames: arguments.vtk_max_frames };
    let files = RunFiles {
        plots: !arguments.no_plots,
        mode_plots: MODE_PLOTS,
        npy: arguments.npy,
        vtk: arguments.vtk.clone().map(|folder| (folder.unwrap_or_else(|| directory.join("paraview")), vtk_options)),
    };
    let written = write_run_files(&directory, &scenario, &bridge, &outcome, &[arguments.scenario.as_path()], &files)?;
    let write_seconds = started.elapsed().as_secs_f64();
    if arguments.json {
        println!("{}", written.summary_json);
        return Ok(());
    }
    print!("{}", hashi_output::terminal::run_tables(&outcome.summary, &file));
    println!(
        "bridge (assembly, checks, modes, static factor) {prepare_seconds:.3} s; transit and outputs {transit_seconds:.3} s"
    );
    let npy = if arguments.npy { " and histories/*.npy" } else { "" };
    println!("wrote {}/summary.json, histories.csv{npy}", directory.display());
    if !written.plots.is_empty() {
        let (count, folder) = (written.plots.len(), directory.display());
        println!("wrote {count} plots into {folder}/plots (files written in {write_seconds:.3} s)");
    }
    if let Some(animation) = &written.animation {
        let every = animation.steps.get(1).copied().unwrap_or(1);
        println!(
            "wrote {} frames (every {every} steps) into {}",
            animation.steps.len(),
            animation.collection.display()
        );
    }
    Ok(())
}
