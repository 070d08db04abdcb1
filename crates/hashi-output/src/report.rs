//! `report.html` of a run folder (`hashi run`), a study folder (`hashi mcs`) or a comparison
//! folder (`hashi compare`): one self-contained page (inline CSS, PNG plots embedded as base64
//! data URIs, SVG-only plots inlined) with the summary tables, the plots, the input files used,
//! the Hashi version and the seed (a run's and a comparison's cases' `road_seed`, a study's
//! `seed`, all from `summary.json`). It reads only the folder (`summary.json`, `plots/`,
//! `inputs/`; the input files are shown as text, never parsed), so it can be written again at
//! any time and the page can be moved or opened offline.
//!
//! `summary.json` is deserialised into the engine's typed summary
//! ([`TransitSummary`], [`StudySummary`] or [`ComparisonSummary`]; which one by its keys), so a
//! damaged or hand-edited field is an error naming the file, the line and column serde_json
//! stopped at, and the path of the field there ([`ReportError::Field`]); a summary of another
//! layout version is refused the same way. Every number in a table cell carries the exact
//! value of `summary.json` in its `data-value` attribute (written back by serde_json, which
//! reads and writes floats exactly); the text shows four significant digits.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use base64::Engine as _;
use hashi_engine::compare::{COMPARISON_SCHEMA_VERSION, ComparisonSummary};
use hashi_engine::study::{BasicStatistics, STUDY_SCHEMA_VERSION, StudySummary};
use hashi_engine::transit_run::{OutputSummary, SUMMARY_SCHEMA_VERSION, TransitSummary};
use serde_json::Value;

use crate::manifest::{MANIFEST, Manifest, ManifestEntry, Section};
use crate::writers::write_atomically;

/// A report that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// `summary.json` is not JSON.
    #[error("{path}: not a JSON summary: {message}")]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// `summary.json` is neither a transit's, a study's nor a comparison's.
    #[error(
        "{path}: neither a run summary (`outputs`, `wheels`), a study summary (`variants`) nor a comparison (`kind`)"
    )]
    UnknownSummary {
        /// The file.
        path: PathBuf,
    },
    /// A field of `summary.json` is not what the summary's type has there (a hand-edited or
    /// damaged file), or the file is of another layout version.
    #[error("{}: field `{field}`: {message}", located(path, *line, *column))]
    Field {
        /// The file.
        path: PathBuf,
        /// 1-based line where the reader stopped, when known.
        line: Option<usize>,
        /// 1-based column there, when known.
        column: Option<usize>,
        /// The field, as a path (`outputs.midspan`, `wheels[0].dlc`; empty for the whole file).
        field: String,
        /// What is wrong (serde's message: the type expected, the field missing, ...).
        message: String,
    },
    /// `report.html` could not be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
}

/// `FILE`, `FILE:LINE` or `FILE:LINE:COLUMN`.
fn located(path: &Path, line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(line), Some(column)) => format!("{}:{line}:{column}", path.display()),
        (Some(line), None) => format!("{}:{line}", path.display()),
        _ => path.display().to_string(),
    }
}

/// The dotted path (`outputs.midspan`, `wheels[0].dlc`) of the JSON value that `text` is
/// inside of at byte `offset`: the keys and array indices of the containers open there.
/// A syntax error's path is where the text broke, which may be a little past the fault.
fn json_path_at(text: &str, offset: usize) -> String {
    enum Frame {
        /// An object: the key of the value being read, and whether a key comes next.
        Object { key: Option<String>, expect_key: bool },
        /// An array: the index of the element being read.
        Array { index: usize },
    }
    let bytes = text.as_bytes();
    let end = offset.min(bytes.len());
    let mut frames: Vec<Frame> = Vec::new();
    let mut at = 0;
    while at < end {
        match bytes[at] {
            b'"' => {
                let start = at;
                at += 1;
                while at < bytes.len() && bytes[at] != b'"' {
                    at += if bytes[at] == b'\\' { 2 } else { 1 };
                }
                if let Some(Frame::Object { key, expect_key }) = frames.last_mut()
                    && *expect_key
                {
                    let raw = text.get(start..(at + 1).min(text.len())).unwrap_or("");
                    *key = Some(serde_json::from_str::<String>(raw).unwrap_or_else(|_| raw.trim_matches('"').into()));
                    *expect_key = false;
                }
            }
            b'{' => frames.push(Frame::Object { key: None, expect_key: true }),
            b'[' => frames.push(Frame::Array { index: 0 }),
            b'}' | b']' => {
                frames.pop();
            }
            b',' => match frames.last_mut() {
                Some(Frame::Object { expect_key, .. }) => *expect_key = true,
                Some(Frame::Array { index }) => *index += 1,
                None => {}
            },
            _ => {}
        }
        at += 1;
    }
    let mut path = String::new();
    for frame in &frames {
        match frame {
            Frame::Object { key: Some(key), .. } => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(key);
            }
            Frame::Object { key: None, .. } => {}
            Frame::Array { index } => {
                let _ = write!(path, "[{index}]");
            }
        }
    }
    path
}

