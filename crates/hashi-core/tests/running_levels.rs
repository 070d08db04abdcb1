//! Verification of the running vibration levels (exponential VL and its maximum, the ISO 2631-1
//! linear running RMS and MTVV, the time-domain Wk/Wd filters, level windows) against the
//! closed forms of `hashi_core::analytical::levels` and ISO 2631-1 Table 3.
#![allow(clippy::unwrap_used)]

use std::f64::consts::PI;

use hashi_core::analytical::levels::{
    exponential_mean_square_sine, exponential_mean_square_sine_max, exponential_mean_square_sine_max_discrete,
    linear_burst_mtvv, linear_mean_square_sine, linear_mean_square_sine_max,
};
use hashi_core::signal::{
    FrequencyWeighting, LevelError, LevelOptions, LevelWindow, SignalError, WeightingFilter, mtvv, running_levels,
    running_linear_rms, running_rms, weight_signal,
};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

fn sine(amplitude: f64, frequency_hz: f64, sample_rate_hz: f64, samples: usize) -> Vec<f64> {
    (0..samples).map(|i| amplitude * (2.0 * PI * frequency_hz * i as f64 / sample_rate_hz).sin()).collect()
}

/// 10 log10 of a ratio of mean squares (dB).
fn db(ratio: f64) -> f64 {
    10.0 * ratio.log10()
}

/// Largest |dB difference| between the discrete linear running mean square of a sine and the
/// closed form, over the history from t = 0.25 s (the switch-on ramp included: there
/// m ∝ t³ and the midpoint rule's relative error is ≈ (Δt/t)²/4, so a fixed start time, not a
/// fixed sample count, keeps the error second order in Δt).
fn linear_history_error_db(amplitude: f64, frequency_hz: f64, sample_rate_hz: f64, integration_s: f64) -> f64 {
    let signal = sine(amplitude, frequency_hz, sample_rate_hz, (12.0 * sample_rate_hz) as usize);
    let rms = running_linear_rms(&signal, sample_rate_hz, integration_s).unwrap();
    // The N-sample sum ending at sample n is the midpoint rule of the integral up to
    // t = (n + 1/2) Δt (each sample stands for the interval of width Δt centred on it).
    rms.iter()
        .enumerate()
        .skip((0.25 * sample_rate_hz) as usize)
        .map(|(n, value)| {
            let t = (n as f64 + 0.5) / sample_rate_hz;
            db(value * value / linear_mean_square_sine(amplitude, frequency_hz, integration_s, t)).abs()
        })
        .fold(0.0, f64::max)
}

/// ISO 2631-1:1997 §6.3.1 (running r.m.s., linear integration, τ_I = 1 s) against its
/// exact integral for a sine (`analytical::levels::linear_mean_square_sine`, derived there).
/// Goal: the discrete running RMS and its maximum (the MTVV) reproduce the closed form,
/// including the switch-on convention (integral over [0, t] divided by the full τ_I).
/// Parameters: A = 0.2 m/s², f = 0.7 Hz (ωτ_I = 4.40, so the ripple is large: the maximum is
/// 0.85 dB above the RMS) and 3 Hz, fs = 200 Hz and 100 Hz, 12 s.
/// Tolerances: the issue's bar, 0.1 dB, on the MTVV; the history is the midpoint rule of the
/// integral, whose relative error is ≈ (Δt/t)²/4 ≤ 1e-4 on the switch-on ramp (t ≥ 0.25 s) and
/// of order (ωΔt)²/6 after it, so 0.01 dB is generous; and halving Δt must divide the history
/// error by about 4 (second order: ratio in [3, 5]).
#[test]
fn iso_2631_1_eq_2_linear_running_rms_of_a_sine_matches_the_window_integral() {
    let (amplitude, fs) = (0.2, 200.0);
    for frequency in [0.7, 3.0] {
        let signal = sine(amplitude, frequency, fs, 2400);
        let measured = mtvv(&signal, fs, 1.0).unwrap();
        let exact = linear_mean_square_sine_max(amplitude, frequency, 1.0).sqrt();
        let error_db = 20.0 * (measured / exact).log10();
        eprintln!("MTVV of a {frequency} Hz sine: {measured:.6} vs {exact:.6} m/s², {error_db:.2e} dB");
        assert!(error_db.abs() < 0.1);
        let history_db = linear_history_error_db(amplitude, frequency, fs, 1.0);
        eprintln!("history at {frequency} Hz, fs = 200 Hz: max error {history_db:.2e} dB");
        assert!(history_db < 0.01);
    }
    let coarse = linear_history_error_db(amplitude, 0.7, 100.0, 1.0);
    let fine = linear_history_error_db(amplitude, 0.7, 200.0, 1.0);
    eprintln!(
        "history error 0.7 Hz: fs = 100 Hz {coarse:.3e} dB, fs = 200 Hz {fine:.3e} dB, ratio {:.2}",
        coarse / fine
    );
    assert!((3.0..5.0).contains(&(coarse / fine)));
}

