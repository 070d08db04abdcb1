//! Tests of the eigen-solvers: residuals, M-orthonormality, Lanczos against dense, the
//! Sylvester count, repeated eigenvalues, massless DOFs, and spring-supported rigid modes.
#![allow(clippy::unwrap_used)]

mod common;

use common::relative;
use hashi_core::bridges::BeamSupport;
use hashi_core::eigen::{EigenMethod, EigenOptions, ModeSelection, count_below, relative_residuals, solve_eigen};
use hashi_core::fem::{AssembledSystem, MassKind, assemble};

fn system(spans: Vec<f64>, elements: usize, supports: Vec<BeamSupport>, mass: MassKind) -> AssembledSystem {
    assemble(&common::beam_bridge(spans, elements, supports, mass).build().unwrap().model).unwrap()
}

fn options(selection: ModeSelection, method: EigenMethod) -> EigenOptions {
    EigenOptions { selection, method, ..Default::default() }
}

/// Goal: on the same model (two spans, 60 elements each, 718 equations), 40 Lanczos modes
/// equal the dense ones; residuals and M-orthonormality are small; the Sylvester count at the
/// shift above the 40th mode is 40.
/// Tolerance: eigenvalues 1e-10 relative (Lanczos tolerance 1e-10 on θ gives ~1e-10 on λ);
/// residual 1e-7 and orthonormality 1e-10 (relative residual ‖Kφ−λMφ‖/‖Kφ‖ scales with the
/// condition of K, ~1e10 here, times the Ritz tolerance).
#[test]
fn lanczos_matches_dense_with_residual_orthonormality_and_sturm_count() {
    let system = system(
        vec![25.0, 35.0],
        60,
        vec![BeamSupport::Pin, BeamSupport::Roller, BeamSupport::Roller],
        MassKind::Consistent,
    );
    let dense = solve_eigen(
        system.stiffness.as_ref(),
        system.mass.as_ref(),
        &options(ModeSelection::Lowest(40), EigenMethod::Dense),
    )
    .unwrap();
    let lanczos = solve_eigen(
        system.stiffness.as_ref(),
        system.mass.as_ref(),
        &options(ModeSelection::Lowest(40), EigenMethod::Lanczos),
    )
    .unwrap();
    for (a, b) in dense.eigenvalues.iter().zip(&lanczos.eigenvalues) {
        assert!(relative(*b, *a) < 1e-10, "{a} vs {b}");
    }
    for solution in [&dense, &lanczos] {
        assert!(solution.report.max_relative_residual < 1e-7, "{:?}", solution.report);
        assert!(solution.report.max_orthonormality_error < 1e-10, "{:?}", solution.report);
        assert_eq!(solution.report.sturm.count_below, 40);
        assert_eq!(solution.report.sturm.computed_below, 40);
        assert!(solution.report.sturm.shift > solution.eigenvalues[39]);
    }
    // The inertia count itself: 0 below a negative shift, 40 between modes 40 and 41.
    assert_eq!(count_below(system.stiffness.as_ref(), system.mass.as_ref(), -1.0).unwrap(), 0);
    let between = 0.5 * (dense.eigenvalues[39] + lanczos.report.sturm.shift.max(dense.eigenvalues[39]));
    assert_eq!(count_below(system.stiffness.as_ref(), system.mass.as_ref(), between).unwrap(), 40);
}

/// Goal: "all modes up to F Hz" returns exactly the modes below F, the same as the lowest N.
#[test]
fn up_to_frequency_returns_exactly_the_modes_below_the_cut() {
    let system = system(vec![30.0], 80, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Consistent);
    let up_to = solve_eigen(
        system.stiffness.as_ref(),
        system.mass.as_ref(),
        &options(ModeSelection::UpToFrequency(50.0), EigenMethod::Lanczos),
    )
    .unwrap();
    let frequencies = up_to.frequencies_hz();
    assert!(frequencies.iter().all(|f| *f < 50.0));
    let lowest = solve_eigen(
        system.stiffness.as_ref(),
        system.mass.as_ref(),
        &options(ModeSelection::Lowest(up_to.count() + 1), EigenMethod::Dense),
    )
    .unwrap();
    assert!(lowest.frequencies_hz()[up_to.count()] >= 50.0);
    assert_eq!(up_to.report.sturm.count_below, up_to.count());
}

