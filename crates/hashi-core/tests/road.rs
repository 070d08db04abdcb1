//! Verification tests of the road module (issue 4), each named after its source.
#![allow(clippy::unwrap_used)]

use std::f64::consts::PI;

use hashi_core::road::{
    Amplitudes, Bump, BumpShape, BumpTracks, CoherenceModel, FrequencyBand, IriOptions, IsoClass, Profile, QuarterCar,
    RoadError, RoadSpectrum, RoughnessParameters, SpectralAlpha, Surface, SynthesisMethod, TrackCorrelation,
    TyreFootprint, fit_iso_8608, generate_roughness, international_roughness_index, state_transition_matrices,
    welch_psd,
};
use rustfft::num_complex::Complex;

/// Mean and standard error (sample standard deviation / sqrt(count)) of `values`.
fn mean_and_standard_error(values: &[f64]) -> (f64, f64) {
    let count = values.len() as f64;
    let mean = values.iter().sum::<f64>() / count;
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (count - 1.0);
    (mean, (variance / count).sqrt())
}

fn mean_square(samples: &[f64]) -> f64 {
    samples.iter().map(|v| v * v).sum::<f64>() / samples.len() as f64
}

// Source: thesis section 4.3.1, eq. 4.2 (sum of sinusoids; spec/source-model.md section 4),
// and the project's rule that a generated profile's variance equals the integral of the
// one-sided PSD it was asked for.
// Goal: for both synthesis methods and every amplitude model, the ensemble mean of the
// per-profile mean square equals integral of G(n) dn over the band.
// Parameters: ISO 8608 class C centre, Gd(n0) = 256e-6 m^3, w = 2; band 0.05-2.0 c/m;
// profile x from -20 m to 100 m at dx = 0.2 m (601 samples); 200 realisations (streams 0-199)
// x 2 independent tracks = 400 independent mean squares per case; sum of sinusoids with 400
// components. Target variance = 256e-6 * 0.01 * (1/0.05 - 1/2) = 4.992e-5 m^2 (7.07 mm rms).
// Tolerance: each per-profile mean square is an unbiased estimate (E z(x)^2 = sum P_k at
// every x); the 400 values are independent, so by the central limit theorem the ensemble mean
// lies within 4 standard errors (sample standard deviation / sqrt(400), measured from the
// ensemble itself) of the target with probability 1 - 6e-5. We also require the standard
// error to be below 3 % of the target so the band is not vacuous.
#[test]
fn source_eq_4_2_ensemble_variance_equals_psd_integral() {
    let spectrum = RoadSpectrum::iso_class(IsoClass::C);
    let band = FrequencyBand::new(0.05, 2.0).unwrap();
    let target = band.variance_of(&spectrum).unwrap();
    assert!((target - 256e-6 * 0.01 * (20.0 - 0.5)).abs() < 1e-18);
    let amplitude_models = [Amplitudes::GaussianWithRandomPhase, Amplitudes::Rayleigh, Amplitudes::Deterministic];
    for amplitudes in amplitude_models {
        for method in [
            SynthesisMethod::SumOfSinusoids { components: 400, amplitudes },
            SynthesisMethod::InverseFft { amplitudes },
        ] {
            let parameters = RoughnessParameters {
                spectrum,
                band,
                method,
                tracks: TrackCorrelation::Independent,
                length_m: 100.0,
                approach_length_m: 20.0,
                spacing_m: 0.2,
            };
            assert!((parameters.target_variance_m2().unwrap() - target).abs() < 1e-18);
            let mut mean_squares = Vec::new();
            for stream in 0..200 {
                let profile = generate_roughness(&parameters, 2026, stream).unwrap();
                assert_eq!(profile.sample_count(), 601);
                for track in profile.tracks() {
                    mean_squares.push(mean_square(track));
                }
            }
            let (mean, standard_error) = mean_and_standard_error(&mean_squares);
            let ratio = mean / target;
            println!(
                "{method:?}: ensemble variance / target = {ratio:.4}, standard error {:.4}",
                standard_error / target
            );
            assert!(standard_error < 0.03 * target);
            assert!(
                (mean - target).abs() < 4.0 * standard_error,
                "{method:?}: mean {mean:e}, target {target:e}, standard error {standard_error:e}"
            );
        }
    }
}

