//! Analysis of profiles: Welch PSD estimate, ISO 8608 fit and class, RMS, IRI.

use realfft::RealFftPlanner;
use rustfft::num_complex::Complex;

use super::error::{RoadError, RoadResult, require_positive};
use super::iri::{IriOptions, IriResult, international_roughness_index};
use super::profile::Profile;
use super::psd::{ISO_REFERENCE_FREQUENCY_CYCLES_PER_M, IsoClass};
use super::synthesis::FrequencyBand;

/// A one-sided PSD estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct PsdEstimate {
    /// Frequencies k / (L dx), cycles/m, from 0 to the Nyquist frequency.
    pub frequencies_cycles_per_m: Vec<f64>,
    /// One-sided PSD G at each frequency, m^3 (sum of G times the resolution = variance).
    pub one_sided_psd_m3: Vec<f64>,
    /// Number of averaged segments.
    pub segment_count: usize,
    /// Frequency resolution 1 / (L dx), cycles/m.
    pub resolution_cycles_per_m: f64,
}

/// Welch estimate of the one-sided PSD of `samples` (m) at spacing `spacing_m` (m): segments of
/// `segment_samples` samples (>= 4; at most the signal length) with 50 % overlap, each with its
/// mean removed and a periodic Hann window, periodograms scaled so that
/// G_k = 2 |X_k|^2 dx / sum(w^2) (not doubled at 0 and Nyquist), then averaged.
/// (Implemented here; a shared signal module will replace it.)
pub fn welch_psd(samples: &[f64], spacing_m: f64, segment_samples: usize) -> RoadResult<PsdEstimate> {
    require_positive("spacing_m", spacing_m)?;
    if segment_samples < 4 {
        return Err(RoadError::InvalidParameter {
            name: "segment_samples",
            value: segment_samples as f64,
            reason: "must be at least 4",
        });
    }
    if samples.len() < segment_samples {
        return Err(RoadError::TooFewSamples {
            what: "Welch PSD (one segment)",
            samples: samples.len(),
            required: segment_samples,
        });
    }
    let length = segment_samples;
    let window: Vec<f64> =
        (0..length).map(|j| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * j as f64 / length as f64).cos())).collect();
    let window_power: f64 = window.iter().map(|w| w * w).sum();
    let mut planner = RealFftPlanner::<f64>::new();
    let forward = planner.plan_fft_forward(length);
    let mut input = forward.make_input_vec();
    let mut output: Vec<Complex<f64>> = forward.make_output_vec();
    let bins = output.len();
    let mut accumulated = vec![0.0; bins];
    let hop = (length / 2).max(1);
    let mut segment_count = 0;
    let mut start = 0;
    while start + length <= samples.len() {
        let segment = &samples[start..start + length];
        let mean = segment.iter().sum::<f64>() / length as f64;
        for ((slot, value), w) in input.iter_mut().zip(segment).zip(&window) {
            *slot = (value - mean) * w;
        }
        forward.process(&mut input, &mut output).map_err(|error| RoadError::Fft { message: error.to_string() })?;
        for (sum, value) in accumulated.iter_mut().zip(&output) {
            *sum += value.norm_sqr();
        }
        segment_count += 1;
        start += hop;
    }
    let resolution = 1.0 / (length as f64 * spacing_m);
    let scale = spacing_m / (window_power * segment_count as f64);
    let one_sided_psd_m3 = accumulated
        .iter()
        .enumerate()
        .map(|(k, sum)| {
            let is_edge = k == 0 || (length.is_multiple_of(2) && k == bins - 1);
            let factor = if is_edge { 1.0 } else { 2.0 };
            factor * sum * scale
        })
        .collect();
    Ok(PsdEstimate {
        frequencies_cycles_per_m: (0..bins).map(|k| k as f64 * resolution).collect(),
        one_sided_psd_m3,
        segment_count,
        resolution_cycles_per_m: resolution,
    })
}

/// The result of fitting G(n) = Gd(n0) (n / n0)^-w with a fixed waviness w.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoFit {
    /// Fitted Gd(n0) at n0 = 0.1 cycles/m, m^3.
    pub displacement_psd_at_reference_m3: f64,
    /// The fixed waviness w used, dimensionless.
    pub waviness: f64,
    /// ISO 8608 class of the fitted Gd(n0).
    pub class: IsoClass,
    /// The band actually used, cycles/m (the requested band cut to the estimate's frequencies).
    pub band: FrequencyBand,
    /// Number of PSD points used.
    pub points_used: usize,
}

