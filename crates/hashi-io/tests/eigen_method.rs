//! `[modes] method` of a scenario chooses the eigen-solver of `hashi run` (issue 16: it was
//! read but ignored, so every run used the automatic choice).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use hashi_core::eigen::MethodUsed;
use hashi_io::scenario::parse_scenario;
use hashi_io::transit_run::prepare_bridge;

/// A 30 m simply supported beam of 10 elements (59 equations: the automatic choice is dense).
fn scenario(method_line: &str) -> String {
    format!(
        r#"
[bridge.continuous_beam]
spans_m = [30.0]
elements_per_span = 10
supports = [{{ kind = "pin" }}, {{ kind = "roller" }}]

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
count = 6
{method_line}

[[vehicles]]
name = "force"
speed_kmh = 72.0
model = {{ kind = "moving_force", load_n = 1.0e5 }}

[road]
spacing_m = 0.01

[[outputs]]
name = "midspan"
x_m = 15.0
"#
    )
}

/// Goal: the method written is the method used; automatic gives dense on this small model.
/// The two solutions agree (1e-9 relative: both converge to round-off or the 1e-10 Ritz
/// tolerance).
#[test]
fn the_scenario_modes_method_chooses_the_eigen_solver_of_a_run() {
    let used = |line: &str| {
        let scenario = parse_scenario(Path::new("scenario.toml"), &scenario(line)).unwrap();
        prepare_bridge(&scenario).unwrap().modes
    };
    let automatic = used("");
    let lanczos = used(r#"method = "lanczos""#);
    let dense = used(r#"method = "dense""#);
    assert_eq!(automatic.report.method, MethodUsed::Dense);
    assert_eq!(lanczos.report.method, MethodUsed::Lanczos);
    assert_eq!(dense.report.method, MethodUsed::Dense);
    for (a, b) in dense.eigenvalues.iter().zip(&lanczos.eigenvalues) {
        assert!((a - b).abs() <= 1e-9 * a.abs(), "{a} vs {b}");
    }
    let error = parse_scenario(Path::new("scenario.toml"), &scenario(r#"method = "arnoldi""#)).unwrap_err();
    let message = error.to_string();
    assert!(message.contains("scenario.toml:19") && message.contains("expected one of"), "{message}");
}
