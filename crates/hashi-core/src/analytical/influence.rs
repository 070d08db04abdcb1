//! Influence lines of Euler-Bernoulli beams in closed form: a simply supported span and a
//! two-span continuous beam (by the force method: the simply supported beam over both spans
//! with the middle support's reaction as the redundant, found from zero deflection there).
//! Müller-Breslau's principle says the same lines are the deflected shapes of the released
//! structure; Maxwell's reciprocity that the deflection line at C under a moving unit load is
//! the deflected shape under a unit load at C.
//!
//! ```text
//!            unit load at a
//!                 │
//!   ▲─────────────▼────────▲──────────────────▲
//!   0           span 1     c      span 2      l
//! ```
//!
//! Source: Timoshenko & Young, *Theory of Structures*, 2nd ed., McGraw-Hill 1965, §§ 2.5, 8.1
//! (the simply supported beam's deflection and the force method); Ghali, Neville & Brown,
//! *Structural Analysis*, 6th ed., ch. 12 (influence lines of continuous beams).
//!
//! Units: lengths in m, EI in N m², a unit load of 1 N (downward). Deflections are downward
//! positive (m/N), moments sagging positive (N m/N), reactions upward positive (N/N).

/// Downward deflection (m) at `x` of a simply supported beam of length `length` and flexural
/// rigidity `ei` under a unit downward load at `a`: P b x (l² − b² − x²) / (6 l EI) for x ≤ a,
/// with b = l − a, and the mirror image for x ≥ a.
pub fn simply_supported_deflection(length: f64, ei: f64, a: f64, x: f64) -> f64 {
    let (a, x) = if x <= a { (a, x) } else { (length - a, length - x) };
    let b = length - a;
    b * x * (length * length - b * b - x * x) / (6.0 * length * ei)
}

/// Sagging bending moment (N m) at `x` of a simply supported beam of length `length` under a
/// unit downward load at `a`: b x / l for x ≤ a, a (l − x) / l for x ≥ a.
pub fn simply_supported_moment(length: f64, a: f64, x: f64) -> f64 {
    if x <= a { (length - a) * x / length } else { a * (length - x) / length }
}

/// A two-span continuous beam on three simple supports at 0, `first_span` and
/// `first_span + second_span`, of uniform flexural rigidity `ei`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoSpanBeam {
    /// The first span (m).
    pub first_span: f64,
    /// The second span (m).
    pub second_span: f64,
    /// EI (N m²).
    pub ei: f64,
}

impl TwoSpanBeam {
    fn length(&self) -> f64 {
        self.first_span + self.second_span
    }

    /// The upward reaction (N) of the middle support under a unit downward load at `a`:
    /// R = δ₀(c; a) / δ₀(c; c), δ₀ the simply supported beam's deflection over both spans.
    pub fn middle_reaction(&self, a: f64) -> f64 {
        let (l, c) = (self.length(), self.first_span);
        simply_supported_deflection(l, self.ei, a, c) / simply_supported_deflection(l, self.ei, c, c)
    }

    /// The upward reaction (N) of the support at x = 0 under a unit downward load at `a`.
    pub fn first_reaction(&self, a: f64) -> f64 {
        let (l, c) = (self.length(), self.first_span);
        (l - a) / l - self.middle_reaction(a) * (l - c) / l
    }

    /// The downward deflection (m) at `x` under a unit downward load at `a` (as a function of
    /// `a`: the influence line of the deflection at `x`).
    pub fn deflection(&self, a: f64, x: f64) -> f64 {
        let (l, c) = (self.length(), self.first_span);
        simply_supported_deflection(l, self.ei, a, x)
            - self.middle_reaction(a) * simply_supported_deflection(l, self.ei, c, x)
    }

    /// The sagging bending moment (N m) at `x` under a unit downward load at `a`.
    pub fn moment(&self, a: f64, x: f64) -> f64 {
        let (l, c) = (self.length(), self.first_span);
        simply_supported_moment(l, a, x) - self.middle_reaction(a) * simply_supported_moment(l, c, x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Classic values: mid-span deflection of a simple span P l³ / (48 EI); the middle reaction
    /// of two equal spans under a load at the middle of the first, 11/16 (Timoshenko & Young,
    /// the propped-cantilever-like coefficient of the three-moment equation); Maxwell's
    /// reciprocity δ(x; a) = δ(a; x).
    #[test]
    fn closed_forms_reproduce_textbook_coefficients_and_reciprocity() {
        let (l, ei) = (10.0, 2.0e8);
        assert!((simply_supported_deflection(l, ei, 5.0, 5.0) - l.powi(3) / (48.0 * ei)).abs() < 1e-18);
        let beam = TwoSpanBeam { first_span: 10.0, second_span: 10.0, ei };
        assert!((beam.middle_reaction(5.0) - 11.0 / 16.0).abs() < 1e-14);
        assert!((beam.first_reaction(5.0) - 13.0 / 32.0).abs() < 1e-14);
        // The middle support does not move; the load over it goes straight into it.
        assert!(beam.deflection(3.0, 10.0).abs() < 1e-18);
        assert!((beam.middle_reaction(10.0) - 1.0).abs() < 1e-14);
        for (a, x) in [(2.0, 7.0), (13.0, 4.0), (18.5, 11.0)] {
            assert!((beam.deflection(a, x) - beam.deflection(x, a)).abs() < 1e-18);
        }
        // Moment over the middle support under a load at the middle of span 1: −(3/32) P L for
        // equal spans (hogging).
        assert!((beam.moment(5.0, 10.0) + 3.0 / 32.0 * 10.0).abs() < 1e-12);
    }
}
