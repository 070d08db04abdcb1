//! A Monte Carlo study run into its folder, as `hashi mcs` does it: started afresh, resumed or
//! overwritten, one shard or the whole study, the rows appended to `samples.csv` in job order
//! as the jobs finish (a kill loses at most the row being written); and the merge of shard
//! folders into one. The checks that make resume and merge safe live here:
//!
//! - the folder's `shard.json` must carry this study's fingerprint and shard
//!   ([`crate::study_folder::shard_record`]), else the error names what changed;
//! - the rows kept must be this study's jobs in order (`Study::check_rows`), a torn last line
//!   is dropped, CRLF and trailing blank lines are rewritten as LF;
//! - a few kept rows are run again and must be byte-identical (`Study::recompute_rows`);
//! - merged shards must be of one study and one split, each complete, covering every job once.

use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};

use hashi_engine::core::montecarlo::{RunnerError, Shard};
use hashi_engine::progress::Observer;
use hashi_engine::study::{MergeError, Study, StudyError, load_study, normalise_samples_text};
use hashi_engine::study_design::StudyDesignEffects;
use hashi_engine::transit_run::{PreparedBridge, RunError, prepare_bridge_observed};

use crate::output_folder::{ClearError, FolderLock, LockError, clear_owned};
use crate::study_folder::{STUDY_OWNED, shard_record};
use crate::writers::write_atomically;

/// What to do with a folder that already holds a `samples.csv`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Existing {
    /// Refuse (the rows may be hours of work).
    Refuse,
    /// Keep the rows that are this study's (checked) and run the rest.
    Resume,
    /// Remove what a study owns and start afresh.
    Overwrite,
}

