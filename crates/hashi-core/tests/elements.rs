//! Unit tests of the element matrices: symmetry, rigid-body modes, invariance under rotation,
//! mass totals, and rigid end offsets against an explicitly built rigid link.
#![allow(clippy::unwrap_used)]

mod common;

use hashi_core::fem::{
    Beam, Dof, DofSet, MassKind, Model, NalgebraMatrix12, NodalLoad, NodeId, RigidLink, SpringAxes, SpringLink,
    assemble, beam_global_matrices, restraint_row, solve_static, spring_global_stiffness,
};
use nalgebra::SymmetricEigen;

fn free_beam(from: [f64; 3], to: [f64; 3], orientation: [f64; 3], offsets: [[f64; 3]; 2]) -> (Model, Beam) {
    let mut model = Model::new();
    let a = model.add_node(from);
    let b = model.add_node(to);
    let beam = Beam { nodes: [a, b], section: common::section(), orientation, offsets, mass: MassKind::Consistent };
    model.beams.push(beam.clone());
    (model, beam)
}

fn sorted_eigenvalues(matrix: &NalgebraMatrix12) -> Vec<f64> {
    let mut values: Vec<f64> = SymmetricEigen::new(*matrix).eigenvalues.iter().copied().collect();
    values.sort_by(f64::total_cmp);
    values
}

fn max_asymmetry(matrix: &NalgebraMatrix12) -> f64 {
    (matrix - matrix.transpose()).abs().max() / matrix.abs().max()
}

/// Goal: K and M of a skew beam with offsets are symmetric to round-off, and K has exactly six
/// zero eigenvalues (three translations, three rotations) and six positive ones.
/// Tolerance: zero eigenvalues below 1e-9 of the largest (round-off of a 12 × 12 product with
/// entries spanning ~10 orders of magnitude).
#[test]
fn beam_stiffness_is_symmetric_with_exactly_six_rigid_body_modes() {
    let (model, beam) =
        free_beam([1.0, 2.0, 0.5], [4.0, 6.0, 1.5], [0.2, -0.1, 1.0], [[0.0, 0.0, -0.8], [0.1, 0.0, -0.8]]);
    let (k, m) = beam_global_matrices(&model, &beam).unwrap();
    assert!(max_asymmetry(&k) < 1e-14, "K asymmetry {}", max_asymmetry(&k));
    assert!(max_asymmetry(&m) < 1e-14, "M asymmetry {}", max_asymmetry(&m));
    let values = sorted_eigenvalues(&k);
    let largest = values[11];
    let zeros = values.iter().filter(|v| v.abs() < 1e-9 * largest).count();
    assert_eq!(zeros, 6, "eigenvalues {values:?}");
    assert!(values[6] > 1e-9 * largest);
}

/// Goal: the eigenvalues of K and M do not depend on the beam's direction in space.
/// Parameters: a 5 m beam along x with orientation z, and the same beam rotated to an arbitrary
/// direction with its orientation vector rotated alike. Tolerance 1e-10 relative (round-off).
#[test]
fn beam_matrices_are_invariant_under_rotation() {
    let (model_a, beam_a) = free_beam([0.0; 3], [5.0, 0.0, 0.0], [0.0, 0.0, 1.0], [[0.0; 3]; 2]);
    // Rotation by 30° about z then 40° about y, applied to the axis and the orientation.
    let rotation = nalgebra::Rotation3::from_euler_angles(0.0, 40f64.to_radians(), 30f64.to_radians());
    let axis = rotation * nalgebra::Vector3::new(5.0, 0.0, 0.0);
    let up = rotation * nalgebra::Vector3::new(0.0, 0.0, 1.0);
    let (model_b, beam_b) =
        free_beam([1.0, 1.0, 1.0], [1.0 + axis.x, 1.0 + axis.y, 1.0 + axis.z], [up.x, up.y, up.z], [[0.0; 3]; 2]);
    let (ka, ma) = beam_global_matrices(&model_a, &beam_a).unwrap();
    let (kb, mb) = beam_global_matrices(&model_b, &beam_b).unwrap();
    for (a, b) in [(ka, kb), (ma, mb)] {
        let (va, vb) = (sorted_eigenvalues(&a), sorted_eigenvalues(&b));
        let scale = va[11];
        for (x, y) in va.iter().zip(&vb) {
            assert!((x - y).abs() < 1e-10 * scale, "{va:?} vs {vb:?}");
        }
    }
}