/// The byte offset of serde_json's (1-based line, column) in `text`: the column counts the
/// bytes of the line before the position.
fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let start =
        if line <= 1 { 0 } else { text.match_indices('\n').nth(line - 2).map_or(text.len(), |(index, _)| index + 1) };
    (start + column).min(text.len())
}

/// Deserialises `text` (the contents of `path`) into the summary type `T`; a failure names the
/// file, line, column and field path ([`ReportError::Field`]).
fn typed<T: serde::de::DeserializeOwned>(path: &Path, text: &str) -> Result<T, ReportError> {
    serde_json::from_str(text).map_err(|error| {
        let (line, column) = (error.line(), error.column());
        let full = error.to_string();
        let message = full.strip_suffix(&format!(" at line {line} column {column}")).unwrap_or(&full).to_string();
        // serde_json stops just after the value at fault (an object missing a field: after its
        // closing brace), so the path there is that value's.
        let field = if line == 0 { String::new() } else { json_path_at(text, offset_of(text, line, column)) };
        ReportError::Field {
            path: path.to_path_buf(),
            line: (line > 0).then_some(line),
            column: (line > 0).then_some(column),
            field,
            message,
        }
    })
}

/// Refuses a summary of another layout version than this Hashi writes.
fn check_version(path: &Path, found: u32, expected: u32) -> Result<(), ReportError> {
    if found == expected {
        return Ok(());
    }
    Err(ReportError::Field {
        path: path.to_path_buf(),
        line: None,
        column: None,
        field: "schema_version".into(),
        message: format!(
            "layout version {found}; this Hashi reads version {expected} (write the folder again with this Hashi)"
        ),
    })
}

/// Escapes text for HTML.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A number shown with four significant digits.
pub fn short_number(value: f64) -> String {
    if value == 0.0 {
        return "0".into();
    }
    let size = value.abs();
    if !(1e-3..1e6).contains(&size) {
        return format!("{value:.3e}");
    }
    let decimals = (3 - size.log10().floor() as i32).max(0) as usize;
    format!("{value:.decimals$}")
}

/// A table cell of a JSON value: numbers with `data-value`, absent values as a dash; an enum as
/// data (`{"kind": "newmark", "beta": 0.25, "gamma": 0.5}`) in words.
fn cell(value: Option<&Value>) -> String {
    match value {
        Some(Value::Number(number)) => match number.as_f64() {
            Some(v) if number.is_f64() => {
                format!("<td class=\"number\" data-value=\"{number}\">{}</td>", short_number(v))
            }
            _ => format!("<td class=\"number\" data-value=\"{number}\">{number}</td>"),
        },
        Some(Value::String(text)) => format!("<td>{}</td>", escape(text)),
        Some(Value::Bool(flag)) => format!("<td>{flag}</td>"),
        Some(Value::Null) | None => ABSENT.into(),
        Some(Value::Object(map)) if map.get("kind").and_then(Value::as_str).is_some() => {
            let kind = map.get("kind").and_then(Value::as_str).unwrap_or_default().replace('_', " ");
            let parameters: Vec<String> = map
                .iter()
                .filter(|(key, _)| *key != "kind")
                .map(|(key, value)| format!("{} {value}", key.replace('_', " ")))
                .collect();
            let text = if parameters.is_empty() { kind } else { format!("{kind} ({})", parameters.join(", ")) };
            format!("<td>{}</td>", escape(&text))
        }
        Some(other) => format!("<td>{}</td>", escape(&other.to_string())),
    }
}

/// The cell of a value absent from the summary (or `null` in it).
const ABSENT: &str = "<td class=\"absent\">–</td>";

/// A number's cell: four significant digits, and in `data-value` the number as serde_json
/// writes it (the text of `summary.json`); a non-finite number (`null` in the file) is absent.
fn number(value: f64) -> String {
    match serde_json::Number::from_f64(value) {
        Some(exact) => format!("<td class=\"number\" data-value=\"{exact}\">{}</td>", short_number(value)),
        None => ABSENT.into(),
    }
}

/// [`number`] of a value that may be absent.
fn maybe(value: Option<f64>) -> String {
    value.map_or_else(|| ABSENT.into(), number)
}

/// A count's cell (an integer).
fn count(value: impl std::fmt::Display) -> String {
    format!("<td class=\"number\" data-value=\"{value}\">{value}</td>")
}

/// A text cell.
fn text(value: &str) -> String {
    format!("<td>{}</td>", escape(value))
}

/// The cell of a record the summary stores as tagged data (the scheme, the solver), in words.
fn record<T: serde::Serialize>(value: &T) -> String {
    cell(serde_json::to_value(value).ok().as_ref())
}

