//! Probability papers (the source's Figs. 4-x of impact factors on normal, lognormal and extreme
//! type I paper; Ang & Tang, Probability Concepts in Engineering, 2nd ed., 2007, §7.1.2).
//!
//! The i-th smallest of n samples, x₍ᵢ₎, is plotted at the plotting position pᵢ = i/(n + 1)
//! (Weibull's, unbiased for the expected CDF value of the i-th order statistic) against the
//! paper's reduced variate sᵢ:
//! - normal: s = Φ⁻¹(p), abscissa x;
//! - lognormal: s = Φ⁻¹(p), abscissa ln x (x must be > 0);
//! - extreme type I (largest): s = −ln(−ln p), abscissa x.
//!
//! On its own paper a distribution is a straight line `abscissa = intercept + slope × s`, with
//! intercept = μ, μ_ln or u and slope = σ, σ_ln or 1/α. The fitted line is the least-squares
//! regression of the abscissa on the reduced variate, so its intercept and slope are (graphical)
//! parameter estimates; the correlation coefficient of the points measures straightness.

use super::distributions::{Distribution, standard_normal_inverse_cdf};
use super::error::StatsError;

/// A probability paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProbabilityPaper {
    /// Normal paper: x against Φ⁻¹(p).
    Normal,
    /// Lognormal paper: ln x against Φ⁻¹(p).
    Lognormal,
    /// Extreme type I (largest) paper: x against −ln(−ln p).
    ExtremeTypeI,
}

impl ProbabilityPaper {
    /// The paper on which `distribution` is a straight line, if one of these three.
    pub fn for_distribution(distribution: &Distribution) -> Option<ProbabilityPaper> {
        match distribution {
            Distribution::Normal { .. } => Some(ProbabilityPaper::Normal),
            Distribution::Lognormal { .. } => Some(ProbabilityPaper::Lognormal),
            Distribution::ExtremeTypeI { .. } => Some(ProbabilityPaper::ExtremeTypeI),
            _ => None,
        }
    }

    /// The reduced variate of non-exceedance probability `p` in (0, 1).
    pub fn reduced_variate(self, p: f64) -> Result<f64, StatsError> {
        match self {
            ProbabilityPaper::Normal | ProbabilityPaper::Lognormal => standard_normal_inverse_cdf(p),
            ProbabilityPaper::ExtremeTypeI => {
                super::distributions::check_open_probability(p)?;
                Ok(-(-p.ln()).ln())
            }
        }
    }

    /// The abscissa of a value: x, or ln x on lognormal paper (x must then be > 0).
    pub fn abscissa(self, x: f64) -> f64 {
        match self {
            ProbabilityPaper::Lognormal => x.ln(),
            _ => x,
        }
    }

    /// The distribution that plots as the line `abscissa = intercept + slope × s`
    /// (slope must be > 0).
    pub fn line_distribution(self, line: &StraightLine) -> Result<Distribution, StatsError> {
        match self {
            ProbabilityPaper::Normal => Distribution::normal(line.intercept, line.slope),
            ProbabilityPaper::Lognormal => Distribution::lognormal(line.intercept, line.slope),
            ProbabilityPaper::ExtremeTypeI => Distribution::extreme_type_i(line.intercept, line.slope),
        }
    }
}

/// The Weibull plotting positions i/(n + 1), i = 1..n.
pub fn plotting_positions(count: usize) -> Vec<f64> {
    let denominator = (count + 1) as f64;
    (1..=count).map(|i| i as f64 / denominator).collect()
}

/// One sample on a probability paper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperPoint {
    /// The sample value x₍ᵢ₎ (units of the variable).
    pub value: f64,
    /// Its abscissa on the paper: x, or ln x on lognormal paper.
    pub abscissa: f64,
    /// Its plotting position i/(n + 1).
    pub plotting_position: f64,
    /// Its reduced variate.
    pub reduced_variate: f64,
}

/// A straight line `abscissa = intercept + slope × reduced variate`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StraightLine {
    /// The abscissa at reduced variate 0.
    pub intercept: f64,
    /// The change of abscissa per unit reduced variate.
    pub slope: f64,
}

impl StraightLine {
    /// The abscissa at reduced variate `s`.
    pub fn at(&self, reduced_variate: f64) -> f64 {
        self.intercept + self.slope * reduced_variate
    }
}

