//! Verification of the signal processing and response metrics against closed forms, Parseval's
//! theorem, the ISO 2631-1 weighting table and the design codes' formulas.
#![allow(clippy::unwrap_used)]

use std::f64::consts::{PI, SQRT_2};

use hashi_core::metrics::{MajorPeriod, correlation_coefficient, dynamic_load_coefficient, envelopes, impact};
use hashi_core::signal::{
    FrequencyWeighting, JAPANESE_METER_TIME_CONSTANT_S, ThirdOctaveOptions, WelchOptions, Window, amplitude_spectrum,
    dominant_frequency_hz, overall_level_db, periodogram, root_mean_square, running_rms, third_octave_edges_hz,
    third_octave_levels, vibration_level_db, vibration_reduction_level_db, welch,
};
use hashi_core::stats::{
    DesignCode, LrfdComponent, aashto_lrfd_dynamic_load_allowance, code_impact_factor, eurocode_expansion_joint_factor,
};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

fn sine(amplitude: f64, frequency_hz: f64, sample_rate_hz: f64, samples: usize) -> Vec<f64> {
    (0..samples).map(|i| amplitude * (2.0 * PI * frequency_hz * i as f64 / sample_rate_hz).sin()).collect()
}

/// Closed form: a sine of amplitude A has RMS A/√2, VL = 20 log10(A/(√2 a0)); its amplitude
/// spectrum has A at its frequency; all its 1/3-octave energy is in the band containing it.
/// Parameters: A = 0.05 m/s², f = 10 Hz (band n = 10), fs = 400 Hz, 20 s (an integer number of
/// periods, so the sine sits on one bin). Tolerance: round-off (1e-12 relative).
#[test]
fn closed_form_sine_rms_level_spectrum_and_band_placement() {
    let signal = sine(0.05, 10.0, 400.0, 8000);
    let rms = root_mean_square(&signal);
    assert!((rms - 0.05 / SQRT_2).abs() < 1e-12);
    let level = vibration_level_db(rms);
    assert!((level - 20.0 * (0.05 / SQRT_2 / 1e-5_f64).log10()).abs() < 1e-10);
    let spectrum = amplitude_spectrum(&signal, 400.0).unwrap();
    let peak = spectrum.amplitudes.iter().copied().fold(0.0, f64::max);
    let at = spectrum.amplitudes.iter().position(|a| *a == peak).unwrap();
    assert!((spectrum.frequencies_hz[at] - 10.0).abs() < 1e-12 && (peak - 0.05).abs() < 1e-12);
    let bands = third_octave_levels(&signal, 400.0, &ThirdOctaveOptions::default()).unwrap();
    assert_eq!(bands.len(), 21);
    for band in &bands {
        if band.centre_hz == 10.0 {
            assert!((band.rms - rms).abs() < 1e-12 * rms);
            assert!((band.level_db - level).abs() < 1e-9);
        } else {
            assert!(band.rms < 1e-12 * rms, "band {} has {}", band.centre_hz, band.rms);
        }
    }
    let levels: Vec<f64> = bands.iter().filter(|b| b.rms > 0.0).map(|b| b.level_db).collect();
    assert!((overall_level_db(&levels) - level).abs() < 1e-9);
    assert!((dominant_frequency_hz(&periodogram(&signal, 400.0).unwrap()).unwrap() - 10.0).abs() < 1e-12);
    // VRL of halving the amplitude: 20 log10 2 = 6.0206 dB.
    assert!((vibration_reduction_level_db(0.5 * rms, rms) - 20.0 * 2f64.log10()).abs() < 1e-12);
}