/// A table with a header row; `rows` are (row name, cells).
fn table(id: &str, header: &[&str], rows: &[(String, Vec<String>)]) -> String {
    let mut html = format!("<div class=\"wide\"><table id=\"{id}\"><thead><tr>");
    for name in header {
        let _ = write!(html, "<th>{}</th>", escape(name));
    }
    html.push_str("</tr></thead><tbody>\n");
    for (name, cells) in rows {
        let _ = writeln!(html, "<tr><th scope=\"row\">{}</th>{}</tr>", escape(name), cells.concat());
    }
    html.push_str("</tbody></table></div>\n");
    html
}

/// A two-column table of (label, cell) pairs.
fn facts(id: &str, rows: Vec<(&str, String)>) -> String {
    let rows: Vec<(String, Vec<String>)> =
        rows.into_iter().map(|(label, cell)| (label.to_string(), vec![cell])).collect();
    table(id, &["", "value"], &rows)
}

const STYLE: &str = "body{font-family:'DejaVu Sans',Verdana,sans-serif;margin:2em auto;max-width:72em;color:#222;padding:0 1em}\
h1{font-size:1.6em;border-bottom:2px solid #1f77b4}h2{font-size:1.25em;margin-top:2em;color:#1f4e79}\
table{border-collapse:collapse;margin:0.8em 0;font-size:0.9em}th,td{border:1px solid #bbb;padding:0.25em 0.6em}\
thead th{background:#e8eef5}td.number{text-align:right;font-variant-numeric:tabular-nums}td.absent{color:#999;text-align:center}\
figure{margin:1em 0}figure img,figure svg{max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:0.85em;color:#555}\
div.wide{overflow-x:auto}pre{background:#f6f6f6;border:1px solid #ddd;padding:0.8em;overflow-x:auto;font-size:0.85em}.warning{color:#a40000}";

/// The seed shown for a run or a comparison without random roughness.
const NO_SEED: &str = "none (no random road in the scenario)";

/// The seed of a run: its summary's road seed ([`TransitSummary::road_seed`]).
fn run_seed(run: &TransitSummary) -> String {
    run.road_seed.map_or_else(|| NO_SEED.to_string(), |seed| seed.to_string())
}

/// The seed of a comparison: its cases' road seed when they share one (or none of them has
/// random roughness), else each case's (`by case: NAME SEED; ...`).
fn comparison_seed(comparison: &ComparisonSummary) -> String {
    let first = comparison.cases.first().and_then(|case| case.road_seed);
    if comparison.cases.iter().all(|case| case.road_seed == first) {
        return first.map_or_else(|| NO_SEED.to_string(), |seed| seed.to_string());
    }
    let cases: Vec<String> = comparison
        .cases
        .iter()
        .map(|case| format!("{} {}", case.name, case.road_seed.map_or_else(|| "none".to_string(), |s| s.to_string())))
        .collect();
    format!("by case: {}", cases.join("; "))
}

fn read(path: &Path) -> Result<String, ReportError> {
    std::fs::read_to_string(path).map_err(|source| ReportError::Read { path: path.to_path_buf(), source })
}

/// The files of `directory` with one of `extensions`, sorted by name.
fn files(directory: &Path, extensions: &[&str]) -> Result<Vec<PathBuf>, ReportError> {
    if !directory.is_dir() {
        return Ok(Vec::new());
    }
    let entries =
        std::fs::read_dir(directory).map_err(|source| ReportError::Read { path: directory.to_path_buf(), source })?;
    let mut found = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|source| ReportError::Read { path: directory.to_path_buf(), source })?;
        let path = entry.path();
        let matches = path.extension().and_then(|e| e.to_str()).is_some_and(|e| extensions.contains(&e));
        if path.is_file() && (extensions.is_empty() || matches) {
            found.push(path);
        }
    }
    found.sort();
    Ok(found)
}

