//! A comparison run into its output folder, as `hashi compare` does it: the folder locked and
//! cleared of what an earlier comparison wrote ([`COMPARISON_OWNED`]), the cases run by the
//! engine ([`Comparison::run_cases`]: one eigen-analysis per distinct bridge, cases in
//! parallel) with a folder per case written as it finishes (`cases/NN-name/`: the case's
//! scenario, summary, histories and plots), then the comparison's `summary.json`, `cases.csv`,
//! `comparison.md`, `inputs/`, `plots/` and `manifest.json`.

use std::path::{Path, PathBuf};

use hashi_engine::compare::{Case, Comparison, ComparisonRunError, ComparisonSummary};
use hashi_engine::progress::Observer;
use hashi_engine::transit_run::{RunError, RunOutcome, TransitSummary};

use crate::output_folder::{ClearError, FolderLock, LockError, clear_owned};
use crate::plots::{PlotError, PlotFormat};
use crate::report::ReportError;
use crate::run_folder::{FolderError, write_run_folder};
use crate::writers::write_atomically;

/// The files and folders `hashi compare` writes (and removes before writing): the tables, the
/// copied inputs, the plots, the case folders and the report of `hashi report`.
pub const COMPARISON_OWNED: [&str; 8] =
    ["summary.json", "cases.csv", "comparison.md", "plots", "inputs", "cases", "report.html", "manifest.json"];

/// What to write besides the comparison's tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ComparisonFolderOptions {
    /// Draw the comparison's plots and each case folder's.
    pub plots: bool,
    /// Write a folder per case (`cases/NN-name/`).
    pub case_folders: bool,
}

/// Why a case did not finish: its transit, or its folder.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The bridge could not be prepared or the transit failed.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The case's folder could not be written.
    #[error(transparent)]
    Folder(#[from] FolderError),
}

