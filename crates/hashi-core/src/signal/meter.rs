//! Running vibration levels as a level meter reads them: frequency weighting, then the RMS, the
//! exponentially time-weighted level and its maximum (JIS C 1510 meters), and the ISO 2631-1
//! MTVV, over a window of the record.
//!
//! The window selects the samples that are evaluated, not the samples the meter has seen: the
//! weighting filter and both running averages run over the whole record from its first sample
//! (a meter already running when the window opens, so a window that starts mid-record carries
//! no switch-on transient of the 0.4 Hz high pass), then the RMS is taken over the window's
//! samples and the maxima over the window's instants.
//!
//! Weightings: those of [`FrequencyWeighting`] (none, ISO 2631-1 Wk and Wd, and the JIS C 1510
//! vertical characteristic as fitted to the standard's octave reference responses: see
//! [`FrequencyWeighting::JisVertical`] for what that fit is and is not). A JIS vibration level
//! (振動レベル) is the exponential level of this module with τ = 0.63 s and that weighting.

use super::filter::weight_signal;
use super::levels::vibration_level_db;
use super::running::{ISO_2631_MTVV_INTEGRATION_S, JAPANESE_METER_TIME_CONSTANT_S, running_linear_rms, running_rms};
use super::spectrum::root_mean_square;
use super::weighting::FrequencyWeighting;
use super::{SignalError, check_signal};

/// Tolerance, in sample intervals, on the window's ends: a time within it of a sample (or of the
/// record's ends) is that sample, so times computed from step indices in floating point select
/// the samples they name.
const WINDOW_SLACK_SAMPLES: f64 = 1e-6;

/// The part of a record over which levels are evaluated. Sample i is at time i / fs (s), the
/// record spans [0, (n − 1)/fs].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum LevelWindow {
    /// Every sample.
    #[default]
    Whole,
    /// The samples at times t with `from_s` ≤ t ≤ `to_s` (s), both within the record and
    /// `from_s` < `to_s` (e.g. the interval a vehicle is on the bridge).
    Between {
        /// Start (s).
        from_s: f64,
        /// End (s).
        to_s: f64,
    },
}

/// A window resolved to samples (inclusive) and their times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowSamples {
    /// First sample in the window.
    pub first: usize,
    /// Last sample in the window (inclusive).
    pub last: usize,
    /// Time of the first sample (s).
    pub from_s: f64,
    /// Time of the last sample (s).
    pub to_s: f64,
}

/// Why levels cannot be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LevelError {
    /// The signal or an option is unusable.
    #[error(transparent)]
    Signal(#[from] SignalError),
    /// The window ends before it starts.
    #[error("the level window runs from {from_s} s back to {to_s} s")]
    ReversedWindow {
        /// Start (s).
        from_s: f64,
        /// End (s).
        to_s: f64,
    },
    /// The window has zero length or holds no sample.
    #[error("the level window [{from_s}, {to_s}] s holds no sample interval")]
    EmptyWindow {
        /// Start (s).
        from_s: f64,
        /// End (s).
        to_s: f64,
    },
    /// The window reaches outside the record.
    #[error("the level window [{from_s}, {to_s}] s is not within the record [0, {end_s}] s")]
    WindowOutsideRecord {
        /// Start (s).
        from_s: f64,
        /// End (s).
        to_s: f64,
        /// Time of the record's last sample (s).
        end_s: f64,
    },
}

impl LevelWindow {
    /// The samples of a record of `length` samples at `sample_rate_hz` (Hz) in the window.
    /// Errors (never panics): non-finite times, `to_s` < `from_s` (reversed), `to_s` = `from_s`
    /// or no sample between them (empty), `from_s` < 0 or `to_s` > (n − 1)/fs (outside the
    /// record), and an empty record.
    pub fn resolve(&self, length: usize, sample_rate_hz: f64) -> Result<WindowSamples, LevelError> {
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(SignalError::InvalidParameter { name: "sample_rate_hz", value: sample_rate_hz }.into());
        }
        if length == 0 {
            return Err(SignalError::TooShort { length, needed: 1 }.into());
        }
        let last_index = length - 1;
        let end_s = last_index as f64 / sample_rate_hz;
        let (from_s, to_s) = match *self {
            LevelWindow::Whole => return Ok(WindowSamples { first: 0, last: last_index, from_s: 0.0, to_s: end_s }),
            LevelWindow::Between { from_s, to_s } => (from_s, to_s),
        };
        for (name, value) in [("from_s", from_s), ("to_s", to_s)] {
            if !value.is_finite() {
                return Err(SignalError::InvalidParameter { name, value }.into());
            }
        }
        if to_s < from_s {
            return Err(LevelError::ReversedWindow { from_s, to_s });
        }
        if to_s == from_s {
            return Err(LevelError::EmptyWindow { from_s, to_s });
        }
        let (from_index, to_index) = (from_s * sample_rate_hz, to_s * sample_rate_hz);
        if from_index < -WINDOW_SLACK_SAMPLES || to_index > last_index as f64 + WINDOW_SLACK_SAMPLES {
            return Err(LevelError::WindowOutsideRecord { from_s, to_s, end_s });
        }
        let first = (from_index - WINDOW_SLACK_SAMPLES).ceil().max(0.0) as usize;
        let last = ((to_index + WINDOW_SLACK_SAMPLES).floor() as usize).min(last_index);
        if first > last {
            return Err(LevelError::EmptyWindow { from_s, to_s });
        }
        Ok(WindowSamples { first, last, from_s: first as f64 / sample_rate_hz, to_s: last as f64 / sample_rate_hz })
    }
}