// Source: the project's one-sided convention (road/mod.rs) and ISO 8608 (Gd(n0) (n/n0)^-w);
// Welch (1967), "The use of fast Fourier transform for the estimation of power spectra",
// IEEE Trans. Audio Electroacoust. 15(2), 70-73, for the variance of the estimate.
// Goal: the Welch estimate of one long synthesized profile follows the target PSD in the
// middle of the band.
// Parameters: ISO class B centre (Gd(n0) = 64e-6 m^3, w = 2), band 0.011-2.83 c/m, inverse
// FFT with Rayleigh amplitudes (an exactly Gaussian process), x from 0 to 4000 m at 0.05 m
// (80,001 samples); Welch with 2048-sample segments (102.4 m, resolution 0.00977 c/m), Hann,
// 50 % overlap: K = 77 segments. Checked: the mean of estimate / target over the bins of the
// bands 0.1-0.2, 0.2-0.5, 0.5-1.0, 1.0-2.0 c/m.
// Tolerance: per bin, var(G_est / G) = (1 + 2 rho^2) / K with rho = 1/6 the correlation of
// Hann segments at 50 % overlap (Welch 1967); adjacent Hann bins are correlated (periodogram
// correlation (2/3)^2 at lag 1, (1/6)^2 at lag 2), so the mean over B bins has variance
// (1 + 2 rho^2) / K * (1 + 2 (4/9) + 2 / 36) / B. Band = 4 of those standard deviations plus
// the leakage bias of the Hann window on n^-2, (n / dn)^-2 at the band's lowest bin
// (second moment of the Hann spectral window: 1/3 bin^2; bias = G''/2 * 1/3 dn^2 / G).
#[test]
fn welch_1967_estimate_follows_iso_8608_target() {
    let spectrum = RoadSpectrum::iso_class(IsoClass::B);
    let parameters = RoughnessParameters {
        spectrum,
        band: FrequencyBand::iso_8608(),
        method: SynthesisMethod::InverseFft { amplitudes: Amplitudes::Rayleigh },
        tracks: TrackCorrelation::Identical,
        length_m: 4000.0,
        approach_length_m: 0.0,
        spacing_m: 0.05,
    };
    let profile = generate_roughness(&parameters, 7, 0).unwrap();
    let track = profile.track(0).unwrap();
    let estimate = welch_psd(track, 0.05, 2048).unwrap();
    assert_eq!(estimate.segment_count, 77);
    let segments = estimate.segment_count as f64;
    let per_bin_variance = (1.0 + 2.0 / 36.0) / segments;
    for (lower, upper) in [(0.1, 0.2), (0.2, 0.5), (0.5, 1.0), (1.0, 2.0)] {
        let ratios: Vec<f64> = estimate
            .frequencies_cycles_per_m
            .iter()
            .zip(&estimate.one_sided_psd_m3)
            .filter(|(n, _)| **n >= lower && **n < upper)
            .map(|(n, g)| g / spectrum.one_sided_psd(*n))
            .collect();
        let bins = ratios.len() as f64;
        let mean = ratios.iter().sum::<f64>() / bins;
        let standard_deviation = (per_bin_variance * (1.0 + 8.0 / 9.0 + 2.0 / 36.0) / bins).sqrt();
        let bias = (estimate.resolution_cycles_per_m / lower).powi(2);
        println!(
            "Welch {lower}-{upper} c/m: estimate / target = {mean:.4} over {bins} bins, sd {standard_deviation:.4}"
        );
        assert!((mean - 1.0).abs() < 4.0 * standard_deviation + bias, "band {lower}-{upper}: ratio {mean}");
    }
}

