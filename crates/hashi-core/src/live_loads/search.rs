//! The worst placements on a piecewise-linear influence line: a group of concentrated axle
//! loads moved along it, and a uniformly loaded window of fixed length.
//!
//! **Axles.** With the axles at xᵢ = p − d (aᵢ + bᵢ s) (p the lead axle's position, d = ±1 the
//! direction of travel, aᵢ the fixed part of axle i's distance behind the lead and s the one
//! variable gap, bᵢ = 1 for the axles behind it), the effect Σ Pᵢ g(xᵢ) of a piecewise-linear g
//! is piecewise linear in (p, s) on the cells cut by the lines "axle i on station v" and the
//! bounds of s, so its maximum is at a vertex of that arrangement: an axle on a station with s
//! at a bound, or one axle before the variable gap and one behind it both on stations (s
//! between its bounds). Every such vertex is evaluated, in both directions of travel: the
//! maximum of the sampled line is found exactly, not approximately. Two counting rules:
//! [`AxleCounting::AdverseAxlesOnly`] (AASHTO LRFD 3.6.1.3.1: "axles that do not contribute
//! to the extreme force effect under consideration shall be neglected"; g is the adverse part,
//! whose stations include the zero crossings) and [`AxleCounting::WholeGroup`] (EN 1991-2
//! 4.3.2(1)a: only complete tandem systems; the group's total with all its axles on the deck,
//! or nothing when no such placement is adverse).
//!
//! **Window.** F(s) = ∫ₛ^{s+D} g dx of a piecewise-linear g is piecewise quadratic in s between
//! the points where s or s + D is a station; its maximum is at such a point or where
//! F′(s) = g(s + D) − g(s) = 0 inside a piece, and each of those is evaluated.

use super::LiveLoadError;
use super::line::PiecewiseLinear;
use crate::interaction::Direction;

/// A gap between consecutive axles (m): fixed when `min_m == max_m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gap {
    /// Shortest gap (m).
    pub min_m: f64,
    /// Longest gap (m).
    pub max_m: f64,
}

impl Gap {
    /// A fixed gap (m).
    pub fn fixed(gap_m: f64) -> Gap {
        Gap { min_m: gap_m, max_m: gap_m }
    }
}

/// A group of axles in a row: loads from the lead axle back (N, downward) and the gaps between
/// consecutive axles (one fewer than the loads; at most one variable).
#[derive(Clone, Debug, PartialEq)]
pub struct AxleGroup {
    /// Axle loads (N), lead axle first.
    pub loads_n: Vec<f64>,
    /// Gaps (m) between axle i and i + 1.
    pub gaps: Vec<Gap>,
}

/// Which axles of a group count toward its effect. An axle off the line (off the deck)
/// contributes nothing; a whole group must lie on the line with all its axles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AxleCounting {
    /// Only the axles on the adverse part of the line (AASHTO LRFD 3.6.1.3.1).
    AdverseAxlesOnly,
    /// All axles or none (EN 1991-2 4.3.2(1)a, complete tandem systems), all on the line.
    WholeGroup,
}

/// Where a group of axles gives its worst effect on a line.
#[derive(Clone, Debug, PartialEq)]
pub struct AxlePlacement {
    /// The effect along the sense searched, ≥ 0 (output's unit; multiply by the sense's sign
    /// for the signed effect).
    pub effect: f64,
    /// Direction of travel of the group (the lead axle ahead).
    pub direction: Direction,
    /// The gaps used (m), lead first.
    pub gaps_m: Vec<f64>,
    /// The axles' positions x (m), lead first.
    pub axle_x_m: Vec<f64>,
    /// Whether each axle counts (on an adverse part; always all for a whole group).
    pub counted: Vec<bool>,
}

impl AxleGroup {
    /// Checks loads (finite, ≥ 0) and gaps (finite, 0 ≤ min ≤ max, at most one variable).
    fn check(&self) -> Result<Option<usize>, LiveLoadError> {
        if self.loads_n.is_empty() || self.gaps.len() + 1 != self.loads_n.len() {
            return Err(LiveLoadError::AxleGroup("give one load per axle and one gap between consecutive axles"));
        }
        if self.loads_n.iter().any(|load| !(load.is_finite() && *load >= 0.0)) {
            return Err(LiveLoadError::AxleGroup("axle loads must be finite and not negative"));
        }
        if self.gaps.iter().any(|gap| !(gap.min_m.is_finite() && gap.max_m.is_finite() && 0.0 <= gap.min_m)) {
            return Err(LiveLoadError::AxleGroup("gaps must be finite and not negative"));
        }
        if self.gaps.iter().any(|gap| gap.max_m < gap.min_m) {
            return Err(LiveLoadError::AxleGroup("a gap's longest value is below its shortest"));
        }
        let variable: Vec<usize> = (0..self.gaps.len()).filter(|i| self.gaps[*i].max_m > self.gaps[*i].min_m).collect();
        if variable.len() > 1 {
            return Err(LiveLoadError::AxleGroup("at most one gap may vary"));
        }
        Ok(variable.first().copied())
    }
}

