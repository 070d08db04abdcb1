//! 1/3-octave band levels by spectral integration (see the module documentation of
//! [`super`]).

use super::levels::vibration_level_db;
use super::spectrum::periodogram;
use super::weighting::FrequencyWeighting;
use super::{SignalError, check_signal};

/// Exact base-10 centre frequency 10^(n/10) (Hz) of 1/3-octave band `n` (n = 0: 1 Hz,
/// n = 20: 100 Hz).
pub fn third_octave_centre_hz(band: i32) -> f64 {
    10f64.powf(band as f64 / 10.0)
}

/// Lower and upper edges (Hz) of band `n`: f_c 10^(∓1/20).
pub fn third_octave_edges_hz(band: i32) -> (f64, f64) {
    let centre = third_octave_centre_hz(band);
    let factor = 10f64.powf(1.0 / 20.0);
    (centre / factor, centre * factor)
}

/// Options of [`third_octave_levels`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThirdOctaveOptions {
    /// First band number (0 = 1 Hz).
    pub first_band: i32,
    /// Last band number (20 = 100 Hz).
    pub last_band: i32,
    /// Frequency weighting applied to the spectrum.
    pub weighting: FrequencyWeighting,
}

impl Default for ThirdOctaveOptions {
    /// The source's 21 bands from 1 to 100 Hz, unweighted.
    fn default() -> Self {
        ThirdOctaveOptions { first_band: 0, last_band: 20, weighting: FrequencyWeighting::None }
    }
}

/// The level of one 1/3-octave band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandLevel {
    /// Exact centre frequency (Hz).
    pub centre_hz: f64,
    /// Lower edge (Hz).
    pub lower_hz: f64,
    /// Upper edge (Hz).
    pub upper_hz: f64,
    /// RMS in the band (signal unit, m/s² for acceleration).
    pub rms: f64,
    /// VAL = 20 log10(rms / 1e-5) (dB; −∞ for an empty band).
    pub level_db: f64,
}

/// 1/3-octave band RMS values and levels of an acceleration record (m/s²) sampled at
/// `sample_rate_hz`. Bands above the Nyquist frequency, or narrower than the record's
/// resolution, simply hold no bin and report zero RMS.
pub fn third_octave_levels(
    samples: &[f64],
    sample_rate_hz: f64,
    options: &ThirdOctaveOptions,
) -> Result<Vec<BandLevel>, SignalError> {
    check_signal(samples, sample_rate_hz, 2)?;
    if options.last_band < options.first_band {
        return Err(SignalError::InvalidParameter { name: "last_band", value: options.last_band as f64 });
    }
    let spectrum = periodogram(samples, sample_rate_hz)?;
    Ok((options.first_band..=options.last_band)
        .map(|band| {
            let (lower_hz, upper_hz) = third_octave_edges_hz(band);
            let mean_square: f64 = spectrum
                .frequencies_hz
                .iter()
                .zip(&spectrum.density)
                .filter(|(f, _)| **f >= lower_hz && **f < upper_hz)
                .map(|(f, d)| d * options.weighting.gain(*f).powi(2) * spectrum.resolution_hz)
                .sum();
            let rms = mean_square.sqrt();
            BandLevel {
                centre_hz: third_octave_centre_hz(band),
                lower_hz,
                upper_hz,
                rms,
                level_db: vibration_level_db(rms),
            }
        })
        .collect())
}