// Source: ISO 8608:2016 (classes A-H by Gd(n0) at n0 = 0.1 c/m, w = 2; fit band 0.011-2.83
// c/m).
// Goal: the least-squares log-log fit with w = 2 recovers the class (and Gd(n0)) a profile
// was generated from, for every class.
// Parameters: each class centre, band 0.011-2.83 c/m, inverse FFT with Rayleigh amplitudes,
// x from 0 to 2000 m at 0.05 m (40,001 samples), stream = class index; Welch segments 2048
// samples (K = 38 segments, resolution 0.00977 c/m), fit over the 288 bins 0.0195-2.82 c/m.
// Tolerance on |ln(Gd_fit / Gd)|: per-bin sd of ln G_est = sqrt((1 + 2/36) / K) = 0.167;
// mean of 288 correlated bins (factor 1.944, see the Welch test): 0.0136; 4 sd = 0.054; plus
// the log bias of an average of ~K periodograms, about -1/(2 K / 1.056) = -0.014, plus the
// Hann leakage at the lowest bins (sum over k >= 2 of 1/k^2 / 288 = 0.002): 0.07 in all.
// Class recovery needs |ln ratio| < ln 2 = 0.69.
#[test]
fn iso_8608_fit_recovers_generating_class() {
    for class in IsoClass::ALL {
        let parameters = RoughnessParameters {
            spectrum: RoadSpectrum::iso_class(class),
            band: FrequencyBand::iso_8608(),
            method: SynthesisMethod::InverseFft { amplitudes: Amplitudes::Rayleigh },
            tracks: TrackCorrelation::Identical,
            length_m: 2000.0,
            approach_length_m: 0.0,
            spacing_m: 0.05,
        };
        let profile = generate_roughness(&parameters, 11, class.index() as u64).unwrap();
        let estimate = welch_psd(profile.track(0).unwrap(), 0.05, 2048).unwrap();
        let fit = fit_iso_8608(&estimate, FrequencyBand::iso_8608(), 2.0).unwrap();
        let log_ratio = (fit.displacement_psd_at_reference_m3 / class.centre_displacement_psd_m3()).ln();
        println!(
            "class {}: fitted Gd(n0) = {:.4e} m^3 (centre {:.4e}), ln ratio {log_ratio:.4}, {} points",
            class.letter(),
            fit.displacement_psd_at_reference_m3,
            class.centre_displacement_psd_m3(),
            fit.points_used
        );
        assert_eq!(fit.class, class);
        assert_eq!(fit.points_used, 288);
        assert!(log_ratio.abs() < 0.07, "class {class:?}: ln ratio {log_ratio}");
    }
}

/// Published ST for dx = 0.25 m (Sayers 1995, TRR 1501; ASTM E1926 Table 1), 7 significant
/// digits.
const PUBLISHED_ST_0P25: [[f64; 4]; 4] = [
    [0.9966071, 0.01091514, -0.002083274, 0.0003190145],
    [-0.5563044, 0.9438768, -0.8324718, 0.05064701],
    [0.02153176, 0.002126763, 0.7508714, 0.008221888],
    [3.335013, 0.3376467, -39.12762, 0.4347564],
];
/// Published PR for dx = 0.25 m (same source).
const PUBLISHED_PR_0P25: [f64; 4] = [0.005476107, 1.388776, 0.2275968, 35.79262];

/// Half a unit in the 7th significant digit of `value`.
fn half_unit_seventh_digit(value: f64) -> f64 {
    0.5 * 10f64.powi(value.abs().log10().floor() as i32 - 6)
}

/// Unit round-off of IEEE single precision, 2^-24.
const SINGLE_PRECISION_ROUNDOFF: f64 = 5.960_464_477_539_063e-8;

