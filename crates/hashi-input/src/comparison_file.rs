//! Comparison files for `hashi compare` (TOML): a base scenario and axes of variation whose
//! product is the set of deterministic cases, run as one command and tabulated side by side,
//! with correlations between columns (the source's DLC against DIF − 1) and reductions between
//! levels of an axis (the source's vibration reduction level VRL of a countermeasure).
//!
//! ```toml
//! title = "Chapter 6: what the end-block reinforcement does"
//! scenario = "kim2003-ch6-rc-two-girder-wo.toml"   # relative to this file
//! columns = ["V2.oal_db", "G1_mid.impact_factor", "dlc.truck"]   # the printed table
//!
//! [set]                                     # changes made in every case, before the axes'
//! "vehicles[0]" = { name = "truck", model = { kind = "preset", name = "kim2003-three-axle" }, speed_kmh = 40.0 }
//!
//! [[axes]]                                  # levels that each change the scenario
//! name = "end block"
//! levels = [
//!     { label = "WO" },                                  # the base scenario as it is
//!     { label = "WG", set = { "bridge.girder_bridge.end_blocks" = "WG" } },
//!     { label = "no bump", remove = ["road.bumps"] },    # fields removed
//!     { label = "two", set = { "vehicles[1]" = { name = "second", follows = "truck", headway_m = 46.63 } },
//!       copy = { "vehicles[1].model" = "vehicles[0].model" } },   # then fields copied
//! ]
//! [[axes]]                                  # or one field and its values
//! name = "speed"
//! target = "vehicles[0].speed_kmh"          # km/h
//! values = [40.0, 60.0]
//!
//! [[correlations]]                          # Pearson r and the least-squares line y = a + b x
//! x = "dlc.truck"
//! y = "G1_mid.dif_increment"
//! group_by = ["vehicle", "roughness"]       # one r per combination of these axes' levels
//!
//! [[reductions]]                            # VRL = −20 log10(rms / rms of the reference level)
//! axis = "end block"
//! reference = "WO"
//! metric = "rms"                            # or inertia_rms (reactions)
//! outputs = ["GD1", "C1", "D1"]             # default: every acceleration output
//!
//! [[bar_charts]]                            # one bar per output and case
//! metric = "oal_db"
//! outputs = ["GD1", "C1", "D1"]
//!
//! [[spectrum_charts]]                       # every case's spectrum of one acceleration
//! output = "D1"
//! kind = "octave"                           # or "fourier" (amplitude spectrum, m/s², to 100 Hz)
//! ```
//!
//! `set` keys are field paths of the scenario file (`a.b[0].c`; tables on the way are created,
//! an index one past the end of an array appends, so `"vehicles[1]" = { ... }` adds a vehicle);
//! values are any TOML value. Any table may change, the bridge included: cases whose `bridge`,
//! `modes` and `damping` tables are equal share one eigen-analysis. Cases run in the order of
//! the product, the first axis slowest.
//!
//! A column is `OUTPUT.METRIC` (metrics: `max_dynamic`, `min_dynamic`, `peak_abs`,
//! `static_extreme`, `dynamic_extreme`, `dif`, `dif_increment` = DIF − 1, `impact_factor`, `rms`,
//! `vl_db`, `oal_db`, `vl_max_db` (the largest running level, τ = 0.63 s, dB), `mtvv_m_per_s2`
//! (ISO 2631-1's MTVV, 1 s), `dominant_frequency_hz`, `inertia_rms`, `inertia_max_abs`; units of
//! the output, see `hashi run`), `dlc.VEHICLE` (the mean DLC of the vehicle's tyres),
//! `dlc.VEHICLE.TYRE` or `max_wheel_load.VEHICLE` (N, the largest tyre load).
//!
//! Parsed and validated here into a [`ComparisonDefinition`]: every case's scenario is built
//! and validated, and every column, correlation, reduction and chart checked against the
//! cases' outputs and vehicles, with errors naming the comparison file and field
//! ([`InputError`]). The runner (`hashi_engine::compare`) runs the cases and summarises them.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{InputError, parse_toml, read_input};
use crate::scenario::{Quantity, Scenario, parse_scenario};
use crate::toml_path::{FieldPathError, remove_field, set_field};

