//! Unit tests of the shell kernels alone: symmetry, rigid-body modes, the drilling and shear
//! terms, constitutive rotation, mass totals.
#![allow(clippy::unwrap_used)]

use nalgebra::{DMatrix, Matrix2, Rotation3, SMatrix, Vector3};

use super::*;

fn steel(thickness: f64) -> ShellSection {
    ShellSection {
        thickness,
        density: 7850.0,
        material: ShellMaterial::Isotropic { youngs_modulus: 2.1e11, poisson_ratio: 0.3 },
        prestress: None,
    }
}

fn sorted_eigenvalues(matrix: &DMatrix<f64>) -> Vec<f64> {
    let mut values: Vec<f64> = matrix.clone().symmetric_eigen().eigenvalues.iter().copied().collect();
    values.sort_by(f64::total_cmp);
    values
}

fn zero_count(matrix: &DMatrix<f64>) -> (usize, Vec<f64>) {
    let values = sorted_eigenvalues(matrix);
    let largest = values.last().copied().unwrap();
    (values.iter().filter(|v| v.abs() < 1e-9 * largest).count(), values)
}

/// Distorted convex quadrilateral in the x-y plane (m).
const QUAD: [[f64; 3]; 4] = [[0.0, 0.0, 0.0], [2.0, 0.3, 0.0], [2.4, 1.7, 0.0], [-0.2, 1.2, 0.0]];
const TRIANGLE: [[f64; 3]; 3] = [[0.0, 0.0, 0.0], [2.0, 0.3, 0.0], [0.7, 1.6, 0.0]];

#[test]
fn membrane_and_plate_blocks_have_three_zero_modes_each() {
    let section = steel(0.05);
    for positions in [&QUAD[..], &TRIANGLE[..]] {
        let frame = shell_frame(positions).unwrap();
        let r = shell_rigidities(&frame, &section).unwrap();
        let (membrane, plate) = if positions.len() == 4 {
            let xy: [[f64; 2]; 4] = std::array::from_fn(|i| frame.local[i]);
            let m = quad_membrane_stiffness(&xy, &r);
            let p = quad_plate_stiffness(&xy, &r);
            (DMatrix::from_column_slice(12, 12, m.as_slice()), DMatrix::from_column_slice(12, 12, p.as_slice()))
        } else {
            let xy: [[f64; 2]; 3] = std::array::from_fn(|i| frame.local[i]);
            let m = triangle_membrane_stiffness(&xy, &r);
            let p = triangle_plate_stiffness(&xy, &r);
            (DMatrix::from_column_slice(9, 9, m.as_slice()), DMatrix::from_column_slice(9, 9, p.as_slice()))
        };
        let (zeros, values) = zero_count(&membrane);
        assert_eq!(zeros, 3, "{} nodes membrane {values:?}", positions.len());
        let (zeros, values) = zero_count(&plate);
        assert_eq!(zeros, 3, "{} nodes plate {values:?}", positions.len());
    }
}

#[test]
fn global_matrices_are_symmetric_with_six_rigid_modes_when_warped() {
    // A quadrilateral with corners ±0.02 m off its mean plane (warp 0.009 < limit).
    let warped = [[0.0, 0.0, 0.02], [2.0, 0.3, -0.02], [2.4, 1.7, 0.02], [-0.2, 1.2, -0.02]];
    for positions in [&QUAD[..], &TRIANGLE[..], &warped[..]] {
        let (k, m) = shell_global_matrices(positions, &steel(0.05), MassKind::Consistent).unwrap();
        assert!((&k - k.transpose()).abs().max() <= 1e-14 * k.abs().max());
        let (zeros, values) = zero_count(&k);
        assert_eq!(zeros, 6, "{values:?}");
        let (zeros, _) = zero_count(&m);
        assert_eq!(zeros, 0);
    }
}