// Source: Sayers (1995), "On the calculation of International Roughness Index from
// longitudinal road profile", Transportation Research Record 1501, 1-12, and ASTM E1926:
// the ST and PR matrices of the golden quarter car (k1 = 653, k2 = 63.3, c = 6.0, mu = 0.15)
// at 80 km/h for dx = 0.25 m (dt = 0.01125 s), tabulated to 7 significant digits (the same
// numbers appear in many IRI programs; found with the code search tool).
// Goal: our matrix exponential reproduces them; and an independent Taylor series of
// exp(A dt) (to machine precision) plus PR = sum A^k dt^(k+1) / (k+1)! B agrees.
// Tolerance, published values: half a unit of their 7th significant digit (rounding) plus
// gamma_10 M, with gamma_n = n u / (1 - n u) (Higham's bound for n = 10 single-precision
// operations per entry of a series evaluation), u = 2^-24 and M the largest entry of the
// matrix (39.13 for ST, 35.79 for PR): 2.3e-5 and 2.1e-5. The tabulated numbers are
// single-precision results, not correctly rounded ones: ST[3][2] = -39.12762 is 1.5e-5 from
// the exact value (6.4 u M; a first attempt with 2 u M failed there), ST[1][2] 3.0e-7 off, and
// PR[0] = 0.005476107, from A^-1 (ST - I) B, which cancels entries of size M, is 9.9e-8 off
// (18 ppm of itself, 2.8e-9 of M); all other entries are within 0.8 units of their 7th digit.
// Any error in the model (coefficients, speed, state order, step) changes the large entries
// far beyond that (e.g. a 0.1 % change of k1 moves ST[3][2] by ~3e-2).
// Tolerance, Taylor: both are double-precision values of the same function; the spectral
// radius of A dt is 0.79 (wheel hop, 69 rad/s, times 0.01125 s), 40 terms leave a remainder
// far below 1e-16; 1e-12 of the largest entry covers round-off of both methods.
#[test]
fn sayers_1995_state_transition_matrices_for_0p25_m() {
    let speed = 80.0 / 3.6;
    let transition = state_transition_matrices(&QuarterCar::GOLDEN, speed, 0.25).unwrap();
    let largest_st = 39.12762;
    let largest_pr = 35.79262;
    let gamma_10 = 10.0 * SINGLE_PRECISION_ROUNDOFF / (1.0 - 10.0 * SINGLE_PRECISION_ROUNDOFF);
    let mut worst_st = 0.0f64;
    let mut worst_pr = 0.0f64;
    for row in 0..4 {
        for column in 0..4 {
            let published = PUBLISHED_ST_0P25[row][column];
            let computed = transition.state_transition[row][column];
            let tolerance = half_unit_seventh_digit(published) + gamma_10 * largest_st;
            worst_st = worst_st.max((computed - published).abs());
            assert!(
                (computed - published).abs() <= tolerance,
                "ST[{row}][{column}] = {computed}, published {published}"
            );
        }
        let published = PUBLISHED_PR_0P25[row];
        let computed = transition.partial_response[row];
        let tolerance = half_unit_seventh_digit(published) + gamma_10 * largest_pr;
        worst_pr = worst_pr.max((computed - published).abs());
        assert!((computed - published).abs() <= tolerance, "PR[{row}] = {computed}, published {published}");
    }
    println!("largest |computed - published|: ST {worst_st:.2e}, PR {worst_pr:.2e}");

    // Independent Taylor series.
    let (a, b) = QuarterCar::GOLDEN.state_space();
    let dt = 0.25 / speed;
    let mut term = nalgebra::Matrix4::<f64>::identity();
    let mut st = nalgebra::Matrix4::<f64>::identity();
    let mut integral = nalgebra::Matrix4::<f64>::identity() * dt; // sum A^k dt^(k+1)/(k+1)!
    for k in 1..40 {
        term = term * a * (dt / k as f64); // A^k dt^k / k!
        st += term;
        integral += term * (dt / (k as f64 + 1.0));
    }
    let pr = integral * b;
    let scale = st.abs().max().max(pr.abs().max());
    for row in 0..4 {
        for column in 0..4 {
            let difference = (st[(row, column)] - transition.state_transition[row][column]).abs();
            assert!(difference < 1e-12 * scale, "Taylor ST[{row}][{column}]: {difference}");
        }
        let difference = (pr[row] - transition.partial_response[row]).abs();
        assert!(difference < 1e-12 * scale, "Taylor PR[{row}]: {difference}");
    }
}

