//! Monte Carlo studies for `hashi mcs`: the runner of a study file read and validated by
//! [`hashi_input::study_file`] (its format is documented there; its types are re-exported
//! here). It draws each sample's inputs, makes one job's scenario, runs it into its row of
//! `samples.csv`, checks and recomputes rows when a study is resumed or merged, and computes
//! `summary.json` and the result tables from the rows.
//!
//! `samples.csv` columns: `sample`, `variant`, one per variable (the value used; empty if the
//! variant removed its target), then per scenario output `<name>_dif` (DIF = 1 + ΔY/|Y_st|),
//! `<name>_impact_factor` (Y_dyn/Y_st − 1), `<name>_dynamic_extreme` (m, m/s, m/s² or N, up
//! positive; for displacements and reactions in the direction of the static extreme) and
//! `<name>_static_extreme` (m or N) and, for the outputs of the study file's `[design_loads]`
//! only, `<name>_max_dynamic` and `<name>_min_dynamic` (the largest and smallest dynamic value,
//! output's unit; [`crate::study_design`]), then per tyre `<vehicle>_<tyre>_dlc`. An empty field
//! is a value that does not exist (e.g. the DIF of an acceleration).
//! Rows are written and read through the `csv` crate (one record a line; see `samples_csv`).
//!
//! `deterministic` (value). Variables are independent.
//!
//! **Random numbers.** Job j of a study with V variants is sample ⌊j / V⌋ of variant j mod V.
//! The numeric variables of sample i are drawn by [`draw_variables`] from
//! [`hashi_core::stats::sample_stream`]`(seed, i)` (variable k from the k-th 64-bit word), and a

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hashi_core::interaction::SpeedProfile;
use hashi_core::road::BumpShape;
use hashi_core::stats::{
    Distribution, FitMethod, LimitState, ProbabilityPaper, StatsError, StraightLine, TargetVerdict, assess_code_value,
    derived_seed, draw_variables, fit_extreme_type_i, fit_lognormal, fit_normal, goodness_of_fit, histogram,
    probability_paper,
};
use serde::{Deserialize, Serialize};

use crate::progress::{Control, Observer, Phase, Progress};
use crate::samples_csv;
use crate::transit_run::{PreparedBridge, Recording, RunError, TransitSummary, run_transit_recorded};
use hashi_core::montecarlo::{Flow, RunReport, RunnerError, Shard, run_ordered};
use hashi_input::error::InputError;
use hashi_input::scenario::Scenario;
/// The study file's types, read and validated by [`hashi_input::study_file`].
pub use hashi_input::study_file::{
    Assessment, AssessmentInput, CodeValue, DistributionInput, InputFile, Metric, ScenarioField, StudyDesignLoads,
    StudyDesignLoadsInput, StudyFile, StudyVariable, Target, TrafficInput, ValueError, VariableInput, Variant,
    VariantInput,
};
use hashi_input::study_file::{
    DESIGN_COLUMNS, FNV_OFFSET, ScenarioSource, StudyDefinition, fnv1a, output_column, same_place, sample_columns,
    scale_axle, scale_vehicle, wheel_column,
};

use crate::study_design::{
    CodeDesignRatios, DesignLoadsError, StudyDesignEffects, design_ratios, study_design_effects,
};

/// A validated study, ready to run: the definition read from its file and the fingerprint of
/// its rows.
#[derive(Clone, Debug)]
pub struct Study {
    /// The study file.
    pub path: PathBuf,
    /// Title.
    pub title: String,
    /// The base scenario.
    pub scenario: Scenario,
    /// Samples per variant.
    pub samples: u64,
    /// Seed.
    pub seed: u64,
    /// Variables.
    pub variables: Vec<StudyVariable>,
    /// Variants (at least one).
    pub variants: Vec<Variant>,
    /// Assessment.
    pub assessment: Assessment,
    /// The code live loads set beside the samples' extremes (the study file's `[design_loads]`),
    /// if any: their design effects are computed once per study by [`Study::design_effects`].
    pub design_loads: Option<StudyDesignLoads>,
    /// FNV-1a (64-bit) hash of everything the rows depend on: the Hashi version, the content
    /// hash of every file in [`Study::inputs`] and [`Study::settings_hash`]. Rows written
    /// under another fingerprint are not this study's (`hashi mcs --resume` and `merge`).
    pub fingerprint: u64,
    /// Every file the study reads, with its content hash: the study file, the scenario, and the
    /// files the scenario references (vehicle files, a Gmsh mesh, a measured road profile).
    pub inputs: Vec<InputFile>,
    /// FNV-1a hash of the resolved settings as this build prints them (modes, damping, time
    /// stepping, vehicles, road, outputs, after defaults are filled in).
    pub settings_hash: u64,
    /// Scenario fields changed by path ([`Target::ScenarioField`]).
    pub scenario_fields: Vec<ScenarioField>,
    /// The base scenario's file and parsed text, re-validated with the path changes per job.
    scenario_source: ScenarioSource,
}

/// Why a sample or a summary failed.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A value drawn or set is not valid for its target.
    #[error("sample {sample}, variant `{variant}`: {message}")]
    Value {
        /// Sample index.
        sample: u64,
        /// Variant name.
        variant: String,
        /// What is wrong.
        message: String,
    },
    /// The transit failed.
    #[error("sample {sample}, variant `{variant}`: {error}")]
    Run {
        /// Sample index.
        sample: u64,
        /// Variant name.
        variant: String,
        /// The error.
        error: Box<RunError>,
    },
    /// `samples.csv` does not belong to this study or is damaged.
    #[error("samples.csv line {line}: {message}")]
    Rows {
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The study's design loads could not be placed ([`Study::design_effects`]).
    #[error(transparent)]
    DesignLoads(Box<DesignLoadsError>),
    /// A study with `[design_loads]` summarised without its design effects.
    #[error(
        "the study has [design_loads]: its summary needs the design effects computed on the prepared bridge \
         (Study::design_effects)"
    )]
    NoDesignEffects,
    /// Design effects that are not of this study's `[design_loads]`.
    #[error("the design effects given are not this study's: {0}")]
    OtherDesignEffects(String),
}

/// The value a sample used for a variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InputValue {
    /// A number (units of the target).
    Number(f64),
    /// A road seed.
    Seed(u64),
    /// Not used in this variant (e.g. a bump height without bumps).
    Unused,
}

impl std::fmt::Display for InputValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InputValue::Number(value) => write!(f, "{value}"),
            InputValue::Seed(seed) => write!(f, "{seed}"),
            InputValue::Unused => Ok(()),
        }
    }
}
/// Reads and validates a study file and its scenario ([`hashi_input::study_file`]) into the
/// study the runner runs.
pub fn load_study(path: &Path) -> Result<Study, InputError> {
    hashi_input::study_file::load_study_file(path).map(Study::from_definition)
}

/// Parses and validates study text ([`hashi_input::study_file::parse_study_file`]); `path` is
/// used in messages and to find the scenario.
pub fn parse_study(path: &Path, source: &str) -> Result<Study, InputError> {
    hashi_input::study_file::parse_study_file(path, source).map(Study::from_definition)
}

/// A [`std::fmt::Write`] that hashes what is written (FNV-1a), so that a large value's
/// `Debug` text is hashed without being held in memory.
struct HashingWriter(u64);

impl std::fmt::Write for HashingWriter {
    fn write_str(&mut self, text: &str) -> std::fmt::Result {
        self.0 = fnv1a(self.0, text.as_bytes());
        Ok(())
    }
}