/// JIS C 1510 level meters (exponential averaging, τ = 0.63 s) on a steady sine, against the
/// exact steady-state maximum of τ m' + m = x² derived in `analytical::levels`:
/// max m = A²/2 (1 + 1/√(1 + (2ωτ)²)). Goal: `vl_max_db` within the issue's 0.1 dB of the
/// continuous closed form, and the discrete recursion's own closed form (ripple
/// 1/√(1 + (sin ωΔt / sinh(Δt/2τ))²)) reproduced up to the sampling of the ripple's crest,
/// which shows that the difference from the continuous form is the O(Δt²) discretisation the
/// derivation predicts. Parameters: A = 0.05 m/s², f = 0.2, 0.5,
/// 2 and 10 Hz, fs = 200 Hz, 40 s, maximum over the window [20, 40] s (e^{−20/0.63} ≈ 1e-14 of
/// the switch-on transient is left).
/// Tolerances: 0.1 dB (the bar; the measured error is far below it). Against the discrete
/// form, the only difference left is where the samples fall on the ripple (of frequency 2f,
/// relative amplitude r): consecutive samples are 2ωΔt apart in its phase, so the sampled
/// crest is at most ωΔt from the true one, i.e. below it by at most a relative
/// r (1 − cos ωΔt)/(1 + r cos ωΔt): the bound is 4.35 r (1 − cos ωΔt)/(1 + r) + 1e-9 dB
/// (4.35 > 10/ln 10 = 4.343 also covers the denominators' ratio, ≤ 1 + r(1 − cos ωΔt)). It is
/// a worst case, nearly reached at 2 Hz, where the samples straddle the crest.
#[test]
fn jis_c_1510_exponential_level_of_a_steady_sine_peaks_at_the_closed_form() {
    let (amplitude, fs, tau) = (0.05, 200.0, 0.63);
    let options = LevelOptions { window: LevelWindow::Between { from_s: 20.0, to_s: 40.0 }, ..LevelOptions::default() };
    for frequency in [0.2, 0.5, 2.0, 10.0] {
        let signal = sine(amplitude, frequency, fs, 8001);
        let levels = running_levels(&signal, fs, &options).unwrap();
        let a0_squared = 1e-10;
        let continuous = db(exponential_mean_square_sine_max(amplitude, frequency, tau) / a0_squared);
        let discrete = db(exponential_mean_square_sine_max_discrete(amplitude, frequency, tau, fs) / a0_squared);
        eprintln!(
            "{frequency} Hz: VLmax {:.5} dB, continuous {continuous:.5} (error {:.2e}), discrete {discrete:.5} \
             (error {:.2e}); VL {:.5} dB",
            levels.vl_max_db,
            levels.vl_max_db - continuous,
            levels.vl_max_db - discrete,
            levels.vl_db
        );
        assert!((levels.vl_max_db - continuous).abs() < 0.1);
        let ripple = 2.0 * exponential_mean_square_sine_max_discrete(1.0, frequency, tau, fs) - 1.0;
        let phase = 2.0 * PI * frequency / fs;
        let bound = 4.35 * ripple * (1.0 - phase.cos()) / (1.0 + ripple) + 1e-9;
        assert!(levels.vl_max_db <= discrete + 1e-9 && discrete - levels.vl_max_db < bound, "bound {bound:.2e}");
        assert!(levels.vl_max_db >= levels.vl_db);
    }
}

