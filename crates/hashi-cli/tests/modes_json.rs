//! `hashi modes --json` (issue 14): the object carries its layout version (`schema_version`, as
//! `summary.json` does) and the unit of every figure it prints.
//!
//! Goal: a program reading the JSON can tell the layout and the unit of each number without
//! reading Hashi's source. Parameters: the chapter-4 girder beam example (10 modes by default,
//! Rayleigh damping, so `damping_ratios` is printed) and the same model Guyan-reduced onto the
//! vertical DOFs (so `guyan_reduction` is printed). No tolerance: the checks are on keys and
//! unit strings.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::Command;

use hashi_engine::modes::{MODES_SCHEMA_VERSION, MODES_UNITS};
use serde_json::Value;

fn modes_json(extra: &[&str]) -> Value {
    let mut arguments = vec!["modes", "examples/kim2003-ch4-girder-beam.toml", "--json"];
    arguments.extend_from_slice(extra);
    let output = Command::new(env!("CARGO_BIN_EXE_hashi"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .args(&arguments)
        .output()
        .expect("hashi runs");
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    serde_json::from_slice(&output.stdout).expect("one JSON object")
}

/// The keys holding numbers that are counts of things (no unit), by name.
const COUNTS: [&str; 6] =
    ["schema_version", "equations", "count", "eigenvalues_below_shift", "computed_below_shift", "master_equations"];

/// Every key under `value` (at any depth, outside `units`) whose value is a number or a list of
/// numbers.
fn numeric_keys(value: &Value, found: &mut Vec<String>) {
    let Value::Object(map) = value else { return };
    for (key, entry) in map {
        if key == "units" {
            continue;
        }
        let numeric = match entry {
            Value::Number(_) => true,
            Value::Array(items) => !items.is_empty() && items.iter().all(Value::is_number),
            _ => false,
        };
        if numeric {
            found.push(key.clone());
        }
        numeric_keys(entry, found);
    }
}

#[test]
fn modes_json_carries_its_schema_version_and_the_unit_of_every_figure() {
    for extra in [&[][..], &["--reduce", "vertical"][..]] {
        let json = modes_json(extra);
        assert_eq!(json["schema_version"].as_u64(), Some(u64::from(MODES_SCHEMA_VERSION)), "{extra:?}");
        let units = json["units"].as_object().expect("a `units` object");
        let expected: serde_json::Map<String, Value> =
            MODES_UNITS.iter().map(|(key, unit)| (key.to_string(), Value::from(*unit))).collect();
        assert_eq!(units, &expected);
        assert_eq!(units["frequencies_hz"], "Hz");
        assert_eq!(units["shift_rad2_per_s2"], "rad²/s²");
        let mut keys = Vec::new();
        numeric_keys(&json, &mut keys);
        for key in ["frequencies_hz", "damping_ratios", "shift_rad2_per_s2", "max_relative_residual"] {
            assert!(keys.iter().any(|k| k == key), "{extra:?}: no figure `{key}` in {json}");
        }
        if !extra.is_empty() {
            assert!(keys.iter().any(|k| k == "master_equations"), "{json}");
        }
        for key in &keys {
            assert!(
                units.contains_key(key) || COUNTS.contains(&key.as_str()),
                "{extra:?}: `{key}` is printed without a unit (units: {units:?})"
            );
        }
    }
}
