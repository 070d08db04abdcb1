//! Fitting distributions to Monte Carlo results, goodness of fit, convergence and histograms.
//!
//! - [`fit_normal`]: μ̂ = sample mean (the MLE), σ̂ = sample standard deviation with n − 1 (the
//!   square root of the unbiased variance; the MLE's divisor n would be low by √((n−1)/n)).
//! - [`fit_lognormal`]: the same on ln x (the MLE of μ_ln; σ_ln with n − 1).
//! - [`fit_extreme_type_i`]: method of moments (1/α = s √6/π, u = x̄ − γ/α) or maximum
//!   likelihood (the scale solves 1/α = x̄ − Σ xᵢ e^{−α xᵢ} / Σ e^{−α xᵢ}, then
//!   u = −(1/α) ln(Σ e^{−α xᵢ}/n); Gumbel 1958, §6.2; solved by safeguarded Newton).
//!
//! Every fit reports asymptotic standard errors of its two parameters, which is what a
//! tolerance on a recovered parameter should be based on.
//!
//! Goodness of fit: the Kolmogorov-Smirnov statistic D_n = sup |F_n − F| with its p-value from
//! the asymptotic Kolmogorov distribution, and the correlation coefficient of the points on the
//! matching probability paper ([`super::probability_paper()`]). **When the distribution was fitted
//! to the same samples, the KS p-value is too large** (the fit pulls F towards F_n; Lilliefors
//! 1967): use it to compare candidate distributions, not as a test at a nominal level.

use std::f64::consts::PI;

use super::distributions::{Distribution, EULER_GAMMA};
use super::error::StatsError;
use super::probability_paper::{ProbabilityPaper, probability_paper};

/// How the parameters of a [`Fit`] were estimated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FitMethod {
    /// Method of moments.
    Moments,
    /// Maximum likelihood.
    MaximumLikelihood,
    /// Mean by maximum likelihood (which is also the moment estimate), standard deviation
    /// with the unbiased divisor n − 1 (normal and lognormal fits).
    MeanAndUnbiasedStd,
}

/// A distribution fitted to samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// The fitted distribution (`Normal`, `Lognormal` or `ExtremeTypeI`).
    pub distribution: Distribution,
    /// How it was estimated.
    pub method: FitMethod,
    /// The number of samples.
    pub sample_count: usize,
    /// Asymptotic standard errors of the two parameters, in the order of the variant's fields:
    /// (mean, std), (mu_ln, sigma_ln) or (location, scale); in the parameters' units.
    pub standard_errors: [f64; 2],
}

/// Checks that there are at least `needed` samples, all finite, not all equal.
fn check_samples(samples: &[f64], needed: usize) -> Result<(), StatsError> {
    if samples.len() < needed {
        return Err(StatsError::TooFewSamples { got: samples.len(), needed });
    }
    check_finite(samples)?;
    let first = samples[0];
    if samples.iter().all(|x| *x == first) {
        return Err(StatsError::ZeroSpread { value: first });
    }
    Ok(())
}

fn check_finite(samples: &[f64]) -> Result<(), StatsError> {
    match samples.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(StatsError::NonFiniteSample { index, value: samples[index] }),
        None => Ok(()),
    }
}

/// Mean and the standard deviation with divisor n − 1 (two passes, n ≥ 2).
fn mean_and_std(samples: &[f64]) -> (f64, f64) {
    let n = samples.len() as f64;
    let mean = samples.iter().sum::<f64>() / n;
    let sum_squares: f64 = samples.iter().map(|x| (x - mean).powi(2)).sum();
    (mean, (sum_squares / (n - 1.0)).sqrt())
}

/// Fits a normal distribution: sample mean and standard deviation (n − 1). Standard errors:
/// σ̂/√n for the mean and σ̂/√(2(n − 1)) for the standard deviation (normal theory).
/// Needs ≥ 2 finite samples that are not all equal.
pub fn fit_normal(samples: &[f64]) -> Result<Fit, StatsError> {
    check_samples(samples, 2)?;
    let (mean, std) = mean_and_std(samples);
    let n = samples.len() as f64;
    Ok(Fit {
        distribution: Distribution::normal(mean, std)?,
        method: FitMethod::MeanAndUnbiasedStd,
        sample_count: samples.len(),
        standard_errors: [std / n.sqrt(), std / (2.0 * (n - 1.0)).sqrt()],
    })
}

