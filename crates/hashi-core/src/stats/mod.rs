//! Statistics for the probabilistic assessment of impact factors (the source's section 4.3):
//! typed distributions, reproducible per-sample random streams, fits with goodness of fit,
//! running statistics and histograms, probability papers, exceedance probabilities and
//! reliability indices, and the design codes' impact factors.
//!
//! - [`distributions`]: [`Distribution`] (normal, truncated normal, lognormal, extreme type I,
//!   uniform, deterministic) with cdf, survival, inverse cdf, moments and sampling by inversion.
//! - [`sampling`]: [`sample_stream`]`(study_seed, sample_index)`, one ChaCha8 stream per sample.
//! - [`fit`]: normal, lognormal and extreme type I fits with standard errors, Kolmogorov-Smirnov,
//!   Welford running statistics, histograms.
//! - [`mod@probability_paper`]: points and fitted lines on the three papers, and sample quantiles
//!   at the same plotting positions.
//! - [`reliability`]: P(exceed code value), β = −Φ⁻¹(P), targets, exceedances per day.

mod code_impact;
pub mod distributions;
mod error;
pub mod fit;
pub mod probability_paper;
pub mod reliability;
pub mod sampling;

pub use code_impact::{
    DesignCode, LrfdComponent, aashto_lrfd_dynamic_load_allowance, code_impact_factor, eurocode_expansion_joint_factor,
};
pub use distributions::{
    Distribution, EULER_GAMMA, open_unit_uniform, standard_normal_cdf, standard_normal_inverse_cdf,
    standard_normal_inverse_survival, standard_normal_pdf, standard_normal_survival,
};
pub use error::{Parameter, StatsError};
pub use fit::{
    Fit, FitMethod, GoodnessOfFit, Histogram, KolmogorovSmirnov, RunningPoint, RunningStatistics, fit_extreme_type_i,
    fit_lognormal, fit_normal, goodness_of_fit, histogram, histogram_with_edges, kolmogorov_smirnov,
    kolmogorov_survival, running_statistics,
};
pub use probability_paper::{
    PaperPlot, PaperPoint, ProbabilityPaper, StraightLine, plotting_position_quantile, plotting_positions,
    probability_paper,
};
pub use reliability::{
    AASHTO_LRFD_TARGETS, CodeValueAssessment, EN1990_RC2_TARGETS, LimitState, SOURCE_TARGETS, TargetComparison,
    TargetIndex, TargetVerdict, TrafficVolume, assess_code_value, exceedance_probability,
    exceedance_probability_of_index, expected_exceedances_per_day, probability_of_any_exceedance, reliability_index,
};
pub use sampling::{SUBSTREAM_WORDS, SampleRng, derived_seed, draw_variables, sample_stream, sample_substream};
