//! `hashi modes --threads N`: the eigen-analysis's worker threads, and its promise that the
//! modes do not depend on them (issue 16: studies split across machines must agree bit for bit).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::Command;

fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Goal: one thread and two threads print the same modes to the last digit of the JSON
/// (serde writes the shortest text that reads back to the same bits, so equal text is equal
/// bits). Model: the 25 m beam of 4,000 elements (23,999 equations: twelve row chunks and two
/// operator pieces per block), its lowest 24 modes by Lanczos.
#[test]
fn modes_are_the_same_bits_on_one_and_two_threads() {
    let model = repository().join("python/models/beam-25m-4000-elements.toml");
    let run = |threads: &str| {
        let output = Command::new(env!("CARGO_BIN_EXE_hashi"))
            .args(["modes", model.to_str().unwrap(), "--json", "--count", "24", "--method", "lanczos", "--threads"])
            .arg(threads)
            .output()
            .expect("hashi runs");
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        let value: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON");
        value["frequencies_hz"].to_string()
    };
    let one = run("1");
    assert!(one.len() > 100, "{one}");
    assert_eq!(one, run("2"));
}

/// Goal: `hashi run --threads 1` and `--threads 2` give the same transit, bit for bit (the
/// summary's outputs and modes as serde's shortest round-trip text). Scenario: the 25 m beam of
/// 4,000 elements, its lowest 24 modes by Lanczos (so the eigen-analysis runs its parallel
/// kernels), a moving force of 100 kN at 20 m/s.
#[test]
fn a_transit_is_the_same_bits_on_one_and_two_threads() {
    let model = std::fs::read_to_string(repository().join("python/models/beam-25m-4000-elements.toml")).unwrap();
    let scenario = model.replace("count = 200", "count = 24\nmethod = \"lanczos\"")
        + "\n[[vehicles]]\nname = \"force\"\nspeed_kmh = 72.0\nstart_m = 0.0\n\
           model = { kind = \"moving_force\", load_n = 1.0e5 }\n\n\
           [[outputs]]\nname = \"midspan\"\nx_m = 12.5\n";
    let folder = std::env::temp_dir().join(format!("hashi-run-threads-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let path = folder.join("beam.toml");
    std::fs::write(&path, scenario).unwrap();
    let run = |threads: &str| {
        let output = Command::new(env!("CARGO_BIN_EXE_hashi"))
            .args(["run", path.to_str().unwrap(), "--json", "--no-plots", "--threads", threads, "--out"])
            .arg(folder.join(format!("out-{threads}")))
            .output()
            .expect("hashi runs");
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        let value: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON");
        (value["outputs"].to_string(), value["modes"].to_string())
    };
    let one = run("1");
    assert!(one.0.contains("midspan") && one.0.len() > 100, "{one:?}");
    assert_eq!(one, run("2"));
    std::fs::remove_dir_all(folder).unwrap();
}