/// Exponential averaging of a sine switched on at t = 0 (the transient closed form of
/// `analytical::levels::exponential_mean_square_sine`), at two sample rates. Goal: the whole
/// history, not only the crest, follows τ m' + m = x² from rest, with an error that falls as
/// the step shrinks. Parameters: A = 1 m/s², f = 1 Hz, τ = 0.63 s, fs = 100 and 400 Hz, 5 s.
/// The recursion m_n = α m_{n−1} + (1 − α) x_n² weights x_n at the end of its step; it is the
/// continuous average at t_n + Δt/2 (a half-step lead), so the comparison is made there.
/// Tolerance: the remaining error is O(Δt²) relative to A²: 1e-3 A² at fs = 100 Hz, and at
/// least 10× smaller at fs = 400 Hz (16× expected).
#[test]
fn exponential_history_from_rest_follows_the_transient_closed_form() {
    let (amplitude, frequency, tau) = (1.0, 1.0, 0.63);
    let error_at = |fs: f64| {
        let signal = sine(amplitude, frequency, fs, (5.0 * fs) as usize);
        let rms = running_rms(&signal, fs, tau).unwrap();
        rms.iter()
            .enumerate()
            .map(|(n, a)| {
                let t = (n as f64 + 0.5) / fs;
                (a * a - exponential_mean_square_sine(amplitude, frequency, tau, t)).abs()
            })
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (error_at(100.0), error_at(400.0));
    eprintln!(
        "exponential history error: fs = 100 Hz {coarse:.3e}, fs = 400 Hz {fine:.3e} (m/s²)², ratio {:.1}",
        coarse / fine
    );
    assert!(coarse < 1e-3 * amplitude * amplitude);
    assert!(coarse / fine > 10.0);
}

/// A sine burst shorter than the time constant (JIS C 1510 meters read bursts below their
/// steady value; the closed form is in `analytical::levels`): x = A sin(2π f t) on [0, T],
/// zero after. Exponential: on [0, T] m(t) follows the transient closed form, whose envelope
/// rises as A²/2 (1 − e^{−t/τ}); after T it decays as m(T) e^{−(t−T)/τ}. Linear (τ_I = 1 s):
/// T holds whole half periods, so MTVV = A √(T/(2τ_I)) exactly, reached once the window holds
/// the whole burst. Parameters: A = 0.1 m/s², f = 20 Hz, T = 0.2 s (4 cycles), τ = 0.63 s,
/// fs = 1000 Hz, 3 s record.
/// Tolerances: VL_max against the maximum of the closed form over the burst: 0.1 dB (the bar),
/// measured far below; against the envelope A²/2 (1 − e^{−T/τ}): the ripple's relative size
/// 1/√(1 + (2ωτ)²) = 0.6 % (0.03 dB); decay: 1e-3 dB (the recursion's decay α^n is exactly
/// e^{−nΔt/τ}); MTVV: 1e-9 (the 200-sample sum of sin² over whole cycles is exactly 100 A²).
#[test]
fn jis_c_1510_sine_burst_shorter_than_the_time_constant() {
    let (amplitude, frequency, duration, tau, fs) = (0.1, 20.0, 0.2, 0.63, 1000.0);
    let burst_samples = (duration * fs) as usize;
    let mut signal = sine(amplitude, frequency, fs, 3000);
    signal[burst_samples..].iter_mut().for_each(|x| *x = 0.0);
    let levels = running_levels(&signal, fs, &LevelOptions::default()).unwrap();
    let closed_max = (0..=20_000)
        .map(|i| exponential_mean_square_sine(amplitude, frequency, tau, duration * i as f64 / 20_000.0))
        .fold(0.0, f64::max);
    let envelope = 0.5 * amplitude * amplitude * (1.0 - (-duration / tau).exp());
    let measured = levels.exponential_max * levels.exponential_max;
    eprintln!(
        "burst: VLmax {:.4} dB at {:.3} s; closed-form max {:.2e} dB off, envelope {:.2e} dB off",
        levels.vl_max_db,
        levels.time_of_max_s,
        db(measured / closed_max),
        db(measured / envelope)
    );
    assert!(db(measured / closed_max).abs() < 0.1);
    assert!(db(measured / envelope).abs() < 0.03);
    assert!(levels.time_of_max_s > duration - 0.025 && levels.time_of_max_s <= duration);
    let rms = running_rms(&signal, fs, tau).unwrap();
    let m_end = rms[burst_samples - 1].powi(2);
    let m_later = rms[burst_samples - 1 + 1000].powi(2);
    assert!(db(m_later / (m_end * (-1.0_f64 / tau).exp())).abs() < 1e-3);
    let exact_mtvv = linear_burst_mtvv(amplitude, duration, 1.0);
    eprintln!("burst MTVV {:.9} vs {exact_mtvv:.9} m/s² at {:.3} s", levels.mtvv, levels.time_of_mtvv_s);
    assert!((levels.mtvv - exact_mtvv).abs() < 1e-9 * exact_mtvv);
    assert!(levels.time_of_mtvv_s >= duration - 2.0 / fs && levels.time_of_mtvv_s <= 1.0);
    assert!(levels.vl_max_db >= levels.vl_db && levels.mtvv >= levels.rms);
}

/// Invariants of a meter's maxima (no external source: they follow from the definitions).
/// The maximum of the linear running mean square is at least the window's mean square when the
/// window spans a whole number of integration times (the tiles' means average to the window's
/// mean); on long stationary records the exponential maximum exceeds the RMS by the averager's
/// fluctuation. Parameters: five signals from a fixed seed (ChaCha8, 2026), fs = 400 Hz, 20 s:
/// white Gaussian noise (σ = 0.01, 0.1 m/s²), a random three-sine mixture, noise with a 0.5 s
/// burst at a random time, and noise under the Wk weighting; windows: whole record and
/// [2, 18] s (16 integration times). Tolerance: none (inequalities), beyond 1e-12 relative for
/// the tile-average identity's round-off.
#[test]
fn maxima_are_never_below_the_window_rms_on_random_signals() {
    let fs = 400.0;
    let n = 8000;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2026);
    let unit = Normal::new(0.0, 1.0).unwrap();
    let noise = |sigma: f64, rng: &mut rand_chacha::ChaCha8Rng| -> Vec<f64> {
        (0..n).map(|_| sigma * unit.sample(rng)).collect()
    };
    let mut signals = vec![
        (noise(0.01, &mut rng), FrequencyWeighting::None),
        (noise(0.1, &mut rng), FrequencyWeighting::None),
        (noise(0.05, &mut rng), FrequencyWeighting::Wk),
    ];
    let uniform = rand_distr::Uniform::new(0.0, 1.0).unwrap();
    let mixture: Vec<f64> = {
        let parts: Vec<(f64, f64, f64)> = (0..3)
            .map(|_| {
                (
                    0.1 * uniform.sample(&mut rng),
                    0.5 + 30.0 * uniform.sample(&mut rng),
                    2.0 * PI * uniform.sample(&mut rng),
                )
            })
            .collect();
        (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                parts.iter().map(|(a, f, phase)| a * (2.0 * PI * f * t + phase).sin()).sum()
            })
            .collect()
    };
    signals.push((mixture, FrequencyWeighting::Wd));
    let mut bursty = noise(0.01, &mut rng);
    let start = (2000.0 + 4000.0 * uniform.sample(&mut rng)) as usize;
    for (i, x) in bursty[start..start + 200].iter_mut().enumerate() {
        *x += 0.5 * (2.0 * PI * 8.0 * i as f64 / fs).sin();
    }
    signals.push((bursty, FrequencyWeighting::Wk));
    for (k, (signal, weighting)) in signals.iter().enumerate() {
        for window in [LevelWindow::Whole, LevelWindow::Between { from_s: 2.0, to_s: 18.0 - 1.0 / fs }] {
            let options = LevelOptions { weighting: *weighting, window, ..LevelOptions::default() };
            let levels = running_levels(signal, fs, &options).unwrap();
            eprintln!(
                "signal {k} {window:?}: VLmax − VL = {:.3} dB, MTVV/RMS = {:.3}",
                levels.vl_max_db - levels.vl_db,
                levels.mtvv / levels.rms
            );
            assert!(levels.vl_max_db >= levels.vl_db);
            assert!(levels.mtvv >= levels.rms * (1.0 - 1e-12));
        }
    }
}

