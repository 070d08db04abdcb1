//! Issue 15, bullet 2: the modal truncation check on every run (`modal_static_ratio` per
//! output, a `ModalTruncation` warning beyond 2 %), the default mode set chosen to pass it, and
//! every default echoed in `summary.json` as the value used.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use hashi_core::analytical::simply_supported_midspan_modal_static_ratio;
use hashi_engine::progress::Silent;
use hashi_engine::transit_run::{MODAL_STATIC_TOLERANCE, RunOutcome, prepare_bridge, run_transit};
use hashi_engine::warning::Warning;
use hashi_input::scenario::parse_scenario;

/// A stiff simply supported 25 m beam (vertical bending 12.0, 48.1, 108 Hz; lateral, axial and
/// torsional modes above 120 Hz) crossed by a sprung mass (3.2 Hz) at 72 km/h; `near_support`
/// is 2.5 m from the left bearing, whose static shape the lowest modes represent poorly.
const STIFF_BEAM: &str = r#"
[bridge.continuous_beam]
spans_m = [25.0]
elements_per_span = 50
supports = [{ kind = "pin" }, { kind = "roller" }]

[bridge.continuous_beam.section]
youngs_modulus_pa = 2.1e11
shear_modulus_pa = 8.1e10
area_m2 = 1.0
second_moment_vertical_m4 = 0.0868
second_moment_lateral_m4 = 10.0
torsion_constant_m4 = 0.01
mass_per_length_kg_per_m = 800.0
rotary_inertia_kg_m2_per_m = 1.0
MODES
[[vehicles]]
name = "sprung"
speed_kmh = 72.0
model = { kind = "sprung_mass", mass_kg = 5000.0, stiffness_n_per_m = 2.0e6, damping_n_s_per_m = 2.0e4 }

[road]
spacing_m = 0.01

[[outputs]]
name = "near_support"
x_m = 2.5

[[outputs]]
name = "near_support_acceleration"
x_m = 2.5
quantity = "acceleration"

[[outputs]]
name = "midspan"
x_m = 12.5

[[outputs]]
name = "left_bearing"
quantity = "reaction"
support = 0
"#;

fn run(source: &str) -> RunOutcome {
    let scenario = parse_scenario(Path::new("scenario.toml"), source).unwrap_or_else(|error| panic!("{error}"));
    let bridge = prepare_bridge(&scenario).unwrap_or_else(|error| panic!("{error}"));
    run_transit(&bridge, &scenario, &mut Silent).unwrap_or_else(|error| panic!("{error}"))
}

fn stiff_beam(modes: &str) -> String {
    STIFF_BEAM.replace("MODES", modes)
}

fn truncation_warnings(outcome: &RunOutcome) -> Vec<(String, f64, usize)> {
    outcome
        .summary
        .warnings
        .iter()
        .filter_map(|warning| match warning {
            Warning::ModalTruncation { output, ratio, modes, .. } => Some((output.clone(), *ratio, *modes)),
            _ => None,
        })
        .collect()
}

/// The issue's case: `[modes] count = 2` keeps the first two bending modes, which give the
/// static deflection 2.5 m from the bearing about 3 % too large (the series
/// Σ sin(kπx/L) sin(kπξ/L)/k⁴ to k = 2 against its sum, the load at the static extreme): the
/// ratio is reported and the warning names the output and `[modes]`. The acceleration at the
/// same point reads the same displacement shape; the mid-span deflection is within 2 % and
/// not warned; the reaction's static part is exact (mode acceleration), so it has no ratio.
#[test]
fn two_modes_miss_the_static_response_near_the_support_and_are_warned() {
    let outcome = run(&stiff_beam("\n[modes]\ncount = 2\n"));
    let summary = &outcome.summary;
    assert_eq!(summary.modes, 2);
    let ratio = summary.outputs["near_support"].modal_static_ratio.unwrap();
    assert!(ratio - 1.0 > 0.025 && ratio - 1.0 < 0.035, "ratio {ratio}");
    assert_eq!(summary.outputs["near_support_acceleration"].modal_static_ratio, Some(ratio));
    let midspan = summary.outputs["midspan"].modal_static_ratio.unwrap();
    assert!((midspan - 1.0).abs() < MODAL_STATIC_TOLERANCE, "midspan {midspan}");
    assert_eq!(summary.outputs["left_bearing"].modal_static_ratio, None);
    let warned = truncation_warnings(&outcome);
    let names: Vec<&str> = warned.iter().map(|(name, _, _)| name.as_str()).collect();
    assert_eq!(names, ["near_support", "near_support_acceleration"]);
    assert_eq!((warned[0].1, warned[0].2), (ratio, 2));
    let message = summary.warnings.iter().find(|w| matches!(w, Warning::ModalTruncation { .. })).unwrap().to_string();
    assert!(message.contains("`near_support`") && message.contains("[modes]"), "{message}");
    // summary.json: the ratio per output (null where not defined) and the modes as given.
    let json = serde_json::to_value(summary).unwrap();
    assert_eq!(json["outputs"]["near_support"]["modal_static_ratio"], serde_json::json!(ratio));
    assert!(json["outputs"]["left_bearing"]["modal_static_ratio"].is_null());
    let modes = &json["settings"]["modes"];
    assert_eq!(modes["selection"], "count");
    assert_eq!(modes["count"], 2);
    assert_eq!(modes["default"], false);
    assert!(modes.get("reason").is_none());
    assert_eq!(json["warnings"][0]["kind"], "modal_truncation");
}

