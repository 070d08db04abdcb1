//! Closed forms of static benchmarks: uniformly loaded beams, a settled support, square plates
//! under uniform pressure, and the MacNeal-Harder (1985) shell references.
//!
//! SI units unless a benchmark is defined in its own consistent units (the MacNeal-Harder
//! problems are unit-free: ft and lb, or in and lb, as published).

/// Mid-span deflection (m) of a beam clamped at both ends under a uniform load q (N/m):
/// q L⁴ / (384 EI) (Roark's *Formulas for Stress and Strain*, 8th ed., Table 8.1 case 2d).
pub fn fixed_fixed_uniform_load_deflection(load_per_length: f64, length: f64, flexural_rigidity: f64) -> f64 {
    load_per_length * length.powi(4) / (384.0 * flexural_rigidity)
}

/// End moment (N m) of a beam clamped at both ends under a uniform load q (N/m): q L² / 12, the
/// fixed-end moment (Roark, Table 8.1 case 2d; hogging at the supports).
pub fn fixed_fixed_uniform_load_end_moment(load_per_length: f64, length: f64) -> f64 {
    load_per_length * length * length / 12.0
}

/// A continuous beam of two equal spans L (m) on three pinned supports (x = 0, L, 2 L) whose
/// middle support settles by δ (m, positive downward), with flexural rigidity EI (N m²).
/// By the force method (the middle support's force is the point load that deflects the simple
/// 2 L span by δ at its centre: P (2L)³ / (48 EI) = δ): P = 6 EI δ / L³ pulling down at the
/// middle, 3 EI δ / L³ pushing up at each end, a sagging moment 3 EI δ / L² over the middle
/// support, and w(x) = δ x (3 L² − x²) / (2 L³) downward for 0 ≤ x ≤ L (symmetric).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoSpanSettlement {
    /// Span length L (m).
    pub span: f64,
    /// Flexural rigidity EI (N m²).
    pub flexural_rigidity: f64,
    /// Settlement δ of the middle support (m, positive downward).
    pub settlement: f64,
}

impl TwoSpanSettlement {
    /// Downward force (N) the middle support applies to the beam: 6 EI δ / L³.
    pub fn middle_reaction_down(&self) -> f64 {
        6.0 * self.flexural_rigidity * self.settlement / self.span.powi(3)
    }

    /// Upward force (N) each end support applies: 3 EI δ / L³.
    pub fn end_reaction_up(&self) -> f64 {
        0.5 * self.middle_reaction_down()
    }

    /// Bending moment (N m) over the middle support, sagging positive (the beam is bent down
    /// there like a simple beam under a central point load): P (2 L) / 4 = 3 EI δ / L².
    pub fn middle_moment(&self) -> f64 {
        self.middle_reaction_down() * self.span / 2.0
    }

    /// Downward deflection (m) at x (m) from the first support, 0 ≤ x ≤ 2 L.
    pub fn deflection(&self, x: f64) -> f64 {
        let l = self.span;
        let x = if x > l { 2.0 * l - x } else { x };
        self.settlement * x * (3.0 * l * l - x * x) / (2.0 * l.powi(3))
    }
}

/// Centre deflection coefficient α of the uniformly loaded simply supported square plate,
/// w = α q a⁴ / D, ν = 0.3 (Timoshenko & Woinowsky-Krieger, *Theory of Plates and Shells*,
/// 2nd ed., 1959, §30, Table 8: 0.00406; Navier's series gives 0.004062).
pub const SIMPLY_SUPPORTED_SQUARE_PLATE_CENTRE: f64 = 0.00406;

/// Centre deflection coefficient α of the uniformly loaded clamped square plate,
/// w = α q a⁴ / D, ν = 0.3 (Timoshenko & Woinowsky-Krieger 1959, §44, Table 35: 0.00126).
pub const CLAMPED_SQUARE_PLATE_CENTRE: f64 = 0.00126;

/// MacNeal & Harder (1985), Table 6: vertical displacement of the Scordelis-Lo roof at the
/// mid-point of a free edge, 0.3024 ft (R = 25 ft, L = 50 ft, t = 0.25 ft, E = 4.32e8 lb/ft²,
/// ν = 0, ±40°, self-weight 90 lb/ft² of surface, rigid diaphragms at the curved ends). Deep-shell
/// theory gives 0.3086 ft; the shallow-shell 0.3024 is the value elements are compared with.
pub const SCORDELIS_LO_FREE_EDGE_DEFLECTION: f64 = 0.3024;

/// MacNeal & Harder (1985), Table 10 (with Belytschko et al.'s 1.82488e-5): the radial
/// displacement under each load of the pinched cylinder with rigid diaphragms (R = 300 in,
/// L = 600 in, t = 3 in, E = 3e6 psi, ν = 0.3, P = 1 lb), 1.82488e-5 in.
pub const PINCHED_CYLINDER_DEFLECTION: f64 = 1.82488e-5;
