//! Comparisons for `hashi compare`: the runner of a comparison file read and validated by
//! [`hashi_input::comparison_file`] (its format, columns and metrics are documented there; its
//! types are re-exported here). It runs the cases (one eigen-analysis per distinct bridge, cases
//! in parallel), reads the columns' values from their transit summaries, and computes the
//! correlations between columns (the source's DLC against DIF − 1) and reductions between levels
//! of an axis (the source's vibration reduction level VRL of a countermeasure).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hashi_core::metrics::correlation_coefficient;
use hashi_core::signal::vibration_reduction_level_db;
use serde::{Deserialize, Serialize};

use crate::progress::{Control, Observer, Phase, Progress, Silent};
use crate::transit_run::{
    OutputSummary, Recording, RunError, TransitSummary, prepare_bridge_observed, run_transit_recorded,
    transit_memory_bytes,
};
use hashi_core::montecarlo::{Flow, RunnerError, run_ordered};
use hashi_input::comparison_file::ComparisonDefinition;
/// The comparison file's types, read and validated by [`hashi_input::comparison_file`].
pub use hashi_input::comparison_file::{
    Axis, AxisInput, BarChartInput, BarChartSpec, Case, Column, ComparisonFile, Correlation, CorrelationInput,
    LevelInput, OUTPUT_METRIC_NAMES, Reduction, ReductionInput, SpectrumChartInput, SpectrumChartSpec, SpectrumKind,
    slug,
};
use hashi_input::error::InputError;

/// How a metric is read from an output's summary (`None` where it is not defined).
type MetricOf = fn(&OutputSummary) -> Option<f64>;

/// The metrics of an output a column may name, and how each is read (units of the output).
pub const OUTPUT_METRICS: [(&str, MetricOf); 16] = [
    ("max_dynamic", |o| Some(o.max_dynamic)),
    ("min_dynamic", |o| Some(o.min_dynamic)),
    ("peak_abs", |o| Some(o.max_dynamic.abs().max(o.min_dynamic.abs()))),
    ("static_extreme", |o| o.static_extreme),
    ("dynamic_extreme", |o| o.dynamic_extreme),
    ("dif", |o| o.dif),
    ("dif_increment", |o| o.dif.map(|dif| dif - 1.0)),
    ("impact_factor", |o| o.impact_factor),
    ("rms", |o| o.rms),
    ("vl_db", |o| o.vl_db),
    ("oal_db", |o| o.oal_db),
    ("vl_max_db", |o| o.vl_max_db),
    ("mtvv_m_per_s2", |o| o.mtvv_m_per_s2),
    ("dominant_frequency_hz", |o| o.dominant_frequency_hz),
    ("inertia_rms", |o| o.inertia_rms),
    ("inertia_max_abs", |o| o.inertia_max_abs),
];

/// A column's value in a transit summary.
pub trait ColumnValue {
    /// Its value in `summary` (`None`: not defined for it, e.g. the DIF of an acceleration, or
    /// the output or vehicle is not in that case); units of the output, N for a wheel load, and
    /// dimensionless for a DLC.
    fn value(&self, summary: &TransitSummary) -> Option<f64>;
}

impl ColumnValue for Column {
    fn value(&self, summary: &TransitSummary) -> Option<f64> {
        match self {
            Column::Output { output, metric } => output_metric(summary.outputs.get(output)?, metric),
            Column::MeanDlc { vehicle } => {
                let values: Vec<f64> =
                    summary.wheels.iter().filter(|w| &w.vehicle == vehicle).filter_map(|w| w.dlc).collect();
                (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
            }
            Column::TyreDlc { vehicle, tyre } => {
                summary.wheels.iter().find(|w| &w.vehicle == vehicle && &w.tyre_name == tyre)?.dlc
            }
            Column::MaxWheelLoad { vehicle } => {
                summary.wheels.iter().filter(|w| &w.vehicle == vehicle).map(|w| w.max_load_n).reduce(f64::max)
            }
        }
    }
}

/// A metric of an output summary (units of the output; `None` where it is not defined or
/// `metric` is not one of [`OUTPUT_METRICS`]).
pub fn output_metric(output: &OutputSummary, metric: &str) -> Option<f64> {
    OUTPUT_METRICS.iter().find(|(name, _)| *name == metric).and_then(|(_, read)| read(output))
}

/// One case's spectrum of one output: abscissae (Hz; band centres for octaves) and values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CaseSpectrum {
    /// Frequencies (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Amplitudes (m/s²) or band levels (dB).
    pub values: Vec<f64>,
}