/// Goal: a rigid translation of a beam carries its whole mass, uᵀ M u = m L, for both mass
/// kinds; the torsional rigid rotation carries I_m L. Tolerance: round-off.
#[test]
fn beam_mass_totals_equal_mass_per_length_times_length() {
    let (model, mut beam) = free_beam([0.0; 3], [3.0, 4.0, 0.0], [0.0, 0.0, 1.0], [[0.0; 3]; 2]);
    for kind in [MassKind::Lumped, MassKind::Consistent] {
        beam.mass = kind;
        let (_, m) = beam_global_matrices(&model, &beam).unwrap();
        for direction in 0..3 {
            let mut u = nalgebra::SVector::<f64, 12>::zeros();
            u[direction] = 1.0;
            u[6 + direction] = 1.0;
            let total = (u.transpose() * m * u)[(0, 0)];
            assert!((total - 800.0 * 5.0).abs() < 1e-9 * 4000.0, "{kind:?} direction {direction}: {total}");
        }
    }
}

/// Goal: a spring link has six zero modes (rigid motions of the pair) in any axes.
#[test]
fn spring_link_has_six_rigid_modes_in_local_axes() {
    let spring = SpringLink {
        nodes: [NodeId(0), NodeId(1)],
        stiffness: [1e6, 2e6, 3e9, 4e7, 5e7, 6e7],
        axes: SpringAxes::Local { x_axis: [1.0, 1.0, 0.0], orientation: [0.0, 0.0, 1.0] },
    };
    let k = spring_global_stiffness(&spring).unwrap();
    assert!(max_asymmetry(&k) < 1e-14);
    let values = sorted_eigenvalues(&k);
    assert_eq!(values.iter().filter(|v| v.abs() < 1e-9 * values[11]).count(), 6);
}

/// Goal: a beam with rigid end offsets equals the same beam between two extra nodes joined to
/// the original nodes by rigid links (the offsets are the same kinematics built two ways: in the
/// element, and by constraint elimination in the DOF map).
/// Parameters: cantilever 6 m long, its axis 0.8 m below the loaded nodes, tip loads of 10 kN in
/// x, y and z and 5 kN m about each axis. Tolerance 1e-9 relative (round-off of the solve).
///
/// ```text
///   root (fixed) o                      o tip (loaded)
///                :  rigid offset 0.8 m  :
///                o======================o   elastic beam
/// ```
#[test]
fn end_offsets_equal_an_explicit_rigid_link_model() {
    let offset = [0.0, 0.0, -0.8];
    let tip_load = NodalLoad { node: NodeId(1), components: [1e4, 1e4, 1e4, 5e3, 5e3, 5e3] };

    let mut with_offsets = Model::new();
    let root = with_offsets.add_node([0.0, 0.0, 0.0]);
    let tip = with_offsets.add_node([6.0, 0.0, 0.0]);
    with_offsets.beams.push(Beam {
        nodes: [root, tip],
        section: common::section(),
        orientation: [0.0, 0.0, 1.0],
        offsets: [offset, offset],
        mass: MassKind::Consistent,
    });
    with_offsets.add_support(root, DofSet::ALL);

    let mut with_links = Model::new();
    let root = with_links.add_node([0.0, 0.0, 0.0]);
    let tip = with_links.add_node([6.0, 0.0, 0.0]);
    let root_axis = with_links.add_node([0.0, 0.0, -0.8]);
    let tip_axis = with_links.add_node([6.0, 0.0, -0.8]);
    with_links.add_beam([root_axis, tip_axis], common::section(), [0.0, 0.0, 1.0], MassKind::Consistent);
    with_links.rigid_links.push(RigidLink { leader: root, follower: root_axis });
    with_links.rigid_links.push(RigidLink { leader: tip, follower: tip_axis });
    with_links.add_support(root, DofSet::ALL);

    let a = solve_static(&assemble(&with_offsets).unwrap(), &[vec![tip_load]]).unwrap();
    let b = solve_static(&assemble(&with_links).unwrap(), &[vec![tip_load]]).unwrap();
    for dof in Dof::ALL {
        let (x, y) = (a[0].displacement(NodeId(1), dof), b[0].displacement(NodeId(1), dof));
        assert!((x - y).abs() <= 1e-9 * x.abs().max(1e-12), "{dof}: {x} vs {y}");
    }
    // The offset couples axial force and bending: a horizontal tip load 0.8 m above the axis
    // rotates the tip about y, which a beam without offsets would not do.
    assert!(a[0].displacement(NodeId(1), Dof::RotationY).abs() > 1e-7);
}