/// Fits a lognormal distribution by the normal fit of ln x (see [`fit_normal`]; the standard
/// errors are those of μ_ln and σ_ln). Needs ≥ 2 samples, all finite and > 0, not all equal.
pub fn fit_lognormal(samples: &[f64]) -> Result<Fit, StatsError> {
    check_samples(samples, 2)?;
    if let Some(index) = samples.iter().position(|x| *x <= 0.0) {
        return Err(StatsError::NonPositiveSample { index, value: samples[index] });
    }
    let logs: Vec<f64> = samples.iter().map(|x| x.ln()).collect();
    let normal = fit_normal(&logs)?;
    let (mu_ln, sigma_ln) = match normal.distribution {
        Distribution::Normal { mean, std } => (mean, std),
        _ => (f64::NAN, f64::NAN),
    };
    Ok(Fit { distribution: Distribution::lognormal(mu_ln, sigma_ln)?, ..normal })
}

/// Skewness of the extreme type I distribution, 12 √6 ζ(3)/π³.
const GUMBEL_SKEWNESS: f64 = 1.139_547_099_404_648_7;
/// Excess kurtosis of the extreme type I distribution, 12/5.
const GUMBEL_EXCESS_KURTOSIS: f64 = 2.4;

/// Fits an extreme type I (largest) distribution by `method` ([`FitMethod::Moments`] or
/// [`FitMethod::MaximumLikelihood`]; `MeanAndUnbiasedStd` is taken as `Moments`). Needs ≥ 3
/// finite samples, not all equal.
///
/// Standard errors (asymptotic, in units of the fitted scale β = 1/α, n samples):
/// - maximum likelihood, from the inverse Fisher information: Var(β̂) = 6β²/(π² n)
///   = 0.6079 β²/n and Var(û) = (1 + 6(1 − γ)²/π²) β²/n = 1.1087 β²/n.
/// - moments, by the delta method with the Gumbel skewness 1.1395 and excess kurtosis 2.4:
///   Var(s) ≈ σ² (κ + 2)/(4n), Cov(x̄, s) ≈ skewness σ²/(2n); then Var(β̂) = 1.1 β²/n and
///   Var(û) = 1.168 β²/n.
pub fn fit_extreme_type_i(samples: &[f64], method: FitMethod) -> Result<Fit, StatsError> {
    check_samples(samples, 3)?;
    let n = samples.len() as f64;
    let (mean, std) = mean_and_std(samples);
    let root6_over_pi = 6f64.sqrt() / PI;
    let moments_scale = std * root6_over_pi;
    match method {
        FitMethod::Moments | FitMethod::MeanAndUnbiasedStd => {
            let scale = moments_scale;
            let location = mean - EULER_GAMMA * scale;
            // Delta method: Var(s) = σ² (κ_excess + 2)/(4n), Cov(x̄, s) = γ₁ σ²/(2n),
            // β̂ = c s with c = √6/π, û = x̄ − γ c s.
            let variance_s = std * std * (GUMBEL_EXCESS_KURTOSIS + 2.0) / (4.0 * n);
            let covariance_mean_s = GUMBEL_SKEWNESS * std * std / (2.0 * n);
            let variance_scale = root6_over_pi.powi(2) * variance_s;
            let c = EULER_GAMMA * root6_over_pi;
            let variance_location = std * std / n + c * c * variance_s - 2.0 * c * covariance_mean_s;
            Ok(Fit {
                distribution: Distribution::extreme_type_i(location, scale)?,
                method: FitMethod::Moments,
                sample_count: samples.len(),
                standard_errors: [variance_location.max(0.0).sqrt(), variance_scale.sqrt()],
            })
        }
        FitMethod::MaximumLikelihood => {
            let scale = gumbel_mle_scale(samples, mean, moments_scale)?;
            let minimum = samples.iter().copied().fold(f64::INFINITY, f64::min);
            let sum: f64 = samples.iter().map(|x| (-(x - minimum) / scale).exp()).sum();
            let location = minimum - scale * (sum / n).ln();
            let variance_scale = 6.0 / (PI * PI) * scale * scale / n;
            let variance_location = (1.0 + 6.0 * (1.0 - EULER_GAMMA).powi(2) / (PI * PI)) * scale * scale / n;
            Ok(Fit {
                distribution: Distribution::extreme_type_i(location, scale)?,
                method: FitMethod::MaximumLikelihood,
                sample_count: samples.len(),
                standard_errors: [variance_location.sqrt(), variance_scale.sqrt()],
            })
        }
    }
}

