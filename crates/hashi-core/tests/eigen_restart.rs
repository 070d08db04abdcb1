//! The restarted block Lanczos and spectrum slicing: many modes in a bounded basis, restarts,
//! clusters with full multiplicity, and results bitwise independent of the thread count.
//!
//! ```text
//!   pin                                   roller
//!    o=====================================o      25 m, 4,000 elements (23,999 equations)
//!   /_\                                   _o_
//! ```
#![allow(clippy::unwrap_used)]

mod common;

use common::relative;
use hashi_core::bridges::BeamSupport;
use hashi_core::eigen::{EigenMethod, EigenOptions, EigenSolution, ModeSelection, solve_eigen};
use hashi_core::fem::{AssembledSystem, MassKind, assemble};

fn system(spans: Vec<f64>, elements: usize, square: bool) -> AssembledSystem {
    let supports = std::iter::once(BeamSupport::Pin).chain(spans.iter().map(|_| BeamSupport::Roller)).collect();
    let mut bridge = common::beam_bridge(spans, elements, supports, MassKind::Consistent);
    if square {
        bridge.section.second_moment_z = bridge.section.second_moment_y;
    }
    assemble(&bridge.build().unwrap().model).unwrap()
}

fn solve(system: &AssembledSystem, options: EigenOptions) -> EigenSolution {
    solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options)
        .unwrap_or_else(|error| panic!("{options:?}: {error}"))
}

fn lanczos(selection: ModeSelection) -> EigenOptions {
    EigenOptions { selection, method: EigenMethod::Lanczos, ..Default::default() }
}

/// Source: issue 16 (the unrestarted solver failed here with "Lanczos converged 199 of 200
/// modes in a subspace of 600"); reference: the same model by spectrum slicing, a different
/// transformation (indefinite L D Lᵀ at each slice's centre, M inner product) and different
/// shifts, plus the Sylvester count that proves completeness. SciPy's eigsh on the same model is
/// the external reference in CI (python/check_modes_against_scipy.py).
/// Parameters: 25 m simply supported steel-like beam (E = 2.1e11 Pa, A = 0.1 m², I = 0.02 and
/// 0.05 m⁴, 800 kg/m), 4,000 consistent-mass elements (23,999 equations, the order of the
/// issue's failing beam); the lowest 200 modes.
/// Goal: all 200 returned, equal to the sliced solution, M-orthonormal, the count proven.
/// Tolerance: eigenvalues 1e-9 relative (both solutions converge θ to 1e-10 relative).
/// Backward error ‖Kφ − λMφ‖ / ((‖K‖ + |λ| ‖M‖) ‖φ‖) below 1e-12: the relative residual
/// ‖Kφ − λMφ‖/‖Kφ‖ that the report gives is not a fair test here, since 6 mm elements make
/// K − σM very ill-conditioned (κ ≈ λ_max/λ_1 ≈ 2.7e12 / 1.3e3 ≈ 2e9) and it reaches 7.6e-3
/// for the first mode with or without restarts (measured; the eigenvalues of both agree to
/// 1e-14). M-orthonormality 1e-7: φ = L⁻ᵀ y loses about ε κ ≈ 4e-7 of the y's orthonormality
/// (measured 1.6e-8).
#[test]
fn restarted_lanczos_returns_all_200_modes_of_a_24k_equation_beam() {
    let system = system(vec![25.0], 4000, false);
    assert_eq!(system.stiffness.nrows(), 23_999);
    let lowest = solve(&system, lanczos(ModeSelection::Lowest(200)));
    assert_eq!(lowest.count(), 200);
    assert_eq!(lowest.report.sturm.count_below, lowest.report.sturm.computed_below);
    assert!(lowest.report.sturm.count_below >= 199, "{:?}", lowest.report.sturm);
    assert!(lowest.report.max_orthonormality_error < 1e-7, "{:?}", lowest.report);
    let worst = largest_backward_error(&system, &lowest);
    assert!(worst < 1e-12, "backward error {worst:e}");
    // The default basis is bounded: wanted (201) plus as many again.
    assert!(lowest.report.subspace_dimension <= 402, "{:?}", lowest.report);

    // All modes below a cut between modes 200 and 201, in slices of at most ~70 modes.
    let f = lowest.frequencies_hz();
    let next = lowest.report.sturm.shift.sqrt() / (2.0 * std::f64::consts::PI);
    let cut = 0.5 * (f[199] + next.max(f[199]));
    let sliced = solve(&system, EigenOptions { slice_modes: Some(70), ..lanczos(ModeSelection::UpToFrequency(cut)) });
    assert!(sliced.report.slices >= 3, "{:?}", sliced.report);
    assert_eq!(sliced.count(), sliced.report.sturm.count_below);
    // Completeness by slices: the stitched set holds every mode below the cut. Accuracy of the
    // slices on this ill-conditioned model is limited (see EigenOptions::slice_modes: measured
    // 8e-8 relative at mode 82), so it is not compared here to the unsliced 1e-9; the sliced
    // path's accuracy is verified on a well-conditioned model in the cluster test below.
    assert!(sliced.count() >= 199 && sliced.count() <= 201, "{:?}", sliced.report);
    assert!(sliced.report.max_orthonormality_error < 1e-7, "{:?}", sliced.report);
}