/// Closed-form steady-state transfer function (Zs - Zu) / Y of the quarter car per unit sprung
/// mass at angular frequency omega (rad/s), from
/// s^2 Zs + (c s + k2)(Zs - Zu) = 0 and mu s^2 Zu - (c s + k2)(Zs - Zu) + k1 (Zu - Y) = 0:
/// (Zs - Zu) / Y = -s^2 k1 / [(mu s^2 + k1)(s^2 + c s + k2) + (c s + k2) s^2], s = i omega.
fn relative_displacement_transfer(car: &QuarterCar, omega: f64) -> Complex<f64> {
    let s = Complex::new(0.0, omega);
    let k1 = car.tyre_stiffness_per_sprung_mass;
    let k2 = car.suspension_stiffness_per_sprung_mass;
    let c = car.suspension_damping_per_sprung_mass;
    let mu = car.unsprung_mass_ratio;
    let d = s * c + k2;
    -(s * s) * k1 / ((s * s * mu + k1) * (s * s + d) + d * s * s)
}

fn sinc(u: f64) -> f64 {
    if u == 0.0 { 1.0 } else { (PI * u).sin() / (PI * u) }
}

// Source: Sayers, Gillespie and Queiroz (1986), World Bank Technical Paper 46 (the IRI
// definition: average rectified slope of the golden car at 80 km/h after a 250 mm moving
// average) and ASTM E1926; derivation below.
// Goal: the IRI of a sinusoid equals the golden car's closed-form frequency response.
// Derivation: profile y = A sin(2 pi x / lambda). The 250 mm moving average turns the slope
// into u(x) = (y(x + b) - y(x)) / b, a sinusoid of amplitude A (2 pi / lambda) sinc(b / lambda)
// (sinc(u) = sin(pi u) / (pi u), b = k dx = 0.25 m). The car's states in slope form respond
// to the slope as the displacement states respond to y, so z1 - z3 is a sinusoid of amplitude
// |H(omega)| A (2 pi / lambda) sinc(b / lambda), H = (Zs - Zu) / Y at omega = 2 pi V / lambda,
// V = 80 km/h. The mean of |R sin| is (2 / pi) R. So
// IRI = 1000 (2 / pi) |H(omega)| A (2 pi / lambda) sinc(b / lambda) sinc(dx / lambda) m/km,
// where the last factor is the fundamental gain of the zero-order hold of the slope over each
// step dx (exact discrete ST/PR).
// Parameters: A = 5 mm; lambda = 1, 2, 2.5, 5, 10, 20, 25, 50 m; dx = 0.01 m (k = 25);
// x from 0 to 320 m; segments of 100 m; the 2nd and 3rd segments (100-300 m, whole numbers of
// periods, transient decayed by exp(-100 m / 7.4 m)) are checked.
// Tolerance: relative 3e-4: the mean of |cos| sampled N = lambda / dx >= 100 times per period
// differs from 2/pi by at most 2 / (N^2 - 1) = 2.0e-4; the zero-order-hold images at
// 100 c/m +- 1/lambda pass the car with gain ~ k1 / (mu omega^2) ~ 2e-5 and amplitude ~1e-2:
// < 1e-6; the remaining transient is < 1e-5.
#[test]
fn world_bank_tp46_iri_of_sinusoid_matches_closed_form() {
    let car = QuarterCar::GOLDEN;
    let speed = 80.0 / 3.6;
    let amplitude = 0.005;
    let spacing = 0.01;
    let options = IriOptions { segment_length_m: Some(100.0), ..IriOptions::default() };
    for wavelength in [1.0, 2.0, 2.5, 5.0, 10.0, 20.0, 25.0, 50.0] {
        let samples: Vec<f64> =
            (0..=32_000).map(|i| amplitude * (2.0 * PI * i as f64 * spacing / wavelength).sin()).collect();
        let result = international_roughness_index(&samples, spacing, 0.0, &options).unwrap();
        let omega = 2.0 * PI * speed / wavelength;
        let gain = relative_displacement_transfer(&car, omega).norm();
        let expected = 1000.0
            * (2.0 / PI)
            * gain
            * amplitude
            * (2.0 * PI / wavelength)
            * sinc(0.25 / wavelength)
            * sinc(spacing / wavelength);
        assert_eq!(result.segments.len(), 4);
        for segment in &result.segments[1..3] {
            let relative = (segment.iri_m_per_km - expected) / expected;
            println!(
                "lambda {wavelength} m, segment {}-{} m: IRI {:.5} m/km, closed form {expected:.5}, relative {relative:.2e}",
                segment.start_x_m, segment.end_x_m, segment.iri_m_per_km
            );
            assert!(relative.abs() < 3e-4, "lambda {wavelength}: {relative}");
        }
    }
    // A flat profile has IRI 0.
    let flat = vec![0.0; 2000];
    let result = international_roughness_index(&flat, 0.25, 0.0, &options).unwrap();
    assert_eq!(result.iri_m_per_km, 0.0);
    assert!(result.segments.iter().all(|s| s.iri_m_per_km == 0.0));
}

