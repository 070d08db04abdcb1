//! `report.html` of a run folder (`hashi run`) or a study folder (`hashi mcs`): one
//! self-contained page (inline CSS, PNG plots embedded as base64 data URIs, SVG-only plots
//! inlined) with the summary tables, the plots, the input files used, the Hashi version and the
//! seed. It reads only the folder (`summary.json`, `plots/`, `inputs/`), so it can be written
//! again at any time and the page can be moved or opened offline.
//!
//! Every number in a table cell carries the exact value of `summary.json` in its `data-value`
//! attribute; the text shows four significant digits.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use base64::Engine as _;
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
    /// A field of `summary.json` does not have the shape a summary has (a hand-edited or
    /// damaged file).
    #[error("{path}: field `{field}`: {message}")]
    Field {
        /// The file.
        path: PathBuf,
        /// The field, as a path (`outputs.midspan`, `wheels[0]`).
        field: String,
        /// What is wrong.
        message: &'static str,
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

/// The containers the sections read: maps and lists of objects where a summary has them.
/// Scalars of the wrong type are drawn as "-" by [`cell`]; a container of the wrong kind is an
/// error naming the field.
fn check_shape(summary: &Value) -> Result<(), (String, &'static str)> {
    fn objects_in_map(value: Option<&Value>, field: &str) -> Result<(), (String, &'static str)> {
        let Some(value) = value else { return Ok(()) };
        let map = value.as_object().ok_or_else(|| (field.to_string(), "expected an object of named entries"))?;
        for (name, entry) in map {
            if !entry.is_object() {
                return Err((format!("{field}.{name}"), "expected an object"));
            }
        }
        Ok(())
    }
    fn objects_in_list<'a>(value: Option<&'a Value>, field: &str) -> Result<Vec<&'a Value>, (String, &'static str)> {
        let Some(value) = value else { return Ok(Vec::new()) };
        let list = value.as_array().ok_or_else(|| (field.to_string(), "expected a list"))?;
        for (index, entry) in list.iter().enumerate() {
            if !entry.is_object() {
                return Err((format!("{field}[{index}]"), "expected an object"));
            }
        }
        Ok(list.iter().collect())
    }
    if !summary.is_object() {
        return Err((String::new(), "expected an object"));
    }
    objects_in_map(summary.get("outputs"), "outputs")?;
    objects_in_list(summary.get("wheels"), "wheels")?;
    objects_in_list(summary.get("cases"), "cases")?;
    objects_in_list(summary.get("correlations"), "correlations")?;
    objects_in_list(summary.get("reductions"), "reductions")?;
    objects_in_list(summary.get("code_values"), "code_values")?;
    for (index, variant) in objects_in_list(summary.get("variants"), "variants")?.into_iter().enumerate() {
        objects_in_map(variant.get("outputs"), &format!("variants[{index}].outputs"))?;
    }
    Ok(())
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