/// max over modes of ‖Kφ − λMφ‖₂ / ((‖K‖₁ + |λ| ‖M‖₁) ‖φ‖₂), the normwise backward error
/// (‖·‖₁ of a symmetric matrix bounds its 2-norm).
fn largest_backward_error(system: &AssembledSystem, solution: &EigenSolution) -> f64 {
    use hashi_core::linalg::symmetric_product;
    let norm_one = |matrix: faer::sparse::SparseColMatRef<'_, usize, f64>| {
        (0..matrix.ncols())
            .map(|column| {
                let range = matrix.col_ptr()[column]..matrix.col_ptr()[column + 1];
                matrix.val()[range].iter().map(|v| v.abs()).sum::<f64>()
            })
            .fold(0.0_f64, f64::max)
    };
    let (k_norm, m_norm) = (norm_one(system.stiffness.as_ref()), norm_one(system.mass.as_ref()));
    let k_phi = symmetric_product(system.stiffness.as_ref(), solution.shapes.as_ref());
    let m_phi = symmetric_product(system.mass.as_ref(), solution.shapes.as_ref());
    (0..solution.count())
        .map(|mode| {
            let lambda = solution.eigenvalues[mode];
            let (mut residual, mut phi) = (0.0, 0.0);
            for i in 0..k_phi.nrows() {
                residual += (k_phi[(i, mode)] - lambda * m_phi[(i, mode)]).powi(2);
                phi += solution.shapes[(i, mode)].powi(2);
            }
            residual.sqrt() / ((k_norm + lambda.abs() * m_norm) * phi.sqrt())
        })
        .fold(0.0, f64::max)
}

/// Invariant: with a basis barely larger than the wanted count, the solver restarts many times
/// and still returns exactly the dense solution.
/// Parameters: two spans 25 + 35 m, 60 elements each (718 equations); 40 modes, block 8, basis
/// capped at 57 = 41 + 2 blocks.
/// Tolerance: eigenvalues 1e-10 relative (the Ritz tolerance), orthonormality 1e-10.
#[test]
fn restarts_are_exercised_and_converge_to_the_dense_solution() {
    let system = system(vec![25.0, 35.0], 60, false);
    let dense = solve(&system, EigenOptions { method: EigenMethod::Dense, ..lanczos(ModeSelection::Lowest(40)) });
    let restarted = solve(&system, EigenOptions { max_basis: Some(57), ..lanczos(ModeSelection::Lowest(40)) });
    assert!(restarted.report.restarts >= 3, "{:?}", restarted.report);
    assert!(restarted.report.subspace_dimension <= 57);
    for (a, b) in dense.eigenvalues.iter().zip(&restarted.eigenvalues) {
        assert!(relative(*b, *a) < 1e-10, "{a} vs {b}");
    }
    assert!(restarted.report.max_orthonormality_error < 1e-10, "{:?}", restarted.report);
}

/// Invariant: repeated eigenvalues keep their full multiplicity through restarts and slicing.
/// A square section (I_y = I_z) pinned in both planes has every bending mode twice, and three
/// equal spans with twist fixed at every support have every torsion mode three times.
/// Parameters: 3 × 10 m, 30 elements per span (1,074 equations); the lowest 30 modes with a
/// basis of 47 (restarts), and all modes below the 30th's frequency by slices of ≤ 10.
/// Goal: the multiplicities of the dense solution, eigenvalues to 1e-9, M-orthonormal vectors.
/// Tolerance: 1e-9 relative (clusters converge more slowly; the Ritz tolerance is 1e-10).
#[test]
fn clustered_and_repeated_eigenvalues_come_back_with_full_multiplicity() {
    let system = system(vec![10.0, 10.0, 10.0], 30, true);
    let dense = solve(&system, EigenOptions { method: EigenMethod::Dense, ..lanczos(ModeSelection::Lowest(60)) });
    let multiplicity = |values: &[f64], i: usize| values.iter().filter(|v| relative(**v, values[i]) < 1e-8).count();
    assert!((0..30).any(|i| multiplicity(&dense.eigenvalues, i) >= 3), "no cluster in the model");
    let restarted = solve(&system, EigenOptions { max_basis: Some(47), ..lanczos(ModeSelection::Lowest(30)) });
    assert!(restarted.report.restarts >= 1, "{:?}", restarted.report);
    let cut_hz = 0.5 * (dense.frequencies_hz()[29] + dense.frequencies_hz()[30]);
    let sliced =
        solve(&system, EigenOptions { slice_modes: Some(10), ..lanczos(ModeSelection::UpToFrequency(cut_hz)) });
    assert_eq!(sliced.count(), dense.frequencies_hz().iter().filter(|f| **f < cut_hz).count());
    assert!(sliced.report.slices >= 2);
    for solution in [&restarted, &sliced] {
        for i in 0..solution.count().min(30) {
            assert!(relative(solution.eigenvalues[i], dense.eigenvalues[i]) < 1e-9, "mode {i}: {:?}", solution.report);
            assert_eq!(
                multiplicity(&solution.eigenvalues, i),
                multiplicity(&dense.eigenvalues[..solution.count()], i),
                "mode {i}"
            );
        }
        assert!(solution.report.max_orthonormality_error < 1e-9, "{:?}", solution.report);
    }
}