/// Steady-state gain of a filtered sine: RMS over the last 100 s (a whole number of periods for
/// frequencies with two decimals) of a record that has settled for 20 s, over A/√2.
fn measured_gain(filter: &WeightingFilter, frequency_hz: f64, sample_rate_hz: f64) -> f64 {
    let settle = (20.0 * sample_rate_hz) as usize;
    let measure = (100.0 * sample_rate_hz) as usize;
    let out = filter.apply(&sine(1.0, frequency_hz, sample_rate_hz, settle + measure));
    let mean_square = out[settle..].iter().map(|y| y * y).sum::<f64>() / measure as f64;
    (2.0 * mean_square).sqrt()
}

/// ISO 2631-1:1997 Annex A (the H(p) of `signal::weighting`), realised by the bilinear
/// transform with per-section pre-warping (`signal::filter`). Goal: the time-domain Wk, Wd and
/// JIS vertical filters' steady-state gains on sines equal (a) their own digital response |H(e^{jωΔt})|
/// from the coefficients, and (b) the analogue |H(j2πf)| (`FrequencyWeighting::gain`) up to
/// the bilinear warping. Parameters: unit sines at 0.5, 1, 2, 4, 8, 16, 31.5 and 80 Hz,
/// fs = 1000 Hz (the engine's default 1 ms step).
/// Tolerances: (a) 1e-6 relative: 100 s of whole periods make the RMS of the sampled sine
/// exact and e^{−20 s/0.56 s} of the 0.4 Hz high pass's transient is left; (b) the warping: a
/// section pre-warped at f_w responds at f as the analogue one at f_w tan(πf/fs)/tan(πf_w/fs),
/// a relative frequency error ≈ (π/fs)²(f² − f_w²)/3, which the sections' log-log slopes (at
/// most 2 in magnitude; at 80 Hz the transition's −1 and the low pass's −0.6, with warping
/// errors of opposite signs) turn into a gain error; the bound used is 1e-4 + (π f/fs)²/2
/// (3.2 % at 80 Hz, 0.5 % at 31.5 Hz), against a measured 1.4 % at 80 Hz and 0.27 % at 31.5 Hz.
#[test]
fn iso_2631_1_annex_a_time_domain_filters_match_the_analytic_gain() {
    let fs = 1000.0;
    for weighting in [FrequencyWeighting::Wk, FrequencyWeighting::Wd, FrequencyWeighting::JisVertical] {
        let filter = WeightingFilter::new(weighting, fs).unwrap();
        for frequency in [0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 80.0] {
            let measured = measured_gain(&filter, frequency, fs);
            let digital = filter.digital_gain(frequency);
            let analogue = weighting.gain(frequency);
            let bound = 1e-4 + 0.5 * (PI * frequency / fs).powi(2);
            eprintln!(
                "{weighting:?} {frequency:>5} Hz: measured {measured:.6}, digital {digital:.6}, analogue {analogue:.6}, \
                 warping {:+.3e} (bound {bound:.2e})",
                measured / analogue - 1.0
            );
            assert!((measured / digital - 1.0).abs() < 1e-6);
            assert!((measured / analogue - 1.0).abs() < bound);
        }
    }
}