/// The placement of `group` that makes `sign` × the effect on `line` largest (`sign` = +1 for
/// the maximum, −1 for the minimum), counting axles by `counting`. `None` when no placement
/// gives an adverse effect (the group is then left off).
pub fn worst_axle_placement(
    line: &PiecewiseLinear,
    group: &AxleGroup,
    counting: AxleCounting,
    sign: f64,
) -> Result<Option<AxlePlacement>, LiveLoadError> {
    let variable = group.check()?;
    // g: the function summed at the axles, and its stations (the candidates' vertices).
    let adverse;
    let g = match counting {
        AxleCounting::AdverseAxlesOnly => {
            adverse = line.adverse(sign);
            &adverse
        }
        AxleCounting::WholeGroup => line,
    };
    let stations = g.stations();
    // Fixed part aᵢ of each axle's distance behind the lead, and whether the variable gap is
    // ahead of it (bᵢ).
    let axles = group.loads_n.len();
    let mut fixed = vec![0.0; axles];
    let mut behind_variable = vec![false; axles];
    for i in 1..axles {
        let gap = group.gaps[i - 1];
        fixed[i] = fixed[i - 1] + if Some(i - 1) == variable { 0.0 } else { gap.min_m };
        behind_variable[i] = behind_variable[i - 1] || Some(i - 1) == variable;
    }
    let bounds = variable.map_or((0.0, 0.0), |v| (group.gaps[v].min_m, group.gaps[v].max_m));
    let (first, last) = g.extent();
    let on_line = |x: f64| x >= first - 1e-9 * (1.0 + first.abs()) && x <= last + 1e-9 * (1.0 + last.abs());
    let effect = |lead: f64, s: f64, direction: f64| -> f64 {
        let mut total = 0.0;
        for i in 0..axles {
            let x = lead - direction * (fixed[i] + if behind_variable[i] { s } else { 0.0 });
            if counting == AxleCounting::WholeGroup && !on_line(x) {
                // A group partly off the deck is not a complete group.
                return 0.0;
            }
            total += group.loads_n[i] * g.value_at(x);
        }
        match counting {
            AxleCounting::AdverseAxlesOnly => total,
            AxleCounting::WholeGroup => sign * total,
        }
    };
    let mut best: Option<(f64, f64, f64, Direction)> = None;
    let mut consider = |lead: f64, s: f64, travel: Direction| {
        let value = effect(lead, s, travel.sign());
        if value > 0.0 && best.is_none_or(|(current, ..)| value > current) {
            best = Some((value, lead, s, travel));
        }
    };
    for travel in [Direction::Increasing, Direction::Decreasing] {
        let d = travel.sign();
        let gaps: &[f64] = if variable.is_some() { &[bounds.0, bounds.1] } else { &[0.0] };
        for &s in gaps {
            for i in 0..axles {
                let behind = fixed[i] + if behind_variable[i] { s } else { 0.0 };
                for v in stations {
                    consider(v + d * behind, s, travel);
                }
            }
        }
        if variable.is_none() {
            continue;
        }
        // One axle ahead of the variable gap on station va, one behind it on station vb:
        // lead = va + d aᵢ and s = d (lead − vb) − aₖ within the bounds.
        for i in (0..axles).filter(|i| !behind_variable[*i]) {
            for k in (0..axles).filter(|k| behind_variable[*k]) {
                for va in stations {
                    let lead = va + d * fixed[i];
                    // vb = lead − d (aₖ + s), s ∈ (min, max): an interval of stations.
                    let (first, second) = (lead - d * (fixed[k] + bounds.0), lead - d * (fixed[k] + bounds.1));
                    let (low, high) = if first <= second { (first, second) } else { (second, first) };
                    let start = stations.partition_point(|x| *x < low);
                    for vb in stations[start..].iter().take_while(|x| **x <= high) {
                        let s = (d * (lead - vb) - fixed[k]).clamp(bounds.0, bounds.1);
                        consider(lead, s, travel);
                    }
                }
            }
        }
    }
    Ok(best.map(|(value, lead, s, direction)| {
        let d = direction.sign();
        let axle_x_m: Vec<f64> =
            (0..axles).map(|i| lead - d * (fixed[i] + if behind_variable[i] { s } else { 0.0 })).collect();
        let gaps_m =
            (0..axles.saturating_sub(1)).map(|i| if Some(i) == variable { s } else { group.gaps[i].min_m }).collect();
        let counted = axle_x_m
            .iter()
            .map(|x| match counting {
                AxleCounting::AdverseAxlesOnly => g.value_at(*x) > 0.0,
                AxleCounting::WholeGroup => true,
            })
            .collect();
        AxlePlacement { effect: value, direction, gaps_m, axle_x_m, counted }
    }))
}

