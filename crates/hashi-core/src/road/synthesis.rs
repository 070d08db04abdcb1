//! Synthesis of random roughness profiles from a one-sided PSD, for two wheel tracks.
//!
//! Both methods build the profile as a sum of cosines z(x) = sum_k A_k cos(2 pi n_k x + phi_k)
//! whose component k carries the variance P_k = integral of G(n) dn over its frequency bin
//! (the bins tile the band [n_lower, n_upper] exactly), so E[A_k^2] / 2 = P_k and the expected
//! variance of the profile is exactly `integral from n_lower to n_upper of G(n) dn`.
//!
//! Relation to the source (thesis eq. 4.2): there a_k is Gaussian with variance 4 S(w_k) dw,
//! which gives E[z^2] = sum 2 S dw = 2 integral S: that is a two-sided S (G = 2 S). The library
//! reads every spectrum as one-sided G and uses E[a_k^2] = 2 P_k ~ 2 G(n_k) dn (the bin integral
//! instead of the midpoint rule, so no quadrature error). To reproduce the source's profiles
//! literally with its S taken as two-sided, pass alpha multiplied by 2.
//!
//! Randomness: a `ChaCha8Rng::seed_from_u64(seed)` with `set_stream(stream)`. Draw order: for
//! every component of the left track (ascending frequency) the amplitude (a standard normal or
//! a uniform, not drawn for deterministic amplitudes) then the phase (a uniform); then the same for the right track's independent part (not drawn for
//! identical tracks).

use std::f64::consts::PI;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use realfft::RealFftPlanner;
use rustfft::num_complex::Complex;

use super::error::{RoadError, RoadResult, require_non_negative, require_positive};
use super::profile::{Profile, sample_count_covering};
use super::psd::RoadSpectrum;
use super::special::{bessel_k, gamma};

/// Largest number of sum-of-sinusoids components accepted.
const MAXIMUM_COMPONENTS: usize = 10_000_000;

/// Largest FFT length accepted (2^28 samples, 2 GiB of spectrum per track).
const MAXIMUM_FFT_LENGTH: usize = 1 << 28;

/// A band of spatial frequencies [lower, upper], cycles/m, 0 < lower < upper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyBand {
    lower_cycles_per_m: f64,
    upper_cycles_per_m: f64,
}

impl FrequencyBand {
    /// The band [lower, upper] (cycles/m); needs 0 < lower < upper, both finite.
    pub fn new(lower_cycles_per_m: f64, upper_cycles_per_m: f64) -> RoadResult<FrequencyBand> {
        if lower_cycles_per_m.is_finite()
            && upper_cycles_per_m.is_finite()
            && lower_cycles_per_m > 0.0
            && lower_cycles_per_m < upper_cycles_per_m
        {
            Ok(FrequencyBand { lower_cycles_per_m, upper_cycles_per_m })
        } else {
            Err(RoadError::InvalidBand { lower_cycles_per_m, upper_cycles_per_m })
        }
    }

    /// The ISO 8608 analysis band, 0.011 to 2.83 cycles/m (wavelengths 0.35 to 91 m).
    pub fn iso_8608() -> FrequencyBand {
        FrequencyBand { lower_cycles_per_m: 0.011, upper_cycles_per_m: 2.83 }
    }

    /// Lower limit, cycles/m.
    pub fn lower_cycles_per_m(&self) -> f64 {
        self.lower_cycles_per_m
    }

    /// Upper limit, cycles/m.
    pub fn upper_cycles_per_m(&self) -> f64 {
        self.upper_cycles_per_m
    }

    /// Variance of a spectrum in this band, m^2: integral of G(n) dn from lower to upper.
    pub fn variance_of(&self, spectrum: &RoadSpectrum) -> RoadResult<f64> {
        spectrum.band_variance(self.lower_cycles_per_m, self.upper_cycles_per_m)
    }
}

/// How the amplitudes A_k of the components are drawn (the phases are always uniform on
/// [0, 2 pi)). All three give E[A_k^2] = 2 P_k, hence the same expected variance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Amplitudes {
    /// The source's eq. 4.2 literally: A_k Gaussian with zero mean and variance 2 P_k, with an
    /// independent uniform phase. (|A_k| is then half-normal, so the profile is close to, but
    /// not exactly, a Gaussian process.)
    GaussianWithRandomPhase,
    /// Rayleigh amplitudes with E[A_k^2] = 2 P_k and uniform phases, i.e. independent Gaussian
    /// cosine and sine coefficients of variance P_k: an exactly Gaussian process.
    Rayleigh,
    /// Deterministic amplitudes A_k = sqrt(2 P_k) (random phases only): every single profile
    /// has the target spectrum (up to leakage) and nearly the target variance.
    Deterministic,
}

