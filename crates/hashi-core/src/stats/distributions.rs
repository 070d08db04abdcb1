//! Typed probability distributions of the Monte Carlo variables (the source's section 4.3: speed
//! normal, bump height extreme type I, axle loads lognormal, path offset normal) and of the
//! outputs whose exceedance probabilities are assessed.
//!
//! A [`Distribution`] is plain data (an enum with its parameters). The constructors
//! (`Distribution::normal`, `Distribution::lognormal_from_mean_std`, ...) validate and return a
//! [`StatsError`] naming the parameter at fault; a value built literally can be checked with
//! [`Distribution::validate`]. Methods on an invalid value never panic; they return NaN or an
//! error.
//!
//! Conventions:
//! - `cdf(x)` = P(X ≤ x); `survival(x)` = P(X > x), computed directly (not as 1 − cdf) so that
//!   small exceedance probabilities keep their relative precision.
//! - `inverse_cdf(p)` accepts p in the open interval (0, 1) only (statrs's `erfc_inv` returns
//!   ±∞ at the ends, and the unbounded distributions have no finite 0 or 1 quantile).
//! - Sampling is by inversion: every draw of every distribution consumes exactly one 64-bit word
//!   of the random stream, turned into a uniform U in (0, 1) by [`open_unit_uniform`], and
//!   returns `inverse_cdf(U)`. `Deterministic` consumes (and ignores) its word too, so that making
//!   one variable deterministic (the source's runs at fixed speeds) leaves the numbers drawn for
//!   all the other variables unchanged. Inversion is also what Latin hypercube plans need.
//!   Reproducibility thus depends only on ChaCha8 (rand_chacha), this file and statrs's
//!   `erfc`/`erfc_inv`, not on rand_distr's algorithms.
//!
//! Accuracy: statrs 0.19's `erfc`, behind every normal, lognormal and truncated-normal CDF here,
//! is accurate to about 1e-10 relative (measured against mpmath over [0, 26]); its `erfc_inv` to
//! about 1e-16. So `cdf`/`survival` of those families carry ~1e-10 relative error (without
//! cancellation in either tail), and a truncated normal's CDF an absolute error of ~1e-10 times
//! the parent's tail probability beyond the nearer bound over the truncated mass. The extreme
//! type I and uniform formulas are closed forms accurate to round-off.

use std::f64::consts::{PI, SQRT_2};

use rand::Rng;
use statrs::function::erf::{erfc, erfc_inv};

use super::error::{Parameter, StatsError};

/// The Euler-Mascheroni constant γ, in the mean of the extreme type I distribution u + γ/α.
pub const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// A one-dimensional probability distribution with its parameters. Units are those of the
/// variable (m, m/s, N, or dimensionless for impact factors).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Distribution {
    /// Normal (Gaussian) with mean μ and standard deviation σ > 0.
    Normal {
        /// μ.
        mean: f64,
        /// σ > 0.
        std: f64,
    },
    /// A normal of mean μ and standard deviation σ (the *parent's* parameters, not the truncated
    /// variable's moments) restricted to [lower, upper]. Either bound may be infinite (one-sided
    /// truncation, e.g. a speed that must be > 0).
    TruncatedNormal {
        /// μ of the parent normal.
        mean: f64,
        /// σ > 0 of the parent normal.
        std: f64,
        /// Lower bound (may be −∞).
        lower: f64,
        /// Upper bound (may be +∞), > lower.
        upper: f64,
    },
    /// Lognormal: ln X is normal with mean μ_ln and standard deviation σ_ln > 0. Use
    /// [`Distribution::lognormal_from_mean_std`] to give the mean and standard deviation of X.
    Lognormal {
        /// μ_ln = E[ln X].
        mu_ln: f64,
        /// σ_ln > 0, the standard deviation of ln X.
        sigma_ln: f64,
    },
    /// Extreme type I for the largest value (Gumbel): F(x) = exp(−exp(−α (x − u))), with the
    /// source's notation α = 1/scale. Use [`Distribution::extreme_type_i_from_mean_std`] to give
    /// the mean and standard deviation.
    ExtremeTypeI {
        /// u, the mode.
        location: f64,
        /// 1/α > 0.
        scale: f64,
    },
    /// Uniform on [lower, upper].
    Uniform {
        /// Lower bound.
        lower: f64,
        /// Upper bound, > lower.
        upper: f64,
    },
    /// A fixed value (standard deviation 0).
    Deterministic {
        /// The value.
        value: f64,
    },
}