/// Goal: a repeated eigenvalue (a square section, I_y = I_z, pinned in both planes) appears
/// twice with two M-orthogonal shapes, in both solvers, including a pair that straddles the
/// requested count (the Sturm shift must then sit above the pair).
/// Tolerance: the pair agrees to 1e-9 relative (round-off), orthonormality 1e-10.
#[test]
fn repeated_eigenvalues_of_a_symmetric_section_are_both_found() {
    let mut bridge =
        common::beam_bridge(vec![20.0], 60, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Consistent);
    bridge.section.second_moment_z = bridge.section.second_moment_y;
    let system = assemble(&bridge.build().unwrap().model).unwrap();
    for method in [EigenMethod::Dense, EigenMethod::Lanczos] {
        for count in [4, 5] {
            let solution = solve_eigen(
                system.stiffness.as_ref(),
                system.mass.as_ref(),
                &options(ModeSelection::Lowest(count), method),
            )
            .unwrap();
            let f = solution.frequencies_hz();
            assert!(relative(f[1], f[0]) < 1e-9, "{method:?}: {f:?}");
            assert!(relative(f[3], f[2]) < 1e-9, "{method:?}: {f:?}");
            assert!(solution.report.max_orthonormality_error < 1e-10);
        }
    }
}

/// Goal: lumped mass without bending rotary inertia (a singular M) is handled: the massless
/// directions are discarded, and the frequencies agree with the consistent-mass ones within
/// the lumped discretisation error (0.1 % at 100 elements for the first mode).
#[test]
fn lumped_mass_with_massless_rotations_gives_finite_modes_only() {
    let lumped = system(vec![30.0], 100, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Lumped);
    let consistent = system(vec![30.0], 100, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Consistent);
    for method in [EigenMethod::Dense, EigenMethod::Lanczos] {
        let a =
            solve_eigen(lumped.stiffness.as_ref(), lumped.mass.as_ref(), &options(ModeSelection::Lowest(6), method))
                .unwrap();
        let b = solve_eigen(
            consistent.stiffness.as_ref(),
            consistent.mass.as_ref(),
            &options(ModeSelection::Lowest(6), method),
        )
        .unwrap();
        assert!(relative(a.frequencies_hz()[0], b.frequencies_hz()[0]) < 1e-3);
        assert!(a.report.max_orthonormality_error < 1e-10);
    }
}

/// Goal: a beam on elastomeric bearings (six springs to ground at each end) has its soft
/// rigid-body modes on the springs as the lowest modes; both solvers agree and the Sylvester
/// count holds. Parameters: 20 m beam, bearing springs 4.5e5 N/m horizontal, 1.5e9 N/m
/// vertical (the order of the source's Table 5-2), rotational springs 1e3 N m/rad.
/// Tolerance: eigenvalues agree to 1e-8 relative. Springs of 1e3 N m/rad next to 1.5e9 N/m
/// make K − σM badly conditioned (~1e14); the backward error of either factorisation,
/// eps ‖A‖, then moves eigenvalues by up to ~eps × condition × θ/θ_max (measured 1.1e-9 at the
/// third mode), so 1e-9 would test round-off, not the solvers.
#[test]
fn spring_supported_rigid_modes_are_found_by_both_solvers() {
    let springs = BeamSupport::Elastomeric { stiffness: [4.5e5, 6.4e5, 1.5e9, 1e3, 1e3, 1e3] };
    let system = system(vec![20.0], 40, vec![springs, springs], MassKind::Consistent);
    let dense = solve_eigen(
        system.stiffness.as_ref(),
        system.mass.as_ref(),
        &options(ModeSelection::Lowest(8), EigenMethod::Dense),
    )
    .unwrap();
    let lanczos = solve_eigen(
        system.stiffness.as_ref(),
        system.mass.as_ref(),
        &options(ModeSelection::Lowest(8), EigenMethod::Lanczos),
    )
    .unwrap();
    // Longitudinal sliding on two springs: ω² = 2 k_x / (m L) for a rigid beam; the beam's
    // axial flexibility lowers it by a relative amount of order k_x L / (12 E A) ≈ 3.6e-5.
    let sliding = (2.0 * 4.5e5_f64 / (800.0 * 20.0)).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        dense.frequencies_hz().iter().any(|f| relative(*f, sliding) < 1e-4),
        "{:?} vs {sliding}",
        dense.frequencies_hz()
    );
    for (a, b) in dense.eigenvalues.iter().zip(&lanczos.eigenvalues) {
        assert!(relative(*b, *a) < 1e-8, "{a} vs {b}: {:?} {:?}", dense.report, lanczos.report);
    }
}