// Source: design.md, "Randomness: one ChaCha stream per sample, seeded from (study seed,
// sample index), so results are bit-identical"; notes/dependencies.md (ChaCha8Rng
// seed_from_u64 then set_stream; pin rand_distr and keep golden values).
// Goal: the same seed and stream give a bit-identical profile; another stream or seed gives a
// different one; identical tracks are identical. Golden values pin the random sequence
// (rand 0.10, rand_chacha 0.10, rand_distr 0.6.0): they are regression values recorded from
// this implementation, not an independent reference.
// Tolerance: exact equality (bitwise) for reproducibility; golden values to 1e-12 relative
// (the random numbers are exact; libm's sin, cos, ln and the FFT may differ by a few ulps
// between platforms).
#[test]
fn design_seed_and_stream_reproducibility() {
    let cases = [
        (
            SynthesisMethod::SumOfSinusoids { components: 200, amplitudes: Amplitudes::GaussianWithRandomPhase },
            [2.0436390696039635e-3, 2.1609900139935427e-3],
        ),
        (
            SynthesisMethod::InverseFft { amplitudes: Amplitudes::Rayleigh },
            [-2.06824403287337e-3, -2.2108485036185506e-3],
        ),
    ];
    for (method, golden) in cases {
        let mut parameters = RoughnessParameters {
            spectrum: RoadSpectrum::source_power_law(
                SpectralAlpha::SquareCentimetresPerCyclePerMetre(0.001),
                0.05,
                2.0,
            )
            .unwrap(),
            band: FrequencyBand::new(0.02, 2.5).unwrap(),
            method,
            tracks: TrackCorrelation::Independent,
            length_m: 40.0,
            approach_length_m: 10.0,
            spacing_m: 0.1,
        };
        let first = generate_roughness(&parameters, 42, 5).unwrap();
        let again = generate_roughness(&parameters, 42, 5).unwrap();
        assert_eq!(first, again);
        let other_stream = generate_roughness(&parameters, 42, 6).unwrap();
        let other_seed = generate_roughness(&parameters, 43, 5).unwrap();
        for other in [&other_stream, &other_seed] {
            let difference = first
                .track(0)
                .unwrap()
                .iter()
                .zip(other.track(0).unwrap())
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(difference > 1e-4, "profiles should differ: {difference}");
        }
        assert_ne!(first.track(0).unwrap(), first.track(1).unwrap());
        parameters.tracks = TrackCorrelation::Identical;
        let identical = generate_roughness(&parameters, 42, 5).unwrap();
        assert_eq!(identical.track(0).unwrap(), identical.track(1).unwrap());
        // The left track does not depend on the track correlation (it is drawn first).
        assert_eq!(identical.track(0).unwrap(), first.track(0).unwrap());
        let values = [first.track(0).unwrap()[0], first.track(1).unwrap()[500]];
        println!("{method:?}: z_left(-10 m) = {:e} m, z_right(40 m) = {:e} m", values[0], values[1]);
        for (value, expected) in values.iter().zip(golden) {
            assert!((value - expected).abs() < 1e-12 * expected.abs(), "{value:e} vs golden {expected:e}");
        }
    }
}

