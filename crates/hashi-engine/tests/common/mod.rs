//! Fixtures shared by the engine's test binaries (each binary uses some of them).
#![allow(dead_code)]

/// The `[bridge]` tables of a 30 m simply supported steel beam (pin and roller) of `elements`
/// elements: E = 2.1e11 Pa, G = 8.1e10 Pa, A = 0.1 m², I_vertical = 0.02 m⁴,
/// I_lateral = 0.05 m⁴, J = 0.01 m⁴, 800 kg/m, rotary inertia 120 kg m²/m. A scenario adds
/// `[modes]`, vehicles, road and outputs after it.
pub fn simply_supported_beam(elements: usize) -> String {
    simple_span(30.0, elements)
}

/// The `[bridge]` tables of the beam of [`simply_supported_beam`] with a span of `span_m` (m).
pub fn simple_span(span_m: f64, elements: usize) -> String {
    format!(
        r#"
[bridge.continuous_beam]
spans_m = [{span_m}]
elements_per_span = {elements}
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
"#
    )
}
