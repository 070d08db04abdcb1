//! Flat shell elements: a four-node quadrilateral and a three-node triangle, each a membrane
//! with drilling rotations plus a Reissner-Mindlin plate, on one flat facet with its own local
//! frame, six DOFs per node in global axes (ux, uy, uz, rx, ry, rz).
//!
//! - Membrane: Allman-type interpolation (the drilling rotations add a quadratic normal
//!   displacement (l/8)(θⱼ − θᵢ) along each edge; Allman 1984 for the triangle, Ibrahimbegović,
//!   Taylor & Wilson 1990 for the quadrilateral) with the Hughes-Brezzi (1989) penalty
//!   γ t ∫ (θz − ω)² dA, γ = G₁₂ ([`DRILLING_PENALTY_FRACTION`]), ω = ½ (∂v/∂x − ∂u/∂y).
//! - Plate: MITC4 (Dvorkin & Bathe 1984) for the quadrilateral, Reissner-Mindlin with assumed
//!   covariant transverse shear tied at edge mid-points (thin plates do not lock; shear
//!   correction 5/6); the discrete Kirchhoff triangle DKT (Batoz, Bathe & Ho 1980) for the
//!   triangle (thin plate, no transverse shear deformation).
//! - Prestress: a uniform membrane force field N (N/m) adds ∫ ∇wᵀ N ∇w dA.
//! - Mass: consistent ρt ∫ NᵢNⱼ on the translations and ρt³/12 ∫ NᵢNⱼ on the three rotations;
//!   lumped: the row sums ρt ∫ Nᵢ and ρt³/12 ∫ Nᵢ. The drilling rotation gets the same rotary
//!   inertia ρt³/12 per unit area as the bending rotations: small (t²/12 of the translational
//!   mass per area) but positive, so no massless DOF is created, and the rotary mass stays
//!   isotropic (invariant under rotation of the element).
//!
//! Local frame: z = the facet normal (for a quadrilateral, the normalised cross product of the
//! diagonals x₃ − x₁ and x₄ − x₂); x = the direction from the mid-point of edge 4-1 to that of
//! edge 2-3 (for a triangle, from node 1 to node 2) projected on the plane; y = z × x. The nodes go
//! counter-clockwise about z (which fixes the sense of z); a quadrilateral must be convex. A slightly warped
//! quadrilateral is projected on its mean plane and its nodes joined to the projected corners by
//! rigid offsets (u' = u + θ × (x' − x)), which keeps its rigid-body modes exact; warping above
//! [`WARP_LIMIT`] is rejected.
//!
//! Local DOF order per node: (u, v, w, θx, θy, θz), translations along and rotations about the
//! local axes. Plate kinematics: the normal rotates by β = (θy, −θx), curvatures κx = ∂θy/∂x,
//! κy = −∂θx/∂y, κxy = ∂θy/∂y − ∂θx/∂x, transverse shear γ = ∇w + β.

mod material;
mod quad;
mod resultants;
mod triangle;

use nalgebra::{DMatrix, Matrix3, SMatrix, Vector3};

pub use material::{
    DRILLING_PENALTY_FRACTION, MembranePrestress, SHEAR_CORRECTION, ShellMaterial, ShellRigidities, ShellSection,
};
pub use quad::{
    quad_geometric_stiffness, quad_local_mass, quad_local_stiffness, quad_membrane_stiffness, quad_plate_stiffness,
    quad_shape_product,
};
pub use resultants::{ResultantOperator, ShellResultant, ShellResultants, shell_resultant_operator};
pub use triangle::{
    triangle_area, triangle_geometric_stiffness, triangle_local_mass, triangle_local_stiffness,
    triangle_membrane_stiffness, triangle_plate_stiffness, triangle_shape_product,
};

use super::error::{Entity, ModelError};
use super::model::{MassKind, Model, NodeId};

/// A 24 × 24 element matrix (four nodes × six DOFs).
pub type Matrix24 = SMatrix<f64, 24, 24>;
/// An 18 × 18 element matrix (three nodes × six DOFs).
pub type Matrix18 = SMatrix<f64, 18, 18>;

/// Largest accepted warping of a quadrilateral: the distance of its corners from the mean plane
/// divided by its shorter diagonal.
pub const WARP_LIMIT: f64 = 0.05;

/// Area (relative to the square of the element's longest edge) below which a shell counts as
/// having zero area, and corner Jacobian (relative to the area) below which a corner counts as
/// collinear or re-entrant.
const DEGENERACY_TOLERANCE: f64 = 1e-8;

/// The nodes of a shell element, in order round its boundary; the facet's normal (local z)
/// is the one about which they go counter-clockwise (reversing the order flips the normal).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShellNodes {
    /// A four-node quadrilateral (MITC4 plate).
    Quad([NodeId; 4]),
    /// A three-node triangle (DKT plate).
    Triangle([NodeId; 3]),
}

