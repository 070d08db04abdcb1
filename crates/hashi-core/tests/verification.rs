//! Verification against closed-form solutions (`hashi_core::analytical`): natural frequencies
//! and static deflections of beams, a rigid bar on springs, and the source's chapter-4 girder.
#![allow(clippy::unwrap_used)]

mod common;

use common::relative;
use hashi_core::analytical;
use hashi_core::bridges::{BeamSupport, ContinuousBeam};
use hashi_core::eigen::{EigenMethod, EigenOptions, EigenSolution, ModeSelection, solve_eigen};
use hashi_core::fem::{
    AssembledSystem, BeamSection, Dof, DofSet, MassKind, Model, NodalLoad, PointMass, RigidLink, assemble, solve_static,
};
use hashi_core::modal::{ModeLabel, label_mode};

fn modes(system: &AssembledSystem, count: usize) -> EigenSolution {
    let options =
        EigenOptions { selection: ModeSelection::Lowest(count), method: EigenMethod::Lanczos, ..Default::default() };
    solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).unwrap()
}

/// Frequencies (Hz) of the modes with a given label, in order.
fn frequencies_labelled(system: &AssembledSystem, solution: &EigenSolution, label: ModeLabel) -> Vec<f64> {
    let frequencies = solution.frequencies_hz();
    (0..solution.count())
        .filter(|mode| {
            let shape: Vec<f64> = (0..solution.shapes.nrows()).map(|row| solution.shapes[(row, *mode)]).collect();
            label_mode(system, &shape) == label
        })
        .map(|mode| frequencies[mode])
        .collect()
}

/// Blevins, *Formulas for Natural Frequency and Mode Shape* (1979), Table 8-1, pinned-pinned:
/// f_n = n² π / (2 L²) √(EI/m).
///
/// ```text
///   ^ z
///   o----o----o---- ... ----o----o
///  /_\  (200 elements)           o   pin at x = 0, roller at x = L
/// ```
/// Goal: first three vertical bending frequencies to 1e-6 relative with a fine mesh.
/// Parameters: L = 30 m, E = 2.1e11 Pa, I_y = 0.02 m⁴, m = 800 kg/m, consistent mass, 200 elements.
/// Tolerance: the Hermite-cubic discretisation error at this mesh is ~(kh)⁴/1440 ≈ 4e-9 for mode 3,
/// far below 1e-6; Lanczos converges to residual 1e-10.
#[test]
fn blevins_table_8_1_simply_supported_beam_frequencies() {
    let bridge =
        common::beam_bridge(vec![30.0], 200, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Consistent);
    let system = assemble(&bridge.build().unwrap().model).unwrap();
    let solution = modes(&system, 12);
    let vertical = frequencies_labelled(&system, &solution, ModeLabel::VerticalBending);
    let section = common::section();
    for n in 1..=3 {
        let exact = analytical::beam_frequency_hz(
            analytical::simply_supported_beta_l(n),
            30.0,
            section.youngs_modulus * section.second_moment_y,
            section.mass_per_length,
        );
        assert!(relative(vertical[n - 1], exact) < 1e-6, "mode {n}: {} vs {exact}", vertical[n - 1]);
    }
    // Lateral bending uses I_z and torsion uses G J / I_m, both pinned for the beam's pin/roller.
    let lateral = frequencies_labelled(&system, &solution, ModeLabel::LateralBending);
    let exact_lateral = analytical::beam_frequency_hz(
        std::f64::consts::PI,
        30.0,
        section.youngs_modulus * section.second_moment_z,
        800.0,
    );
    assert!(relative(lateral[0], exact_lateral) < 1e-6, "{} vs {exact_lateral}", lateral[0]);
    let torsion = frequencies_labelled(&system, &solution, ModeLabel::Torsion);
    let exact_torsion =
        analytical::torsion_fixed_fixed_frequency_hz(1, 30.0, section.shear_modulus * section.torsion_constant, 120.0);
    // Linear torsion interpolation with consistent mass: error (kh)²/12 ≈ 9e-6 at 200 elements.
    assert!(relative(torsion[0], exact_torsion) < 2e-5, "{} vs {exact_torsion}", torsion[0]);
}

