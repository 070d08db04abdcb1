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