/// A comparison file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComparisonFile {
    /// Free text.
    #[serde(default)]
    pub title: String,
    /// The base scenario, relative to this file.
    pub scenario: String,
    /// Fields set in every case before the axes' changes (e.g. a vehicle, road and outputs
    /// added to a bridge model file).
    #[serde(default)]
    pub set: toml::Table,
    /// Axes of variation (none: the base scenario alone).
    #[serde(default)]
    pub axes: Vec<AxisInput>,
    /// Columns of the printed table (default: a headline metric per output and the mean DLC).
    #[serde(default)]
    pub columns: Vec<String>,
    /// Correlations between columns.
    #[serde(default)]
    pub correlations: Vec<CorrelationInput>,
    /// Reductions against a reference level.
    #[serde(default)]
    pub reductions: Vec<ReductionInput>,
    /// Bar charts of one metric per output and case.
    #[serde(default)]
    pub bar_charts: Vec<BarChartInput>,
    /// Spectra of one acceleration output, every case on one chart.
    #[serde(default)]
    pub spectrum_charts: Vec<SpectrumChartInput>,
}

/// A spectrum chart as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpectrumChartInput {
    /// An acceleration output.
    pub output: String,
    /// `fourier` (amplitude spectrum of the whole record, m/s²) or `octave` (1/3-octave band
    /// levels, dB re 1e-5 m/s²).
    pub kind: String,
}

/// An axis as written: `levels`, or `target` with `values`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisInput {
    /// Name (a column of `cases.csv`).
    pub name: String,
    /// Levels, each a set of changes.
    #[serde(default)]
    pub levels: Vec<LevelInput>,
    /// The field that `values` set.
    pub target: Option<String>,
    /// Values of `target`.
    #[serde(default)]
    pub values: Vec<toml::Value>,
}

/// A level as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LevelInput {
    /// Its label in tables.
    pub label: String,
    /// Fields set, by path.
    #[serde(default)]
    pub set: toml::Table,
    /// Fields copied after `set`: target path = source path (e.g. a following vehicle gets the
    /// lead vehicle's model, `"vehicles[1].model" = "vehicles[0].model"`).
    #[serde(default)]
    pub copy: toml::Table,
    /// Fields removed (after `set` and `copy`), by path.
    #[serde(default)]
    pub remove: Vec<String>,
}

/// A correlation as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CorrelationInput {
    /// Name (default `y vs x`).
    pub name: Option<String>,
    /// Abscissa column.
    pub x: String,
    /// Ordinate column.
    pub y: String,
    /// Axes whose level combinations form the groups (default: one group of every case).
    #[serde(default)]
    pub group_by: Vec<String>,
}

/// A reduction as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReductionInput {
    /// The axis of the countermeasure.
    pub axis: String,
    /// The level without it.
    pub reference: String,
    /// `rms` (accelerations) or `inertia_rms` (reactions).
    #[serde(default = "default_reduction_metric")]
    pub metric: String,
    /// Outputs (default: every acceleration output, or every reaction for `inertia_rms`).
    #[serde(default)]
    pub outputs: Vec<String>,
}

fn default_reduction_metric() -> String {
    "rms".into()
}

/// A bar chart as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BarChartInput {
    /// The metric (see the module documentation).
    pub metric: String,
    /// The outputs, one category each.
    pub outputs: Vec<String>,
    /// Caption (default: the metric).
    pub title: Option<String>,
}

/// The metrics of an output a column may name (`OUTPUT.METRIC`), in the order of the module
/// documentation; each is read from an output's transit summary in units of the output
/// (`hashi_engine::compare::OUTPUT_METRICS`).
pub const OUTPUT_METRIC_NAMES: [&str; 16] = [
    "max_dynamic",
    "min_dynamic",
    "peak_abs",
    "static_extreme",
    "dynamic_extreme",
    "dif",
    "dif_increment",
    "impact_factor",
    "rms",
    "vl_db",
    "oal_db",
    "vl_max_db",
    "mtvv_m_per_s2",
    "dominant_frequency_hz",
    "inertia_rms",
    "inertia_max_abs",
];

