//! `hashi run` without `--json` prints aligned tables (issue 14), not JSON lines.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::Command;

/// Goal: the outputs table has the columns output, quantity, unit, ..., DIF, impact factor and
/// a row per output with its unit; the tyres table a row per tyre with its static load; no line
/// is a JSON object. Scenario: examples/teaching-sprung-mass-beam.toml (static mid-span
/// deflection −6.567 mm by Roark, printed with four significant digits).
#[test]
fn run_prints_aligned_tables_of_outputs_and_tyres() {
    let repository = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::env::temp_dir().join(format!("hashi-run-table-{}", std::process::id()));
    let output = Command::new(env!("CARGO_BIN_EXE_hashi"))
        .arg("run")
        .arg(repository.join("examples/teaching-sprung-mass-beam.toml"))
        .arg("--out")
        .arg(&out)
        .arg("--no-plots")
        .output()
        .expect("hashi runs");
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let stdout = String::from_utf8(output.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    let header = lines.iter().find(|line| line.starts_with("output ")).expect("an outputs table");
    for column in ["quantity", "unit", "static", "dynamic", "DIF", "impact factor"] {
        assert!(header.contains(column), "{header}");
    }
    let midspan = lines.iter().find(|line| line.starts_with("midspan ")).expect("a midspan row");
    let cells: Vec<&str> = midspan.split_whitespace().collect();
    assert_eq!(&cells[1..3], ["displacement", "m"], "{midspan}");
    assert!(cells.contains(&"-0.006567"), "{midspan}");
    let tyres = lines.iter().position(|line| line.starts_with("tyre ")).expect("a tyres table");
    assert!(lines[tyres].contains("static load N") && lines[tyres + 1].starts_with("sprung mass tyre"), "{stdout}");
    assert!(lines.iter().all(|line| !line.trim_start().starts_with('{')), "{stdout}");
    std::fs::remove_dir_all(&out).ok();
}
