//! The typed errors of the statistics module.

use std::fmt;

/// A parameter of a [`Distribution`](super::Distribution), named in errors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameter {
    /// The mean (of the variable, or of the parent normal of a truncated normal).
    Mean,
    /// The standard deviation (of the variable, or of the parent normal of a truncated normal).
    Std,
    /// A lower bound.
    Lower,
    /// An upper bound.
    Upper,
    /// μ_ln, the mean of ln X of a lognormal variable.
    MuLn,
    /// σ_ln, the standard deviation of ln X of a lognormal variable.
    SigmaLn,
    /// The location u (mode) of an extreme type I variable.
    Location,
    /// The scale 1/α of an extreme type I variable.
    Scale,
    /// The value of a deterministic variable.
    Value,
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = match self {
            Parameter::Mean => "mean",
            Parameter::Std => "std",
            Parameter::Lower => "lower",
            Parameter::Upper => "upper",
            Parameter::MuLn => "mu_ln",
            Parameter::SigmaLn => "sigma_ln",
            Parameter::Location => "location",
            Parameter::Scale => "scale",
            Parameter::Value => "value",
        };
        f.write_str(name)
    }
}

/// Why a distribution, a fit or a reliability figure cannot be formed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StatsError {
    /// A parameter is NaN or infinite where a finite number is needed.
    #[error("{distribution}: `{parameter}` must be a finite number, got {value}")]
    NotFinite {
        /// The distribution's name.
        distribution: &'static str,
        /// The parameter at fault.
        parameter: Parameter,
        /// Its value.
        value: f64,
    },
    /// A parameter that must be strictly positive is not (a standard deviation, a scale, or the
    /// mean of a lognormal variable).
    #[error("{distribution}: `{parameter}` must be > 0, got {value}")]
    NotPositive {
        /// The distribution's name.
        distribution: &'static str,
        /// The parameter at fault.
        parameter: Parameter,
        /// Its value.
        value: f64,
    },
    /// The bounds are not ordered `lower < upper` (or one is NaN).
    #[error("{distribution}: `lower` must be < `upper`, got lower = {lower}, upper = {upper}")]
    BoundsNotOrdered {
        /// The distribution's name.
        distribution: &'static str,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// A truncated normal whose interval holds no probability mass representable in f64
    /// (the bounds are dozens of standard deviations away from the mean on the same side).
    #[error(
        "truncated normal: the interval [{lower}, {upper}] holds no representable probability \
         of the parent normal (mass {mass})"
    )]
    EmptyTruncation {
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
        /// The parent normal's probability of the interval, as computed.
        mass: f64,
    },
    /// A probability outside the open interval the function accepts.
    #[error("probability {probability} is outside {interval}")]
    ProbabilityOutOfRange {
        /// The probability given.
        probability: f64,
        /// The accepted interval, e.g. "(0, 1)".
        interval: &'static str,
    },
    /// Fewer samples than the method needs.
    #[error("{got} samples given; at least {needed} are needed")]
    TooFewSamples {
        /// Samples given.
        got: usize,
        /// Samples needed.
        needed: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not a finite number ({value})")]
    NonFiniteSample {
        /// Its index in the slice given.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A sample is ≤ 0 where only positive values are possible (lognormal fit, lognormal paper).
    #[error("sample {index} is {value}; a lognormal variable is > 0")]
    NonPositiveSample {
        /// Its index in the slice given.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// All samples are equal, so there is no spread to fit.
    #[error("all samples are equal ({value}); no spread to fit")]
    ZeroSpread {
        /// The common value.
        value: f64,
    },
    /// An iterative fit did not converge.
    #[error("{method} did not converge in {iterations} iterations")]
    NoConvergence {
        /// The method.
        method: &'static str,
        /// Iterations made.
        iterations: usize,
    },
    /// A histogram specification is unusable.
    #[error("histogram: {reason}")]
    InvalidHistogram {
        /// What is wrong.
        reason: &'static str,
    },
    /// A count or rate that must be finite and ≥ 0 is not.
    #[error("`{name}` must be finite and >= 0, got {value}")]
    InvalidRate {
        /// The argument's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}