/// A table cell of a JSON value: numbers with `data-value`, absent values as a dash.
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
        Some(Value::Null) | None => "<td class=\"absent\">–</td>".into(),
        Some(Value::Object(map)) if map.get("kind").and_then(Value::as_str).is_some() => {
            // An enum as data (`{"kind": "newmark", "beta": 0.25, "gamma": 0.5}`).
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

/// A two-column table of (field, value) pairs.
fn facts(id: &str, summary: &Value, fields: &[(&str, &str)]) -> String {
    let rows: Vec<(String, Vec<String>)> = fields
        .iter()
        .filter(|(key, _)| summary.get(*key).is_some())
        .map(|(key, label)| (label.to_string(), vec![cell(summary.get(*key))]))
        .collect();
    table(id, &["", "value"], &rows)
}

const STYLE: &str = "body{font-family:'DejaVu Sans',Verdana,sans-serif;margin:2em auto;max-width:72em;color:#222;padding:0 1em}\
h1{font-size:1.6em;border-bottom:2px solid #1f77b4}h2{font-size:1.25em;margin-top:2em;color:#1f4e79}\
table{border-collapse:collapse;margin:0.8em 0;font-size:0.9em}th,td{border:1px solid #bbb;padding:0.25em 0.6em}\
thead th{background:#e8eef5}td.number{text-align:right;font-variant-numeric:tabular-nums}td.absent{color:#999;text-align:center}\
figure{margin:1em 0}figure img,figure svg{max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:0.85em;color:#555}\
div.wide{overflow-x:auto}pre{background:#f6f6f6;border:1px solid #ddd;padding:0.8em;overflow-x:auto;font-size:0.85em}.warning{color:#a40000}";

/// The seed of a run: the roughness seed of its scenario text, if it has a random road.
fn scenario_seed(inputs: &[(String, String)]) -> Option<String> {
    for (_, text) in inputs {
        if let Ok(value) = text.parse::<toml::Table>()
            && let Some(seed) = value.get("road").and_then(|r| r.get("roughness")).and_then(|r| r.get("seed"))
        {
            return Some(seed.to_string());
        }
    }
    None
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

fn run_sections(summary: &Value, html: &mut String) {
    html.push_str("<h2 id=\"what-was-run\">What was run</h2>\n");
    html.push_str(&facts(
        "run",
        summary,
        &[
            ("scenario", "scenario file"),
            ("modes", "modes retained"),
            ("highest_mode_hz", "highest retained frequency (Hz)"),
            ("time_step_s", "time step (s)"),
            ("steps", "steps"),
            ("duration_s", "duration (s)"),
            ("scheme", "time integration"),
            ("solver", "step solver"),
            ("max_iterations_per_step", "most iterations in a step"),
        ],
    ));
    let columns: [(&str, &str); 15] = [
        ("quantity", "quantity"),
        ("x_m", "x (m)"),
        ("y_m", "y (m)"),
        ("max_dynamic", "max dynamic"),
        ("min_dynamic", "min dynamic"),
        ("static_extreme", "static extreme"),
        ("dynamic_extreme", "dynamic extreme"),
        ("dif", "DIF"),
        ("impact_factor", "impact factor"),
        ("rms", "RMS"),
        ("vl_db", "VL (dB)"),
        ("oal_db", "OAL (dB)"),
        ("dominant_frequency_hz", "dominant frequency (Hz)"),
        ("inertia_rms", "inertia RMS (N)"),
        ("inertia_max_abs", "inertia max |.| (N)"),
    ];
    let empty = serde_json::Map::new();
    let outputs = summary.get("outputs").and_then(Value::as_object).unwrap_or(&empty);
    // Leave out columns no output has.
    let used: Vec<&(&str, &str)> =
        columns.iter().filter(|(key, _)| outputs.values().any(|o| o.get(*key).is_some())).collect();
    let rows: Vec<(String, Vec<String>)> = outputs
        .iter()
        .map(|(name, output)| {
            let mut cells: Vec<String> = used.iter().map(|(key, _)| cell(output.get(*key))).collect();
            let unit = output.get("quantity").and_then(Value::as_str).map(crate::plots::quantity_unit).unwrap_or("-");
            cells.insert(cells.len().min(1), format!("<td>{}</td>", escape(unit)));
            (name.clone(), cells)
        })
        .collect();
    let mut header: Vec<&str> = vec!["output"];
    header.extend(used.iter().map(|(_, label)| *label));
    header.insert(header.len().min(2), "unit");
    html.push_str("<h2>Outputs</h2>\n<p>Extremes in the output's unit (up positive); DIF = 1 + ΔY/|Y_st|; impact factor = Y_dyn/Y_st − 1; VL and OAL in dB re 10<sup>−5</sup> m/s².</p>\n");
    html.push_str(&table("outputs", &header, &rows));
    let wheels = summary.get("wheels").and_then(Value::as_array).cloned().unwrap_or_default();
    let rows: Vec<(String, Vec<String>)> = wheels
        .iter()
        .map(|wheel| {
            let name = format!(
                "{} / {}",
                wheel.get("vehicle").and_then(Value::as_str).unwrap_or(""),
                wheel.get("tyre_name").and_then(Value::as_str).unwrap_or("")
            );
            let cells = ["static_load_n", "max_load_n", "min_load_n", "dlc", "lift_off_steps"]
                .iter()
                .map(|key| cell(wheel.get(*key)))
                .collect();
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
fn comparison_sections(summary: &Value, html: &mut String) {
    html.push_str("<h2>Comparison</h2>\n");
    html.push_str(&facts(
        "comparison",
        summary,
        &[
            ("comparison", "comparison file"),
            ("scenario", "base scenario"),
            ("bridges", "eigen-analyses (distinct bridges)"),
        ],
    ));
    let strings = |value: Option<&Value>| -> Vec<String> {
        value.and_then(Value::as_array).into_iter().flatten().filter_map(|v| v.as_str().map(String::from)).collect()
    };
    let columns = strings(summary.get("columns"));
    let mut header = vec!["case"];
    header.extend(columns.iter().map(String::as_str));
    let rows: Vec<(String, Vec<String>)> = summary
        .get("cases")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .map(|case| {
            let name = case.get("name").and_then(Value::as_str).unwrap_or("").to_string();
            let values = case.get("values");
            (name, columns.iter().map(|c| cell(values.and_then(|v| v.get(c)).filter(|v| !v.is_null()))).collect())
        })
        .collect();
    html.push_str("<h3>Cases</h3>\n");
    html.push_str(&table("summary-table", &header, &rows));
    for (index, correlation) in summary.get("correlations").and_then(Value::as_array).into_iter().flatten().enumerate()
    {
        let text = |key: &str| correlation.get(key).and_then(Value::as_str).unwrap_or("");
        let _ = writeln!(
            html,
            "<h3>{}</h3>\n<p>Pearson r of {} (y) with {} (x) and the least-squares line y = a + b x.</p>",
            escape(text("name")),
            escape(text("y")),
            escape(text("x"))
        );
        let groups = correlation.get("groups").and_then(Value::as_array).cloned().unwrap_or_default();
        let rows: Vec<(String, Vec<String>)> = groups
            .iter()
            .chain(correlation.get("all"))
            .map(|group| {
                let label = group.get("label").and_then(Value::as_str).unwrap_or("").to_string();
                let cells = ["cases", "correlation", "intercept", "slope"]
                    .iter()
                    .map(|key| cell(group.get(*key).filter(|v| !v.is_null())))
                    .collect();
                (label, cells)
            })
            .collect();
        html.push_str(&table(&format!("correlation-{index}"), &["group", "cases", "r", "a", "b"], &rows));
    }
    for (index, reduction) in summary.get("reductions").and_then(Value::as_array).into_iter().flatten().enumerate() {
        let text = |key: &str| reduction.get(key).and_then(Value::as_str).unwrap_or("");
        let _ = writeln!(
            html,
            "<h3>Vibration reduction level against {} ({})</h3>\n<p>VRL = −20 log10 of the {} with over without the change, dB; positive: the response is lower.</p>",
            escape(text("reference")),
            escape(text("axis")),
            escape(text("metric"))
        );
        let outputs = strings(reduction.get("outputs"));
        let mut header = vec!["case", "against"];
        header.extend(outputs.iter().map(String::as_str));
        let rows: Vec<(String, Vec<String>)> = reduction
            .get("rows")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
            .map(|row| {
                let name = row.get("case").and_then(Value::as_str).unwrap_or("").to_string();
                let against = row.get("reference_case").and_then(Value::as_str).unwrap_or("");
                let mut cells = vec![format!("<td>{}</td>", escape(against))];
                cells.extend(
                    outputs.iter().map(|o| cell(row.get("vrl_db").and_then(|v| v.get(o)).filter(|v| !v.is_null()))),
                );
                (name, cells)
            })
            .collect();
        html.push_str(&table(&format!("reduction-{index}"), &header, &rows));
    }
}

/// A warning's sentence: its `message` as `summary.json` stores warnings, or the string itself
/// (folders written before warnings were typed).
fn warning_text(warning: &Value) -> String {
    match warning {
        Value::String(text) => text.clone(),
        other => other.get("message").and_then(Value::as_str).map_or_else(|| other.to_string(), str::to_string),
    }
}

fn statistics_cells(statistics: Option<&Value>) -> Vec<String> {
    ["count", "mean", "std", "min", "max"].iter().map(|key| cell(statistics.and_then(|s| s.get(*key)))).collect()
}

fn study_sections(summary: &Value, html: &mut String) {
    html.push_str("<h2>Study</h2>\n");
    html.push_str(&facts(
        "study",
        summary,
        &[
            ("study", "study file"),
            ("samples", "samples per variant"),
            ("rows", "rows read"),
            ("span_m", "loaded length for the codes (m)"),
            ("vehicles_per_day", "passages per day"),
        ],
    ));
    let codes = summary.get("code_values").and_then(Value::as_array).cloned().unwrap_or_default();
    if !codes.is_empty() {
        let rows: Vec<(String, Vec<String>)> = codes
            .iter()
            .map(|c| (c.get("code").and_then(Value::as_str).unwrap_or("").to_string(), vec![cell(c.get("value"))]))
            .collect();
        html.push_str(&table("codes", &["code", "code impact factor"], &rows));
    }
    for (index, variant) in
        summary.get("variants").and_then(Value::as_array).cloned().unwrap_or_default().iter().enumerate()
    {
        let name = variant.get("name").and_then(Value::as_str).unwrap_or("");
        let _ = writeln!(
            html,
            "<h2>Variant {}: {} samples</h2>",
            escape(name),
            variant.get("samples").map(Value::to_string).unwrap_or_default()
        );
        let empty = serde_json::Map::new();
        let outputs = variant.get("outputs").and_then(Value::as_object).unwrap_or(&empty);
        let rows: Vec<(String, Vec<String>)> = outputs
            .iter()
            .map(|(output, statistics)| {
                let mut cells = vec![cell(statistics.get("metric"))];
                cells.extend(statistics_cells(statistics.get("statistics")));
                (output.clone(), cells)
            })
            .collect();
        html.push_str(&table(
            &format!("variant-{index}-outputs"),
            &["output", "metric", "count", "mean", "std", "min", "max"],
            &rows,
        ));
        let mut fit_rows = Vec::new();
        for (output, statistics) in outputs {
            for fit in statistics.get("fits").and_then(Value::as_array).cloned().unwrap_or_default() {
                let distribution = fit.get("distribution").and_then(Value::as_str).unwrap_or("");
                for code in fit.get("codes").and_then(Value::as_array).cloned().unwrap_or_default() {
                    let label = format!(
                        "{output} / {distribution} / {}",
                        code.get("code").and_then(Value::as_str).unwrap_or("")
                    );
                    let cells = vec![
                        cell(fit.get("ks_p_value")),
                        cell(code.get("code_value")),
                        cell(code.get("exceedance_probability")),
                        cell(code.get("reliability_index")),
                        cell(code.get("expected_exceedances_per_day")),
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
        let wheels = variant.get("wheels").and_then(Value::as_object).unwrap_or(&empty);
        if !wheels.is_empty() {
            let rows: Vec<(String, Vec<String>)> =
                wheels.iter().map(|(wheel, statistics)| (wheel.clone(), statistics_cells(Some(statistics)))).collect();
            html.push_str(&table(
                &format!("variant-{index}-wheels"),
                &["wheel DLC", "count", "mean", "std", "min", "max"],
                &rows,
            ));
        }
    }
}

/// The HTML text of the report of `directory`.
pub fn render_report(directory: &Path) -> Result<String, ReportError> {
    let summary_path = directory.join("summary.json");
    let summary: Value = serde_json::from_str(&read(&summary_path)?)
        .map_err(|error| ReportError::Json { path: summary_path.clone(), message: error.to_string() })?;
    let is_run = summary.get("outputs").is_some() && summary.get("wheels").is_some();
    let is_study = summary.get("variants").is_some();
    let is_comparison = summary.get("kind").and_then(Value::as_str) == Some("comparison");
    if !is_run && !is_study && !is_comparison {
        return Err(ReportError::UnknownSummary { path: summary_path });
    }
    check_shape(&summary).map_err(|(field, message)| ReportError::Field {
        path: summary_path.clone(),
        field,
        message,
    })?;
    let mut inputs = Vec::new();
    for path in files(&directory.join("inputs"), &[])? {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        inputs.push((name, read(&path)?));
    }
    let title = summary.get("title").and_then(Value::as_str).filter(|t| !t.is_empty()).unwrap_or(if is_run {
        "Hashi run"
    } else if is_comparison {
        "Hashi comparison"
    } else {
        "Hashi study"
    });
    let seed = if is_run || is_comparison {
        scenario_seed(&inputs).unwrap_or_else(|| "none (no random road in the scenario)".into())
    } else {
        summary.get("seed").map(Value::to_string).unwrap_or_else(|| "unknown".into())
    };
    let version = summary.get("hashi_version").and_then(Value::as_str).unwrap_or("unknown");
    let mut html = String::new();
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n<style>{STYLE}</style></head><body>\n<h1>{}</h1>\n",
        escape(title),
        escape(title)
    );
    let _ = writeln!(
        html,
        "<p id=\"provenance\">{} computed by Hashi <span id=\"hashi-version\">{}</span>; seed <span id=\"seed\">{}</span>; report written by Hashi {}.</p>",
        if is_run {
            "Transit"
        } else if is_comparison {
            "Comparison"
        } else {
            "Monte Carlo study"
        },
        escape(version),
        escape(&seed),
        env!("CARGO_PKG_VERSION")
    );
    let mut warnings = summary.get("warnings").and_then(Value::as_array).cloned().unwrap_or_default();
    if is_run {
        run_sections(&summary, &mut html);
    } else if is_comparison {
        comparison_sections(&summary, &mut html);
        for case in summary.get("cases").and_then(Value::as_array).into_iter().flatten() {
            let name = case.get("name").and_then(Value::as_str).unwrap_or("");
            for warning in case.get("warnings").and_then(Value::as_array).into_iter().flatten() {
                warnings.push(Value::String(format!("{name}: {}", warning_text(warning))));
            }
        }
    } else {
        study_sections(&summary, &mut html);
    }
    html.push_str("<h2>Warnings</h2>\n");
    if warnings.is_empty() {
        html.push_str("<p id=\"warnings\">None.</p>\n");
    } else {
        html.push_str("<ul id=\"warnings\">\n");
        for warning in &warnings {
            let _ = writeln!(html, "<li class=\"warning\">{}</li>", escape(&warning_text(warning)));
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
    }
}