/// Samples on a probability paper with their least-squares line.
#[derive(Clone, Debug, PartialEq)]
pub struct PaperPlot {
    /// The paper.
    pub paper: ProbabilityPaper,
    /// The points, in increasing order of value.
    pub points: Vec<PaperPoint>,
    /// The least-squares regression of abscissa on reduced variate.
    pub line: StraightLine,
    /// The Pearson correlation coefficient of (reduced variate, abscissa).
    pub correlation: f64,
}

impl PaperPlot {
    /// The distribution the fitted line represents (see the module documentation).
    pub fn line_distribution(&self) -> Result<Distribution, StatsError> {
        self.paper.line_distribution(&self.line)
    }
}

/// Places `samples` (≥ 2, finite, not all equal; > 0 on lognormal paper) on `paper` and fits the
/// straight line.
pub fn probability_paper(samples: &[f64], paper: ProbabilityPaper) -> Result<PaperPlot, StatsError> {
    if samples.len() < 2 {
        return Err(StatsError::TooFewSamples { got: samples.len(), needed: 2 });
    }
    if let Some(index) = samples.iter().position(|x| !x.is_finite()) {
        return Err(StatsError::NonFiniteSample { index, value: samples[index] });
    }
    if paper == ProbabilityPaper::Lognormal
        && let Some(index) = samples.iter().position(|x| *x <= 0.0)
    {
        return Err(StatsError::NonPositiveSample { index, value: samples[index] });
    }
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    if sorted[0] == sorted[sorted.len() - 1] {
        return Err(StatsError::ZeroSpread { value: sorted[0] });
    }
    let positions = plotting_positions(sorted.len());
    let mut points = Vec::with_capacity(sorted.len());
    for (value, plotting_position) in sorted.iter().zip(positions) {
        points.push(PaperPoint {
            value: *value,
            abscissa: paper.abscissa(*value),
            plotting_position,
            reduced_variate: paper.reduced_variate(plotting_position)?,
        });
    }
    let n = points.len() as f64;
    let mean_s = points.iter().map(|p| p.reduced_variate).sum::<f64>() / n;
    let mean_x = points.iter().map(|p| p.abscissa).sum::<f64>() / n;
    let (mut sxx, mut sss, mut sxs) = (0.0, 0.0, 0.0);
    for point in &points {
        let ds = point.reduced_variate - mean_s;
        let dx = point.abscissa - mean_x;
        sss += ds * ds;
        sxx += dx * dx;
        sxs += ds * dx;
    }
    let slope = sxs / sss;
    let correlation = if sxx > 0.0 { sxs / (sss * sxx).sqrt() } else { 0.0 };
    Ok(PaperPlot { paper, points, line: StraightLine { intercept: mean_x - slope * mean_s, slope }, correlation })
}

/// The sample quantile of non-exceedance probability `p` in (0, 1) read off the same Weibull
/// plotting positions as the probability papers: the i-th smallest of n samples x₍ᵢ₎ stands at
/// pᵢ = i/(n + 1), and between two plotting positions the quantile is linear, so with
/// h = p (n + 1), k = ⌊h⌋:
///
/// x_p = x₍ₖ₎ + (h − k)(x₍ₖ₊₁₎ − x₍ₖ₎), and x₍₁₎ for h < 1, x₍ₙ₎ for h ≥ n.
///
/// This is definition 6 of Hyndman & Fan (1996), "Sample quantiles in statistical packages",
/// The American Statistician 50(4), 361-365 (NumPy's `method="weibull"`). Beyond the outermost
/// plotting positions it is clamped to the smallest or largest sample (with n = 19 samples the
/// 0.95 quantile is exactly the largest). `samples` must be non-empty and finite; units are
/// those of the samples.
pub fn plotting_position_quantile(samples: &[f64], p: f64) -> Result<f64, StatsError> {
    super::distributions::check_open_probability(p)?;
    if samples.is_empty() {
        return Err(StatsError::TooFewSamples { got: 0, needed: 1 });
    }
    if let Some(index) = samples.iter().position(|x| !x.is_finite()) {
        return Err(StatsError::NonFiniteSample { index, value: samples[index] });
    }
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    let h = p * (n + 1) as f64;
    if h < 1.0 {
        return Ok(sorted[0]);
    }
    if h >= n as f64 {
        return Ok(sorted[n - 1]);
    }
    let k = h.floor() as usize; // 1 ≤ k ≤ n − 1
    let (below, above) = (sorted[k - 1], sorted[k]);
    Ok(below + (h - k as f64) * (above - below))
}