/// Why a comparison could not be run into its folder. Each message starts with the comparison
/// file.
#[derive(Debug, thiserror::Error)]
pub enum ComparisonFolderError {
    /// Another process holds the folder, or it cannot be locked.
    #[error(transparent)]
    Lock(#[from] LockError),
    /// What an earlier comparison wrote could not be removed.
    #[error(transparent)]
    Clear(#[from] ClearError),
    /// A case failed.
    #[error("{}: case `{case}`: {error}", path.display())]
    Case {
        /// The comparison file.
        path: PathBuf,
        /// The case's name.
        case: String,
        /// What failed.
        error: Box<CaseError>,
    },
    /// The observer cancelled.
    #[error("{}: cancelled", path.display())]
    Cancelled {
        /// The comparison file.
        path: PathBuf,
    },
    /// The worker threads could not be started.
    #[error("{}: cannot start {threads} worker threads: {message}", path.display())]
    ThreadPool {
        /// The comparison file.
        path: PathBuf,
        /// Threads asked for.
        threads: usize,
        /// The reason.
        message: String,
    },
    /// Fewer cases finished than the comparison has.
    #[error("{}: {finished} of {count} cases finished", path.display())]
    Unfinished {
        /// The comparison file.
        path: PathBuf,
        /// Cases finished.
        finished: usize,
        /// Cases of the comparison.
        count: usize,
    },
    /// A file could not be written.
    #[error("cannot write {}: {error}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        error: std::io::Error,
    },
    /// The inputs could not be copied.
    #[error(transparent)]
    Inputs(#[from] ReportError),
    /// A plot could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// What [`run_comparison_into`] wrote.
#[derive(Clone, Debug)]
pub struct WrittenComparison {
    /// The comparison's summary.
    pub summary: ComparisonSummary,
    /// `summary.json` as written (pretty JSON).
    pub summary_json: String,
    /// `comparison.md` as written (the side-by-side table and the statistics).
    pub markdown: String,
    /// The comparison's plot files (not the cases').
    pub plots: Vec<PathBuf>,
}

/// Writes the folder of one finished case, `directory/<case folder>/`: the run folder of its
/// `outcome` ([`write_run_folder`], plots when `plots`) and the case's scenario as
/// `inputs/scenario.toml`.
pub fn write_case_folder(directory: &Path, case: &Case, outcome: &RunOutcome, plots: bool) -> Result<(), FolderError> {
    let folder = directory.join(&case.folder);
    write_run_folder(&folder, outcome, &[], plots)?;
    let path = folder.join("inputs").join("scenario.toml");
    write_atomically(&path, case.scenario_text.as_bytes()).map_err(|source| FolderError::Write { path, source })
}

/// Runs `comparison` into `directory` (locked while it is written; what an earlier comparison
/// wrote is removed first): its cases with `threads(bytes per case)` worker threads
/// (`hashi_engine::threads`), each case's folder as it finishes unless
/// `options.case_folders` is false, then the summary, tables, inputs, plots and manifest.
/// Progress (eigen-analyses, cases) goes to `observer`.
pub fn run_comparison_into(
    directory: &Path,
    comparison: &Comparison,
    options: ComparisonFolderOptions,
    threads: &dyn Fn(Option<f64>) -> usize,
    observer: &mut dyn Observer,
) -> Result<WrittenComparison, ComparisonFolderError> {
    let path = || comparison.path.clone();
    let _lock = FolderLock::acquire(directory)?;
    clear_owned(directory, &COMPARISON_OWNED)?;
    let write_case = |_: usize, case: &Case, outcome: &RunOutcome| -> Result<(), CaseError> {
        if options.case_folders {
            write_case_folder(directory, case, outcome, options.plots)?;
        }
        Ok(())
    };
    let finished = comparison.run_cases(threads, observer, &write_case).map_err(|error| match error {
        ComparisonRunError::Case { case, error } => {
            ComparisonFolderError::Case { path: path(), case, error: Box::new(error) }
        }
        ComparisonRunError::Cancelled => ComparisonFolderError::Cancelled { path: path() },
        ComparisonRunError::ThreadPool { threads, message } => {
            ComparisonFolderError::ThreadPool { path: path(), threads, message }
        }
    })?;
    let (summaries, spectra): (Vec<TransitSummary>, Vec<_>) = finished.into_iter().unzip();
    let count = comparison.cases.len();
    if summaries.len() != count {
        return Err(ComparisonFolderError::Unfinished { path: path(), finished: summaries.len(), count });
    }
    let write = |name: &str, bytes: &[u8]| {
        let path = directory.join(name);
        write_atomically(&path, bytes).map_err(|error| ComparisonFolderError::Write { path, error })
    };
    let summary = comparison.summarize(&summaries, options.case_folders);
    let summary_json = serde_json::to_string_pretty(&summary).map_err(|error| ComparisonFolderError::Write {
        path: directory.join("summary.json"),
        error: std::io::Error::other(error),
    })?;
    write("summary.json", summary_json.as_bytes())?;
    let cases = crate::tables::cases_csv(comparison, &summaries)
        .map_err(|error| ComparisonFolderError::Write { path: directory.join("cases.csv"), error })?;
    write("cases.csv", &cases)?;
    let markdown = summary.markdown();
    write("comparison.md", markdown.as_bytes())?;
    crate::report::copy_inputs(directory, &[comparison.path.as_path(), comparison.scenario_path.as_path()])?;
    let plots = if options.plots {
        let formats = [PlotFormat::Png, PlotFormat::Svg];
        let folder = directory.join("plots");
        crate::comparison_plots::write_comparison_plots(comparison, &summary, &summaries, &spectra, &folder, &formats)?
    } else {
        Vec::new()
    };
    let mut files: Vec<PathBuf> =
        ["summary.json", "cases.csv", "comparison.md"].iter().map(|name| directory.join(name)).collect();
    files.extend(crate::manifest::input_files(directory));
    files.extend(plots.iter().cloned());
    crate::manifest::write_manifest(directory, "comparison", &files, &|name: &str| format!("`{name}`"))
        .map_err(|error| ComparisonFolderError::Write { path: directory.join(crate::manifest::MANIFEST), error })?;
    Ok(WrittenComparison { summary, summary_json, markdown, plots })
}
