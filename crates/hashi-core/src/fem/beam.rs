//! The 3-D Euler-Bernoulli beam: local stiffness and mass, rotation to global axes and rigid
//! end offsets. Small pure functions, tested alone.
//!
//! Local DOF order per end: (u, v, w, θx, θy, θz), end A then end B. Bending in the local x-y
//! plane (v, θz) uses `second_moment_z`; bending in the local x-z plane (w, θy) uses
//! `second_moment_y`, with θy = −dw/dx. Reference: J.S. Przemieniecki, *Theory of Matrix
//! Structural Analysis*, McGraw-Hill 1968, eqs. 5.115 (stiffness) and 11.42 (consistent mass).

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::error::{Entity, ModelError};
use super::model::{Beam, MassKind, Model};

/// A 12 × 12 element matrix.
pub type Matrix12 = SMatrix<f64, 12, 12>;

/// Section and material of a beam.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamSection {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Shear modulus G (Pa).
    pub shear_modulus: f64,
    /// Cross-section area A (m²).
    pub area: f64,
    /// Second moment of area about local y, I_y (m⁴): bending in the local x-z plane.
    pub second_moment_y: f64,
    /// Second moment of area about local z, I_z (m⁴): bending in the local x-y plane.
    pub second_moment_z: f64,
    /// Saint-Venant torsion constant J (m⁴).
    pub torsion_constant: f64,
    /// Mass per unit length (kg/m).
    pub mass_per_length: f64,
    /// Mass moment of inertia per unit length about the beam axis (kg m²/m): the torsional
    /// (rotary) inertia of the cross-section.
    pub rotary_inertia_per_length: f64,
}

impl BeamSection {
    /// Checks that stiffness properties are positive and masses non-negative.
    pub fn validate(&self, entity: Entity) -> Result<(), ModelError> {
        for (property, value) in [
            ("youngs_modulus", self.youngs_modulus),
            ("shear_modulus", self.shear_modulus),
            ("area", self.area),
            ("second_moment_y", self.second_moment_y),
            ("second_moment_z", self.second_moment_z),
            ("torsion_constant", self.torsion_constant),
        ] {
            if !value.is_finite() {
                return Err(ModelError::NonFiniteValue { entity, field: property });
            }
            if value <= 0.0 {
                return Err(ModelError::NonPositiveSectionProperty { entity, property, value });
            }
        }
        for (field, value) in
            [("mass_per_length", self.mass_per_length), ("rotary_inertia_per_length", self.rotary_inertia_per_length)]
        {
            if !value.is_finite() {
                return Err(ModelError::NonFiniteValue { entity, field });
            }
            if value < 0.0 {
                return Err(ModelError::NegativeMass { entity, field, value });
            }
        }
        Ok(())
    }
}

/// Length of a beam's elastic part, between its offset ends (m).
pub fn elastic_length(model: &Model, beam: &Beam) -> f64 {
    let ends = model.end_positions(beam);
    super::model::distance(ends[0], ends[1])
}

/// Stiffness of a bending plane in the local x-y convention (v, θz at A; v, θz at B).
fn bending_stiffness(flexural_rigidity: f64, length: f64) -> SMatrix<f64, 4, 4> {
    let l = length;
    let c = flexural_rigidity / l.powi(3);
    SMatrix::<f64, 4, 4>::new(
        12.0,
        6.0 * l,
        -12.0,
        6.0 * l,
        6.0 * l,
        4.0 * l * l,
        -6.0 * l,
        2.0 * l * l,
        -12.0,
        -6.0 * l,
        12.0,
        -6.0 * l,
        6.0 * l,
        2.0 * l * l,
        -6.0 * l,
        4.0 * l * l,
    ) * c
}

/// Consistent mass of a bending plane in the local x-y convention.
fn bending_mass(mass_per_length: f64, length: f64) -> SMatrix<f64, 4, 4> {
    let l = length;
    let c = mass_per_length * l / 420.0;
    SMatrix::<f64, 4, 4>::new(
        156.0,
        22.0 * l,
        54.0,
        -13.0 * l,
        22.0 * l,
        4.0 * l * l,
        13.0 * l,
        -3.0 * l * l,
        54.0,
        13.0 * l,
        156.0,
        -22.0 * l,
        -13.0 * l,
        -3.0 * l * l,
        -22.0 * l,
        4.0 * l * l,
    ) * c
}

/// Local DOFs of the x-y bending plane (v_A, θz_A, v_B, θz_B).
const PLANE_XY: [usize; 4] = [1, 5, 7, 11];
/// Local DOFs of the x-z bending plane (w_A, θy_A, w_B, θy_B).
const PLANE_XZ: [usize; 4] = [2, 4, 8, 10];
/// Sign change from the x-y convention to the x-z one (θy = −dw/dx).
const PLANE_XZ_SIGNS: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

fn scatter_planes(target: &mut Matrix12, xy: &SMatrix<f64, 4, 4>, xz: &SMatrix<f64, 4, 4>) {
    for a in 0..4 {
        for b in 0..4 {
            target[(PLANE_XY[a], PLANE_XY[b])] += xy[(a, b)];
            target[(PLANE_XZ[a], PLANE_XZ[b])] += PLANE_XZ_SIGNS[a] * PLANE_XZ_SIGNS[b] * xz[(a, b)];
        }
    }
}

fn scatter_bar(target: &mut Matrix12, dofs: [usize; 2], value_diagonal: f64, value_off: f64) {
    target[(dofs[0], dofs[0])] += value_diagonal;
    target[(dofs[1], dofs[1])] += value_diagonal;
    target[(dofs[0], dofs[1])] += value_off;
    target[(dofs[1], dofs[0])] += value_off;
}

