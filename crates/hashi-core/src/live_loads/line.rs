//! Piecewise-linear influence lines: the kernel the placement searches work on.
//!
//! A line is sampled at increasing stations x₀ < x₁ < … < xₙ (m) and is linear between them and
//! zero outside [x₀, xₙ] (off the deck). Values are the effect of a unit downward force (the
//! output's unit per N); any sign. The adverse part for a sense s = ±1 is max(s η, 0), a
//! piecewise-linear line whose stations are η's plus every zero crossing, so that sums, integrals
//! and maxima over it are exact for the sampled line.

use super::LiveLoadError;

/// An influence line: values at stations (m), linear between them, zero outside them.
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseLinear {
    x: Vec<f64>,
    values: Vec<f64>,
    /// ∫ from x₀ to each station (trapezoids, exact for the piecewise-linear line).
    cumulative: Vec<f64>,
}

impl PiecewiseLinear {
    /// A line through (`x[i]`, `values[i]`): at least two stations, strictly increasing, finite.
    pub fn new(x: Vec<f64>, values: Vec<f64>) -> Result<PiecewiseLinear, LiveLoadError> {
        if x.len() < 2 || x.len() != values.len() {
            return Err(LiveLoadError::Stations { count: x.len(), values: values.len() });
        }
        if let Some(index) = x.iter().zip(&values).position(|(x, v)| !(x.is_finite() && v.is_finite())) {
            return Err(LiveLoadError::NotFinite { index });
        }
        if let Some(index) = x.windows(2).position(|pair| pair[1] <= pair[0]) {
            return Err(LiveLoadError::StationsNotIncreasing { index: index + 1 });
        }
        Ok(PiecewiseLinear::from_parts(x, values))
    }

    /// A line from stations already checked (increasing, finite).
    fn from_parts(x: Vec<f64>, values: Vec<f64>) -> PiecewiseLinear {
        let mut cumulative = Vec::with_capacity(x.len());
        let mut total = 0.0;
        cumulative.push(0.0);
        for i in 1..x.len() {
            total += 0.5 * (values[i - 1] + values[i]) * (x[i] - x[i - 1]);
            cumulative.push(total);
        }
        PiecewiseLinear { x, values, cumulative }
    }

    /// The stations (m).
    pub fn stations(&self) -> &[f64] {
        &self.x
    }