#[test]
fn drilling_penalty_gives_rigid_rotation_zero_energy_and_equal_rotations_energy() {
    // In-plane rigid rotation θ about z with the matching drilling rotations: zero energy.
    // Equal drilling rotations with no displacement: energy γ t A θ² from the penalty alone
    // (Allman's field adds nothing when all rotations are equal).
    let section = steel(0.05);
    let frame = shell_frame(&QUAD).unwrap();
    let r = shell_rigidities(&frame, &section).unwrap();
    let xy: [[f64; 2]; 4] = std::array::from_fn(|i| frame.local[i]);
    let k = quad_membrane_stiffness(&xy, &r);
    let mut rigid = SMatrix::<f64, 12, 1>::zeros();
    let mut spin = SMatrix::<f64, 12, 1>::zeros();
    for (i, [x, y]) in xy.iter().enumerate() {
        rigid[3 * i] = -y;
        rigid[3 * i + 1] = *x;
        rigid[3 * i + 2] = 1.0;
        spin[3 * i + 2] = 1.0;
    }
    let scale = k.abs().max();
    assert!((rigid.transpose() * k * rigid)[(0, 0)].abs() < 1e-10 * scale);
    let energy = (spin.transpose() * k * spin)[(0, 0)];
    assert!((energy - r.drilling * frame.area).abs() < 1e-10 * energy, "{energy} vs {}", r.drilling * frame.area);
}

#[test]
fn matrices_are_invariant_under_rigid_rotation() {
    let rotation = Rotation3::from_euler_angles(0.4, -0.7, 1.1);
    let section = ShellSection {
        material: ShellMaterial::Orthotropic {
            youngs_modulus_1: 3.0e10,
            youngs_modulus_2: 1.0e10,
            poisson_ratio_12: 0.25,
            shear_modulus_12: 5.0e9,
            shear_modulus_13: 4.0e9,
            shear_modulus_23: 3.0e9,
            axis_1: [1.0, 0.5, 0.0],
        },
        prestress: Some(MembranePrestress { force_x: 1e5, force_y: -2e4, force_xy: 3e4, x_axis: [0.0, 1.0, 0.0] }),
        ..steel(0.05)
    };
    for positions in [&QUAD[..], &TRIANGLE[..]] {
        let rotate = |x: &[f64; 3]| {
            let y = rotation * Vector3::from(*x) + Vector3::new(3.0, -1.0, 2.0);
            [y.x, y.y, y.z]
        };
        let moved: Vec<[f64; 3]> = positions.iter().map(rotate).collect();
        let mut rotated_section = section;
        if let ShellMaterial::Orthotropic { axis_1, .. } = &mut rotated_section.material {
            let a = rotation * Vector3::from(*axis_1);
            *axis_1 = [a.x, a.y, a.z];
        }
        if let Some(prestress) = &mut rotated_section.prestress {
            let a = rotation * Vector3::from(prestress.x_axis);
            prestress.x_axis = [a.x, a.y, a.z];
        }
        for kind in [MassKind::Consistent, MassKind::Lumped] {
            let (ka, ma) = shell_global_matrices(positions, &section, kind).unwrap();
            let (kb, mb) = shell_global_matrices(&moved, &rotated_section, kind).unwrap();
            let n = ka.nrows();
            let mut q = DMatrix::<f64>::zeros(n, n);
            for block in 0..n / 3 {
                q.fixed_view_mut::<3, 3>(3 * block, 3 * block).copy_from(rotation.matrix());
            }
            // K_b = Q K_a Qᵀ for displacements rotated with the element.
            let expected_k = &q * &ka * q.transpose();
            let expected_m = &q * &ma * q.transpose();
            assert!((&kb - &expected_k).abs().max() < 1e-10 * ka.abs().max());
            assert!((&mb - &expected_m).abs().max() < 1e-10 * ma.abs().max());
        }
    }
}