fn finite(distribution: &'static str, parameter: Parameter, value: f64) -> Result<(), StatsError> {
    if value.is_finite() { Ok(()) } else { Err(StatsError::NotFinite { distribution, parameter, value }) }
}

fn positive(distribution: &'static str, parameter: Parameter, value: f64) -> Result<(), StatsError> {
    finite(distribution, parameter, value)?;
    if value > 0.0 { Ok(()) } else { Err(StatsError::NotPositive { distribution, parameter, value }) }
}

/// Φ(z), the standard normal CDF, as ½ erfc(−z/√2) (full relative precision in the lower tail).
pub fn standard_normal_cdf(z: f64) -> f64 {
    0.5 * erfc(-z / SQRT_2)
}

/// 1 − Φ(z), as ½ erfc(z/√2) (full relative precision in the upper tail).
pub fn standard_normal_survival(z: f64) -> f64 {
    0.5 * erfc(z / SQRT_2)
}

/// φ(z), the standard normal density.
pub fn standard_normal_pdf(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * PI).sqrt()
}

/// Φ⁻¹(p) = −√2 erfc⁻¹(2p) for p in the open interval (0, 1).
pub fn standard_normal_inverse_cdf(p: f64) -> Result<f64, StatsError> {
    check_open_probability(p)?;
    Ok(-SQRT_2 * erfc_inv(2.0 * p))
}

/// Φ⁻¹(1 − q) = √2 erfc⁻¹(2q) for an upper-tail probability q in (0, 1), without forming 1 − q.
pub fn standard_normal_inverse_survival(q: f64) -> Result<f64, StatsError> {
    check_open_probability(q)?;
    Ok(SQRT_2 * erfc_inv(2.0 * q))
}

pub(crate) fn check_open_probability(p: f64) -> Result<(), StatsError> {
    if p > 0.0 && p < 1.0 {
        Ok(())
    } else {
        Err(StatsError::ProbabilityOutOfRange { probability: p, interval: "(0, 1)" })
    }
}

