//! Mesh convergence: the observed order of the frequency error of the simply supported beam.
//!
//! Source: for the cubic Hermite beam with consistent mass the eigenvalue error is O(h⁴) and
//! from above (Rayleigh-Ritz; Strang & Fix, *An Analysis of the Finite Element Method*, 1973,
//! §6.3). With lumped translational mass on a uniform mesh the discrete frequency has a closed
//! form (`analytical::hermite_lumped_simply_supported_frequency_hz`) that is also fourth order.
#![allow(clippy::unwrap_used)]

mod common;

use hashi_core::analytical;
use hashi_core::bridges::BeamSupport;
use hashi_core::eigen::{EigenMethod, EigenOptions, ModeSelection, solve_eigen};
use hashi_core::fem::{MassKind, assemble};

/// Relative error of the first vertical bending frequency (mode 1: I_y < I_z, so it is the
/// lowest mode) with `elements` elements.
fn first_mode_error(elements: usize, mass: MassKind) -> f64 {
    signed_first_mode_error(elements, mass).abs()
}

fn signed_first_mode_error(elements: usize, mass: MassKind) -> f64 {
    let bridge = common::beam_bridge(vec![30.0], elements, vec![BeamSupport::Pin, BeamSupport::Roller], mass);
    let system = assemble(&bridge.build().unwrap().model).unwrap();
    let options =
        EigenOptions { selection: ModeSelection::Lowest(1), method: EigenMethod::Dense, ..Default::default() };
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).unwrap();
    let section = common::section();
    let exact = analytical::beam_frequency_hz(
        std::f64::consts::PI,
        30.0,
        section.youngs_modulus * section.second_moment_y,
        800.0,
    );
    (solution.frequencies_hz()[0] - exact) / exact
}

fn observed_rates(mass: MassKind) -> Vec<f64> {
    let errors: Vec<f64> = [2, 4, 8, 16].iter().map(|n| first_mode_error(*n, mass)).collect();
    errors.windows(2).map(|pair| (pair[0] / pair[1]).log2()).collect()
}

/// Goal: observed rate 4 for consistent mass. Parameters: 2, 4, 8, 16 elements over 30 m
/// (errors stay far above round-off). Tolerance ±0.15 on the rate: the asymptotic range starts
/// at a few elements per half-wave; the measured rates are printed.
#[test]
fn strang_fix_consistent_mass_converges_at_fourth_order() {
    let rates = observed_rates(MassKind::Consistent);
    println!("consistent-mass rates {rates:?}");
    // Rayleigh-Ritz: consistent-mass frequencies are upper bounds.
    assert!(signed_first_mode_error(8, MassKind::Consistent) > 0.0);
    assert!((rates[2] - 4.0).abs() < 0.15, "{rates:?}");
    assert!((rates[1] - 4.0).abs() < 0.3, "{rates:?}");
}

/// Goal: with lumped mass the frequencies equal the discrete closed form to round-off (1e-9)
/// on every mesh, and the observed rate is 4 (same meshes and tolerance as above).
#[test]
fn lumped_mass_matches_the_discrete_dispersion_relation_and_converges_at_fourth_order() {
    let section = common::section();
    for elements in [2, 4, 8, 16] {
        let bridge =
            common::beam_bridge(vec![30.0], elements, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Lumped);
        let system = assemble(&bridge.build().unwrap().model).unwrap();
        let options =
            EigenOptions { selection: ModeSelection::Lowest(1), method: EigenMethod::Dense, ..Default::default() };
        let computed =
            solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).unwrap().frequencies_hz()[0];
        let discrete = analytical::hermite_lumped_simply_supported_frequency_hz(
            1,
            30.0,
            elements,
            section.youngs_modulus * section.second_moment_y,
            800.0,
        );
        assert!((computed - discrete).abs() < 1e-9 * discrete, "{elements} elements: {computed} vs {discrete}");
    }
    let rates = observed_rates(MassKind::Lumped);
    println!("lumped-mass rates {rates:?}");
    assert!((rates[2] - 4.0).abs() < 0.15, "{rates:?}");
}
