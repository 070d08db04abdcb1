//! Road-roughness spectra: the source's power law (thesis eq. 4.1) and ISO 8608 classes.
//!
//! All spectra are **one-sided** displacement power spectral densities G(n) in m^3
//! (= m^2 / (cycle/m)) of the spatial frequency n in cycles/m, so that the variance of the
//! elevation in a band is `integral from n_lower to n_upper of G(n) dn` (m^2).

use super::error::{RoadError, RoadResult, require_positive};

/// ISO 8608 reference spatial frequency n0, cycles/m.
pub const ISO_REFERENCE_FREQUENCY_CYCLES_PER_M: f64 = 0.1;

/// ISO 8608 default waviness w (the exponent of G(n) = Gd(n0) (n / n0)^-w), dimensionless.
pub const ISO_DEFAULT_WAVINESS: f64 = 2.0;

/// ISO 8608 road class centre of class A, Gd(n0) in m^3. Each next class is 4 times higher.
const ISO_CLASS_A_CENTRE_M3: f64 = 16.0e-6;

/// An ISO 8608 road class (A = very good ... H = very poor), defined by the displacement PSD
/// Gd(n0) at n0 = 0.1 cycles/m.
///
/// Class bounds (m^3): A < 32e-6 <= B < 128e-6 <= C < 512e-6 <= D < 2048e-6 <= E < 8192e-6 <= F
/// < 32768e-6 <= G < 131072e-6 <= H. The class centre is the geometric mean of its bounds
/// (B: sqrt(32e-6 * 128e-6) = 64e-6 m^3); for A and H, which are open on one side, ISO 8608 gives
/// the centres 16e-6 and 262144e-6 m^3, continuing the same factor-4 pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum IsoClass {
    /// Class A, Gd(n0) below 32e-6 m^3.
    A,
    /// Class B, Gd(n0) in [32e-6, 128e-6) m^3.
    B,
    /// Class C, Gd(n0) in [128e-6, 512e-6) m^3.
    C,
    /// Class D, Gd(n0) in [512e-6, 2048e-6) m^3.
    D,
    /// Class E, Gd(n0) in [2048e-6, 8192e-6) m^3.
    E,
    /// Class F, Gd(n0) in [8192e-6, 32768e-6) m^3.
    F,
    /// Class G, Gd(n0) in [32768e-6, 131072e-6) m^3.
    G,
    /// Class H, Gd(n0) at or above 131072e-6 m^3.
    H,
}

impl IsoClass {
    /// All classes, from A to H.
    pub const ALL: [IsoClass; 8] =
        [IsoClass::A, IsoClass::B, IsoClass::C, IsoClass::D, IsoClass::E, IsoClass::F, IsoClass::G, IsoClass::H];

    /// Position of the class: 0 for A ... 7 for H.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The class letter, `'A'` ... `'H'`.
    pub fn letter(self) -> char {
        ['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'][self.index()]
    }

    /// Class centre Gd(n0), m^3: 16e-6 * 4^index (the geometric mean of the class bounds).
    pub fn centre_displacement_psd_m3(self) -> f64 {
        ISO_CLASS_A_CENTRE_M3 * 4f64.powi(self.index() as i32)
    }

    /// Lower class bound of Gd(n0), m^3 (inclusive); `None` for class A.
    pub fn lower_bound_m3(self) -> Option<f64> {
        match self {
            IsoClass::A => None,
            _ => Some(self.centre_displacement_psd_m3() / 2.0),
        }
    }

    /// Upper class bound of Gd(n0), m^3 (exclusive); `None` for class H.
    pub fn upper_bound_m3(self) -> Option<f64> {
        match self {
            IsoClass::H => None,
            _ => Some(self.centre_displacement_psd_m3() * 2.0),
        }
    }

    /// The class whose bounds contain `displacement_psd_at_reference_m3` (Gd(n0), m^3, > 0).
    pub fn from_displacement_psd(displacement_psd_at_reference_m3: f64) -> RoadResult<IsoClass> {
        let value = require_positive("displacement_psd_at_reference_m3", displacement_psd_at_reference_m3)?;
        let class = IsoClass::ALL
            .iter()
            .copied()
            .find(|class| class.upper_bound_m3().is_none_or(|upper| value < upper))
            .unwrap_or(IsoClass::H);
        Ok(class)
    }
}