/// How a column of the outputs' table reads an output (`None`: the summary has no such figure
/// for it, so the file has no such key).
type OutputColumn = (&'static str, fn(&OutputSummary) -> Option<String>);

fn run_sections(summary: &TransitSummary, html: &mut String) {
    html.push_str("<h2 id=\"what-was-run\">What was run</h2>\n");
    html.push_str(&facts(
        "run",
        vec![
            ("scenario file", text(&summary.scenario)),
            ("modes retained", count(summary.modes)),
            ("highest retained frequency (Hz)", number(summary.highest_mode_hz)),
            ("time step (s)", number(summary.time_step_s)),
            ("steps", count(summary.steps)),
            ("duration (s)", number(summary.duration_s)),
            ("time integration", record(&summary.scheme)),
            ("step solver", record(&summary.solver)),
            ("most iterations in a step", count(summary.max_iterations_per_step)),
        ],
    ));
    let columns: [OutputColumn; 15] = [
        ("quantity", |o| Some(text(&o.quantity))),
        ("x (m)", |o| Some(number(o.x_m))),
        ("y (m)", |o| Some(number(o.y_m))),
        ("max dynamic", |o| Some(number(o.max_dynamic))),
        ("min dynamic", |o| Some(number(o.min_dynamic))),
        ("static extreme", |o| o.static_extreme.map(number)),
        ("dynamic extreme", |o| o.dynamic_extreme.map(number)),
        ("DIF", |o| o.dif.map(number)),
        ("impact factor", |o| o.impact_factor.map(number)),
        ("RMS", |o| o.rms.map(number)),
        ("VL (dB)", |o| o.vl_db.map(number)),
        ("OAL (dB)", |o| o.oal_db.map(number)),
        ("dominant frequency (Hz)", |o| o.dominant_frequency_hz.map(number)),
        ("inertia RMS (N)", |o| o.inertia_rms.map(number)),
        ("inertia max |.| (N)", |o| o.inertia_max_abs.map(number)),
    ];
    // Leave out columns no output has.
    let used: Vec<&OutputColumn> =
        columns.iter().filter(|(_, read)| summary.outputs.values().any(|o| read(o).is_some())).collect();
    let rows: Vec<(String, Vec<String>)> = summary
        .outputs
        .iter()
        .map(|(name, output)| {
            let mut cells: Vec<String> =
                used.iter().map(|(_, read)| read(output).unwrap_or_else(|| ABSENT.into())).collect();
            let unit = crate::plots::quantity_unit(&output.quantity);
            cells.insert(cells.len().min(1), text(unit));
            (name.clone(), cells)
        })
        .collect();
    let mut header: Vec<&str> = vec!["output"];
    header.extend(used.iter().map(|(label, _)| *label));
    header.insert(header.len().min(2), "unit");
    html.push_str("<h2>Outputs</h2>\n<p>Extremes in the output's unit (up positive); DIF = 1 + ΔY/|Y_st|; impact factor = Y_dyn/Y_st − 1; VL and OAL in dB re 10<sup>−5</sup> m/s².</p>\n");
    html.push_str(&table("outputs", &header, &rows));
    let rows: Vec<(String, Vec<String>)> = summary
        .wheels
        .iter()
        .map(|wheel| {
            let name = format!("{} / {}", wheel.vehicle, wheel.tyre_name);
            let cells = vec![
                number(wheel.static_load_n),
                number(wheel.max_load_n),
                number(wheel.min_load_n),
                maybe(wheel.dlc),
                count(wheel.lift_off_steps),
            ];
            (name, cells)
        })
        .collect();
    html.push_str("<h2>Wheel loads</h2>\n<p>Compression positive; DLC = standard deviation of the load over the static load; lift-off: steps with the tyre in tension.</p>\n");
    html.push_str(&table(
        "wheels",
        &["vehicle / tyre", "static load (N)", "max load (N)", "min load (N)", "DLC", "lift-off steps"],
        &rows,
    ));
}

/// The sections of a comparison (`hashi compare`): the cases' table, correlations, reductions.
fn comparison_sections(summary: &ComparisonSummary, html: &mut String) {
    html.push_str("<h2>Comparison</h2>\n");
    html.push_str(&facts(
        "comparison",
        vec![
            ("comparison file", text(&summary.comparison)),
            ("base scenario", text(&summary.scenario)),
            ("eigen-analyses (distinct bridges)", count(summary.bridges)),
        ],
    ));
    let mut header = vec!["case"];
    header.extend(summary.columns.iter().map(String::as_str));
    let rows: Vec<(String, Vec<String>)> = summary
        .cases
        .iter()
        .map(|case| {
            let cells = summary.columns.iter().map(|c| maybe(case.values.get(c).copied().flatten())).collect();
            (case.name.clone(), cells)
        })
        .collect();
    html.push_str("<h3>Cases</h3>\n");
    html.push_str(&table("summary-table", &header, &rows));
    for (index, correlation) in summary.correlations.iter().enumerate() {
        let _ = writeln!(
            html,
            "<h3>{}</h3>\n<p>Pearson r of {} (y) with {} (x) and the least-squares line y = a + b x.</p>",
            escape(&correlation.name),
            escape(&correlation.y),
            escape(&correlation.x)
        );
        let rows: Vec<(String, Vec<String>)> = correlation
            .groups
            .iter()
            .chain(std::iter::once(&correlation.all))
            .map(|group| {
                let cells =
                    vec![count(group.cases), maybe(group.correlation), maybe(group.intercept), maybe(group.slope)];
                (group.label.clone(), cells)
            })
            .collect();
        html.push_str(&table(&format!("correlation-{index}"), &["group", "cases", "r", "a", "b"], &rows));
    }
    for (index, reduction) in summary.reductions.iter().enumerate() {
        let _ = writeln!(
            html,
            "<h3>Vibration reduction level against {} ({})</h3>\n<p>VRL = −20 log10 of the {} with over without the change, dB; positive: the response is lower.</p>",
            escape(&reduction.reference),
            escape(&reduction.axis),
            escape(&reduction.metric)
        );
        let mut header = vec!["case", "against"];
        header.extend(reduction.outputs.iter().map(String::as_str));
        let rows: Vec<(String, Vec<String>)> = reduction
            .rows
            .iter()
            .map(|row| {
                let mut cells = vec![text(&row.reference_case)];
                cells.extend(reduction.outputs.iter().map(|o| maybe(row.vrl_db.get(o).copied().flatten())));
                (row.case.clone(), cells)
            })
            .collect();
        html.push_str(&table(&format!("reduction-{index}"), &header, &rows));
    }
}

fn statistics_cells(statistics: &BasicStatistics) -> Vec<String> {
    vec![
        count(statistics.count),
        maybe(statistics.mean),
        maybe(statistics.std),
        maybe(statistics.min),
        maybe(statistics.max),
    ]
}

fn study_sections(summary: &StudySummary, html: &mut String) {
    html.push_str("<h2>Study</h2>\n");
    html.push_str(&facts(
        "study",
        vec![
            ("study file", text(&summary.study)),
            ("samples per variant", count(summary.samples)),
            ("rows read", count(summary.rows)),
            ("loaded length for the codes (m)", number(summary.span_m)),
            ("passages per day", maybe(summary.vehicles_per_day)),
        ],
    ));
    if !summary.code_values.is_empty() {
        let rows: Vec<(String, Vec<String>)> =
            summary.code_values.iter().map(|c| (c.code.clone(), vec![number(c.value)])).collect();
        html.push_str(&table("codes", &["code", "code impact factor"], &rows));
    }
    if let Some(design) = &summary.design_loads {
        html.push_str(&design_effects_table(design));
    }
    for (index, variant) in summary.variants.iter().enumerate() {
        let _ = writeln!(html, "<h2>Variant {}: {} samples</h2>", escape(&variant.name), variant.samples);
        let rows: Vec<(String, Vec<String>)> = variant
            .outputs
            .iter()
            .map(|(output, statistics)| {
                let mut cells = vec![text(&statistics.metric)];
                cells.extend(statistics_cells(&statistics.statistics));
                (output.clone(), cells)
            })
            .collect();
        html.push_str(&table(
            &format!("variant-{index}-outputs"),
            &["output", "metric", "count", "mean", "std", "min", "max"],
            &rows,
        ));
        html.push_str(&design_ratios_table(index, variant));
        let mut fit_rows = Vec::new();
        for (output, statistics) in &variant.outputs {
            for fit in &statistics.fits {
                for code in &fit.codes {
                    let label = format!("{output} / {} / {}", fit.distribution, code.code);
                    let cells = vec![
                        maybe(fit.ks_p_value),
                        number(code.code_value),
                        number(code.exceedance_probability),
                        number(code.reliability_index),
                        maybe(code.expected_exceedances_per_day),
                    ];
                    fit_rows.push((label, cells));
                }
            }
        }
        if !fit_rows.is_empty() {
            html.push_str(&table(
                &format!("variant-{index}-codes"),
                &[
                    "output / fit / code",
                    "KS p-value",
                    "code value",
                    "exceedance probability",
                    "reliability index β",
                    "exceedances per day",
                ],
                &fit_rows,
            ));
        }
        if !variant.wheels.is_empty() {
            let rows: Vec<(String, Vec<String>)> = variant
                .wheels
                .iter()
                .map(|(wheel, statistics)| (wheel.clone(), statistics_cells(statistics)))
                .collect();
            html.push_str(&table(
                &format!("variant-{index}-wheels"),
                &["wheel DLC", "count", "mean", "std", "min", "max"],
                &rows,
            ));
        }
    }
}

/// The design static effects of a study's `[design_loads]`, per output, code and sense.
fn design_effects_table(design: &hashi_engine::study_design::StudyDesignEffects) -> String {
    let mut rows = Vec::new();
    for (output, effects) in &design.outputs {
        for code in &effects.codes {
            for (sense, effect) in [("max", &code.maximum), ("min", &code.minimum)] {
                let cells = vec![
                    text(&effects.unit),
                    number(effect.static_effect),
                    number(effect.with_allowance),
                    count(effect.loaded_lanes),
                ];
                rows.push((format!("{output} / {} / {sense}", code.name), cells));
            }
        }
    }
    let header = ["output / code / sense", "unit", "design static effect", "with allowance", "lanes"];
    format!("<h3>Design static effects (code live loads)</h3>\n{}", table("design-effects", &header, &rows))
}

/// A variant's dynamic extremes over the design effects (empty without design loads).
fn design_ratios_table(index: usize, variant: &hashi_engine::study::VariantSummary) -> String {
    let mut rows = Vec::new();
    for (output, statistics) in &variant.outputs {
        for code in statistics.design_loads.iter().flatten() {
            for (sense, ratios) in [("max", &code.maximum), ("min", &code.minimum)] {
                let cells = match ratios {
                    Some(r) => vec![
                        number(r.over_static.mean),
                        number(r.over_static.p95),
                        number(r.over_static.max),
                        number(r.over_with_allowance.max),
                        number(r.exceedance_fraction),
                    ],
                    None => vec![ABSENT.to_string(); 5],
                };
                rows.push((format!("{output} / {} / {sense}", code.code.name()), cells));
            }
        }
    }
    if rows.is_empty() {
        return String::new();
    }
    let header = [
        "output / code / sense",
        "mean extreme / static",
        "p95 extreme / static",
        "max extreme / static",
        "max extreme / with allowance",
        "fraction beyond with allowance",
    ];
    table(&format!("variant-{index}-design"), &header, &rows)
}

/// A summary of one of the three kinds, typed.
enum Summary {
    /// A transit's (`hashi run`, a comparison's case).
    Run(Box<TransitSummary>),
    /// A study's (`hashi mcs`).
    Study(Box<StudySummary>),
    /// A comparison's (`hashi compare`).
    Comparison(Box<ComparisonSummary>),
}

/// `summary.json` read and deserialised into its typed summary: a run has `outputs` and
/// `wheels`, a study `variants`, a comparison `kind = "comparison"`.
fn read_summary(path: &Path) -> Result<Summary, ReportError> {
    let source = read(path)?;
    let value: Value = serde_json::from_str(&source)
        .map_err(|error| ReportError::Json { path: path.to_path_buf(), message: error.to_string() })?;
    if value.get("outputs").is_some() && value.get("wheels").is_some() {
        let summary: TransitSummary = typed(path, &source)?;
        check_version(path, summary.schema_version, SUMMARY_SCHEMA_VERSION)?;
        Ok(Summary::Run(Box::new(summary)))
    } else if value.get("kind").and_then(Value::as_str) == Some("comparison") {
        let summary: ComparisonSummary = typed(path, &source)?;
        check_version(path, summary.schema_version, COMPARISON_SCHEMA_VERSION)?;
        Ok(Summary::Comparison(Box::new(summary)))
    } else if value.get("variants").is_some() {
        let summary: StudySummary = typed(path, &source)?;
        check_version(path, summary.schema_version, STUDY_SCHEMA_VERSION)?;
        Ok(Summary::Study(Box::new(summary)))
    } else {
        Err(ReportError::UnknownSummary { path: path.to_path_buf() })
    }
}

/// The HTML text of the report of `directory`.
pub fn render_report(directory: &Path) -> Result<String, ReportError> {
    let summary = read_summary(&directory.join("summary.json"))?;
    let mut inputs = Vec::new();
    for path in files(&directory.join("inputs"), &[])? {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        inputs.push((name, read(&path)?));
    }
    let (title, default_title, kind, seed, version) = match &summary {
        Summary::Run(run) => (&run.title, "Hashi run", "Transit", run_seed(run), &run.hashi_version),
        Summary::Comparison(comparison) => (
            &comparison.title,
            "Hashi comparison",
            "Comparison",
            comparison_seed(comparison),
            &comparison.hashi_version,
        ),
        Summary::Study(study) => {
            (&study.title, "Hashi study", "Monte Carlo study", study.seed.to_string(), &study.hashi_version)
        }
    };
    let title = if title.is_empty() { default_title } else { title.as_str() };
    let mut html = String::new();
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n<style>{STYLE}</style></head><body>\n<h1>{}</h1>\n",
        escape(title),
        escape(title)
    );
    let _ = writeln!(
        html,
        "<p id=\"provenance\">{kind} computed by Hashi <span id=\"hashi-version\">{}</span>; seed <span id=\"seed\">{}</span>; report written by Hashi {}.</p>",
        escape(version),
        escape(&seed),
        env!("CARGO_PKG_VERSION")
    );
    let mut warnings: Vec<String> = Vec::new();
    match &summary {
        Summary::Run(run) => {
            run_sections(run, &mut html);
            warnings.extend(run.warnings.iter().map(ToString::to_string));
        }
        Summary::Comparison(comparison) => {
            comparison_sections(comparison, &mut html);
            for case in &comparison.cases {
                warnings.extend(case.warnings.iter().map(|warning| format!("{}: {warning}", case.name)));
            }
        }
        Summary::Study(study) => study_sections(study, &mut html),
    }
    html.push_str("<h2>Warnings</h2>\n");
    if warnings.is_empty() {
        html.push_str("<p id=\"warnings\">None.</p>\n");
    } else {
        html.push_str("<ul id=\"warnings\">\n");
        for warning in &warnings {
            let _ = writeln!(html, "<li class=\"warning\">{}</li>", escape(warning));
        }
        html.push_str("</ul>\n");
    }
    let manifest = read_manifest(directory)?;
    match &manifest {
        Some(manifest) => manifest_sections(directory, manifest, &mut html)?,
        None => legacy_sections(directory, &inputs, &mut html)?,
    }
    html.push_str("</body></html>\n");
    Ok(with_contents(&html))
}