/// FNV-1a hash of the scenario's resolved settings (not the bridge: its files are hashed, and
/// a mesh's parsed form holds unordered maps).
fn settings_hash(scenario: &Scenario) -> u64 {
    let mut writer = HashingWriter(FNV_OFFSET);
    let _ = std::fmt::Write::write_fmt(
        &mut writer,
        format_args!(
            "{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}",
            scenario.selection,
            scenario.method,
            scenario.damping,
            scenario.vehicles,
            scenario.road,
            scenario.time_step,
            scenario.approach,
            scenario.run_out,
            scenario.convective,
            scenario.scheme,
            scenario.solver,
            scenario.outputs,
        ),
    );
    writer.0
}

/// The outcome of one job: the inputs it used and its transit summary.
#[derive(Clone, Debug)]
pub struct JobOutcome {
    /// Job index.
    pub job: u64,
    /// The inputs used, one per variable.
    pub inputs: Vec<InputValue>,
    /// The transit's summary.
    pub summary: TransitSummary,
}

impl Study {
    /// The study of a validated study file: its fingerprint ([`Study::fingerprint`]) over the
    /// Hashi version, the content hash of every input file and the resolved settings.
    pub fn from_definition(definition: StudyDefinition) -> Study {
        let StudyDefinition {
            path,
            title,
            scenario,
            samples,
            seed,
            variables,
            variants,
            assessment,
            design_loads,
            inputs,
            scenario_fields,
            scenario_source,
        } = definition;
        let settings_hash = settings_hash(&scenario);
        let mut fingerprint = fnv1a(FNV_OFFSET, env!("CARGO_PKG_VERSION").as_bytes());
        for input in &inputs {
            fingerprint = fnv1a(fnv1a(fingerprint, input.role.as_bytes()), &input.hash.to_le_bytes());
        }
        let fingerprint = fnv1a(fingerprint, &settings_hash.to_le_bytes());
        Study {
            path,
            title,
            scenario,
            samples,
            seed,
            variables,
            variants,
            assessment,
            design_loads,
            fingerprint,
            inputs,
            settings_hash,
            scenario_fields,
            scenario_source,
        }
    }

    /// Jobs of the whole study (samples × variants).
    pub fn job_count(&self) -> u64 {
        self.samples * self.variants.len() as u64
    }

    /// (sample, variant) of a job.
    pub fn job_place(&self, job: u64) -> (u64, usize) {
        let variants = self.variants.len() as u64;
        (job / variants, (job % variants) as usize)
    }

    /// The numbers drawn for sample `sample` (before any variant's `set`), one per variable:
    /// numeric variables by inversion from the sample's stream, the roughness seed derived
    /// from the study seed and the sample index.
    pub fn draw(&self, sample: u64) -> Vec<InputValue> {
        let distributions: Vec<Distribution> = self.variables.iter().filter_map(|v| v.distribution).collect();
        let mut numbers = draw_variables(&distributions, self.seed, sample).into_iter();
        self.variables
            .iter()
            .map(|variable| match variable.distribution {
                Some(_) => InputValue::Number(numbers.next().unwrap_or(f64::NAN)),
                None => InputValue::Seed(derived_seed(derived_seed(self.seed, 1), sample)),
            })
            .collect()
    }

    /// The base scenario re-validated from its text with numeric fields changed by path.
    fn scenario_with_fields(&self, changes: &[(usize, f64)]) -> Result<Scenario, ValueError> {
        let changes: Vec<(&ScenarioField, f64)> =
            changes.iter().map(|(index, number)| (&self.scenario_fields[*index], *number)).collect();
        self.scenario_source.with_fields(&changes)
    }

    /// The scenario of job `job` and the inputs it uses (one per variable).
    pub fn job_scenario(&self, job: u64) -> Result<(Scenario, Vec<InputValue>), StudyError> {
        let (sample, variant_index) = self.job_place(job);
        let variant = &self.variants[variant_index];
        let fail = |message: String| StudyError::Value { sample, variant: variant.name.clone(), message };
        let mut inputs = self.draw(sample);
        let mut scenario = self.scenario.clone();
        let mut changes: Vec<(Target, InputValue)> =
            self.variables.iter().zip(&inputs).map(|(v, value)| (v.target, *value)).collect();
        for (target, value) in &variant.set {
            let value = if *target == Target::RoughnessSeed {
                InputValue::Seed(*value as u64)
            } else {
                InputValue::Number(*value)
            };
            match self.variables.iter().position(|v| same_place(v.target, *target)) {
                Some(k) => {
                    inputs[k] = value;
                    changes[k].1 = value;
                }
                None => changes.push((*target, value)),
            }
        }
        let field_changes: Vec<(usize, f64)> = changes
            .iter()
            .filter_map(|(target, value)| match (target, value) {
                (Target::ScenarioField { field }, InputValue::Number(number)) => Some((*field, *number)),
                _ => None,
            })
            .collect();
        if !field_changes.is_empty() {
            scenario = self.scenario_with_fields(&field_changes).map_err(|error| fail(error.to_string()))?;
        }
        if variant.without_bumps {
            scenario.road.bumps.clear();
            scenario.shortest_bump = None;
        }
        if variant.without_roughness {
            scenario.road.roughness = None;
        }
        for (k, (target, value)) in changes.iter().enumerate() {
            let used = apply(&mut scenario, *target, *value).map_err(|error| fail(error.to_string()))?;
            if !used && k < inputs.len() {
                inputs[k] = InputValue::Unused;
            }
        }
        Ok((scenario, inputs))
    }

    /// Runs job `job` on the prepared bridge, recording only what its outputs need
    /// ([`Recording::Outputs`]: a row keeps each output's extremes, DIF and levels, so no modal
    /// history of the sample is kept).
    pub fn run_job(&self, bridge: &PreparedBridge, job: u64) -> Result<JobOutcome, StudyError> {
        let (scenario, inputs) = self.job_scenario(job)?;
        let outcome = run_transit_recorded(bridge, &scenario, Recording::Outputs, &mut crate::progress::Silent)
            .map_err(|error| {
                let (sample, variant) = self.job_place(job);
                StudyError::Run { sample, variant: self.variants[variant].name.clone(), error: Box::new(error) }
            })?;
        Ok(JobOutcome { job, inputs, summary: outcome.summary })
    }

    /// The header of `samples.csv` (with its line break), written by the `csv` crate.
    pub fn csv_header(&self) -> String {
        samples_csv::record(&self.header_fields())
    }

    /// The column names of `samples.csv`.
    fn header_fields(&self) -> Vec<String> {
        sample_columns(&self.variables, &self.scenario, self.design_outputs())
    }

    /// The outputs of the study's `[design_loads]` (none without it).
    fn design_outputs(&self) -> &[String] {
        self.design_loads.as_ref().map_or(&[], |design| &design.outputs)
    }

    /// The first fields of job `job`'s row as written by [`Study::csv_row`] (without a line
    /// break): sample, variant and the inputs; [`Study::check_rows`] compares them when resuming.
    pub fn row_prefix(&self, job: u64, inputs: &[InputValue]) -> String {
        samples_csv::record(&self.prefix_fields(job, inputs)).trim_end_matches('\n').to_string()
    }

    /// The fields of [`Study::row_prefix`].
    fn prefix_fields(&self, job: u64, inputs: &[InputValue]) -> Vec<String> {
        let (sample, variant) = self.job_place(job);
        let mut fields = vec![sample.to_string(), self.variants[variant].name.clone()];
        fields.extend(inputs.iter().map(|v| v.to_string()));
        fields
    }

    /// The inputs job `job` uses, without running it.
    pub fn job_inputs(&self, job: u64) -> Result<Vec<InputValue>, StudyError> {
        self.job_scenario(job).map(|(_, inputs)| inputs)
    }