impl ShellNodes {
    /// The node ids in order.
    pub fn as_slice(&self) -> &[NodeId] {
        match self {
            ShellNodes::Quad(nodes) => nodes,
            ShellNodes::Triangle(nodes) => nodes,
        }
    }
}

/// A flat shell element.
#[derive(Clone, Debug, PartialEq)]
pub struct Shell {
    /// Its nodes, in order round its boundary.
    pub nodes: ShellNodes,
    /// Section: thickness, density, material, prestress.
    pub section: ShellSection,
    /// Mass discretisation.
    pub mass: MassKind,
}

/// What is wrong with a shell's geometry (see [`shell_frame`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShellGeometryError {
    /// Projected area (m²) zero or negligible.
    ZeroArea {
        /// The area (m²).
        area: f64,
    },
    /// Corner `corner` (0-based) is collinear with its neighbours or re-entrant.
    Degenerate {
        /// The corner.
        corner: usize,
    },
    /// The quadrilateral is warped beyond [`WARP_LIMIT`].
    Warped {
        /// Distance of the corners from the mean plane / shorter diagonal.
        warp: f64,
    },
    /// A material or prestress axis is normal to the shell's plane (or zero).
    AxisNormal {
        /// The section field holding the axis.
        field: &'static str,
    },
}

/// The local frame of a flat shell facet.
#[derive(Clone, Debug, PartialEq)]
pub struct ShellFrame {
    /// Rotation from global to local axes: rows are local x, y, z in global components.
    pub rotation: Matrix3<f64>,
    /// Local coordinates (m) of the nodes projected on the facet's plane, origin at the
    /// centroid of the nodes.
    pub local: Vec<[f64; 2]>,
    /// Signed distance (m) of each node from the facet's plane, along local z (zero for a
    /// triangle or a flat quadrilateral).
    pub heights: Vec<f64>,
    /// Projected area (m²).
    pub area: f64,
}

/// The local frame of a shell with 3 or 4 nodes at `positions` (m, global axes), checking its
/// geometry: non-zero area, convex counter-clockwise corners, warping below [`WARP_LIMIT`].
pub fn shell_frame(positions: &[[f64; 3]]) -> Result<ShellFrame, ShellGeometryError> {
    let p: Vec<Vector3<f64>> = positions.iter().map(|x| Vector3::from(*x)).collect();
    let count = p.len();
    let longest_edge = (0..count).map(|i| (p[(i + 1) % count] - p[i]).norm()).fold(0.0, f64::max);
    let (normal_raw, x_raw) = if count == 4 {
        ((p[2] - p[0]).cross(&(p[3] - p[1])), (p[1] + p[2] - p[0] - p[3]) * 0.5)
    } else {
        ((p[1] - p[0]).cross(&(p[2] - p[0])), p[1] - p[0])
    };
    let area = 0.5 * normal_raw.norm();
    if area.is_nan() || area <= DEGENERACY_TOLERANCE * longest_edge * longest_edge {
        return Err(ShellGeometryError::ZeroArea { area });
    }
    let normal = normal_raw / (2.0 * area);
    let mut x_axis = x_raw - normal * normal.dot(&x_raw);
    if x_axis.norm() <= 1e-6 * longest_edge {
        x_axis = (p[1] - p[0]) - normal * normal.dot(&(p[1] - p[0]));
    }
    let x_axis = x_axis.normalize();
    let y_axis = normal.cross(&x_axis);
    let rotation = Matrix3::from_rows(&[x_axis.transpose(), y_axis.transpose(), normal.transpose()]);
    let centroid = p.iter().sum::<Vector3<f64>>() / count as f64;
    let local: Vec<[f64; 2]> = p.iter().map(|x| [(x - centroid).dot(&x_axis), (x - centroid).dot(&y_axis)]).collect();
    let heights: Vec<f64> = p.iter().map(|x| (x - centroid).dot(&normal)).collect();
    for corner in 0..count {
        let next = local[(corner + 1) % count];
        let previous = local[(corner + count - 1) % count];
        let here = local[corner];
        let cross = (next[0] - here[0]) * (previous[1] - here[1]) - (next[1] - here[1]) * (previous[0] - here[0]);
        if cross.is_nan() || cross <= DEGENERACY_TOLERANCE * area {
            return Err(ShellGeometryError::Degenerate { corner });
        }
    }
    if count == 4 {
        let shorter_diagonal = (p[2] - p[0]).norm().min((p[3] - p[1]).norm());
        let warp = heights.iter().fold(0.0f64, |m, h| m.max(h.abs())) / shorter_diagonal;
        if warp > WARP_LIMIT {
            return Err(ShellGeometryError::Warped { warp });
        }
    }
    Ok(ShellFrame { rotation, local, heights, area })
}

