//! Spectra of result histories as the plots and comparisons show them.

use hashi_core::signal::{ThirdOctaveOptions, third_octave_levels};

/// The (frequency, value) pairs of a spectrum with 0 < f ≤ `upper_hz` (the DC bin is left out:
/// it cannot be drawn on a log axis and says nothing of vibration).
pub fn spectrum_range(frequencies_hz: &[f64], values: &[f64], upper_hz: f64) -> (Vec<f64>, Vec<f64>) {
    frequencies_hz.iter().zip(values).filter(|(f, _)| **f > 0.0 && **f <= upper_hz).map(|(f, v)| (*f, *v)).unzip()
}

/// The 1/3-octave bands of an acceleration record (m/s²) below the Nyquist frequency: band
/// centres (Hz) and levels (dB re 1e-5 m/s²; NaN for an empty band, which draws no bar).
pub fn octave_levels(acceleration: &[f64], sample_rate_hz: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let bands = third_octave_levels(acceleration, sample_rate_hz, &ThirdOctaveOptions::default()).ok()?;
    Some(
        bands
            .iter()
            .filter(|b| b.upper_hz <= 0.5 * sample_rate_hz)
            .map(|b| (b.centre_hz, if b.rms > 0.0 { b.level_db } else { f64::NAN }))
            .unzip(),
    )
}

/// A signal's spectrum and levels as `hashi spectrum` and `hashi.spectrum` report them.
#[derive(Clone, Debug, PartialEq)]
pub struct SignalSpectrum {
    /// The periodogram (one-sided PSD, unit²/Hz, at `frequencies_hz`).
    pub spectrum: hashi_core::signal::PowerSpectrum,
    /// The peak of the periodogram above DC (Hz), if any.
    pub dominant_frequency_hz: Option<f64>,
    /// The weighted RMS (mean removed) from the periodogram (unit of the signal).
    pub rms: f64,
    /// The vibration level of `rms` (dB re 1e-5 m/s² for an acceleration).
    pub vl_db: f64,
    /// The 1/3-octave bands (1-100 Hz), weighted.
    pub bands: Vec<hashi_core::signal::BandLevel>,
    /// The overall level of the non-empty bands (dB re 1e-5 m/s²).
    pub oal_db: f64,
}

/// The spectrum, weighted RMS, VL, 1/3-octave levels and OAL of `signal` sampled at
/// `sample_rate_hz` (Hz) with the frequency `weighting`.
pub fn analyse_signal(
    signal: &[f64],
    sample_rate_hz: f64,
    weighting: hashi_core::signal::FrequencyWeighting,
) -> Result<SignalSpectrum, hashi_core::signal::SignalError> {
    use hashi_core::signal::{dominant_frequency_hz, overall_level_db, periodogram, vibration_level_db};
    let spectrum = periodogram(signal, sample_rate_hz)?;
    let mean_square: f64 = spectrum
        .frequencies_hz
        .iter()
        .zip(&spectrum.density)
        .map(|(f, d)| d * weighting.gain(*f).powi(2) * spectrum.resolution_hz)
        .sum();
    let rms = mean_square.sqrt();
    let bands = third_octave_levels(signal, sample_rate_hz, &ThirdOctaveOptions { weighting, ..Default::default() })?;
    let audible: Vec<f64> = bands.iter().filter(|b| b.rms > 0.0).map(|b| b.level_db).collect();
    Ok(SignalSpectrum {
        dominant_frequency_hz: dominant_frequency_hz(&spectrum),
        rms,
        vl_db: vibration_level_db(rms),
        oal_db: overall_level_db(&audible),
        bands,
        spectrum,
    })
}
