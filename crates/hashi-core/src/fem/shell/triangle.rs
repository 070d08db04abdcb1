//! The three-node flat triangle in its local plane: Allman (1984) membrane with drilling
//! rotations plus the Hughes-Brezzi penalty (which also removes Allman's spurious
//! equal-rotation mode), MITC3 Reissner-Mindlin plate bending (Lee & Bathe 2004: constant
//! covariant tangential shear along each edge), geometric stiffness of a membrane prestress,
//! consistent and lumped mass.
//!
//! Nodes are numbered counter-clockwise about the local normal z; area coordinates
//! (r, s) = (0, 0), (1, 0), (0, 1). Local DOFs per node: (u, v, w, θx, θy, θz).

use nalgebra::{Matrix2, SMatrix, Vector2};

use super::material::ShellRigidities;
use super::quad::{allman_edge, edge_shear};
use super::{Matrix18, place_membrane, place_plate};
use crate::fem::model::MassKind;

/// Mid-side points (r, s) of the three edges, the exact rule for quadratics (weights A/3).
const MIDSIDES: [[f64; 2]; 3] = [[0.5, 0.0], [0.5, 0.5], [0.0, 0.5]];

/// Jacobian [[x,r, y,r], [x,s, y,s]] (constant).
fn jacobian(xy: &[[f64; 2]; 3]) -> Matrix2<f64> {
    Matrix2::new(xy[1][0] - xy[0][0], xy[1][1] - xy[0][1], xy[2][0] - xy[0][0], xy[2][1] - xy[0][1])
}

/// Area (m², positive for counter-clockwise nodes).
pub fn triangle_area(xy: &[[f64; 2]; 3]) -> f64 {
    0.5 * jacobian(xy).determinant()
}

/// Cartesian derivatives of the linear shape functions (constant), from the inverse Jacobian.
fn linear_derivatives(inverse: &Matrix2<f64>) -> ([f64; 3], [f64; 3]) {
    let natural = [[-1.0, -1.0], [1.0, 0.0], [0.0, 1.0]];
    let mut dx = [0.0; 3];
    let mut dy = [0.0; 3];
    for i in 0..3 {
        let d = inverse * Vector2::new(natural[i][0], natural[i][1]);
        dx[i] = d[0];
        dy[i] = d[1];
    }
    (dx, dy)
}

/// Membrane stiffness (9 × 9) over (u, v, θz) per node: Allman's quadratic field
/// u = Σ Lᵢ uᵢ + Σₖ 4 Lᵢ Lⱼ (lₖ/8)(θⱼ − θᵢ) nₖ plus the penalty γ t ∫ (θz − ω)² dA, both
/// integrated exactly by the mid-side rule.
pub fn triangle_membrane_stiffness(xy: &[[f64; 2]; 3], rigidities: &ShellRigidities) -> SMatrix<f64, 9, 9> {
    let j = jacobian(xy);
    let area = 0.5 * j.determinant();
    let inverse = j.try_inverse().unwrap_or_else(Matrix2::zeros);
    let (dx, dy) = linear_derivatives(&inverse);
    let edges: [[f64; 2]; 3] = std::array::from_fn(|k| allman_edge(xy[k], xy[(k + 1) % 3]));
    let mut k = SMatrix::<f64, 9, 9>::zeros();
    for [r, s] in MIDSIDES {
        let l = [1.0 - r - s, r, s];
        let mut rows = [SMatrix::<f64, 1, 9>::zeros(); 4];
        for i in 0..3 {
            rows[0][3 * i] = dx[i];
            rows[1][3 * i] = dy[i];
            rows[2][3 * i + 1] = dx[i];
            rows[3][3 * i + 1] = dy[i];
        }
        for edge in 0..3 {
            let (i, jn) = (edge, (edge + 1) % 3);
            // ∇(4 Lᵢ Lⱼ) = 4 (Lⱼ ∇Lᵢ + Lᵢ ∇Lⱼ).
            let bx = 4.0 * (l[jn] * dx[i] + l[i] * dx[jn]);
            let by = 4.0 * (l[jn] * dy[i] + l[i] * dy[jn]);
            for (sign, node) in [(-1.0, i), (1.0, jn)] {
                rows[0][3 * node + 2] += sign * bx * edges[edge][0];
                rows[1][3 * node + 2] += sign * by * edges[edge][0];
                rows[2][3 * node + 2] += sign * bx * edges[edge][1];
                rows[3][3 * node + 2] += sign * by * edges[edge][1];
            }
        }
        let [ux, uy, vx, vy] = rows;
        let mut b = SMatrix::<f64, 3, 9>::zeros();
        b.set_row(0, &ux);
        b.set_row(1, &vy);
        b.set_row(2, &(uy + vx));
        let weight = area / 3.0;
        k += b.transpose() * rigidities.membrane * b * weight;
        let mut penalty = (vx - uy) * 0.5;
        for i in 0..3 {
            penalty[3 * i + 2] -= l[i];
        }
        k += penalty.transpose() * penalty * (rigidities.drilling * weight);
    }
    k
}