/// The synthesis method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SynthesisMethod {
    /// The source's sum of sinusoids (eq. 4.2) with `components` equal bins over the band,
    /// component frequencies at the bin centres n_k = n_lower + (k + 1/2) dn, evaluated
    /// directly at every sample (cost: samples x components).
    SumOfSinusoids {
        /// Number of components M (>= 1).
        components: usize,
        /// Amplitude model.
        amplitudes: Amplitudes,
    },
    /// Inverse real FFT on the sample grid: components at n_k = k / (N dx) with N the FFT length
    /// (a power of two, at least the number of samples and at least 4 / (n_lower dx), so that the
    /// band's lower edge is resolved by 4 bins); bin k carries the band's PSD integral over
    /// [n_k - 1/(2 N dx), n_k + 1/(2 N dx)]. The profile is the first samples of one period.
    InverseFft {
        /// Amplitude model.
        amplitudes: Amplitudes,
    },
}

/// A coherence model between the left and right tracks: the real coherence
/// gamma(n) = G_LR(n) / sqrt(G_LL(n) G_RR(n)) in [0, 1] (the magnitude-squared coherence is
/// gamma^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoherenceModel {
    /// Isotropic surface (Kamash and Robson, 1978, "The application of isotropy in road surface
    /// modelling", J. Sound Vib. 57(1), 89-100): for an ISO-type spectrum G(n) ~ n^-w along
    /// every line, the 2-D spectrum is ~ k^-(w+1) and the coherence of two parallel tracks at
    /// distance B is gamma(n) = 2^(1 - nu) / Gamma(nu) rho^nu K_nu(rho), nu = w / 2,
    /// rho = 2 pi n B (K_nu: modified Bessel function of the second kind). For w = 2 this is
    /// rho K_1(rho); for w = 1 it is exp(-rho). Exact for [`RoadSpectrum::Iso8608`]; for the
    /// source's spectrum use w = its exponent (approximate below beta).
    Isotropic {
        /// Distance B between the wheel tracks, m (> 0).
        track_spacing_m: f64,
        /// Waviness w of the spectrum (> 0), dimensionless.
        waviness: f64,
    },
    /// A simple empirical exponential coherence gamma(n) = exp(-n / n_c) with a given corner
    /// frequency n_c (cycles/m). Not a published fit: prefer the isotropic model unless measured
    /// coherence says otherwise.
    Exponential {
        /// Corner frequency n_c, cycles/m (> 0).
        corner_frequency_cycles_per_m: f64,
    },
}

impl CoherenceModel {
    /// Checks that the parameters are finite and positive.
    pub fn validate(&self) -> RoadResult<()> {
        match *self {
            CoherenceModel::Isotropic { track_spacing_m, waviness } => {
                require_positive("track_spacing_m", track_spacing_m)?;
                require_positive("waviness", waviness)?;
            }
            CoherenceModel::Exponential { corner_frequency_cycles_per_m } => {
                require_positive("corner_frequency_cycles_per_m", corner_frequency_cycles_per_m)?;
            }
        }
        Ok(())
    }

    /// The coherence gamma(n), dimensionless in [0, 1], at `n_cycles_per_m` (cycles/m, >= 0).
    pub fn coherence(&self, n_cycles_per_m: f64) -> f64 {
        let n = n_cycles_per_m.max(0.0);
        let value = match *self {
            CoherenceModel::Isotropic { track_spacing_m, waviness } => {
                let rho = 2.0 * PI * n * track_spacing_m;
                let order = waviness / 2.0;
                if rho < 1e-12 {
                    1.0
                } else if rho > 700.0 {
                    0.0
                } else {
                    2f64.powf(1.0 - order) / gamma(order) * rho.powf(order) * bessel_k(order, rho)
                }
            }
            CoherenceModel::Exponential { corner_frequency_cycles_per_m } => (-n / corner_frequency_cycles_per_m).exp(),
        };
        if value.is_finite() { value.clamp(0.0, 1.0) } else { 0.0 }
    }
}

/// How the two wheel tracks (left, right) relate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrackCorrelation {
    /// Both tracks have the same profile.
    Identical,
    /// The tracks are independent samples of the same spectrum.
    Independent,
    /// The tracks are correlated with a coherence model: per component,
    /// c_right = gamma(n_k) c_left + sqrt(1 - gamma(n_k)^2) c_independent (c: complex amplitude),
    /// which keeps each track's spectrum and gives the cross-spectrum gamma G.
    Coherent(CoherenceModel),
}

