//! Spectra of result histories as the plots and comparisons show them.

use hashi_core::signal::{ThirdOctaveOptions, third_octave_levels};
use serde::Serialize;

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
    /// The frequency weighting of `rms`, `vl_db`, the bands and `oal_db`.
    pub weighting: hashi_core::signal::FrequencyWeighting,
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
        weighting,
    })
}

/// `hashi spectrum --json`: a signal's spectrum and levels as data. The fields are in
/// alphabetical order, the order of the keys of the JSON object `hashi spectrum` has printed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpectrumReport {
    /// The column analysed.
    pub column: String,
    /// The peak of the periodogram above DC (Hz), if any.
    pub dominant_frequency_hz: Option<f64>,
    /// The overall level of the non-empty 1/3-octave bands (dB re 1e-5 m/s²).
    pub oal_db: f64,
    /// The weighted RMS (mean removed; unit of the signal).
    pub rms: f64,
    /// The sample rate (Hz).
    pub sample_rate_hz: f64,
    /// The number of samples.
    pub samples: usize,
    /// The 1/3-octave bands (1-100 Hz), weighted.
    pub third_octave: Vec<BandReport>,
    /// The vibration level of `rms` (dB re 1e-5 m/s² for an acceleration).
    pub vl_db: f64,
    /// The frequency weighting: `none`, `wk` or `wd`.
    pub weighting: &'static str,
}

/// One 1/3-octave band of a [`SpectrumReport`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BandReport {
    /// Exact centre frequency (Hz).
    pub centre_hz: f64,
    /// VAL (dB re 1e-5 m/s²); `None` for an empty band.
    pub level_db: Option<f64>,
    /// RMS in the band (unit of the signal).
    pub rms: f64,
}

impl SignalSpectrum {
    /// The report of this analysis of `column` (`samples` values at `sample_rate_hz`, Hz).
    pub fn report(&self, column: &str, sample_rate_hz: f64, samples: usize) -> SpectrumReport {
        SpectrumReport {
            column: column.to_string(),
            dominant_frequency_hz: self.dominant_frequency_hz,
            oal_db: self.oal_db,
            rms: self.rms,
            sample_rate_hz,
            samples,
            third_octave: self
                .bands
                .iter()
                .map(|band| BandReport {
                    centre_hz: band.centre_hz,
                    level_db: (band.rms > 0.0).then_some(band.level_db),
                    rms: band.rms,
                })
                .collect(),
            vl_db: self.vl_db,
            weighting: self.weighting.name(),
        }
    }
}
