//! The folder of a Monte Carlo study, as `hashi mcs` and the Python package write it:
//! `samples.csv`, `shard.json` (the record that makes resume and merge safe), `summary.json`,
//! the result tables, the copied inputs and the plots.

use std::path::{Path, PathBuf};

use hashi_engine::core::montecarlo::Shard;
use hashi_engine::study::{Study, StudyError, StudySummary, TABLE_FILES};
use hashi_engine::study_design::StudyDesignEffects;

use crate::plots::{PlotError, PlotFormat, write_study_plots};
use crate::report::{ReportError, copy_inputs};
use crate::writers::write_atomically;

/// The files and folders a study run or a merge writes (and removes before a fresh start; a
/// resume keeps them): the rows and their record, the summary and tables, the copied inputs,
/// the plots and the report of `hashi report`.
pub const STUDY_OWNED: [&str; 9] = [
    "samples.csv",
    "shard.json",
    "summary.json",
    TABLE_FILES[0],
    TABLE_FILES[1],
    "inputs",
    "plots",
    "report.html",
    crate::manifest::MANIFEST,
];

/// Why a study's results could not be written.
#[derive(Debug, thiserror::Error)]
pub enum StudyFolderError {
    /// A file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The reason.
        source: std::io::Error,
    },
    /// The rows could not be summarised.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// The inputs could not be copied.
    #[error(transparent)]
    Inputs(#[from] ReportError),
    /// A plot could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// `shard.json` of `shard` of `study`: the study file, its fingerprint (every input file's
/// content, the Hashi version and the resolved settings), each input's content hash, and the
/// shard's jobs. Resume and merge compare it with the study as it is now.
pub fn shard_record(study: &Study, shard: Shard) -> serde_json::Value {
    let path = std::fs::canonicalize(&study.path).unwrap_or_else(|_| study.path.clone());
    let jobs = shard.jobs(study.job_count());
    serde_json::json!({
        "study": path.display().to_string(),
        "fingerprint": format!("{:016x}", study.fingerprint),
        "hashi_version": env!("CARGO_PKG_VERSION"),
        "settings": format!("{:016x}", study.settings_hash),
        "inputs": study.inputs.iter().map(|input| serde_json::json!({
            "role": input.role,
            "file": input.path.display().to_string(),
            "content_hash": format!("{:016x}", input.hash),
        })).collect::<Vec<_>>(),
        "shard": shard.index,
        "shards": shard.count,
        "first_job": jobs.start,
        "end_job": jobs.end,
    })
}

/// Writes what a finished study's rows (`samples_text`, the whole `samples.csv`) give into
/// `directory`: `summary.json` (with the study's design effects `design`, from
/// `Study::design_effects`, when it has `[design_loads]`) and the result tables, the copied
/// study and scenario in `inputs/`, and unless `plots` is false the histograms and running
/// means in `plots/`. Returns the summary (and its JSON text, as written).
pub fn write_study_results(
    directory: &Path,
    study: &Study,
    samples_text: &str,
    design: Option<&StudyDesignEffects>,
    plots: bool,
) -> Result<(StudySummary, String), StudyFolderError> {
    let write = |name: &str, contents: &[u8]| {
        let path = directory.join(name);
        write_atomically(&path, contents).map_err(|source| StudyFolderError::Write { path, source })
    };
    let summary = study.summarize(samples_text, design)?;
    let tables = study.tables(samples_text)?;
    for (name, contents) in TABLE_FILES.iter().zip([&tables.convergence, &tables.probability_papers]) {
        write(name, contents.as_bytes())?;
    }
    let rendered = serde_json::to_string_pretty(&summary).map_err(|error| StudyFolderError::Write {
        path: directory.join("summary.json"),
        source: std::io::Error::other(error),
    })?;
    write("summary.json", rendered.as_bytes())?;
    copy_inputs(directory, &[study.path.as_path(), study.scenario.path.as_path()])?;
    let mut files: Vec<PathBuf> = ["samples.csv", "shard.json", "summary.json", TABLE_FILES[0], TABLE_FILES[1]]
        .iter()
        .map(|name| directory.join(name))
        .collect();
    files.extend(crate::manifest::input_files(directory));
    if plots {
        let variants: Vec<String> = study.variants.iter().map(|variant| variant.name.clone()).collect();
        files.extend(write_study_plots(
            &tables,
            &study.assessment.outputs,
            study.assessment.metric,
            &study.assessment.codes,
            &variants,
            &directory.join("plots"),
            &[PlotFormat::Png, PlotFormat::Svg],
        )?);
    }
    let describe_output = |name: &str| format!("`{name}`'s {}", study.assessment.metric.name());
    crate::manifest::write_manifest(directory, "study", &files, &describe_output)
        .map_err(|source| StudyFolderError::Write { path: directory.join(crate::manifest::MANIFEST), source })?;
    Ok((summary, rendered))
}