/// A validated comparison, ready to run (built from a [`ComparisonDefinition`]).
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The comparison file.
    pub path: PathBuf,
    /// Title.
    pub title: String,
    /// The base scenario file.
    pub scenario_path: PathBuf,
    /// Axes.
    pub axes: Vec<Axis>,
    /// Cases in order.
    pub cases: Vec<Case>,
    /// Per distinct bridge: the indices of its cases.
    pub bridges: Vec<Vec<usize>>,
    /// Columns of the printed table.
    pub columns: Vec<Column>,
    /// Every column of `cases.csv`.
    pub all_columns: Vec<Column>,
    /// Correlations.
    pub correlations: Vec<Correlation>,
    /// Reductions.
    pub reductions: Vec<Reduction>,
    /// Bar charts.
    pub bar_charts: Vec<BarChartSpec>,
    /// Spectrum charts.
    pub spectrum_charts: Vec<SpectrumChartSpec>,
}

impl From<ComparisonDefinition> for Comparison {
    fn from(definition: ComparisonDefinition) -> Comparison {
        let ComparisonDefinition {
            path,
            title,
            scenario_path,
            axes,
            cases,
            bridges,
            columns,
            all_columns,
            correlations,
            reductions,
            bar_charts,
            spectrum_charts,
        } = definition;
        Comparison {
            path,
            title,
            scenario_path,
            axes,
            cases,
            bridges,
            columns,
            all_columns,
            correlations,
            reductions,
            bar_charts,
            spectrum_charts,
        }
    }
}

/// Reads and validates a comparison file and every case's scenario
/// ([`hashi_input::comparison_file`]).
pub fn load_comparison(path: &Path) -> Result<Comparison, InputError> {
    hashi_input::comparison_file::load_comparison_file(path).map(Comparison::from)
}

/// Parses and validates comparison text ([`hashi_input::comparison_file::parse_comparison_file`];
/// `path` names it in errors and anchors the scenario).
pub fn parse_comparison(path: &Path, source: &str) -> Result<Comparison, InputError> {
    hashi_input::comparison_file::parse_comparison_file(path, source).map(Comparison::from)
}

/// The least-squares line and Pearson's r of one group.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupCorrelation {
    /// The group's level labels joined by `, ` (`all` without grouping).
    pub label: String,
    /// The cases with both values.
    pub cases: usize,
    /// Pearson's r (`None` below three cases or without spread).
    pub correlation: Option<f64>,
    /// Slope of y = intercept + slope x (y per x unit).
    pub slope: Option<f64>,
    /// Intercept (y unit).
    pub intercept: Option<f64>,
    /// The abscissae used.
    pub x: Vec<f64>,
    /// The ordinates used.
    pub y: Vec<f64>,
}

/// A correlation's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CorrelationResult {
    /// Name.
    pub name: String,
    /// Abscissa column.
    pub x: String,
    /// Ordinate column.
    pub y: String,
    /// Per group.
    pub groups: Vec<GroupCorrelation>,
    /// Over every case.
    pub all: GroupCorrelation,
}

/// One row of a reduction: a case with the countermeasure and its reference case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReductionRow {
    /// The case.
    pub case: String,
    /// The case at the reference level with every other level equal.
    pub reference_case: String,
    /// VRL per output (dB; positive = the countermeasure reduces the response).
    pub vrl_db: BTreeMap<String, Option<f64>>,
}

/// A reduction's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReductionResult {
    /// The axis.
    pub axis: String,
    /// The reference level.
    pub reference: String,
    /// The metric compared.
    pub metric: String,
    /// The outputs.
    pub outputs: Vec<String>,
    /// One row per case not at the reference level.
    pub rows: Vec<ReductionRow>,
}

/// One case in `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseSummary {
    /// Name.
    pub name: String,
    /// Level label per axis.
    pub levels: BTreeMap<String, String>,
    /// Its folder (with its own summary, histories and plots), if written.
    pub folder: Option<String>,
    /// Retained modes.
    pub modes: usize,
    /// Highest retained frequency (Hz).
    pub highest_mode_hz: f64,
    /// The seed of the case's road roughness ([`TransitSummary::road_seed`]; `null` without
    /// random roughness).
    pub road_seed: Option<u64>,
    /// The table's columns.
    pub values: BTreeMap<String, Option<f64>>,
    /// The run's warnings (each stored with its message).
    #[serde(serialize_with = "crate::warning::serialize_warnings")]
    pub warnings: Vec<crate::warning::Warning>,
}

