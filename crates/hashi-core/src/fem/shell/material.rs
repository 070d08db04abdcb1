//! Shell sections and materials: plane-stress constitutive matrices rotated into the element's
//! local axes, and the section rigidities the element kernels use.

use nalgebra::{Matrix2, Matrix3};

use crate::fem::error::{Entity, ModelError};

/// Shear correction factor of the Reissner-Mindlin transverse shear rigidity (homogeneous
/// rectangular section, 5/6).
pub const SHEAR_CORRECTION: f64 = 5.0 / 6.0;

/// Drilling penalty γ of the Hughes-Brezzi term γ t ∫ (θz − ω)² dA, as a fraction of the
/// in-plane shear modulus G₁₂. Hughes & Brezzi (1989) and Ibrahimbegović, Taylor & Wilson
/// (1990) show the solution is insensitive to γ over orders of magnitude and recommend γ = G;
/// it is this value.
pub const DRILLING_PENALTY_FRACTION: f64 = 1.0;

/// Material of a shell (linear elastic, plane stress in the shell's plane).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShellMaterial {
    /// Isotropic: Young's modulus E (Pa) and Poisson's ratio ν (−1 < ν < 1/2); G = E / (2 (1 + ν))
    /// in plane and through the thickness.
    Isotropic {
        /// Young's modulus E (Pa).
        youngs_modulus: f64,
        /// Poisson's ratio ν (dimensionless).
        poisson_ratio: f64,
    },
    /// Orthotropic with material axes 1 (along `axis_1` projected on the shell's plane), 2 (in
    /// plane, normal to 1) and 3 (the shell normal).
    Orthotropic {
        /// Young's modulus along axis 1, E₁ (Pa).
        youngs_modulus_1: f64,
        /// Young's modulus along axis 2, E₂ (Pa).
        youngs_modulus_2: f64,
        /// Major Poisson's ratio ν₁₂ (strain along 2 per strain along 1 under stress along 1);
        /// ν₂₁ = ν₁₂ E₂ / E₁; requires ν₁₂ ν₂₁ < 1.
        poisson_ratio_12: f64,
        /// In-plane shear modulus G₁₂ (Pa).
        shear_modulus_12: f64,
        /// Transverse shear modulus G₁₃ (Pa), acting on γ₁₃ = ∂w/∂x₁ + β₁.
        shear_modulus_13: f64,
        /// Transverse shear modulus G₂₃ (Pa).
        shear_modulus_23: f64,
        /// Direction of material axis 1 (global axes, any length); its projection on the shell's
        /// plane must not vanish.
        axis_1: [f64; 3],
    },
}

/// A uniform membrane prestress: in-plane forces per unit length (N/m, tension positive) in the
/// axes x_p (along `x_axis` projected on the shell's plane), y_p = normal × x_p. It adds the
/// geometric stiffness ∫ ∇wᵀ N ∇w dA for out-of-plane displacement w (stiffening in tension).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MembranePrestress {
    /// N_x (N/m), force along x_p per unit length of a section normal to x_p.
    pub force_x: f64,
    /// N_y (N/m).
    pub force_y: f64,
    /// N_xy (N/m), in-plane shear force per unit length.
    pub force_xy: f64,
    /// Direction of x_p (global axes, any length).
    pub x_axis: [f64; 3],
}

/// Section of a shell: thickness, density, material and an optional membrane prestress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShellSection {
    /// Thickness t (m).
    pub thickness: f64,
    /// Density ρ (kg/m³); the mass per unit area is ρ t.
    pub density: f64,
    /// Material.
    pub material: ShellMaterial,
    /// Optional uniform membrane prestress.
    pub prestress: Option<MembranePrestress>,
}

/// Rigidities of a shell section in the element's local axes, as the kernels use them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShellRigidities {
    /// Membrane rigidity t C (N/m) relating (N_x, N_y, N_xy) to (ε_x, ε_y, γ_xy).
    pub membrane: Matrix3<f64>,
    /// Bending rigidity t³/12 C (N m) relating (M_x, M_y, M_xy) to (κ_x, κ_y, κ_xy).
    pub bending: Matrix3<f64>,
    /// Transverse shear rigidity κ t G (N/m) relating (Q_x, Q_y) to (γ_xz, γ_yz), κ = 5/6.
    pub shear: Matrix2<f64>,
    /// Drilling penalty γ t (N/m), multiplying (θz − ω)² per unit area.
    pub drilling: f64,
    /// Membrane prestress [[N_x, N_xy], [N_xy, N_y]] (N/m) in local axes.
    pub prestress: Matrix2<f64>,
    /// Mass per unit area ρ t (kg/m²).
    pub mass_per_area: f64,
    /// Rotary inertia per unit area ρ t³ / 12 (kg), used for the two bending rotations and for
    /// the drilling rotation.
    pub rotary_inertia_per_area: f64,
}