/// Parseval: the periodogram integrates to the variance, and the 1/3-octave band mean squares
/// add up to the periodogram's mean square between the first lower and the last upper edge
/// (every bin belongs to exactly one band). Parameters: Gaussian noise, fs = 500 Hz, 60 s.
/// Tolerance: round-off of sums of 15,000 terms (1e-10 relative).
#[test]
fn parseval_band_energies_sum_to_the_total_within_the_band_edges() {
    let mut random = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let normal = Normal::new(0.0, 0.02).unwrap();
    let signal: Vec<f64> = (0..30_000).map(|_| normal.sample(&mut random)).collect();
    let spectrum = periodogram(&signal, 500.0).unwrap();
    let mean = signal.iter().sum::<f64>() / signal.len() as f64;
    let variance = signal.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / signal.len() as f64;
    let total: f64 = spectrum.density.iter().sum::<f64>() * spectrum.resolution_hz;
    assert!((total - variance).abs() < 1e-10 * variance, "{total} vs {variance}");
    let bands = third_octave_levels(&signal, 500.0, &ThirdOctaveOptions::default()).unwrap();
    let band_sum: f64 = bands.iter().map(|b| b.rms * b.rms).sum();
    let (low, _) = third_octave_edges_hz(0);
    let (_, high) = third_octave_edges_hz(20);
    let in_edges: f64 = spectrum
        .frequencies_hz
        .iter()
        .zip(&spectrum.density)
        .filter(|(f, _)| **f >= low && **f < high)
        .map(|(_, d)| d * spectrum.resolution_hz)
        .sum();
    assert!((band_sum - in_edges).abs() < 1e-10 * in_edges);
}

/// Welch (1967): the PSD of white noise of variance σ² sampled at fs is flat at 2σ²/fs.
/// Parameters: σ = 1, fs = 200 Hz, 2^17 samples, Hann segments of 1024 with 50 % overlap
/// (255 segments). Tolerance: the mean over the 511 inner bins has a relative standard error
/// below 1/√(255 × 511 / 2) ≈ 0.4 % (adjacent Hann bins are correlated, hence the factor 2);
/// 4 standard errors: 1.6 %. Each 64-bin group: 4 / √(255 × 64 / 2) = 4.5 %.
#[test]
fn welch_1967_white_noise_is_flat_at_the_right_level() {
    let mut random = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let normal = Normal::new(0.0, 1.0).unwrap();
    let signal: Vec<f64> = (0..(1 << 17)).map(|_| normal.sample(&mut random)).collect();
    let options = WelchOptions { segment_length: 1024, overlap: 0.5, window: Window::Hann };
    let estimate = welch(&signal, 200.0, &options).unwrap();
    assert_eq!(estimate.segments, 255);
    let expected = 2.0 / 200.0;
    let inner = &estimate.density[1..512];
    let mean = inner.iter().sum::<f64>() / inner.len() as f64;
    assert!((mean / expected - 1.0).abs() < 0.016, "mean level {mean} vs {expected}");
    for group in inner.chunks(64).filter(|g| g.len() == 64) {
        let group_mean = group.iter().sum::<f64>() / 64.0;
        assert!((group_mean / expected - 1.0).abs() < 0.045, "group level {group_mean}");
    }
}

/// ISO 2631-1:1997 Table 3: the Wk and Wd weighting factors (× 1000, 3 significant digits) at
/// the 1/3-octave centres 0.5–80 Hz (tests/data/iso2631-1-table-3.json), against the Annex A
/// transfer functions evaluated at the table's nominal frequencies (2.5 Hz, not 10^0.4 =
/// 2.512 Hz: the table was computed at the nominal values, which matters where Wk is steep).
/// Tolerance: one unit of the table's last (third significant) digit: the table truncates in
/// places rather than rounding (16 Hz: 768.7 is printed 768; 1.25 Hz: 484.55 is printed 484).
/// One entry is skipped: Wd at 10 Hz is printed 212, which breaks the table's own 1/f trend
/// (253 → 212 → 161, where each 1/3 octave should scale by 10^−0.1 = 0.794, giving 201–202);
/// the transfer function gives 201.7, and we treat the printed value as a misprint.
#[test]
fn iso_2631_1_table_3_weighting_factors() {
    let table: serde_json::Value = serde_json::from_str(include_str!("data/iso2631-1-table-3.json")).unwrap();
    let nominal = table["nominal_hz"].as_array().unwrap();
    for (weighting, key) in [(FrequencyWeighting::Wk, "wk_x1000"), (FrequencyWeighting::Wd, "wd_x1000")] {
        let values = table[key].as_array().unwrap();
        for (frequency, value) in nominal.iter().zip(values) {
            let frequency = frequency.as_f64().unwrap();
            if weighting == FrequencyWeighting::Wd && frequency == 10.0 {
                assert!((weighting.gain(10.0) - 0.2017).abs() < 1e-4);
                continue;
            }
            let tabulated = value.as_f64().unwrap() / 1000.0;
            let computed = weighting.gain(frequency);
            let digit = 10f64.powf(tabulated.log10().floor() - 2.0);
            let tolerance = digit;
            assert!(
                (computed - tabulated).abs() <= tolerance,
                "{weighting:?} at {frequency:.3} Hz: {computed:.5} vs {tabulated}"
            );
        }
    }
}

