//! Running RMS with exponential time weighting.

use super::{SignalError, check_signal};

/// Time constant (s) of the exponential averaging of Japanese vibration level meters (JIS C 1510),
/// as used by the source for vibration levels.
pub const JAPANESE_METER_TIME_CONSTANT_S: f64 = 0.63;

/// Running RMS a(t) = sqrt((1/τ) ∫ x²(ξ) e^{−(t−ξ)/τ} dξ), discretised as
/// m_n = α m_{n−1} + (1 − α) x_n² with α = e^{−Δt/τ}, m_{−1} = 0 (exact for a signal held
/// constant over each step). Returns one value per sample, in the signal's unit.
pub fn running_rms(samples: &[f64], sample_rate_hz: f64, time_constant_s: f64) -> Result<Vec<f64>, SignalError> {
    check_signal(samples, sample_rate_hz, 1)?;
    if !(time_constant_s.is_finite() && time_constant_s > 0.0) {
        return Err(SignalError::InvalidParameter { name: "time_constant_s", value: time_constant_s });
    }
    let alpha = (-1.0 / (sample_rate_hz * time_constant_s)).exp();
    let mut mean_square = 0.0;
    Ok(samples
        .iter()
        .map(|x| {
            mean_square = alpha * mean_square + (1.0 - alpha) * x * x;
            mean_square.sqrt()
        })
        .collect())
}