/// `directory/manifest.json`, if the folder has one.
fn read_manifest(directory: &Path) -> Result<Option<Manifest>, ReportError> {
    let path = directory.join(MANIFEST);
    if !path.exists() {
        return Ok(None);
    }
    serde_json::from_str(&read(&path)?)
        .map(Some)
        .map_err(|error| ReportError::Json { path, message: error.to_string() })
}

/// The figure of one plot file (PNG embedded as base64, SVG inline) with its caption.
/// A PNG of a manifest is drawn at [`PNG_SCALE`](crate::plots::PNG_SCALE) device pixels per
/// logical pixel and shown at its logical width (`scale`); older folders' PNGs at 1.
fn figure(path: &Path, relative: &str, caption: &str, scale: u32, html: &mut String) -> Result<(), ReportError> {
    if relative.ends_with(".png") {
        let bytes = std::fs::read(path).map_err(|source| ReportError::Read { path: path.to_path_buf(), source })?;
        // The IHDR chunk's width (bytes 16 to 19, big-endian).
        let width = bytes.get(16..20).map_or(0, |b| u32::from_be_bytes([b[0], b[1], b[2], b[3]])) / scale.max(1);
        let _ = writeln!(
            html,
            "<figure><img width=\"{width}\" alt=\"{}\" src=\"data:image/png;base64,{}\"><figcaption>{} <span class=\"file\">({})</span></figcaption></figure>",
            escape(caption),
            base64::engine::general_purpose::STANDARD.encode(&bytes),
            escape(caption),
            escape(relative)
        );
    } else {
        let text = read(path)?;
        let body = text.find("<svg").map_or(text.as_str(), |start| &text[start..]);
        let _ = writeln!(
            html,
            "<figure>{body}<figcaption>{} <span class=\"file\">({})</span></figcaption></figure>",
            escape(caption),
            escape(relative)
        );
    }
    Ok(())
}

