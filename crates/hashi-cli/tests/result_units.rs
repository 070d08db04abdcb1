//! The units of every column of a result CSV are in the folder's `summary.json` (issue 14:
//! every result file says its units; CSV headers keep their names and a sidecar gives the
//! units): a run's `history_units` for `histories.csv`, a ride's `units` and `history_units`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

/// The header of a CSV file (its names hold no comma).
fn header(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().next().unwrap().split(',').map(str::to_string).collect()
}

/// Goal: `history_units` names exactly the columns of `histories.csv` of the three-axle
/// example, each with its SI unit: time in s, displacements and their static counterparts in
/// m, the acceleration in m/s², the reaction's parts in N, the bending moment's in N m, tyre
/// loads in N, the truck's bounce DOFs in m (m/s² for their accelerations) and its pitch and
/// roll DOFs in rad (rad/s²).
#[test]
fn every_history_column_of_a_run_has_its_unit() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::env::temp_dir().join(format!("hashi-run-units-{}", std::process::id()));
    let output = Command::new(env!("CARGO_BIN_EXE_hashi"))
        .args(["run", "examples/kim2003-ch4-three-axle-transit.toml", "--no-plots", "--out"])
        .arg(&out)
        .current_dir(&root)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let units = summary["history_units"].as_object().unwrap();
    let mut columns = header(&out.join("histories.csv"));
    let mut named: Vec<String> = units.keys().cloned().collect();
    columns.sort();
    named.sort();
    assert_eq!(named, columns, "history_units names exactly the columns");
    let unit = |column: &str| units[column].as_str().unwrap();
    assert_eq!(unit("time_s"), "s");
    assert_eq!((unit("midspan"), unit("midspan_static"), unit("midspan_acceleration")), ("m", "m", "m/s²"));
    for part in ["", "_static", "_quasi_static", "_inertia"] {
        assert_eq!(unit(&format!("entrance_bearing{part}")), "N");
    }
    assert_eq!((unit("midspan_moment"), unit("midspan_moment_static")), ("N m", "N m"));
    for column in units.keys().filter(|column| column.starts_with("truck_")) {
        let expected = match (column.ends_with("_load_n"), column.contains("bounce") || column.contains("hop")) {
            (true, _) => "N",
            (false, true) if column.ends_with("_acceleration") => "m/s²",
            (false, true) => "m",
            (false, false) if column.ends_with("_acceleration") => "rad/s²",
            (false, false) => "rad",
        };
        assert_eq!(unit(column), expected, "{column}");
    }
    assert!(units.keys().any(|column| column.contains("pitch")), "{units:?}");
    let _ = std::fs::remove_dir_all(&out);
}

const RIDE: &str = r#"
title = "two-axle truck over a bump"
vehicle = { kind = "preset", name = "kim2003-two-axle" }
speeds_kmh = [40.0]
distance_m = 20.0
time_step_s = 0.002

[road]
spacing_m = 0.05
bumps = [{ shape = "half_sine", start_m = 5.0, height_m = 0.02, length_m = 1.0, track = "all" }]
"#;

/// Goal: `summary.json` has `schema_version` 1, a unit for every figure of a run and wheel
/// (loads in N, the speed in km/h, the DLC dimensionless), and `history_units` names every
/// column of the histories CSV (time in s, position in m, each tyre's load in N), no more.
#[test]
fn a_ride_summary_has_its_schema_version_and_units() {
    let directory = std::env::temp_dir().join(format!("hashi-ride-units-{}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    let (ride, out) = (directory.join("ride.toml"), directory.join("out"));
    std::fs::write(&ride, RIDE).unwrap();
    let output =
        Command::new(env!("CARGO_BIN_EXE_hashi")).arg("ride").arg(&ride).arg("--out").arg(&out).output().unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["schema_version"], 1);
    let units = &summary["units"];
    assert_eq!(
        (units["speed_kmh"].as_str(), units["static_load_n"].as_str(), units["dlc"].as_str()),
        (Some("km/h"), Some("N"), Some("-"))
    );
    // Every field of a run and of a wheel has its unit.
    let run = summary["runs"][0].as_object().unwrap();
    let wheel = summary["runs"][0]["wheels"][0].as_object().unwrap();
    for field in run.keys().chain(wheel.keys()).filter(|key| !matches!(key.as_str(), "wheels" | "tyre")) {
        assert!(units[field].is_string(), "no unit for `{field}`: {units}");
    }
    let histories = std::fs::read_dir(&out)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .find(|path| path.file_name().unwrap().to_string_lossy().starts_with("histories_"))
        .expect("a histories file");
    let text = std::fs::read_to_string(&histories).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let history_units = summary["history_units"].as_object().unwrap();
    let mut named: Vec<&str> = history_units.keys().map(String::as_str).collect();
    let mut columns = header.clone();
    named.sort_unstable();
    columns.sort_unstable();
    assert_eq!(named, columns, "history_units names exactly the columns");
    assert_eq!((history_units["time_s"].as_str(), history_units["x_m"].as_str()), (Some("s"), Some("m")));
    for tyre in &header[2..] {
        assert_eq!(history_units[*tyre], "N", "{tyre}");
    }
    let _ = std::fs::remove_dir_all(&directory);
}