// Source: Kamash and Robson (1978), "The application of isotropy in road surface modelling",
// J. Sound Vib. 57(1), 89-100 (coherence of parallel tracks of an isotropic surface; for
// G ~ n^-2 it is rho K1(rho), rho = 2 pi n B).
// Goal: correlated tracks have the cross-covariance sum_k gamma(n_k) P_k implied by the
// coherence model and each track keeps its variance.
// Parameters: ISO class C, w = 2, band 0.05-2.0 c/m, track spacing B = 1.8 m, sum of 400
// sinusoids with Rayleigh amplitudes, x from 0 to 100 m at 0.2 m, 300 streams.
// Tolerance: as in the ensemble-variance test, 4 standard errors of the ensemble mean of the
// per-profile mean products z_L z_R (independent realisations, CLT).
#[test]
fn kamash_robson_1978_isotropic_coherence_between_tracks() {
    let spectrum = RoadSpectrum::iso_class(IsoClass::C);
    let band = FrequencyBand::new(0.05, 2.0).unwrap();
    let model = CoherenceModel::Isotropic { track_spacing_m: 1.8, waviness: 2.0 };
    let components = 400;
    let parameters = RoughnessParameters {
        spectrum,
        band,
        method: SynthesisMethod::SumOfSinusoids { components, amplitudes: Amplitudes::Rayleigh },
        tracks: TrackCorrelation::Coherent(model),
        length_m: 100.0,
        approach_length_m: 0.0,
        spacing_m: 0.2,
    };
    let width = (2.0 - 0.05) / components as f64;
    let target_covariance: f64 = (0..components)
        .map(|k| {
            let a = 0.05 + k as f64 * width;
            let centre = a + 0.5 * width;
            model.coherence(centre) * spectrum.band_variance(a, a + width).unwrap()
        })
        .sum();
    let target_variance = band.variance_of(&spectrum).unwrap();
    let mut products = Vec::new();
    let mut right_squares = Vec::new();
    for stream in 0..300 {
        let profile = generate_roughness(&parameters, 99, stream).unwrap();
        let left = profile.track(0).unwrap();
        let right = profile.track(1).unwrap();
        products.push(left.iter().zip(right).map(|(l, r)| l * r).sum::<f64>() / left.len() as f64);
        right_squares.push(mean_square(right));
    }
    let (covariance, covariance_error) = mean_and_standard_error(&products);
    let (variance, variance_error) = mean_and_standard_error(&right_squares);
    println!(
        "coherent tracks: covariance / target = {:.4} (se {:.4}), right variance / target = {:.4} (se {:.4}), correlation target {:.4}",
        covariance / target_covariance,
        covariance_error / target_covariance,
        variance / target_variance,
        variance_error / target_variance,
        target_covariance / target_variance
    );
    assert!((covariance - target_covariance).abs() < 4.0 * covariance_error);
    assert!((variance - target_variance).abs() < 4.0 * variance_error);
    assert!(covariance_error < 0.05 * target_covariance);
}

