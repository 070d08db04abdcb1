//! Errors of the road module.

use thiserror::Error;

/// An error of the road module. Every variant says where the problem is: the parameter, the
/// track, the position (m) or the sample (0-based). (Errors of profile files, with their file,
/// line and column, are `hashi_input::road_profile_file::RoadProfileError`.)
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RoadError {
    /// A numeric parameter is out of its valid range (or not finite).
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter, as in the API.
        name: &'static str,
        /// The value given (in the parameter's documented unit).
        value: f64,
        /// What the valid range is.
        reason: &'static str,
    },
    /// A frequency band whose lower limit is not positive or not below its upper limit.
    #[error("invalid frequency band [{lower_cycles_per_m}, {upper_cycles_per_m}] c/m: need 0 < lower < upper")]
    InvalidBand {
        /// Lower limit, cycles/m.
        lower_cycles_per_m: f64,
        /// Upper limit, cycles/m.
        upper_cycles_per_m: f64,
    },
    /// The upper band limit is above the Nyquist frequency 1 / (2 spacing) of the sampling.
    #[error(
        "band upper limit {upper_cycles_per_m} c/m is above the Nyquist frequency {nyquist_cycles_per_m} c/m of the sample spacing"
    )]
    BandAboveNyquist {
        /// Requested upper band limit, cycles/m.
        upper_cycles_per_m: f64,
        /// Nyquist frequency 1 / (2 spacing), cycles/m.
        nyquist_cycles_per_m: f64,
    },
    /// A track index that does not exist.
    #[error("track {track} does not exist (the surface has {track_count} tracks)")]
    TrackOutOfRange {
        /// The track index asked for (0-based).
        track: usize,
        /// Number of tracks available.
        track_count: usize,
    },
    /// A position outside the sampled profile.
    #[error("position x = {x_m} m is outside the profile [{start_x_m}, {end_x_m}] m")]
    OutsideProfile {
        /// The position asked for, m.
        x_m: f64,
        /// First sampled position, m.
        start_x_m: f64,
        /// Last sampled position, m.
        end_x_m: f64,
    },
    /// Not enough samples for the operation.
    #[error("{what}: {samples} samples given, at least {required} needed")]
    TooFewSamples {
        /// What needed the samples.
        what: &'static str,
        /// Number of samples given.
        samples: usize,
        /// Minimum number needed.
        required: usize,
    },
    /// Tracks of a profile do not have the same number of samples.
    #[error("track {track} has {samples} samples, track 0 has {expected}")]
    TrackLengthMismatch {
        /// The offending track (0-based).
        track: usize,
        /// Its number of samples.
        samples: usize,
        /// The number of samples of track 0.
        expected: usize,
    },
    /// A sample value that is NaN or infinite in a profile given as numbers.
    #[error("track {track}, sample {index}: value is not finite")]
    NonFiniteSample {
        /// Track (0-based).
        track: usize,
        /// Sample index (0-based).
        index: usize,
    },
    /// A user-given bump shape table is invalid.
    #[error("bump shape table, point {index} (0-based): {reason}")]
    InvalidShapeTable {
        /// Index of the offending point (0-based).
        index: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// Two consecutive positions of a profile given as arrays farther apart than allowed
    /// ([`crate::road::MeasuredProfile::check_largest_gap`]).
    #[error("sample {index}: gap of {gap_m} m before x = {x_m} m exceeds the allowed {max_gap_m} m")]
    SampleGapTooLarge {
        /// Index (0-based) of the sample after the gap.
        index: usize,
        /// Its position, m.
        x_m: f64,
        /// The gap to the previous sample, m.
        gap_m: f64,
        /// The allowed gap, m.
        max_gap_m: f64,
    },
    /// A position or an elevation of a profile given as arrays beyond the range Hashi accepts.
    #[error("sample {index} of `{array}`: {value_m} m is beyond ±{limit_m:e} m{hint}")]
    SampleOutOfRange {
        /// The array: `x_m` or the track's name.
        array: String,
        /// Index (0-based) of the sample.
        index: usize,
        /// Its value, m.
        value_m: f64,
        /// The largest magnitude accepted, m.
        limit_m: f64,
        /// A hint on the likely cause (empty when none).
        hint: &'static str,
    },
    /// An internal FFT failure (buffer lengths); should not happen.
    #[error("FFT failure: {message}")]
    Fft {
        /// The FFT library's message.
        message: String,
    },
}

/// Result type of the road module.
pub type RoadResult<T> = Result<T, RoadError>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn require_positive(name: &'static str, value: f64) -> RoadResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(RoadError::InvalidParameter { name, value, reason: "must be finite and > 0" })
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn require_non_negative(name: &'static str, value: f64) -> RoadResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(RoadError::InvalidParameter { name, value, reason: "must be finite and >= 0" })
    }
}

/// Checks that `value` is finite.
pub(crate) fn require_finite(name: &'static str, value: f64) -> RoadResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RoadError::InvalidParameter { name, value, reason: "must be finite" })
    }
}
