//! Probability of exceeding a code value, reliability index and daily exceedances (the source's
//! section 4.3, eqs. 4.3-4.5, Table 4-6).
//!
//! - P = P(I > i_code) under a fitted distribution: normal 1 − Φ((i_code − μ)/σ) (eq. 4.3),
//!   lognormal 1 − Φ((ln i_code − μ_ln)/σ_ln) (eq. 4.4), extreme type I
//!   1 − exp(−exp(−α (i_code − u))) (eq. 4.5); computed by [`Distribution::survival`], which
//!   keeps small probabilities accurate.
//! - β = −Φ⁻¹(P) = Φ⁻¹(1 − P).
//! - Expected exceedances per day = N × P for N vehicle passages a day, each an independent trial.
//!
//! **What P is a probability of.** P is per vehicle passage (one sample of the Monte Carlo study
//! is one passage). The codes' target indices are for a reference period (1 year, 50 or 75
//! years) and for the failure of a member, not for the exceedance of an impact factor, so the
//! comparison the source makes is indicative. To put P on a reference period, use
//! [`probability_of_any_exceedance`] with the number of passages in that period.
//!
//! Target indices alongside ([`EN1990_RC2_TARGETS`], [`AASHTO_LRFD_TARGETS`]):
//! - EN 1990:2002 (Eurocode: Basis of structural design), Annex C, Table C2, reliability class
//!   RC2: ultimate 4.7 (1 year) and 3.8 (50 years); fatigue 1.5 to 3.8 (50 years, depending on
//!   inspectability, reparability and damage tolerance); serviceability (irreversible) 2.9
//!   (1 year) and 1.5 (50 years). The source's targets (1.5 serviceability, 3.8 ultimate,
//!   1.5-3.8 fatigue) are these 50-year values.
//! - AASHTO LRFD Bridge Design Specifications: the Strength I load and resistance factors were
//!   calibrated to β_T = 3.5 for a 75-year design life (Nowak, NCHRP Report 368, Calibration of
//!   LRFD Bridge Design Code, 1999).

use super::distributions::{Distribution, standard_normal_cdf, standard_normal_inverse_survival};
use super::error::StatsError;

/// The reliability index β = −Φ⁻¹(P) of an exceedance (failure) probability P in [0, 1]:
/// P = 0 gives +∞ and P = 1 gives −∞ (statrs's inverse is only used inside (0, 1)); NaN or P
/// outside [0, 1] is [`StatsError::ProbabilityOutOfRange`].
pub fn reliability_index(exceedance_probability: f64) -> Result<f64, StatsError> {
    let p = exceedance_probability;
    if p == 0.0 {
        Ok(f64::INFINITY)
    } else if p == 1.0 {
        Ok(f64::NEG_INFINITY)
    } else if p > 0.0 && p < 1.0 {
        standard_normal_inverse_survival(p)
    } else {
        Err(StatsError::ProbabilityOutOfRange { probability: p, interval: "[0, 1]" })
    }
}

/// The exceedance probability Φ(−β) of a reliability index β (the inverse of
/// [`reliability_index`]).
pub fn exceedance_probability_of_index(reliability_index: f64) -> f64 {
    standard_normal_cdf(-reliability_index)
}

/// P(X > code_value) under `distribution` (eqs. 4.3-4.5; see the module documentation). The
/// distribution is validated first.
pub fn exceedance_probability(distribution: &Distribution, code_value: f64) -> Result<f64, StatsError> {
    distribution.validate()?;
    if code_value.is_nan() {
        return Err(StatsError::InvalidRate { name: "code_value", value: code_value });
    }
    Ok(distribution.survival(code_value))
}

fn check_rate(name: &'static str, value: f64) -> Result<(), StatsError> {
    if value.is_finite() && value >= 0.0 { Ok(()) } else { Err(StatsError::InvalidRate { name, value }) }
}

fn check_probability(p: f64) -> Result<(), StatsError> {
    if (0.0..=1.0).contains(&p) {
        Ok(())
    } else {
        Err(StatsError::ProbabilityOutOfRange { probability: p, interval: "[0, 1]" })
    }
}