/// Why a study could not be run into, or merged into, a folder.
#[derive(Debug, thiserror::Error)]
pub enum StudyRunError {
    /// Another process holds the folder.
    #[error(transparent)]
    Lock(#[from] LockError),
    /// What a study owns could not be removed.
    #[error(transparent)]
    Clear(#[from] ClearError),
    /// A file could not be read or written.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// `read` or `write`.
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The reason.
        source: std::io::Error,
    },
    /// A `shard.json` is not JSON of the expected form.
    #[error("{}: {reason}", path.display())]
    Record {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The folder holds rows and neither resume nor overwrite was asked for.
    #[error("{} exists: pass --resume to continue it or --overwrite to replace it (or use another --out)", path.display())]
    Exists {
        /// The `samples.csv`.
        path: PathBuf,
    },
    /// The folder was written by this study with other inputs.
    #[error(
        "{} was written by this study with other inputs: {changes}; its rows would not be this study's. \
         Pass --overwrite to start afresh (or use another --out)",
        directory.display()
    )]
    OtherInputs {
        /// The folder.
        directory: PathBuf,
        /// What changed, in words.
        changes: String,
    },
    /// The folder is another study's or another shard's.
    #[error("{} is from another study or shard ({found}), not this one ({expected}); use another --out", directory.display())]
    OtherShard {
        /// The folder.
        directory: PathBuf,
        /// Its record.
        found: String,
        /// This study's.
        expected: String,
    },
    /// The rows kept are not this study's, or a recomputed row differs.
    #[error("{}: {source}{hint}", path.display())]
    Rows {
        /// The `samples.csv`.
        path: PathBuf,
        /// What is wrong.
        source: StudyError,
        /// A hint (empty or "; pass --overwrite ...").
        hint: &'static str,
    },
    /// More rows than the shard has jobs.
    #[error("{} has {rows} rows, more than the {jobs} jobs of this shard", path.display())]
    TooManyRows {
        /// The `samples.csv`.
        path: PathBuf,
        /// Rows found.
        rows: u64,
        /// Jobs of the shard.
        jobs: u64,
    },
    /// The bridge could not be prepared.
    #[error("{}: {source}", path.display())]
    Prepare {
        /// The scenario file.
        path: PathBuf,
        /// The reason.
        source: Box<RunError>,
    },
    /// The study's design loads could not be placed on the bridge.
    #[error("{}: {source}", path.display())]
    DesignLoads {
        /// The study file.
        path: PathBuf,
        /// The reason.
        source: StudyError,
    },
    /// A job failed.
    #[error("{}: {source}", path.display())]
    Job {
        /// The study file.
        path: PathBuf,
        /// The reason.
        source: StudyError,
    },
    /// The worker threads could not be started.
    #[error("{0}")]
    Threads(String),
    /// The observer cancelled the run; the rows finished before are kept.
    #[error("cancelled after {done} of the shard's jobs")]
    Cancelled {
        /// Rows in `samples.csv` when it stopped.
        done: u64,
    },
    /// Shards that do not make one study.
    #[error("{prefix}{source}")]
    Merge {
        /// The shard folder at fault and ": ", or empty.
        prefix: String,
        /// The reason.
        source: MergeError,
    },
    /// A shard that is not of the study as it is now, or of another split.
    #[error("{} is {reason}", directory.display())]
    NotAShard {
        /// The shard folder.
        directory: PathBuf,
        /// Why, in words.
        reason: String,
    },
    /// The merge's output folder is a shard.
    #[error("{} {reason}: give --out a folder of its own", out.display())]
    OutIsAShard {
        /// The folder.
        out: PathBuf,
        /// Which shard it is.
        reason: String,
    },
    /// The study named by a shard could not be read.
    #[error(transparent)]
    Input(#[from] hashi_engine::input::InputError),
}

fn read(path: &Path) -> Result<String, StudyRunError> {
    std::fs::read_to_string(path).map_err(|source| StudyRunError::Io { action: "read", path: path.into(), source })
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), StudyRunError> {
    write_atomically(path, bytes).map_err(|source| StudyRunError::Io { action: "write", path: path.into(), source })
}

fn read_record(path: &Path) -> Result<serde_json::Value, StudyRunError> {
    serde_json::from_str(&read(path)?)
        .map_err(|error| StudyRunError::Record { path: path.into(), reason: error.to_string() })
}

/// A study folder claimed for a run: locked, its rows checked (or started afresh), its
/// `shard.json` written. Run the remaining jobs with [`StudyFolder::run_remaining`].
pub struct StudyFolder {
    /// The folder.
    pub directory: PathBuf,
    /// Its `samples.csv`.
    pub samples: PathBuf,
    /// Its `shard.json` record.
    pub record: serde_json::Value,
    /// The shard's jobs.
    pub jobs: Range<u64>,
    /// Rows already there (kept by a resume).
    pub done: u64,
    /// Bytes of a torn last line a resume dropped (0 if none).
    pub dropped_bytes: usize,
    bridge: Option<PreparedBridge>,
    /// The study's design effects, once computed (`None` inside: a study without them).
    design: Option<Option<StudyDesignEffects>>,
    _lock: FolderLock,
}

/// The design effects of `study` on its prepared `bridge` ([`Study::design_effects_observed`],
/// reporting to `observer`).
fn design_effects(
    study: &Study,
    bridge: &PreparedBridge,
    observer: &mut dyn Observer,
) -> Result<Option<StudyDesignEffects>, StudyRunError> {
    study
        .design_effects_observed(bridge, observer)
        .map_err(|source| StudyRunError::DesignLoads { path: study.path.clone(), source })
}

/// Prepares the study's bridge (assembly, modes, static counterparts), reporting to `observer`.
pub fn prepare_study_bridge(study: &Study, observer: &mut dyn Observer) -> Result<PreparedBridge, StudyRunError> {
    prepare_bridge_observed(&study.scenario, observer)
        .map_err(|source| StudyRunError::Prepare { path: study.scenario.path.clone(), source: Box::new(source) })
}

impl StudyFolder {
    /// Claims `directory` for `shard` of `study`: takes the lock (held until the value is
    /// dropped), then with `existing` decides what a `samples.csv` already there means; a resume
    /// checks the record, the rows and a few recomputed rows (preparing the bridge for them,
    /// reporting to `observer`) before it changes anything.
    pub fn claim(
        directory: &Path,
        study: &Study,
        shard: Shard,
        existing: Existing,
        observer: &mut dyn Observer,
    ) -> Result<StudyFolder, StudyRunError> {
        let lock = FolderLock::acquire(directory)?;
        let jobs = shard.jobs(study.job_count());
        let samples = directory.join("samples.csv");
        let record_path = directory.join("shard.json");
        let record = shard_record(study, shard);
        let mut done = 0;
        let mut dropped_bytes = 0;
        let mut bridge = None;
        if existing == Existing::Resume && samples.exists() {
            if record_path.exists() {
                let found = read_record(&record_path)?;
                if found["fingerprint"] != record["fingerprint"] && found["shards"] == record["shards"] {
                    let changes = changed_inputs(&found, &record);
                    return Err(StudyRunError::OtherInputs { directory: directory.into(), changes });
                }
                if found["shard"] != record["shard"] || found["shards"] != record["shards"] {
                    return Err(StudyRunError::OtherShard {
                        directory: directory.into(),
                        found: found.to_string(),
                        expected: record.to_string(),
                    });
                }
            }
            let original = read(&samples)?;
            let text = normalise_samples_text(&original);
            let rows_error = |source, hint| StudyRunError::Rows { path: samples.clone(), source, hint };
            let (length, rows) = study.check_rows(&text, jobs.start).map_err(|error| rows_error(error, ""))?;
            if rows > jobs.end - jobs.start {
                return Err(StudyRunError::TooManyRows { path: samples, rows, jobs: jobs.end - jobs.start });
            }
            // A few kept rows run again (first, last, one between): an edited result there is refused.
            let recomputed = study.rows_to_recompute(jobs.start, rows);
            if !recomputed.is_empty() {
                let ready = prepare_study_bridge(study, observer)?;
                study
                    .recompute_rows(&ready, &text[..length], jobs.start, &recomputed)
                    .map_err(|error| rows_error(error, "; pass --overwrite to start afresh (or use another --out)"))?;
                bridge = Some(ready);
            }
            dropped_bytes = text.len() - length;
            if text.len() == original.len() {
                std::fs::OpenOptions::new()
                    .write(true)
                    .open(&samples)
                    .and_then(|file| file.set_len(length as u64))
                    .map_err(|source| StudyRunError::Io { action: "write", path: samples.clone(), source })?;
            } else {
                // CRLF or trailing blank lines: the rows kept are rewritten with LF, as the new ones are.
                write(&samples, &text.as_bytes()[..length])?;
            }
            done = rows;
        } else {
            if samples.exists() && existing == Existing::Refuse {
                return Err(StudyRunError::Exists { path: samples });
            }
            clear_owned(directory, &STUDY_OWNED)?;
            std::fs::write(&samples, study.csv_header()).map_err(|source| StudyRunError::Io {
                action: "write",
                path: samples.clone(),
                source,
            })?;
        }
        let text = serde_json::to_string_pretty(&record)
            .map_err(|error| StudyRunError::Record { path: record_path.clone(), reason: error.to_string() })?;
        write(&record_path, text.as_bytes())?;
        Ok(StudyFolder {
            directory: directory.into(),
            samples,
            record,
            jobs,
            done,
            dropped_bytes,
            bridge,
            design: None,
            _lock: lock,
        })
    }