/// ISO 2631-1:1997 Table 3 (Wk and Wd factors ×1000 at the nominal 1/3-octave frequencies
/// 0.5–80 Hz, `tests/data/iso2631-1-table-3.json`), against the time-domain filters' measured
/// steady-state gains on sines. Goal: the filter a running level uses reproduces the standard's
/// table, not only its formula. Parameters: unit sines at each nominal frequency, fs = 4000 Hz,
/// where the warping bound (π f/fs)² is at most 0.04 % (80 Hz).
/// Tolerance: one unit of the table's third significant digit (the table truncates in places:
/// see `tests/signal.rs`), plus the warping bound; Wd at 10 Hz is skipped as the misprint
/// documented there (212 printed, 201.7 from the transfer function).
#[test]
fn iso_2631_1_table_3_factors_from_the_time_domain_filters() {
    let fs = 4000.0;
    let table: serde_json::Value = serde_json::from_str(include_str!("data/iso2631-1-table-3.json")).unwrap();
    let nominal = table["nominal_hz"].as_array().unwrap();
    for (weighting, key) in [(FrequencyWeighting::Wk, "wk_x1000"), (FrequencyWeighting::Wd, "wd_x1000")] {
        let filter = WeightingFilter::new(weighting, fs).unwrap();
        for (frequency, value) in nominal.iter().zip(table[key].as_array().unwrap()) {
            let frequency = frequency.as_f64().unwrap();
            if weighting == FrequencyWeighting::Wd && frequency == 10.0 {
                continue;
            }
            let tabulated = value.as_f64().unwrap() / 1000.0;
            let measured = measured_gain(&filter, frequency, fs);
            let digit = 10f64.powf(tabulated.log10().floor() - 2.0);
            let tolerance = digit + tabulated * (PI * frequency / fs).powi(2);
            assert!(
                (measured - tabulated).abs() <= tolerance,
                "{weighting:?} at {frequency} Hz: {measured:.5} vs {tabulated}"
            );
        }
    }
}

