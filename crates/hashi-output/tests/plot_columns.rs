//! What a transit's history plots hold.
//!
//! Issue 14: a transit's plots take an output's own columns only. An output named `sprung`
//! beside a vehicle named `sprung mass` was drawn with the tyre load (`sprung_mass_tyre0_load_n`
//! starts with `sprung_`) on its displacement axes, because plots found columns by the longest
//! matching name prefix.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use hashi_engine::progress::Silent;
use hashi_engine::transit_run::{prepare_bridge, run_transit};
use hashi_input::scenario::parse_scenario;
use hashi_output::plots::{PlotFormat, write_transit_plots};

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

[[outputs]]
name = "sprung"
x_m = 10.0
"#;

/// Goal: the history of output `sprung` holds its dynamic and static deflections, and no
/// series of the vehicle `sprung mass` (its tyre load or DOFs).
#[test]
fn an_output_whose_name_begins_a_vehicle_column_keeps_only_its_own_columns() {
    let texts = history_texts(SCENARIO, "plot-columns", "sprung");
    assert!(texts.iter().any(|t| t == "dynamic") && texts.iter().any(|t| t == "static"), "{texts:?}");
    assert!(texts.iter().all(|t| !t.contains("tyre0") && !t.contains("load")), "{texts:?}");
}

/// The texts of `history_NAME.svg` of the transit of `scenario`, trimmed (plotters writes each
/// on its own lines).
fn history_texts(scenario: &str, folder: &str, name: &str) -> Vec<String> {
    history_texts_and_summary(scenario, folder, name).0
}

fn history_texts_and_summary(
    scenario: &str,
    folder: &str,
    name: &str,
) -> (Vec<String>, hashi_engine::transit_run::TransitSummary) {
    let scenario = parse_scenario(Path::new("scenario.toml"), scenario).expect("scenario");
    let bridge = prepare_bridge(&scenario).expect("bridge");
    let outcome = run_transit(&bridge, &scenario, &mut Silent).expect("transit");
    assert!(outcome.columns.iter().any(|(name, _)| name == "sprung_mass_tyre0_load_n"));
    let directory = Path::new(env!("CARGO_TARGET_TMPDIR")).join(folder);
    write_transit_plots(&outcome.summary, &outcome.histories(), &directory, &[PlotFormat::Svg]).expect("plots");
    let svg = std::fs::read_to_string(directory.join(format!("history_{name}.svg"))).expect("history plot");
    let texts = svg
        .split("<text")
        .skip(1)
        .filter_map(|part| part.split_once('>').and_then(|(_, rest)| rest.split_once("</text>")))
        .map(|(text, _)| text.trim().to_string())
        .collect();
    (texts, outcome.summary)
}

/// Issue 19 item 4: an acceleration history has its running vibration level drawn below it, in
/// the same figure: the exponentially averaged level (τ = 0.63 s) and the 1 s linear level, each
/// with its largest value dashed; that largest value is the summary's `vl_max_db` (the same
/// function over the same record), so the plot and the table cannot disagree. A displacement
/// history has no level panel.
#[test]
fn an_acceleration_history_has_its_running_level_below_it() {
    let scenario =
        SCENARIO.replace("name = \"sprung\"\nx_m = 10.0", "name = \"sprung\"\nx_m = 10.0\nquantity = \"acceleration\"");
    assert_ne!(scenario, SCENARIO);
    let (texts, summary) = history_texts_and_summary(&scenario, "plot-levels", "sprung");
    let output = &summary.outputs["sprung"];
    let (vl_max, mtvv) = (output.vl_max_db.expect("vl_max_db"), output.mtvv_m_per_s2.expect("MTVV"));
    let has = |wanted: &str| texts.iter().any(|t| t.contains(wanted));
    assert!(has("running vibration level (unweighted)"), "{texts:?}");
    assert!(has("exponential, τ = 0.63 s (JIS C 1510)") && has("linear, 1 s (ISO 2631-1)"), "{texts:?}");
    assert!(has(&format!("largest VL {vl_max:.1} dB")), "{vl_max} not in {texts:?}");
    let mtvv_db = hashi_engine::core::signal::vibration_level_db(mtvv);
    assert!(has(&format!("MTVV {mtvv_db:.1} dB")), "{mtvv_db} not in {texts:?}");
    assert!(has("running level (dB re 10⁻⁵ m/s²)"), "{texts:?}");
    // With `[levels]` another time constant and a window: the plot follows the summary (the
    // drawn maxima are the window's, as `vl_max_db` and the MTVV are), not the defaults.
    let windowed = format!("{scenario}\n[levels]\nwindow = {{ from_s = 0.6, to_s = 1.4 }}\ntime_constant_s = 0.125\n");
    let (texts, summary) = history_texts_and_summary(&windowed, "plot-levels-window", "sprung");
    let output = &summary.outputs["sprung"];
    let (vl_max, mtvv) = (output.vl_max_db.expect("vl_max_db"), output.mtvv_m_per_s2.expect("MTVV"));
    let has = |wanted: &str| texts.iter().any(|t| t.contains(wanted));
    assert!(has("exponential, τ = 0.125 s") && !has("JIS C 1510") && has("largest over 0.6 to 1.3"), "{texts:?}");
    assert!(has(&format!("largest VL {vl_max:.1} dB")), "{vl_max} not in {texts:?}");
    let mtvv_db = hashi_engine::core::signal::vibration_level_db(mtvv);
    assert!(has(&format!("MTVV {mtvv_db:.1} dB")), "{mtvv_db} not in {texts:?}");
    let displacement = history_texts(SCENARIO, "plot-levels-displacement", "sprung");
    assert!(displacement.iter().all(|t| !t.contains("running")), "{displacement:?}");
}
