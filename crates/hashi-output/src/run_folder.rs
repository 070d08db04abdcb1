//! The output folder of one transit, shared by `hashi run` and the cases of `hashi compare`:
//! `histories.csv`, `summary.json`, `inputs/` (the scenario file copied) and, unless switched
//! off, `plots/` (PNG and SVG). What an earlier run left there ([`RUN_FOLDER_OWNED`]) is
//! removed first, so the folder never mixes two runs.

use std::path::{Path, PathBuf};

use crate::output_folder::{ClearError, clear_owned};
use crate::plots::{PlotError, PlotFormat, write_transit_plots};
use crate::report::{ReportError, copy_inputs};
use crate::writers::write_atomically;
use hashi_engine::transit_run::RunOutcome;

/// A run folder that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum FolderError {
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The summary could not be serialised.
    #[error("cannot serialise the summary: {0}")]
    Json(#[from] serde_json::Error),
    /// A plot.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The inputs could not be copied.
    #[error(transparent)]
    Inputs(#[from] ReportError),
    /// What an earlier run left could not be removed.
    #[error(transparent)]
    Clear(#[from] ClearError),
}

/// The files and folders a run folder's writers own (`hashi run` and a `hashi compare` case):
/// the results, the copied inputs, the plots, the default ParaView folder of `--vtk` and the
/// report of `hashi report`. [`write_run_folder`] removes them before writing.
pub const RUN_FOLDER_OWNED: [&str; 8] =
    ["histories.csv", "histories", "summary.json", "inputs", "plots", "paraview", "report.html", "manifest.json"];

/// What [`write_run_folder`] wrote.
#[derive(Clone, Debug, Default)]
pub struct WrittenRun {
    /// `summary.json` as written (pretty JSON).
    pub summary_json: String,
    /// The plot files.
    pub plots: Vec<PathBuf>,
    /// Every file written (listed in `manifest.json`).
    pub files: Vec<PathBuf>,
}

/// Removes what an earlier run left in `directory` ([`RUN_FOLDER_OWNED`]; other files are
/// kept), then writes `directory/histories.csv`, `summary.json`, copies `inputs` into
/// `directory/inputs/` and, when `plots` is true, writes the transit's plots into
/// `directory/plots/`. The caller holds the folder's lock
/// ([`crate::output_folder::FolderLock`]) when other processes may write it.
pub fn write_run_folder(
    directory: &Path,
    outcome: &RunOutcome,
    inputs: &[&Path],
    plots: bool,
) -> Result<WrittenRun, FolderError> {
    std::fs::create_dir_all(directory)
        .map_err(|source| FolderError::Write { path: directory.to_path_buf(), source })?;
    clear_owned(directory, &RUN_FOLDER_OWNED)?;
    let write = |name: &str, bytes: &[u8]| {
        let path = directory.join(name);
        write_atomically(&path, bytes).map_err(|source| FolderError::Write { path, source })
    };
    let histories = crate::tables::histories_csv(outcome)
        .map_err(|source| FolderError::Write { path: directory.join("histories.csv"), source })?;
    write("histories.csv", &histories)?;
    let summary_json = serde_json::to_string_pretty(&outcome.summary)?;
    write("summary.json", summary_json.as_bytes())?;
    copy_inputs(directory, inputs)?;
    let plots = if plots {
        write_transit_plots(
            &outcome.summary,
            &outcome.times,
            &outcome.columns,
            &directory.join("plots"),
            &[PlotFormat::Png, PlotFormat::Svg],
        )?
    } else {
        Vec::new()
    };
    let mut files = vec![directory.join("histories.csv"), directory.join("summary.json")];
    files.extend(crate::manifest::input_files(directory));
    files.extend(plots.iter().cloned());
    write_run_manifest(directory, &outcome.summary, &files)
        .map_err(|source| FolderError::Write { path: directory.join(crate::manifest::MANIFEST), source })?;
    Ok(WrittenRun { summary_json, plots, files })
}

/// Writes `directory/manifest.json` of a run listing `files` (what the run wrote), each output
/// worded by its quantity (`the vertical displacement at midspan (m)`).
pub fn write_run_manifest(
    directory: &Path,
    summary: &hashi_engine::transit_run::TransitSummary,
    files: &[PathBuf],
) -> std::io::Result<()> {
    let describe_output = |name: &str| match summary.outputs.get(name) {
        Some(output) => format!("the {}", crate::labels::quantity_label(&output.quantity, name)),
        None => format!("`{name}`"),
    };
    crate::manifest::write_manifest(directory, "run", files, &describe_output)
}

/// Draws the lowest `count` retained modes of a run's bridge as 3-D views into
/// `directory/plots/` (`mode_01.png`, `mode_01.svg`, ...), labelled as `hashi modes` labels
/// them. Returns the files written.
pub fn write_run_mode_plots(
    directory: &Path,
    bridge_input: &hashi_engine::input::model_file::GeneratedBridge,
    bridge: &hashi_engine::transit_run::PreparedBridge,
    count: usize,
) -> Result<Vec<PathBuf>, PlotError> {
    let modes = &bridge.modes;
    let count = modes.count().min(count);
    let labels: Vec<String> = hashi_engine::core::modal::label_modes(&bridge.system, modes.shapes.as_ref(), count)
        .iter()
        .map(ToString::to_string)
        .collect();
    crate::plots::write_mode_shape_plots(
        bridge_input,
        &bridge.system.dofs,
        modes.shapes.as_ref(),
        &modes.frequencies_hz(),
        &labels,
        count,
        &directory.join("plots"),
        &[PlotFormat::Png, PlotFormat::Svg],
    )
}