    /// The whole `samples.csv` from the rows of every shard of a `count`-way split
    /// (`(index, text)` in any order, each text a shard's `samples.csv`): each shard once, each
    /// complete and of this study's jobs, concatenated in job order under one header. This is
    /// `hashi mcs merge` and `hashi.Study.merge`.
    pub fn merge_shard_rows(&self, count: u64, parts: &[(u64, String)]) -> Result<String, MergeError> {
        let mut parts: Vec<(u64, String)> =
            parts.iter().map(|(index, text)| (*index, normalise_samples_text(text))).collect();
        parts.sort_by_key(|(index, _)| *index);
        let given: Vec<u64> = parts.iter().map(|(index, _)| *index).collect();
        if given != (1..=count).collect::<Vec<_>>() {
            return Err(MergeError::Shards { given, count });
        }
        let header = self.csv_header();
        let mut merged = header.clone();
        for (index, text) in &parts {
            let jobs = Shard { index: *index, count }.jobs(self.job_count());
            let (length, rows) = self.check_rows(text, jobs.start).map_err(|source| MergeError::Rows {
                index: *index,
                count,
                source,
            })?;
            if rows != jobs.end - jobs.start || length != text.len() {
                return Err(MergeError::Incomplete { index: *index, count, rows, expected: jobs.end - jobs.start });
            }
            merged.push_str(&text[header.len()..]);
        }
        Ok(merged)
    }

    /// [`Study::recompute_rows`] for the rows of a merge (the shards' texts as given to
    /// [`Study::merge_shard_rows`], which has accepted them): the jobs of
    /// [`Study::rows_to_recompute`] over the whole study, each checked in its shard's text. A
    /// row that differs is [`MergeError::Rows`] of its shard.
    pub fn recompute_shard_rows(
        &self,
        bridge: &PreparedBridge,
        count: u64,
        parts: &[(u64, String)],
    ) -> Result<(), MergeError> {
        let recomputed = self.rows_to_recompute(0, self.job_count());
        for (index, text) in parts {
            let jobs = Shard { index: *index, count }.jobs(self.job_count());
            let mine: Vec<u64> = recomputed.iter().copied().filter(|job| jobs.contains(job)).collect();
            self.recompute_rows(bridge, &normalise_samples_text(text), jobs.start, &mine)
                .map_err(|source| MergeError::Rows { index: *index, count, source })?;
        }
        Ok(())
    }

    /// Runs the jobs `shard.start + done .. shard.end` on `threads` worker threads (0: one per
    /// core) and hands each job's `samples.csv` row ([`Study::csv_row`]) to `sink` in job order,
    /// on the calling thread; after each row it reports [`Phase::Samples`] (`done` of the shard's
    /// jobs) to `observer`. A cancel stops starting new jobs: the rows delivered stay delivered
    /// and the report says `stopped`. The first failing job (in order) or sink error ends the
    /// run after the rows before it.
    pub fn run_rows<S: Send>(
        &self,
        bridge: &PreparedBridge,
        shard: std::ops::Range<u64>,
        done: u64,
        threads: usize,
        observer: &mut dyn Observer,
        mut sink: impl FnMut(u64, String) -> Result<(), S>,
    ) -> Result<RunReport, RunnerError<StudyError, S>> {
        let total = shard.end - shard.start;
        let mut delivered = done;
        run_ordered(
            (shard.start + done)..shard.end,
            threads,
            |job| self.run_job(bridge, job).map(|outcome| self.csv_row(&outcome)),
            |job, row| -> Result<Flow, S> {
                sink(job, row)?;
                delivered += 1;
                Ok(match observer.report(Progress { phase: Phase::Samples, done: delivered, total: Some(total) }) {
                    Control::Continue => Flow::Continue,
                    Control::Cancel => Flow::Stop,
                })
            },
        )
    }

    /// The row of `samples.csv` of a job (with its line break), written by the `csv` crate (a
    /// field is quoted only where it needs to be). Numbers are written in Rust's shortest form
    /// that reads back to the same f64, so the summary computed from the file is the one
    /// computed from memory; a missing value is an empty field.
    pub fn csv_row(&self, outcome: &JobOutcome) -> String {
        let number = |value: Option<f64>| value.map(|v| format!("{v}")).unwrap_or_default();
        let mut fields = self.prefix_fields(outcome.job, &outcome.inputs);
        for output in &self.scenario.outputs {
            let summary = outcome.summary.outputs.get(&output.name);
            fields.push(number(summary.and_then(|s| s.dif)));
            fields.push(number(summary.and_then(|s| s.impact_factor)));
            // In the direction of the static extreme (displacements), else the larger in size.
            let extreme = summary.map(|s| {
                s.dynamic_extreme.unwrap_or(if s.max_dynamic.abs() >= s.min_dynamic.abs() {
                    s.max_dynamic
                } else {
                    s.min_dynamic
                })
            });
            fields.push(number(extreme));
            fields.push(number(summary.and_then(|s| s.static_extreme)));
            if self.design_outputs().contains(&output.name) {
                fields.push(number(summary.map(|s| s.max_dynamic)));
                fields.push(number(summary.map(|s| s.min_dynamic)));
            }
        }
        for wheel in &outcome.summary.wheels {
            fields.push(number(wheel.dlc));
        }
        samples_csv::record(&fields)
    }

    /// Checks the rows of a `samples.csv` text against this study for jobs starting at
    /// `first_job`: the header, then each complete line (ending in a line break; its fields
    /// read by the `csv` crate, one record a line) must have the right number of fields and
    /// the sample, variant and inputs of its job. Returns the byte
    /// length of the valid part (header and good rows) and the number of good rows. A last line
    /// without a line break (torn by an interruption) is not counted; any other bad line is an
    /// error.
    pub fn check_rows(&self, text: &str, first_job: u64) -> Result<(usize, u64), StudyError> {
        let header = self.csv_header();
        if !text.starts_with(&header) {
            let found = text.lines().next().unwrap_or("");
            return Err(StudyError::Rows {
                line: 1,
                message: format!("the header is not this study's (found `{found}`, expected `{}`)", header.trim_end()),
            });
        }
        let columns = self.header_fields().len();
        let mut length = header.len();
        let mut rows = 0u64;
        for (number, line) in text[header.len()..].split_inclusive('\n').enumerate() {
            let Some(line) = line.strip_suffix('\n') else { break };
            let job = first_job + rows;
            let fail = |message: String| StudyError::Rows { line: number + 2, message };
            let fields = samples_csv::fields(line);
            if fields.len() != columns {
                return Err(fail(format!("{} fields, expected {columns}", fields.len())));
            }
            let inputs = self.job_inputs(job).map_err(|error| fail(error.to_string()))?;
            let prefix = self.prefix_fields(job, &inputs);
            if fields[..prefix.len()] != prefix[..] {
                let prefix = self.row_prefix(job, &inputs);
                return Err(fail(format!("expected job {job} starting `{prefix}`: the rows are not this study's")));
            }
            length += line.len() + 1;
            rows += 1;
        }
        Ok((length, rows))
    }

    /// The jobs of `rows` kept rows (jobs `first_job..first_job + rows`) that
    /// [`Study::recompute_rows`] runs again when a study is resumed or merged: the first, the
    /// last and one between them chosen by a seed derived from the study's seed and the rows
    /// (so a longer file checks another middle row), at most [`RECOMPUTED_ROWS`] in all.
    pub fn rows_to_recompute(&self, first_job: u64, rows: u64) -> Vec<u64> {
        let mut jobs = Vec::new();
        if rows == 0 {
            return jobs;
        }
        jobs.push(first_job);
        if rows > 2 {
            let seed = derived_seed(derived_seed(self.seed, 2), first_job.wrapping_add(rows));
            jobs.push(first_job + 1 + seed % (rows - 2));
        }
        if rows > 1 {
            jobs.push(first_job + rows - 1);
        }
        jobs
    }

