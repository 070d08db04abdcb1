//! The four-node flat quadrilateral in its local plane: Allman-type membrane with drilling
//! rotations and a Hughes-Brezzi penalty (Ibrahimbegović, Taylor & Wilson 1990), MITC4
//! Reissner-Mindlin plate bending (Dvorkin & Bathe 1984), geometric stiffness of a membrane
//! prestress, consistent and lumped mass.
//!
//! Nodes are numbered counter-clockwise about the local normal z; natural coordinates
//! (ξ, η) = (−1, −1), (1, −1), (1, 1), (−1, 1). Local DOFs per node: (u, v, w, θx, θy, θz).

use nalgebra::{Matrix2, SMatrix, Vector2};

use super::material::ShellRigidities;
use super::{Matrix24, place_membrane, place_plate};
use crate::fem::model::MassKind;

/// Natural coordinates of the corners.
const CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];

/// 2 × 2 Gauss points (ξ or η) and weight 1 each.
const GAUSS_2: [f64; 2] = [-0.577_350_269_189_625_8, 0.577_350_269_189_625_8];

/// 3 × 3 Gauss points and weights.
const GAUSS_3: [(f64, f64); 3] =
    [(-0.774_596_669_241_483_4, 5.0 / 9.0), (0.0, 8.0 / 9.0), (0.774_596_669_241_483_4, 5.0 / 9.0)];

/// Bilinear shape functions and their natural derivatives at (ξ, η).
fn shape(xi: f64, eta: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let mut n = [0.0; 4];
    let mut dxi = [0.0; 4];
    let mut deta = [0.0; 4];
    for (i, [xi_i, eta_i]) in CORNERS.iter().enumerate() {
        n[i] = 0.25 * (1.0 + xi * xi_i) * (1.0 + eta * eta_i);
        dxi[i] = 0.25 * xi_i * (1.0 + eta * eta_i);
        deta[i] = 0.25 * eta_i * (1.0 + xi * xi_i);
    }
    (n, dxi, deta)
}

/// Jacobian [[x,ξ, y,ξ], [x,η, y,η]].
fn jacobian(xy: &[[f64; 2]; 4], dxi: &[f64; 4], deta: &[f64; 4]) -> Matrix2<f64> {
    let mut j = Matrix2::zeros();
    for i in 0..4 {
        j[(0, 0)] += dxi[i] * xy[i][0];
        j[(0, 1)] += dxi[i] * xy[i][1];
        j[(1, 0)] += deta[i] * xy[i][0];
        j[(1, 1)] += deta[i] * xy[i][1];
    }
    j
}

/// A quadrature point: shape functions, Cartesian derivatives, Jacobian and weight × det J.
struct Point {
    n: [f64; 4],
    dx: [f64; 4],
    dy: [f64; 4],
    inverse: Matrix2<f64>,
    xi: f64,
    eta: f64,
    weight: f64,
}

fn point(xy: &[[f64; 2]; 4], xi: f64, eta: f64, weight: f64) -> Point {
    let (n, dxi, deta) = shape(xi, eta);
    let j = jacobian(xy, &dxi, &deta);
    let det = j.determinant();
    let inverse = j.try_inverse().unwrap_or_else(Matrix2::zeros);
    let mut dx = [0.0; 4];
    let mut dy = [0.0; 4];
    for i in 0..4 {
        let d = inverse * Vector2::new(dxi[i], deta[i]);
        dx[i] = d[0];
        dy[i] = d[1];
    }
    Point { n, dx, dy, inverse, xi, eta, weight: weight * det }
}

fn gauss_2x2(xy: &[[f64; 2]; 4]) -> impl Iterator<Item = Point> + '_ {
    GAUSS_2.iter().flat_map(move |eta| GAUSS_2.iter().map(move |xi| point(xy, *xi, *eta, 1.0)))
}

fn gauss_3x3(xy: &[[f64; 2]; 4]) -> impl Iterator<Item = Point> + '_ {
    GAUSS_3.iter().flat_map(move |(eta, we)| GAUSS_3.iter().map(move |(xi, wx)| point(xy, *xi, *eta, wx * we)))
}

