//! The output folder of one transit, shared by `hashi run` and the cases of `hashi compare`:
//! `histories.csv`, `summary.json`, `inputs/` (the scenario file copied) and, unless switched
//! off, `plots/` (PNG and SVG). What an earlier run left there ([`RUN_FOLDER_OWNED`]) is
//! removed first, so the folder never mixes two runs.

use std::path::{Path, PathBuf};

use crate::output_folder::{ClearError, clear_owned};
use crate::plots::{PlotError, PlotFormat, write_transit_plots};
use crate::report::{ReportError, copy_inputs};
use crate::vtk::{TransitVtkOptions, VtkError, WrittenTransit, write_transit};
use crate::writers::write_atomically;
use hashi_engine::input::scenario::Scenario;
use hashi_engine::transit_run::{PreparedBridge, RunOutcome};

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
    /// The ParaView animation could not be written.
    #[error("{}: {error}", scenario.display())]
    Vtk {
        /// The scenario file.
        scenario: PathBuf,
        /// The cause.
        error: VtkError,
    },
}

/// The files and folders a run folder's writers own (`hashi run` and a `hashi compare` case):
/// the results, the copied inputs, the plots, the default ParaView folder of `--vtk` and the
/// report of `hashi report`. [`write_run_folder`] removes them before writing.
pub const RUN_FOLDER_OWNED: [&str; 8] =
    ["histories.csv", "histories", "summary.json", "inputs", "plots", "paraview", "report.html", "manifest.json"];

/// What [`write_run_folder`] (or [`write_run_files`]) wrote.
#[derive(Clone, Debug, Default)]
pub struct WrittenRun {
    /// `summary.json` as written (pretty JSON).
    pub summary_json: String,
    /// The plot files.
    pub plots: Vec<PathBuf>,
    /// Every file written (listed in `manifest.json`).
    pub files: Vec<PathBuf>,
    /// The ParaView animation ([`write_run_files`] with `vtk`).
    pub animation: Option<WrittenTransit>,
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
            &outcome.histories(),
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
    Ok(WrittenRun { summary_json, plots, files, animation: None })
}

/// What `hashi run` writes besides `histories.csv`, `summary.json` and `inputs/`
/// ([`write_run_files`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunFiles {
    /// The transit's plots and the lowest `mode_plots` modes as 3-D views (`plots/`).
    pub plots: bool,
    /// How many modes `plots` draws (`plots/mode_01.png`, ...).
    pub mode_plots: usize,
    /// The histories as NPY arrays too: `histories/time_s.npy` and one `NAME.npy` per column.
    pub npy: bool,
    /// The deformed bridge and the vehicles over time for ParaView, into this folder
    /// (`transit.pvd`; listed in the manifest when it is inside the run folder).
    pub vtk: Option<(PathBuf, TransitVtkOptions)>,
}

/// Writes the whole folder of `hashi run`: the run folder of `outcome` ([`write_run_folder`]
/// with `inputs`), then what `files` asks for (mode plots of `bridge`, NPY histories, the
/// ParaView animation of `scenario`), and `manifest.json` listing all of it. The recording of
/// `outcome` must be `Recording::Everything` for the animation. The caller holds the folder's
/// lock.
pub fn write_run_files(
    directory: &Path,
    scenario: &Scenario,
    bridge: &PreparedBridge,
    outcome: &RunOutcome,
    inputs: &[&Path],
    files: &RunFiles,
) -> Result<WrittenRun, FolderError> {
    let written = write_run_folder(directory, outcome, inputs, files.plots)?;
    let (summary_json, mut plots, mut listed) = (written.summary_json, written.plots, written.files);
    if files.plots {
        let modes = write_run_mode_plots(directory, &scenario.bridge, bridge, files.mode_plots)?;
        listed.extend(modes.iter().cloned());
        plots.extend(modes);
    }
    if files.npy {
        let folder = directory.join("histories");
        let npy = crate::tables::write_histories_npy(&folder, outcome)
            .map_err(|source| FolderError::Write { path: folder, source })?;
        listed.extend(npy);
    }
    let animation = match &files.vtk {
        Some((folder, options)) => Some(
            write_transit(folder, scenario, bridge, outcome, options)
                .map_err(|error| FolderError::Vtk { scenario: scenario.path.clone(), error })?,
        ),
        None => None,
    };
    // A ParaView collection inside the run folder is the run's; a folder elsewhere is not listed.
    listed
        .extend(animation.iter().map(|written| written.collection.clone()).filter(|path| path.starts_with(directory)));
    write_run_manifest(directory, &outcome.summary, &listed)
        .map_err(|source| FolderError::Write { path: directory.join(crate::manifest::MANIFEST), source })?;
    Ok(WrittenRun { summary_json, plots, files: listed, animation })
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