    /// Runs the jobs `jobs` again on `bridge` and requires each one's row in `text` (a
    /// `samples.csv` text of the rows from `first_job`, already accepted by
    /// [`Study::check_rows`]) to be byte for byte the row the run gives ([`Study::csv_row`]):
    /// the engine is deterministic, so a result value edited by hand (or damaged) in one of
    /// these rows is refused, naming the line, the job and the column. Rows not in `jobs` are
    /// not recomputed. A job outside the text's complete rows is an error.
    pub fn recompute_rows(
        &self,
        bridge: &PreparedBridge,
        text: &str,
        first_job: u64,
        jobs: &[u64],
    ) -> Result<(), StudyError> {
        let header = self.csv_header();
        let body = text.strip_prefix(header.as_str()).unwrap_or(text);
        let lines: Vec<&str> = body.split_inclusive('\n').filter(|line| line.ends_with('\n')).collect();
        let columns = self.header_fields();
        for &job in jobs {
            let index = job.checked_sub(first_job).filter(|index| *index < lines.len() as u64);
            let line = index.map_or(0, |index| index as usize + 2);
            let Some(found) = index.map(|index| lines[index as usize]) else {
                return Err(StudyError::Rows { line, message: format!("job {job} has no complete row to check") });
            };
            let expected = self.csv_row(&self.run_job(bridge, job)?);
            if found == expected {
                continue;
            }
            let (found_fields, expected_fields) =
                (samples_csv::fields(found.trim_end()), samples_csv::fields(expected.trim_end()));
            let column = (0..found_fields.len().max(expected_fields.len()))
                .find(|&k| found_fields.get(k) != expected_fields.get(k))
                .unwrap_or(0);
            let (sample, variant) = self.job_place(job);
            return Err(StudyError::Rows {
                line,
                message: format!(
                    "job {job} (sample {sample}, variant `{}`) run again gives `{}` in column `{}`, the row has \
                     `{}`: the row was edited or damaged (or computed on a machine whose floating-point arithmetic \
                     differs)",
                    self.variants[variant].name,
                    expected_fields.get(column).map_or("", String::as_str),
                    columns.get(column).map_or("?", String::as_str),
                    found_fields.get(column).map_or("", String::as_str),
                ),
            });
        }
        Ok(())
    }
}

/// At most this many kept rows are run again by [`Study::rows_to_recompute`] (the first, the
/// last and one between).
pub const RECOMPUTED_ROWS: u64 = 3;

/// A `samples.csv` text as [`Study::check_rows`] reads it: CRLF line endings made LF (an
/// editor or another platform may have rewritten the file) and blank lines at the end dropped.
/// A torn last line (without a line break) is kept, for `check_rows` to leave out.
pub fn normalise_samples_text(text: &str) -> String {
    let mut text = text.replace("\r\n", "\n");
    while let Some(body) = text.strip_suffix('\n') {
        let start = body.rfind('\n').map_or(0, |index| index + 1);
        if start == 0 || !body[start..].trim().is_empty() {
            break;
        }
        text.truncate(start);
    }
    text
}

/// Applies a value to the scenario; `Ok(false)` if the target no longer exists in it (a
/// removed bump or roughness).
fn apply(scenario: &mut Scenario, target: Target, value: InputValue) -> Result<bool, ValueError> {
    let number = match value {
        InputValue::Number(number) => number,
        InputValue::Seed(seed) => seed as f64,
        InputValue::Unused => return Ok(false),
    };
    match target {
        Target::SpeedKmh { vehicle } => {
            if !(number.is_finite() && number > 0.0) {
                return Err(ValueError::OutOfRange {
                    what: "speed".into(),
                    value: number,
                    unit: " km/h",
                    requirement: "positive",
                });
            }
            scenario.vehicles[vehicle].speed = SpeedProfile::Constant(number / 3.6);
        }
        Target::LateralOffset { vehicle } => {
            if !number.is_finite() {
                return Err(ValueError::OutOfRange {
                    what: "lateral offset".into(),
                    value: number,
                    unit: " m",
                    requirement: "finite",
                });
            }
            scenario.vehicles[vehicle].lateral_offset = number;
        }
        Target::AxleWeightFactor { vehicle, scale_springs } => {
            if !(number.is_finite() && number > 0.0) {
                return Err(ValueError::OutOfRange {
                    what: "axle weight factor".into(),
                    value: number,
                    unit: "",
                    requirement: "positive",
                });
            }
            scale_vehicle(&mut scenario.vehicles[vehicle].model, number, scale_springs)?;
        }
        Target::AxleLoadFactor { vehicle, axle, scale_springs } => {
            if !(number.is_finite() && number > 0.0) {
                return Err(ValueError::OutOfRange {
                    what: "axle weight factor".into(),
                    value: number,
                    unit: "",
                    requirement: "positive",
                });
            }
            scale_axle(&mut scenario.vehicles[vehicle].model, axle, number, scale_springs)?;
        }
        Target::BumpHeight { bump } => {
            let Some(found) = scenario.road.bumps.get_mut(bump) else { return Ok(false) };
            if !number.is_finite() {
                return Err(ValueError::OutOfRange {
                    what: "bump height".into(),
                    value: number,
                    unit: " m",
                    requirement: "finite",
                });
            }
            match &mut found.shape {
                BumpShape::HalfSine { height_m, .. }
                | BumpShape::Rectangular { height_m, .. }
                | BumpShape::Ramp { height_m, .. }
                | BumpShape::Step { height_m } => *height_m = number,
                _ => return Err(ValueError::TabulatedBump),
            }
        }
        // Applied before the other targets, by re-validating the scenario's text.
        Target::ScenarioField { .. } => {}
        Target::RoughnessSeed => {
            let InputValue::Seed(seed) = value else { return Err(ValueError::SeedNotInteger) };
            match &mut scenario.road.roughness {
                Some((_, old, _)) => *old = seed,
                None => return Ok(false),
            }
        }
    }
    Ok(true)
}

// ---------------------------------------------------------------------------------------------
// The summary.

/// Count, mean, standard deviation (n − 1), smallest and largest of a set of values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BasicStatistics {
    /// Values.
    pub count: usize,
    /// Mean.
    pub mean: Option<f64>,
    /// Standard deviation (divisor n − 1).
    pub std: Option<f64>,
    /// Smallest.
    pub min: Option<f64>,
    /// Largest.
    pub max: Option<f64>,
}

fn basic(values: &[f64]) -> BasicStatistics {
    let mut running = hashi_core::stats::RunningStatistics::new();
    for value in values {
        running.push(*value);
    }
    BasicStatistics {
        count: values.len(),
        mean: running.mean(),
        std: running.std(),
        min: values.iter().copied().reduce(f64::min),
        max: values.iter().copied().reduce(f64::max),
    }
}

/// A target index and how β compares with it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TargetSummary {
    /// Where it comes from.
    pub source: String,
    /// `serviceability`, `fatigue` or `ultimate`.
    pub limit_state: String,
    /// Lower end.
    pub beta_low: f64,
    /// Upper end.
    pub beta_high: f64,
    /// Reference period (years).
    pub reference_period_years: f64,
    /// `meets`, `within_range` or `below`.
    pub verdict: String,
}