/// Invariant: a count that cuts a cluster of equal eigenvalues. Three equal 10 m spans with
/// twist fixed at every support have each torsion mode three times over (the spans twist
/// independently). Asking for the lowest N modes where N ends inside such a triple must not be
/// reported as a missed mode: the Sylvester check then counts every mode below the cluster
/// (found by the 2026-12 transit benchmark, where 200 modes of a three-span beam cut a triple).
/// Goal: both solvers succeed for every N that cuts the first torsion triple, return modes equal
/// to the dense reference (1e-8 relative), and the check's shift lies below the cluster.
#[test]
fn a_count_that_cuts_a_cluster_of_equal_eigenvalues_is_checked_below_the_cluster() {
    let system = system(
        vec![10.0, 10.0, 10.0],
        20,
        vec![BeamSupport::Pin, BeamSupport::Roller, BeamSupport::Roller, BeamSupport::Roller],
        MassKind::Consistent,
    );
    let all = solve_eigen(
        system.stiffness.as_ref(),
        system.mass.as_ref(),
        &options(ModeSelection::Lowest(60), EigenMethod::Dense),
    )
    .unwrap();
    let eigenvalues = &all.eigenvalues;
    let first = (0..eigenvalues.len() - 2)
        .find(|&i| relative(eigenvalues[i + 2], eigenvalues[i]) < 1e-9)
        .expect("the three-span beam has a triple eigenvalue");
    for method in [EigenMethod::Dense, EigenMethod::Lanczos] {
        for count in [first + 1, first + 2] {
            let solution = solve_eigen(
                system.stiffness.as_ref(),
                system.mass.as_ref(),
                &options(ModeSelection::Lowest(count), method),
            )
            .unwrap_or_else(|error| panic!("{method:?}, {count} modes: {error}"));
            assert_eq!(solution.count(), count);
            for (computed, reference) in solution.eigenvalues.iter().zip(eigenvalues) {
                assert!(relative(*computed, *reference) < 1e-8);
            }
            let check = &solution.report.sturm;
            assert!(check.shift < eigenvalues[first] && check.count_below == first, "{check:?}");
        }
    }
}

