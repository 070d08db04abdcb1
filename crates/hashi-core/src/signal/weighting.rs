//! ISO 2631-1 whole-body frequency weightings (Annex A of ISO 2631-1:1997; parameters as in
//! ISO 8041, Table 3.1 of the standard's parameter list):
//!
//! H(p) = H_h(p) H_l(p) H_t(p) H_s(p), p = j 2π f, with
//! - band limiting, high pass: H_h = 1 / (1 + √2 ω1/p + (ω1/p)²), f1 = 0.4 Hz;
//! - band limiting, low pass: H_l = 1 / (1 + √2 p/ω2 + (p/ω2)²), f2 = 100 Hz;
//! - acceleration-velocity transition: H_t = (1 + p/ω3) / (1 + p/(Q4 ω4) + (p/ω4)²);
//! - upward step: H_s = (1 + p/(Q5 ω5) + (p/ω5)²) / (1 + p/(Q6 ω6) + (p/ω6)²) (ω5/ω6)².
//!
//! Wk (vertical, z): f3 = f4 = 12.5 Hz, Q4 = 0.63, f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz,
//! Q6 = 0.91. Wd (horizontal, x and y): f3 = f4 = 2 Hz, Q4 = 0.63, no upward step.
//!
//! JIS C 1510 vertical characteristic (鉛直特性, the weighting of the Japanese vibration level
//! meter, [`FrequencyWeighting::JisVertical`]). The standard defines it by a table of reference
//! responses (its 付表1), which we could not consult. What we use, and where from:
//! - its reference responses at the octave centres, −6, −3, 0, −1, −6, −12 and −18 dB at 1, 2,
//!   4, 8, 16, 31.5 and 63 Hz (whole dB), as reproduced in a worked example of the Japanese
//!   pollution-control examination (pierre-usagi.com, 公害防止管理者 騒音・振動概論 令和元年
//!   問19, the correction table of the vertical characteristic);
//! - the history of the definition: the 1976 standard followed the ISO 2631:1974 curve (broken
//!   line: −3 dB/octave below 4 Hz, flat over 4–8 Hz, −6 dB/octave above 8 Hz, i.e. √(f/4), 1,
//!   8/f), and the 1995 revision replaced the broken line by the smooth values of ISO 8041:1990
//!   (atsumachi.xyz, 振動レベル計, section (1)).
//!
//! Hashi realises it with the same four factors as Wk: the ISO band limits (f1 = 0.4 Hz,
//! f2 = 100 Hz), and an acceleration-velocity transition and upward step whose parameters were
//! fitted by least squares to the seven octave values: f3 = f4 = 8.49 Hz, Q4 = 0.374,
//! f5 = 4.05 Hz, Q5 = 0.261, f6 = 6.47 Hz, Q6 = 0.665. The fit is a calibration, not a
//! reproduction of the standard's filter: it meets the seven values within 0.27 dB (the table
//! gives whole dB), and it lies within 1.0 dB of the broken-line asymptotes at every 1/3-octave
//! centre from 1 to 80 Hz (the largest departures are the smoothing of the 8 Hz corner, which
//! the table itself shows as −1 dB, and −0.9 dB at 80 Hz from the 100 Hz band limit). Asserted
//! in `tests/running_levels.rs`. Between the table points the curve is the fit's, so a level
//! with this weighting can differ from a certified meter's reading by a few tenths of a dB.
//! The spectral levels (1/3-octave bands) use only the magnitude, [`FrequencyWeighting::gain`];
//! running levels need a time signal and use the causal realisation of the whole H(p) (magnitude
//! and phase, up to the bilinear warping) in [`super::WeightingFilter`].

use realfft::num_complex::Complex;