/// The coefficient alpha of the source's spectrum S(W) = alpha / (W^n + beta^n) (thesis
/// eq. 4.1), with its unit explicit.
///
/// The source writes alpha in cm^2/(c/m) (strictly, alpha has the unit of S times (c/m)^n;
/// the source's label is the unit of S that alpha / W^n carries when W is in c/m).
/// 0.001 cm^2/(c/m) = 1e-7 m^2/(c/m): ISO 8608 class A, as the source states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpectralAlpha {
    /// alpha in m^2/(cycle/m) (the SI unit the library works in).
    SquareMetresPerCyclePerMetre(f64),
    /// alpha in cm^2/(cycle/m), as tabulated in the source (multiplied by 1e-4 to get SI).
    SquareCentimetresPerCyclePerMetre(f64),
}

impl SpectralAlpha {
    /// alpha in m^2/(cycle/m).
    pub fn in_square_metres_per_cycle_per_metre(self) -> f64 {
        match self {
            SpectralAlpha::SquareMetresPerCyclePerMetre(value) => value,
            SpectralAlpha::SquareCentimetresPerCyclePerMetre(value) => value * 1.0e-4,
        }
    }
}

/// A one-sided road displacement spectrum G(n) (m^3) of the spatial frequency n (cycles/m).
///
/// Convention: one-sided, so the elevation variance (m^2) in a band [n_lower, n_upper] is
/// `integral from n_lower to n_upper of G(n) dn` ([`RoadSpectrum::band_variance`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RoadSpectrum {
    /// The source's spectrum (thesis eq. 4.1): G(n) = alpha / (n^exponent + beta^exponent),
    /// read as a one-sided PSD. The source's sets: chapters 4-5 alpha = 0.001 cm^2/(c/m),
    /// beta = 0.05 c/m, exponent 2; chapter 6 exponent 2.5, beta 0.05, alpha 0.001 or 0.003.
    SourcePowerLaw {
        /// alpha in m^2/(cycle/m) (see [`SpectralAlpha`] for the unit and the cm^2 helper).
        alpha_m2_per_cycle_per_m: f64,
        /// beta, cycles/m (> 0).
        beta_cycles_per_m: f64,
        /// The exponent n of the source (> 0), dimensionless.
        exponent: f64,
    },
    /// ISO 8608: G(n) = Gd(n0) (n / n0)^-w with n0 = 0.1 cycles/m.
    Iso8608 {
        /// Gd(n0), m^3 (> 0).
        displacement_psd_at_reference_m3: f64,
        /// Waviness w (> 0), dimensionless; ISO default 2.
        waviness: f64,
    },
}

impl RoadSpectrum {
    /// The source's spectrum (eq. 4.1) with alpha in an explicit unit, beta in cycles/m and the
    /// dimensionless exponent.
    pub fn source_power_law(alpha: SpectralAlpha, beta_cycles_per_m: f64, exponent: f64) -> RoadResult<RoadSpectrum> {
        let spectrum = RoadSpectrum::SourcePowerLaw {
            alpha_m2_per_cycle_per_m: alpha.in_square_metres_per_cycle_per_metre(),
            beta_cycles_per_m,
            exponent,
        };
        spectrum.validate()?;
        Ok(spectrum)
    }

    /// The centre of an ISO 8608 class with the default waviness w = 2.
    pub fn iso_class(class: IsoClass) -> RoadSpectrum {
        RoadSpectrum::Iso8608 {
            displacement_psd_at_reference_m3: class.centre_displacement_psd_m3(),
            waviness: ISO_DEFAULT_WAVINESS,
        }
    }

    /// The centre of an ISO 8608 class with a given waviness w (> 0, dimensionless).
    pub fn iso_class_with_waviness(class: IsoClass, waviness: f64) -> RoadResult<RoadSpectrum> {
        RoadSpectrum::iso_8608(class.centre_displacement_psd_m3(), waviness)
    }

