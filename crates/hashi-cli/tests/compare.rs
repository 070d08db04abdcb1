//! End-to-end tests of `hashi compare`: a case of a comparison is the scenario it stands for,
//! run alone; cases share an eigen-analysis exactly when their bridges are equal; the VRL
//! table follows from the cases' RMS values; bad comparison files are located.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn repository_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn hashi(arguments: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hashi")).args(arguments).current_dir(repository_root()).output().unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let directory = std::env::temp_dir().join(format!("hashi-compare-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).unwrap();
    directory
}

fn teaching_example() -> PathBuf {
    repository_root().join("examples/teaching-sprung-mass-beam.toml").canonicalize().unwrap()
}

fn comparison_text(scenario: &Path) -> String {
    format!(
        r#"title = "stiffness and speed"
scenario = "{}"
columns = ["midspan.impact_factor", "midspan_acceleration.rms"]

[[axes]]
name = "stiffness"
levels = [
    {{ label = "as built" }},
    {{ label = "stiffer", set = {{ "bridge.continuous_beam.section.second_moment_vertical_m4" = 0.04 }} }},
]

[[axes]]
name = "speed"
target = "vehicles[0].speed_kmh"
values = [36, 72]

[[reductions]]
axis = "stiffness"
reference = "as built"

[[spectrum_charts]]
output = "midspan_acceleration"
kind = "octave"
"#,
        scenario.display()
    )
}

/// Goal: the "stiffer, 36" case of a 2 x 2 comparison gives the same impact factor and RMS
/// acceleration as `hashi run` of the scenario file edited by hand (I doubled, 36 km/h);
/// the two stiffnesses make two eigen-analyses for four cases; each VRL is
/// −20 log10(rms_stiffer / rms_as_built) of the matching cases; every case has its folder with
/// its scenario. Tolerance 1e-12 relative: the same computation, through JSON text.
#[test]
fn a_comparison_case_is_its_scenario_run_alone() {
    let directory = scratch("case");
    let file = directory.join("comparison.toml");
    std::fs::write(&file, comparison_text(&teaching_example())).unwrap();
    let out = directory.join("out");
    let output = hashi(&["compare", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--json"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(summary["kind"], "comparison");
    assert_eq!(summary["schema_version"], hashi_engine::compare::COMPARISON_SCHEMA_VERSION);
    assert!(summary["units"].as_object().is_some_and(|units| !units.is_empty()), "{}", summary["units"]);
    assert_eq!(summary["bridges"].as_u64(), Some(2));
    let cases = summary["cases"].as_array().unwrap();
    let names: Vec<&str> = cases.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["as built, 36", "as built, 72", "stiffer, 36", "stiffer, 72"]);

    let text = std::fs::read_to_string(teaching_example()).unwrap();
    assert!(text.contains("second_moment_vertical_m4 = 0.02\n") && text.contains("speed_kmh = 72.0\n"));
    let edited = text
        .replace("second_moment_vertical_m4 = 0.02\n", "second_moment_vertical_m4 = 0.04\n")
        .replace("speed_kmh = 72.0\n", "speed_kmh = 36.0\n");
    let alone = directory.join("stiffer-36.toml");
    std::fs::write(&alone, edited).unwrap();
    let run_out = directory.join("alone");
    let output = hashi(&["run", alone.to_str().unwrap(), "--out", run_out.to_str().unwrap(), "--json", "--no-plots"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let run: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    let case = &cases[2]["values"];
    let impact = run["outputs"]["midspan"]["impact_factor"].as_f64().unwrap();
    let rms = run["outputs"]["midspan_acceleration"]["rms"].as_f64().unwrap();
    assert!(close(case["midspan.impact_factor"].as_f64().unwrap(), impact), "{case} vs {impact}");
    assert!(close(case["midspan_acceleration.rms"].as_f64().unwrap(), rms), "{case} vs {rms}");
    // The speed changes the answer (the comparison is not comparing one case with itself).
    assert!(!close(cases[3]["values"]["midspan_acceleration.rms"].as_f64().unwrap(), rms));

    let reduction = &summary["reductions"][0];
    assert_eq!(reduction["outputs"], serde_json::json!(["midspan_acceleration"]));
    for (row, (with, without)) in reduction["rows"].as_array().unwrap().iter().zip([(2, 0), (3, 1)]) {
        assert_eq!(row["case"], cases[with]["name"]);
        assert_eq!(row["reference_case"], cases[without]["name"]);
        let value = |c: usize| cases[c]["values"]["midspan_acceleration.rms"].as_f64().unwrap();
        let expected = -20.0 * (value(with) / value(without)).log10();
        let vrl = row["vrl_db"]["midspan_acceleration"].as_f64().unwrap();
        assert!((vrl - expected).abs() <= 1e-12 * expected.abs().max(1.0), "{vrl} vs {expected}");
    }
    for case in cases {
        let folder = out.join(case["folder"].as_str().unwrap());
        assert!(folder.join("summary.json").is_file() && folder.join("inputs/scenario.toml").is_file(), "{folder:?}");
    }
    for plot in ["vrl_stiffness_rms", "octave_midspan_acceleration"] {
        assert!(out.join("plots").join(format!("{plot}.png")).is_file(), "{plot}");
    }
    let csv = std::fs::read_to_string(out.join("cases.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5);
    assert!(csv.starts_with("case,name,stiffness,speed,"));
    let markdown = std::fs::read_to_string(out.join("comparison.md")).unwrap();
    assert!(markdown.contains("| stiffer, 36 |"), "{markdown}");
    // The report shows the cases' table with their values and the VRL table.
    let output = hashi(&["report", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("<table id=\"summary-table\">") && html.contains("<table id=\"reduction-0\">"));
    let exact = format!("data-value=\"{}\"", cases[2]["values"]["midspan_acceleration.rms"]);
    assert!(html.contains("<th scope=\"row\">stiffer, 36</th>") && html.contains(&exact), "{exact}");
    let _ = std::fs::remove_dir_all(&directory);
}

/// Goal: mistakes in a comparison file are reported with the file and the field, before any
/// transit runs: an unknown output in a column, a level that sets a field through a number,
/// a reduction on an unknown axis, a level value the scenario refuses.
#[test]
fn bad_comparison_files_are_located() {
    let directory = scratch("bad");
    let base = comparison_text(&teaching_example());
    let cases = [
        (
            base.replace("\"midspan.impact_factor\"", "\"nowhere.impact_factor\""),
            "columns[0]",
            "no case has an output `nowhere`",
        ),
        (
            base.replace("\"bridge.continuous_beam.section.second_moment_vertical_m4\"", "\"title.deeper\""),
            "axes[0]",
            "not a table",
        ),
        (base.replace("axis = \"stiffness\"", "axis = \"colour\""), "reductions[0].axis", "no axis `colour`"),
        (base.replace("values = [36, 72]", "values = [36, -72]"), "case `as built, -72`", ""),
        (
            base.replace("output = \"midspan_acceleration\"", "output = \"midspan\""),
            "spectrum_charts[0].output",
            "not an acceleration output",
        ),
    ];
    for (index, (text, field, message)) in cases.iter().enumerate() {
        let file = directory.join(format!("bad-{index}.toml"));
        std::fs::write(&file, text).unwrap();
        let output = hashi(&["compare", file.to_str().unwrap(), "--out", directory.join("out").to_str().unwrap()]);
        assert!(!output.status.success());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(&format!("bad-{index}.toml")), "{stderr}");
        assert!(stderr.contains(field) && stderr.contains(message), "{field} / {message}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    let _ = std::fs::remove_dir_all(&directory);
}