/// Without `[modes]` the same run gets a mode set that passes: 30 Hz keeps one bending mode
/// (ratio 0.977 at 2.5 m), 60 Hz two (1.031), 120 Hz three (within 2 %); the summary echoes
/// the cut-off used and why, and no output is warned.
#[test]
fn the_default_modes_pass_the_check_and_say_why() {
    let outcome = run(&stiff_beam(""));
    let summary = &outcome.summary;
    assert!(summary.modes >= 3, "{} modes", summary.modes);
    for name in ["near_support", "near_support_acceleration", "midspan"] {
        let ratio = summary.outputs[name].modal_static_ratio.unwrap();
        assert!((ratio - 1.0).abs() <= MODAL_STATIC_TOLERANCE, "{name}: {ratio}");
    }
    assert!(truncation_warnings(&outcome).is_empty(), "{:?}", summary.warnings);
    let modes = &summary.settings.modes;
    assert!(modes.default);
    assert_eq!(modes.selection, "up_to_hz");
    assert_eq!(modes.up_to_hz, Some(120.0));
    let reason = modes.reason.as_deref().unwrap();
    assert!(reason.contains("30 Hz") && reason.contains("raised to 60.0000 Hz"), "{reason}");
    assert!(reason.contains("raised to 120.0000 Hz") && reason.contains("`near_support`"), "{reason}");
    let json = serde_json::to_value(summary).unwrap();
    assert_eq!(json["settings"]["modes"]["default"], true);
    assert_eq!(json["settings"]["modes"]["up_to_hz"], 120.0);
}

/// Every default is echoed as the value used: damping 2 % in every mode, the automatic time
/// step, 10 m approach, 0.5 s run-out, standard gravity for the sprung mass; given values are
/// echoed as given and not marked default.
#[test]
fn every_default_is_echoed_with_the_value_used() {
    let defaults = run(&stiff_beam("\n[modes]\ncount = 3\n")).summary;
    let settings = &defaults.settings;
    assert_eq!(settings.damping.kind, "uniform");
    assert_eq!(settings.damping.ratios, [0.02]);
    assert_eq!(settings.damping.mode_ratios, [0.02; 3]);
    assert!(settings.damping.default);
    assert!(settings.time_step_s.default);
    assert_eq!(settings.time_step_s.value, defaults.time_step_s);
    assert!((defaults.time_step_s - 1.0 / (20.0 * defaults.highest_mode_hz)).abs() < 1e-15);
    assert_eq!((settings.approach_m.value, settings.approach_m.default), (10.0, true));
    assert_eq!((settings.run_out_s.value, settings.run_out_s.default), (0.5, true));
    assert_eq!(settings.gravity_m_per_s2["sprung"], 9.80665);

    let given = stiff_beam("\n[modes]\ncount = 3\n[damping]\nuniform = 0.01\n")
        .replace("[road]", "[analysis]\ntime_step_s = 0.0004\napproach_m = 5.0\nrun_out_s = 0.25\n\n[road]");
    let given = run(&given).summary;
    let settings = &given.settings;
    assert_eq!((settings.damping.ratios.clone(), settings.damping.default), (vec![0.01], false));
    assert_eq!((settings.time_step_s.value, settings.time_step_s.default), (0.0004, false));
    assert_eq!((settings.approach_m.value, settings.approach_m.default), (5.0, false));
    assert_eq!((settings.run_out_s.value, settings.run_out_s.default), (0.25, false));
}