    /// The study's design effects ([`Study::design_effects`], `None` for a study without
    /// `[design_loads]`), computed once on the folder's prepared bridge (prepared here if no
    /// resume or run has prepared it), reporting to `observer`.
    pub fn design_effects(
        &mut self,
        study: &Study,
        observer: &mut dyn Observer,
    ) -> Result<Option<StudyDesignEffects>, StudyRunError> {
        if study.design_loads.is_none() {
            return Ok(None);
        }
        if let Some(design) = &self.design {
            return Ok(design.clone());
        }
        let bridge = match self.bridge.take() {
            Some(bridge) => bridge,
            None => prepare_study_bridge(study, observer)?,
        };
        let design = design_effects(study, &bridge, observer);
        self.bridge = Some(bridge);
        let design = design?;
        self.design = Some(design.clone());
        Ok(design)
    }

    /// Runs the jobs not yet in `samples.csv` on `threads` workers (a function of the memory
    /// one transit needs, in bytes, when it is known), appending each row as it is ready;
    /// preparation and samples report to `observer`. A study with `[design_loads]` has its
    /// design effects computed first ([`StudyFolder::design_effects`]), so that a code that
    /// cannot be placed fails before the jobs run.
    pub fn run_remaining(
        &mut self,
        study: &Study,
        threads: impl FnOnce(Option<f64>) -> usize,
        observer: &mut dyn Observer,
    ) -> Result<(), StudyRunError> {
        if self.jobs.start + self.done >= self.jobs.end {
            return Ok(());
        }
        self.design_effects(study, observer)?;
        let bridge = match self.bridge.take() {
            Some(bridge) => bridge,
            None => prepare_study_bridge(study, observer)?,
        };
        let io = |source| StudyRunError::Io { action: "write", path: self.samples.clone(), source };
        let mut file = std::fs::OpenOptions::new().append(true).open(&self.samples).map_err(io)?;
        // Estimated from the base scenario (the jobs' draws change it a little).
        let per_job = hashi_engine::transit_run::transit_memory_bytes(
            &bridge,
            &study.scenario,
            hashi_engine::transit_run::Recording::Outputs,
        )
        .ok();
        let result = study.run_rows(&bridge, self.jobs.clone(), self.done, threads(per_job), observer, |_, row| {
            file.write_all(row.as_bytes())?;
            file.flush()
        });
        match result {
            Ok(report) if report.stopped => {
                let rows = read(&self.samples)?;
                Err(StudyRunError::Cancelled { done: rows.lines().count().saturating_sub(1) as u64 })
            }
            Ok(_) => Ok(()),
            Err(RunnerError::Job { error, .. }) => Err(StudyRunError::Job { path: study.path.clone(), source: error }),
            Err(RunnerError::Sink { error, .. }) => Err(io(error)),
            Err(error @ RunnerError::ThreadPool { .. }) => Err(StudyRunError::Threads(error.to_string())),
        }
    }