/// Plate stiffness (9 × 9) over (w, θx, θy) per node: constant bending curvature and the MITC3
/// shear field ẽ_r = e_r⁽¹⁾ + c s, ẽ_s = e_s⁽²⁾ − c r, c = e_s⁽²⁾ − e_r⁽¹⁾ − e_q⁽³⁾, with the
/// covariant tangential shears e_r⁽¹⁾, e_s⁽²⁾, e_q⁽³⁾ tied at the mid-points of edges 1-2, 1-3
/// and 2-3 (so the tangential shear is constant along each edge).
pub fn triangle_plate_stiffness(xy: &[[f64; 2]; 3], rigidities: &ShellRigidities) -> SMatrix<f64, 9, 9> {
    let j = jacobian(xy);
    let area = 0.5 * j.determinant();
    let inverse = j.try_inverse().unwrap_or_else(Matrix2::zeros);
    let (dx, dy) = linear_derivatives(&inverse);
    let mut curvature = SMatrix::<f64, 3, 9>::zeros();
    for i in 0..3 {
        curvature[(0, 3 * i + 2)] = dx[i];
        curvature[(1, 3 * i + 1)] = -dy[i];
        curvature[(2, 3 * i + 2)] = dy[i];
        curvature[(2, 3 * i + 1)] = -dx[i];
    }
    let mut k = curvature.transpose() * rigidities.bending * curvature * area;
    let mut e_r = SMatrix::<f64, 1, 12>::zeros();
    let mut e_s = SMatrix::<f64, 1, 12>::zeros();
    let mut e_q = SMatrix::<f64, 1, 12>::zeros();
    edge_shear(&mut e_r, 0, 1, xy[0], xy[1], 1.0);
    edge_shear(&mut e_s, 0, 2, xy[0], xy[2], 1.0);
    edge_shear(&mut e_q, 1, 2, xy[1], xy[2], 1.0);
    let shrink = |row: SMatrix<f64, 1, 12>| SMatrix::<f64, 1, 9>::from_fn(|_, c| row[c]);
    let (e_r, e_s, e_q) = (shrink(e_r), shrink(e_s), shrink(e_q));
    let c = e_s - e_r - e_q;
    for [r, s] in MIDSIDES {
        let mut natural = SMatrix::<f64, 2, 9>::zeros();
        natural.set_row(0, &(e_r + c * s));
        natural.set_row(1, &(e_s - c * r));
        let shear = inverse * natural;
        k += shear.transpose() * rigidities.shear * shear * (area / 3.0);
    }
    k
}

/// Geometric stiffness (3 × 3, over w per node, N/m) of a uniform membrane prestress N (N/m).
pub fn triangle_geometric_stiffness(xy: &[[f64; 2]; 3], prestress: &Matrix2<f64>) -> SMatrix<f64, 3, 3> {
    let j = jacobian(xy);
    let area = 0.5 * j.determinant();
    let inverse = j.try_inverse().unwrap_or_else(Matrix2::zeros);
    let (dx, dy) = linear_derivatives(&inverse);
    let g = SMatrix::<f64, 2, 3>::from_row_slice(&[dx, dy].concat());
    g.transpose() * prestress * g * area
}

/// ∫ Lᵢ Lⱼ dA = A/12 (1 + δᵢⱼ) (m²).
pub fn triangle_shape_product(xy: &[[f64; 2]; 3]) -> SMatrix<f64, 3, 3> {
    let area = triangle_area(xy);
    SMatrix::<f64, 3, 3>::from_fn(|i, j| if i == j { area / 6.0 } else { area / 12.0 })
}

/// Local stiffness (18 × 18) of the triangle with local node coordinates `xy` (m).
pub fn triangle_local_stiffness(xy: &[[f64; 2]; 3], rigidities: &ShellRigidities) -> Matrix18 {
    let mut k = Matrix18::zeros();
    place_membrane(&mut k, &triangle_membrane_stiffness(xy, rigidities));
    let mut plate = triangle_plate_stiffness(xy, rigidities);
    let geometric = triangle_geometric_stiffness(xy, &rigidities.prestress);
    for a in 0..3 {
        for b in 0..3 {
            plate[(3 * a, 3 * b)] += geometric[(a, b)];
        }
    }
    place_plate(&mut k, &plate);
    k
}

/// Local mass (18 × 18) of the triangle; see [`super::quad::quad_local_mass`] for the terms.
pub fn triangle_local_mass(xy: &[[f64; 2]; 3], rigidities: &ShellRigidities, kind: MassKind) -> Matrix18 {
    super::local_mass(&triangle_shape_product(xy), rigidities, kind)
}