/// Blevins (1979), Table 8-1, clamped-free: β L = 1.87510, 4.69409, 7.85476.
/// Goal: first three vertical frequencies of a cantilever to 1e-6. Parameters: L = 12 m, 200
/// elements, consistent mass, section as above. Tolerance as for the simply supported beam.
#[test]
fn blevins_table_8_1_cantilever_frequencies() {
    let mut model = Model::new();
    let mut previous = model.add_node([0.0; 3]);
    model.add_support(previous, DofSet::ALL);
    for i in 1..=200 {
        let node = model.add_node([12.0 * i as f64 / 200.0, 0.0, 0.0]);
        model.add_beam([previous, node], common::section(), [0.0, 0.0, 1.0], MassKind::Consistent);
        previous = node;
    }
    let system = assemble(&model).unwrap();
    let solution = modes(&system, 12);
    let vertical = frequencies_labelled(&system, &solution, ModeLabel::VerticalBending);
    let section = common::section();
    for n in 1..=3 {
        let exact = analytical::beam_frequency_hz(
            analytical::cantilever_beta_l(n),
            12.0,
            section.youngs_modulus * section.second_moment_y,
            800.0,
        );
        assert!(relative(vertical[n - 1], exact) < 1e-6, "mode {n}: {} vs {exact}", vertical[n - 1]);
    }
    // Axial: fixed-free bar.
    let axial = frequencies_labelled(&system, &solution, ModeLabel::Longitudinal);
    let exact = analytical::axial_fixed_free_frequency_hz(1, 12.0, section.youngs_modulus * section.area, 800.0);
    assert!(relative(axial[0], exact) < 2e-5, "{} vs {exact}", axial[0]);
}

/// Blevins (1979), Table 8-1, with the symmetric modes of two equal spans being clamped-pinned
/// spans: β L = π, 3.92660, 2π (see `analytical::two_span_continuous_beta_l`).
/// Goal: first three vertical frequencies of a two-span continuous beam to 1e-6.
/// Parameters: spans 2 × 20 m, 100 elements per span, pin-roller-roller.
#[test]
fn blevins_two_span_continuous_beam_frequencies() {
    let bridge = common::beam_bridge(
        vec![20.0, 20.0],
        100,
        vec![BeamSupport::Pin, BeamSupport::Roller, BeamSupport::Roller],
        MassKind::Consistent,
    );
    let system = assemble(&bridge.build().unwrap().model).unwrap();
    let solution = modes(&system, 14);
    let vertical = frequencies_labelled(&system, &solution, ModeLabel::VerticalBending);
    let section = common::section();
    for n in 1..=3 {
        let exact = analytical::beam_frequency_hz(
            analytical::two_span_continuous_beta_l(n),
            20.0,
            section.youngs_modulus * section.second_moment_y,
            800.0,
        );
        assert!(relative(vertical[n - 1], exact) < 1e-6, "mode {n}: {} vs {exact}", vertical[n - 1]);
    }
}

/// Roark's *Formulas for Stress and Strain*, 8th ed., Table 8.1: P L³/(48 EI) at mid-span of a
/// simply supported beam, and P L³/(3 EI), P L²/(2 EI) at a cantilever tip; T L/(G J) for twist.
/// Goal: static solve. Cubic Hermite elements are nodally exact for point loads, so the
/// tolerance is round-off (1e-9 relative).
#[test]
fn roark_table_8_1_static_deflections() {
    let section = common::section();
    let bridge = common::beam_bridge(vec![16.0], 8, vec![BeamSupport::Pin, BeamSupport::Roller], MassKind::Consistent)
        .build()
        .unwrap();
    let system = assemble(&bridge.model).unwrap();
    let middle = bridge.axis_nodes[4];
    let load = NodalLoad { node: middle, components: [0.0, 0.0, -1e5, 0.0, 0.0, 0.0] };
    let solution = solve_static(&system, &[vec![load]]).unwrap();
    let exact = analytical::simply_supported_central_load_deflection(
        1e5,
        16.0,
        section.youngs_modulus * section.second_moment_y,
    );
    assert!(relative(-solution[0].displacement(middle, Dof::TranslationZ), exact) < 1e-9);
    assert!(solution[0].relative_residual < 1e-12);

    let mut model = Model::new();
    let root = model.add_node([0.0; 3]);
    let tip = model.add_node([5.0, 0.0, 0.0]);
    model.add_beam([root, tip], section, [0.0, 0.0, 1.0], MassKind::Consistent);
    model.add_support(root, DofSet::ALL);
    let system = assemble(&model).unwrap();
    let loads = vec![NodalLoad { node: tip, components: [0.0, 0.0, 2e4, 3e3, 0.0, 0.0] }];
    let solution = solve_static(&system, &[loads]).unwrap();
    let (deflection, rotation) =
        analytical::cantilever_tip_load(2e4, 5.0, section.youngs_modulus * section.second_moment_y);
    assert!(relative(solution[0].displacement(tip, Dof::TranslationZ), deflection) < 1e-9);
    // Upward load at the tip of a beam along +x rotates the tip by −dw/dx about y.
    assert!(relative(-solution[0].displacement(tip, Dof::RotationY), rotation) < 1e-9);
    let twist = analytical::cantilever_tip_torque_twist(3e3, 5.0, section.shear_modulus * section.torsion_constant);
    assert!(relative(solution[0].displacement(tip, Dof::RotationX), twist) < 1e-9);
}