/// Least-squares fit in log-log of G(n) = Gd(n0) (n / n0)^-w with w fixed (ISO: 2) to the
/// points of `estimate` with n in `band` (cycles/m) and n > 0: ln Gd(n0) is the mean of
/// ln G_k + w ln(n_k / n0). Every PSD bin weighs the same. The log of an average of about
/// K periodograms is biased low by about 1/K (a few per cent for tens of segments), which is
/// small against the factor 4 between class centres.
pub fn fit_iso_8608(estimate: &PsdEstimate, band: FrequencyBand, waviness: f64) -> RoadResult<IsoFit> {
    require_positive("waviness", waviness)?;
    let n0 = ISO_REFERENCE_FREQUENCY_CYCLES_PER_M;
    let mut sum = 0.0;
    let mut count = 0usize;
    let mut lowest = f64::INFINITY;
    let mut highest: f64 = 0.0;
    for (&n, &g) in estimate.frequencies_cycles_per_m.iter().zip(&estimate.one_sided_psd_m3) {
        if n > 0.0 && n >= band.lower_cycles_per_m() && n <= band.upper_cycles_per_m() && g > 0.0 && g.is_finite() {
            sum += g.ln() + waviness * (n / n0).ln();
            count += 1;
            lowest = lowest.min(n);
            highest = highest.max(n);
        }
    }
    if count < 2 {
        return Err(RoadError::TooFewSamples {
            what: "ISO 8608 fit (PSD points in the band)",
            samples: count,
            required: 2,
        });
    }
    let gd = (sum / count as f64).exp();
    Ok(IsoFit {
        displacement_psd_at_reference_m3: gd,
        waviness,
        class: IsoClass::from_displacement_psd(gd)?,
        band: FrequencyBand::new(lowest, highest)?,
        points_used: count,
    })
}

/// Root mean square of `samples` (same unit as the samples, e.g. m); 0 for no samples.
pub fn root_mean_square(samples: &[f64]) -> f64 {
    if samples.is_empty() {
        return 0.0;
    }
    (samples.iter().map(|value| value * value).sum::<f64>() / samples.len() as f64).sqrt()
}

/// Options of [`analyse_profile`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisOptions {
    /// Welch segment length, m (rounded to a whole number of samples; cut to the profile).
    pub welch_segment_length_m: f64,
    /// Band of the ISO fit, cycles/m (ISO 8608: 0.011 to 2.83).
    pub fit_band: FrequencyBand,
    /// Waviness of the ISO fit (ISO: 2).
    pub fit_waviness: f64,
    /// IRI options.
    pub iri: IriOptions,
}

impl Default for AnalysisOptions {
    fn default() -> AnalysisOptions {
        AnalysisOptions {
            welch_segment_length_m: 100.0,
            fit_band: FrequencyBand::iso_8608(),
            fit_waviness: 2.0,
            iri: IriOptions::default(),
        }
    }
}

/// The analysis of one track.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackAnalysis {
    /// Track name.
    pub track_name: String,
    /// RMS elevation about the mean, m.
    pub rms_m: f64,
    /// Welch PSD estimate.
    pub psd: PsdEstimate,
    /// ISO 8608 fit and class.
    pub iso_fit: IsoFit,
    /// International Roughness Index.
    pub iri: IriResult,
}

/// Analyses every track of a profile: RMS about the mean, Welch PSD, ISO fit and class, IRI.
pub fn analyse_profile(profile: &Profile, options: &AnalysisOptions) -> RoadResult<Vec<TrackAnalysis>> {
    require_positive("welch_segment_length_m", options.welch_segment_length_m)?;
    let spacing = profile.spacing_m();
    let segment_samples =
        ((options.welch_segment_length_m / spacing).round() as usize).clamp(4, profile.sample_count().max(4));
    profile
        .tracks()
        .iter()
        .zip(profile.track_names())
        .map(|(track, name)| {
            let mean = track.iter().sum::<f64>() / track.len() as f64;
            let centred: Vec<f64> = track.iter().map(|value| value - mean).collect();
            let psd = welch_psd(track, spacing, segment_samples)?;
            let iso_fit = fit_iso_8608(&psd, options.fit_band, options.fit_waviness)?;
            let iri = international_roughness_index(track, spacing, profile.start_x_m(), &options.iri)?;
            Ok(TrackAnalysis { track_name: name.clone(), rms_m: root_mean_square(&centred), psd, iso_fit, iri })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn parseval_of_a_sinusoid() {
        // A sinusoid of amplitude 2 mm on bin 20 of a 512-sample segment (0.390625 c/m): the
        // PSD summed over the bins times the resolution gives its variance A^2/2 exactly
        // (Parseval per segment; Hann leakage only spreads it over 3 bins).
        let spacing = 0.1;
        let frequency = 20.0 / (512.0 * spacing);
        let samples: Vec<f64> =
            (0..4096).map(|i| 0.002 * (2.0 * std::f64::consts::PI * frequency * i as f64 * spacing).cos()).collect();
        let estimate = welch_psd(&samples, spacing, 512).unwrap();
        let total: f64 = estimate.one_sided_psd_m3.iter().sum::<f64>() * estimate.resolution_cycles_per_m;
        assert!((total - 2e-6).abs() < 1e-9, "{total}");
        assert_eq!(estimate.segment_count, 15);
    }
}