// Source: thesis chapter 5 (spec/source-model.md section 4): half-sine joint bumps, 16 mm x
// 780 mm under the left track and 14 mm x 780 mm under the right; chapter 6: rectangular
// 20 mm x 300 mm.
// Goal: a Surface with these bumps has the right elevation and slope (linear interpolation of
// the samples), on the right tracks, and the footprint average lowers the peak as the closed
// form of a moving average of a half sine predicts.
// Parameters: flat roughness from -10 m to 10 m at dx = 0.01 m; half sines starting at 0 m;
// footprint 0.2 m.
// Tolerance: elevation at a sample: exact up to round-off (1e-12 m); slope: equal to the
// exact secant of the half sine over its 0.01 m segment up to round-off (1e-9 m/m), which
// differs from the derivative by dx^2/24 |z'''| (to 1 %); smoothed peak: the average of the
// linear interpolant differs from that of the half sine by at most dx^2/8 |z''| = 3.3e-6 m
// (tolerance 4e-6 m).
#[test]
fn source_chapter_5_joint_bumps_on_surface() {
    let flat = Profile::flat(-10.0, 10.0, 0.01, 2).unwrap();
    let left = Bump {
        start_x_m: 0.0,
        shape: BumpShape::HalfSine { height_m: 0.016, length_m: 0.78 },
        tracks: BumpTracks::Only(0),
    };
    let right = Bump {
        start_x_m: 0.0,
        shape: BumpShape::HalfSine { height_m: 0.014, length_m: 0.78 },
        tracks: BumpTracks::Only(1),
    };
    let rectangle = Bump {
        start_x_m: 5.0,
        shape: BumpShape::Rectangular { height_m: 0.02, length_m: 0.3 },
        tracks: BumpTracks::All,
    };
    let bumps = [left, right, rectangle];
    let surface = Surface::new(flat.clone(), &bumps, None).unwrap();
    assert!((surface.elevation(0, 0.39).unwrap() - 0.016).abs() < 1e-12);
    assert!((surface.elevation(1, 0.39).unwrap() - 0.014).abs() < 1e-12);
    // Slope at 0.195 m, midway between the samples at 0.19 and 0.20 m: the secant of
    // h sin(k x), k = pi / L, which is (2 h / dx) cos(k x) sin(k dx / 2); it differs from the
    // derivative h k cos(k x) by dx^2 / 24 |z'''| = 3.1e-6 m/m, checked too.
    let slope = surface.slope(0, 0.195).unwrap();
    let k = PI / 0.78;
    let secant = 2.0 * 0.016 / 0.01 * (k * 0.195).cos() * (k * 0.005).sin();
    assert!((slope - secant).abs() < 1e-9, "{slope} {secant}");
    let derivative = 0.016 * k * (k * 0.195).cos();
    let third_derivative = 0.016 * k.powi(3) * (k * 0.195).cos();
    assert!((slope - derivative).abs() < 1.01 * 0.01f64.powi(2) / 24.0 * third_derivative);
    assert!((surface.elevation(1, 5.15).unwrap() - 0.02).abs() < 1e-12);
    assert!(surface.elevation(0, 5.5).unwrap().abs() < 1e-12);
    // Footprint: the mean of h sin(pi s / L) over [L/2 - a/2, L/2 + a/2] is
    // h (2 L / (pi a)) sin(pi a / (2 L)).
    let smoothed = Surface::new(flat, &bumps, Some(TyreFootprint { contact_length_m: 0.2 })).unwrap();
    let peak = smoothed.elevation(0, 0.39).unwrap();
    let expected = 0.016 * (2.0 * 0.78 / (PI * 0.2)) * (PI * 0.2 / (2.0 * 0.78)).sin();
    assert!((peak - expected).abs() < 4e-6, "{peak} {expected}");
    assert!(matches!(surface.elevation(2, 0.0), Err(RoadError::TrackOutOfRange { track: 2, .. })));
    assert!(matches!(surface.elevation(0, 10.5), Err(RoadError::OutsideProfile { .. })));
}