/// A frequency weighting of acceleration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FrequencyWeighting {
    /// No weighting (gain 1).
    #[default]
    None,
    /// ISO 2631-1 Wk, vertical whole-body vibration.
    Wk,
    /// ISO 2631-1 Wd, horizontal whole-body vibration.
    Wd,
    /// The vertical characteristic of JIS C 1510 vibration level meters, as fitted to the
    /// standard's octave reference responses (module documentation).
    JisVertical,
}

/// The corner frequencies (Hz) and quality factors of the four factors of H(p) (module
/// documentation): band limits f1, f2; transition f3, f4, Q4; upward step (f5, Q5, f6, Q6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct WeightingParameters {
    pub f1: f64,
    pub f2: f64,
    pub f3: f64,
    pub f4: f64,
    pub q4: f64,
    pub step: Option<(f64, f64, f64, f64)>,
}

impl FrequencyWeighting {
    /// Every weighting, in the order of the enum.
    pub const ALL: [FrequencyWeighting; 4] =
        [FrequencyWeighting::None, FrequencyWeighting::Wk, FrequencyWeighting::Wd, FrequencyWeighting::JisVertical];

    /// The name used in scenario files, `summary.json`, the CLI and Python: `none`, `wk`, `wd`,
    /// `jis_vertical`.
    pub fn name(self) -> &'static str {
        match self {
            FrequencyWeighting::None => "none",
            FrequencyWeighting::Wk => "wk",
            FrequencyWeighting::Wd => "wd",
            FrequencyWeighting::JisVertical => "jis_vertical",
        }
    }

    /// The weighting of a [`FrequencyWeighting::name`], if it is one.
    pub fn from_name(name: &str) -> Option<FrequencyWeighting> {
        FrequencyWeighting::ALL.into_iter().find(|weighting| weighting.name() == name)
    }

    /// The parameters of its four factors; `None` for no weighting.
    pub(crate) fn parameters(self) -> Option<WeightingParameters> {
        let band = |f3, f4, q4, step| WeightingParameters { f1: 0.4, f2: 100.0, f3, f4, q4, step };
        match self {
            FrequencyWeighting::None => None,
            FrequencyWeighting::Wk => Some(band(12.5, 12.5, 0.63, Some((2.37, 0.91, 3.35, 0.91)))),
            FrequencyWeighting::Wd => Some(band(2.0, 2.0, 0.63, None)),
            FrequencyWeighting::JisVertical => Some(band(8.49, 8.49, 0.374, Some((4.05, 0.261, 6.47, 0.665)))),
        }
    }

    /// Magnitude |H(j 2π f)| (dimensionless) at frequency `frequency_hz` (Hz); 0 at 0 Hz for
    /// every weighting but none.
    pub fn gain(self, frequency_hz: f64) -> f64 {
        let Some(WeightingParameters { f1, f2, f3, f4, q4, step }) = self.parameters() else {
            return 1.0;
        };
        if frequency_hz <= 0.0 {
            return 0.0;
        }
        let two_pi = 2.0 * std::f64::consts::PI;
        let p = Complex::new(0.0, two_pi * frequency_hz);
        let one = Complex::new(1.0, 0.0);
        let (w1, w2, w3, w4) = (two_pi * f1, two_pi * f2, two_pi * f3, two_pi * f4);
        let sqrt2 = std::f64::consts::SQRT_2;
        let high_pass = one / (one + sqrt2 * w1 / p + (w1 / p) * (w1 / p));
        let low_pass = one / (one + sqrt2 * p / w2 + (p / w2) * (p / w2));
        let transition = (one + p / w3) / (one + p / (q4 * w4) + (p / w4) * (p / w4));
        let upward = match step {
            None => one,
            Some((f5, q5, f6, q6)) => {
                let (w5, w6) = (two_pi * f5, two_pi * f6);
                (one + p / (q5 * w5) + (p / w5) * (p / w5)) / (one + p / (q6 * w6) + (p / w6) * (p / w6))
                    * ((w5 / w6) * (w5 / w6))
            }
        };
        (high_pass * low_pass * transition * upward).norm()
    }
}
