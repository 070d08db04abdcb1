//! Stress resultants of a shell element recovered from its nodal displacements, at the
//! element's centre (quadrilateral: ξ = η = 0; triangle: the centroid).
//!
//! Definitions (plane-stress shell, thickness coordinate z along the facet's normal n, from the
//! mid-surface):
//! - membrane forces N = ∫ σ dz (N/m): (N_x, N_y, N_xy), tension positive;
//! - bending moments M = ∫ σ z dz (N m/m): (M_x, M_y, M_xy); M_x > 0 stretches the fibres on
//!   the +n face along x (for a deck whose normal points up, sagging gives M_x < 0);
//! - transverse shear forces Q = ∫ τ dz (N/m): (Q_x, Q_y), the force along n per unit length of
//!   a section normal to x (or y); quadrilateral only: the DKT triangle is a Kirchhoff element
//!   without transverse shear strain.
//!
//! They are the constitutive images of the element's own strains, N = t C ε, M = t³/12 C κ,
//! Q = κ t G γ, with the curvature convention of the kernels (κ_x = ∂β_x/∂x, β the rotation of
//! the normal). They are due to the displacements only: a membrane prestress is not added.
//!
//! Axes: x_r along the projection of a chosen reference direction on the facet's plane,
//! y_r = n × x_r. The facet normal n is the one about which the element's nodes go
//! counter-clockwise (see [`super::shell_frame`]).

use nalgebra::{DMatrix, DVector, SMatrix};

use super::quad::quad_centre_strains;
use super::triangle::triangle_centroid_strains;
use super::{MEMBRANE_DOFS, PLATE_DOFS, ShellGeometryError, ShellSection, axis_angle, shell_frame, shell_rigidities};

/// One stress resultant of a shell, in the reference axes (x_r, y_r, n).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ShellResultant {
    /// N_x (N/m), membrane force along x_r per unit length of a section normal to x_r.
    MembraneForceX,
    /// N_y (N/m).
    MembraneForceY,
    /// N_xy (N/m), in-plane shear force.
    MembraneShearForce,
    /// M_x (N m/m), the moment of σ_x about the mid-surface per unit length.
    BendingMomentX,
    /// M_y (N m/m).
    BendingMomentY,
    /// M_xy (N m/m), the twisting moment.
    TwistingMoment,
    /// Q_x (N/m), transverse shear force on a section normal to x_r (quadrilaterals only).
    TransverseShearX,
    /// Q_y (N/m) (quadrilaterals only).
    TransverseShearY,
}

impl ShellResultant {
    /// All eight, in the order of [`ResultantOperator`]'s rows.
    pub const ALL: [ShellResultant; 8] = [
        ShellResultant::MembraneForceX,
        ShellResultant::MembraneForceY,
        ShellResultant::MembraneShearForce,
        ShellResultant::BendingMomentX,
        ShellResultant::BendingMomentY,
        ShellResultant::TwistingMoment,
        ShellResultant::TransverseShearX,
        ShellResultant::TransverseShearY,
    ];

    /// Row of this resultant in a [`ResultantOperator`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The resultants of one shell (see the module documentation for signs and axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShellResultants {
    /// (N_x, N_y, N_xy) in N/m.
    pub membrane_forces: [f64; 3],
    /// (M_x, M_y, M_xy) in N m/m.
    pub bending_moments: [f64; 3],
    /// (Q_x, Q_y) in N/m; `None` for a triangle (Kirchhoff DKT plate).
    pub transverse_shear: Option<[f64; 2]>,
}

impl ShellResultants {
    /// Stresses (Pa) (σ_x, σ_y, τ_xy) on the face at z = `side` t/2 (side = +1: the +n face,
    /// −1: the −n face) of a section of thickness t (m): N/t + side 6 M/t².
    pub fn surface_stresses(&self, thickness: f64, side: f64) -> [f64; 3] {
        std::array::from_fn(|i| {
            self.membrane_forces[i] / thickness + side * 6.0 * self.bending_moments[i] / (thickness * thickness)
        })
    }
}

/// The linear map from a shell's nodal displacements (6 per node, global axes: ux, uy, uz in m,
/// rx, ry, rz in rad, nodes in the element's order) to its eight resultants at the centre, in
/// the reference axes: rows ordered as [`ShellResultant::ALL`], units N/m per m, N/m per rad,
/// N m/m per m, ...
#[derive(Clone, Debug, PartialEq)]
pub struct ResultantOperator {
    /// 8 × 6n.
    rows: DMatrix<f64>,
    /// Whether the transverse shear rows are defined (quadrilateral).
    has_transverse_shear: bool,
}