/// Edge-bubble (serendipity mid-side) functions of the four edges k = (k → k+1) and their
/// natural derivatives: value 1 at the edge's mid-point, 0 at the corners and other mid-points.
fn bubbles(xi: f64, eta: f64) -> [[f64; 3]; 4] {
    [
        [0.5 * (1.0 - xi * xi) * (1.0 - eta), -xi * (1.0 - eta), -0.5 * (1.0 - xi * xi)],
        [0.5 * (1.0 + xi) * (1.0 - eta * eta), 0.5 * (1.0 - eta * eta), -(1.0 + xi) * eta],
        [0.5 * (1.0 - xi * xi) * (1.0 + eta), -xi * (1.0 + eta), 0.5 * (1.0 - xi * xi)],
        [0.5 * (1.0 - xi) * (1.0 - eta * eta), -0.5 * (1.0 - eta * eta), -(1.0 - xi) * eta],
    ]
}

/// Allman coefficients of edge i → j: the mid-side displacement added by the drilling rotations
/// is (l/8)(θj − θi) n with n the outward unit normal (Allman 1984; Ibrahimbegović et al. 1990).
pub(super) fn allman_edge(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    // (l/8) n = (l/8)(dy, −dx)/l.
    [dy / 8.0, -dx / 8.0]
}

/// Rows ∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y (12-vectors over (u, v, θz) per node) of the Allman-type
/// field at a point; `edges` are the Allman coefficients of the four edges.
fn membrane_gradients(p: &Point, edges: &[[f64; 2]; 4]) -> [SMatrix<f64, 1, 12>; 4] {
    let mut rows = [SMatrix::<f64, 1, 12>::zeros(); 4];
    for i in 0..4 {
        rows[0][3 * i] = p.dx[i];
        rows[1][3 * i] = p.dy[i];
        rows[2][3 * i + 1] = p.dx[i];
        rows[3][3 * i + 1] = p.dy[i];
    }
    for (k, [_, bubble_xi, bubble_eta]) in bubbles(p.xi, p.eta).into_iter().enumerate() {
        let d = p.inverse * Vector2::new(bubble_xi, bubble_eta);
        let (i, j) = (k, (k + 1) % 4);
        for (sign, node) in [(-1.0, i), (1.0, j)] {
            rows[0][3 * node + 2] += sign * d[0] * edges[k][0];
            rows[1][3 * node + 2] += sign * d[1] * edges[k][0];
            rows[2][3 * node + 2] += sign * d[0] * edges[k][1];
            rows[3][3 * node + 2] += sign * d[1] * edges[k][1];
        }
    }
    rows
}

/// Membrane strains (εx, εy, γxy) from the gradient rows.
fn membrane_strain([ux, _, _, vy]: &[SMatrix<f64, 1, 12>; 4], uy_plus_vx: SMatrix<f64, 1, 12>) -> SMatrix<f64, 3, 12> {
    let mut b = SMatrix::<f64, 3, 12>::zeros();
    b.set_row(0, ux);
    b.set_row(1, vy);
    b.set_row(2, &uy_plus_vx);
    b
}

fn allman_edges(xy: &[[f64; 2]; 4]) -> [[f64; 2]; 4] {
    std::array::from_fn(|k| allman_edge(xy[k], xy[(k + 1) % 4]))
}

/// Membrane stiffness (12 × 12) over (u, v, θz) per node, N/m and N units: Allman-type field
/// u = Σ Nᵢ uᵢ + Σₖ Mₖ (lₖ/8)(θⱼ − θᵢ) nₖ, 3 × 3 Gauss, plus the penalty γ t ∫ (θz − ω)² dA
/// with ω = ½ (∂v/∂x − ∂u/∂y), 2 × 2 Gauss.
pub fn quad_membrane_stiffness(xy: &[[f64; 2]; 4], rigidities: &ShellRigidities) -> SMatrix<f64, 12, 12> {
    let edges = allman_edges(xy);
    let mut k = SMatrix::<f64, 12, 12>::zeros();
    for p in gauss_3x3(xy) {
        let rows = membrane_gradients(&p, &edges);
        let b = membrane_strain(&rows, rows[1] + rows[2]);
        k += b.transpose() * rigidities.membrane * b * p.weight;
    }
    for p in gauss_2x2(xy) {
        let [_, uy, vx, _] = membrane_gradients(&p, &edges);
        let mut penalty = (vx - uy) * 0.5;
        for i in 0..4 {
            penalty[3 * i + 2] -= p.n[i];
        }
        k += penalty.transpose() * penalty * (rigidities.drilling * p.weight);
    }
    k
}