/// Exponential averaging: for a step of height x from rest, m_n = x² (1 − α^(n+1)) exactly;
/// for a long sine the running RMS settles at A/√2 with a ripple of relative size
/// 1 / (2 √(1 + (4π f τ)²)) ≈ 0.6 % at f = 10 Hz, τ = 0.63 s (tolerance 1 %).
#[test]
fn running_rms_step_response_and_steady_sine() {
    let step = vec![2.0; 300];
    let rms = running_rms(&step, 100.0, JAPANESE_METER_TIME_CONSTANT_S).unwrap();
    let alpha = (-1.0_f64 / (100.0 * 0.63)).exp();
    for (n, value) in rms.iter().enumerate() {
        let exact = 2.0 * (1.0 - alpha.powi(n as i32 + 1)).sqrt();
        assert!((value - exact).abs() < 1e-12);
    }
    let signal = sine(1.0, 10.0, 1000.0, 20_000);
    let rms = running_rms(&signal, 1000.0, 0.63).unwrap();
    for value in &rms[10_000..] {
        assert!((value * SQRT_2 - 1.0).abs() < 0.01, "{value}");
    }
}

/// Kim (2003), Fig. 4-1: DIF on a synthetic response with known answers. Static response: a
/// half sine of amplitude A = 10 mm over 4 s (a vehicle crossing); dynamic = static +
/// B cos(2π (t − 2 s)/T), B = 1.5 mm, T = 0.4 s (the bridge's major period), whose crest is at
/// the static maximum. Then ΔY = B over the window [1.8, 2.2] s, DIF = 1 + B/A = 1.15 and the
/// impact factor is B/A = 0.15. Tolerance: round-off (1e-12).
#[test]
fn kim2003_fig_4_1_dif_and_impact_factor_with_aligned_crest() {
    let fs = 1000.0;
    let times: Vec<f64> = (0..=4000).map(|i| i as f64 / fs).collect();
    let static_response: Vec<f64> = times.iter().map(|t| -0.010 * (PI * t / 4.0).sin()).collect();
    let dynamic: Vec<f64> =
        times.iter().zip(&static_response).map(|(t, s)| s - 0.0015 * (2.0 * PI * (t - 2.0) / 0.4).cos()).collect();
    for period in [MajorPeriod::Given(0.4), MajorPeriod::Dominant] {
        let metrics = impact(&dynamic, &static_response, fs, period).unwrap();
        assert!((metrics.static_extreme + 0.010).abs() < 1e-15);
        assert!((metrics.static_time_s - 2.0).abs() < 1e-12);
        assert!((metrics.increment - 0.0015).abs() < 1e-12, "{metrics:?}");
        assert!((metrics.dynamic_increment_factor - 1.15).abs() < 1e-9);
        assert!((metrics.impact_factor - 0.15).abs() < 1e-9);
    }
}

/// The same signals with a 9 mm spike at the single sample t = 0.5 s, far outside the
/// major-period window: the impact factor sees it (the dynamic maximum is not at the static
/// maximum), DIF does not. At t = 0.5 s the static value is −10 sin(π/8) mm = −3.827 mm and
/// the oscillation is at a zero crossing, so the dynamic maximum is −12.827 mm and the impact
/// factor 0.2827.
#[test]
fn dynamic_maximum_away_from_the_static_maximum() {
    let fs = 1000.0;
    let times: Vec<f64> = (0..=4000).map(|i| i as f64 / fs).collect();
    let static_response: Vec<f64> = times.iter().map(|t| -0.010 * (PI * t / 4.0).sin()).collect();
    let dynamic: Vec<f64> = times
        .iter()
        .zip(&static_response)
        .map(|(t, s)| {
            let burst = if (t - 0.5).abs() < 0.5 / fs { -0.009 } else { 0.0 };
            s - 0.0015 * (2.0 * PI * (t - 2.0) / 0.4).cos() + burst
        })
        .collect();
    let metrics = impact(&dynamic, &static_response, fs, MajorPeriod::Given(0.4)).unwrap();
    assert!((metrics.dynamic_time_s - 0.5).abs() < 1e-12, "{metrics:?}");
    let expected_dynamic = -0.010 * (PI / 8.0).sin() - 0.009;
    assert!((metrics.dynamic_extreme - expected_dynamic).abs() < 1e-12, "{metrics:?}");
    assert!((metrics.impact_factor - (expected_dynamic / -0.010 - 1.0)).abs() < 1e-9);
    assert!((metrics.dynamic_increment_factor - 1.15).abs() < 1e-9);
}