/// JIS C 1510:1995, vertical characteristic: reference responses at the octave centres
/// (`tests/data/jis-c-1510-vertical-octaves.json`, whole dB; its `source` says where they come
/// from), against Hashi's fitted realisation ([`FrequencyWeighting::JisVertical`]).
///
/// ```text
///   dB   0 |          ______
///          |      _.-'      '-._          -3 dB/octave below 4 Hz, flat 4-8 Hz,
///      -10 |  _.-'              '-._      -6 dB/octave above 8 Hz (the 1976 broken line),
///          |-'                      '-._  smoothed since 1995
///      -20 +---+-----+-----+-----+-----+--
///          1   4     8    16    31.5  63  Hz
/// ```
///
/// Goal: the weighting a JIS level uses meets the standard's values (a calibration: the filter's
/// parameters were fitted to these seven values, so this checks that the shipped parameters are
/// the fitted ones and that the causal filter realises them), and it has no ripple between the
/// table points (the broken-line asymptotes at every nominal 1/3-octave centre, 1-80 Hz).
/// Parameters: unit sines at each octave centre, fs = 4000 Hz (warping below 0.03 %).
/// Tolerances: 0.5 dB at the table points (the table is rounded to whole dB; the fit's largest
/// departure is 0.27 dB at 31.5 Hz); 1.05 dB from the asymptotes (the table itself is 1 dB off
/// them at the 8 Hz corner; 80 Hz is 0.94 dB low through the 100 Hz band limit).
#[test]
fn jis_c_1510_vertical_characteristic_meets_the_octave_reference_responses() {
    let fs = 4000.0;
    let table: serde_json::Value = serde_json::from_str(include_str!("data/jis-c-1510-vertical-octaves.json")).unwrap();
    let weighting = FrequencyWeighting::JisVertical;
    let filter = WeightingFilter::new(weighting, fs).unwrap();
    let frequencies = table["frequency_hz"].as_array().unwrap();
    for (frequency, value) in frequencies.iter().zip(table["vertical_db"].as_array().unwrap()) {
        let (frequency, tabulated) = (frequency.as_f64().unwrap(), value.as_f64().unwrap());
        let analogue = 20.0 * weighting.gain(frequency).log10();
        let measured = 20.0 * measured_gain(&filter, frequency, fs).log10();
        eprintln!("{frequency:>5} Hz: table {tabulated:+.0} dB, analogue {analogue:+.3} dB, filter {measured:+.3} dB");
        assert!((analogue - tabulated).abs() <= 0.5, "{frequency} Hz: {analogue:.3} dB vs {tabulated} dB");
        assert!((measured - tabulated).abs() <= 0.5, "{frequency} Hz: filter {measured:.3} dB vs {tabulated} dB");
    }
    for band in 0..=19 {
        let frequency = 10f64.powf(f64::from(band) / 10.0);
        let asymptote = if frequency < 4.0 {
            10.0 * (frequency / 4.0).log10()
        } else if frequency <= 8.0 {
            0.0
        } else {
            20.0 * (8.0 / frequency).log10()
        };
        let analogue = 20.0 * weighting.gain(frequency).log10();
        assert!(
            (analogue - asymptote).abs() <= 1.05,
            "{frequency:.2} Hz: {analogue:.3} dB vs asymptote {asymptote:.3} dB"
        );
    }
    assert_eq!(FrequencyWeighting::from_name("jis_vertical"), Some(weighting));
}