/// Thomson, *Theory of Vibration with Applications*, §6.1: a rigid bar on two springs has
/// coupled bounce and pitch frequencies from a 2 × 2 determinant.
///
/// ```text
///              m, J
///   o==========*===============o     rigid links from the centre of mass *
///   |  a = 1.5 m     b = 2.5 m |
///  k1 = 2e5 N/m              k2 = 3e5 N/m    (springs to ground)
/// ```
/// Goal: exact rigid-body kinematics of rigid links, springs to ground and point masses.
/// Parameters: m = 1000 kg, J = 2500 kg m² about y. Tolerance 1e-9 (dense eigen round-off).
#[test]
fn thomson_rigid_bar_on_two_springs() {
    let mut model = Model::new();
    let centre = model.add_node([0.0, 0.0, 0.0]);
    let rear = model.add_node([-1.5, 0.0, 0.0]);
    let front = model.add_node([2.5, 0.0, 0.0]);
    model.rigid_links.push(RigidLink { leader: centre, follower: rear });
    model.rigid_links.push(RigidLink { leader: centre, follower: front });
    model.point_masses.push(PointMass { node: centre, mass: 1000.0, rotary_inertia: [100.0, 2500.0, 100.0] });
    // Only bounce and pitch are free: hold the other four DOFs of the centre.
    model.add_support(centre, DofSet([true, true, false, true, false, true]));
    model.ground_springs.push(hashi_core::fem::GroundSpring { node: rear, stiffness: [0.0, 0.0, 2e5, 0.0, 0.0, 0.0] });
    model.ground_springs.push(hashi_core::fem::GroundSpring { node: front, stiffness: [0.0, 0.0, 3e5, 0.0, 0.0, 0.0] });
    let system = assemble(&model).unwrap();
    let options =
        EigenOptions { selection: ModeSelection::Lowest(2), method: EigenMethod::Dense, ..Default::default() };
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).unwrap();
    let exact = analytical::rigid_bar_on_springs_hz(1000.0, 2500.0, [2e5, 3e5], [1.5, 2.5]);
    let computed = solution.frequencies_hz();
    for i in 0..2 {
        assert!(relative(computed[i], exact[i]) < 1e-9, "{computed:?} vs {exact:?}");
    }
}

/// Kim (2003), Table 4-1 and §4.2: the chapter-4 three-girder bridge, span 40.4 m, as one beam
/// with m = 7,550 kg/m, A = 0.142 m², I = 0.212 m⁴, J = 0.0548 m⁴; analysed first bending
/// frequency 2.32 Hz (measured 2.33 Hz). E = 2.06e11 Pa (steel, assumed: the source gives the
/// section of the steel girders). Goal: the issue's acceptance figure, 2.32 Hz within 1 %;
/// the closed form for these data is 2.315 Hz, so this checks the data, not the solver.
#[test]
fn kim2003_table_4_1_girder_beam_first_bending_frequency() {
    let section = BeamSection {
        youngs_modulus: 2.06e11,
        shear_modulus: 2.06e11 / 2.6,
        area: 0.142,
        second_moment_y: 0.212,
        second_moment_z: 2.0,
        torsion_constant: 0.0548,
        mass_per_length: 7550.0,
        rotary_inertia_per_length: 52_500.0,
    };
    let bridge = ContinuousBeam {
        spans: vec![40.4],
        section,
        elements_per_span: 40,
        supports: vec![BeamSupport::Pin, BeamSupport::Roller],
        mass: MassKind::Consistent,
    };
    let system = assemble(&bridge.build().unwrap().model).unwrap();
    let solution = modes(&system, 6);
    let vertical = frequencies_labelled(&system, &solution, ModeLabel::VerticalBending);
    assert!(relative(vertical[0], 2.32) < 0.01, "{}", vertical[0]);
    let torsion = frequencies_labelled(&system, &solution, ModeLabel::Torsion);
    assert!(relative(torsion[0], 3.56) < 0.01, "{}", torsion[0]);
}