impl ResultantOperator {
    /// The row (6n coefficients over the element's global DOFs) of one resultant; `None` for
    /// a transverse shear of a triangle.
    pub fn row(&self, resultant: ShellResultant) -> Option<Vec<f64>> {
        let shear = matches!(resultant, ShellResultant::TransverseShearX | ShellResultant::TransverseShearY);
        if shear && !self.has_transverse_shear {
            return None;
        }
        Some(self.rows.row(resultant.index()).iter().copied().collect())
    }

    /// The resultants for the element's nodal displacements `displacements` (6n, as above).
    pub fn apply(&self, displacements: &[f64]) -> ShellResultants {
        let values = &self.rows * DVector::from_column_slice(displacements);
        ShellResultants {
            membrane_forces: [values[0], values[1], values[2]],
            bending_moments: [values[3], values[4], values[5]],
            transverse_shear: self.has_transverse_shear.then(|| [values[6], values[7]]),
        }
    }
}

/// The [`ResultantOperator`] of a shell with nodes at `positions` (m, global axes; 4 for a
/// quadrilateral, 3 for a triangle) and section `section`, with the reference axis x_r along the
/// projection of `reference_axis` (global components, any length) on the facet; fails if the
/// geometry is invalid or the axis is normal to the facet ([`ShellGeometryError::AxisNormal`]
/// with field "reference_axis").
pub fn shell_resultant_operator(
    positions: &[[f64; 3]],
    section: &ShellSection,
    reference_axis: [f64; 3],
) -> Result<ResultantOperator, ShellGeometryError> {
    let frame = shell_frame(positions)?;
    let rigidities = shell_rigidities(&frame, section)?;
    let count = frame.local.len();
    // Local resultants over local DOFs (6 per node: u, v, w, θx, θy, θz).
    let mut local = DMatrix::<f64>::zeros(8, 6 * count);
    let mut place = |first_row: usize, block: &DMatrix<f64>, dofs: [usize; 3]| {
        for row in 0..block.nrows() {
            for column in 0..block.ncols() {
                local[(first_row + row, 6 * (column / 3) + dofs[column % 3])] += block[(row, column)];
            }
        }
    };
    let has_transverse_shear = count == 4;
    if count == 4 {
        let xy: [[f64; 2]; 4] = std::array::from_fn(|i| frame.local[i]);
        let (membrane, curvature, shear) = quad_centre_strains(&xy);
        place(0, &dense(&(rigidities.membrane * membrane)), MEMBRANE_DOFS);
        place(3, &dense(&(rigidities.bending * curvature)), PLATE_DOFS);
        place(6, &dense(&(rigidities.shear * shear)), PLATE_DOFS);
    } else {
        let xy: [[f64; 2]; 3] = std::array::from_fn(|i| frame.local[i]);
        let (membrane, curvature) = triangle_centroid_strains(&xy);
        place(0, &dense(&(rigidities.membrane * membrane)), MEMBRANE_DOFS);
        place(3, &dense(&(rigidities.bending * curvature)), PLATE_DOFS);
    }
    // From the element's local axes to the reference axes: a rotation by φ about n.
    let angle = axis_angle(&frame, reference_axis, "reference_axis")?;
    let (c, s) = (angle.cos(), angle.sin());
    let tensor =
        SMatrix::<f64, 3, 3>::new(c * c, s * s, 2.0 * c * s, s * s, c * c, -2.0 * c * s, -c * s, c * s, c * c - s * s);
    let vector = SMatrix::<f64, 2, 2>::new(c, s, -s, c);
    let mut rotate = DMatrix::<f64>::zeros(8, 8);
    rotate.view_mut((0, 0), (3, 3)).copy_from(&tensor);
    rotate.view_mut((3, 3), (3, 3)).copy_from(&tensor);
    rotate.view_mut((6, 6), (2, 2)).copy_from(&vector);
    let rows = rotate * local * super::transformation(&frame);
    Ok(ResultantOperator { rows, has_transverse_shear })
}

fn dense<const R: usize, const C: usize>(block: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, block.as_slice())
}