/// Level windows (the engine will map `vehicle_on_bridge` to from/to times). Goal: every bad
/// window is an error, never a panic, and good windows select exactly the samples they name.
/// Parameters: a 0.1 m/s², 5 Hz sine, fs = 100 Hz, 1001 samples (record [0, 10] s).
/// Tolerance: exact (sample indices; the RMS of the selected samples to round-off).
#[test]
fn level_windows_reject_empty_reversed_and_out_of_range_intervals() {
    let fs = 100.0;
    let signal = sine(0.1, 5.0, fs, 1001);
    let at = |from_s: f64, to_s: f64| {
        running_levels(
            &signal,
            fs,
            &LevelOptions { window: LevelWindow::Between { from_s, to_s }, ..Default::default() },
        )
    };
    assert!(matches!(at(5.0, 4.0), Err(LevelError::ReversedWindow { .. })));
    assert!(matches!(at(4.0, 4.0), Err(LevelError::EmptyWindow { .. })));
    assert!(matches!(at(4.001, 4.009), Err(LevelError::EmptyWindow { .. })));
    assert!(matches!(at(-0.5, 4.0), Err(LevelError::WindowOutsideRecord { .. })));
    assert!(matches!(at(2.0, 10.5), Err(LevelError::WindowOutsideRecord { .. })));
    assert!(matches!(at(11.0, 12.0), Err(LevelError::WindowOutsideRecord { .. })));
    assert!(matches!(at(f64::NAN, 4.0), Err(LevelError::Signal(SignalError::InvalidParameter { name: "from_s", .. }))));
    assert!(matches!(at(1.0, f64::INFINITY), Err(LevelError::Signal(SignalError::InvalidParameter { .. }))));
    assert!(matches!(
        running_levels(&[], fs, &LevelOptions::default()),
        Err(LevelError::Signal(SignalError::TooShort { .. }))
    ));
    let whole = running_levels(&signal, fs, &LevelOptions::default()).unwrap();
    assert_eq!((whole.window.first, whole.window.last), (0, 1000));
    // The record's end, computed in floating point, is inside; 0.1 × 3 s is sample 30.
    let levels = at(0.1 * 3.0, 1000.0 / fs).unwrap();
    assert_eq!((levels.window.first, levels.window.last), (30, 1000));
    let levels = at(2.005, 3.0).unwrap();
    assert_eq!((levels.window.first, levels.window.last), (201, 300));
    let expected = (signal[201..=300].iter().map(|x| x * x).sum::<f64>() / 100.0).sqrt();
    assert!((levels.rms - expected).abs() < 1e-12);
    assert!(levels.time_of_max_s >= 2.01 && levels.time_of_max_s <= 3.0);
    // Bad options are errors too.
    let bad_tau = LevelOptions { time_constant_s: 0.0, ..Default::default() };
    assert!(matches!(running_levels(&signal, fs, &bad_tau), Err(LevelError::Signal(_))));
    let low_rate = LevelOptions { weighting: FrequencyWeighting::Wk, ..Default::default() };
    assert!(matches!(running_levels(&signal, fs, &low_rate), Err(LevelError::Signal(_))));
    assert!(weight_signal(&signal, 250.0, FrequencyWeighting::Wd).is_ok());
}

