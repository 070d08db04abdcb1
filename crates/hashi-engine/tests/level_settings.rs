//! `[levels]` (issue 18 item 1): the window every acceleration level is read over, the meters'
//! time constants and the frequency-weighted levels beside the unweighted ones.
//!
//! ```text
//!        sprung mass, 72 km/h (20 m/s), 10 m approach
//!             ▄
//!   ══════════o═══════════════════════════════  road
//!             |<── 10 m ──>o=================o  20 m simply supported beam
//!                         /_\               _o_
//!   vehicle on the bridge: front tyre at x = 0 at t = 0.5 s, leaves x = 20 m at t = 1.5 s
//! ```
//!
//! Checked against the core meter (`hashi_core::signal::running_levels`) applied to the run's
//! own acceleration history, and the window against the kinematics (20 m/s over 10 m and
//! 30 m): the engine must read the levels over the named window, not the whole record.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use hashi_engine::core::signal::{FrequencyWeighting, LevelOptions, LevelWindow, root_mean_square, running_levels};
use hashi_engine::progress::Silent;
use hashi_engine::transit_run::{RunOutcome, prepare_bridge, run_transit};
use hashi_input::scenario::parse_scenario;

const SCENARIO: &str = r#"
[bridge.continuous_beam]
spans_m = [20.0]
elements_per_span = 10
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
count = 4

[[vehicles]]
name = "sprung mass"
speed_kmh = 72.0
model = { kind = "sprung_mass", mass_kg = 5000.0, stiffness_n_per_m = 2.0e6, damping_n_s_per_m = 2.0e4 }

[road]
spacing_m = 0.01
roughness = { iso_class = "B", seed = 3, tracks = "identical" }

[analysis]
time_step_s = 0.001
approach_m = 10.0
run_out_s = 1.0

[[outputs]]
name = "mid"
x_m = 10.0
quantity = "acceleration"
"#;

fn run(levels: &str) -> RunOutcome {
    let text = format!("{SCENARIO}\n{levels}");
    let scenario = parse_scenario(Path::new("levels.toml"), &text).expect("scenario");
    let bridge = prepare_bridge(&scenario).expect("bridge");
    run_transit(&bridge, &scenario, &mut Silent).expect("transit")
}

fn acceleration(outcome: &RunOutcome) -> &[f64] {
    &outcome.columns.iter().find(|(name, _)| name == "mid").expect("mid column").1
}

/// Without `[levels]` the levels are the whole record's, unweighted, and no weighted levels are
/// written (so `summary.json` is what it was before the table existed).
#[test]
fn by_default_levels_cover_the_whole_record_unweighted() {
    let outcome = run("");
    let output = &outcome.summary.outputs["mid"];
    let history = acceleration(&outcome);
    assert_eq!(output.rms, Some(root_mean_square(history)));
    let meter = running_levels(history, 1000.0, &LevelOptions::default()).unwrap();
    assert_eq!(output.vl_max_db, Some(meter.vl_max_db));
    let window = output.level_window.unwrap();
    assert_eq!((window.from_s, window.time_constant_s, window.integration_s), (0.0, 0.63, 1.0));
    assert!(output.weighted_levels.is_empty());
    let json = serde_json::to_string(&outcome.summary).unwrap();
    assert!(!json.contains("weighted_levels"));
}