/// `summary.json` of a comparison.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComparisonSummary {
    /// The layout version of a comparison's `summary.json` ([`COMPARISON_SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// Always `comparison`.
    pub kind: String,
    /// Title.
    pub title: String,
    /// The comparison file.
    pub comparison: String,
    /// The base scenario.
    pub scenario: String,
    /// Version of Hashi.
    pub hashi_version: String,
    /// The axes in order (the first varies slowest).
    pub axes: Vec<Axis>,
    /// The table's columns.
    pub columns: Vec<String>,
    /// The unit of every column of `cases.csv` (`-` for ratios, `N`, `m`, `dB re 1e-5 m/s²`).
    pub units: BTreeMap<String, String>,
    /// Eigen-analyses done (distinct bridges).
    pub bridges: usize,
    /// Per case.
    pub cases: Vec<CaseSummary>,
    /// Correlations.
    pub correlations: Vec<CorrelationResult>,
    /// Reductions.
    pub reductions: Vec<ReductionResult>,
}

/// Why a comparison's cases did not all run.
#[derive(Debug, thiserror::Error)]
pub enum ComparisonRunError<E> {
    /// A case failed (its preparation, transit or `on_case`).
    #[error("case `{case}`: {error}")]
    Case {
        /// The case's name.
        case: String,
        /// Its error.
        error: E,
    },
    /// The observer cancelled.
    #[error("cancelled")]
    Cancelled,
    /// The worker threads could not be started.
    #[error("cannot start {threads} worker threads: {message}")]
    ThreadPool {
        /// Threads asked for.
        threads: usize,
        /// The reason.
        message: String,
    },
}

/// The version of the layout of a comparison's `summary.json` (raised when a field changes
/// meaning or shape). Each case's figures carry their units in its own case folder's summary.
/// 2: each case's `road_seed` added.
pub const COMPARISON_SCHEMA_VERSION: u32 = 2;

/// A group's level indices (one per grouping axis) and its points.
type Group = (Vec<usize>, Vec<(f64, f64)>);

fn correlate(label: String, points: &[(f64, f64)]) -> GroupCorrelation {
    let x: Vec<f64> = points.iter().map(|p| p.0).collect();
    let y: Vec<f64> = points.iter().map(|p| p.1).collect();
    let n = x.len();
    let (mut slope, mut intercept, mut correlation) = (None, None, None);
    if n >= 2 {
        let mean_x = x.iter().sum::<f64>() / n as f64;
        let mean_y = y.iter().sum::<f64>() / n as f64;
        let sxx: f64 = x.iter().map(|v| (v - mean_x).powi(2)).sum();
        let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mean_x) * (b - mean_y)).sum();
        if sxx > 0.0 {
            slope = Some(sxy / sxx);
            intercept = Some(mean_y - sxy / sxx * mean_x);
        }
    }
    if n >= 3 {
        correlation = correlation_coefficient(&x, &y).ok().filter(|r| r.is_finite());
    }
    GroupCorrelation { label, cases: n, correlation, slope, intercept, x, y }
}

impl Comparison {
    /// The index of the case at these levels (one per axis): the product is in mixed radix, the
    /// first axis slowest.
    fn case_index(&self, levels: &[usize]) -> usize {
        self.axes.iter().zip(levels).fold(0, |index, (axis, level)| index * axis.labels.len() + level)
    }