/// The maximum-likelihood scale β of the extreme type I distribution: the root of
/// f(β) = β − x̄ + Σ xᵢ wᵢ / Σ wᵢ, wᵢ = e^{−(xᵢ − x_min)/β} (shifted by x_min so that no weight
/// overflows). f′(β) = 1 + Var_w(x)/β² > 0 and f(β) ≥ β − (x̄ − x_min), so the root is unique
/// in (0, x̄ − x_min]; Newton steps from the moment estimate, with bisection whenever a step
/// would leave the bracket.
fn gumbel_mle_scale(samples: &[f64], mean: f64, start: f64) -> Result<f64, StatsError> {
    const ITERATIONS: usize = 200;
    let minimum = samples.iter().copied().fold(f64::INFINITY, f64::min);
    let evaluate = |beta: f64| {
        let (mut sw, mut swy, mut swyy) = (0.0, 0.0, 0.0);
        for x in samples {
            let y = x - minimum;
            let w = (-y / beta).exp();
            sw += w;
            swy += w * y;
            swyy += w * y * y;
        }
        let weighted_mean = swy / sw;
        let weighted_variance = (swyy / sw - weighted_mean * weighted_mean).max(0.0);
        (beta - (mean - minimum) + weighted_mean, 1.0 + weighted_variance / (beta * beta))
    };
    let mut low = 0.0;
    let mut high = mean - minimum;
    let mut beta = if start > low && start < high { start } else { 0.5 * high };
    for _ in 0..ITERATIONS {
        let (value, slope) = evaluate(beta);
        if value == 0.0 {
            return Ok(beta);
        }
        if value > 0.0 {
            high = beta;
        } else {
            low = beta;
        }
        let mut next = beta - value / slope;
        if !(next > low && next < high) {
            next = 0.5 * (low + high);
        }
        if (next - beta).abs() <= 1e-14 * beta {
            return Ok(next);
        }
        beta = next;
    }
    Err(StatsError::NoConvergence { method: "extreme type I maximum likelihood", iterations: ITERATIONS })
}

/// The one-sample Kolmogorov-Smirnov test of samples against a distribution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KolmogorovSmirnov {
    /// D_n = max(D⁺, D⁻), D⁺ = max(i/n − F(x₍ᵢ₎)), D⁻ = max(F(x₍ᵢ₎) − (i − 1)/n).
    pub statistic: f64,
    /// p-value Q_KS((√n + 0.12 + 0.11/√n) D_n), Stephens' (1970) correction of the asymptotic
    /// distribution, good for n ≥ 5 or so (Press et al., Numerical Recipes, 3rd ed., 2007,
    /// eq. 14.3.18). See the module documentation on fitted parameters.
    pub p_value: f64,
    /// The uncorrected asymptotic p-value Q_KS(√n D_n) (Kolmogorov 1933; what statrs's
    /// `TwoSidedAsymptotic` computes).
    pub asymptotic_p_value: f64,
    /// The number of samples n.
    pub sample_count: usize,
}

/// Q_KS(λ) = P(√n D_n > λ) as n → ∞ = 2 Σ_{k≥1} (−1)^{k−1} e^{−2k²λ²}, evaluated for λ < 1.18 by
/// the equivalent (Jacobi theta) form 1 − (√(2π)/λ) Σ_{k≥1} e^{−(2k−1)²π²/(8λ²)}, which
/// converges fast where the alternating series does not. Q_KS(λ ≤ 0) = 1.
pub fn kolmogorov_survival(lambda: f64) -> f64 {
    if lambda.is_nan() {
        return f64::NAN;
    }
    if lambda <= 0.0 {
        return 1.0;
    }
    if lambda < 1.18 {
        let factor = -PI * PI / (8.0 * lambda * lambda);
        let mut sum = 0.0;
        for k in 1..=20 {
            let odd = (2 * k - 1) as f64;
            let term = (factor * odd * odd).exp();
            sum += term;
            if term < 1e-17 * sum {
                break;
            }
        }
        (1.0 - (2.0 * PI).sqrt() / lambda * sum).clamp(0.0, 1.0)
    } else {
        let mut sum = 0.0;
        let mut sign = 1.0;
        for k in 1..=100 {
            let kf = k as f64;
            let term = (-2.0 * kf * kf * lambda * lambda).exp();
            sum += sign * term;
            sign = -sign;
            if term < 1e-17 * sum.abs() {
                break;
            }
        }
        (2.0 * sum).clamp(0.0, 1.0)
    }
}

