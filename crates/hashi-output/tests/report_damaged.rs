//! `hashi report` on a damaged or hand-edited folder (issue 14): `summary.json` is read into
//! its typed summary, so a field that is not what the summary has there is an error naming the
//! file, the line and column, and the field; it never panics.
//!
//! The summaries damaged here are real ones, computed for the test (a sprung mass over a
//! 20 m beam with a displacement and an acceleration output; a four-sample study of its speed;
//! a one-case comparison of it), so that every field of the three layouts is replaced.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;

use hashi_engine::progress::Silent;
use hashi_engine::transit_run::{Recording, RunError, prepare_bridge_observed, run_transit_recorded};
use hashi_output::report::{ReportError, render_report};
use serde_json::Value;

const SCENARIO: &str = r#"
title = "damaged"
[bridge.continuous_beam]
spans_m = [20.0]
elements_per_span = 10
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
count = 3
[damping]
uniform = 0.02
[[vehicles]]
name = "truck"
speed_kmh = 72.0
start_m = -1.0
model = { kind = "sprung_mass", mass_kg = 5000.0, stiffness_n_per_m = 2.0e6, damping_n_s_per_m = 2.0e4 }
[road]
spacing_m = 0.05
[analysis]
time_step_s = 0.005
run_out_s = 0.1
[[outputs]]
name = "midspan"
x_m = 10.0
[[outputs]]
name = "acceleration"
x_m = 10.0
quantity = "acceleration"
"#;

const STUDY: &str = r#"
title = "damaged study"
scenario = "scenario.toml"
samples = 4
seed = 7
[[variables]]
name = "speed_kmh"
target = "vehicles[0].speed_kmh"
distribution = { kind = "uniform", lower = 60.0, upper = 80.0 }
[assessment]
outputs = ["midspan"]
span_m = 20.0
codes = ["aashto"]
"#;

const COMPARISON: &str = r#"
title = "damaged comparison"
scenario = "scenario.toml"
columns = ["midspan.impact_factor", "dlc.truck"]
"#;

