//! `[analysis] tyre_contact` in a scenario (issue 15, bullet 9): with the linear contact (the
//! source's model) a run whose tyre goes into tension marks every output and tyre figure as
//! affected, not only a warning line; with `"unilateral"` the tyre leaves the road instead,
//! its load never pulls, and the summary reports its time in the air.
//!
//! Case: a 5 t sprung mass (k = 2 MN/m, c = 20 kN s/m) at 60 km/h over a 0.12 m high, 0.6 m
//! long half-sine bump on a 30 m simply supported beam. Its static deflection is 24.5 mm, far
//! below the bump's height, so the bump throws it (the linear contact pulls it down instead).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::path::Path;

use hashi_engine::progress::Silent;
use hashi_engine::transit_run::{prepare_bridge, run_transit};
use hashi_engine::warning::Warning;
use hashi_input::scenario::{Scenario, parse_scenario};

fn scenario(contact: &str) -> Result<Scenario, hashi_input::InputError> {
    let beam = common::simply_supported_beam(10);
    let text = format!(
        r#"
{beam}

[modes]
count = 6

[[vehicles]]
name = "mass"
speed_kmh = 60.0
model = {{ kind = "sprung_mass", mass_kg = 5000.0, stiffness_n_per_m = 2.0e6, damping_n_s_per_m = 2.0e4 }}

[road]
spacing_m = 0.01
bumps = [{{ shape = "half_sine", start_m = 10.0, height_m = 0.12, length_m = 0.6 }}]

[analysis]
{contact}

[[outputs]]
name = "midspan"
x_m = 15.0
"#
    );
    parse_scenario(Path::new("scenario.toml"), &text)
}

/// Goal: linear contact (the default) in tension marks every figure affected; unilateral
/// contact has no tension, a non-negative tyre load, and a positive time in the air.
#[test]
fn a_tyre_in_tension_marks_the_run_and_a_unilateral_tyre_flies_instead() {
    let run = |contact: &str| {
        let scenario = scenario(contact).unwrap();
        let bridge = prepare_bridge(&scenario).unwrap();
        run_transit(&bridge, &scenario, &mut Silent).unwrap().summary
    };
    let linear = run("");
    assert_eq!(linear.contact.model, "linear");
    assert!(linear.contact.tension && !linear.contact.flight);
    assert!(linear.outputs.values().all(|output| output.affected_by_tension));
    let wheel = &linear.wheels[0];
    assert!(wheel.lift_off_steps > 0 && wheel.min_load_n < 0.0 && wheel.affected_by_tension, "{wheel:?}");
    assert!(
        linear.warnings.iter().any(|warning| matches!(warning, Warning::TyreTension { steps, .. } if *steps > 0)
            && warning.to_string().contains("affected_by_tension")),
        "{:?}",
        linear.warnings
    );

    let unilateral = run(r#"tyre_contact = "unilateral""#);
    assert_eq!(unilateral.contact.model, "unilateral");
    assert!(!unilateral.contact.tension && unilateral.contact.flight);
    assert!(unilateral.outputs.values().all(|output| !output.affected_by_tension));
    let wheel = &unilateral.wheels[0];
    assert_eq!(wheel.lift_off_steps, 0);
    assert!(wheel.min_load_n >= -1e-6 * wheel.static_load_n, "{wheel:?}");
    assert!(wheel.airborne_time_s > 0.0 && wheel.airborne_steps > 0 && wheel.lift_off_events >= 1, "{wheel:?}");
    let value = serde_json::to_value(&unilateral).unwrap();
    assert_eq!(value["contact"]["model"], "unilateral");
    assert!(value["wheels"][0]["airborne_time_s"].as_f64().unwrap() > 0.0);
}

/// Goal: an unknown contact model is a located error naming the line and the valid words.
#[test]
fn an_unknown_contact_model_is_refused_where_it_is_written() {
    let message = scenario(r#"tyre_contact = "glue""#).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(message.contains("scenario.toml:") && message.contains("unilateral"), "{message}");
}