    /// The values at the stations.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The first and last station (m).
    pub fn extent(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// Index i of the segment [xᵢ, xᵢ₊₁] holding `x` (clamped to the first or last segment).
    fn segment(&self, x: f64) -> usize {
        let upper = self.x.partition_point(|station| *station <= x);
        upper.clamp(1, self.x.len() - 1) - 1
    }

    /// The value at `x` (m): linear between stations, the end values at the ends, 0 outside.
    pub fn value_at(&self, x: f64) -> f64 {
        let (first, last) = self.extent();
        if !(x >= first && x <= last) {
            return 0.0;
        }
        let i = self.segment(x);
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let t = (x - x0) / (x1 - x0);
        self.values[i] + t * (self.values[i + 1] - self.values[i])
    }

    /// ∫ η dx over the line (output's unit per N times m: the effect of 1 N/m everywhere).
    pub fn integral(&self) -> f64 {
        self.cumulative[self.cumulative.len() - 1]
    }

    /// ∫ from x₀ to `x` (clamped to the line).
    fn integral_to(&self, x: f64) -> f64 {
        let (first, last) = self.extent();
        if x <= first {
            return 0.0;
        }
        if x >= last {
            return self.integral();
        }
        let i = self.segment(x);
        let v = self.value_at(x);
        self.cumulative[i] + 0.5 * (self.values[i] + v) * (x - self.x[i])
    }

    /// ∫ η dx over [a, b] ∩ the line (a ≤ b, m).
    pub fn integral_between(&self, a: f64, b: f64) -> f64 {
        self.integral_to(b) - self.integral_to(a)
    }

    /// The adverse part max(`sign` η, 0) for `sign` = +1 (the largest effect) or −1 (the most
    /// negative), with every zero crossing of η inserted as a station; non-negative.
    pub fn adverse(&self, sign: f64) -> PiecewiseLinear {
        let mut x = Vec::with_capacity(self.x.len() + 8);
        let mut values = Vec::with_capacity(self.x.len() + 8);
        for i in 0..self.x.len() {
            if i > 0 {
                let (a, b) = (sign * self.values[i - 1], sign * self.values[i]);
                if (a > 0.0 && b < 0.0) || (a < 0.0 && b > 0.0) {
                    let t = a / (a - b);
                    let crossing = self.x[i - 1] + t * (self.x[i] - self.x[i - 1]);
                    if crossing > self.x[i - 1] && crossing < self.x[i] {
                        x.push(crossing);
                        values.push(0.0);
                    }
                }
            }
            x.push(self.x[i]);
            values.push((sign * self.values[i]).max(0.0));
        }
        PiecewiseLinear::from_parts(x, values)
    }

    /// The intervals (m) where the line is positive, merged where they touch.
    pub fn positive_intervals(&self) -> Vec<(f64, f64)> {
        let mut intervals: Vec<(f64, f64)> = Vec::new();
        for i in 1..self.x.len() {
            if self.values[i - 1] > 0.0 || self.values[i] > 0.0 {
                match intervals.last_mut() {
                    Some(last) if last.1 == self.x[i - 1] => last.1 = self.x[i],
                    _ => intervals.push((self.x[i - 1], self.x[i])),
                }
            }
        }
        intervals
    }

    /// Σ cₖ ηₖ over `terms` (coefficient, line), on the union of their stations: exact for
    /// piecewise-linear lines. `None` for no terms.
    pub fn weighted_sum(terms: &[(f64, &PiecewiseLinear)]) -> Option<PiecewiseLinear> {
        let first = terms.first()?;
        let mut stations: Vec<f64> = terms.iter().flat_map(|(_, line)| line.x.iter().copied()).collect();
        stations.sort_by(f64::total_cmp);
        stations.dedup();
        if stations.len() < 2 {
            return Some(first.1.clone());
        }
        let values = stations.iter().map(|x| terms.iter().map(|(c, line)| c * line.value_at(*x)).sum()).collect();
        Some(PiecewiseLinear::from_parts(stations, values))
    }

    /// c₁ η₁ + c₂ η₂ of two lines on the same stations (the rows of one surface).
    pub(crate) fn combine_same_stations(c1: f64, first: &PiecewiseLinear, c2: f64, second: &PiecewiseLinear) -> Self {
        debug_assert_eq!(first.x, second.x);
        let values = first.values.iter().zip(&second.values).map(|(a, b)| c1 * a + c2 * b).collect();
        PiecewiseLinear::from_parts(first.x.clone(), values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(x: &[f64], v: &[f64]) -> PiecewiseLinear {
        PiecewiseLinear::new(x.to_vec(), v.to_vec()).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Values, integrals and the adverse part of a line that changes sign, against hand values.
    #[test]
    fn adverse_part_inserts_the_zero_crossing_and_integrates_exactly() {
        let l = line(&[0.0, 2.0, 4.0], &[2.0, -2.0, -2.0]);
        assert_eq!(l.value_at(1.0), 0.0);
        assert_eq!(l.value_at(-0.1), 0.0);
        assert_eq!(l.value_at(4.0), -2.0);
        assert!((l.integral() - (0.0 - 4.0)).abs() < 1e-15);
        let up = l.adverse(1.0);
        assert_eq!(up.stations(), &[0.0, 1.0, 2.0, 4.0]);
        assert!((up.integral() - 1.0).abs() < 1e-15);
        assert_eq!(up.positive_intervals(), vec![(0.0, 1.0)]);
        let down = l.adverse(-1.0);
        assert!((down.integral() - 5.0).abs() < 1e-15);
        assert_eq!(down.positive_intervals(), vec![(1.0, 4.0)]);
        // 0 up to x = 1, rising to 2 at x = 2, then 2: 1 + 2 over [0.5, 3].
        assert!((down.integral_between(0.5, 3.0) - 3.0).abs() < 1e-15);
        let sum = PiecewiseLinear::weighted_sum(&[(1.0, &up), (1.0, &down)]).unwrap_or_else(|| panic!("terms"));
        // |η| on the union of stations.
        assert!((sum.integral() - 6.0).abs() < 1e-15);
    }

    #[test]
    fn bad_stations_are_refused() {
        assert!(PiecewiseLinear::new(vec![0.0], vec![1.0]).is_err());
        assert!(PiecewiseLinear::new(vec![0.0, 0.0], vec![1.0, 1.0]).is_err());
        assert!(PiecewiseLinear::new(vec![0.0, 1.0], vec![f64::NAN, 1.0]).is_err());
    }
}