/// A validated column.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Column {
    /// A metric of an output.
    Output {
        /// Output name.
        output: String,
        /// One of [`OUTPUT_METRIC_NAMES`].
        metric: String,
    },
    /// The mean DLC of a vehicle's tyres.
    MeanDlc {
        /// Vehicle name.
        vehicle: String,
    },
    /// The DLC of one tyre.
    TyreDlc {
        /// Vehicle name.
        vehicle: String,
        /// Tyre name.
        tyre: String,
    },
    /// The largest load of any of a vehicle's tyres (N).
    MaxWheelLoad {
        /// Vehicle name.
        vehicle: String,
    },
}

impl Column {
    /// Its text, as written in files.
    pub fn text(&self) -> String {
        match self {
            Column::Output { output, metric } => format!("{output}.{metric}"),
            Column::MeanDlc { vehicle } => format!("dlc.{vehicle}"),
            Column::TyreDlc { vehicle, tyre } => format!("dlc.{vehicle}.{tyre}"),
            Column::MaxWheelLoad { vehicle } => format!("max_wheel_load.{vehicle}"),
        }
    }
}

/// One axis, validated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// Name.
    pub name: String,
    /// Level labels.
    pub labels: Vec<String>,
}

/// One case: a level of every axis.
#[derive(Clone, Debug)]
pub struct Case {
    /// Name: the level labels joined by `, ` (`base` without axes).
    pub name: String,
    /// The level index per axis.
    pub levels: Vec<usize>,
    /// The scenario, validated.
    pub scenario: Scenario,
    /// The scenario's text with the case's changes (written as `scenario.toml` in its folder).
    pub scenario_text: String,
    /// Its folder under the output folder, e.g. `cases/03-three-axle-60`.
    pub folder: String,
}

/// A correlation, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct Correlation {
    /// Name.
    pub name: String,
    /// Abscissa.
    pub x: Column,
    /// Ordinate.
    pub y: Column,
    /// Axis indices forming the groups.
    pub group_by: Vec<usize>,
}

/// A reduction, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct Reduction {
    /// Axis index.
    pub axis: usize,
    /// Level index of the reference.
    pub reference: usize,
    /// `rms` or `inertia_rms`.
    pub metric: String,
    /// Outputs.
    pub outputs: Vec<String>,
}

/// A bar chart, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct BarChartSpec {
    /// The metric.
    pub metric: String,
    /// The outputs.
    pub outputs: Vec<String>,
    /// Caption.
    pub title: String,
}

/// What a spectrum chart shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpectrumKind {
    /// One-sided amplitude spectrum |X_k| 2/N of the whole record (m/s²), up to 100 Hz.
    Fourier,
    /// 1/3-octave band levels (dB re 1e-5 m/s²).
    Octave,
}

/// A spectrum chart, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectrumChartSpec {
    /// The acceleration output.
    pub output: String,
    /// What it shows.
    pub kind: SpectrumKind,
}