/// A folder of its own for this process and `name`.
fn folder(name: &str) -> PathBuf {
    let directory = std::env::temp_dir().join(format!("hashi-report-damaged-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    directory
}

/// The three summaries, computed once per test from [`SCENARIO`]: a run's, a study's and a
/// comparison's.
fn summaries(name: &str) -> (Value, Value, Value) {
    let directory = folder(&format!("{name}-inputs"));
    let scenario_path = directory.join("scenario.toml");
    std::fs::write(&scenario_path, SCENARIO).unwrap();
    std::fs::write(directory.join("study.toml"), STUDY).unwrap();
    std::fs::write(directory.join("comparison.toml"), COMPARISON).unwrap();
    let scenario = hashi_engine::input::scenario::load_scenario(&scenario_path).unwrap();
    let bridge = prepare_bridge_observed(&scenario, &mut Silent).unwrap();
    let run = run_transit_recorded(&bridge, &scenario, Recording::Outputs, &mut Silent).unwrap().summary;

    let study = hashi_engine::study::load_study(&directory.join("study.toml")).unwrap();
    let mut rows = study.csv_header();
    for job in 0..study.job_count() {
        rows.push_str(&study.csv_row(&study.run_job(&bridge, job).unwrap()));
    }
    let study_summary = study.summarize(&rows, None).unwrap();

    let comparison = hashi_engine::compare::load_comparison(&directory.join("comparison.toml")).unwrap();
    let cases = comparison
        .run_cases(&|_| 1, &mut Silent, &|_, _, _| Ok::<(), RunError>(()))
        .unwrap_or_else(|error| panic!("{error}"));
    let transits: Vec<_> = cases.into_iter().map(|(summary, _)| summary).collect();
    let comparison_summary = comparison.summarize(&transits, false);
    // What the report reads back is what was written (the typed summaries deserialise).
    let text = serde_json::to_string_pretty(&run).unwrap();
    assert_eq!(serde_json::from_str::<hashi_engine::transit_run::TransitSummary>(&text).unwrap(), run);
    let text = serde_json::to_string_pretty(&comparison_summary).unwrap();
    assert_eq!(serde_json::from_str::<hashi_engine::compare::ComparisonSummary>(&text).unwrap(), comparison_summary);
    (
        serde_json::to_value(&run).unwrap(),
        serde_json::to_value(&study_summary).unwrap(),
        serde_json::to_value(&comparison_summary).unwrap(),
    )
}

/// Renders `summary` from a folder of its own (`name`: one per test, which run in parallel).
fn render(name: &str, summary: &Value) -> Result<String, ReportError> {
    let directory = folder(name);
    std::fs::write(directory.join("summary.json"), summary.to_string()).unwrap();
    render_report(&directory)
}

/// Goal: a field that is not what the summary has there is an error naming the file, where the
/// reader stopped (`summary.json:1:COLUMN`) and the field (before: the report of an output that
/// is a number panicked at `insertion index (is 1) should be <= len (is 0)`).
#[test]
fn a_damaged_summary_is_refused_at_its_field() {
    let (run_summary, study_summary, comparison_summary) = summaries("refused");
    assert!(render("refused", &run_summary).is_ok());
    assert!(render("refused", &study_summary).is_ok());
    assert!(render("refused", &comparison_summary).is_ok());
    let cases: [(&str, Value, &str); 3] = [
        ("outputs", serde_json::json!({"midspan": 5}), "outputs.midspan"),
        ("wheels", serde_json::json!("none"), "wheels"),
        ("outputs", serde_json::json!([1, 2]), "outputs"),
    ];
    for (key, value, field) in cases {
        let mut summary = run_summary.clone();
        summary[key] = value;
        let error = render("refused", &summary).expect_err(field);
        let message = error.to_string();
        assert!(message.contains("summary.json") && message.contains(&format!("`{field}`")), "{message}");
        assert!(message.contains("summary.json:1:"), "line and column: {message}");
    }
    // Deeper fields, a field removed and a summary of another layout.
    let mut summary = run_summary.clone();
    summary["wheels"][0]["dlc"] = serde_json::json!("high");
    let message = render("refused", &summary).unwrap_err().to_string();
    assert!(message.contains("field `wheels[0].dlc`: invalid type: string \"high\""), "{message}");
    let mut summary = run_summary.clone();
    summary["outputs"]["midspan"].as_object_mut().unwrap().remove("max_dynamic");
    let message = render("refused", &summary).unwrap_err().to_string();
    assert!(message.contains("field `outputs.midspan`: missing field `max_dynamic`"), "{message}");
    let mut summary = study_summary.clone();
    summary["variants"][0]["outputs"]["midspan"]["statistics"]["count"] = serde_json::json!(-1);
    let message = render("refused", &summary).unwrap_err().to_string();
    assert!(message.contains("field `variants[0].outputs.midspan.statistics.count`"), "{message}");
    let mut summary = comparison_summary.clone();
    summary["schema_version"] = serde_json::json!(99);
    let message = render("refused", &summary).unwrap_err().to_string();
    assert!(message.contains("field `schema_version`: layout version 99"), "{message}");
}

/// Invariant: whatever value replaces any field of a run, study or comparison summary (a
/// number, a string, null, an empty list or object, a list of numbers), the report is rendered
/// or refused, never a panic (a panic fails the test).
#[test]
fn no_replacement_of_any_field_makes_the_report_panic() {
    let (run_summary, study_summary, comparison_summary) = summaries("panic");
    let replacements = [
        serde_json::json!(5),
        serde_json::json!("x"),
        Value::Null,
        serde_json::json!([]),
        serde_json::json!({}),
        serde_json::json!([1, 2, 3]),
    ];
    for base in [run_summary, study_summary, comparison_summary] {
        let mut paths: Vec<Vec<String>> = Vec::new();
        collect_paths(&base, &mut Vec::new(), &mut paths);
        assert!(paths.len() > 40, "{} paths", paths.len());
        for path in &paths {
            for replacement in &replacements {
                let mut summary = base.clone();
                let mut target = &mut summary;
                for key in path {
                    target = match key.parse::<usize>() {
                        Ok(index) if target.is_array() => &mut target[index],
                        _ => &mut target[key.as_str()],
                    };
                }
                *target = replacement.clone();
                if let Err(error) = render("panic", &summary) {
                    // Refused with a message naming the file.
                    assert!(error.to_string().contains("summary.json"), "{error}");
                }
            }
        }
    }
}

fn collect_paths(value: &Value, prefix: &mut Vec<String>, paths: &mut Vec<Vec<String>>) {
    match value {
        Value::Object(map) => {
            for (key, entry) in map {
                prefix.push(key.clone());
                paths.push(prefix.clone());
                collect_paths(entry, prefix, paths);
                prefix.pop();
            }
        }
        Value::Array(list) => {
            for (index, entry) in list.iter().enumerate() {
                prefix.push(index.to_string());
                paths.push(prefix.clone());
                collect_paths(entry, prefix, paths);
                prefix.pop();
            }
        }
        _ => {}
    }
}