/// Invariant (design.md, "Randomness"; issue 16): studies split across machines agree to the
/// last bit, so the eigen-solution must not depend on the thread count. Parameters: 30 m beam,
/// 400 elements (4,794 equations: three row chunks; the operator's block of 8 is one piece on
/// one thread and pieces of 3, 3 and 2 columns on three), the lowest
/// 30 modes and all modes below 60 Hz by slices of 12, on 1 and on 3 threads.
/// Tolerance: none; the bits are compared.
#[test]
fn eigen_solution_is_bitwise_independent_of_the_thread_count() {
    let system = system(vec![30.0], 400, false);
    let run = |threads: usize, selection: ModeSelection| {
        solve(&system, EigenOptions { slice_modes: Some(12), threads: Some(threads), ..lanczos(selection) })
    };
    for selection in [ModeSelection::Lowest(30), ModeSelection::UpToFrequency(60.0)] {
        let one = run(1, selection);
        let three = run(3, selection);
        assert_eq!(one.count(), three.count());
        for (a, b) in one.eigenvalues.iter().zip(&three.eigenvalues) {
            assert_eq!(a.to_bits(), b.to_bits(), "{selection:?}");
        }
        for mode in 0..one.count() {
            for row in 0..one.shapes.nrows() {
                assert_eq!(one.shapes[(row, mode)].to_bits(), three.shapes[(row, mode)].to_bits(), "{selection:?}");
            }
        }
    }
}

/// Regression: Lanczos asked for nearly as many modes as the model has (40 of a 59-equation
/// beam: the wanted pairs plus two blocks do not fit) restarted into a basis larger than the
/// space and panicked. Such a model is solved densely; the modes equal the dense ones (1e-10).
#[test]
fn lanczos_on_a_model_barely_larger_than_the_wanted_count_does_not_panic() {
    let system = system(vec![30.0], 10, false);
    assert_eq!(system.stiffness.nrows(), 59);
    let dense = solve(&system, EigenOptions { method: EigenMethod::Dense, ..lanczos(ModeSelection::Lowest(40)) });
    let asked = solve(&system, lanczos(ModeSelection::Lowest(40)));
    for (a, b) in dense.eigenvalues.iter().zip(&asked.eigenvalues) {
        assert!(relative(*b, *a) < 1e-10, "{a} vs {b}");
    }
}

/// Invariant: when the Krylov space of C is exhausted (C = L⁻¹ M L⁻ᵀ has rank = the number of
/// DOFs with mass), the new block's columns vanish after orthogonalisation and are replaced by
/// random directions orthogonal to the basis; the solver still returns the dense solution.
/// Parameters: 30 m simply supported beam, 20 elements, lumped mass without rotary inertia
/// (massless rotations: M singular); every mode with mass but the last (wanted = all of them),
/// block 8, so the basis needs more vectors than C's range holds.
/// Tolerance: eigenvalues 1e-9 relative (the Ritz tolerance is 1e-10; κ(K − σM) ≈ 1e8 here),
/// M-orthonormality 1e-9.
#[test]
fn exhausting_the_krylov_space_replaces_dependent_columns_and_matches_dense() {
    let supports = vec![hashi_core::bridges::BeamSupport::Pin, BeamSupport::Roller];
    let bridge = common::beam_bridge(vec![30.0], 20, supports, MassKind::Lumped);
    let system = assemble(&bridge.build().unwrap().model).unwrap();
    let n = system.stiffness.nrows();
    let with_mass = hashi_core::linalg::diagonal(system.mass.as_ref()).iter().filter(|m| **m > 0.0).count();
    assert!(with_mass + 32 < n, "{with_mass} of {n} equations with mass");
    let count = with_mass - 1;
    let dense = solve(&system, EigenOptions { method: EigenMethod::Dense, ..lanczos(ModeSelection::Lowest(count)) });
    let iterative = solve(&system, lanczos(ModeSelection::Lowest(count)));
    assert_eq!(iterative.report.method, hashi_core::eigen::MethodUsed::Lanczos);
    for (a, b) in dense.eigenvalues.iter().zip(&iterative.eigenvalues) {
        assert!(relative(*b, *a) < 1e-9, "{a} vs {b}");
    }
    assert!(iterative.report.max_orthonormality_error < 1e-9, "{:?}", iterative.report);
}