/// Angle (rad, about local z from local x) of the projection of `axis` on the facet's plane.
fn axis_angle(frame: &ShellFrame, axis: [f64; 3], field: &'static str) -> Result<f64, ShellGeometryError> {
    let a = frame.rotation * Vector3::from(axis);
    let norm = a.norm();
    let in_plane = a[0].hypot(a[1]);
    if norm.is_nan() || norm <= 0.0 || in_plane <= 1e-6 * norm {
        return Err(ShellGeometryError::AxisNormal { field });
    }
    Ok(a[1].atan2(a[0]))
}

/// Rigidities of `section` in the local axes of `frame`.
pub fn shell_rigidities(frame: &ShellFrame, section: &ShellSection) -> Result<ShellRigidities, ShellGeometryError> {
    let material_angle = match section.material {
        ShellMaterial::Isotropic { .. } => 0.0,
        ShellMaterial::Orthotropic { axis_1, .. } => axis_angle(frame, axis_1, "axis_1")?,
    };
    let prestress_angle = match &section.prestress {
        Some(prestress) => axis_angle(frame, prestress.x_axis, "prestress.x_axis")?,
        None => 0.0,
    };
    Ok(section.rigidities(material_angle, prestress_angle))
}

/// Local DOFs (within a node's six) of the membrane (u, v, θz) and of the plate (w, θx, θy).
const MEMBRANE_DOFS: [usize; 3] = [0, 1, 5];
const PLATE_DOFS: [usize; 3] = [2, 3, 4];

fn place<const N: usize, const D: usize>(
    target: &mut SMatrix<f64, D, D>,
    block: &SMatrix<f64, N, N>,
    dofs: [usize; 3],
) {
    for a in 0..N {
        for b in 0..N {
            target[(6 * (a / 3) + dofs[a % 3], 6 * (b / 3) + dofs[b % 3])] += block[(a, b)];
        }
    }
}

/// Adds a membrane matrix over (u, v, θz) per node into a local element matrix.
pub(crate) fn place_membrane<const N: usize, const D: usize>(
    target: &mut SMatrix<f64, D, D>,
    block: &SMatrix<f64, N, N>,
) {
    place(target, block, MEMBRANE_DOFS);
}

/// Adds a plate matrix over (w, θx, θy) per node into a local element matrix.
pub(crate) fn place_plate<const N: usize, const D: usize>(target: &mut SMatrix<f64, D, D>, block: &SMatrix<f64, N, N>) {
    place(target, block, PLATE_DOFS);
}

/// Local mass from the shape-function product ∫ NᵢNⱼ dA (N nodes, D = 6 N DOFs).
pub(crate) fn local_mass<const N: usize, const D: usize>(
    product: &SMatrix<f64, N, N>,
    rigidities: &ShellRigidities,
    kind: MassKind,
) -> SMatrix<f64, D, D> {
    let mut m = SMatrix::<f64, D, D>::zeros();
    for a in 0..N {
        for b in 0..N {
            let value = match kind {
                MassKind::Consistent => product[(a, b)],
                MassKind::Lumped if a == b => product.row(a).sum(),
                MassKind::Lumped => 0.0,
            };
            if value == 0.0 {
                continue;
            }
            for dof in 0..3 {
                m[(6 * a + dof, 6 * b + dof)] = rigidities.mass_per_area * value;
                m[(6 * a + dof + 3, 6 * b + dof + 3)] = rigidities.rotary_inertia_per_area * value;
            }
        }
    }
    m
}

/// Transformation (6n × 6n) from global node DOFs to local DOFs at the projected corners:
/// rigid offsets to the facet's plane, then rotation to local axes.
fn transformation(frame: &ShellFrame) -> DMatrix<f64> {
    let count = frame.local.len();
    let size = 6 * count;
    let normal = frame.rotation.row(2).transpose();
    let mut offsets = DMatrix::<f64>::identity(size, size);
    for (node, height) in frame.heights.iter().enumerate() {
        // Offset o = x' − x = −h n; u' = u + θ × o = u − skew(o) θ.
        let [ox, oy, oz] = [-height * normal[0], -height * normal[1], -height * normal[2]];
        let minus_skew = Matrix3::new(0.0, oz, -oy, -oz, 0.0, ox, oy, -ox, 0.0);
        offsets.fixed_view_mut::<3, 3>(6 * node, 6 * node + 3).copy_from(&minus_skew);
    }
    let mut rotation = DMatrix::<f64>::zeros(size, size);
    for block in 0..2 * count {
        rotation.fixed_view_mut::<3, 3>(3 * block, 3 * block).copy_from(&frame.rotation);
    }
    rotation * offsets
}