/// Exceedance of one code value under one fitted distribution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CodeAssessmentSummary {
    /// The code.
    pub code: String,
    /// Its impact factor.
    pub code_value: f64,
    /// P(metric > code value) per passage (eqs. 4.3-4.5).
    pub exceedance_probability: f64,
    /// β = −Φ⁻¹(P); `null` in JSON when P = 0 (β = +∞) or 1 (read back as NaN).
    #[serde(deserialize_with = "number_or_null")]
    pub reliability_index: f64,
    /// N × P, if traffic was given (per day).
    pub expected_exceedances_per_day: Option<f64>,
    /// β against the targets.
    pub targets: Vec<TargetSummary>,
}

/// A fitted distribution, its goodness of fit and the code exceedances under it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FitSummary {
    /// `normal`, `lognormal` or `extreme_type_i`.
    pub distribution: String,
    /// Its parameters (mean/std, mu_ln/sigma_ln, location/scale).
    pub parameters: BTreeMap<String, f64>,
    /// Estimation method.
    pub method: String,
    /// Kolmogorov-Smirnov statistic D.
    pub ks_statistic: Option<f64>,
    /// Its p-value (parameters estimated from the same samples: optimistic).
    pub ks_p_value: Option<f64>,
    /// Correlation of the points on the matching probability paper.
    pub probability_paper_correlation: Option<f64>,
    /// Per code value.
    pub codes: Vec<CodeAssessmentSummary>,
    /// Why the fit failed, if it did.
    pub error: Option<String>,
}

/// The statistics of one output in one variant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OutputStatistics {
    /// The assessed metric (`impact_factor` or `dif_increment`).
    pub metric: String,
    /// Its statistics.
    pub statistics: BasicStatistics,
    /// DIF statistics.
    pub dif: BasicStatistics,
    /// Statistics of the dynamic extreme, in the direction of the static one (m or N).
    pub dynamic_extreme: BasicStatistics,
    /// Statistics of the static extreme (m or N).
    pub static_extreme: BasicStatistics,
    /// Histogram edges of the metric.
    pub histogram_edges: Vec<f64>,
    /// Histogram counts.
    pub histogram_counts: Vec<usize>,
    /// Fits.
    pub fits: Vec<FitSummary>,
    /// For an output of the study's `[design_loads]`: per code, the samples' dynamic extremes
    /// beside the design effects ([`crate::study_design`]); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_loads: Option<Vec<CodeDesignRatios>>,
}

/// One variant's results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VariantSummary {
    /// Name.
    pub name: String,
    /// Rows.
    pub samples: usize,
    /// Inputs used, per variable.
    pub inputs: BTreeMap<String, BasicStatistics>,
    /// Per assessed output.
    pub outputs: BTreeMap<String, OutputStatistics>,
    /// DLC per tyre.
    pub wheels: BTreeMap<String, BasicStatistics>,
}

/// A code value as reported.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CodeValueSummary {
    /// Code.
    pub code: String,
    /// Impact factor.
    pub value: f64,
}

/// `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudySummary {
    /// The layout version of the study's `summary.json` ([`STUDY_SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// Title.
    pub title: String,
    /// Study file.
    pub study: String,
    /// Hashi version.
    pub hashi_version: String,
    /// Seed.
    pub seed: u64,
    /// Samples per variant requested.
    pub samples: u64,
    /// Rows read.
    pub rows: usize,
    /// Loaded length for the codes (m).
    pub span_m: f64,
    /// The code values.
    pub code_values: Vec<CodeValueSummary>,
    /// Passages per day, if traffic was given.
    pub vehicles_per_day: Option<f64>,
    /// The result tables written next to this file ([`TABLE_FILES`]: running statistics and
    /// probability papers, see [`Study::tables`]); the histograms are in this file.
    pub tables: Vec<String>,
    /// The unit of every statistic's quantity: the assessed metric and the DLC (`-`), and
    /// each drawn input by its name (`..._kmh`: km/h, `..._m`: m, factors and seeds: `-`);
    /// with design loads, `design_ratio` and `exceedance_fraction` (`-`; each output's effects
    /// carry their own unit).
    pub units: BTreeMap<String, String>,
    /// The design static effects of the study's `[design_loads]` (computed once per study on
    /// its bridge); absent without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_loads: Option<StudyDesignEffects>,
    /// Per variant, in the study's order.
    pub variants: Vec<VariantSummary>,
}

/// A number that serde_json wrote as `null` (it writes every non-finite float so), read back
/// as NaN.
fn number_or_null<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(deserializer)?.unwrap_or(f64::NAN))
}

/// Why the rows of a study's shards cannot be merged.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// Not every shard 1 to `count` is given exactly once.
    #[error("the shards given are {given:?}; every shard 1 to {count} is needed once")]
    Shards {
        /// The shard indices given, sorted.
        given: Vec<u64>,
        /// The split.
        count: u64,
    },
    /// A shard's rows are not its jobs' rows.
    #[error("shard {index}/{count}: {source}")]
    Rows {
        /// The shard.
        index: u64,
        /// The split.
        count: u64,
        /// What is wrong with its rows.
        source: StudyError,
    },
    /// A shard is not finished.
    #[error("shard {index}/{count} has {rows} complete rows of {expected}; finish it with --resume")]
    Incomplete {
        /// The shard.
        index: u64,
        /// The split.
        count: u64,
        /// Complete rows found.
        rows: u64,
        /// Rows of its jobs.
        expected: u64,
    },
}

/// The version of the layout of a study's `summary.json` (raised when a field changes meaning
/// or shape).
pub const STUDY_SCHEMA_VERSION: u32 = 1;

/// The unit of a drawn input, from the suffix of its name (`speed_kmh`, `offset_m`, ...).
fn input_unit(name: &str) -> &'static str {
    if name.ends_with("_kmh") {
        "km/h"
    } else if name.ends_with("_m") {
        "m"
    } else if name.ends_with("_s") {
        "s"
    } else {
        "-"
    }
}

fn limit_state_name(state: LimitState) -> &'static str {
    match state {
        LimitState::Serviceability => "serviceability",
        LimitState::Fatigue => "fatigue",
        LimitState::Ultimate => "ultimate",
    }
}

fn parameters(distribution: &Distribution) -> BTreeMap<String, f64> {
    let pairs: Vec<(&str, f64)> = match *distribution {
        Distribution::Normal { mean, std } => vec![("mean", mean), ("std", std)],
        Distribution::Lognormal { mu_ln, sigma_ln } => vec![("mu_ln", mu_ln), ("sigma_ln", sigma_ln)],
        Distribution::ExtremeTypeI { location, scale } => {
            vec![("location", location), ("scale", scale), ("alpha", 1.0 / scale)]
        }
        _ => Vec::new(),
    };
    let mut map: BTreeMap<String, f64> = pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    map.insert("mean_of_fit".into(), distribution.mean());
    map.insert("std_of_fit".into(), distribution.std());
    map
}

