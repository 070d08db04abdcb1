//! Fourier amplitude spectra, periodograms and Welch power spectral densities.

use realfft::RealFftPlanner;

use super::{SignalError, check_signal};

/// A single-sided Fourier amplitude spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies k fs / N (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Amplitudes in the signal's unit: a sine of amplitude A at a bin frequency gives A.
    pub amplitudes: Vec<f64>,
}

/// A one-sided power spectral density.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerSpectrum {
    /// Bin frequencies (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Density (unit²/Hz); its integral over frequency is the mean square.
    pub density: Vec<f64>,
    /// Bin width (Hz).
    pub resolution_hz: f64,
    /// Number of averaged segments (1 for a periodogram).
    pub segments: usize,
}

/// Data window of a Welch segment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Window {
    /// Hann (raised cosine), periodic form.
    #[default]
    Hann,
    /// No window.
    Rectangular,
}

impl Window {
    fn values(self, length: usize) -> Vec<f64> {
        match self {
            Window::Rectangular => vec![1.0; length],
            Window::Hann => {
                (0..length).map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / length as f64).cos()).collect()
            }
        }
    }
}

/// Options of [`welch`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WelchOptions {
    /// Samples per segment.
    pub segment_length: usize,
    /// Overlap of consecutive segments, as a fraction of the segment length, in [0, 1).
    pub overlap: f64,
    /// Data window.
    pub window: Window,
}

impl Default for WelchOptions {
    fn default() -> Self {
        WelchOptions { segment_length: 256, overlap: 0.5, window: Window::Hann }
    }
}

/// Root mean square of a signal (its unit).
pub fn root_mean_square(samples: &[f64]) -> f64 {
    if samples.is_empty() {
        return 0.0;
    }
    (samples.iter().map(|x| x * x).sum::<f64>() / samples.len() as f64).sqrt()
}

fn forward(samples: &[f64]) -> Vec<realfft::num_complex::Complex<f64>> {
    let mut planner = RealFftPlanner::<f64>::new();
    let transform = planner.plan_fft_forward(samples.len());
    let mut input = samples.to_vec();
    let mut output = transform.make_output_vec();
    // Lengths match by construction, so the transform cannot fail.
    let _ = transform.process(&mut input, &mut output);
    output
}

/// One-sided amplitude spectrum of the whole record (no window, mean kept): |X_k| 2 / N, with
/// the DC and Nyquist bins not doubled.
pub fn amplitude_spectrum(samples: &[f64], sample_rate_hz: f64) -> Result<Spectrum, SignalError> {
    check_signal(samples, sample_rate_hz, 2)?;
    let n = samples.len();
    let transform = forward(samples);
    let amplitudes = transform
        .iter()
        .enumerate()
        .map(|(k, value)| {
            let single = k == 0 || (n.is_multiple_of(2) && k == n / 2);
            value.norm() * if single { 1.0 } else { 2.0 } / n as f64
        })
        .collect();
    let frequencies_hz = (0..transform.len()).map(|k| k as f64 * sample_rate_hz / n as f64).collect();
    Ok(Spectrum { frequencies_hz, amplitudes })
}

/// One-sided density of one windowed segment, unnormalised by the number of segments.
fn segment_density(segment: &[f64], window: &[f64], sample_rate_hz: f64) -> Vec<f64> {
    let n = segment.len();
    let mean = segment.iter().sum::<f64>() / n as f64;
    let windowed: Vec<f64> = segment.iter().zip(window).map(|(x, w)| (x - mean) * w).collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    forward(&windowed)
        .iter()
        .enumerate()
        .map(|(k, value)| {
            let single = k == 0 || (n.is_multiple_of(2) && k == n / 2);
            value.norm_sqr() * if single { 1.0 } else { 2.0 } / (sample_rate_hz * power)
        })
        .collect()
}

/// One-sided periodogram of the whole record (mean removed, rectangular window): its sum times
/// the resolution fs/N equals the variance of the signal exactly (Parseval).
pub fn periodogram(samples: &[f64], sample_rate_hz: f64) -> Result<PowerSpectrum, SignalError> {
    check_signal(samples, sample_rate_hz, 2)?;
    let n = samples.len();
    let density = segment_density(samples, &vec![1.0; n], sample_rate_hz);
    Ok(PowerSpectrum {
        frequencies_hz: (0..density.len()).map(|k| k as f64 * sample_rate_hz / n as f64).collect(),
        density,
        resolution_hz: sample_rate_hz / n as f64,
        segments: 1,
    })
}

/// Welch's averaged, windowed periodogram (P.D. Welch, IEEE Trans. Audio Electroacoust. 15
/// (1967) 70–73), each segment's mean removed; one-sided density in unit²/Hz.
pub fn welch(samples: &[f64], sample_rate_hz: f64, options: &WelchOptions) -> Result<PowerSpectrum, SignalError> {
    let length = options.segment_length;
    if length < 2 {
        return Err(SignalError::InvalidParameter { name: "segment_length", value: length as f64 });
    }
    if !(0.0..1.0).contains(&options.overlap) {
        return Err(SignalError::InvalidParameter { name: "overlap", value: options.overlap });
    }
    check_signal(samples, sample_rate_hz, length)?;
    let step = ((length as f64) * (1.0 - options.overlap)).round().max(1.0) as usize;
    let window = options.window.values(length);
    let mut density = vec![0.0; length / 2 + 1];
    let mut segments = 0;
    let mut start = 0;
    while start + length <= samples.len() {
        for (sum, value) in
            density.iter_mut().zip(segment_density(&samples[start..start + length], &window, sample_rate_hz))
        {
            *sum += value;
        }
        segments += 1;
        start += step;
    }
    for value in &mut density {
        *value /= segments as f64;
    }
    Ok(PowerSpectrum {
        frequencies_hz: (0..density.len()).map(|k| k as f64 * sample_rate_hz / length as f64).collect(),
        density,
        resolution_hz: sample_rate_hz / length as f64,
        segments,
    })
}

/// Frequency (Hz) of the largest density above 0 Hz (the DC bin is skipped); `None` for a
/// spectrum with no positive-frequency bin.
pub fn dominant_frequency_hz(spectrum: &PowerSpectrum) -> Option<f64> {
    spectrum
        .density
        .iter()
        .enumerate()
        .skip(1)
        .fold(None, |best: Option<(usize, f64)>, (k, value)| match best {
            Some((_, top)) if top >= *value => best,
            _ => Some((k, *value)),
        })
        .map(|(k, _)| spectrum.frequencies_hz[k])
}

/// RMS (signal unit) of the part of the signal in [low, high) Hz: sqrt(Σ density Δf) over the
/// bins in the band.
pub fn band_rms(spectrum: &PowerSpectrum, low_hz: f64, high_hz: f64) -> f64 {
    spectrum
        .frequencies_hz
        .iter()
        .zip(&spectrum.density)
        .filter(|(f, _)| **f >= low_hz && **f < high_hz)
        .map(|(_, d)| d * spectrum.resolution_hz)
        .sum::<f64>()
        .sqrt()
}