/// Guyan (1965) reduction, against Blevins' closed form: the 30 m simply supported test beam
/// (60 consistent-mass elements) condensed onto the vertical translations uz of its 59 free
/// axis nodes (rotations, lateral, axial and torsional DOFs are slaves). Goals: the reduced
/// model's first three frequencies are Rayleigh-Ritz upper bounds of the full FE ones, and are
/// within 1e-3 of ω_n = (nπ/L)² √(EI/m) (the condensed rotary and rotational inertia is small
/// for these long waves). Tolerance 1e-5: about ten times the cubic elements' own error for
/// mode 3, (nπh/L)⁴/720 ≈ 8.5e-7 with h = 0.5 m (measured difference 4e-7).
#[test]
fn guyan_1965_reduction_onto_vertical_translations_keeps_the_bending_frequencies() {
    use hashi_core::fem::{Dof, guyan_reduce};
    let generated =
        common::beam_bridge(vec![30.0], 60, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Consistent)
            .build()
            .unwrap();
    let system = assemble(&generated.model).unwrap();
    let masters: Vec<usize> = generated
        .axis_nodes
        .iter()
        .filter_map(|node| system.dofs.expansion(*node, Dof::TranslationZ).first().map(|(equation, _)| *equation))
        .collect();
    assert_eq!(masters.len(), 59);
    let reduced = guyan_reduce(system.stiffness.as_ref(), system.mass.as_ref(), &masters).unwrap();
    let m = masters.len();
    let k = nalgebra::DMatrix::from_fn(m, m, |i, j| 0.5 * (reduced.stiffness[(i, j)] + reduced.stiffness[(j, i)]));
    let mass = nalgebra::DMatrix::from_fn(m, m, |i, j| 0.5 * (reduced.mass[(i, j)] + reduced.mass[(j, i)]));
    let l = mass.cholesky().unwrap().l();
    let l_inverse = l.clone().try_inverse().unwrap();
    let c = &l_inverse * k * l_inverse.transpose();
    let mut eigenvalues: Vec<f64> = nalgebra::SymmetricEigen::new(c).eigenvalues.iter().copied().collect();
    eigenvalues.sort_by(f64::total_cmp);
    let full = solve_eigen(
        system.stiffness.as_ref(),
        system.mass.as_ref(),
        &options(ModeSelection::Lowest(12), EigenMethod::Dense),
    )
    .unwrap();
    let section = common::section();
    let beam = hashi_core::analytical::SimplySupportedBeam {
        length: 30.0,
        flexural_rigidity: section.youngs_modulus * section.second_moment_y,
        mass_per_length: section.mass_per_length,
        damping_ratio: 0.0,
    };
    for n in 1..=3 {
        let reduced_omega = eigenvalues[n - 1].sqrt();
        let exact = beam.circular_frequency(n);
        // The full model's vertical mode n is the one closest to the closed form.
        let full_omega = full
            .circular_frequencies()
            .into_iter()
            .min_by(|a, b| (a - exact).abs().total_cmp(&(b - exact).abs()))
            .unwrap();
        println!("mode {n}: Guyan {reduced_omega:.6}, full {full_omega:.6}, exact {exact:.6} rad/s");
        assert!(reduced_omega >= full_omega * (1.0 - 1e-10), "mode {n}: not an upper bound");
        assert!(relative(reduced_omega, exact) < 1e-5, "mode {n}");
    }
}

/// Goal: the per-mode residuals ‖Kφ−λMφ‖/‖Kφ‖ of `relative_residuals` are those the report
/// summarises (their maximum is `max_relative_residual`, bit for bit: one computation), and they
/// measure a wrong eigenvalue: λ(1 + ε) with the exact shape gives ε, since Kφ = λMφ.
/// Tolerance: 1e-6 relative on ε = 1e-3 (the pair's own residual, < 1e-7, adds to it).
#[test]
fn per_mode_residuals_are_the_reports_and_measure_a_wrong_eigenvalue() {
    let system = system(vec![30.0], 40, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Consistent);
    let solution = solve_eigen(
        system.stiffness.as_ref(),
        system.mass.as_ref(),
        &options(ModeSelection::Lowest(8), EigenMethod::Lanczos),
    )
    .unwrap();
    let (stiffness, mass) = (system.stiffness.as_ref(), system.mass.as_ref());
    let residuals = relative_residuals(stiffness, mass, &solution.eigenvalues, solution.shapes.as_ref());
    assert_eq!(residuals.len(), 8);
    assert_eq!(residuals.iter().copied().fold(0.0, f64::max), solution.report.max_relative_residual);
    assert!(residuals.iter().all(|r| *r < 1e-7), "{residuals:?}");
    let first = solution.shapes.as_ref().subcols(0, 1);
    let wrong = relative_residuals(stiffness, mass, &[solution.eigenvalues[0] * (1.0 + 1e-3)], first);
    assert!(relative(wrong[0], 1e-3) < 1e-6, "{wrong:?}");
}