    /// Runs every case: per distinct bridge one preparation (its progress, eigen-analysis
    /// included, goes to `observer`), then its cases on `threads(per_case_bytes)` worker threads
    /// (the caller decides from the largest case's transit memory estimate, bytes). Each finished
    /// case goes to `on_case(index, case, outcome)` on its worker thread (to write its folder),
    /// and [`Phase::Cases`] is reported as cases finish, in order. Returns per case its summary
    /// and spectra, in the cases' order. A failed case ends the run with its error.
    pub fn run_cases<E: Send + From<RunError>>(
        &self,
        threads: &dyn Fn(Option<f64>) -> usize,
        observer: &mut dyn Observer,
        on_case: &(dyn Fn(usize, &Case, &crate::transit_run::RunOutcome) -> Result<(), E> + Sync),
    ) -> Result<Vec<(TransitSummary, Vec<CaseSpectrum>)>, ComparisonRunError<E>> {
        let count = self.cases.len();
        let mut finished: Vec<Option<(TransitSummary, Vec<CaseSpectrum>)>> = (0..count).map(|_| None).collect();
        let mut done = 0u64;
        for cases in &self.bridges {
            let first = &self.cases[cases[0]];
            let bridge = prepare_bridge_observed(&first.scenario, observer)
                .map_err(|error| ComparisonRunError::Case { case: first.name.clone(), error: E::from(error) })?;
            let per_case = cases
                .iter()
                .filter_map(|case| transit_memory_bytes(&bridge, &self.cases[*case].scenario, Recording::Outputs).ok())
                .reduce(f64::max);
            let result = run_ordered(
                0..cases.len() as u64,
                threads(per_case),
                |job| {
                    let index = cases[job as usize];
                    let case = &self.cases[index];
                    // A case's folder holds its histories, spectra and wheel loads, never VTK:
                    // the outputs' histories are all it needs (bit for bit those of
                    // `Recording::Everything`, tests/recording.rs), not every modal history.
                    let outcome = run_transit_recorded(&bridge, &case.scenario, Recording::Outputs, &mut Silent)
                        .map_err(E::from)?;
                    on_case(index, case, &outcome)?;
                    let spectra = self.case_spectra(&outcome);
                    Ok::<_, E>((outcome.summary, spectra))
                },
                |job, finished_case| -> Result<Flow, std::convert::Infallible> {
                    finished[cases[job as usize]] = Some(finished_case);
                    done += 1;
                    Ok(match observer.report(Progress { phase: Phase::Cases, done, total: Some(count as u64) }) {
                        Control::Continue => Flow::Continue,
                        Control::Cancel => Flow::Stop,
                    })
                },
            );
            match result {
                Ok(report) if report.stopped => return Err(ComparisonRunError::Cancelled),
                Ok(_) => {}
                Err(RunnerError::Job { index, error }) => {
                    return Err(ComparisonRunError::Case {
                        case: self.cases[cases[index as usize]].name.clone(),
                        error,
                    });
                }
                Err(RunnerError::Sink { error, .. }) => match error {},
                Err(RunnerError::ThreadPool { threads, message }) => {
                    return Err(ComparisonRunError::ThreadPool { threads, message });
                }
            }
        }
        Ok(finished.into_iter().flatten().collect())
    }

    /// The spectra of one finished case, one per [`Comparison::spectrum_charts`] (empty where the
    /// case has no such output or its record is too short).
    pub fn case_spectra(&self, outcome: &crate::transit_run::RunOutcome) -> Vec<CaseSpectrum> {
        use hashi_core::signal::amplitude_spectrum;
        let step = outcome.summary.time_step_s;
        let rate = if step > 0.0 { 1.0 / step } else { 0.0 };
        self.spectrum_charts
            .iter()
            .map(|chart| {
                let Some(values) = outcome.output_history(&chart.output, crate::transit_run::OutputPart::Dynamic)
                else {
                    return CaseSpectrum::default();
                };
                match chart.kind {
                    SpectrumKind::Fourier => amplitude_spectrum(values, rate).map_or_else(
                        |_| CaseSpectrum::default(),
                        |spectrum| {
                            let (frequencies_hz, values) = crate::spectra::spectrum_range(
                                &spectrum.frequencies_hz,
                                &spectrum.amplitudes,
                                100.0f64.min(0.5 * rate),
                            );
                            CaseSpectrum { frequencies_hz, values }
                        },
                    ),
                    SpectrumKind::Octave => crate::spectra::octave_levels(values, rate)
                        .map(|(frequencies_hz, values)| CaseSpectrum { frequencies_hz, values })
                        .unwrap_or_default(),
                }
            })
            .collect()
    }