/// A simply supported 20 m beam (vertical bending 9.0, 36, 81 Hz; lateral bending at 90 Hz and
/// longitudinal at 202 Hz),
/// a moving force crossing mid-span exactly at step 500: the modal static ratio at mid-span
/// is the Euler-Bernoulli series (96/π⁴) Σ_{k odd ≤ n} 1/k⁴, 0.985534 with one mode and
/// 0.997701 with three (mode 2 has a node at mid-span).
const SIMPLE_BEAM: &str = r#"
[bridge.continuous_beam]
spans_m = [20.0]
elements_per_span = 40
supports = [{ kind = "pin" }, { kind = "roller" }]

[bridge.continuous_beam.section]
youngs_modulus_pa = 2.1e11
shear_modulus_pa = 8.1e10
area_m2 = 1.0
second_moment_vertical_m4 = 0.02
second_moment_lateral_m4 = 2.0
torsion_constant_m4 = 0.01
mass_per_length_kg_per_m = 800.0
rotary_inertia_kg_m2_per_m = 1.0

[modes]
count = COUNT

[[vehicles]]
name = "force"
speed_kmh = 72.0
start_m = 0.0
model = { kind = "moving_force", load_n = 1.0e5 }

[road]
spacing_m = 0.01

[analysis]
time_step_s = 0.001

[[outputs]]
name = "midspan"
x_m = 10.0
"#;

#[test]
fn the_midspan_ratio_is_the_euler_bernoulli_series() {
    for count in [1, 3] {
        let outcome = run(&SIMPLE_BEAM.replace("COUNT", &count.to_string()));
        let ratio = outcome.summary.outputs["midspan"].modal_static_ratio.unwrap();
        let expected = simply_supported_midspan_modal_static_ratio(count);
        assert!((ratio - expected).abs() < 1e-6, "{count} modes: {ratio} against {expected}");
        assert!(truncation_warnings(&outcome).is_empty());
    }
}

/// The default cut-off covers the run's excitation: 30 Hz at least, 1.5 × the vehicle's
/// frequency on a rigid road (a 5 t mass on a 2e9 N/m tyre: 100.66 Hz → 150.99 Hz), the
/// passage of the shortest bump (0.1 m at 72 km/h: 200 Hz) and a 1 m roughness wavelength
/// (20 Hz at 72 km/h, below 30 Hz); each is named in the reason.
#[test]
fn the_default_cut_off_covers_the_vehicle_and_the_bump() {
    let cut_off = |source: &str| {
        let scenario = parse_scenario(Path::new("scenario.toml"), source).unwrap_or_else(|error| panic!("{error}"));
        hashi_engine::transit_run::default_cut_off_hz(&scenario)
    };
    let (hz, reason) = cut_off(&stiff_beam(""));
    assert_eq!(hz, 30.0, "{reason}");
    let stiff_tyre = stiff_beam("").replace("stiffness_n_per_m = 2.0e6", "stiffness_n_per_m = 2.0e9");
    let (hz, reason) = cut_off(&stiff_tyre);
    let expected = 1.5 * (2.0e9_f64 / 5000.0).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((hz - expected).abs() < 1e-9 * expected, "{hz} against {expected}");
    assert!(reason.contains("vehicles' highest frequency"), "{reason}");
    let bump = stiff_tyre.replace(
        "spacing_m = 0.01",
        "spacing_m = 0.01\nbumps = [{ shape = \"half_sine\", start_m = 5.0, height_m = 0.01, length_m = 0.1 }]",
    );
    let (hz, reason) = cut_off(&bump);
    assert!((hz - 200.0).abs() < 1e-9, "{hz}: {reason}");
    assert!(reason.contains("0.1 m bump"), "{reason}");
    let rough =
        stiff_beam("").replace("spacing_m = 0.01", "spacing_m = 0.01\nroughness = { iso_class = \"A\", seed = 1 }");
    assert_eq!(cut_off(&rough).0, 30.0);
    let fast = rough.replace("speed_kmh = 72.0", "speed_kmh = 144.0");
    let (hz, reason) = cut_off(&fast);
    assert!((hz - 40.0).abs() < 1e-9 && reason.contains("roughness"), "{hz}: {reason}");
}
