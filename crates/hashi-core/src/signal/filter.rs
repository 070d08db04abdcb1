//! Time-domain realisation of the frequency weightings (ISO 2631-1 Wk, Wd; JIS C 1510 vertical),
//! for running levels.
//!
//! Each factor of H(p) in [`super::weighting`] (band-limiting high pass, band-limiting low
//! pass, acceleration-velocity transition, upward step) becomes one biquad by the bilinear
//! transform p = K (1 − z⁻¹)/(1 + z⁻¹) with the constant K = ω_w / tan(ω_w Δt/2) of that
//! section, which pre-warps the section at its own characteristic frequency f_w (f1, f2, f4,
//! and √(f5 f6) for the upward step, whose numerator and denominator corners differ): there the
//! digital response equals the analogue one exactly. At any frequency f the digital section
//! equals the analogue section evaluated at the warped frequency
//! f' = f_w tan(π f/fs) / tan(π f_w/fs) (the bilinear transform is exact up to this mapping),
//! so for f, f_w ≪ fs the relative frequency error is ≈ (π/fs)² (f² − f_w²)/3 and the gain
//! error is that times the section's log-log slope. At fs = 1000 Hz this is below 2 % up to
//! 80 Hz (measured in `tests/running_levels.rs`), and it falls as 1/fs².
//!
//! Why a recursive (IIR) filter rather than an exact FFT-domain filter of the whole record: the
//! filter is causal, like the analogue network of a meter, so a running level at time t depends
//! only on the signal up to t (an FFT filter couples the record's end to its start unless it is
//! zero-padded by several decay times of the 0.4 Hz high pass, and its result depends on the
//! record length); it streams in O(n) with no padding choice; and its phase is the analogue
//! phase up to the same frequency warping. The price is the warping error above, which the
//! caller controls through the sample rate.

use std::f64::consts::{PI, SQRT_2};

use realfft::num_complex::Complex;

use super::weighting::{FrequencyWeighting, WeightingParameters};
use super::{SignalError, check_signal};

/// One second-order section y = (b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²) x, run in the
/// transposed direct form II.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    /// Bilinear transform of (n0 + n1 p + n2 p²)/(d0 + d1 p + d2 p²), pre-warped at
    /// `prewarp_hz`.
    fn bilinear(numerator: [f64; 3], denominator: [f64; 3], prewarp_hz: f64, sample_rate_hz: f64) -> Biquad {
        let omega = 2.0 * PI * prewarp_hz;
        let k = omega / (omega / (2.0 * sample_rate_hz)).tan();
        let map = |c: [f64; 3]| {
            [c[0] + c[1] * k + c[2] * k * k, 2.0 * c[0] - 2.0 * c[2] * k * k, c[0] - c[1] * k + c[2] * k * k]
        };
        let (b, a) = (map(numerator), map(denominator));
        Biquad { b: [b[0] / a[0], b[1] / a[0], b[2] / a[0]], a: [a[1] / a[0], a[2] / a[0]] }
    }

    fn response(&self, z_inverse: Complex<f64>) -> Complex<f64> {
        let one = Complex::new(1.0, 0.0);
        (self.b[0] + z_inverse * (self.b[1] + z_inverse * self.b[2]))
            / (one + z_inverse * (self.a[0] + z_inverse * self.a[1]))
    }
}

/// A causal digital realisation of a [`FrequencyWeighting`] at one sample rate (module
/// documentation): a cascade of biquads; none for [`FrequencyWeighting::None`].
#[derive(Clone, Debug, PartialEq)]
pub struct WeightingFilter {
    weighting: FrequencyWeighting,
    sample_rate_hz: f64,
    sections: Vec<Biquad>,
}