    /// The summary of finished cases (`summaries[i]` of case `i`).
    pub fn summarize(&self, summaries: &[TransitSummary], case_folders: bool) -> ComparisonSummary {
        let axis_levels = |case: &Case| -> BTreeMap<String, String> {
            self.axes.iter().zip(&case.levels).map(|(axis, l)| (axis.name.clone(), axis.labels[*l].clone())).collect()
        };
        let cases = self
            .cases
            .iter()
            .zip(summaries)
            .map(|(case, summary)| CaseSummary {
                name: case.name.clone(),
                levels: axis_levels(case),
                folder: case_folders.then(|| case.folder.clone()),
                modes: summary.modes,
                highest_mode_hz: summary.highest_mode_hz,
                road_seed: summary.road_seed,
                values: self.columns.iter().map(|c| (c.text(), c.value(summary))).collect(),
                warnings: summary.warnings.clone(),
            })
            .collect();
        let correlations = self
            .correlations
            .iter()
            .map(|correlation| {
                let mut groups: Vec<Group> = Vec::new();
                let mut all = Vec::new();
                for (case, summary) in self.cases.iter().zip(summaries) {
                    let (Some(x), Some(y)) = (correlation.x.value(summary), correlation.y.value(summary)) else {
                        continue;
                    };
                    all.push((x, y));
                    let key: Vec<usize> = correlation.group_by.iter().map(|a| case.levels[*a]).collect();
                    match groups.iter_mut().find(|(k, _)| *k == key) {
                        Some((_, points)) => points.push((x, y)),
                        None => groups.push((key, vec![(x, y)])),
                    }
                }
                let label = |key: &[usize]| -> String {
                    correlation
                        .group_by
                        .iter()
                        .zip(key)
                        .map(|(a, l)| self.axes[*a].labels[*l].as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                CorrelationResult {
                    name: correlation.name.clone(),
                    x: correlation.x.text(),
                    y: correlation.y.text(),
                    groups: if correlation.group_by.is_empty() {
                        Vec::new()
                    } else {
                        groups.iter().map(|(key, points)| correlate(label(key), points)).collect()
                    },
                    all: correlate("all".into(), &all),
                }
            })
            .collect();
        let reductions = self
            .reductions
            .iter()
            .map(|reduction| {
                let mut rows = Vec::new();
                for (case, summary) in self.cases.iter().zip(summaries) {
                    if case.levels[reduction.axis] == reduction.reference {
                        continue;
                    }
                    let mut levels = case.levels.clone();
                    levels[reduction.axis] = reduction.reference;
                    let reference = self.case_index(&levels);
                    let vrl_db = reduction
                        .outputs
                        .iter()
                        .map(|output| {
                            let value = |s: &TransitSummary| {
                                s.outputs.get(output).and_then(|o| output_metric(o, &reduction.metric))
                            };
                            let vrl = match (value(summary), value(&summaries[reference])) {
                                (Some(with), Some(without)) if with > 0.0 && without > 0.0 => {
                                    Some(vibration_reduction_level_db(with, without))
                                }
                                _ => None,
                            };
                            (output.clone(), vrl)
                        })
                        .collect();
                    rows.push(ReductionRow {
                        case: case.name.clone(),
                        reference_case: self.cases[reference].name.clone(),
                        vrl_db,
                    });
                }
                ReductionResult {
                    axis: self.axes[reduction.axis].name.clone(),
                    reference: self.axes[reduction.axis].labels[reduction.reference].clone(),
                    metric: reduction.metric.clone(),
                    outputs: reduction.outputs.clone(),
                    rows,
                }
            })
            .collect();
        ComparisonSummary {
            schema_version: COMPARISON_SCHEMA_VERSION,
            kind: "comparison".into(),
            title: self.title.clone(),
            comparison: self.path.display().to_string(),
            scenario: self.scenario_path.display().to_string(),
            hashi_version: env!("CARGO_PKG_VERSION").into(),
            axes: self.axes.clone(),
            columns: self.columns.iter().map(Column::text).collect(),
            units: self.all_columns.iter().map(|column| (column.text(), column_unit(column, summaries))).collect(),
            bridges: self.bridges.len(),
            cases,
            correlations,
            reductions,
        }
    }
}

/// A number to four significant digits for tables.
fn table_number(value: Option<f64>) -> String {
    match value {
        Some(0.0) => "0".into(),
        Some(v) if v.abs() >= 1e5 || v.abs() < 1e-3 => format!("{v:.3e}"),
        Some(v) => {
            let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
            format!("{v:.digits$}")
        }
        None => "–".into(),
    }
}

impl ComparisonSummary {
    /// The comparison, correlation and reduction tables as Markdown (`comparison.md`, also
    /// printed by `hashi compare`).
    pub fn markdown(&self) -> String {
        let mut text = String::new();
        if !self.title.is_empty() {
            text.push_str(&format!("# {}\n\n", self.title));
        }
        let row = |cells: Vec<String>| format!("| {} |\n", cells.join(" | "));
        let mut header = vec!["case".to_string()];
        header.extend(self.columns.iter().cloned());
        text.push_str(&row(header.clone()));
        text.push_str(&row(header.iter().map(|_| "---".to_string()).collect()));
        for case in &self.cases {
            let mut cells = vec![case.name.clone()];
            cells.extend(self.columns.iter().map(|c| table_number(case.values.get(c).copied().flatten())));
            text.push_str(&row(cells));
        }
        for correlation in &self.correlations {
            text.push_str(&format!(
                "\nCorrelation of {} (y) with {} (x), least-squares y = a + b x:\n\n",
                correlation.y, correlation.x
            ));
            text.push_str(&row(vec!["group".into(), "cases".into(), "r".into(), "a".into(), "b".into()]));
            text.push_str(&row(vec!["---".into(); 5]));
            for group in correlation.groups.iter().chain(std::iter::once(&correlation.all)) {
                text.push_str(&row(vec![
                    group.label.clone(),
                    group.cases.to_string(),
                    table_number(group.correlation),
                    table_number(group.intercept),
                    table_number(group.slope),
                ]));
            }
        }
        for reduction in &self.reductions {
            text.push_str(&format!(
                "\nVibration reduction level (dB, −20 log10 of the {} against `{}` on axis `{}`; positive = lower response):\n\n",
                reduction.metric, reduction.reference, reduction.axis
            ));
            let mut header = vec!["case".to_string(), "against".to_string()];
            header.extend(reduction.outputs.iter().cloned());
            text.push_str(&row(header.clone()));
            text.push_str(&row(header.iter().map(|_| "---".to_string()).collect()));
            for line in &reduction.rows {
                let mut cells = vec![line.case.clone(), line.reference_case.clone()];
                cells.extend(
                    reduction
                        .outputs
                        .iter()
                        .map(|o| line.vrl_db.get(o).copied().flatten().map_or("–".into(), |v| format!("{v:.2}"))),
                );
                text.push_str(&row(cells));
            }
        }
        text
    }
}

/// The unit of a column's values, for axis labels.
pub fn column_unit(column: &Column, summaries: &[TransitSummary]) -> String {
    match column {
        Column::MeanDlc { .. } | Column::TyreDlc { .. } => "-".into(),
        Column::MaxWheelLoad { .. } => "N".into(),
        Column::Output { output, metric } => match metric.as_str() {
            "dif" | "dif_increment" | "impact_factor" => "-".into(),
            "vl_db" | "oal_db" | "vl_max_db" => "dB re 1e-5 m/s²".into(),
            "mtvv_m_per_s2" => "m/s²".into(),
            "dominant_frequency_hz" => "Hz".into(),
            "inertia_rms" | "inertia_max_abs" => "N".into(),
            _ => summaries
                .iter()
                .find_map(|s| s.outputs.get(output))
                .map_or("-".into(), |o| hashi_input::scenario::quantity_unit(&o.quantity).to_string()),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_and_numbers_for_tables() {
        assert_eq!(slug("three-axle, 60 km/h"), "three-axle-60-km-h");
        assert_eq!(slug("WO"), "wo");
        assert_eq!(table_number(Some(0.123456)), "0.1235");
        assert_eq!(table_number(Some(98.7654)), "98.77");
        assert_eq!(table_number(Some(1.5e6)), "1.500e6");
        assert_eq!(table_number(None), "–");
    }

    /// The metric names a comparison file may use (checked by `hashi-input`) are the metrics
    /// the engine reads, in the same order, so a column accepted there always has a reader.
    #[test]
    fn the_metrics_read_are_the_metric_names_accepted() {
        let read: Vec<&str> = OUTPUT_METRICS.iter().map(|(name, _)| *name).collect();
        assert_eq!(read, OUTPUT_METRIC_NAMES);
    }

    #[test]
    fn least_squares_line_and_correlation_of_exact_points() {
        // y = 0.5 + 2 x exactly: r = 1, the line is recovered.
        let points = [(0.0, 0.5), (1.0, 2.5), (2.0, 4.5), (3.0, 6.5)];
        let group = correlate("g".into(), &points);
        assert!((group.correlation.unwrap_or(0.0) - 1.0).abs() < 1e-12);
        assert!((group.slope.unwrap_or(0.0) - 2.0).abs() < 1e-12);
        assert!((group.intercept.unwrap_or(0.0) - 0.5).abs() < 1e-12);
        let two = correlate("g".into(), &points[..2]);
        assert_eq!(two.correlation, None);
    }
}
