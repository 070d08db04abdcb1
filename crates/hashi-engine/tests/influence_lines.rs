//! Influence lines of a two-span continuous beam against the closed form (force method,
//! Timoshenko & Young, *Theory of Structures*, §§ 2.5 and 8.1; Ghali, Neville & Brown,
//! *Structural Analysis*, ch. 12), as `hashi influence` computes them (issue 20, item 2).
//!
//! ```text
//!              unit load at a (moved along the axis, y = 0)
//!                    │
//!   ▲────────────────▼────────────△────────────────────────────△
//!   0      x = 5 m (deflection,   10 m (middle reaction)       20 m
//!           sagging moment)
//! ```
//!
//! Goal: the engine's influence lines (the exact static solutions of the DIF's static
//! counterparts, read through the deck's Hermite interpolation) equal the Euler-Bernoulli
//! closed forms of `hashi_core::analytical::influence`.
//! Parameters: spans 10 + 10 m, E = 2.1e11 Pa, I = 0.02 m⁴ (EI = 4.2e9 N m²), 20 elements per
//! span (nodes every 0.5 m), pin-roller-roller, unit load every 0.25 m (on nodes and between
//! them).
//! Tolerance: the cubic Hermite beam element is exact for an Euler-Bernoulli beam under point
//! loads (its nodal values are those of the exact solution, and the deflection between loads is
//! cubic), so the only error is the sparse factorisation's round-off: 1e-8 of the line's largest
//! value (the issue's "to 1e-8"). Axial and shear deformation do not enter a vertical load on a
//! straight beam's axis.

use hashi_engine::influence::influence_lines;
use hashi_engine::transit_run::prepare_bridge;
use hashi_input::scenario::parse_scenario;

use hashi_core::analytical::influence::TwoSpanBeam;

const SCENARIO: &str = r#"
[bridge.continuous_beam]
spans_m = [10.0, 10.0]
elements_per_span = 20
supports = [{ kind = "pin" }, { kind = "roller" }, { kind = "roller" }]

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
name = "load"
speed_kmh = 36.0
model = { kind = "moving_force", load_n = 1.0 }

[road]
spacing_m = 0.05

[[outputs]]
name = "first_span"
x_m = 5.0

[[outputs]]
name = "pier"
quantity = "reaction"
support = 1
direction = "vertical"

[[outputs]]
name = "first_span_moment"
quantity = "bending_moment"
x_m = 5.0

[[outputs]]
name = "first_span_acceleration"
x_m = 5.0
quantity = "acceleration"
"#;

#[test]
fn two_span_continuous_beam_influence_lines_equal_the_closed_form() {
    let scenario = parse_scenario(std::path::Path::new("influence.toml"), SCENARIO).unwrap_or_else(|e| panic!("{e}"));
    let bridge = prepare_bridge(&scenario).unwrap_or_else(|e| panic!("{e}"));
    let beam = TwoSpanBeam { first_span: 10.0, second_span: 10.0, ei: 2.1e11 * 0.02 };
    // Hashi's conventions: displacement up positive (the closed form's deflection is downward),
    // reaction upward positive, moment sagging positive.
    let cases: [(&str, &dyn Fn(f64) -> f64); 3] = [
        ("first_span", &|a| -beam.deflection(a, 5.0)),
        ("pier", &|a| beam.middle_reaction(a)),
        ("first_span_moment", &|a| beam.moment(a, 5.0)),
    ];
    for (output, expected) in cases {
        let lines = influence_lines(&bridge, &scenario, output, 0.25).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(lines.x_m.len(), 81, "{output}");
        assert_eq!(lines.tracks.len(), 1, "{output}: one track, the axis");
        let values = &lines.tracks[0].values;
        let largest = lines.x_m.iter().map(|a| expected(*a).abs()).fold(0.0, f64::max);
        for (a, value) in lines.x_m.iter().zip(values) {
            let error = (value - expected(*a)).abs();
            assert!(error <= 1e-8 * largest, "{output} at a = {a} m: {value} against {} ({error:e})", expected(*a));
        }
    }
    // Müller-Breslau: the pier's line is 1 at the pier and 0 at the ends; the moment's line has
    // its kink (the peak) under the section.
    let pier = influence_lines(&bridge, &scenario, "pier", 0.25).unwrap_or_else(|e| panic!("{e}"));
    assert!((pier.tracks[0].values[40] - 1.0).abs() < 1e-8);
    assert!(pier.tracks[0].values[0].abs() < 1e-8 && pier.tracks[0].values[80].abs() < 1e-8);
    // An acceleration has no static response, so no influence line; an unknown name is refused.
    let error = influence_lines(&bridge, &scenario, "first_span_acceleration", 0.25)
        .expect_err("an acceleration has no line")
        .to_string();
    assert!(error.contains("no static response"), "{error}");
    let error = influence_lines(&bridge, &scenario, "nowhere", 0.25).expect_err("no such output").to_string();
    assert!(error.contains("no output `nowhere`") && error.contains("first_span"), "{error}");
}