/// The window [s, s + `length_m`] within the line's extent that makes ∫ g dx largest, for a
/// non-negative piecewise-linear `g` (an adverse part): (s, the integral). A window longer than
/// the line covers it all.
pub fn worst_window(g: &PiecewiseLinear, length_m: f64) -> (f64, f64) {
    let (first, last) = g.extent();
    if length_m >= last - first {
        return (first, g.integral());
    }
    let upper = last - length_m;
    let window = |s: f64| g.integral_between(s, s + length_m);
    let mut breaks: Vec<f64> = g
        .stations()
        .iter()
        .flat_map(|x| [*x, *x - length_m])
        .filter(|s| *s >= first && *s <= upper)
        .chain([first, upper])
        .collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let slope = |s: f64| g.value_at(s + length_m) - g.value_at(s);
    let mut best = (first, window(first));
    let mut consider = |s: f64| {
        let value = window(s);
        if value > best.1 {
            best = (s, value);
        }
    };
    for pair in breaks.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        consider(a);
        // F′ is linear on (a, b): a root inside is a stationary point (a maximum when F′
        // goes from + to −).
        let (fa, fb) = (slope(a), slope(b));
        if fa > 0.0 && fb < 0.0 {
            consider(a + fa / (fa - fb) * (b - a));
        }
    }
    consider(upper);
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangle(span: f64, at: f64, spacing: f64) -> PiecewiseLinear {
        let n = (span / spacing).round() as usize;
        let x: Vec<f64> = (0..=n).map(|i| span * i as f64 / n as f64).collect();
        let v = x.iter().map(|a| crate::analytical::influence::simply_supported_moment(span, *a, at)).collect();
        PiecewiseLinear::new(x, v).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Two equal axles 1.2 m apart on the mid-span moment line of a 10 m span: P (L/4) +
    /// P (L/4 − 0.6) (one axle at mid-span); none adverse for the minimum.
    #[test]
    fn tandem_on_a_triangle() {
        let line = triangle(10.0, 5.0, 0.5);
        let group = AxleGroup { loads_n: vec![1.0, 1.0], gaps: vec![Gap::fixed(1.2)] };
        let best = worst_axle_placement(&line, &group, AxleCounting::AdverseAxlesOnly, 1.0)
            .unwrap_or_else(|e| panic!("{e}"))
            .unwrap_or_else(|| panic!("adverse"));
        assert!((best.effect - (2.5 + 1.9)).abs() < 1e-12, "{best:?}");
        assert!(
            worst_axle_placement(&line, &group, AxleCounting::WholeGroup, -1.0)
                .unwrap_or_else(|e| panic!("{e}"))
                .is_none()
        );
    }

    /// A complete group stays on the line. The line is 1 at its end x = 0, −1 from x = 1.2 m on:
    /// every complete tandem on it sums to less than zero (none is placed), while half of it off
    /// the deck would have given 1; counting adverse axles only, one axle on the end gives 1.
    #[test]
    fn a_whole_group_stays_on_the_line() {
        let line = PiecewiseLinear::new(vec![0.0, 1.2, 10.0], vec![1.0, -1.0, -1.0]).unwrap_or_else(|e| panic!("{e}"));
        let group = AxleGroup { loads_n: vec![1.0, 1.0], gaps: vec![Gap::fixed(1.2)] };
        let whole =
            worst_axle_placement(&line, &group, AxleCounting::WholeGroup, 1.0).unwrap_or_else(|e| panic!("{e}"));
        assert!(whole.is_none(), "{whole:?}");
        let adverse = worst_axle_placement(&line, &group, AxleCounting::AdverseAxlesOnly, 1.0)
            .unwrap_or_else(|e| panic!("{e}"))
            .unwrap_or_else(|| panic!("adverse"));
        assert!((adverse.effect - 1.0).abs() < 1e-12, "{adverse:?}");
    }

    /// A unit window of 2 m on a triangle peaking at 5 (value 2.5, slopes ±1/2): centred on the
    /// peak, ∫ = 2 × 2.5 − 1/2 = 4.5, found between stations (every 0.7 m, and the peak).
    #[test]
    fn window_centred_on_the_peak() {
        let mut x: Vec<f64> = (0..=14).map(|i| 0.7 * i as f64).chain([5.0, 10.0]).collect();
        x.sort_by(f64::total_cmp);
        let v = x.iter().map(|a| crate::analytical::influence::simply_supported_moment(10.0, *a, 5.0)).collect();
        let line = PiecewiseLinear::new(x, v).unwrap_or_else(|e| panic!("{e}"));
        let (start, integral) = worst_window(&line, 2.0);
        assert!((integral - 4.5).abs() < 1e-12 && (start - 4.0).abs() < 1e-9, "{start} {integral}");
    }
}
