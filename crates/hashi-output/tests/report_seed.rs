//! The seed `hashi report` shows (issue 14, engine layer: "the report reads the road seed from
//! typed data, not by parsing the copied scenario's TOML text"): a run's is its summary's
//! `road_seed`, a comparison's its cases' (`road_seed` of each case), and a summary of the
//! layout before `road_seed` (version 1) is refused rather than shown without a seed.
//!
//! The summaries are real ones, computed for the test: a sprung mass over a 20 m beam on an
//! ISO 8608 class B road (seed 5), and a comparison of three roads (seed 5, seed 2, smooth).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;

use hashi_engine::progress::Silent;
use hashi_engine::transit_run::{Recording, RunError, prepare_bridge_observed, run_transit_recorded};
use hashi_output::report::{ReportError, render_report};
use serde_json::Value;

const SCENARIO: &str = r#"
title = "seeded"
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
roughness = { iso_class = "B", seed = 5, tracks = "identical" }
[analysis]
time_step_s = 0.005
run_out_s = 0.1
[[outputs]]
name = "midspan"
x_m = 10.0
"#;

const COMPARISON: &str = r#"
title = "three roads"
scenario = "scenario.toml"
columns = ["midspan.impact_factor", "dlc.truck"]
[[axes]]
name = "road"
levels = [
    { label = "seed 5" },
    { label = "seed 2", set = { "road.roughness.seed" = 2 } },
    { label = "smooth", remove = ["road.roughness"] },
]
"#;

/// A folder of its own for this process and `name`.
fn folder(name: &str) -> PathBuf {
    let directory = std::env::temp_dir().join(format!("hashi-report-seed-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    directory
}

/// The report of a folder holding only `summary`.
fn render(name: &str, summary: &Value) -> Result<String, ReportError> {
    let directory = folder(name);
    std::fs::write(directory.join("summary.json"), summary.to_string()).unwrap();
    render_report(&directory)
}

/// The text of the report's seed.
fn seed(html: &str) -> &str {
    let start = html.find("<span id=\"seed\">").expect("the report shows a seed") + "<span id=\"seed\">".len();
    &html[start..start + html[start..].find("</span>").unwrap()]
}

// Source: issue 14 (engine layer), the report's seed from typed data.
// Goal: a run on a random road records its seed in summary.json (`road_seed` = 5, the
// scenario's `road.roughness.seed`) and the report shows it; the same summary without a seed
// shows none; a summary of layout version 1 (before `road_seed`) is refused naming
// `schema_version`, not shown as if it had no random road.
// Parameters: the 20 m beam of SCENARIO, class B road, seed 5.
// Tolerance: exact (text).
#[test]
fn issue_14_a_run_report_shows_its_summary_road_seed() {
    let directory = folder("run-inputs");
    let scenario_path = directory.join("scenario.toml");
    std::fs::write(&scenario_path, SCENARIO).unwrap();
    let scenario = hashi_engine::input::scenario::load_scenario(&scenario_path).unwrap();
    let bridge = prepare_bridge_observed(&scenario, &mut Silent).unwrap();
    let run = run_transit_recorded(&bridge, &scenario, Recording::Outputs, &mut Silent).unwrap().summary;
    assert_eq!(run.road_seed, Some(5));
    let mut summary = serde_json::to_value(&run).unwrap();
    assert_eq!(summary["road_seed"], 5);
    assert_eq!(seed(&render("run", &summary).unwrap()), "5");

    summary["road_seed"] = Value::Null;
    assert_eq!(seed(&render("run-smooth", &summary).unwrap()), "none (no random road in the scenario)");

    summary.as_object_mut().unwrap().remove("road_seed");
    summary["schema_version"] = serde_json::json!(1);
    let message = render("run-version-1", &summary).expect_err("a version 1 summary is refused").to_string();
    assert!(message.contains("field `schema_version`: layout version 1; this Hashi reads version 2"), "{message}");
}

// Source: issue 14 (engine layer), the report's seed from typed data.
// Goal: each case of a comparison records its road's seed (5 as the base scenario, 2 as set by
// its level, none with the roughness removed), and the report of cases with different seeds
// names each case's; cases that share one seed show it alone.
// Parameters: the comparison COMPARISON over SCENARIO (three cases).
// Tolerance: exact (text).
#[test]
fn issue_14_a_comparison_report_shows_its_cases_road_seeds() {
    let directory = folder("comparison-inputs");
    std::fs::write(directory.join("scenario.toml"), SCENARIO).unwrap();
    std::fs::write(directory.join("comparison.toml"), COMPARISON).unwrap();
    let comparison = hashi_engine::compare::load_comparison(&directory.join("comparison.toml")).unwrap();
    let cases = comparison
        .run_cases(&|_| 1, &mut Silent, &|_, _, _| Ok::<(), RunError>(()))
        .unwrap_or_else(|error| panic!("{error}"));
    let transits: Vec<_> = cases.into_iter().map(|(summary, _)| summary).collect();
    let seeds: Vec<Option<u64>> = transits.iter().map(|summary| summary.road_seed).collect();
    assert_eq!(seeds, [Some(5), Some(2), None]);
    let summary = comparison.summarize(&transits, false);
    let case_seeds: Vec<Option<u64>> = summary.cases.iter().map(|case| case.road_seed).collect();
    assert_eq!(case_seeds, seeds);
    let mut summary = serde_json::to_value(&summary).unwrap();
    assert_eq!(seed(&render("comparison", &summary).unwrap()), "by case: seed 5 5; seed 2 2; smooth none");

    // Cases that share a seed (here: made to, in the summary) show it once.
    for case in summary["cases"].as_array_mut().unwrap() {
        case["road_seed"] = serde_json::json!(5);
    }
    assert_eq!(seed(&render("comparison-shared", &summary).unwrap()), "5");
}