/// Kim (2003), eq. 3.1: DLC of P = W + a sin(ω t) over whole periods is a / (√2 W).
#[test]
fn kim2003_eq_3_1_dynamic_load_coefficient_of_a_sinusoidal_wheel_load() {
    let loads: Vec<f64> = sine(6000.0, 3.0, 100.0, 1000).iter().map(|d| 40_000.0 + d).collect();
    let dlc = dynamic_load_coefficient(&loads, 40_000.0).unwrap();
    assert!((dlc - 6000.0 / (SQRT_2 * 40_000.0)).abs() < 1e-12);
    assert!(dynamic_load_coefficient(&loads, -1.0).is_err());
}

#[test]
fn correlation_and_envelopes() {
    let x = [1.0, 2.0, 4.0, 7.0];
    let y: Vec<f64> = x.iter().map(|v| 2.0 * v + 1.0).collect();
    assert!((correlation_coefficient(&x, &y).unwrap() - 1.0).abs() < 1e-15);
    let z: Vec<f64> = x.iter().map(|v| -v).collect();
    assert!((correlation_coefficient(&x, &z).unwrap() + 1.0).abs() < 1e-15);
    let moment = [0.0, 5.0, 3.0, -2.0];
    let reaction = [1.0, 2.0, 9.0, 4.0];
    let result = envelopes(&[&moment, &reaction]).unwrap();
    assert_eq!(result[0].maximum.index, 1);
    assert_eq!(result[0].maximum.concurrent, vec![5.0, 2.0]);
    assert_eq!(result[0].minimum.concurrent, vec![-2.0, 4.0]);
    assert_eq!(result[1].maximum.concurrent, vec![3.0, 9.0]);
}

/// Kim (2003), Table 4-6, for the deck-panel span L = 2.65 m: AASHTO 50/(L/0.3048 + 125) =
/// 0.374 capped at 0.3; DIN 1072 0.4 − 0.008 L = 0.3788; JSHB 20/(50 + L) = 0.37987; OHBDC 0.4.
/// The source's rounded AASHTO form 50/(3.3 L + 125) gives 0.3738 before the cap. Also AASHTO
/// for the 40.4 m girder (uncapped 0.1942), LRFD allowances and the EN 1991-2 joint factor.
#[test]
fn kim2003_table_4_6_code_impact_factors_for_the_deck_span() {
    assert_eq!(code_impact_factor(DesignCode::AashtoStandard, 2.65), 0.3);
    assert!((code_impact_factor(DesignCode::Din1072, 2.65) - 0.3788).abs() < 1e-12);
    assert!((code_impact_factor(DesignCode::Jshb, 2.65) - 20.0 / 52.65).abs() < 1e-15);
    assert_eq!(code_impact_factor(DesignCode::Ohbdc, 2.65), 0.4);
    let girder = code_impact_factor(DesignCode::AashtoStandard, 40.4);
    assert!((girder - 50.0 / (40.4 / 0.3048 + 125.0)).abs() < 1e-15 && girder < 0.3);
    assert!((girder - 50.0 / (3.3 * 40.4 + 125.0)).abs() / girder < 3e-3);
    assert_eq!(aashto_lrfd_dynamic_load_allowance(LrfdComponent::Other), 0.33);
    assert_eq!(aashto_lrfd_dynamic_load_allowance(LrfdComponent::DeckJoints), 0.75);
    assert!((eurocode_expansion_joint_factor(0.0) - 1.3).abs() < 1e-15);
    assert!((eurocode_expansion_joint_factor(6.0) - 1.0).abs() < 1e-12);
    assert_eq!(eurocode_expansion_joint_factor(10.0), 1.0);
}
