//! `hashi influence --code` in the engine: code live loads on the influence surface of a
//! finite-element model (issue 20, item 3).

use hashi_core::analytical::live_loads::{hl93_simple_span_midspan_moments, lm1_simple_span_midspan_moments};
use hashi_engine::influence::{DesignCodeChoice, design_loads};
use hashi_engine::transit_run::{OutputSummary, prepare_bridge};
use hashi_input::scenario::parse_scenario;

mod common;

/// A simply supported beam of `span` m (elements of 0.5 m, the section of
/// `common::simple_span`) with mid-span moment and deflection outputs and `design_loads`
/// appended.
fn scenario(span: f64, design_loads: &str) -> String {
    let half = 0.5 * span;
    format!(
        r#"{bridge}
[modes]
count = 4

[[vehicles]]
name = "load"
speed_kmh = 36.0
model = {{ kind = "moving_force", load_n = 1.0 }}

[[outputs]]
name = "midspan_moment"
quantity = "bending_moment"
x_m = {half}

[[outputs]]
name = "midspan"
x_m = {half}
{design_loads}
"#,
        bridge = common::simple_span(span, (2.0 * span).round() as usize),
    )
}

fn relative(value: f64, expected: f64) -> f64 {
    (value - expected).abs() / expected.abs()
}

/// AASHTO LRFD 3.6.1.2-3.6.1.3: the HL-93 maximum mid-span moment of a simple span computed on
/// the finite-element model's influence surface (the exact static solution by reciprocity, read
/// through the beam's section forces) against the hand calculation of
/// `analytical::live_loads`; EN 1991-2 LM1 on one notional lane likewise.
///
/// ```text
///   carriageway y = -1.8 … 1.8 m (one 3.6 m design lane; one 3 m notional lane + 0.6 m remaining)
///   ▲━━━━━━━━━━━━━━━━━━━━━━━━━━━△   moment at L/2, elements of 0.5 m, stations every 0.1 m
/// ```
///
/// Goal: the engine's surface (lines at every 0.1 m across, the beam's moment independent of y)
/// and the core's search reproduce the hand values; `[design_loads]` sets the one-lane multiple
/// presence factor to 1.
/// Parameters: spans 10, 20 and 40 m; E I = 4.2e9 N m² (it does not enter a moment of a
/// statically determinate beam).
/// Tolerance: 1e-9 relative. The beam element gives the exact moment influence line (the
/// section force by reciprocity is exact for point loads, linear in the load's position
/// between nodes), mid-span is a station, and the search is exact on the sampled line: only the
/// factorisation's round-off remains (of the order of 1e-13 here).
#[test]
fn aashto_lrfd_hl93_and_lm1_on_a_finite_element_simple_span_equal_the_hand_calculation() {
    for span in [10.0, 20.0, 40.0] {
        let text =
            scenario(span, "[design_loads]\ncarriageway_y_m = [-1.8, 1.8]\nhl93 = { multiple_presence = [1.0] }\n");
        let scenario = parse_scenario(std::path::Path::new("beam.toml"), &text).unwrap_or_else(|e| panic!("{e}"));
        let bridge = prepare_bridge(&scenario).unwrap_or_else(|e| panic!("{e}"));
        let outcome = design_loads(
            &bridge,
            &scenario,
            "midspan_moment",
            0.1,
            &[DesignCodeChoice::Hl93, DesignCodeChoice::Lm1],
            None,
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let (truck, tandem, lane) = hl93_simple_span_midspan_moments(span);
        let hl93 = &outcome.report.codes[0];
        assert!(relative(hl93.maximum.static_effect, truck.max(tandem) + lane) < 1e-9, "L = {span}: {hl93:?}");
        assert!(relative(hl93.maximum.with_allowance, 1.33 * truck.max(tandem) + lane) < 1e-9);
        assert_eq!(hl93.allowance.dif_equivalent, Some(1.33));
        // LM1: one 3 m lane and 0.6 m of remaining area at 2.5 kN/m².
        let (ts, udl) = lm1_simple_span_midspan_moments(span, 300.0e3, 9.0e3, 3.0);
        let remaining = 2.5e3 * 0.6 * span * span / 8.0;
        let lm1 = &outcome.report.codes[1];
        assert!(relative(lm1.maximum.static_effect, ts + udl + remaining) < 1e-9, "L = {span}: {lm1:?}");
        assert_eq!(lm1.allowance.kind, "included");
        assert_eq!(outcome.report.units["effect"], "N m");
    }
}

/// The ratios beside a transit: the dynamic extremes over the design effects, per sense; the
/// deflection's design minimum is the sagging (downward, negative) one.
#[test]
fn transit_extremes_stand_beside_the_design_effects() {
    let text = scenario(20.0, "[design_loads]\ncarriageway_y_m = [-1.8, 1.8]\n");
    let scenario = parse_scenario(std::path::Path::new("beam.toml"), &text).unwrap_or_else(|e| panic!("{e}"));
    let bridge = prepare_bridge(&scenario).unwrap_or_else(|e| panic!("{e}"));
    let transit = OutputSummary { max_dynamic: 1.0e-4, min_dynamic: -2.0e-3, dif: Some(1.1), ..Default::default() };
    let outcome = design_loads(&bridge, &scenario, "midspan", 0.1, &[DesignCodeChoice::Jshb], Some(&transit))
        .unwrap_or_else(|e| panic!("{e}"));
    let jshb = &outcome.report.codes[0];
    assert!(jshb.minimum.static_effect < 0.0 && jshb.maximum.static_effect == 0.0, "{jshb:?}");
    let ratio = jshb.minimum.dynamic_over_static.unwrap_or_else(|| panic!("a ratio"));
    assert!(relative(ratio, -2.0e-3 / jshb.minimum.static_effect) < 1e-15);
    assert_eq!(jshb.maximum.dynamic_over_static, None, "no design maximum to compare with");
    // JSHB on a steel span of 20 m: i = 20 / 70.
    assert!(relative(jshb.allowance.value.unwrap_or(0.0), 20.0 / 70.0) < 1e-15);
    assert_eq!(outcome.report.transit.map(|t| t.dif), Some(Some(1.1)));
}

/// Bad `[design_loads]` values are refused with the file, line and field.
#[test]
fn bad_design_loads_are_located() {
    for (table, field) in [
        ("[design_loads]\ncarriageway_y_m = [3.0, 1.0]\n", "design_loads.carriageway_y_m"),
        ("[design_loads]\ncarriageway_y_m = [-12.0, 1.0]\n", "design_loads.carriageway_y_m"),
        ("[design_loads]\nlateral_step_m = 0.0\n", "design_loads.lateral_step_m"),
        ("[design_loads]\nhl93 = { multiple_presence = [1.2, -1.0] }\n", "design_loads.hl93.multiple_presence[1]"),
        ("[design_loads]\nlm1 = { alpha_udl = [] }\n", "design_loads.lm1.alpha_udl"),
    ] {
        let text = scenario(20.0, table);
        let error = parse_scenario(std::path::Path::new("beam.toml"), &text).expect_err("refused");
        assert_eq!(error.field.as_deref(), Some(field), "{error}");
        assert!(error.line.is_some(), "{error}");
    }
    let text = scenario(20.0, "[design_loads]\nlm1 = { alpha = 1.0 }\n");
    let error = parse_scenario(std::path::Path::new("beam.toml"), &text).expect_err("unknown key");
    assert!(error.to_string().contains("alpha") && error.line.is_some(), "{error}");
}