/// A uniform number in the open interval (0, 1) from one 64-bit word of `rng`: the top 53 bits
/// k give (k + ½) 2⁻⁵³, so the extremes are 2⁻⁵⁴ and 1 − 2⁻⁵⁴ and never 0 or 1.
pub fn open_unit_uniform<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    let bits = rng.next_u64() >> 11;
    (bits as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// The standardized truncation bounds (a, b) = ((lower − μ)/σ, (upper − μ)/σ) and the parent's
/// probability Z of [a, b], computed in the tail where it has full precision.
fn truncation(mean: f64, std: f64, lower: f64, upper: f64) -> (f64, f64, f64) {
    let a = (lower - mean) / std;
    let b = (upper - mean) / std;
    let mass = if a > 0.0 {
        standard_normal_survival(a) - standard_normal_survival(b)
    } else {
        standard_normal_cdf(b) - standard_normal_cdf(a)
    };
    (a, b, mass)
}

/// z φ(z), taken as 0 at z = ±∞.
fn z_pdf(z: f64) -> f64 {
    if z.is_finite() { z * standard_normal_pdf(z) } else { 0.0 }
}

impl Distribution {
    /// A validated normal distribution: `mean` finite, `std` finite and > 0.
    pub fn normal(mean: f64, std: f64) -> Result<Self, StatsError> {
        let distribution = Distribution::Normal { mean, std };
        distribution.validate()?;
        Ok(distribution)
    }

    /// A validated truncated normal: parent `mean`, `std` > 0, and `lower` < `upper` (either may
    /// be infinite) with a representable probability mass between them.
    pub fn truncated_normal(mean: f64, std: f64, lower: f64, upper: f64) -> Result<Self, StatsError> {
        let distribution = Distribution::TruncatedNormal { mean, std, lower, upper };
        distribution.validate()?;
        Ok(distribution)
    }

    /// A validated lognormal from the parameters of ln X: `mu_ln` finite, `sigma_ln` > 0.
    pub fn lognormal(mu_ln: f64, sigma_ln: f64) -> Result<Self, StatsError> {
        let distribution = Distribution::Lognormal { mu_ln, sigma_ln };
        distribution.validate()?;
        Ok(distribution)
    }

    /// A lognormal with the given mean m > 0 and standard deviation s > 0 of X itself:
    /// σ_ln² = ln(1 + (s/m)²), μ_ln = ln m − σ_ln²/2.
    pub fn lognormal_from_mean_std(mean: f64, std: f64) -> Result<Self, StatsError> {
        positive("lognormal", Parameter::Mean, mean)?;
        positive("lognormal", Parameter::Std, std)?;
        let variance_ln = (std / mean).powi(2).ln_1p();
        Distribution::lognormal(mean.ln() - 0.5 * variance_ln, variance_ln.sqrt())
    }

    /// A validated extreme type I (largest) distribution from its location u and scale 1/α > 0.
    pub fn extreme_type_i(location: f64, scale: f64) -> Result<Self, StatsError> {
        let distribution = Distribution::ExtremeTypeI { location, scale };
        distribution.validate()?;
        Ok(distribution)
    }

    /// An extreme type I (largest) distribution with mean m and standard deviation s > 0:
    /// 1/α = s √6/π, u = m − γ/α (γ = [`EULER_GAMMA`]).
    pub fn extreme_type_i_from_mean_std(mean: f64, std: f64) -> Result<Self, StatsError> {
        finite("extreme type I", Parameter::Mean, mean)?;
        positive("extreme type I", Parameter::Std, std)?;
        let scale = std * 6f64.sqrt() / PI;
        Distribution::extreme_type_i(mean - EULER_GAMMA * scale, scale)
    }

    /// A validated uniform distribution on [lower, upper], both finite, lower < upper.
    pub fn uniform(lower: f64, upper: f64) -> Result<Self, StatsError> {
        let distribution = Distribution::Uniform { lower, upper };
        distribution.validate()?;
        Ok(distribution)
    }

    /// A validated fixed value (finite).
    pub fn deterministic(value: f64) -> Result<Self, StatsError> {
        let distribution = Distribution::Deterministic { value };
        distribution.validate()?;
        Ok(distribution)
    }

    /// The distribution's name, as used in error messages.
    pub fn name(&self) -> &'static str {
        match self {
            Distribution::Normal { .. } => "normal",
            Distribution::TruncatedNormal { .. } => "truncated normal",
            Distribution::Lognormal { .. } => "lognormal",
            Distribution::ExtremeTypeI { .. } => "extreme type I",
            Distribution::Uniform { .. } => "uniform",
            Distribution::Deterministic { .. } => "deterministic",
        }
    }

    /// Checks the parameters: finite where they must be, standard deviations and scales > 0,
    /// bounds ordered, and a truncated normal with a probability mass > 0 representable in f64.
    pub fn validate(&self) -> Result<(), StatsError> {
        let name = self.name();
        match *self {
            Distribution::Normal { mean, std } => {
                finite(name, Parameter::Mean, mean)?;
                positive(name, Parameter::Std, std)
            }
            Distribution::TruncatedNormal { mean, std, lower, upper } => {
                finite(name, Parameter::Mean, mean)?;
                positive(name, Parameter::Std, std)?;
                if lower.is_nan() || lower == f64::INFINITY {
                    return Err(StatsError::NotFinite {
                        distribution: name,
                        parameter: Parameter::Lower,
                        value: lower,
                    });
                }
                if upper.is_nan() || upper == f64::NEG_INFINITY {
                    return Err(StatsError::NotFinite {
                        distribution: name,
                        parameter: Parameter::Upper,
                        value: upper,
                    });
                }
                if lower >= upper {
                    return Err(StatsError::BoundsNotOrdered { distribution: name, lower, upper });
                }
                let (_, _, mass) = truncation(mean, std, lower, upper);
                // Below ~1e-300 the conditional CDF and its inverse lose all precision.
                if mass.is_nan() || mass <= 1e-300 {
                    return Err(StatsError::EmptyTruncation { lower, upper, mass });
                }
                Ok(())
            }
            Distribution::Lognormal { mu_ln, sigma_ln } => {
                finite(name, Parameter::MuLn, mu_ln)?;
                positive(name, Parameter::SigmaLn, sigma_ln)
            }
            Distribution::ExtremeTypeI { location, scale } => {
                finite(name, Parameter::Location, location)?;
                positive(name, Parameter::Scale, scale)
            }
            Distribution::Uniform { lower, upper } => {
                finite(name, Parameter::Lower, lower)?;
                finite(name, Parameter::Upper, upper)?;
                if lower >= upper {
                    return Err(StatsError::BoundsNotOrdered { distribution: name, lower, upper });
                }
                Ok(())
            }
            Distribution::Deterministic { value } => finite(name, Parameter::Value, value),
        }
    }

    /// The mean E(X). Truncated normal: μ + σ (φ(a) − φ(b))/Z with a, b the standardized bounds
    /// and Z = Φ(b) − Φ(a) (Johnson, Kotz & Balakrishnan, Continuous Univariate Distributions
    /// vol. 1, 2nd ed., 1994, eq. 13.134).
    pub fn mean(&self) -> f64 {
        match *self {
            Distribution::Normal { mean, .. } => mean,
            Distribution::TruncatedNormal { mean, std, lower, upper } => {
                let (a, b, mass) = truncation(mean, std, lower, upper);
                let shift = (standard_normal_pdf(a) - standard_normal_pdf(b)) / mass;
                (mean + std * shift).clamp(lower, upper)
            }
            Distribution::Lognormal { mu_ln, sigma_ln } => (mu_ln + 0.5 * sigma_ln * sigma_ln).exp(),
            Distribution::ExtremeTypeI { location, scale } => location + EULER_GAMMA * scale,
            Distribution::Uniform { lower, upper } => 0.5 * (lower + upper),
            Distribution::Deterministic { value } => value,
        }
    }

    /// The variance Var(X). Truncated normal: σ² [1 + (a φ(a) − b φ(b))/Z − ((φ(a) − φ(b))/Z)²]
    /// (same reference as [`Distribution::mean`]).
    pub fn variance(&self) -> f64 {
        match *self {
            Distribution::Normal { std, .. } => std * std,
            Distribution::TruncatedNormal { mean, std, lower, upper } => {
                let (a, b, mass) = truncation(mean, std, lower, upper);
                let shift = (standard_normal_pdf(a) - standard_normal_pdf(b)) / mass;
                let factor = 1.0 + (z_pdf(a) - z_pdf(b)) / mass - shift * shift;
                std * std * factor.max(0.0)
            }
            Distribution::Lognormal { mu_ln, sigma_ln } => {
                let s2 = sigma_ln * sigma_ln;
                s2.exp_m1() * (2.0 * mu_ln + s2).exp()
            }
            Distribution::ExtremeTypeI { scale, .. } => PI * PI / 6.0 * scale * scale,
            Distribution::Uniform { lower, upper } => (upper - lower).powi(2) / 12.0,
            Distribution::Deterministic { .. } => 0.0,
        }
    }

    /// The standard deviation √Var(X).
    pub fn std(&self) -> f64 {
        self.variance().sqrt()
    }

    /// The probability density at `x` (0 outside the support; a deterministic value has no
    /// density and gives +∞ at its value, 0 elsewhere).
    pub fn pdf(&self, x: f64) -> f64 {
        match *self {
            Distribution::Normal { mean, std } => standard_normal_pdf((x - mean) / std) / std,
            Distribution::TruncatedNormal { mean, std, lower, upper } => {
                if x < lower || x > upper {
                    return 0.0;
                }
                let (_, _, mass) = truncation(mean, std, lower, upper);
                standard_normal_pdf((x - mean) / std) / (std * mass)
            }
            Distribution::Lognormal { mu_ln, sigma_ln } => {
                if x <= 0.0 {
                    return 0.0;
                }
                standard_normal_pdf((x.ln() - mu_ln) / sigma_ln) / (x * sigma_ln)
            }
            Distribution::ExtremeTypeI { location, scale } => {
                let y = (x - location) / scale;
                (-y - (-y).exp()).exp() / scale
            }
            Distribution::Uniform { lower, upper } => {
                if x < lower || x > upper {
                    0.0
                } else {
                    1.0 / (upper - lower)
                }
            }
            Distribution::Deterministic { value } => {
                if x == value {
                    f64::INFINITY
                } else {
                    0.0
                }
            }
        }
    }

    /// F(x) = P(X ≤ x).
    pub fn cdf(&self, x: f64) -> f64 {
        match *self {
            Distribution::Normal { mean, std } => standard_normal_cdf((x - mean) / std),
            Distribution::TruncatedNormal { mean, std, lower, upper } => {
                if x <= lower {
                    return 0.0;
                }
                if x >= upper {
                    return 1.0;
                }
                let (a, _, mass) = truncation(mean, std, lower, upper);
                let z = (x - mean) / std;
                let below = if a > 0.0 {
                    standard_normal_survival(a) - standard_normal_survival(z)
                } else {
                    standard_normal_cdf(z) - standard_normal_cdf(a)
                };
                (below / mass).clamp(0.0, 1.0)
            }
            Distribution::Lognormal { mu_ln, sigma_ln } => {
                if x <= 0.0 {
                    0.0
                } else {
                    standard_normal_cdf((x.ln() - mu_ln) / sigma_ln)
                }
            }
            Distribution::ExtremeTypeI { location, scale } => (-(-(x - location) / scale).exp()).exp(),
            Distribution::Uniform { lower, upper } => ((x - lower) / (upper - lower)).clamp(0.0, 1.0),
            Distribution::Deterministic { value } => {
                if x >= value {
                    1.0
                } else {
                    0.0
                }
            }
        }
    }

    /// P(X > x) = 1 − F(x), computed without cancellation in the upper tail: normal and
    /// lognormal by ½ erfc, extreme type I by −expm1(−exp(−α (x − u))). These are the source's
    /// eqs. 4.3 (normal), 4.4 (lognormal) and 4.5 (extreme type I) when x is a code value.
    pub fn survival(&self, x: f64) -> f64 {
        match *self {
            Distribution::Normal { mean, std } => standard_normal_survival((x - mean) / std),
            Distribution::TruncatedNormal { mean, std, lower, upper } => {
                if x <= lower {
                    return 1.0;
                }
                if x >= upper {
                    return 0.0;
                }
                let (a, b, mass) = truncation(mean, std, lower, upper);
                let z = (x - mean) / std;
                let above = if a > 0.0 || z > 0.0 {
                    standard_normal_survival(z) - standard_normal_survival(b)
                } else {
                    standard_normal_cdf(b) - standard_normal_cdf(z)
                };
                (above / mass).clamp(0.0, 1.0)
            }
            Distribution::Lognormal { mu_ln, sigma_ln } => {
                if x <= 0.0 {
                    1.0
                } else {
                    standard_normal_survival((x.ln() - mu_ln) / sigma_ln)
                }
            }
            Distribution::ExtremeTypeI { location, scale } => -(-(-(x - location) / scale).exp()).exp_m1(),
            Distribution::Uniform { lower, upper } => ((upper - x) / (upper - lower)).clamp(0.0, 1.0),
            Distribution::Deterministic { value } => {
                if x >= value {
                    0.0
                } else {
                    1.0
                }
            }
        }
    }

    /// The quantile x with F(x) = p, for p in the open interval (0, 1); p outside it (or NaN) is
    /// [`StatsError::ProbabilityOutOfRange`]. Extreme type I: x = u − (1/α) ln(−ln p), with
    /// ln p formed as ln_1p(p − 1) above ½ so quantiles near 1 keep their precision. Truncated
    /// normal: Φ⁻¹(Φ(a) + p Z), or, where that target exceeds ½, the same through the upper
    /// tail, −Φ⁻¹(Φ̄(b) + (1 − p) Z), so that neither side loses digits.
    /// The distribution is validated first (a literal with bad parameters is an error).
    pub fn inverse_cdf(&self, p: f64) -> Result<f64, StatsError> {
        check_open_probability(p)?;
        self.validate()?;
        Ok(match *self {
            Distribution::Normal { mean, std } => mean + std * standard_normal_inverse_cdf(p)?,
            Distribution::TruncatedNormal { mean, std, lower, upper } => {
                let (a, b, mass) = truncation(mean, std, lower, upper);
                let z = if a > 0.0 {
                    // Both bounds in the upper tail: work with upper-tail probabilities.
                    let upper_tail = standard_normal_survival(b) + (1.0 - p) * mass;
                    inverse_tail(upper_tail, true)
                } else {
                    let target = standard_normal_cdf(a) + p * mass;
                    if target <= 0.5 {
                        inverse_tail(target, false)
                    } else {
                        inverse_tail(standard_normal_survival(b) + (1.0 - p) * mass, true)
                    }
                };
                (mean + std * z).clamp(lower, upper)
            }
            Distribution::Lognormal { mu_ln, sigma_ln } => (mu_ln + sigma_ln * standard_normal_inverse_cdf(p)?).exp(),
            Distribution::ExtremeTypeI { location, scale } => {
                let ln_p = if p > 0.5 { (p - 1.0).ln_1p() } else { p.ln() };
                location - scale * (-ln_p).ln()
            }
            Distribution::Uniform { lower, upper } => lower + p * (upper - lower),
            Distribution::Deterministic { value } => value,
        })
    }

    /// One draw by inversion of one uniform from `rng` (see the module documentation: exactly one
    /// 64-bit word per draw, for every variant). NaN if the parameters are invalid.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        let u = open_unit_uniform(rng);
        // u is in (0, 1) by construction, so inverse_cdf cannot fail on the probability; an
        // invalid distribution built literally fails validation and gives NaN, not a panic.
        self.inverse_cdf(u).unwrap_or(f64::NAN)
    }
}

/// z with Φ(z) = q (`upper == false`) or 1 − Φ(z) = q (`upper == true`), q clamped into the
/// open interval so that round-off at the ends gives a finite but extreme value.
fn inverse_tail(q: f64, upper: bool) -> f64 {
    let q = q.clamp(f64::MIN_POSITIVE, 1.0 - f64::EPSILON / 2.0);
    let z = SQRT_2 * erfc_inv(2.0 * q);
    if upper { z } else { -z }
}

impl rand::distr::Distribution<f64> for Distribution {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        Distribution::sample(self, rng)
    }
}