/// The Kolmogorov-Smirnov test of `samples` (≥ 1, all finite) against `distribution`.
pub fn kolmogorov_smirnov(samples: &[f64], distribution: &Distribution) -> Result<KolmogorovSmirnov, StatsError> {
    if samples.is_empty() {
        return Err(StatsError::TooFewSamples { got: 0, needed: 1 });
    }
    check_finite(samples)?;
    distribution.validate()?;
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len() as f64;
    let mut statistic: f64 = 0.0;
    for (i, x) in sorted.iter().enumerate() {
        let f = distribution.cdf(*x);
        let above = (i + 1) as f64 / n - f;
        let below = f - i as f64 / n;
        statistic = statistic.max(above).max(below);
    }
    let root_n = n.sqrt();
    Ok(KolmogorovSmirnov {
        statistic,
        p_value: kolmogorov_survival((root_n + 0.12 + 0.11 / root_n) * statistic),
        asymptotic_p_value: kolmogorov_survival(root_n * statistic),
        sample_count: sorted.len(),
    })
}

/// Goodness of fit of a distribution to samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoodnessOfFit {
    /// The Kolmogorov-Smirnov test.
    pub kolmogorov_smirnov: KolmogorovSmirnov,
    /// The paper matching the distribution (normal, lognormal, extreme type I), if any.
    pub paper: Option<ProbabilityPaper>,
    /// The correlation coefficient of the points on that paper (1 = a perfect straight line),
    /// if there is a matching paper.
    pub probability_paper_correlation: Option<f64>,
}

/// Kolmogorov-Smirnov test and probability-paper correlation of `samples` against
/// `distribution` (the paper is the one for the distribution's family; truncated normal,
/// uniform and deterministic have none). Needs ≥ 2 samples for the paper.
pub fn goodness_of_fit(samples: &[f64], distribution: &Distribution) -> Result<GoodnessOfFit, StatsError> {
    let kolmogorov_smirnov = kolmogorov_smirnov(samples, distribution)?;
    let paper = ProbabilityPaper::for_distribution(distribution);
    let probability_paper_correlation = match paper {
        Some(paper) => Some(probability_paper(samples, paper)?.correlation),
        None => None,
    };
    Ok(GoodnessOfFit { kolmogorov_smirnov, paper, probability_paper_correlation })
}

/// Running mean and variance by Welford's algorithm (Welford 1962; Knuth, TAOCP vol. 2, 3rd
/// ed., §4.2.2), numerically stable for long runs of nearly equal values.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunningStatistics {
    count: u64,
    mean: f64,
    sum_squared_deviations: f64,
}

impl RunningStatistics {
    /// An empty accumulator.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one value.
    pub fn push(&mut self, value: f64) {
        self.count += 1;
        let delta = value - self.mean;
        self.mean += delta / self.count as f64;
        self.sum_squared_deviations += delta * (value - self.mean);
    }

    /// Combines with another accumulator (Chan, Golub & LeVeque 1979). The result equals the
    /// sequential one up to round-off, **not bit for bit**: for bit-identical aggregates across
    /// thread counts, collect per-sample results by index and push them in index order.
    pub fn merge(&mut self, other: &RunningStatistics) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *other;
            return;
        }
        let total = self.count + other.count;
        let delta = other.mean - self.mean;
        let (na, nb, n) = (self.count as f64, other.count as f64, total as f64);
        self.mean += delta * nb / n;
        self.sum_squared_deviations += other.sum_squared_deviations + delta * delta * na * nb / n;
        self.count = total;
    }

    /// The number of values.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The mean, or `None` before the first value.
    pub fn mean(&self) -> Option<f64> {
        (self.count > 0).then_some(self.mean)
    }

    /// The sample variance with divisor n − 1, or `None` below two values.
    pub fn variance(&self) -> Option<f64> {
        (self.count > 1).then(|| self.sum_squared_deviations / (self.count - 1) as f64)
    }

    /// The sample standard deviation (n − 1), or `None` below two values.
    pub fn std(&self) -> Option<f64> {
        self.variance().map(f64::sqrt)
    }

    /// The standard error of the mean, s/√n, or `None` below two values.
    pub fn standard_error(&self) -> Option<f64> {
        self.std().map(|s| s / (self.count as f64).sqrt())
    }
}