    /// An ISO 8608 spectrum with a given Gd(n0) (m^3, > 0) and waviness w (> 0).
    pub fn iso_8608(displacement_psd_at_reference_m3: f64, waviness: f64) -> RoadResult<RoadSpectrum> {
        let spectrum = RoadSpectrum::Iso8608 { displacement_psd_at_reference_m3, waviness };
        spectrum.validate()?;
        Ok(spectrum)
    }

    /// Checks that every parameter is finite and positive.
    pub fn validate(&self) -> RoadResult<()> {
        match *self {
            RoadSpectrum::SourcePowerLaw { alpha_m2_per_cycle_per_m, beta_cycles_per_m, exponent } => {
                require_positive("alpha_m2_per_cycle_per_m", alpha_m2_per_cycle_per_m)?;
                require_positive("beta_cycles_per_m", beta_cycles_per_m)?;
                require_positive("exponent", exponent)?;
            }
            RoadSpectrum::Iso8608 { displacement_psd_at_reference_m3, waviness } => {
                require_positive("displacement_psd_at_reference_m3", displacement_psd_at_reference_m3)?;
                require_positive("waviness", waviness)?;
            }
        }
        Ok(())
    }

    /// One-sided PSD G(n), m^3, at the spatial frequency `n_cycles_per_m` (cycles/m).
    /// Returns 0 for n <= 0 (the spectra are defined for n > 0 only).
    pub fn one_sided_psd(&self, n_cycles_per_m: f64) -> f64 {
        if n_cycles_per_m.is_nan() || n_cycles_per_m <= 0.0 {
            return 0.0;
        }
        match *self {
            RoadSpectrum::SourcePowerLaw { alpha_m2_per_cycle_per_m, beta_cycles_per_m, exponent } => {
                alpha_m2_per_cycle_per_m / (n_cycles_per_m.powf(exponent) + beta_cycles_per_m.powf(exponent))
            }
            RoadSpectrum::Iso8608 { displacement_psd_at_reference_m3, waviness } => {
                displacement_psd_at_reference_m3
                    * (n_cycles_per_m / ISO_REFERENCE_FREQUENCY_CYCLES_PER_M).powf(-waviness)
            }
        }
    }

    /// Gd(n0) = G(0.1 c/m), m^3: the value ISO 8608 classifies.
    pub fn displacement_psd_at_reference_m3(&self) -> f64 {
        self.one_sided_psd(ISO_REFERENCE_FREQUENCY_CYCLES_PER_M)
    }

    /// Variance of the elevation in the band [lower, upper] (cycles/m), m^2:
    /// `integral from lower to upper of G(n) dn`.
    ///
    /// Exact for ISO 8608 and for the source's law with exponent 2 (an arctangent); otherwise
    /// composite Simpson in ln n with at least 8 intervals and 400 per decade (relative error
    /// below 1e-10 for these smooth spectra).
    pub fn band_variance(&self, lower_cycles_per_m: f64, upper_cycles_per_m: f64) -> RoadResult<f64> {
        if !(lower_cycles_per_m.is_finite()
            && upper_cycles_per_m.is_finite()
            && lower_cycles_per_m > 0.0
            && upper_cycles_per_m >= lower_cycles_per_m)
        {
            return Err(RoadError::InvalidBand { lower_cycles_per_m, upper_cycles_per_m });
        }
        self.validate()?;
        Ok(self.integral_unchecked(lower_cycles_per_m, upper_cycles_per_m))
    }