/// Options of [`running_levels`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelOptions {
    /// Frequency weighting, realised by the causal [`super::WeightingFilter`].
    pub weighting: FrequencyWeighting,
    /// Time constant τ (s) of the exponential running RMS.
    pub time_constant_s: f64,
    /// Integration time τ_I (s) of the linear running RMS whose maximum is the MTVV.
    pub integration_s: f64,
    /// The part of the record evaluated.
    pub window: LevelWindow,
}

impl Default for LevelOptions {
    /// Unweighted, τ = 0.63 s (JIS C 1510 meters), τ_I = 1 s (ISO 2631-1), the whole record.
    fn default() -> Self {
        LevelOptions {
            weighting: FrequencyWeighting::None,
            time_constant_s: JAPANESE_METER_TIME_CONSTANT_S,
            integration_s: ISO_2631_MTVV_INTEGRATION_S,
            window: LevelWindow::Whole,
        }
    }
}

/// Levels of one (weighted) acceleration record over a window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunningLevels {
    /// RMS of the weighted acceleration over the window's samples (m/s²).
    pub rms: f64,
    /// VL = 20 log10(rms / a0) (dB re a0 = 1e-5 m/s²).
    pub vl_db: f64,
    /// MTVV: the maximum over the window of the linear running RMS (m/s²).
    pub mtvv: f64,
    /// Time of the MTVV (s).
    pub time_of_mtvv_s: f64,
    /// Maximum over the window of the exponential running RMS a_exp(t) (m/s²).
    pub exponential_max: f64,
    /// VL_max = 20 log10(max a_exp / a0) (dB re 1e-5 m/s²): the maximum reading of a level
    /// meter with time constant τ.
    pub vl_max_db: f64,
    /// Time of VL_max (s).
    pub time_of_max_s: f64,
    /// The window evaluated.
    pub window: WindowSamples,
}

/// Running levels of an acceleration record `samples` (m/s²) at `sample_rate_hz` (Hz): the
/// record is weighted (causal filter from rest), both running RMS histories are formed over the
/// whole record, and the window's samples are evaluated (module documentation). A tie for a
/// maximum reports the earliest time.
pub fn running_levels(
    samples: &[f64],
    sample_rate_hz: f64,
    options: &LevelOptions,
) -> Result<RunningLevels, LevelError> {
    check_signal(samples, sample_rate_hz, 1)?;
    let window = options.window.resolve(samples.len(), sample_rate_hz)?;
    let weighted = weight_signal(samples, sample_rate_hz, options.weighting)?;
    let exponential = running_rms(&weighted, sample_rate_hz, options.time_constant_s)?;
    let linear = running_linear_rms(&weighted, sample_rate_hz, options.integration_s)?;
    let range = window.first..=window.last;
    let rms = root_mean_square(&weighted[range.clone()]);
    let arg_max = |history: &[f64]| {
        let mut best = window.first;
        for i in range.clone() {
            if history[i] > history[best] {
                best = i;
            }
        }
        best
    };
    let (at_mtvv, at_max) = (arg_max(&linear), arg_max(&exponential));
    Ok(RunningLevels {
        rms,
        vl_db: vibration_level_db(rms),
        mtvv: linear[at_mtvv],
        time_of_mtvv_s: at_mtvv as f64 / sample_rate_hz,
        exponential_max: exponential[at_max],
        vl_max_db: vibration_level_db(exponential[at_max]),
        time_of_max_s: at_max as f64 / sample_rate_hz,
        window,
    })
}
