//! Shared helpers of the integration tests.
#![allow(dead_code, clippy::unwrap_used)]

use hashi_core::bridges::{BeamSupport, ContinuousBeam};
use hashi_core::fem::{BeamSection, MassKind};

/// A steel-like section: E = 2.1e11 Pa, G = 8.1e10 Pa, A = 0.1 m², I_y = 0.02 m⁴, I_z = 0.05 m⁴,
/// J = 0.01 m⁴, m = 800 kg/m, rotary inertia 120 kg m²/m.
pub fn section() -> BeamSection {
    BeamSection {
        youngs_modulus: 2.1e11,
        shear_modulus: 8.1e10,
        area: 0.1,
        second_moment_y: 0.02,
        second_moment_z: 0.05,
        torsion_constant: 0.01,
        mass_per_length: 800.0,
        rotary_inertia_per_length: 120.0,
    }
}

pub fn beam_bridge(
    spans: Vec<f64>,
    elements_per_span: usize,
    supports: Vec<BeamSupport>,
    mass: MassKind,
) -> ContinuousBeam {
    ContinuousBeam { spans, section: section(), elements_per_span, supports, mass }
}

/// Relative difference |a − b| / |b|.
pub fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