/// A validated comparison file: its axes, every case (its scenario validated), and the
/// columns, correlations, reductions and charts checked against the cases.
#[derive(Clone, Debug)]
pub struct ComparisonDefinition {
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

/// Reads and validates a comparison file and every case's scenario.
pub fn load_comparison_file(path: &Path) -> Result<ComparisonDefinition, InputError> {
    let source = read_input(path)?;
    parse_comparison_file(path, &source)
}

fn error(path: &Path, field: impl Into<String>, message: impl Into<String>) -> InputError {
    InputError {
        file: path.to_path_buf(),
        line: None,
        column: None,
        field: Some(field.into()),
        message: message.into(),
    }
}

/// One change a level makes to the scenario's TOML.
#[derive(Clone, Debug)]
enum Change {
    /// Set the field at the path.
    Set(String, toml::Value),
    /// Copy the field at the second path to the first.
    Copy(String, String),
    /// Remove the field at the path.
    Remove(String),
}

impl Change {
    fn apply(&self, table: &mut toml::Table) -> Result<(), FieldPathError> {
        match self {
            Change::Set(path, value) => set_field(table, path, value.clone()),
            Change::Copy(target, source) => {
                let value = crate::toml_path::field_at(table, source)
                    .ok_or_else(|| FieldPathError::NoSource { path: source.clone() })?
                    .clone();
                set_field(table, target, value)
            }
            Change::Remove(path) => remove_field(table, path),
        }
    }
}

/// A level's changes, in order.
type Changes = Vec<Change>;

/// A lower-case ASCII slug of a label (letters and digits, runs of anything else one `-`, at
/// most 60 characters), for case folders and plot file names.
pub fn slug(text: &str) -> String {
    let mut slug = String::new();
    for c in text.chars() {
        if c.is_ascii_alphanumeric() {
            slug.push(c.to_ascii_lowercase());
        } else if !slug.ends_with('-') && !slug.is_empty() {
            slug.push('-');
        }
    }
    slug.trim_end_matches('-').chars().take(60).collect()
}

fn value_label(value: &toml::Value) -> String {
    match value {
        toml::Value::String(text) => text.clone(),
        toml::Value::Float(number) => format!("{number}"),
        other => other.to_string(),
    }
}

/// Parses and validates comparison text (`path` names it in errors and anchors the scenario).
pub fn parse_comparison_file(path: &Path, source: &str) -> Result<ComparisonDefinition, InputError> {
    let file: ComparisonFile = parse_toml(path, source)?;
    let scenario_path = path.parent().unwrap_or(Path::new("")).join(&file.scenario);
    let scenario_text = read_input(&scenario_path)?;
    let base: toml::Table = parse_toml(&scenario_path, &scenario_text)?;

    let mut axes = Vec::new();
    let mut level_changes: Vec<Vec<Changes>> = Vec::new();
    for (a, axis) in file.axes.iter().enumerate() {
        let field = |name: &str| format!("axes[{a}].{name}");
        if axis.name.trim().is_empty() {
            return Err(error(path, field("name"), "an axis needs a name"));
        }
        if axes.iter().any(|other: &Axis| other.name == axis.name) {
            return Err(error(path, field("name"), format!("a second axis named `{}`", axis.name)));
        }
        let mut labels = Vec::new();
        let mut changes = Vec::new();
        match (&axis.target, axis.levels.is_empty(), axis.values.is_empty()) {
            (Some(target), true, false) => {
                for value in &axis.values {
                    labels.push(value_label(value));
                    changes.push(vec![Change::Set(target.clone(), value.clone())]);
                }
            }
            (None, false, true) => {
                for level in &axis.levels {
                    let mut level_changes: Changes =
                        level.set.iter().map(|(key, value)| Change::Set(key.clone(), value.clone())).collect();
                    for (target, source) in &level.copy {
                        let Some(source) = source.as_str() else {
                            return Err(error(
                                path,
                                field("levels"),
                                format!("level `{}`: copy `{target}` needs a field path as a string", level.label),
                            ));
                        };
                        level_changes.push(Change::Copy(target.clone(), source.to_string()));
                    }
                    level_changes.extend(level.remove.iter().map(|key| Change::Remove(key.clone())));
                    labels.push(level.label.clone());
                    changes.push(level_changes);
                }
            }
            _ => {
                return Err(error(
                    path,
                    format!("axes[{a}]"),
                    "an axis has either `levels` or `target` with `values` (at least one)",
                ));
            }
        }
        if let Some(label) = labels.iter().enumerate().find_map(|(i, l)| labels[..i].contains(l).then_some(l)) {
            return Err(error(path, format!("axes[{a}]"), format!("two levels labelled `{label}`")));
        }
        axes.push(Axis { name: axis.name.clone(), labels });
        level_changes.push(changes);
    }

    // The product of the axes, the first axis slowest.
    let count: usize = axes.iter().map(|axis| axis.labels.len()).product();
    if count > 10_000 {
        return Err(error(path, "axes", format!("{count} cases; at most 10,000 (use `hashi mcs` for sampling)")));
    }
    let mut cases = Vec::with_capacity(count);
    let mut bridge_keys: Vec<String> = Vec::new();
    let mut bridges: Vec<Vec<usize>> = Vec::new();
    for index in 0..count {
        let mut levels = vec![0; axes.len()];
        let mut rest = index;
        for (a, axis) in axes.iter().enumerate().rev() {
            levels[a] = rest % axis.labels.len();
            rest /= axis.labels.len();
        }
        let name = if axes.is_empty() {
            "base".to_string()
        } else {
            levels.iter().zip(&axes).map(|(l, axis)| axis.labels[*l].as_str()).collect::<Vec<_>>().join(", ")
        };
        let mut table = base.clone();
        for (key, value) in &file.set {
            set_field(&mut table, key, value.clone())
                .map_err(|problem| error(path, format!("set.\"{key}\""), problem.to_string()))?;
        }
        for (a, level) in levels.iter().enumerate() {
            for change in &level_changes[a][*level] {
                change.apply(&mut table).map_err(|problem| {
                    error(path, format!("axes[{a}] (level `{}`)", axes[a].labels[*level]), problem.to_string())
                })?;
            }
        }
        let text = toml::to_string(&table).map_err(|e| error(path, "axes", e.to_string()))?;
        let scenario = parse_scenario(&scenario_path, &text).map_err(|inner| {
            error(
                path,
                inner.field.clone().map_or_else(|| "scenario".into(), |f| format!("scenario field `{f}`")),
                format!(
                    "case `{name}`: the scenario {} with these changes: {}",
                    scenario_path.display(),
                    inner.message
                ),
            )
        })?;
        let mut fixed = toml::Table::new();
        for key in ["bridge", "modes", "damping"] {
            if let Some(value) = table.get(key) {
                fixed.insert(key.into(), value.clone());
            }
        }
        let key = toml::to_string(&fixed).unwrap_or_default();
        let bridge = match bridge_keys.iter().position(|k| *k == key) {
            Some(position) => position,
            None => {
                bridge_keys.push(key);
                bridges.push(Vec::new());
                bridge_keys.len() - 1
            }
        };
        bridges[bridge].push(index);
        let folder = format!("cases/{:02}-{}", index + 1, slug(&name));
        cases.push(Case { name, levels, scenario, scenario_text: text, folder });
    }

    let outputs_of = |name: &str| cases.iter().find_map(|c| c.scenario.outputs.iter().find(|o| o.name == name));
    let vehicle_known = |name: &str| cases.iter().any(|c| c.scenario.vehicles.iter().any(|v| v.name == name));
    let parse_column = |field: &str, text: &str| -> Result<Column, InputError> {
        let parts: Vec<&str> = text.split('.').collect();
        let column = match parts.as_slice() {
            ["dlc", vehicle] => Column::MeanDlc { vehicle: vehicle.to_string() },
            ["dlc", vehicle, tyre] => Column::TyreDlc { vehicle: vehicle.to_string(), tyre: tyre.to_string() },
            ["max_wheel_load", vehicle] => Column::MaxWheelLoad { vehicle: vehicle.to_string() },
            [output, metric] => {
                if !OUTPUT_METRIC_NAMES.contains(metric) {
                    let names: Vec<&str> = OUTPUT_METRIC_NAMES.to_vec();
                    return Err(error(
                        path,
                        field,
                        format!("`{text}`: no metric `{metric}`; one of {}", names.join(", ")),
                    ));
                }
                if outputs_of(output).is_none() {
                    return Err(error(path, field, format!("`{text}`: no case has an output `{output}`")));
                }
                Column::Output { output: output.to_string(), metric: metric.to_string() }
            }
            _ => {
                return Err(error(
                    path,
                    field,
                    format!("`{text}` is not OUTPUT.METRIC, dlc.VEHICLE, dlc.VEHICLE.TYRE or max_wheel_load.VEHICLE"),
                ));
            }
        };
        match &column {
            Column::MeanDlc { vehicle } | Column::TyreDlc { vehicle, .. } | Column::MaxWheelLoad { vehicle }
                if !vehicle_known(vehicle) =>
            {
                Err(error(path, field, format!("`{text}`: no case has a vehicle `{vehicle}`")))
            }
            _ => Ok(column),
        }
    };

    let mut all_columns = Vec::new();
    let mut seen_outputs: Vec<(&str, Quantity)> = Vec::new();
    for case in &cases {
        for output in &case.scenario.outputs {
            if !seen_outputs.iter().any(|(name, _)| *name == output.name) {
                seen_outputs.push((&output.name, output.quantity));
            }
        }
    }
    for (name, quantity) in &seen_outputs {
        let metrics: &[&str] = match quantity {
            Quantity::Acceleration => &[
                "max_dynamic",
                "min_dynamic",
                "peak_abs",
                "rms",
                "vl_db",
                "oal_db",
                "vl_max_db",
                "mtvv_m_per_s2",
                "dominant_frequency_hz",
            ],
            Quantity::Velocity => &["max_dynamic", "min_dynamic", "peak_abs"],
            Quantity::Reaction => &[
                "max_dynamic",
                "min_dynamic",
                "static_extreme",
                "dynamic_extreme",
                "dif",
                "dif_increment",
                "impact_factor",
                "inertia_rms",
                "inertia_max_abs",
            ],
            _ => &[
                "max_dynamic",
                "min_dynamic",
                "static_extreme",
                "dynamic_extreme",
                "dif",
                "dif_increment",
                "impact_factor",
            ],
        };
        for metric in metrics {
            all_columns.push(Column::Output { output: name.to_string(), metric: metric.to_string() });
        }
    }
    let mut vehicles: Vec<(String, Vec<String>)> = Vec::new();
    for case in &cases {
        for vehicle in &case.scenario.vehicles {
            if !vehicles.iter().any(|(name, _)| *name == vehicle.name) {
                vehicles.push((vehicle.name.clone(), vehicle.model.tyre_names()));
            }
        }
    }
    for (vehicle, tyres) in &vehicles {
        all_columns.push(Column::MeanDlc { vehicle: vehicle.clone() });
        all_columns.push(Column::MaxWheelLoad { vehicle: vehicle.clone() });
        for tyre in tyres {
            all_columns.push(Column::TyreDlc { vehicle: vehicle.clone(), tyre: tyre.clone() });
        }
    }

    let columns = if file.columns.is_empty() {
        let mut columns = Vec::new();
        for (name, quantity) in &seen_outputs {
            let metric = match quantity {
                Quantity::Acceleration => "oal_db",
                Quantity::Velocity => "peak_abs",
                _ => "impact_factor",
            };
            columns.push(Column::Output { output: name.to_string(), metric: metric.into() });
        }
        columns.extend(vehicles.iter().map(|(vehicle, _)| Column::MeanDlc { vehicle: vehicle.clone() }));
        columns
    } else {
        file.columns
            .iter()
            .enumerate()
            .map(|(i, text)| parse_column(&format!("columns[{i}]"), text))
            .collect::<Result<_, _>>()?
    };
    for column in &columns {
        if !all_columns.contains(column) {
            all_columns.push(column.clone());
        }
    }

    let axis_index = |field: &str, name: &str| -> Result<usize, InputError> {
        axes.iter().position(|axis| axis.name == name).ok_or_else(|| {
            let names: Vec<&str> = axes.iter().map(|a| a.name.as_str()).collect();
            error(path, field, format!("no axis `{name}`; the axes are {names:?}"))
        })
    };
    let mut correlations = Vec::new();
    for (i, input) in file.correlations.iter().enumerate() {
        let field = |name: &str| format!("correlations[{i}].{name}");
        let x = parse_column(&field("x"), &input.x)?;
        let y = parse_column(&field("y"), &input.y)?;
        let group_by =
            input.group_by.iter().map(|name| axis_index(&field("group_by"), name)).collect::<Result<Vec<_>, _>>()?;
        let name = input.name.clone().unwrap_or_else(|| format!("{} vs {}", y.text(), x.text()));
        correlations.push(Correlation { name, x, y, group_by });
    }
    let mut reductions = Vec::new();
    for (i, input) in file.reductions.iter().enumerate() {
        let field = |name: &str| format!("reductions[{i}].{name}");
        let axis = axis_index(&field("axis"), &input.axis)?;
        let reference = axes[axis].labels.iter().position(|l| *l == input.reference).ok_or_else(|| {
            error(path, field("reference"), format!("axis `{}` has no level `{}`", input.axis, input.reference))
        })?;
        let quantity = match input.metric.as_str() {
            "rms" => Quantity::Acceleration,
            "inertia_rms" => Quantity::Reaction,
            other => {
                return Err(error(
                    path,
                    field("metric"),
                    format!("`{other}`: a reduction compares `rms` or `inertia_rms`"),
                ));
            }
        };
        let outputs = if input.outputs.is_empty() {
            seen_outputs.iter().filter(|(_, q)| *q == quantity).map(|(name, _)| name.to_string()).collect()
        } else {
            for output in &input.outputs {
                match outputs_of(output) {
                    Some(found) if found.quantity == quantity => {}
                    Some(_) => {
                        return Err(error(
                            path,
                            field("outputs"),
                            format!("`{output}` has no {}: it is not a {} output", input.metric, quantity.name()),
                        ));
                    }
                    None => return Err(error(path, field("outputs"), format!("no case has an output `{output}`"))),
                }
            }
            input.outputs.clone()
        };
        if axes[axis].labels.len() < 2 {
            return Err(error(path, field("axis"), "the axis has one level: nothing to compare with the reference"));
        }
        reductions.push(Reduction { axis, reference, metric: input.metric.clone(), outputs });
    }
    let mut bar_charts = Vec::new();
    for (i, input) in file.bar_charts.iter().enumerate() {
        for output in &input.outputs {
            parse_column(&format!("bar_charts[{i}].outputs"), &format!("{output}.{}", input.metric))?;
        }
        if input.outputs.is_empty() {
            return Err(error(path, format!("bar_charts[{i}].outputs"), "a bar chart needs outputs"));
        }
        bar_charts.push(BarChartSpec {
            metric: input.metric.clone(),
            outputs: input.outputs.clone(),
            title: input.title.clone().unwrap_or_else(|| input.metric.clone()),
        });
    }
    let mut spectrum_charts = Vec::new();
    for (i, input) in file.spectrum_charts.iter().enumerate() {
        let field = |name: &str| format!("spectrum_charts[{i}].{name}");
        match outputs_of(&input.output) {
            Some(found) if found.quantity == Quantity::Acceleration => {}
            Some(_) => {
                return Err(error(path, field("output"), format!("`{}` is not an acceleration output", input.output)));
            }
            None => return Err(error(path, field("output"), format!("no case has an output `{}`", input.output))),
        }
        let kind = match input.kind.as_str() {
            "fourier" => SpectrumKind::Fourier,
            "octave" => SpectrumKind::Octave,
            other => return Err(error(path, field("kind"), format!("`{other}`: `fourier` or `octave`"))),
        };
        spectrum_charts.push(SpectrumChartSpec { output: input.output.clone(), kind });
    }
    Ok(ComparisonDefinition {
        path: path.to_path_buf(),
        title: file.title,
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
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_are_lower_case_ascii_with_single_dashes() {
        assert_eq!(slug("three-axle, 60 km/h"), "three-axle-60-km-h");
        assert_eq!(slug("WO"), "wo");
        assert_eq!(slug("  --A  b--"), "a-b");
        assert_eq!(slug(&"x".repeat(80)).len(), 60);
    }
}