fn fit_summary(name: &str, values: &[f64], assessment: &Assessment) -> FitSummary {
    let fitted = fit_named(name, values);
    let empty = |error: String| FitSummary {
        distribution: name.into(),
        parameters: BTreeMap::new(),
        method: String::new(),
        ks_statistic: None,
        ks_p_value: None,
        probability_paper_correlation: None,
        codes: Vec::new(),
        error: Some(error),
    };
    let fit = match fitted {
        Ok(fit) => fit,
        Err(error) => return empty(error.to_string()),
    };
    let goodness = goodness_of_fit(values, &fit.distribution).ok();
    let mut codes = Vec::new();
    for code in &assessment.codes {
        match assess_code_value(&fit.distribution, code.value, assessment.vehicles_per_day, &assessment.targets) {
            Ok(result) => codes.push(CodeAssessmentSummary {
                code: code.code.clone(),
                code_value: code.value,
                exceedance_probability: result.exceedance_probability,
                reliability_index: result.reliability_index,
                expected_exceedances_per_day: result.expected_exceedances_per_day,
                targets: result
                    .targets
                    .iter()
                    .map(|t| TargetSummary {
                        source: t.target.source.to_string(),
                        limit_state: limit_state_name(t.target.limit_state).to_string(),
                        beta_low: t.target.beta_low,
                        beta_high: t.target.beta_high,
                        reference_period_years: t.target.reference_period_years,
                        verdict: match t.verdict {
                            TargetVerdict::Meets => "meets",
                            TargetVerdict::WithinRange => "within_range",
                            TargetVerdict::Below => "below",
                        }
                        .to_string(),
                    })
                    .collect(),
            }),
            Err(error) => return empty(error.to_string()),
        }
    }
    FitSummary {
        distribution: name.into(),
        parameters: parameters(&fit.distribution),
        method: format!("{:?}", fit.method),
        ks_statistic: goodness.map(|g| g.kolmogorov_smirnov.statistic),
        ks_p_value: goodness.map(|g| g.kolmogorov_smirnov.p_value),
        probability_paper_correlation: goodness.and_then(|g| g.probability_paper_correlation),
        codes,
        error: None,
    }
}

/// The header and the rows of a `samples.csv` text (or of a study's result table), each split
/// into its fields by the `csv` crate (one record a line; a quoted field unquoted).
pub fn table_fields(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let Rows { header, rows } = Rows::new(text);
    (header, rows)
}

/// The rows of a `samples.csv` text, split into fields by the `csv` crate (one record a line).
struct Rows {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Rows {
    fn new(text: &str) -> Rows {
        let mut lines = text.lines();
        let header = samples_csv::fields(lines.next().unwrap_or(""));
        Rows { header, rows: lines.map(samples_csv::fields).collect() }
    }

    /// The rows of a variant, in file (sample) order.
    fn of_variant(&self, variant: &str) -> Vec<&Vec<String>> {
        self.rows.iter().filter(|row| row.get(1).map(String::as_str) == Some(variant)).collect()
    }

    /// The non-empty values of column `name` in `rows` (none if there is no such column).
    fn values(&self, rows: &[&Vec<String>], name: &str) -> Result<Vec<f64>, StudyError> {
        let Some(k) = self.header.iter().position(|h| *h == name) else { return Ok(Vec::new()) };
        let mut out = Vec::new();
        for row in rows {
            match row.get(k) {
                Some(field) if !field.is_empty() => out.push(field.parse::<f64>().map_err(|_| {
                    let line = self.rows.iter().position(|r| std::ptr::eq(r, *row)).map_or(0, |i| i + 2);
                    StudyError::Rows { line, message: format!("`{field}` in column `{name}` is not a number") }
                })?),
                _ => {}
            }
        }
        Ok(out)
    }
}

/// The fitted distribution `name` (`normal`, `lognormal` or `extreme_type_i`) of `values`: the
/// normal by mean and std (n − 1), the lognormal by the mean and std of ln x, the extreme type I
/// by maximum likelihood (by moments if that fails).
fn fit_named(name: &str, values: &[f64]) -> Result<hashi_core::stats::Fit, StatsError> {
    match name {
        "normal" => fit_normal(values),
        "lognormal" => fit_lognormal(values),
        _ => fit_extreme_type_i(values, FitMethod::MaximumLikelihood)
            .or_else(|_| fit_extreme_type_i(values, FitMethod::Moments)),
    }
}

/// The fitted distributions, in the order of `summary.json` and `probability_papers.csv`.
const FITS: [&str; 3] = ["normal", "lognormal", "extreme_type_i"];

/// The result tables of a study (see [`Study::tables`]): the rows as data (what the plots
/// draw) and as the CSV texts of `convergence.csv` and `probability_papers.csv` (header line
/// included, written by the `csv` crate).
#[derive(Clone, Debug, PartialEq)]
pub struct StudyTables {
    /// `convergence.csv`.
    pub convergence: String,
    /// `probability_papers.csv`.
    pub probability_papers: String,
    /// Per variant and assessed output, its metric's values in sample order (dimensionless).
    pub series: Vec<MetricSeries>,
    /// The rows of `convergence.csv`.
    pub convergence_rows: Vec<ConvergenceRow>,
    /// The rows of `probability_papers.csv`.
    pub paper_rows: Vec<PaperRow>,
}

/// The assessed metric of one output in one variant, in sample order (samples without a
/// value left out).
#[derive(Clone, Debug, PartialEq)]
pub struct MetricSeries {
    /// The variant.
    pub variant: String,
    /// The assessed output.
    pub output: String,
    /// The metric's values (dimensionless: DIF − 1 or the impact factor).
    pub values: Vec<f64>,
}

/// One row of `convergence.csv`: the running statistics of a metric after `count` samples.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvergenceRow {
    /// The variant.
    pub variant: String,
    /// The assessed output.
    pub output: String,
    /// The samples counted so far.
    pub count: usize,
    /// Their mean (dimensionless).
    pub mean: Option<f64>,
    /// Their standard deviation (divisor n − 1; none for one sample).
    pub std: Option<f64>,
}

/// One row of `probability_papers.csv`: a sample on a probability paper with the fitted and
/// least-squares lines at its reduced variate (see [`Study::tables`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PaperRow {
    /// The variant.
    pub variant: String,
    /// The assessed output.
    pub output: String,
    /// `normal`, `lognormal` or `extreme_type_i`.
    pub paper: &'static str,
    /// Rank i (1-based) in increasing order.
    pub rank: usize,
    /// The value x₍ᵢ₎.
    pub value: f64,
    /// Its abscissa on the paper (x, or ln x on lognormal paper).
    pub abscissa: f64,
    /// pᵢ = i/(n + 1).
    pub plotting_position: f64,
    /// sᵢ.
    pub reduced_variate: f64,
    /// The fitted distribution's abscissa at sᵢ.
    pub fit_abscissa: f64,
    /// The least-squares line's abscissa at sᵢ.
    pub regression_abscissa: f64,
}

/// The file names of the result tables, as referenced from `summary.json`.
pub const TABLE_FILES: [&str; 2] = ["convergence.csv", "probability_papers.csv"];

impl Study {
    /// The assessed metric of `output` in `rows` (sample order).
    fn metric_values(&self, table: &Rows, rows: &[&Vec<String>], output: &str) -> Result<Vec<f64>, StudyError> {
        Ok(match self.assessment.metric {
            Metric::ImpactFactor => table.values(rows, &output_column(output, "impact_factor"))?,
            Metric::DifIncrement => {
                table.values(rows, &output_column(output, "dif"))?.into_iter().map(|d| d - 1.0).collect()
            }
        })
    }

