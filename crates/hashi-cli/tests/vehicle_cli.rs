//! End-to-end tests of `hashi vehicle` on the presets, the shipped example and bad input.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::Command;

fn repository_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn hashi(arguments: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hashi")).args(arguments).current_dir(repository_root()).output().unwrap()
}

fn json(arguments: &[&str]) -> serde_json::Value {
    let output = hashi(arguments);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    serde_json::from_slice(&output.stdout).unwrap()
}

fn numbers(value: &serde_json::Value) -> Vec<f64> {
    value.as_array().unwrap().iter().map(|f| f.as_f64().unwrap()).collect()
}

/// Kim (2003) Table 3-1: the example file that writes the two-axle truck out explicitly gives
/// the same frequencies, labels and loads as the preset (to 1e-12), its static wheel loads add
/// up to the gross weight, and the labels name the expected motions.
#[test]
fn kim2003_two_axle_example_file_equals_the_preset() {
    let file = json(&["vehicle", "examples/vehicles/kim2003-two-axle.toml", "--json"]);
    let preset = json(&["vehicle", "--preset", "kim2003-two-axle", "--json"]);
    for key in ["frequencies_hz", "damping_ratios", "static_wheel_loads_n"] {
        let (a, b) = (numbers(&file[key]), numbers(&preset[key]));
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0), "{key}: {x} vs {y}");
        }
    }
    assert_eq!(file["mode_labels"], preset["mode_labels"]);
    let loads = numbers(&file["static_wheel_loads_n"]);
    let gross = file["gross_weight_n"].as_f64().unwrap();
    assert!((loads.iter().sum::<f64>() - gross).abs() < 1e-9 * gross);
    assert!((gross - 16_510.0 * 9.80665).abs() < 1e-9 * gross);
    let labels: Vec<&str> = file["mode_labels"].as_array().unwrap().iter().map(|l| l.as_str().unwrap()).collect();
    assert!(labels.iter().any(|l| l.starts_with("front axle hop")), "{labels:?}");
    assert!(labels.iter().any(|l| l.starts_with("roll")), "{labels:?}");
}

#[test]
fn list_names_every_preset_and_each_preset_runs() {
    let output = hashi(&["vehicle", "--list"]);
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    for name in ["kim2003-two-axle", "kim2003-three-axle", "kim2003-veh-ex", "kim2003-veh-1"] {
        assert!(text.contains(name), "{text}");
    }
    let list = json(&["vehicle", "--list", "--json"]);
    for entry in list.as_array().unwrap() {
        let name = entry["name"].as_str().unwrap();
        let result = json(&["vehicle", "--preset", name, "--json"]);
        assert!(!numbers(&result["frequencies_hz"]).is_empty(), "{name}");
        assert_eq!(result["mode_labels"].as_array().unwrap().len(), numbers(&result["frequencies_hz"]).len());
    }
    let table = hashi(&["vehicle", "--preset", "kim2003-three-axle"]);
    assert!(table.status.success());
    assert!(String::from_utf8_lossy(&table.stdout).contains("rear tandem wind-up"));
}

#[test]
fn bad_vehicle_input_names_file_line_and_field() {
    let directory = std::env::temp_dir().join(format!("hashi-vehicle-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    let source = std::fs::read_to_string(repository_root().join("examples/vehicles/kim2003-two-axle.toml")).unwrap();
    let bad = source.replacen("mass_kg = 650.0", "mass_kg = -650.0", 1);
    let path = directory.join("bad.toml");
    std::fs::write(&path, bad).unwrap();
    let output = hashi(&["vehicle", path.to_str().unwrap()]);
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("bad.toml:") && message.contains("bodies[1].mass_kg"), "{message}");
    let output = hashi(&["vehicle", "--preset", "no-such-truck"]);
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("kim2003-two-axle"));
    let output = hashi(&["vehicle"]);
    assert!(!output.status.success());
    std::fs::remove_dir_all(directory).unwrap();
}