    /// The rows as they are now.
    pub fn rows(&self) -> Result<String, StudyRunError> {
        read(&self.samples)
    }
}

/// The merge of shard folders: the study (as it is now) and its rows in job order, checked
/// (one study, one split, every job once, a few rows recomputed identically).
pub struct MergedShards {
    /// The study the shards' records name.
    pub study: Study,
    /// `samples.csv` of the whole study.
    pub rows: String,
    /// Its design effects ([`Study::design_effects`]; `None` without `[design_loads]`).
    pub design: Option<StudyDesignEffects>,
}

/// Reads, checks and merges the shard folders `shards` (in any order); preparing the bridge
/// for the recomputed rows reports to `observer`. Writes nothing.
pub fn merge_shards(shards: &[PathBuf], observer: &mut dyn Observer) -> Result<MergedShards, StudyRunError> {
    let mut parts = Vec::new();
    for directory in shards {
        let record = read_record(&directory.join("shard.json"))?;
        let text = normalise_samples_text(&read(&directory.join("samples.csv"))?);
        parts.push((directory.clone(), record, text));
    }
    let Some((first_directory, first, _)) = parts.first() else {
        return Err(StudyRunError::Merge {
            prefix: String::new(),
            source: MergeError::Shards { given: Vec::new(), count: 0 },
        });
    };
    let study_path = first["study"].as_str().map(PathBuf::from).ok_or_else(|| StudyRunError::Record {
        path: first_directory.join("shard.json"),
        reason: "no `study` field".into(),
    })?;
    let study = load_study(&study_path)?;
    let fingerprint = format!("{:016x}", study.fingerprint);
    let count = first["shards"].as_u64().unwrap_or(0);
    for (directory, record, _) in &parts {
        if record["fingerprint"].as_str() != Some(fingerprint.as_str()) {
            let changes = changed_inputs(record, &shard_record(&study, Shard::WHOLE));
            let reason = format!("not a shard of {} as it is now: {changes}", study_path.display());
            return Err(StudyRunError::NotAShard { directory: directory.clone(), reason });
        }
        if record["shards"].as_u64() != Some(count) {
            let reason = format!("a shard of a {}-way split, not {count}", record["shards"]);
            return Err(StudyRunError::NotAShard { directory: directory.clone(), reason });
        }
    }
    let texts: Vec<(u64, String)> =
        parts.iter().map(|(_, record, text)| (record["shard"].as_u64().unwrap_or(0), text.clone())).collect();
    let located = |source: MergeError| {
        let prefix = match &source {
            MergeError::Rows { index, .. } | MergeError::Incomplete { index, .. } => parts
                .iter()
                .find(|(_, record, _)| record["shard"].as_u64() == Some(*index))
                .map(|(directory, _, _)| format!("{}: ", directory.display())),
            MergeError::Shards { .. } => None,
        };
        StudyRunError::Merge { prefix: prefix.unwrap_or_default(), source }
    };
    let rows = study.merge_shard_rows(count, &texts).map_err(located)?;
    // A few rows run again (the study's first, last and one between): an edited result is refused.
    let bridge = prepare_study_bridge(&study, observer)?;
    study.recompute_shard_rows(&bridge, count, &texts).map_err(located)?;
    let design = design_effects(&study, &bridge, observer)?;
    Ok(MergedShards { study, rows, design })
}

/// Writes merged rows into `out` (locked for the write; refused when `out` is one of the
/// `shards` or holds a shard's rows): `samples.csv` and `shard.json` of the whole study.
/// Returns the lock, to hold while the summary is written.
pub fn write_merged(out: &Path, shards: &[PathBuf], merged: &MergedShards) -> Result<FolderLock, StudyRunError> {
    let lock = FolderLock::acquire(out)?;
    refuse_shard_folder(out, shards)?;
    clear_owned(out, &STUDY_OWNED)?;
    write(&out.join("samples.csv"), merged.rows.as_bytes())?;
    let record = shard_record(&merged.study, Shard::WHOLE);
    let path = out.join("shard.json");
    let text = serde_json::to_string_pretty(&record)
        .map_err(|error| StudyRunError::Record { path: path.clone(), reason: error.to_string() })?;
    write(&path, text.as_bytes())?;
    Ok(lock)
}

/// What differs between the `shard.json` records `found` (in the folder) and `expected` (of
/// the study as it is now): the Hashi version, each input file whose content changed, appeared
/// or went, the resolved settings.
pub fn changed_inputs(found: &serde_json::Value, expected: &serde_json::Value) -> String {
    let mut changes = Vec::new();
    if found["hashi_version"] != expected["hashi_version"] {
        changes.push(format!(
            "the Hashi version was {}, is {}",
            found["hashi_version"].as_str().unwrap_or("unknown (an older Hashi)"),
            expected["hashi_version"]
        ));
    }
    let inputs = |record: &serde_json::Value| -> Vec<(String, String, String)> {
        record["inputs"]
            .as_array()
            .map(|inputs| {
                inputs
                    .iter()
                    .map(|input| {
                        let field = |key: &str| input[key].as_str().unwrap_or_default().to_string();
                        (field("role"), field("file"), field("content_hash"))
                    })
                    .collect()
            })
            .unwrap_or_default()
    };
    let (before, now) = (inputs(found), inputs(expected));
    for (role, file, hash) in &now {
        match before.iter().find(|(old_role, _, _)| old_role == role) {
            Some((_, old_file, _)) if old_file != file => changes.push(format!("{role} was {old_file}, is {file}")),
            Some((_, _, old_hash)) if old_hash != hash => changes.push(format!("{file} ({role}) changed since")),
            Some(_) => {}
            None if found["inputs"].is_array() => changes.push(format!("{file} ({role}) is new")),
            None => {}
        }
    }
    for (role, file, _) in &before {
        if !now.iter().any(|(new_role, _, _)| new_role == role) {
            changes.push(format!("{file} ({role}) is no longer read"));
        }
    }
    if changes.is_empty() && found["settings"] != expected["settings"] {
        changes.push("the resolved settings differ".into());
    }
    if changes.is_empty() {
        changes.push(format!("the fingerprint was {}, is {}", found["fingerprint"], expected["fingerprint"]));
    }
    changes.join("; ")
}

/// Refuses to merge into `out` when it is one of the `shards` or holds a shard's rows (a
/// `shard.json` of a split study): the merge would replace them.
fn refuse_shard_folder(out: &Path, shards: &[PathBuf]) -> Result<(), StudyRunError> {
    let same = |a: &Path, b: &Path| match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if shards.iter().any(|shard| same(shard, out)) {
        return Err(StudyRunError::OutIsAShard { out: out.into(), reason: "is one of the shards being merged".into() });
    }
    if let Ok(text) = std::fs::read_to_string(out.join("shard.json")) {
        let record: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
        if record["shards"].as_u64().is_some_and(|count| count > 1) {
            let reason =
                format!("holds shard {} of {} of a study (see its shard.json)", record["shard"], record["shards"]);
            return Err(StudyRunError::OutIsAShard { out: out.into(), reason });
        }
    }
    Ok(())
}