    /// The band integral for already-validated, ordered, positive limits.
    pub(crate) fn integral_unchecked(&self, lower: f64, upper: f64) -> f64 {
        if upper <= lower {
            return 0.0;
        }
        match *self {
            RoadSpectrum::Iso8608 { displacement_psd_at_reference_m3, waviness } => {
                let n0 = ISO_REFERENCE_FREQUENCY_CYCLES_PER_M;
                let scale = displacement_psd_at_reference_m3 * n0.powf(waviness);
                if (waviness - 1.0).abs() < 1e-12 {
                    scale * (upper / lower).ln()
                } else {
                    scale * (upper.powf(1.0 - waviness) - lower.powf(1.0 - waviness)) / (1.0 - waviness)
                }
            }
            RoadSpectrum::SourcePowerLaw { alpha_m2_per_cycle_per_m, beta_cycles_per_m, exponent } => {
                if exponent == 2.0 {
                    return alpha_m2_per_cycle_per_m / beta_cycles_per_m
                        * ((upper / beta_cycles_per_m).atan() - (lower / beta_cycles_per_m).atan());
                }
                // Simpson in u = ln n: integral of G(e^u) e^u du.
                let log_span = (upper / lower).ln();
                let per_decade = 400.0;
                let raw = (log_span / std::f64::consts::LN_10 * per_decade).ceil();
                let mut intervals = if raw.is_finite() && raw > 8.0 { raw.min(1.0e6) as usize } else { 8 };
                if intervals % 2 == 1 {
                    intervals += 1;
                }
                let step = log_span / intervals as f64;
                let log_lower = lower.ln();
                let integrand = |u: f64| {
                    let n = u.exp();
                    self.one_sided_psd(n) * n
                };
                let mut sum = integrand(log_lower) + integrand(log_lower + log_span);
                for i in 1..intervals {
                    let weight = if i % 2 == 1 { 4.0 } else { 2.0 };
                    sum += weight * integrand(log_lower + step * i as f64);
                }
                sum * step / 3.0
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn class_bounds_and_centres() {
        assert!((IsoClass::B.centre_displacement_psd_m3() - 64e-6).abs() < 1e-18);
        let b = IsoClass::B;
        let geometric_mean = (b.lower_bound_m3().unwrap() * b.upper_bound_m3().unwrap()).sqrt();
        assert!((geometric_mean - b.centre_displacement_psd_m3()).abs() < 1e-18);
        assert_eq!(IsoClass::from_displacement_psd(31.9e-6).unwrap(), IsoClass::A);
        assert_eq!(IsoClass::from_displacement_psd(32e-6).unwrap(), IsoClass::B);
        assert_eq!(IsoClass::from_displacement_psd(1.0).unwrap(), IsoClass::H);
        assert!(IsoClass::from_displacement_psd(f64::NAN).is_err());
        for class in IsoClass::ALL {
            let centre = class.centre_displacement_psd_m3();
            assert_eq!(IsoClass::from_displacement_psd(centre).unwrap(), class);
        }
    }

    #[test]
    fn source_alpha_unit_and_class() {
        let spectrum =
            RoadSpectrum::source_power_law(SpectralAlpha::SquareCentimetresPerCyclePerMetre(0.001), 0.05, 2.0).unwrap();
        let RoadSpectrum::SourcePowerLaw { alpha_m2_per_cycle_per_m, .. } = spectrum else { panic!("wrong variant") };
        assert!((alpha_m2_per_cycle_per_m - 1e-7).abs() < 1e-22);
        let gd = spectrum.displacement_psd_at_reference_m3();
        assert_eq!(IsoClass::from_displacement_psd(gd).unwrap(), IsoClass::A);
    }

    #[test]
    fn numeric_band_integral_matches_closed_forms() {
        // exponent 2 closed form against the Simpson path (exponent 2 + 1e-13 takes Simpson).
        let exact =
            RoadSpectrum::SourcePowerLaw { alpha_m2_per_cycle_per_m: 1e-7, beta_cycles_per_m: 0.05, exponent: 2.0 };
        let numeric = RoadSpectrum::SourcePowerLaw {
            alpha_m2_per_cycle_per_m: 1e-7,
            beta_cycles_per_m: 0.05,
            exponent: 2.0 + 1e-13,
        };
        let a = exact.band_variance(0.01, 3.0).unwrap();
        let b = numeric.band_variance(0.01, 3.0).unwrap();
        assert!(((a - b) / a).abs() < 1e-10, "{a} {b}");
        // ISO with waviness 1 (logarithm) and 2.
        let iso = RoadSpectrum::iso_8608(1e-6, 1.0).unwrap();
        let value = iso.band_variance(0.1, 1.0).unwrap();
        assert!((value - 1e-7 * 10f64.ln()).abs() < 1e-20);
        let iso2 = RoadSpectrum::iso_class(IsoClass::A);
        let value2 = iso2.band_variance(0.1, 0.2).unwrap();
        assert!((value2 - 16e-6 * 0.01 * (10.0 - 5.0)).abs() < 1e-18);
        assert!(iso2.band_variance(0.2, 0.1).is_err());
    }
}
