//! The three-node flat triangle in its local plane: Allman (1984) membrane with drilling
//! rotations plus the Hughes-Brezzi penalty (which also removes Allman's spurious
//! equal-rotation mode), discrete Kirchhoff (DKT) plate bending (Batoz, Bathe & Ho 1980),
//! geometric stiffness of a membrane prestress, consistent and lumped mass.
//!
//! DKT rather than MITC3: a triangle with constant tangential shear along each edge (MITC3)
//! has one Kirchhoff constraint per edge, about as many as its mesh has DOFs, and locked on the
//! thin-plate tests (a clamped 4 × 4 plate at 24 times its frequency). DKT imposes the
//! Kirchhoff constraints exactly and has no transverse shear energy: it is a thin-plate element
//! (no shear deformation), which suits bridge decks and webs (t / span well below 1/10).
//!
//! Nodes are numbered counter-clockwise about the local normal z; area coordinates
//! (r, s) = (0, 0), (1, 0), (0, 1). Local DOFs per node: (u, v, w, θx, θy, θz).

use nalgebra::{Matrix2, SMatrix, Vector2};

use super::material::ShellRigidities;
use super::quad::allman_edge;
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

/// Rows ∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y (9-vectors over (u, v, θz) per node) of Allman's field at
/// area coordinates (r, s).
fn membrane_gradients(xy: &[[f64; 2]; 3], r: f64, s: f64) -> [SMatrix<f64, 1, 9>; 4] {
    let inverse = jacobian(xy).try_inverse().unwrap_or_else(Matrix2::zeros);
    let (dx, dy) = linear_derivatives(&inverse);
    let edges: [[f64; 2]; 3] = std::array::from_fn(|k| allman_edge(xy[k], xy[(k + 1) % 3]));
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
    rows
}

/// Membrane strains (εx, εy, γxy) at (r, s) over (u, v, θz) per node.
fn membrane_strain(xy: &[[f64; 2]; 3], r: f64, s: f64) -> SMatrix<f64, 3, 9> {
    let [ux, uy, vx, vy] = membrane_gradients(xy, r, s);
    let mut b = SMatrix::<f64, 3, 9>::zeros();
    b.set_row(0, &ux);
    b.set_row(1, &vy);
    b.set_row(2, &(uy + vx));
    b
}

/// Membrane stiffness (9 × 9) over (u, v, θz) per node: Allman's quadratic field
/// u = Σ Lᵢ uᵢ + Σₖ 4 Lᵢ Lⱼ (lₖ/8)(θⱼ − θᵢ) nₖ plus the penalty γ t ∫ (θz − ω)² dA, both
/// integrated exactly by the mid-side rule.
pub fn triangle_membrane_stiffness(xy: &[[f64; 2]; 3], rigidities: &ShellRigidities) -> SMatrix<f64, 9, 9> {
    let area = triangle_area(xy);
    let mut k = SMatrix::<f64, 9, 9>::zeros();
    for [r, s] in MIDSIDES {
        let b = membrane_strain(xy, r, s);
        let weight = area / 3.0;
        k += b.transpose() * rigidities.membrane * b * weight;
        let [_, uy, vx, _] = membrane_gradients(xy, r, s);
        let mut penalty = (vx - uy) * 0.5;
        for (i, l) in [1.0 - r - s, r, s].into_iter().enumerate() {
            penalty[3 * i + 2] -= l;
        }
        k += penalty.transpose() * penalty * (rigidities.drilling * weight);
    }
    k
}

/// Quadratic six-node shape functions (corners 1-3, mid-sides 4 on 2-3, 5 on 3-1, 6 on 1-2)
/// and their derivatives with respect to r and s.
fn quadratic(r: f64, s: f64) -> ([f64; 6], [f64; 6]) {
    let l = 1.0 - r - s;
    let dr = [-(4.0 * l - 1.0), 4.0 * r - 1.0, 0.0, 4.0 * s, -4.0 * s, 4.0 * (l - r)];
    let ds = [-(4.0 * l - 1.0), 0.0, 4.0 * s - 1.0, 4.0 * r, 4.0 * (l - s), -4.0 * r];
    (dr, ds)
}

/// The DKT side coefficients (Batoz, Bathe & Ho 1980, Appendix) of sides 4 (2-3), 5 (3-1) and
/// 6 (1-2), with x_ij = x_i − x_j, and the inverse Jacobian.
struct Dkt {
    a: [f64; 3],
    b: [f64; 3],
    c: [f64; 3],
    d: [f64; 3],
    e: [f64; 3],
    inverse: Matrix2<f64>,
}