/// Adds to a 12-vector over (w, θx, θy) per node the covariant transverse shear of edge i → j
/// sampled at its mid-point: `scale` (∂w along the edge) + `scale` β_mid · (xⱼ − xᵢ), with
/// β = (θy, −θx) the rotation of the normal (γ = ∇w + β).
fn edge_shear(row: &mut SMatrix<f64, 1, 12>, i: usize, j: usize, a: [f64; 2], b: [f64; 2], scale: f64) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    row[3 * i] -= scale;
    row[3 * j] += scale;
    for node in [i, j] {
        row[3 * node + 2] += 0.5 * scale * dx;
        row[3 * node + 1] -= 0.5 * scale * dy;
    }
}

/// Bending curvature rows (κx, κy, κxy) over (w, θx, θy) per node from the Cartesian
/// derivatives of the rotations: κx = ∂θy/∂x, κy = −∂θx/∂y, κxy = ∂θy/∂y − ∂θx/∂x.
fn curvature(dx: &[f64; 4], dy: &[f64; 4]) -> SMatrix<f64, 3, 12> {
    let mut b = SMatrix::<f64, 3, 12>::zeros();
    for i in 0..4 {
        b[(0, 3 * i + 2)] = dx[i];
        b[(1, 3 * i + 1)] = -dy[i];
        b[(2, 3 * i + 2)] = dy[i];
        b[(2, 3 * i + 1)] = -dx[i];
    }
    b
}

/// The MITC4 covariant transverse shears tied at the edge mid-points: B (γ_ξ on edge 0→1,
/// η = −1), D (γ_ξ on edge 3→2, η = +1), A (γ_η on edge 0→3, ξ = −1), C (γ_η on edge 1→2, ξ = +1).
fn mitc_tied_shears(xy: &[[f64; 2]; 4]) -> [SMatrix<f64, 1, 12>; 4] {
    let mut tied = [SMatrix::<f64, 1, 12>::zeros(); 4];
    edge_shear(&mut tied[0], 0, 1, xy[0], xy[1], 0.5);
    edge_shear(&mut tied[1], 3, 2, xy[3], xy[2], 0.5);
    edge_shear(&mut tied[2], 0, 3, xy[0], xy[3], 0.5);
    edge_shear(&mut tied[3], 1, 2, xy[1], xy[2], 0.5);
    tied
}

/// Cartesian transverse shear strains (γxz, γyz) at a point from the tied values, interpolated
/// linearly across (γ_ξ in η, γ_η in ξ), γ_cart = J⁻¹ (γ_ξ, γ_η).
fn mitc_shear(tied: &[SMatrix<f64, 1, 12>; 4], p: &Point) -> SMatrix<f64, 2, 12> {
    let gamma_xi = tied[0] * (0.5 * (1.0 - p.eta)) + tied[1] * (0.5 * (1.0 + p.eta));
    let gamma_eta = tied[2] * (0.5 * (1.0 - p.xi)) + tied[3] * (0.5 * (1.0 + p.xi));
    let mut natural = SMatrix::<f64, 2, 12>::zeros();
    natural.set_row(0, &gamma_xi);
    natural.set_row(1, &gamma_eta);
    p.inverse * natural
}