/// Round-off guard of the O(n) running sum (no external source: a numerical property). A
/// running sum of squares that adds the newest and subtracts the oldest keeps the absolute
/// round-off of the largest values it has held; after a loud segment, a quiet one's window
/// sum is swamped. The implementation recomputes the sum every N samples. Goal: after a
/// 1000 m/s² segment (5 s), the 1e-3 m/s² segment's running RMS equals the direct N-sample
/// mean to 1e-12 relative, where the naive running sum (computed here for contrast) is off by
/// far more. Parameters: 7 Hz sines, fs = 1000 Hz, τ_I = 1 s (N = 1000), 25 s. Tolerance:
/// 1e-12 relative is the round-off of one N-term sum (N ε ≈ 2e-13), well below the naive
/// error (the loud squares' sum, 5e8, times ε ≈ 1e-7 absolute against a window sum of 5e-4).
#[test]
fn linear_running_sum_does_not_drift_after_a_loud_segment() {
    let fs = 1000.0;
    let n = 25_000;
    let signal: Vec<f64> = (0..n)
        .map(|i| {
            let amplitude = if i < 5000 { 1e3 } else { 1e-3 };
            amplitude * (2.0 * PI * 7.0 * i as f64 / fs + 0.3).sin()
        })
        .collect();
    let rms = running_linear_rms(&signal, fs, 1.0).unwrap();
    let (mut naive_sum, mut worst, mut naive_worst) = (0.0_f64, 0.0_f64, 0.0_f64);
    for i in 0..n {
        naive_sum += signal[i] * signal[i];
        if i >= 1000 {
            naive_sum -= signal[i - 1000] * signal[i - 1000];
        }
        if i >= 6500 {
            let direct = (signal[i + 1 - 1000..=i].iter().map(|x| x * x).sum::<f64>() / 1000.0).sqrt();
            worst = worst.max((rms[i] / direct - 1.0).abs());
            naive_worst = naive_worst.max(((naive_sum.max(0.0) / 1000.0).sqrt() / direct - 1.0).abs());
        }
    }
    eprintln!("relative error after the loud segment: guarded {worst:.2e}, naive {naive_worst:.2e}");
    assert!(worst < 1e-12);
    assert!(naive_worst > 1e-6);
}