impl Dkt {
    fn new(xy: &[[f64; 2]; 3]) -> Dkt {
        let sides = [(1, 2), (2, 0), (0, 1)];
        let mut dkt = Dkt {
            a: [0.0; 3],
            b: [0.0; 3],
            c: [0.0; 3],
            d: [0.0; 3],
            e: [0.0; 3],
            inverse: jacobian(xy).try_inverse().unwrap_or_else(Matrix2::zeros),
        };
        for (k, (i, jn)) in sides.iter().enumerate() {
            let x = xy[*i][0] - xy[*jn][0];
            let y = xy[*i][1] - xy[*jn][1];
            let l2 = x * x + y * y;
            dkt.a[k] = -x / l2;
            dkt.b[k] = 0.75 * x * y / l2;
            dkt.c[k] = (0.25 * x * x - 0.5 * y * y) / l2;
            dkt.d[k] = -y / l2;
            dkt.e[k] = (0.25 * y * y - 0.5 * x * x) / l2;
        }
        dkt
    }

    /// H_x (β_x = θy) and H_y (β_y = −θx), linear in the six quadratic functions `n` (or in
    /// their derivatives).
    fn h(&self, n: &[f64; 6]) -> (SMatrix<f64, 1, 9>, SMatrix<f64, 1, 9>) {
        let Dkt { a, b, c, d, e, .. } = self;
        let (n4, n5, n6) = (n[3], n[4], n[5]);
        let hx = SMatrix::<f64, 1, 9>::from_row_slice(&[
            1.5 * (a[2] * n6 - a[1] * n5),
            b[1] * n5 + b[2] * n6,
            n[0] - c[1] * n5 - c[2] * n6,
            1.5 * (a[0] * n4 - a[2] * n6),
            b[2] * n6 + b[0] * n4,
            n[1] - c[2] * n6 - c[0] * n4,
            1.5 * (a[1] * n5 - a[0] * n4),
            b[0] * n4 + b[1] * n5,
            n[2] - c[0] * n4 - c[1] * n5,
        ]);
        let hy = SMatrix::<f64, 1, 9>::from_row_slice(&[
            1.5 * (d[2] * n6 - d[1] * n5),
            -n[0] + e[1] * n5 + e[2] * n6,
            -b[1] * n5 - b[2] * n6,
            1.5 * (d[0] * n4 - d[2] * n6),
            -n[1] + e[2] * n6 + e[0] * n4,
            -b[2] * n6 - b[0] * n4,
            1.5 * (d[1] * n5 - d[0] * n4),
            -n[2] + e[0] * n4 + e[1] * n5,
            -b[0] * n4 - b[1] * n5,
        ]);
        (hx, hy)
    }

    /// Curvatures (κx, κy, κxy) at area coordinates (r, s) over (w, θx, θy) per node.
    fn curvature(&self, r: f64, s: f64) -> SMatrix<f64, 3, 9> {
        let inverse = &self.inverse;
        let (dr, ds) = quadratic(r, s);
        let (hx_r, hy_r) = self.h(&dr);
        let (hx_s, hy_s) = self.h(&ds);
        let hx_x = hx_r * inverse[(0, 0)] + hx_s * inverse[(0, 1)];
        let hx_y = hx_r * inverse[(1, 0)] + hx_s * inverse[(1, 1)];
        let hy_x = hy_r * inverse[(0, 0)] + hy_s * inverse[(0, 1)];
        let hy_y = hy_r * inverse[(1, 0)] + hy_s * inverse[(1, 1)];
        let mut curvature = SMatrix::<f64, 3, 9>::zeros();
        curvature.set_row(0, &hx_x);
        curvature.set_row(1, &hy_y);
        curvature.set_row(2, &(hx_y + hy_x));
        curvature
    }
}

/// Plate stiffness (9 × 9) over (w, θx, θy) per node: the discrete Kirchhoff triangle (DKT;
/// Batoz, Bathe & Ho 1980, eqs. for H_x, H_y in their Appendix): the normal rotations
/// β = (θy, −θx) are quadratic, the Kirchhoff constraint γ = ∇w + β = 0 holds at the corners and
/// along the edges at their mid-points, so the element has no transverse shear energy and cannot
/// lock. Curvatures are linear; the mid-side rule integrates the energy exactly.
pub fn triangle_plate_stiffness(xy: &[[f64; 2]; 3], rigidities: &ShellRigidities) -> SMatrix<f64, 9, 9> {
    let area = triangle_area(xy);
    let dkt = Dkt::new(xy);
    let mut k = SMatrix::<f64, 9, 9>::zeros();
    for [r, s] in MIDSIDES {
        let curvature = dkt.curvature(r, s);
        k += curvature.transpose() * rigidities.bending * curvature * (area / 3.0);
    }
    k
}

/// The strain operators of the triangle at its centroid, over its local DOFs: membrane strains
/// (εx, εy, γxy) over (u, v, θz) per node and DKT curvatures (κx, κy, κxy) over (w, θx, θy) per
/// node (DKT has no transverse shear strain).
pub(super) fn triangle_centroid_strains(xy: &[[f64; 2]; 3]) -> (SMatrix<f64, 3, 9>, SMatrix<f64, 3, 9>) {
    let third = 1.0 / 3.0;
    (membrane_strain(xy, third, third), Dkt::new(xy).curvature(third, third))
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