/// The running mean and standard deviation after each sample (the source's convergence plots).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunningPoint {
    /// Samples so far (1-based).
    pub count: usize,
    /// Mean of the first `count` samples.
    pub mean: f64,
    /// Standard deviation (n − 1) of the first `count` samples; `None` for `count` = 1.
    pub std: Option<f64>,
}

/// The running mean and standard deviation against sample count, in the order given (pass the
/// samples in sample-index order for a reproducible curve). Non-finite samples are an error.
pub fn running_statistics(samples: &[f64]) -> Result<Vec<RunningPoint>, StatsError> {
    check_finite(samples)?;
    let mut accumulator = RunningStatistics::new();
    Ok(samples
        .iter()
        .enumerate()
        .map(|(i, x)| {
            accumulator.push(*x);
            RunningPoint { count: i + 1, mean: accumulator.mean, std: accumulator.std() }
        })
        .collect())
}

/// Counts of samples in bins.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    /// Bin edges, increasing, one more than the bins. Bin j is `[edges[j], edges[j + 1])`, the
    /// last bin also includes its upper edge.
    pub edges: Vec<f64>,
    /// Samples in each bin.
    pub counts: Vec<usize>,
    /// Samples below the first edge.
    pub below: usize,
    /// Samples above the last edge.
    pub above: usize,
}

impl Histogram {
    /// The total number of samples counted, including those outside the edges.
    pub fn total(&self) -> usize {
        self.counts.iter().sum::<usize>() + self.below + self.above
    }

    /// The probability density of each bin, count / (total × width) (1/unit of the samples),
    /// comparable with a distribution's pdf.
    pub fn density(&self) -> Vec<f64> {
        let total = self.total().max(1) as f64;
        self.counts.iter().zip(self.edges.windows(2)).map(|(c, e)| *c as f64 / (total * (e[1] - e[0]))).collect()
    }
}

/// A histogram of `bins` ≥ 1 equal-width bins from the smallest to the largest sample. Samples
/// must be finite and not all equal (then give edges with [`histogram_with_edges`]).
pub fn histogram(samples: &[f64], bins: usize) -> Result<Histogram, StatsError> {
    if bins == 0 {
        return Err(StatsError::InvalidHistogram { reason: "at least one bin is needed" });
    }
    check_samples(samples, 1)?;
    let minimum = samples.iter().copied().fold(f64::INFINITY, f64::min);
    let maximum = samples.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let width = (maximum - minimum) / bins as f64;
    let mut edges: Vec<f64> = (0..=bins).map(|j| minimum + j as f64 * width).collect();
    edges[bins] = maximum;
    histogram_with_edges(samples, &edges)
}

/// A histogram with the given edges (≥ 2, finite, strictly increasing). Samples must be finite.
pub fn histogram_with_edges(samples: &[f64], edges: &[f64]) -> Result<Histogram, StatsError> {
    if edges.len() < 2 {
        return Err(StatsError::InvalidHistogram { reason: "at least two edges are needed" });
    }
    if edges.iter().any(|e| !e.is_finite()) {
        return Err(StatsError::InvalidHistogram { reason: "edges must be finite" });
    }
    if edges.windows(2).any(|e| e[1] <= e[0]) {
        return Err(StatsError::InvalidHistogram { reason: "edges must be strictly increasing" });
    }
    check_finite(samples)?;
    let bins = edges.len() - 1;
    let (first, last) = (edges[0], edges[bins]);
    let mut histogram = Histogram { edges: edges.to_vec(), counts: vec![0; bins], below: 0, above: 0 };
    for x in samples {
        if *x < first {
            histogram.below += 1;
        } else if *x > last {
            histogram.above += 1;
        } else {
            // The number of edges ≤ x, minus one, is the bin; x = last goes to the last bin.
            let bin = (edges.partition_point(|e| e <= x) - 1).min(bins - 1);
            histogram.counts[bin] += 1;
        }
    }
    Ok(histogram)
}