/// Everything that defines a random roughness sample except the seed and stream.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoughnessParameters {
    /// The one-sided target spectrum.
    pub spectrum: RoadSpectrum,
    /// The band [n_lower, n_upper] (cycles/m) the profile contains; the upper limit may not
    /// exceed the Nyquist frequency 1 / (2 spacing).
    pub band: FrequencyBand,
    /// The synthesis method.
    pub method: SynthesisMethod,
    /// Relation between the left and right tracks.
    pub tracks: TrackCorrelation,
    /// Length of the road after x = 0 (the bridge and beyond), m (> 0).
    pub length_m: f64,
    /// Approach length before the bridge, m (>= 0): the profile covers x from -approach to length.
    pub approach_length_m: f64,
    /// Sample spacing, m (> 0).
    pub spacing_m: f64,
}

impl RoughnessParameters {
    /// Checks every parameter.
    pub fn validate(&self) -> RoadResult<()> {
        self.spectrum.validate()?;
        // Re-check the band in case it was built by hand in this crate.
        FrequencyBand::new(self.band.lower_cycles_per_m, self.band.upper_cycles_per_m)?;
        require_positive("length_m", self.length_m)?;
        require_non_negative("approach_length_m", self.approach_length_m)?;
        require_positive("spacing_m", self.spacing_m)?;
        let nyquist = 0.5 / self.spacing_m;
        if self.band.upper_cycles_per_m > nyquist * (1.0 + 1e-12) {
            return Err(RoadError::BandAboveNyquist {
                upper_cycles_per_m: self.band.upper_cycles_per_m,
                nyquist_cycles_per_m: nyquist,
            });
        }
        if let SynthesisMethod::SumOfSinusoids { components, .. } = self.method
            && (components == 0 || components > MAXIMUM_COMPONENTS)
        {
            return Err(RoadError::InvalidParameter {
                name: "components",
                value: components as f64,
                reason: "must be between 1 and 10,000,000",
            });
        }
        if let TrackCorrelation::Coherent(model) = self.tracks {
            model.validate()?;
        }
        Ok(())
    }

    /// Expected variance of each track, m^2: the integral of the PSD over the band.
    pub fn target_variance_m2(&self) -> RoadResult<f64> {
        self.band.variance_of(&self.spectrum)
    }
}

/// A component set: frequencies (cycles/m) and variances P_k (m^2).
struct Components {
    frequencies_cycles_per_m: Vec<f64>,
    variances_m2: Vec<f64>,
}

/// Draws one complex amplitude c = A e^(i phi) per component.
fn draw_amplitudes(components: &Components, amplitudes: Amplitudes, rng: &mut ChaCha8Rng) -> Vec<Complex<f64>> {
    components
        .variances_m2
        .iter()
        .map(|&variance| {
            let scale = (2.0 * variance).sqrt();
            let amplitude = match amplitudes {
                Amplitudes::GaussianWithRandomPhase => {
                    let standard: f64 = rng.sample(StandardNormal);
                    scale * standard
                }
                Amplitudes::Rayleigh => {
                    // Inverse CDF of the Rayleigh law with E[A^2] = scale^2; 1 - u is in (0, 1].
                    let uniform: f64 = rng.random::<f64>();
                    scale * (-(1.0 - uniform).ln()).sqrt()
                }
                Amplitudes::Deterministic => scale,
            };
            let phase = 2.0 * PI * rng.random::<f64>();
            Complex::from_polar(amplitude, phase)
        })
        .collect()
}

/// The complex amplitudes of both tracks.
fn draw_tracks(
    components: &Components,
    amplitudes: Amplitudes,
    tracks: TrackCorrelation,
    rng: &mut ChaCha8Rng,
) -> [Vec<Complex<f64>>; 2] {
    let left = draw_amplitudes(components, amplitudes, rng);
    let right = match tracks {
        TrackCorrelation::Identical => left.clone(),
        TrackCorrelation::Independent => draw_amplitudes(components, amplitudes, rng),
        TrackCorrelation::Coherent(model) => {
            let independent = draw_amplitudes(components, amplitudes, rng);
            left.iter()
                .zip(&independent)
                .zip(&components.frequencies_cycles_per_m)
                .map(|((&l, &i), &n)| {
                    let gamma = model.coherence(n);
                    l * gamma + i * (1.0 - gamma * gamma).max(0.0).sqrt()
                })
                .collect()
        }
    };
    [left, right]
}