/// Plate stiffness (12 × 12) over (w, θx, θy) per node: bending (2 × 2 Gauss) and MITC4
/// assumed transverse shear: γ_ξ tied at the mid-points of edges η = ∓1, γ_η at ξ = ∓1,
/// interpolated linearly across, then γ_cart = J⁻¹ (γ_ξ, γ_η) (Dvorkin & Bathe 1984).
pub fn quad_plate_stiffness(xy: &[[f64; 2]; 4], rigidities: &ShellRigidities) -> SMatrix<f64, 12, 12> {
    let tied = mitc_tied_shears(xy);
    let mut k = SMatrix::<f64, 12, 12>::zeros();
    for p in gauss_2x2(xy) {
        let b = curvature(&p.dx, &p.dy);
        k += b.transpose() * rigidities.bending * b * p.weight;
        let shear = mitc_shear(&tied, &p);
        k += shear.transpose() * rigidities.shear * shear * p.weight;
    }
    k
}

/// The strain operators of the quadrilateral at its centre (ξ = η = 0), over its local DOFs:
/// membrane strains (εx, εy, γxy) over (u, v, θz) per node, curvatures (κx, κy, κxy) and MITC4
/// transverse shears (γxz, γyz) over (w, θx, θy) per node. The centre is where the gradients
/// of a bilinear field are superconvergent on rectangular elements.
pub(super) fn quad_centre_strains(
    xy: &[[f64; 2]; 4],
) -> (SMatrix<f64, 3, 12>, SMatrix<f64, 3, 12>, SMatrix<f64, 2, 12>) {
    let p = point(xy, 0.0, 0.0, 1.0);
    let rows = membrane_gradients(&p, &allman_edges(xy));
    let membrane = membrane_strain(&rows, rows[1] + rows[2]);
    (membrane, curvature(&p.dx, &p.dy), mitc_shear(&mitc_tied_shears(xy), &p))
}

/// Geometric stiffness (4 × 4, over w per node, N/m) of a uniform membrane prestress N (N/m):
/// ∫ ∇Nᵢ · N ∇Nⱼ dA, 2 × 2 Gauss.
pub fn quad_geometric_stiffness(xy: &[[f64; 2]; 4], prestress: &Matrix2<f64>) -> SMatrix<f64, 4, 4> {
    let mut k = SMatrix::<f64, 4, 4>::zeros();
    for p in gauss_2x2(xy) {
        let g = SMatrix::<f64, 2, 4>::from_row_slice(&[p.dx, p.dy].concat());
        k += g.transpose() * prestress * g * p.weight;
    }
    k
}

/// ∫ Nᵢ Nⱼ dA (m²), exact by 2 × 2 Gauss (degree 3 per direction).
pub fn quad_shape_product(xy: &[[f64; 2]; 4]) -> SMatrix<f64, 4, 4> {
    let mut m = SMatrix::<f64, 4, 4>::zeros();
    for p in gauss_2x2(xy) {
        let n = SMatrix::<f64, 1, 4>::from_row_slice(&p.n);
        m += n.transpose() * n * p.weight;
    }
    m
}

/// Local stiffness (24 × 24) of the quadrilateral with local node coordinates `xy` (m):
/// membrane with drilling + MITC4 plate + geometric stiffness of the prestress.
pub fn quad_local_stiffness(xy: &[[f64; 2]; 4], rigidities: &ShellRigidities) -> Matrix24 {
    let mut k = Matrix24::zeros();
    place_membrane(&mut k, &quad_membrane_stiffness(xy, rigidities));
    let mut plate = quad_plate_stiffness(xy, rigidities);
    let geometric = quad_geometric_stiffness(xy, &rigidities.prestress);
    for a in 0..4 {
        for b in 0..4 {
            plate[(3 * a, 3 * b)] += geometric[(a, b)];
        }
    }
    place_plate(&mut k, &plate);
    k
}

/// Local mass (24 × 24) of the quadrilateral: consistent ρt ∫ Nᵢ Nⱼ dA on the three
/// translations and ρt³/12 ∫ Nᵢ Nⱼ dA on the three rotations; lumped puts the row sums
/// ρt ∫ Nᵢ dA and ρt³/12 ∫ Nᵢ dA on the diagonal.
pub fn quad_local_mass(xy: &[[f64; 2]; 4], rigidities: &ShellRigidities, kind: MassKind) -> Matrix24 {
    super::local_mass(&quad_shape_product(xy), rigidities, kind)
}
