//! Study fingerprints (issue 15, bullet 7): `hashi mcs --resume` refuses rows written with
//! other inputs, naming the file that changed, including a file the scenario references (here
//! a vehicle file); and it accepts a `samples.csv` rewritten with CRLF line endings or with a
//! trailing blank line.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCENARIO: &str = r#"
title = "test: sprung mass on a rough road with a bump"
[bridge.continuous_beam]
spans_m = [30.0]
elements_per_span = 20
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
up_to_hz = 40.0
[damping]
uniform = 0.02
[[vehicles]]
name = "truck"
speed_kmh = 72.0
start_m = -2.0
model = { kind = "file", path = "truck.toml" }
[road]
spacing_m = 0.05
roughness = { iso_class = "B", seed = 1, tracks = "identical" }
bumps = [{ shape = "half_sine", start_m = 10.0, height_m = 0.02, length_m = 1.0 }]
[analysis]
time_step_s = 0.002
run_out_s = 0.2
[[outputs]]
name = "midspan"
x_m = 15.0
[[outputs]]
name = "quarter"
x_m = 7.5
[[outputs]]
name = "entrance_bearing"
quantity = "reaction"
support = 0
"#;

const STUDY: &str = r#"
title = "test study"
scenario = "scenario.toml"
samples = 3
seed = 42
[[variables]]
name = "speed_kmh"
target = "vehicles[0].speed_kmh"
distribution = { kind = "uniform", lower = 60.0, upper = 80.0 }
[[variants]]
name = "random"
[assessment]
span_m = 30.0
codes = ["aashto"]
"#;

fn scratch(name: &str) -> PathBuf {
    let directory = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study-inputs").join(name);
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).unwrap();
    std::fs::write(directory.join("scenario.toml"), SCENARIO).unwrap();
    std::fs::write(directory.join("study.toml"), STUDY).unwrap();
    let vehicle = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/vehicles/kim2003-two-axle.toml");
    std::fs::copy(vehicle, directory.join("truck.toml")).unwrap();
    directory
}

fn hashi(arguments: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hashi")).args(arguments).output().unwrap()
}

fn run_ok(arguments: &[&str]) -> Output {
    let output = hashi(arguments);
    assert!(output.status.success(), "hashi {arguments:?} failed:\n{}", String::from_utf8_lossy(&output.stderr));
    output
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The study file and the scenario are unchanged; only the vehicle file the scenario names is
/// (a heavier body). The rows already written were computed with the old truck, so --resume is
/// refused, naming the vehicle file; --overwrite starts afresh with the new one.
#[test]
fn resume_refuses_rows_written_before_a_referenced_vehicle_file_changed() {
    let directory = scratch("vehicle-changed");
    let (study, out) = (directory.join("study.toml"), directory.join("out"));
    run_ok(&["mcs", text(&study), "--out", text(&out), "--threads", "1", "--no-plots"]);
    let truck = directory.join("truck.toml");
    let edited = std::fs::read_to_string(&truck).unwrap().replacen("mass_kg = 14790.0", "mass_kg = 16000.0", 1);
    assert_ne!(edited, std::fs::read_to_string(&truck).unwrap());
    std::fs::write(&truck, edited).unwrap();
    let samples = std::fs::read_to_string(out.join("samples.csv")).unwrap();

    let output = hashi(&["mcs", text(&study), "--out", text(&out), "--threads", "1", "--no-plots", "--resume"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "resumed rows of another truck");
    assert!(stderr.contains(&format!("{} (vehicles[0].model.path) changed since", truck.display())), "{stderr}");
    assert!(stderr.contains("--overwrite"), "{stderr}");
    assert_eq!(std::fs::read_to_string(out.join("samples.csv")).unwrap(), samples, "the rows were touched");

    run_ok(&["mcs", text(&study), "--out", text(&out), "--threads", "1", "--no-plots", "--overwrite"]);
    assert_ne!(std::fs::read_to_string(out.join("samples.csv")).unwrap(), samples, "the heavier truck changed nothing");
    // With the inputs unchanged since, --resume accepts the folder again.
    run_ok(&["mcs", text(&study), "--out", text(&out), "--threads", "1", "--no-plots", "--resume"]);
}

/// A finished study's samples.csv cut to its header and first row, rewritten with CRLF line
/// endings and a trailing blank line (as an editor on another platform may save it), resumes
/// to the same bytes as the study run at once.
#[test]
fn resume_accepts_crlf_line_endings_and_a_trailing_blank_line() {
    let directory = scratch("crlf");
    let (study, whole, out) = (directory.join("study.toml"), directory.join("whole"), directory.join("out"));
    run_ok(&["mcs", text(&study), "--out", text(&whole), "--threads", "1", "--no-plots"]);
    let expected = std::fs::read_to_string(whole.join("samples.csv")).unwrap();
    run_ok(&["mcs", text(&study), "--out", text(&out), "--threads", "1", "--no-plots"]);
    let kept: Vec<&str> = expected.lines().take(2).collect();
    for (name, damaged) in [
        ("crlf", kept.join("\r\n") + "\r\n"),
        ("blank line", kept.join("\n") + "\n\n"),
        ("crlf and blank line", kept.join("\r\n") + "\r\n\r\n"),
    ] {
        std::fs::write(out.join("samples.csv"), &damaged).unwrap();
        run_ok(&["mcs", text(&study), "--out", text(&out), "--threads", "1", "--no-plots", "--resume"]);
        assert_eq!(std::fs::read_to_string(out.join("samples.csv")).unwrap(), expected, "{name}");
    }
}
