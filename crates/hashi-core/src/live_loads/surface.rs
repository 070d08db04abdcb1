//! An influence surface over the carriageway: influence lines along x at a grid of y, the
//! surface between them linear in y (so it is piecewise bilinear).
//!
//! For a beam deck the output under a load at (x, y) is w(x) + y θ(x) (a rigid cross-section),
//! linear in y, so the interpolation across is exact; for a shell deck it is the trapezoidal
//! approximation of a smooth surface, with an error of the order of the squared spacing.

use super::LiveLoadError;
use super::line::PiecewiseLinear;

/// Influence lines at increasing y (m), all on the same stations along x.
#[derive(Clone, Debug, PartialEq)]
pub struct InfluenceSurface {
    y: Vec<f64>,
    rows: Vec<PiecewiseLinear>,
}

impl InfluenceSurface {
    /// Samples `value(x, y)` (the output per N of downward force at (x, y)) at the stations `x`
    /// (m, increasing) and at y from `y_range.0` to `y_range.1` (m) every `step_m` at most (the
    /// range divided evenly).
    pub fn sample(
        x: &[f64],
        y_range: (f64, f64),
        step_m: f64,
        value: impl Fn(f64, f64) -> f64,
    ) -> Result<InfluenceSurface, LiveLoadError> {
        let (low, high) = y_range;
        if !(low.is_finite() && high.is_finite() && high > low) {
            return Err(LiveLoadError::Carriageway { from_m: low, to_m: high });
        }
        if !(step_m.is_finite() && step_m > 0.0) {
            return Err(LiveLoadError::LateralStep(step_m));
        }
        let intervals = ((high - low) / step_m - 1e-9).ceil().max(1.0) as usize;
        let y: Vec<f64> = (0..=intervals).map(|j| low + (high - low) * j as f64 / intervals as f64).collect();
        let rows = y
            .iter()
            .map(|yj| PiecewiseLinear::new(x.to_vec(), x.iter().map(|xi| value(*xi, *yj)).collect()))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(InfluenceSurface { y, rows })
    }

    /// The y of the rows (m).
    pub fn stations_y(&self) -> &[f64] {
        &self.y
    }

    /// The rows, one line per y.
    pub fn rows(&self) -> &[PiecewiseLinear] {
        &self.rows
    }

    /// The y range covered (m).
    pub fn extent_y(&self) -> (f64, f64) {
        (self.y[0], self.y[self.y.len() - 1])
    }

    /// Index j of the row interval [yⱼ, yⱼ₊₁] holding `y` (clamped).
    fn interval(&self, y: f64) -> usize {
        let upper = self.y.partition_point(|station| *station <= y);
        upper.clamp(1, self.y.len() - 1) - 1
    }

    /// The line at `y` (m), interpolated linearly between the rows (clamped to the range).
    pub fn line_at(&self, y: f64) -> PiecewiseLinear {
        let (low, high) = self.extent_y();
        let y = y.clamp(low, high);
        let j = self.interval(y);
        let t = (y - self.y[j]) / (self.y[j + 1] - self.y[j]);
        PiecewiseLinear::combine_same_stations(1.0 - t, &self.rows[j], t, &self.rows[j + 1])
    }

    /// Weights (row, w in m) such that Σ w fⱼ = ∫ₐᵇ f dy for f linear in y between the rows:
    /// the integrals of the rows' hat functions over [a, b] ∩ the range.
    pub fn strip_weights(&self, a: f64, b: f64) -> Vec<(usize, f64)> {
        let (low, high) = self.extent_y();
        let (a, b) = (a.max(low), b.min(high));
        let mut weights: Vec<(usize, f64)> = Vec::new();
        if a.partial_cmp(&b) != Some(std::cmp::Ordering::Less) {
            return weights;
        }
        let mut add = |row: usize, w: f64| match weights.last_mut() {
            Some(last) if last.0 == row => last.1 += w,
            _ => weights.push((row, w)),
        };
        for j in self.interval(a)..self.y.len() - 1 {
            let (y0, y1) = (self.y[j], self.y[j + 1]);
            if y0 >= b {
                break;
            }
            let (c, d) = (a.max(y0), b.min(y1));
            if d <= c {
                continue;
            }
            let h = y1 - y0;
            // ∫ t dy with t = (y − y0) / h, and ∫ (1 − t) dy.
            let upper = ((d - y0).powi(2) - (c - y0).powi(2)) / (2.0 * h);
            add(j, (d - c) - upper);
            add(j + 1, upper);
        }
        weights
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A surface linear in y: interpolated lines are exact, and strip weights integrate it
    /// exactly over any strip.
    #[test]
    fn linear_in_y_is_reproduced_and_integrated_exactly() {
        let x = [0.0, 1.0, 2.0];
        let f = |x: f64, y: f64| x + 2.0 * y;
        let surface = InfluenceSurface::sample(&x, (-1.0, 2.0), 0.4, f).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(surface.stations_y().len(), 9);
        let line = surface.line_at(0.37);
        assert!((line.value_at(1.5) - f(1.5, 0.37)).abs() < 1e-14);
        let weights = surface.strip_weights(-0.3, 1.1);
        let total: f64 = weights.iter().map(|(_, w)| w).sum();
        assert!((total - 1.4).abs() < 1e-14);
        // ∫ (x + 2y) dy at x = 1 over [−0.3, 1.1] = 1.4 + (1.21 − 0.09).
        let integral: f64 = weights.iter().map(|(j, w)| w * surface.rows()[*j].value_at(1.0)).sum();
        assert!((integral - (1.4 + 1.12)).abs() < 1e-13, "{integral}");
    }
}
