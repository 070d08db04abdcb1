//! Response metrics of time histories: the dynamic increment factor (DIF) and impact factor of
//! a bridge response, the dynamic load coefficient (DLC) of a wheel load, correlation
//! coefficients, and envelopes with concurrent values.
//!
//! DIF follows the source's Fig. 4-1: ΔY = max |Y_dyn − Y_st| over one major period of the
//! dynamic response centred on the time of the static maximum, and the ratio ΔY / |Y_st,max|.
//! The source correlates DLC with (DIF − 1), so Hashi reports both the **increment ratio**
//! ΔY / |Y_st,max| and **DIF = 1 + ΔY / |Y_st,max|** (an amplification, like 1 + impact factor).
//! The impact factor is Y_dyn,max / Y_st,max − 1, with both extremes taken in the direction
//! (sign) of the static extreme.

use crate::signal::{dominant_frequency_hz, periodogram};

/// Why a metric cannot be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MetricError {
    /// Two histories that must be sampled together have different lengths.
    #[error("the histories have {first} and {second} samples; they must match")]
    LengthMismatch {
        /// Length of the first.
        first: usize,
        /// Length of the second.
        second: usize,
    },
    /// A history is empty or too short.
    #[error("the history has {length} samples; at least {needed} are needed")]
    TooShort {
        /// Samples given.
        length: usize,
        /// Samples needed.
        needed: usize,
    },
    /// The static response is zero everywhere, so ratios to it are undefined.
    #[error("the static response is zero everywhere")]
    ZeroStatic,
    /// A parameter is out of range.
    #[error("`{name}` is out of range: {value}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A signal has no variation (correlation undefined).
    #[error("a series has zero variance")]
    ZeroVariance,
}

/// The "major period" of the dynamic response used by [`impact`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MajorPeriod {
    /// A given period (s), e.g. the bridge's first natural period.
    Given(f64),
    /// The period of the dominant frequency of Y_dyn − Y_st (its periodogram peak).
    Dominant,
}

/// Impact metrics of one response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactMetrics {
    /// Static extreme Y_st,max (signed, response unit) and its time (s).
    pub static_extreme: f64,
    /// Time of the static extreme (s from the first sample).
    pub static_time_s: f64,
    /// Dynamic extreme in the direction of the static one (signed) and its time (s).
    pub dynamic_extreme: f64,
    /// Time of the dynamic extreme (s).
    pub dynamic_time_s: f64,
    /// ΔY = max |Y_dyn − Y_st| over the major-period window (response unit).
    pub increment: f64,
    /// ΔY / |Y_st,max|.
    pub increment_ratio: f64,
    /// DIF = 1 + ΔY / |Y_st,max|.
    pub dynamic_increment_factor: f64,
    /// Y_dyn,max / Y_st,max − 1.
    pub impact_factor: f64,
    /// The window [start, end] (s) over which ΔY was taken.
    pub window_s: (f64, f64),
}

/// DIF and impact factor of a dynamic response against its static counterpart, both sampled
/// at `sample_rate_hz` on the same time base.
pub fn impact(
    dynamic: &[f64],
    static_response: &[f64],
    sample_rate_hz: f64,
    period: MajorPeriod,
) -> Result<ImpactMetrics, MetricError> {
    if dynamic.len() != static_response.len() {
        return Err(MetricError::LengthMismatch { first: dynamic.len(), second: static_response.len() });
    }
    if dynamic.len() < 2 {
        return Err(MetricError::TooShort { length: dynamic.len(), needed: 2 });
    }
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(MetricError::InvalidParameter { name: "sample_rate_hz", value: sample_rate_hz });
    }
    let (static_index, static_extreme) = static_response
        .iter()
        .copied()
        .enumerate()
        .fold((0, 0.0_f64), |best, (i, y)| if y.abs() > best.1.abs() { (i, y) } else { best });
    if static_extreme == 0.0 {
        return Err(MetricError::ZeroStatic);
    }
    let sign = static_extreme.signum();
    let (dynamic_index, dynamic_extreme) = dynamic
        .iter()
        .copied()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |best, (i, y)| if sign * y > best.1 { (i, sign * y) } else { best });
    let dynamic_extreme = sign * dynamic_extreme;
    let period_s = match period {
        MajorPeriod::Given(seconds) => {
            if !(seconds.is_finite() && seconds >= 0.0) {
                return Err(MetricError::InvalidParameter { name: "period_s", value: seconds });
            }
            seconds
        }
        MajorPeriod::Dominant => {
            let difference: Vec<f64> = dynamic.iter().zip(static_response).map(|(d, s)| d - s).collect();
            periodogram(&difference, sample_rate_hz)
                .ok()
                .and_then(|spectrum| dominant_frequency_hz(&spectrum))
                .map_or(0.0, |frequency| 1.0 / frequency)
        }
    };
    let half = 0.5 * period_s * sample_rate_hz;
    let first = (static_index as f64 - half).floor().max(0.0) as usize;
    let last = ((static_index as f64 + half).ceil() as usize).min(dynamic.len() - 1);
    let increment = (first..=last).map(|i| (dynamic[i] - static_response[i]).abs()).fold(0.0, f64::max);
    let increment_ratio = increment / static_extreme.abs();
    Ok(ImpactMetrics {
        static_extreme,
        static_time_s: static_index as f64 / sample_rate_hz,
        dynamic_extreme,
        dynamic_time_s: dynamic_index as f64 / sample_rate_hz,
        increment,
        increment_ratio,
        dynamic_increment_factor: 1.0 + increment_ratio,
        impact_factor: dynamic_extreme / static_extreme - 1.0,
        window_s: (first as f64 / sample_rate_hz, last as f64 / sample_rate_hz),
    })
}

