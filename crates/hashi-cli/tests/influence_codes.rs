//! `hashi influence --code` end to end: the chapter-4 example's design effects printed as JSON
//! and written (`design_loads_NAME.json` with `schema_version` and `units`,
//! `influence_surface_NAME.csv`), and arguments refused.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::Command;

fn repository_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn hashi(arguments: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hashi")).args(arguments).current_dir(repository_root()).output().unwrap()
}

/// AASHTO LRFD 3.6.1: the example's HL-93 design mid-span moment is the hand value stated in
/// the example (two lanes of 1.33 truck + lane load: 11,496.802 kN m, to 1e-9 relative: the
/// finite-element line is exact to round-off); the files hold the same report and the
/// surface's grid (405 stations along, 77 rows across at 0.1 m over 7.6 m).
#[test]
fn the_chapter_4_example_writes_its_design_effects() {
    let out = std::env::temp_dir().join(format!("hashi-influence-codes-{}", std::process::id()));
    let output = hashi(&[
        "influence",
        "examples/kim2003-ch4-design-loads.toml",
        "--output",
        "midspan_moment",
        "--code",
        "hl93",
        "--code",
        "jshb",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(json["schema_version"].as_u64(), Some(1));
    assert_eq!(json["units"]["effect"].as_str(), Some("N m"));
    assert_eq!(json["codes"][0]["code"].as_str(), Some("hl93"));
    assert_eq!(json["codes"][1]["code"].as_str(), Some("jshb"));
    let design = json["codes"][0]["maximum"]["with_allowance"].as_f64().unwrap();
    assert!((design - 11_496_802.0).abs() < 1e-9 * 11_496_802.0, "{design}");
    assert!(json["transit"].is_null(), "no --transit");
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("design_loads_midspan_moment.json")).unwrap()).unwrap();
    assert_eq!(written, json);
    let surface = std::fs::read_to_string(out.join("influence_surface_midspan_moment.csv")).unwrap();
    assert_eq!(surface.lines().count(), 1 + 405, "header and one row per station");
    assert_eq!(surface.lines().next().unwrap().split(',').count(), 1 + 77);
    std::fs::remove_dir_all(out).unwrap();
}

/// `--transit` needs `--code`; an unknown code is refused, naming the known ones.
#[test]
fn bad_arguments_are_refused() {
    let base = ["influence", "examples/kim2003-ch4-design-loads.toml", "--output", "midspan_moment"];
    let output = hashi(&[&base[..], &["--transit"]].concat());
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("--code"), "{}", String::from_utf8_lossy(&output.stderr));
    let output = hashi(&[&base[..], &["--code", "bs5400"]].concat());
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("hl93"), "{}", String::from_utf8_lossy(&output.stderr));
}