/// The expected number of exceedances a day, N × P, for `vehicles_per_day` = N passages
/// (finite, ≥ 0) each exceeding with probability P in [0, 1].
pub fn expected_exceedances_per_day(exceedance_probability: f64, vehicles_per_day: f64) -> Result<f64, StatsError> {
    check_probability(exceedance_probability)?;
    check_rate("vehicles_per_day", vehicles_per_day)?;
    Ok(vehicles_per_day * exceedance_probability)
}

/// The probability of at least one exceedance in `events` independent trials (finite, ≥ 0; need
/// not be an integer, e.g. a mean count) of probability P: 1 − (1 − P)^N, computed as
/// −expm1(N ln_1p(−P)) so that N P ≪ 1 keeps its precision.
pub fn probability_of_any_exceedance(exceedance_probability: f64, events: f64) -> Result<f64, StatsError> {
    check_probability(exceedance_probability)?;
    check_rate("events", events)?;
    if exceedance_probability == 1.0 {
        return Ok(if events > 0.0 { 1.0 } else { 0.0 });
    }
    Ok(-(events * (-exceedance_probability).ln_1p()).exp_m1())
}

/// Traffic on one lane, for daily exceedances (the source: 862 vehicles/h/lane, 20 % heavy
/// vehicles, 30 % of those three-axle trucks).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrafficVolume {
    /// All vehicles per hour on the lane (1/h).
    pub vehicles_per_hour_per_lane: f64,
    /// Hours of that traffic per day (h; 24 for round-the-clock traffic at that rate).
    pub hours_per_day: f64,
    /// Fraction of vehicles that are heavy, in [0, 1].
    pub heavy_fraction: f64,
    /// Fraction of the heavy vehicles that are of the studied class (e.g. three-axle), in [0, 1].
    pub class_fraction: f64,
}

impl TrafficVolume {
    /// Passages of the studied class per day on the lane:
    /// vehicles/h × hours × heavy fraction × class fraction.
    pub fn vehicles_per_day(&self) -> Result<f64, StatsError> {
        check_rate("vehicles_per_hour_per_lane", self.vehicles_per_hour_per_lane)?;
        check_rate("hours_per_day", self.hours_per_day)?;
        check_probability(self.heavy_fraction)?;
        check_probability(self.class_fraction)?;
        Ok(self.vehicles_per_hour_per_lane * self.hours_per_day * self.heavy_fraction * self.class_fraction)
    }
}

/// A limit state of a target reliability index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitState {
    /// Serviceability (irreversible, for EN 1990).
    Serviceability,
    /// Fatigue.
    Fatigue,
    /// Ultimate (strength).
    Ultimate,
}

/// A target reliability index of a code, possibly a range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetIndex {
    /// Where it comes from.
    pub source: &'static str,
    /// The limit state.
    pub limit_state: LimitState,
    /// The lower end of the target (equal to `beta_high` for a single value).
    pub beta_low: f64,
    /// The upper end of the target.
    pub beta_high: f64,
    /// The reference period the target refers to (years).
    pub reference_period_years: f64,
}

/// EN 1990:2002, Annex C, Table C2, reliability class RC2 (see the module documentation).
pub const EN1990_RC2_TARGETS: [TargetIndex; 5] = [
    TargetIndex {
        source: "EN 1990:2002 Table C2 (RC2)",
        limit_state: LimitState::Ultimate,
        beta_low: 4.7,
        beta_high: 4.7,
        reference_period_years: 1.0,
    },
    TargetIndex {
        source: "EN 1990:2002 Table C2 (RC2)",
        limit_state: LimitState::Ultimate,
        beta_low: 3.8,
        beta_high: 3.8,
        reference_period_years: 50.0,
    },
    TargetIndex {
        source: "EN 1990:2002 Table C2 (RC2)",
        limit_state: LimitState::Fatigue,
        beta_low: 1.5,
        beta_high: 3.8,
        reference_period_years: 50.0,
    },
    TargetIndex {
        source: "EN 1990:2002 Table C2 (RC2)",
        limit_state: LimitState::Serviceability,
        beta_low: 2.9,
        beta_high: 2.9,
        reference_period_years: 1.0,
    },
    TargetIndex {
        source: "EN 1990:2002 Table C2 (RC2)",
        limit_state: LimitState::Serviceability,
        beta_low: 1.5,
        beta_high: 1.5,
        reference_period_years: 50.0,
    },
];

