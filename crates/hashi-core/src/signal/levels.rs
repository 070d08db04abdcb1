//! Vibration levels in decibels (the source's eqs. 6.1–6.3).

/// Reference acceleration a0 = 1e-5 m/s² (0.001 Gal; source eq. 6.1).
pub const REFERENCE_ACCELERATION: f64 = 1e-5;

/// VL = 20 log10(a / a0) (dB) of an RMS acceleration `rms` (m/s²) (eq. 6.1). −∞ for zero.
pub fn vibration_level_db(rms: f64) -> f64 {
    20.0 * (rms / REFERENCE_ACCELERATION).log10()
}

/// OAL = 10 log10 Σ 10^(VAL_i / 10) (dB) over band levels `levels_db` (eq. 6.2).
pub fn overall_level_db(levels_db: &[f64]) -> f64 {
    10.0 * levels_db.iter().map(|level| 10f64.powf(level / 10.0)).sum::<f64>().log10()
}

/// VRL = −20 log10(A_with / A_without) (dB): positive when the countermeasure reduces the RMS
/// response (eq. 6.3). Both RMS values in the same unit.
pub fn vibration_reduction_level_db(rms_with_countermeasure: f64, rms_without: f64) -> f64 {
    -20.0 * (rms_with_countermeasure / rms_without).log10()
}