/// Local stiffness of a beam of `length` (m) with `section` (N/m, N, N m units by DOF pair).
pub fn beam_local_stiffness(section: &BeamSection, length: f64) -> Matrix12 {
    let mut k = Matrix12::zeros();
    let axial = section.youngs_modulus * section.area / length;
    scatter_bar(&mut k, [0, 6], axial, -axial);
    let torsion = section.shear_modulus * section.torsion_constant / length;
    scatter_bar(&mut k, [3, 9], torsion, -torsion);
    let xy = bending_stiffness(section.youngs_modulus * section.second_moment_z, length);
    let xz = bending_stiffness(section.youngs_modulus * section.second_moment_y, length);
    scatter_planes(&mut k, &xy, &xz);
    k
}

/// Local mass of a beam of `length` (m) (kg and kg m² units by DOF pair).
pub fn beam_local_mass(section: &BeamSection, length: f64, kind: MassKind) -> Matrix12 {
    let mut m = Matrix12::zeros();
    let mass = section.mass_per_length * length;
    let torsional = section.rotary_inertia_per_length * length;
    match kind {
        MassKind::Lumped => {
            for dof in [0, 1, 2, 6, 7, 8] {
                m[(dof, dof)] = mass / 2.0;
            }
            m[(3, 3)] = torsional / 2.0;
            m[(9, 9)] = torsional / 2.0;
        }
        MassKind::Consistent => {
            scatter_bar(&mut m, [0, 6], mass / 3.0, mass / 6.0);
            scatter_bar(&mut m, [3, 9], torsional / 3.0, torsional / 6.0);
            let plane = bending_mass(section.mass_per_length, length);
            scatter_planes(&mut m, &plane, &plane);
        }
    }
    m
}

/// Rotation from global to local axes of an element from `ends[0]` to `ends[1]` with
/// `orientation` in its local x-z plane: rows are the local x, y, z axes in global
/// components. `None` if the axis has zero length or `orientation` is (nearly) parallel to it.
pub fn beam_rotation(ends: &[[f64; 3]; 2], orientation: [f64; 3]) -> Option<Matrix3<f64>> {
    let axis = Vector3::from(ends[1]) - Vector3::from(ends[0]);
    let length = axis.norm();
    if length == 0.0 || !length.is_finite() {
        return None;
    }
    let x = axis / length;
    let v = Vector3::from(orientation);
    let v_norm = v.norm();
    if v_norm == 0.0 || !v_norm.is_finite() {
        return None;
    }
    let z_raw = v / v_norm - x * x.dot(&(v / v_norm));
    let z_norm = z_raw.norm();
    if z_norm < 1e-8 {
        return None;
    }
    let z = z_raw / z_norm;
    let y = z.cross(&x);
    Some(Matrix3::from_rows(&[x.transpose(), y.transpose(), z.transpose()]))
}

/// The 12 × 12 block-diagonal rotation blockdiag(R, R, R, R).
pub fn expand_rotation(rotation: &Matrix3<f64>) -> Matrix12 {
    let mut t = Matrix12::zeros();
    for block in 0..4 {
        t.fixed_view_mut::<3, 3>(3 * block, 3 * block).copy_from(rotation);
    }
    t
}

/// Rigid-offset transformation (global axes) from node DOFs to the DOFs of the offset ends:
/// u_end = u_node + θ_node × offset, θ_end = θ_node, for offsets (m) at end A and end B.
pub fn offset_transform(offsets: &[[f64; 3]; 2]) -> Matrix12 {
    let mut e = Matrix12::identity();
    for (end, offset) in offsets.iter().enumerate() {
        let base = 6 * end;
        let [ox, oy, oz] = *offset;
        // θ × o = −skew(o) θ, with skew(o) θ = o × θ.
        let minus_skew = Matrix3::new(0.0, oz, -oy, -oz, 0.0, ox, oy, -ox, 0.0);
        e.fixed_view_mut::<3, 3>(base, base + 3).copy_from(&minus_skew);
    }
    e
}

/// Global stiffness and mass (node DOFs, global axes) of a beam of a model.
/// `None` if the beam is degenerate (ruled out by [`Model::validate`]).
pub fn beam_global_matrices(model: &Model, beam: &Beam) -> Option<(Matrix12, Matrix12)> {
    let ends = model.end_positions(beam);
    let rotation = beam_rotation(&ends, beam.orientation)?;
    let length = super::model::distance(ends[0], ends[1]);
    let t = expand_rotation(&rotation) * offset_transform(&beam.offsets);
    let k = t.transpose() * beam_local_stiffness(&beam.section, length) * t;
    let m = t.transpose() * beam_local_mass(&beam.section, length, beam.mass) * t;
    Some((k, m))
}

/// The matrices giving a beam's local end forces from its nodes' global displacements and
/// accelerations: f_local = K_l t u + M_l t ü (12 components: N, V_y, V_z, T, M_y, M_z at end A,
/// then at end B; forces and moments acting on the element, in local axes, N and N m), with
/// t = blockdiag(R) × offsets. Also returns the rotation blockdiag(R) (local = R global), for
/// loads applied at the nodes. `None` if the beam is degenerate.
pub fn beam_end_force_matrices(model: &Model, beam: &Beam) -> Option<(Matrix12, Matrix12, Matrix12)> {
    let ends = model.end_positions(beam);
    let rotation = beam_rotation(&ends, beam.orientation)?;
    let length = super::model::distance(ends[0], ends[1]);
    let r = expand_rotation(&rotation);
    let t = r * offset_transform(&beam.offsets);
    Some((beam_local_stiffness(&beam.section, length) * t, beam_local_mass(&beam.section, length, beam.mass) * t, r))
}