/// The figures, result files and inputs the manifest lists, section by section; a plot drawn
/// as PNG and SVG is shown once (the PNG).
fn manifest_sections(directory: &Path, manifest: &Manifest, html: &mut String) -> Result<(), ReportError> {
    let is_plot = |path: &str| path.ends_with(".png") || path.ends_with(".svg");
    let mut sections: Vec<Section> = manifest.files.iter().map(|entry| entry.section).collect();
    sections.sort();
    sections.dedup();
    for section in sections {
        let entries: Vec<&ManifestEntry> = manifest
            .files
            .iter()
            .filter(|entry| entry.section == section)
            .filter(|entry| {
                !(entry.path.ends_with(".svg")
                    && manifest.files.iter().any(|other| other.path == entry.path.replace(".svg", ".png")))
            })
            .collect();
        let _ = writeln!(html, "<h2 id=\"{}\">{}</h2>", section.id(), section.heading());
        match section {
            Section::Inputs => {
                for entry in entries {
                    let text = read(&directory.join(&entry.path))?;
                    let _ = writeln!(html, "<h3>{}</h3>\n<pre>{}</pre>", escape(&entry.path), escape(&text));
                }
            }
            _ => {
                let (plots, others): (Vec<&ManifestEntry>, Vec<&ManifestEntry>) =
                    entries.into_iter().partition(|entry| is_plot(&entry.path));
                for entry in plots {
                    figure(&directory.join(&entry.path), &entry.path, &entry.caption, crate::plots::PNG_SCALE, html)?;
                }
                if !others.is_empty() {
                    let rows: Vec<(String, Vec<String>)> = others
                        .iter()
                        .map(|entry| (entry.path.clone(), vec![format!("<td>{}</td>", escape(&entry.caption))]))
                        .collect();
                    html.push_str(&table(section.id(), &["file", "contents"], &rows));
                }
            }
        }
    }
    if !manifest.files.iter().any(|entry| is_plot(&entry.path)) {
        html.push_str("<p>No plots (written by <code>hashi run</code>, <code>hashi mcs</code> and <code>hashi compare</code> unless <code>--no-plots</code>).</p>\n");
    }
    Ok(())
}