/// `window = "vehicle_on_bridge"`: from the tyre reaching the bridge (10 m at 20 m/s: 0.5 s) to
/// its leaving (30 m: 1.5 s), within a time step; the RMS is that of those samples of the
/// history and the running level the core meter's over that window (the meter running from
/// t = 0).
#[test]
fn the_vehicle_on_bridge_window_follows_the_vehicle() {
    let outcome = run("[levels]\nwindow = \"vehicle_on_bridge\"\n");
    let output = &outcome.summary.outputs["mid"];
    let window = output.level_window.unwrap();
    assert!((window.from_s - 0.5).abs() <= 0.001 + 1e-12, "from {}", window.from_s);
    assert!((window.to_s - 1.5).abs() <= 0.001 + 1e-12, "to {}", window.to_s);
    let history = acceleration(&outcome);
    let (first, last) = ((window.from_s * 1000.0).round() as usize, (window.to_s * 1000.0).round() as usize);
    assert_eq!(output.rms, Some(root_mean_square(&history[first..=last])));
    let options = LevelOptions {
        window: LevelWindow::Between { from_s: window.from_s, to_s: window.to_s },
        ..Default::default()
    };
    let meter = running_levels(history, 1000.0, &options).unwrap();
    assert_eq!((output.mtvv_m_per_s2, output.vl_max_db), (Some(meter.mtvv), Some(meter.vl_max_db)));
    // The whole record's RMS, with the quiet approach and run-out, is lower.
    let whole = run("");
    assert!(whole.summary.outputs["mid"].rms.unwrap() < output.rms.unwrap());
}

/// An interval, other meter constants and the Wk, Wd and JIS vertical weightings: each figure is the core
/// meter's on the run's history with the same options.
#[test]
fn an_interval_other_constants_and_weightings() {
    let outcome =
        run("[levels]\nwindow = { from_s = 0.6, to_s = 1.4 }\ntime_constant_s = 0.125\nintegration_s = 0.5\n\
         weightings = [\"wk\", \"wd\", \"jis_vertical\"]\n");
    let output = &outcome.summary.outputs["mid"];
    let history = acceleration(&outcome);
    let window = output.level_window.unwrap();
    assert_eq!((window.from_s, window.to_s, window.time_constant_s, window.integration_s), (0.6, 1.4, 0.125, 0.5));
    let options = |weighting| LevelOptions {
        weighting,
        time_constant_s: 0.125,
        integration_s: 0.5,
        window: LevelWindow::Between { from_s: 0.6, to_s: 1.4 },
    };
    let unweighted = running_levels(history, 1000.0, &options(FrequencyWeighting::None)).unwrap();
    assert_eq!(output.vl_max_db, Some(unweighted.vl_max_db));
    assert_eq!(output.rms, Some(unweighted.rms));
    for (name, weighting) in [
        ("wk", FrequencyWeighting::Wk),
        ("wd", FrequencyWeighting::Wd),
        ("jis_vertical", FrequencyWeighting::JisVertical),
    ] {
        let meter = running_levels(history, 1000.0, &options(weighting)).unwrap();
        let record = output.weighted_levels[name];
        assert_eq!(
            (record.rms_m_per_s2, record.vl_db, record.mtvv_m_per_s2, record.vl_max_db),
            (meter.rms, meter.vl_db, meter.mtvv, meter.vl_max_db),
            "{name}"
        );
        // A weighting that attenuates changes the figure (the test would pass a copy otherwise).
        assert_ne!(record.rms_m_per_s2, unweighted.rms, "{name}");
    }
}

/// Bad `[levels]` values are refused with the field named.
#[test]
fn bad_levels_are_refused_naming_the_field() {
    let refused = |levels: &str| {
        let text = format!("{SCENARIO}\n[levels]\n{levels}\n");
        parse_scenario(Path::new("levels.toml"), &text).unwrap_err().to_string()
    };
    assert!(refused("window = \"bridge\"").contains("levels.window"));
    assert!(refused("window = { from_s = 2.0, to_s = 1.0 }").contains("levels.window.to_s"));
    assert!(refused("time_constant_s = 0.0").contains("levels.time_constant_s"));
    assert!(refused("weightings = [\"wx\"]").contains("levels.weightings[0]"));
    assert!(refused("weightings = [\"wk\", \"wk\"]").contains("given twice"));
    assert!(refused("weightings = [\"none\"]").contains("levels.weightings[0]"));
    assert!(refused("windows = \"whole\"").contains("windows"));
}