/// AASHTO LRFD Strength I calibration target, 75-year design life (Nowak 1999, NCHRP Report 368).
pub const AASHTO_LRFD_TARGETS: [TargetIndex; 1] = [TargetIndex {
    source: "AASHTO LRFD calibration (NCHRP Report 368)",
    limit_state: LimitState::Ultimate,
    beta_low: 3.5,
    beta_high: 3.5,
    reference_period_years: 75.0,
}];

/// The source's comparison targets (Kim 2003, §4.3): serviceability 1.5, ultimate 3.8,
/// fatigue 1.5-3.8, which are EN 1990's 50-year RC2 values.
pub const SOURCE_TARGETS: [TargetIndex; 3] = [
    TargetIndex {
        source: "source §4.3 (EN 1990 RC2, 50 years)",
        limit_state: LimitState::Serviceability,
        beta_low: 1.5,
        beta_high: 1.5,
        reference_period_years: 50.0,
    },
    TargetIndex {
        source: "source §4.3 (EN 1990 RC2, 50 years)",
        limit_state: LimitState::Fatigue,
        beta_low: 1.5,
        beta_high: 3.8,
        reference_period_years: 50.0,
    },
    TargetIndex {
        source: "source §4.3 (EN 1990 RC2, 50 years)",
        limit_state: LimitState::Ultimate,
        beta_low: 3.8,
        beta_high: 3.8,
        reference_period_years: 50.0,
    },
];

/// How an index compares with a target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TargetVerdict {
    /// β ≥ the target (its upper end, for a range).
    Meets,
    /// β inside a target range (between its ends).
    WithinRange,
    /// β below the target (its lower end, for a range).
    Below,
}

/// A reliability index against one target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetComparison {
    /// The target.
    pub target: TargetIndex,
    /// The verdict.
    pub verdict: TargetVerdict,
}

impl TargetIndex {
    /// Compares a reliability index with this target.
    pub fn compare(&self, reliability_index: f64) -> TargetComparison {
        let verdict = if reliability_index >= self.beta_high {
            TargetVerdict::Meets
        } else if reliability_index >= self.beta_low {
            TargetVerdict::WithinRange
        } else {
            TargetVerdict::Below
        };
        TargetComparison { target: *self, verdict }
    }
}

/// The exceedance of one code value under a fitted distribution.
#[derive(Clone, Debug, PartialEq)]
pub struct CodeValueAssessment {
    /// The code value (e.g. an impact factor; units of the variable).
    pub code_value: f64,
    /// P(X > code value), per passage.
    pub exceedance_probability: f64,
    /// β = −Φ⁻¹(P) (±∞ for P = 0 or 1).
    pub reliability_index: f64,
    /// N × P, if a daily number of passages was given.
    pub expected_exceedances_per_day: Option<f64>,
    /// β against each target given.
    pub targets: Vec<TargetComparison>,
}

/// P, β, daily exceedances (if `vehicles_per_day` is given) and the comparison with `targets`
/// for one code value.
pub fn assess_code_value(
    distribution: &Distribution,
    code_value: f64,
    vehicles_per_day: Option<f64>,
    targets: &[TargetIndex],
) -> Result<CodeValueAssessment, StatsError> {
    let exceedance_probability = exceedance_probability(distribution, code_value)?;
    let reliability_index = reliability_index(exceedance_probability)?;
    let expected_exceedances_per_day = match vehicles_per_day {
        Some(n) => Some(expected_exceedances_per_day(exceedance_probability, n)?),
        None => None,
    };
    Ok(CodeValueAssessment {
        code_value,
        exceedance_probability,
        reliability_index,
        expected_exceedances_per_day,
        targets: targets.iter().map(|t| t.compare(reliability_index)).collect(),
    })
}