/// A folder written before manifests: every plot in `plots/` and every input in `inputs/`,
/// captioned by file name.
fn legacy_sections(directory: &Path, inputs: &[(String, String)], html: &mut String) -> Result<(), ReportError> {
    html.push_str("<h2>Plots</h2>\n<p>This folder has no manifest.json (an older Hashi wrote it): every file in plots/ is shown.</p>\n");
    let plots = directory.join("plots");
    let pngs = files(&plots, &["png"])?;
    let svgs = files(&plots, &["svg"])?;
    if pngs.is_empty() && svgs.is_empty() {
        html.push_str("<p>No plots in plots/ (written by <code>hashi run</code> and <code>hashi mcs</code> unless <code>--no-plots</code>).</p>\n");
    }
    for path in pngs.iter().chain(svgs.iter().filter(|svg| !pngs.contains(&svg.with_extension("png")))) {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        figure(path, &format!("plots/{name}"), &format!("plots/{name}"), 1, html)?;
    }
    html.push_str("<h2>Inputs</h2>\n");
    if inputs.is_empty() {
        html.push_str("<p>No copies of the input files in inputs/.</p>\n");
    }
    for (name, text) in inputs {
        let _ = writeln!(html, "<h3>inputs/{}</h3>\n<pre>{}</pre>", escape(name), escape(text));
    }
    Ok(())
}