/// DLC = RMS(P − W) / W (the source's eq. 3.1) of a wheel-load history `loads` (N) about its
/// static load `static_load` (N, positive).
pub fn dynamic_load_coefficient(loads: &[f64], static_load: f64) -> Result<f64, MetricError> {
    if loads.is_empty() {
        return Err(MetricError::TooShort { length: 0, needed: 1 });
    }
    if !(static_load.is_finite() && static_load > 0.0) {
        return Err(MetricError::InvalidParameter { name: "static_load", value: static_load });
    }
    let mean_square = loads.iter().map(|p| (p - static_load).powi(2)).sum::<f64>() / loads.len() as f64;
    Ok(mean_square.sqrt() / static_load)
}

/// Pearson's correlation coefficient of two equally long series.
pub fn correlation_coefficient(first: &[f64], second: &[f64]) -> Result<f64, MetricError> {
    if first.len() != second.len() {
        return Err(MetricError::LengthMismatch { first: first.len(), second: second.len() });
    }
    if first.len() < 2 {
        return Err(MetricError::TooShort { length: first.len(), needed: 2 });
    }
    let n = first.len() as f64;
    let mean_first = first.iter().sum::<f64>() / n;
    let mean_second = second.iter().sum::<f64>() / n;
    let mut covariance = 0.0;
    let mut variance_first = 0.0;
    let mut variance_second = 0.0;
    for (a, b) in first.iter().zip(second) {
        covariance += (a - mean_first) * (b - mean_second);
        variance_first += (a - mean_first).powi(2);
        variance_second += (b - mean_second).powi(2);
    }
    if variance_first == 0.0 || variance_second == 0.0 {
        return Err(MetricError::ZeroVariance);
    }
    Ok(covariance / (variance_first * variance_second).sqrt())
}

/// An extreme of one output with the values of all outputs at that instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Extreme {
    /// The extreme value.
    pub value: f64,
    /// Its sample index.
    pub index: usize,
    /// The values of every output at that sample (including this one).
    pub concurrent: Vec<f64>,
}

/// The maximum and minimum of one output.
#[derive(Clone, Debug, PartialEq)]
pub struct Envelope {
    /// Largest value.
    pub maximum: Extreme,
    /// Smallest value.
    pub minimum: Extreme,
}

/// Envelopes of several outputs sampled together, each extreme with the concurrent values of
/// the other outputs (e.g. the reaction at the time of the largest mid-span moment).
pub fn envelopes(outputs: &[&[f64]]) -> Result<Vec<Envelope>, MetricError> {
    let length = outputs.first().map_or(0, |o| o.len());
    if length == 0 {
        return Err(MetricError::TooShort { length: 0, needed: 1 });
    }
    if let Some(other) = outputs.iter().find(|o| o.len() != length) {
        return Err(MetricError::LengthMismatch { first: length, second: other.len() });
    }
    let concurrent = |index: usize| outputs.iter().map(|o| o[index]).collect::<Vec<f64>>();
    Ok(outputs
        .iter()
        .map(|output| {
            let (max_index, max_value) = output
                .iter()
                .copied()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |b, (i, v)| if v > b.1 { (i, v) } else { b });
            let (min_index, min_value) = output
                .iter()
                .copied()
                .enumerate()
                .fold((0, f64::INFINITY), |b, (i, v)| if v < b.1 { (i, v) } else { b });
            Envelope {
                maximum: Extreme { value: max_value, index: max_index, concurrent: concurrent(max_index) },
                minimum: Extreme { value: min_value, index: min_index, concurrent: concurrent(min_index) },
            }
        })
        .collect())
}