    /// The result tables of the rows of a `samples.csv` text (header included), per variant (in
    /// the study's order) and assessed output (in the assessment's order), computed from the
    /// file like [`Study::summarize`] so that resumed and merged studies give the same bytes.
    /// Numbers are in Rust's shortest exact form; an empty field is a value that does not exist.
    ///
    /// `convergence.csv`: `variant,output,metric,count,mean,std`, one line per sample (every
    /// sample, in sample order): the running mean and standard deviation (divisor n − 1, empty
    /// for count 1) of the metric (dimensionless) over the first `count` samples.
    ///
    /// `probability_papers.csv`: `variant,output,paper,rank,value,abscissa,plotting_position,
    /// reduced_variate,fit_abscissa,regression_abscissa`, for each paper (`normal`, `lognormal`,
    /// `extreme_type_i`) the n samples in increasing order: rank i (1-based), the value x₍ᵢ₎, its
    /// abscissa on the paper (x, or ln x on lognormal paper), the Weibull plotting position
    /// pᵢ = i/(n + 1), the reduced variate sᵢ (Φ⁻¹(pᵢ), or −ln(−ln pᵢ) on extreme type I paper);
    /// `fit_abscissa` is the fitted distribution of `summary.json` (the one whose exceedance
    /// probabilities are reported) at sᵢ, a straight line on its own paper: μ + σ s,
    /// μ_ln + σ_ln s, u + s/α; `regression_abscissa` the least-squares line of abscissa on
    /// reduced variate (the graphical fit). A paper the samples cannot go on (fewer than 2,
    /// all equal, or a value ≤ 0 on lognormal paper) has no lines.
    ///
    /// The histograms are not repeated here: they are in `summary.json`
    /// (`histogram_edges`, `histogram_counts` per output).
    pub fn tables(&self, text: &str) -> Result<StudyTables, StudyError> {
        let table = Rows::new(text);
        let metric = self.assessment.metric.name();
        let (mut series, mut convergence_rows, mut paper_rows) = (Vec::new(), Vec::new(), Vec::new());
        for variant in &self.variants {
            let mine = table.of_variant(&variant.name);
            for output in &self.assessment.outputs {
                let values = self.metric_values(&table, &mine, output)?;
                let mut running = hashi_core::stats::RunningStatistics::new();
                for (index, value) in values.iter().enumerate() {
                    running.push(*value);
                    convergence_rows.push(ConvergenceRow {
                        variant: variant.name.clone(),
                        output: output.clone(),
                        count: index + 1,
                        mean: running.mean(),
                        std: running.std(),
                    });
                }
                for (name, paper) in FITS.iter().zip([
                    ProbabilityPaper::Normal,
                    ProbabilityPaper::Lognormal,
                    ProbabilityPaper::ExtremeTypeI,
                ]) {
                    let (Ok(plot), Ok(fit)) = (probability_paper(&values, paper), fit_named(name, &values)) else {
                        continue;
                    };
                    let line = match fit.distribution {
                        Distribution::Normal { mean, std } => StraightLine { intercept: mean, slope: std },
                        Distribution::Lognormal { mu_ln, sigma_ln } => {
                            StraightLine { intercept: mu_ln, slope: sigma_ln }
                        }
                        Distribution::ExtremeTypeI { location, scale } => {
                            StraightLine { intercept: location, slope: scale }
                        }
                        _ => continue,
                    };
                    paper_rows.extend(plot.points.iter().enumerate().map(|(rank, point)| PaperRow {
                        variant: variant.name.clone(),
                        output: output.clone(),
                        paper: name,
                        rank: rank + 1,
                        value: point.value,
                        abscissa: point.abscissa,
                        plotting_position: point.plotting_position,
                        reduced_variate: point.reduced_variate,
                        fit_abscissa: line.at(point.reduced_variate),
                        regression_abscissa: plot.line.at(point.reduced_variate),
                    }));
                }
                series.push(MetricSeries { variant: variant.name.clone(), output: output.clone(), values });
            }
        }
        let number = |value: Option<f64>| value.map(|v| format!("{v}")).unwrap_or_default();
        let mut convergence = samples_csv::record(&["variant", "output", "metric", "count", "mean", "std"]);
        for row in &convergence_rows {
            let (count, mean, std) = (row.count.to_string(), number(row.mean), number(row.std));
            let fields = [row.variant.as_str(), row.output.as_str(), metric, &count, &mean, &std];
            convergence.push_str(&samples_csv::record(&fields));
        }
        let mut probability_papers = samples_csv::record(&[
            "variant",
            "output",
            "paper",
            "rank",
            "value",
            "abscissa",
            "plotting_position",
            "reduced_variate",
            "fit_abscissa",
            "regression_abscissa",
        ]);
        for row in &paper_rows {
            let mut fields = vec![row.variant.clone(), row.output.clone(), row.paper.to_string(), row.rank.to_string()];
            fields.extend(
                [
                    row.value,
                    row.abscissa,
                    row.plotting_position,
                    row.reduced_variate,
                    row.fit_abscissa,
                    row.regression_abscissa,
                ]
                .map(|value| format!("{value}")),
            );
            probability_papers.push_str(&samples_csv::record(&fields));
        }
        Ok(StudyTables { convergence, probability_papers, series, convergence_rows, paper_rows })
    }

    /// The design static effects of the study's `[design_loads]` on `bridge` (the study's
    /// prepared bridge), computed once per study ([`study_design_effects`]); `None` for a study
    /// without `[design_loads]`.
    pub fn design_effects(&self, bridge: &PreparedBridge) -> Result<Option<StudyDesignEffects>, StudyError> {
        self.design_effects_observed(bridge, &mut crate::progress::Silent)
    }

    /// [`Study::design_effects`] reporting to `observer` after each code on each output
    /// ([`Phase::StaticSolutions`]); a cancel is [`StudyError::DesignLoads`] holding
    /// [`RunError::Cancelled`].
    pub fn design_effects_observed(
        &self,
        bridge: &PreparedBridge,
        observer: &mut dyn Observer,
    ) -> Result<Option<StudyDesignEffects>, StudyError> {
        let Some(design) = &self.design_loads else { return Ok(None) };
        study_design_effects(bridge, &self.scenario, design, observer)
            .map(Some)
            .map_err(|error| StudyError::DesignLoads(Box::new(error)))
    }