#[test]
fn mass_totals_and_lumped_diagonal() {
    let section = steel(0.05);
    for positions in [&QUAD[..], &TRIANGLE[..]] {
        let frame = shell_frame(positions).unwrap();
        let expected = 7850.0 * 0.05 * frame.area;
        for kind in [MassKind::Consistent, MassKind::Lumped] {
            let (_, m) = shell_global_matrices(positions, &section, kind).unwrap();
            let n = m.nrows();
            for direction in 0..3 {
                let u = DMatrix::<f64>::from_fn(n, 1, |row, _| if row % 6 == direction { 1.0 } else { 0.0 });
                let total = (u.transpose() * &m * &u)[(0, 0)];
                assert!((total - expected).abs() < 1e-12 * expected, "{kind:?}: {total} vs {expected}");
            }
            if kind == MassKind::Lumped {
                // Off the diagonal only the round-off of Rᵀ (c I) R.
                let scale = m.abs().max();
                let off_diagonal =
                    m.iter().enumerate().filter(|(i, v)| i % (n + 1) != 0 && v.abs() > 1e-14 * scale).count();
                assert_eq!(off_diagonal, 0);
                let rotary: f64 = (0..n).filter(|i| i % 6 >= 3).map(|i| m[(i, i)]).sum();
                let expected_rotary = 3.0 * 7850.0 * 0.05f64.powi(3) / 12.0 * frame.area;
                assert!((rotary - expected_rotary).abs() < 1e-12 * expected_rotary);
            }
        }
    }
}

#[test]
fn orthotropic_rotation_by_ninety_degrees_swaps_axes() {
    let section = ShellSection {
        material: ShellMaterial::Orthotropic {
            youngs_modulus_1: 3.0e10,
            youngs_modulus_2: 1.0e10,
            poisson_ratio_12: 0.3,
            shear_modulus_12: 5.0e9,
            shear_modulus_13: 4.0e9,
            shear_modulus_23: 3.0e9,
            axis_1: [1.0, 0.0, 0.0],
        },
        ..steel(1.0)
    };
    let a = section.rigidities(0.0, 0.0);
    let b = section.rigidities(std::f64::consts::FRAC_PI_2, 0.0);
    assert!((a.membrane[(0, 0)] - b.membrane[(1, 1)]).abs() < 1e-6 * a.membrane[(0, 0)]);
    assert!((a.membrane[(0, 1)] - b.membrane[(0, 1)]).abs() < 1e-6 * a.membrane[(0, 0)]);
    assert!((a.shear[(0, 0)] - b.shear[(1, 1)]).abs() < 1e-6 * a.shear[(0, 0)]);
    // ν₁₂ E₂ / (1 − ν₁₂ ν₂₁) is the coupling term.
    let nu21 = 0.3 * 1.0e10 / 3.0e10;
    assert!((a.membrane[(0, 1)] - 0.3 * 1.0e10 / (1.0 - 0.3 * nu21)).abs() < 1e-3);
}

#[test]
fn geometric_stiffness_of_a_uniform_slope_is_n_times_area() {
    // w = x (unit slope): energy ½ ∫ N_x (∂w/∂x)² dA → wᵀ K_g w = N_x A.
    let frame = shell_frame(&QUAD).unwrap();
    let xy: [[f64; 2]; 4] = std::array::from_fn(|i| frame.local[i]);
    let prestress = Matrix2::new(2.0e5, 0.0, 0.0, 0.0);
    let kg = quad_geometric_stiffness(&xy, &prestress);
    let w = SMatrix::<f64, 4, 1>::from_fn(|i, _| xy[i][0]);
    let energy = (w.transpose() * kg * w)[(0, 0)];
    assert!((energy - 2.0e5 * frame.area).abs() < 1e-9 * energy);
    let xy3: [[f64; 2]; 3] = std::array::from_fn(|i| shell_frame(&TRIANGLE).unwrap().local[i]);
    let kg3 = triangle_geometric_stiffness(&xy3, &prestress);
    let w3 = SMatrix::<f64, 3, 1>::from_fn(|i, _| xy3[i][0]);
    let energy3 = (w3.transpose() * kg3 * w3)[(0, 0)];
    assert!((energy3 - 2.0e5 * triangle_area(&xy3)).abs() < 1e-9 * energy3);
}

#[test]
fn frame_rejects_bad_geometry() {
    let collinear = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    assert!(matches!(shell_frame(&collinear), Err(ShellGeometryError::ZeroArea { .. })));
    let dart = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.0, 2.0, 0.0]];
    assert!(matches!(shell_frame(&dart), Err(ShellGeometryError::Degenerate { corner: 2 })));
    let warped = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.3], [1.0, 1.0, 0.0], [0.0, 1.0, 0.3]];
    assert!(matches!(shell_frame(&warped), Err(ShellGeometryError::Warped { .. })));
    let bow_tie = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]];
    assert!(shell_frame(&bow_tie).is_err());
}