impl WeightingFilter {
    /// The filter of `weighting` at `sample_rate_hz` (Hz). Every weighting but none needs
    /// fs > 200 Hz: its band-limiting low pass (f2 = 100 Hz) must lie below the Nyquist frequency.
    pub fn new(weighting: FrequencyWeighting, sample_rate_hz: f64) -> Result<WeightingFilter, SignalError> {
        let Some(WeightingParameters { f1, f2, f3, f4, q4, step }) = weighting.parameters() else {
            if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
                return Err(SignalError::InvalidParameter { name: "sample_rate_hz", value: sample_rate_hz });
            }
            return Ok(WeightingFilter { weighting, sample_rate_hz, sections: Vec::new() });
        };
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 2.0 * f2) {
            return Err(SignalError::InvalidParameter { name: "sample_rate_hz", value: sample_rate_hz });
        }
        let w = |f: f64| 2.0 * PI * f;
        let fs = sample_rate_hz;
        let (w1, w2, w3, w4) = (w(f1), w(f2), w(f3), w(f4));
        let mut sections = vec![
            // High pass p² / (p² + √2 ω1 p + ω1²).
            Biquad::bilinear([0.0, 0.0, 1.0], [w1 * w1, SQRT_2 * w1, 1.0], f1, fs),
            // Low pass 1 / (1 + √2 p/ω2 + (p/ω2)²).
            Biquad::bilinear([1.0, 0.0, 0.0], [1.0, SQRT_2 / w2, 1.0 / (w2 * w2)], f2, fs),
            // Transition (1 + p/ω3) / (1 + p/(Q4 ω4) + (p/ω4)²).
            Biquad::bilinear([1.0, 1.0 / w3, 0.0], [1.0, 1.0 / (q4 * w4), 1.0 / (w4 * w4)], f4, fs),
        ];
        if let Some((f5, q5, f6, q6)) = step {
            let (w5, w6) = (w(f5), w(f6));
            let gain = (w5 / w6) * (w5 / w6);
            sections.push(Biquad::bilinear(
                [gain, gain / (q5 * w5), gain / (w5 * w5)],
                [1.0, 1.0 / (q6 * w6), 1.0 / (w6 * w6)],
                (f5 * f6).sqrt(),
                fs,
            ));
        }
        Ok(WeightingFilter { weighting, sample_rate_hz, sections })
    }

    /// The weighting realised.
    pub fn weighting(&self) -> FrequencyWeighting {
        self.weighting
    }

    /// Magnitude (dimensionless) of the digital filter's frequency response at `frequency_hz`
    /// (Hz), from its coefficients: |H(e^{j2πf/fs})|. Compare with the analogue
    /// [`FrequencyWeighting::gain`]; the difference is the bilinear warping.
    pub fn digital_gain(&self, frequency_hz: f64) -> f64 {
        let z_inverse = Complex::from_polar(1.0, -2.0 * PI * frequency_hz / self.sample_rate_hz);
        self.sections.iter().map(|s| s.response(z_inverse)).fold(Complex::new(1.0, 0.0), |h, s| h * s).norm()
    }

    /// Filters `samples` (m/s²) from rest (zero initial state), returning the weighted
    /// acceleration (m/s²), one value per sample, causal.
    pub fn apply(&self, samples: &[f64]) -> Vec<f64> {
        let mut out = samples.to_vec();
        for section in &self.sections {
            let (mut s1, mut s2) = (0.0, 0.0);
            for value in out.iter_mut() {
                let x = *value;
                let y = section.b[0] * x + s1;
                s1 = section.b[1] * x - section.a[0] * y + s2;
                s2 = section.b[2] * x - section.a[1] * y;
                *value = y;
            }
        }
        out
    }
}

/// Frequency-weighted acceleration (m/s²) of `samples` (m/s²) at `sample_rate_hz` (Hz) by the
/// causal filter [`WeightingFilter`], started from rest; a copy for
/// [`FrequencyWeighting::None`].
pub fn weight_signal(
    samples: &[f64],
    sample_rate_hz: f64,
    weighting: FrequencyWeighting,
) -> Result<Vec<f64>, SignalError> {
    check_signal(samples, sample_rate_hz, 1)?;
    Ok(WeightingFilter::new(weighting, sample_rate_hz)?.apply(samples))
}