    /// `design` checked against the study's `[design_loads]`: present exactly when the study
    /// has one, with its codes and an entry for each of its outputs.
    fn checked_design<'d>(
        &self,
        design: Option<&'d StudyDesignEffects>,
    ) -> Result<Option<&'d StudyDesignEffects>, StudyError> {
        match (&self.design_loads, design) {
            (None, None) => Ok(None),
            (Some(_), None) => Err(StudyError::NoDesignEffects),
            (None, Some(_)) => Err(StudyError::OtherDesignEffects("the study has no [design_loads]".into())),
            (Some(wanted), Some(given)) => {
                if given.codes != wanted.codes {
                    let names = |codes: &[hashi_input::design_loads::DesignCodeChoice]| {
                        codes.iter().map(|code| code.name()).collect::<Vec<_>>().join(", ")
                    };
                    return Err(StudyError::OtherDesignEffects(format!(
                        "codes {}, the study's are {}",
                        names(&given.codes),
                        names(&wanted.codes)
                    )));
                }
                for output in &wanted.outputs {
                    let codes = given.outputs.get(output).map(|effects| effects.codes.len());
                    if codes != Some(wanted.codes.len()) {
                        return Err(StudyError::OtherDesignEffects(format!("no design effects of output `{output}`")));
                    }
                }
                Ok(Some(given))
            }
        }
    }

    /// `summary.json` of the rows of a `samples.csv` text (header included), per variant and
    /// assessed output: statistics, histogram, the three fits with their goodness of fit, and
    /// per fit the exceedance of each code value with β and the expected exceedances per day;
    /// for a study with `[design_loads]`, its design effects (`design`, from
    /// [`Study::design_effects`]; required then, refused otherwise) and per variant and output
    /// of the design loads the samples' extremes beside them ([`design_ratios`]).
    /// Computed from the file, so a resumed or merged study gives the same summary as one run.
    /// The running statistics and the probability-paper points are in the tables of
    /// [`Study::tables`] (named in [`StudySummary::tables`]).
    pub fn summarize(&self, text: &str, design: Option<&StudyDesignEffects>) -> Result<StudySummary, StudyError> {
        let design = self.checked_design(design)?;
        let table = Rows::new(text);
        let rows = &table.rows;
        let values = |rows: &[&Vec<String>], name: &str| table.values(rows, name);
        let mut variants = Vec::new();
        for variant in &self.variants {
            let mine = table.of_variant(&variant.name);
            let mut inputs = BTreeMap::new();
            for variable in &self.variables {
                inputs.insert(variable.name.clone(), basic(&values(&mine, &variable.name)?));
            }
            let mut outputs = BTreeMap::new();
            for output in &self.assessment.outputs {
                let metric_values = self.metric_values(&table, &mine, output)?;
                let (edges, counts) = match histogram(
                    &metric_values,
                    (metric_values.len() as f64).sqrt().ceil().clamp(5.0, 50.0) as usize,
                ) {
                    Ok(h) => (h.edges, h.counts),
                    Err(_) => (Vec::new(), Vec::new()),
                };
                let fits = FITS.iter().map(|name| fit_summary(name, &metric_values, &self.assessment)).collect();
                let design_loads = match design.and_then(|design| design.outputs.get(output)) {
                    Some(effects) => {
                        let [largest, smallest] = DESIGN_COLUMNS.map(|what| output_column(output, what));
                        Some(design_ratios(effects, &values(&mine, &largest)?, &values(&mine, &smallest)?))
                    }
                    None => None,
                };
                outputs.insert(
                    output.clone(),
                    OutputStatistics {
                        metric: self.assessment.metric.name().to_string(),
                        statistics: basic(&metric_values),
                        dif: basic(&values(&mine, &output_column(output, "dif"))?),
                        dynamic_extreme: basic(&values(&mine, &output_column(output, "dynamic_extreme"))?),
                        static_extreme: basic(&values(&mine, &output_column(output, "static_extreme"))?),
                        histogram_edges: edges,
                        histogram_counts: counts,
                        fits,
                        design_loads,
                    },
                );
            }
            let mut wheels = BTreeMap::new();
            for vehicle in &self.scenario.vehicles {
                for tyre in vehicle.model.tyre_names() {
                    let name = wheel_column(&vehicle.name, &tyre);
                    wheels.insert(name.clone(), basic(&values(&mine, &name)?));
                }
            }
            variants.push(VariantSummary { name: variant.name.clone(), samples: mine.len(), inputs, outputs, wheels });
        }
        let mut units = BTreeMap::new();
        units.insert(self.assessment.metric.name().to_string(), "-".to_string());
        units.insert("dlc".to_string(), "-".to_string());
        if design.is_some() {
            units.insert("design_ratio".to_string(), "-".to_string());
            units.insert("exceedance_fraction".to_string(), "-".to_string());
        }
        for variant in &variants {
            for name in variant.inputs.keys() {
                units.insert(name.clone(), input_unit(name).to_string());
            }
        }
        Ok(StudySummary {
            schema_version: STUDY_SCHEMA_VERSION,
            units,
            title: self.title.clone(),
            study: self.path.display().to_string(),
            hashi_version: env!("CARGO_PKG_VERSION").to_string(),
            seed: self.seed,
            samples: self.samples,
            rows: rows.len(),
            span_m: self.assessment.span_m,
            code_values: self
                .assessment
                .codes
                .iter()
                .map(|c| CodeValueSummary { code: c.code.clone(), value: c.value })
                .collect(),
            vehicles_per_day: self.assessment.vehicles_per_day,
            tables: TABLE_FILES.iter().map(|name| name.to_string()).collect(),
            design_loads: design.cloned(),
            variants,
        })
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn samples_text_is_normalised_to_lf_without_trailing_blank_lines_keeping_a_torn_line() {
        assert_eq!(normalise_samples_text("h\r\n1,a\r\n"), "h\n1,a\n");
        assert_eq!(normalise_samples_text("h\n1,a\n\n \n\r\n"), "h\n1,a\n");
        assert_eq!(normalise_samples_text("h\n\n"), "h\n");
        assert_eq!(normalise_samples_text("h\n1,a\n2,a,0.5"), "h\n1,a\n2,a,0.5");
        assert_eq!(normalise_samples_text("h\n1,a\n"), "h\n1,a\n");
    }

    /// The fingerprint is the same on every load of unchanged files (so a resume is accepted)
    /// and changes with a measured road profile the scenario names, which alone of the inputs
    /// changes its content hash.
    #[test]
    fn the_fingerprint_is_stable_and_covers_a_referenced_road_profile() {
        let folder = std::env::temp_dir().join(format!("hashi-study-fingerprint-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&folder);
        std::fs::create_dir_all(&folder).unwrap();
        std::fs::write(folder.join("scenario.toml"), SCENARIO_WITH_PROFILE).unwrap();
        let profile = |slope: f64| {
            let mut text = String::from("x_m,left_mm,right_mm\n");
            for i in 0..=600 {
                let x = -100.0 + 0.5 * i as f64;
                text.push_str(&format!("{x},{},{}\n", slope * x, -slope * x));
            }
            text
        };
        std::fs::write(folder.join("profile.csv"), profile(0.01)).unwrap();
        let study_text = "scenario = \"scenario.toml\"\nsamples = 2\nseed = 1\n[[variables]]\nname = \"speed_kmh\"\n\
                          target = \"vehicles[0].speed_kmh\"\n\
                          distribution = { kind = \"uniform\", lower = 60.0, upper = 80.0 }\n\
                          [assessment]\nspan_m = 30.0\ncodes = [\"aashto\"]\n";
        std::fs::write(folder.join("study.toml"), study_text).unwrap();
        let first = load_study(&folder.join("study.toml")).unwrap();
        let again = load_study(&folder.join("study.toml")).unwrap();
        assert_eq!(first.fingerprint, again.fingerprint);
        assert_eq!(first.inputs, again.inputs);
        let roles: Vec<&str> = first.inputs.iter().map(|input| input.role.as_str()).collect();
        assert_eq!(roles, ["study", "scenario", "road.profile.path"]);

        std::fs::write(folder.join("profile.csv"), profile(0.02)).unwrap();
        let changed = load_study(&folder.join("study.toml")).unwrap();
        assert_ne!(changed.fingerprint, first.fingerprint);
        assert_eq!(changed.inputs[..2], first.inputs[..2]);
        assert_ne!(changed.inputs[2].hash, first.inputs[2].hash);
        std::fs::remove_dir_all(&folder).unwrap();
    }

    const SCENARIO_WITH_PROFILE: &str = r#"
title = "test: sprung mass on a rough road with a bump"
[bridge.continuous_beam]
spans_m = [30.0]
elements_per_span = 20
supports = [{ kind = "pin" }, { kind = "roller" }]
[bridge.continuous_beam.section]
youngs_modulus_pa = 2.1e11
shear_modulus_pa = 8.1e10
area_m2 = 0.1
second_moment_vertical_m4 = 0.02
second_moment_lateral_m4 = 0.05
torsion_constant_m4 = 0.01
mass_per_length_kg_per_m = 800.0
rotary_inertia_kg_m2_per_m = 120.0
[modes]
up_to_hz = 40.0
[damping]
uniform = 0.02
[[vehicles]]
name = "sprung mass"
speed_kmh = 72.0
start_m = -2.0
model = { kind = "sprung_mass", mass_kg = 5000.0, stiffness_n_per_m = 2.0e6, damping_n_s_per_m = 2.0e4 }
[road]
spacing_m = 0.05
profile = { path = "profile.csv", millimetres = true }
bumps = [{ shape = "half_sine", start_m = 10.0, height_m = 0.02, length_m = 1.0 }]
[analysis]
time_step_s = 0.002
run_out_s = 0.2
[[outputs]]
name = "midspan"
x_m = 15.0
[[outputs]]
name = "quarter"
x_m = 7.5
[[outputs]]
name = "entrance_bearing"
quantity = "reaction"
support = 0
"#;
}