/// Evaluates sum_k Re(c_k exp(i 2 pi n_k x_j)) at x_j = start + j dx by phase rotation,
/// re-anchored with an exact cos/sin every 256 samples.
fn evaluate_sum(
    frequencies_cycles_per_m: &[f64],
    coefficients: &[Complex<f64>],
    start_x_m: f64,
    spacing_m: f64,
    samples: usize,
) -> Vec<f64> {
    const ANCHOR: usize = 256;
    let mut output = vec![0.0; samples];
    for (&n, &c) in frequencies_cycles_per_m.iter().zip(coefficients) {
        let step = Complex::from_polar(1.0, 2.0 * PI * n * spacing_m);
        let mut j = 0;
        while j < samples {
            let x = start_x_m + j as f64 * spacing_m;
            let mut phasor = c * Complex::from_polar(1.0, 2.0 * PI * n * x);
            let block_end = (j + ANCHOR).min(samples);
            for value in &mut output[j..block_end] {
                *value += phasor.re;
                phasor *= step;
            }
            j = block_end;
        }
    }
    output
}

/// Generates a random roughness profile of two tracks, `left` and `right`, covering x from
/// -approach_length_m to at least length_m (m) at spacing_m (m); elevations in m, up positive.
///
/// Reproducible: the same parameters, `seed` and `stream` give a bit-identical profile
/// (ChaCha8, `seed_from_u64(seed)` then `set_stream(stream)`); use one stream per Monte Carlo
/// sample.
pub fn generate_roughness(parameters: &RoughnessParameters, seed: u64, stream: u64) -> RoadResult<Profile> {
    parameters.validate()?;
    let start_x_m = -parameters.approach_length_m;
    let spacing_m = parameters.spacing_m;
    let samples = sample_count_covering(start_x_m, parameters.length_m, spacing_m)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    let lower = parameters.band.lower_cycles_per_m;
    let upper = parameters.band.upper_cycles_per_m;
    let spectrum = parameters.spectrum;

    let tracks = match parameters.method {
        SynthesisMethod::SumOfSinusoids { components, amplitudes } => {
            let width = (upper - lower) / components as f64;
            let frequencies_cycles_per_m: Vec<f64> =
                (0..components).map(|k| lower + (k as f64 + 0.5) * width).collect();
            let variances_m2 = (0..components)
                .map(|k| {
                    let a = lower + k as f64 * width;
                    let b = if k + 1 == components { upper } else { lower + (k + 1) as f64 * width };
                    spectrum.integral_unchecked(a, b)
                })
                .collect();
            let set = Components { frequencies_cycles_per_m, variances_m2 };
            let coefficients = draw_tracks(&set, amplitudes, parameters.tracks, &mut rng);
            coefficients.map(|c| evaluate_sum(&set.frequencies_cycles_per_m, &c, start_x_m, spacing_m, samples))
        }
        SynthesisMethod::InverseFft { amplitudes } => {
            let minimum = (4.0 / (lower * spacing_m)).ceil();
            let fft_length = samples.max(minimum.min(f64::from(u32::MAX)) as usize).max(4).next_power_of_two();
            if !minimum.is_finite() || fft_length > MAXIMUM_FFT_LENGTH {
                return Err(RoadError::InvalidParameter {
                    name: "spacing_m",
                    value: spacing_m,
                    reason: "the profile length or the band's lower limit needs an FFT longer than 2^28 samples",
                });
            }
            let resolution = 1.0 / (fft_length as f64 * spacing_m);
            let bins = fft_length / 2;
            let first = ((lower / resolution) - 0.5).floor().max(1.0) as usize;
            let last = (((upper / resolution) + 0.5).ceil() as usize).min(bins);
            let mut frequencies_cycles_per_m = Vec::new();
            let mut variances_m2 = Vec::new();
            let mut indices = Vec::new();
            for k in first..=last {
                let centre = k as f64 * resolution;
                let a = (centre - 0.5 * resolution).max(lower);
                let b = (centre + 0.5 * resolution).min(upper);
                if b > a {
                    frequencies_cycles_per_m.push(centre);
                    variances_m2.push(spectrum.integral_unchecked(a, b));
                    indices.push(k);
                }
            }
            let set = Components { frequencies_cycles_per_m, variances_m2 };
            let coefficients = draw_tracks(&set, amplitudes, parameters.tracks, &mut rng);
            let mut planner = RealFftPlanner::<f64>::new();
            let inverse = planner.plan_fft_inverse(fft_length);
            let mut result: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
            for (track, c) in coefficients.iter().enumerate() {
                let mut spectrum_buffer = inverse.make_input_vec();
                for (&k, &value) in indices.iter().zip(c) {
                    // The grid starts at start_x: shift the phase so that component k is
                    // Re(c e^(i 2 pi n_k x)) at the true positions x.
                    let shift = Complex::from_polar(1.0, 2.0 * PI * (k as f64 * resolution) * start_x_m);
                    let shifted = value * shift;
                    spectrum_buffer[k] = if k == bins { Complex::new(shifted.re, 0.0) } else { shifted * 0.5 };
                }
                let mut output = inverse.make_output_vec();
                inverse
                    .process(&mut spectrum_buffer, &mut output)
                    .map_err(|error| RoadError::Fft { message: error.to_string() })?;
                output.truncate(samples);
                result[track] = output;
            }
            result
        }
    };
    let [left, right] = tracks;
    Profile::new(start_x_m, spacing_m, vec!["left".to_string(), "right".to_string()], vec![left, right])
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::road::psd::IsoClass;

    fn parameters(method: SynthesisMethod) -> RoughnessParameters {
        RoughnessParameters {
            spectrum: RoadSpectrum::iso_class(IsoClass::B),
            band: FrequencyBand::new(0.05, 2.0).unwrap(),
            method,
            tracks: TrackCorrelation::Independent,
            length_m: 30.0,
            approach_length_m: 10.0,
            spacing_m: 0.1,
        }
    }

    #[test]
    fn both_methods_agree_for_one_component_set() {
        // With deterministic amplitudes and one bin per FFT frequency the direct sum and the FFT
        // must give the same signal: check the FFT path against the direct evaluation.
        let p = parameters(SynthesisMethod::InverseFft { amplitudes: Amplitudes::Deterministic });
        let profile = generate_roughness(&p, 3, 0).unwrap();
        assert_eq!(profile.start_x_m(), -10.0);
        assert!(profile.end_x_m() >= 30.0 - 1e-9);
        // Rebuild the same component set by hand and evaluate directly.
        let samples = profile.sample_count();
        let fft_length = samples.max((4.0f64 / (0.05 * 0.1)).ceil() as usize).next_power_of_two();
        let resolution = 1.0 / (fft_length as f64 * 0.1);
        let mut freqs = Vec::new();
        let mut vars = Vec::new();
        for k in 1..=fft_length / 2 {
            let c = k as f64 * resolution;
            let a = (c - resolution / 2.0).max(0.05);
            let b = (c + resolution / 2.0).min(2.0);
            if b > a {
                freqs.push(c);
                vars.push(p.spectrum.integral_unchecked(a, b));
            }
        }
        let set = Components { frequencies_cycles_per_m: freqs, variances_m2: vars };
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        rng.set_stream(0);
        let c = draw_tracks(&set, Amplitudes::Deterministic, TrackCorrelation::Independent, &mut rng);
        let direct = evaluate_sum(&set.frequencies_cycles_per_m, &c[1], -10.0, 0.1, samples);
        let fft = profile.track(1).unwrap();
        let scale = direct.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for (a, b) in direct.iter().zip(fft) {
            assert!((a - b).abs() < 1e-9 * scale, "{a} {b}");
        }
    }

    #[test]
    fn rejects_bad_input() {
        let mut p = parameters(SynthesisMethod::SumOfSinusoids {
            components: 10,
            amplitudes: Amplitudes::GaussianWithRandomPhase,
        });
        p.spacing_m = 0.5;
        assert!(matches!(generate_roughness(&p, 1, 1), Err(RoadError::BandAboveNyquist { .. })));
        p.spacing_m = f64::NAN;
        assert!(generate_roughness(&p, 1, 1).is_err());
        assert!(FrequencyBand::new(1.0, 0.5).is_err());
    }

    #[test]
    fn coherence_limits() {
        let iso = CoherenceModel::Isotropic { track_spacing_m: 1.8, waviness: 2.0 };
        assert!((iso.coherence(0.0) - 1.0).abs() < 1e-15);
        // rho K1(rho) at rho = 1: 0.6019072301972346.
        let n = 1.0 / (2.0 * PI * 1.8);
        assert!((iso.coherence(n) - 0.601_907_230_197_234_6).abs() < 1e-13);
        assert!(iso.coherence(10.0) < 1e-40);
        let w1 = CoherenceModel::Isotropic { track_spacing_m: 1.0, waviness: 1.0 };
        assert!((w1.coherence(0.1) - (-2.0 * PI * 0.1f64).exp()).abs() < 1e-13);
    }
}