impl ShellSection {
    /// Checks the section: thickness and moduli positive and finite, density non-negative,
    /// Poisson's ratios inside the range of a positive-definite material, prestress finite.
    pub fn validate(&self, entity: Entity) -> Result<(), ModelError> {
        let positive = |property: &'static str, value: f64| -> Result<(), ModelError> {
            if !value.is_finite() {
                Err(ModelError::NonFiniteValue { entity, field: property })
            } else if value <= 0.0 {
                Err(ModelError::NonPositiveSectionProperty { entity, property, value })
            } else {
                Ok(())
            }
        };
        positive("thickness", self.thickness)?;
        if !self.density.is_finite() {
            return Err(ModelError::NonFiniteValue { entity, field: "density" });
        }
        if self.density < 0.0 {
            return Err(ModelError::NegativeMass { entity, field: "density", value: self.density });
        }
        match self.material {
            ShellMaterial::Isotropic { youngs_modulus, poisson_ratio } => {
                positive("youngs_modulus", youngs_modulus)?;
                if !poisson_ratio.is_finite() {
                    return Err(ModelError::NonFiniteValue { entity, field: "poisson_ratio" });
                }
                if poisson_ratio <= -1.0 || poisson_ratio >= 0.5 {
                    return Err(ModelError::InvalidMaterial {
                        entity,
                        reason: "isotropic Poisson's ratio must lie in (-1, 0.5)",
                    });
                }
            }
            ShellMaterial::Orthotropic {
                youngs_modulus_1,
                youngs_modulus_2,
                poisson_ratio_12,
                shear_modulus_12,
                shear_modulus_13,
                shear_modulus_23,
                axis_1,
            } => {
                positive("youngs_modulus_1", youngs_modulus_1)?;
                positive("youngs_modulus_2", youngs_modulus_2)?;
                positive("shear_modulus_12", shear_modulus_12)?;
                positive("shear_modulus_13", shear_modulus_13)?;
                positive("shear_modulus_23", shear_modulus_23)?;
                if !poisson_ratio_12.is_finite() {
                    return Err(ModelError::NonFiniteValue { entity, field: "poisson_ratio_12" });
                }
                let nu21 = poisson_ratio_12 * youngs_modulus_2 / youngs_modulus_1;
                if poisson_ratio_12 * nu21 >= 1.0 {
                    return Err(ModelError::InvalidMaterial {
                        entity,
                        reason: "orthotropic Poisson's ratios give a non-positive-definite material (nu12 nu21 >= 1)",
                    });
                }
                if axis_1.iter().any(|c| !c.is_finite()) {
                    return Err(ModelError::NonFiniteValue { entity, field: "axis_1" });
                }
            }
        }
        if let Some(prestress) = &self.prestress {
            for (field, value) in
                [("force_x", prestress.force_x), ("force_y", prestress.force_y), ("force_xy", prestress.force_xy)]
            {
                if !value.is_finite() {
                    return Err(ModelError::NonFiniteValue { entity, field });
                }
            }
            if prestress.x_axis.iter().any(|c| !c.is_finite()) {
                return Err(ModelError::NonFiniteValue { entity, field: "prestress.x_axis" });
            }
        }
        Ok(())
    }

    /// In-plane shear modulus G₁₂ (Pa).
    pub fn in_plane_shear_modulus(&self) -> f64 {
        match self.material {
            ShellMaterial::Isotropic { youngs_modulus, poisson_ratio } => {
                youngs_modulus / (2.0 * (1.0 + poisson_ratio))
            }
            ShellMaterial::Orthotropic { shear_modulus_12, .. } => shear_modulus_12,
        }
    }

    /// Rigidities in local axes, given the angle (rad, counter-clockwise about the normal) from
    /// local x to material axis 1 and from local x to the prestress axis x_p.
    pub fn rigidities(&self, material_angle: f64, prestress_angle: f64) -> ShellRigidities {
        let t = self.thickness;
        let (plane, transverse) = match self.material {
            ShellMaterial::Isotropic { youngs_modulus: e, poisson_ratio: nu } => {
                let c = e / (1.0 - nu * nu);
                let g = e / (2.0 * (1.0 + nu));
                (Matrix3::new(c, c * nu, 0.0, c * nu, c, 0.0, 0.0, 0.0, g), Matrix2::new(g, 0.0, 0.0, g))
            }
            ShellMaterial::Orthotropic {
                youngs_modulus_1: e1,
                youngs_modulus_2: e2,
                poisson_ratio_12: nu12,
                shear_modulus_12: g12,
                shear_modulus_13: g13,
                shear_modulus_23: g23,
                ..
            } => {
                let nu21 = nu12 * e2 / e1;
                let denominator = 1.0 - nu12 * nu21;
                let material = Matrix3::new(
                    e1 / denominator,
                    nu12 * e2 / denominator,
                    0.0,
                    nu12 * e2 / denominator,
                    e2 / denominator,
                    0.0,
                    0.0,
                    0.0,
                    g12,
                );
                // Strain transformation ε_material = T ε_local (engineering shear strain),
                // φ from local x to axis 1; energy invariance gives C_local = Tᵀ C T.
                let (s, c) = material_angle.sin_cos();
                let strain =
                    Matrix3::new(c * c, s * s, c * s, s * s, c * c, -c * s, -2.0 * c * s, 2.0 * c * s, c * c - s * s);
                let shear_rotation = Matrix2::new(c, s, -s, c);
                let shear = Matrix2::new(g13, 0.0, 0.0, g23);
                (strain.transpose() * material * strain, shear_rotation.transpose() * shear * shear_rotation)
            }
        };
        let prestress = match &self.prestress {
            Some(p) => {
                let (s, c) = prestress_angle.sin_cos();
                let axes = Matrix2::new(c, -s, s, c);
                axes * Matrix2::new(p.force_x, p.force_xy, p.force_xy, p.force_y) * axes.transpose()
            }
            None => Matrix2::zeros(),
        };
        ShellRigidities {
            membrane: plane * t,
            bending: plane * (t.powi(3) / 12.0),
            shear: transverse * (SHEAR_CORRECTION * t),
            drilling: DRILLING_PENALTY_FRACTION * self.in_plane_shear_modulus() * t,
            prestress,
            mass_per_area: self.density * t,
            rotary_inertia_per_area: self.density * t.powi(3) / 12.0,
        }
    }
}