/// The page with a table of contents (after the provenance line) of its `<h2>` sections, each
/// given an id if it has none; the links are to anchors in the page only.
fn with_contents(html: &str) -> String {
    let mut body = String::with_capacity(html.len());
    let mut contents = Vec::new();
    let mut rest = html;
    while let Some(start) = rest.find("<h2") {
        body.push_str(&rest[..start]);
        let Some(open_end) = rest[start..].find('>').map(|i| start + i + 1) else { break };
        let Some(close) = rest[open_end..].find("</h2>").map(|i| open_end + i) else { break };
        let heading = &rest[open_end..close];
        let tag = &rest[start..open_end];
        let id = match tag.find("id=\"") {
            Some(at) => tag[at + 4..].split('"').next().unwrap_or_default().to_string(),
            None => format!(
                "section-{}",
                heading
                    .to_lowercase()
                    .chars()
                    .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
                    .collect::<String>()
            ),
        };
        let _ = write!(body, "<h2 id=\"{id}\">{heading}</h2>");
        contents.push((id, heading.to_string()));
        rest = &rest[close + 5..];
    }
    body.push_str(rest);
    let mut nav = String::from("<nav id=\"contents\"><h2>Contents</h2><ol>\n");
    for (id, heading) in &contents {
        let _ = writeln!(nav, "<li><a href=\"#{id}\">{heading}</a></li>");
    }
    nav.push_str("</ol></nav>\n");
    match body.find("</p>\n").filter(|_| body.contains("id=\"provenance\"")) {
        Some(at) => {
            body.insert_str(at + 5, &nav);
            body
        }
        None => nav + &body,
    }
}

/// Writes `directory/report.html`; returns its path.
pub fn write_report(directory: &Path) -> Result<PathBuf, ReportError> {
    let html = render_report(directory)?;
    let path = directory.join("report.html");
    write_atomically(&path, html.as_bytes())
        .map_err(|error| ReportError::Write { path: path.clone(), message: error.to_string() })?;
    Ok(path)
}

/// Copies input files into `directory/inputs/` (kept under their file names), unless a file of
/// that name with the same text is already there.
pub fn copy_inputs(directory: &Path, inputs: &[&Path]) -> Result<(), ReportError> {
    let target = directory.join("inputs");
    std::fs::create_dir_all(&target)
        .map_err(|error| ReportError::Write { path: target.clone(), message: error.to_string() })?;
    for input in inputs {
        let text = read(input)?;
        let name = input.file_name().map(|n| n.to_os_string()).unwrap_or_else(|| "input.toml".into());
        let path = target.join(name);
        if path.exists() && read(&path)? == text {
            continue;
        }
        write_atomically(&path, text.as_bytes())
            .map_err(|error| ReportError::Write { path: path.clone(), message: error.to_string() })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_their_exact_value_and_show_four_digits() {
        let value: Value =
            serde_json::from_str("{\"a\": 0.0012345678, \"b\": 1234.5678, \"c\": 3}").unwrap_or_default();
        assert_eq!(cell(value.get("a")), "<td class=\"number\" data-value=\"0.0012345678\">0.001235</td>");
        assert_eq!(cell(value.get("b")), "<td class=\"number\" data-value=\"1234.5678\">1235</td>");
        assert_eq!(cell(value.get("c")), "<td class=\"number\" data-value=\"3\">3</td>");
        assert_eq!(cell(None), "<td class=\"absent\">–</td>");
        assert_eq!(short_number(-2.5e-7), "-2.500e-7");
        assert_eq!(escape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
        assert_eq!(number(0.0012345678), cell(value.get("a")));
        assert_eq!(number(f64::NAN), cell(None));
        assert_eq!(count(3), cell(value.get("c")));
    }

    #[test]
    fn the_path_of_the_value_at_an_offset_names_its_keys_and_indices() {
        let text = "{\"a\": {\"b\": [1, {\"c\": 2}], \"d\\\"e\": 3}, \"f\": 4}";
        let at = |needle: &str| text.find(needle).unwrap_or(0) + needle.len();
        assert_eq!(json_path_at(text, at("[1")), "a.b[0]");
        assert_eq!(json_path_at(text, at("\"c\": 2")), "a.b[1].c");
        assert_eq!(json_path_at(text, at("2}]")), "a.b");
        assert_eq!(json_path_at(text, at("e\": 3")), "a.d\"e");
        assert_eq!(json_path_at(text, at("\"f\": 4")), "f");
        assert_eq!(json_path_at(text, text.len()), "");
        assert_eq!(offset_of("ab\ncd\nef", 3, 1), 7);
        assert_eq!(offset_of("ab", 1, 9), 2);
    }
}