/// Statics of a rigid body (equilibrium of forces and of moments about B): supports on the
/// leaders of rigid links (a girder bridge's bearings under the bottom flange) carry what the
/// followers' elements bring them. Goal: the reactions from [`restraint_row`] (R = kᵀ D) equal
/// the equilibrium values, so a pin or roller bearing under a girder has a reaction.
/// Parameters: a 6 m beam 1 m above its two bearings A (pin, plus torsion) and B (roller), a
/// load F = (5 kN, 0, −10 kN) at x = 2 m on the beam. Equilibrium: R_Ax = −F_x = −5 kN,
/// R_Az = −(F_x · 1 m + 4 m · F_z) / 6 m = 5.8333 kN, R_Bz = −F_z − R_Az = 4.1667 kN.
/// Tolerance 1e-9 relative (round-off of the solve). A rotation of a leader with followers has
/// no such simple row and is refused.
///
/// ```text
///        F (x = 2 m)
///   o----v---------------o   beam at z = 1 m
///   :  rigid links       :
///   A (pin)              B (roller)
/// ```
#[test]
fn statics_supports_on_rigid_link_leaders_carry_their_followers_forces() {
    let mut model = Model::new();
    let a = model.add_node([0.0, 0.0, 0.0]);
    let b = model.add_node([6.0, 0.0, 0.0]);
    let a_top = model.add_node([0.0, 0.0, 1.0]);
    let loaded = model.add_node([2.0, 0.0, 1.0]);
    let b_top = model.add_node([6.0, 0.0, 1.0]);
    model.add_beam([a_top, loaded], common::section(), [0.0, 0.0, 1.0], MassKind::Consistent);
    model.add_beam([loaded, b_top], common::section(), [0.0, 0.0, 1.0], MassKind::Consistent);
    model.rigid_links.push(RigidLink { leader: a, follower: a_top });
    model.rigid_links.push(RigidLink { leader: b, follower: b_top });
    model.add_support(a, DofSet([true, true, true, true, false, false]));
    model.add_support(b, DofSet([false, true, true, false, false, false]));
    let load = NodalLoad { node: loaded, components: [5e3, 0.0, -1e4, 0.0, 0.0, 0.0] };
    let system = assemble(&model).unwrap();
    let solution = solve_static(&system, &[vec![load]]).unwrap();
    // The equations' displacements: every free DOF that is its own equation.
    let mut equations = vec![0.0; system.dofs.equation_count()];
    for node in 0..model.node_count() {
        for dof in Dof::ALL {
            if let [(equation, coefficient)] = system.dofs.expansion(NodeId(node), dof)
                && *coefficient == 1.0
            {
                equations[*equation] = solution[0].displacement(NodeId(node), dof);
            }
        }
    }
    let reaction = |node: NodeId, dof: Dof| -> f64 {
        let row = restraint_row(&model, &system.dofs, node, dof).unwrap();
        row.stiffness.iter().map(|(equation, k)| k * equations[*equation]).sum()
    };
    let cases = [(a, Dof::TranslationX, -5e3), (a, Dof::TranslationZ, 35e3 / 6.0), (b, Dof::TranslationZ, 25e3 / 6.0)];
    for (node, dof, expected) in cases {
        let computed = reaction(node, dof);
        assert!((computed - expected).abs() <= 1e-9 * expected.abs(), "{node:?} {dof}: {computed} vs {expected}");
    }
    assert!(restraint_row(&model, &system.dofs, a, Dof::RotationX).is_err());
}

/// Goal: the global assembly of a beam's lumped mass puts m L / 2 on each translation and no
/// mass on bending rotations. Parameters: 4 m beam along x. Tolerance: exact.
#[test]
fn lumped_mass_has_no_bending_rotary_inertia() {
    let (model, mut beam) = free_beam([0.0; 3], [4.0, 0.0, 0.0], [0.0, 0.0, 1.0], [[0.0; 3]; 2]);
    beam.mass = MassKind::Lumped;
    let (_, m) = beam_global_matrices(&model, &beam).unwrap();
    assert_eq!(m[(2, 2)], 1600.0);
    assert_eq!(m[(3, 3)], 240.0);
    assert_eq!(m[(4, 4)], 0.0);
    assert_eq!(m[(5, 5)], 0.0);
}