/// Global stiffness and mass (6n × 6n, node DOFs in global axes; N/m, N, N m and kg, kg m, kg m²
/// by DOF pair) of a shell with nodes at `positions` (m): 4 positions for a quadrilateral,
/// 3 for a triangle.
pub fn shell_global_matrices(
    positions: &[[f64; 3]],
    section: &ShellSection,
    mass: MassKind,
) -> Result<(DMatrix<f64>, DMatrix<f64>), ShellGeometryError> {
    let frame = shell_frame(positions)?;
    let rigidities = shell_rigidities(&frame, section)?;
    let (k, m) = match frame.local.len() {
        4 => {
            let xy: [[f64; 2]; 4] = std::array::from_fn(|i| frame.local[i]);
            let k = quad_local_stiffness(&xy, &rigidities);
            let m = quad_local_mass(&xy, &rigidities, mass);
            (DMatrix::from_column_slice(24, 24, k.as_slice()), DMatrix::from_column_slice(24, 24, m.as_slice()))
        }
        _ => {
            let xy: [[f64; 2]; 3] = std::array::from_fn(|i| frame.local[i]);
            let k = triangle_local_stiffness(&xy, &rigidities);
            let m = triangle_local_mass(&xy, &rigidities, mass);
            (DMatrix::from_column_slice(18, 18, k.as_slice()), DMatrix::from_column_slice(18, 18, m.as_slice()))
        }
    };
    let t = transformation(&frame);
    let k = t.transpose() * k * &t;
    let m = t.transpose() * m * &t;
    // Symmetrise away the round-off of the triple products.
    Ok(((&k + k.transpose()) * 0.5, (&m + m.transpose()) * 0.5))
}

/// Node positions (m) of a shell of a model. Panics only on node ids out of range, which
/// [`Model::validate`] rules out.
pub fn shell_positions(model: &Model, shell: &Shell) -> Vec<[f64; 3]> {
    shell.nodes.as_slice().iter().map(|node| model.position(*node)).collect()
}

/// The first of the shells `candidates` (indices into `model.shells`) whose projection on the
/// global x-y plane contains the point (x, y) (m), boundary included; `None` if none does.
/// Meant for decks (facets that are not vertical); a convex projected polygon is assumed.
pub fn shell_containing_point(model: &Model, candidates: &[usize], x: f64, y: f64) -> Option<usize> {
    candidates.iter().copied().find(|&index| {
        let Some(shell) = model.shells.get(index) else {
            return false;
        };
        let corners: Vec<[f64; 3]> = shell_positions(model, shell);
        let count = corners.len();
        let area2: f64 = (0..count)
            .map(|i| {
                let (a, b) = (corners[i], corners[(i + 1) % count]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum();
        let scale = area2.abs().max(f64::MIN_POSITIVE);
        (0..count).all(|i| {
            let (a, b) = (corners[i], corners[(i + 1) % count]);
            let cross = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
            cross * area2.signum() >= -1e-12 * scale
        })
    })
}

/// Converts a geometry error of shell `index` into a [`ModelError`].
pub(crate) fn geometry_error(index: usize, error: ShellGeometryError) -> ModelError {
    match error {
        ShellGeometryError::ZeroArea { area } => ModelError::ZeroAreaShell { shell: index, area },
        ShellGeometryError::Degenerate { corner } => ModelError::DegenerateShell { shell: index, corner },
        ShellGeometryError::Warped { warp } => ModelError::WarpedShell { shell: index, warp, limit: WARP_LIMIT },
        ShellGeometryError::AxisNormal { field } => ModelError::AxisNormalToShell { shell: index, field },
    }
}

/// Validates shell `index` of `model`: node indices, distinct nodes, section, geometry, axes.
pub(crate) fn validate_shell(model: &Model, index: usize, shell: &Shell) -> Result<(), ModelError> {
    let entity = Entity::Shell(index);
    let nodes = shell.nodes.as_slice();
    for node in nodes {
        if node.0 >= model.node_count() {
            return Err(ModelError::NodeOutOfRange { entity, node: *node, node_count: model.node_count() });
        }
    }
    for (a, node) in nodes.iter().enumerate() {
        if nodes[a + 1..].contains(node) {
            return Err(ModelError::SelfConnected { entity, node: *node });
        }
    }
    shell.section.validate(entity)?;
    let frame = shell_frame(&shell_positions(model, shell)).map_err(|error| geometry_error(index, error))?;
    shell_rigidities(&frame, &shell.section).map_err(|error| geometry_error(index, error))?;
    Ok(())
}

/// Mass (kg) of a shell, ρ t A with A its projected area; zero if its geometry is invalid.
pub(crate) fn shell_mass(model: &Model, shell: &Shell) -> f64 {
    match shell_frame(&shell_positions(model, shell)) {
        Ok(frame) => shell.section.density * shell.section.thickness * frame.area,
        Err(_) => 0.0,
    }
}

#[cfg(test)]
mod tests;
