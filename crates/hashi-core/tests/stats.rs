//! Verification of the Monte Carlo statistics: distributions (moments, truncation, quantiles),
//! reproducible per-sample streams, fits and their standard errors, goodness of fit,
//! probability papers, exceedance probabilities and reliability indices (the source's section
//! 4.3, eqs. 4.3-4.5), running statistics and histograms, and typed errors for bad input.
//!
//! Statistical tolerances are 4 standard errors of the quantity tested: a correct implementation
//! fails such a check with probability 6e-5 per check (two-sided normal tail); every test uses a
//! fixed seed, so a pass is reproducible, and a wrong formula is typically off by far more.
//!
//! statrs 0.19's `erfc`, which every normal CDF here goes through, is accurate to about 1e-10
//! relative (measured against mpmath over [0, 26] while writing these tests; its inverse is
//! accurate to ~1e-16). Comparisons of CDF values against exact references therefore use 1e-9.
#![allow(clippy::unwrap_used, missing_docs)]

use std::f64::consts::PI;

use hashi_core::stats::{
    DesignCode, Distribution, EN1990_RC2_TARGETS, EULER_GAMMA, FitMethod, Parameter, ProbabilityPaper,
    RunningStatistics, SOURCE_TARGETS, StatsError, TargetVerdict, TrafficVolume, assess_code_value, code_impact_factor,
    derived_seed, draw_variables, exceedance_probability, exceedance_probability_of_index,
    expected_exceedances_per_day, fit_extreme_type_i, fit_lognormal, fit_normal, goodness_of_fit, histogram,
    histogram_with_edges, kolmogorov_smirnov, kolmogorov_survival, plotting_position_quantile, plotting_positions,
    probability_of_any_exceedance, probability_paper, reliability_index, running_statistics, sample_stream,
    sample_substream, standard_normal_inverse_cdf,
};
use rand::Rng;
use rayon::prelude::*;
use statrs::distribution::Normal;

fn draw(distribution: &Distribution, count: usize, seed: u64) -> Vec<f64> {
    let mut rng = sample_stream(seed, 0);
    (0..count).map(|_| distribution.sample(&mut rng)).collect()
}

fn mean_and_std(samples: &[f64]) -> (f64, f64) {
    let n = samples.len() as f64;
    let mean = samples.iter().sum::<f64>() / n;
    let variance = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, variance.sqrt())
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

// ---------------------------------------------------------------------------------------------
// Streams
// ---------------------------------------------------------------------------------------------

/// Golden values of `sample_stream(2026, 7)`: the first three 64-bit words, and one draw each of
/// N(0, 1), extreme type I (0, 1), lognormal (0, 1) and N(0, 1) truncated to [−0.5, 2] from the
/// first four words. Reference: an independent Python implementation of rand_core 0.10's
/// `seed_from_u64` (PCG32 expansion) and of ChaCha8 (Bernstein 2008; 64-bit counter in words
/// 12-13, stream in words 14-15), with Φ⁻¹ from Python's `statistics.NormalDist` and the
/// truncated draw checked with mpmath (1.38903735628725085). It also gives the words at word
/// position 2³⁶ of (seed 5, stream 3), i.e. substream 1. Goal: any change in rand_chacha,
/// rand_core's seed expansion, the uniform conversion or the inversion shows up here.
/// Tolerance: words and the first three draws bit-exact (pinned as bits), and equal to the
/// Python reference to 1e-15 relative; the truncated draw to 1e-10 (statrs `erfc`).
#[test]
fn golden_values_of_a_sample_stream() {
    let mut rng = sample_stream(2026, 7);
    let words: Vec<u64> = (0..3).map(|_| rng.next_u64()).collect();
    assert_eq!(words, [0x8cee_64cd_5826_b2d4, 0x38a9_9e60_ecaf_615a, 0x5cd8_0874_283f_01f8]);

    let distributions = [
        Distribution::normal(0.0, 1.0).unwrap(),
        Distribution::extreme_type_i(0.0, 1.0).unwrap(),
        Distribution::lognormal(0.0, 1.0).unwrap(),
        Distribution::truncated_normal(0.0, 1.0, -0.5, 2.0).unwrap(),
    ];
    let values = draw_variables(&distributions, 2026, 7);
    let python = [0.1269565353640321, -0.410826404884362, 0.7037533667784688, 1.389_037_356_287_251];
    for (k, (value, reference)) in values.iter().zip(python).enumerate() {
        let tolerance = if k < 3 { 1e-15 } else { 1e-10 };
        assert!(relative(*value, reference) < tolerance, "variable {k}: {value} vs {reference}");
    }
    let bits: Vec<u64> = values.iter().map(|v| v.to_bits()).collect();
    assert_eq!(bits, [0x3fc0_401c_9bb3_7441, 0xbfda_4afa_d553_f115, 0x3fe6_8525_c7d8_6de8, 0x3ff6_397f_3c23_3c35]);

    let mut substream = sample_substream(5, 3, 1);
    assert_eq!([substream.next_u64(), substream.next_u64()], [0x336e_a6c5_74f2_0d5a, 0xc802_6c1f_adb8_c22a]);
    let mut zero = sample_substream(2026, 7, 0);
    assert_eq!(zero.next_u64(), words[0]);
}

/// Design (shared/design.md, "Randomness"): a sample's numbers depend only on (seed, index), so
/// results are bit-identical whatever the order of computation, the thread count (1 and 4
/// rayon threads) or a split into shards (3 shards by index mod 3). Parameters: 2000 samples of
/// five variables (the source's speed, bump height, path offset and two axle loads).
/// Tolerance: bit equality. Also: distinct indices give distinct streams, and making one
/// variable deterministic leaves the others' numbers unchanged (one word per variable).
#[test]
fn streams_are_bit_identical_across_order_threads_and_shards() {
    let variables = [
        Distribution::normal(60.0 / 3.6, 2.0).unwrap(),
        Distribution::extreme_type_i_from_mean_std(0.02, 0.005).unwrap(),
        Distribution::normal(0.0, 0.2).unwrap(),
        Distribution::lognormal_from_mean_std(60e3, 6e3).unwrap(),
        Distribution::lognormal_from_mean_std(100e3, 12e3).unwrap(),
    ];
    let seed = 0x5eed;
    let count = 2000u64;
    let bits = |values: Vec<f64>| values.into_iter().map(f64::to_bits).collect::<Vec<u64>>();
    let forward: Vec<Vec<u64>> = (0..count).map(|i| bits(draw_variables(&variables, seed, i))).collect();

    let mut backward: Vec<(u64, Vec<u64>)> =
        (0..count).rev().map(|i| (i, bits(draw_variables(&variables, seed, i)))).collect();
    backward.sort_by_key(|(i, _)| *i);
    assert!(backward.into_iter().map(|(_, v)| v).eq(forward.iter().cloned()));

    for threads in [1, 4] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let parallel: Vec<Vec<u64>> =
            pool.install(|| (0..count).into_par_iter().map(|i| bits(draw_variables(&variables, seed, i))).collect());
        assert_eq!(parallel, forward, "{threads} threads");
    }

    let mut sharded = vec![Vec::new(); count as usize];
    for shard in 0..3 {
        for i in (shard..count).step_by(3) {
            sharded[i as usize] = bits(draw_variables(&variables, seed, i));
        }
    }
    assert_eq!(sharded, forward);

    // Distinct indices, distinct numbers; the same index twice, the same numbers.
    assert_ne!(forward[0], forward[1]);
    assert_eq!(bits(draw_variables(&variables, seed, 17)), forward[17]);
    let mut first = sample_stream(seed, 1);
    let head: Vec<u64> = (0..4).map(|_| first.next_u64()).collect();
    let mut second = sample_stream(seed, 2);
    let window: Vec<u64> = (0..1000).map(|_| second.next_u64()).collect();
    assert!(!window.windows(4).any(|w| w == head.as_slice()));

    // The source's deterministic-speed runs: only the speed changes.
    let mut fixed_speed = variables;
    fixed_speed[0] = Distribution::deterministic(80.0 / 3.6).unwrap();
    let with_fixed = draw_variables(&fixed_speed, seed, 5);
    assert_eq!(with_fixed[0], 80.0 / 3.6);
    assert_eq!(bits(with_fixed[1..].to_vec()), forward[5][1..].to_vec());
}

// ---------------------------------------------------------------------------------------------
// Distributions
// ---------------------------------------------------------------------------------------------

/// Sampled variables reproduce the requested mean and standard deviation. Parameters: n =
/// 100,000 draws each of the source's variable types with illustrative parameters (speed
/// N(60 km/h, 8 km/h) in m/s, path offset N(0, 0.2 m), axle load lognormal with mean 60 kN and
/// std 6 kN, bump height extreme type I with mean 20 mm and std 8 mm, uniform [0.5, 1.5]).
/// Tolerance: 4 standard errors; se(mean) = σ/√n, se(s) = σ √((κ + 2)/(4n)) with κ the
/// distribution's excess kurtosis (normal 0, uniform −1.2, Gumbel 2.4, lognormal
/// e^{4σ²} + 2e^{3σ²} + 3e^{2σ²} − 6 with σ = σ_ln).
#[test]
fn sampled_variables_reproduce_requested_mean_and_std() {
    let n = 100_000;
    let lognormal = Distribution::lognormal_from_mean_std(60e3, 6e3).unwrap();
    let sigma_ln2 = match lognormal {
        Distribution::Lognormal { sigma_ln, .. } => sigma_ln * sigma_ln,
        _ => unreachable!(),
    };
    let lognormal_kurtosis =
        (4.0 * sigma_ln2).exp() + 2.0 * (3.0 * sigma_ln2).exp() + 3.0 * (2.0 * sigma_ln2).exp() - 6.0;
    let cases = [
        (Distribution::normal(60.0 / 3.6, 8.0 / 3.6).unwrap(), 60.0 / 3.6, 8.0 / 3.6, 0.0),
        (Distribution::normal(0.0, 0.2).unwrap(), 0.0, 0.2, 0.0),
        (lognormal, 60e3, 6e3, lognormal_kurtosis),
        (Distribution::extreme_type_i_from_mean_std(0.020, 0.008).unwrap(), 0.020, 0.008, 2.4),
        (Distribution::uniform(0.5, 1.5).unwrap(), 1.0, 1.0 / 12f64.sqrt(), -1.2),
    ];
    for (k, (distribution, mean, std, kurtosis)) in cases.iter().enumerate() {
        assert!(relative(distribution.mean(), *mean) < 1e-12 || (distribution.mean() - mean).abs() < 1e-15);
        assert!(relative(distribution.std(), *std) < 1e-12);
        let samples = draw(distribution, n, 100 + k as u64);
        let (sample_mean, sample_std) = mean_and_std(&samples);
        let se_mean = std / (n as f64).sqrt();
        let se_std = std * ((kurtosis + 2.0) / (4.0 * n as f64)).sqrt();
        assert!((sample_mean - mean).abs() < 4.0 * se_mean, "{}: mean {sample_mean} vs {mean}", distribution.name());
        assert!((sample_std - std).abs() < 4.0 * se_std, "{}: std {sample_std} vs {std}", distribution.name());
    }
}

/// Johnson, Kotz & Balakrishnan (1994), eq. 13.134: the truncated normal's mean
/// μ + σ (φ(a) − φ(b))/(Φ(b) − Φ(a)) and variance. Hand values: N(0, 1) on [0, ∞) is the
/// half-normal, mean √(2/π) = 0.797885, variance 1 − 2/π = 0.363380; N(0, 1) on [3, ∞) has mean
/// φ(3)/Q(3) = 3.283099 (mpmath). A speed N(60, 15) km/h truncated to [40, 100] km/h: mean
/// 62.529632, std 12.516980 (mpmath). Samples (n = 100,000) stay inside the bounds and their
/// mean is within 4 standard errors (σ_trunc/√n) of the analytic mean. Tolerance of the
/// analytic values: 1e-9 relative (statrs `erfc`).
#[test]
fn jkb_1994_truncated_normal_range_and_analytic_mean() {
    let half = Distribution::truncated_normal(0.0, 1.0, 0.0, f64::INFINITY).unwrap();
    assert!(relative(half.mean(), (2.0 / PI).sqrt()) < 1e-9);
    assert!(relative(half.variance(), 1.0 - 2.0 / PI) < 1e-9);
    let tail = Distribution::truncated_normal(0.0, 1.0, 3.0, f64::INFINITY).unwrap();
    assert!(relative(tail.mean(), 3.283_098_654_930_436) < 1e-9);

    let speed = Distribution::truncated_normal(60.0, 15.0, 40.0, 100.0).unwrap();
    assert!(relative(speed.mean(), 62.529_631_561_545_02) < 1e-9);
    assert!(relative(speed.std(), 12.516_979_954_677_81) < 1e-9);
    for (distribution, lower, upper, seed) in [(speed, 40.0, 100.0, 1), (tail, 3.0, f64::INFINITY, 2)] {
        let samples = draw(&distribution, 100_000, seed);
        assert!(samples.iter().all(|x| *x >= lower && *x <= upper));
        let (sample_mean, _) = mean_and_std(&samples);
        let se = distribution.std() / (samples.len() as f64).sqrt();
        assert!((sample_mean - distribution.mean()).abs() < 4.0 * se, "{sample_mean} vs {}", distribution.mean());
    }
    // The CDF is 0 and 1 at the bounds and its inverse stays inside them.
    assert_eq!(speed.cdf(40.0), 0.0);
    assert_eq!(speed.cdf(100.0), 1.0);
    assert!(speed.inverse_cdf(1e-300).unwrap() >= 40.0 && speed.inverse_cdf(1.0 - 1e-16).unwrap() <= 100.0);
}

/// Extreme type I (Gumbel 1958): F(x) = exp(−exp(−(x − u)/β)). Hand values: the quantile of
/// p = e⁻¹ is u (reduced variate 0), of p = ½ is u − β ln ln 2 = u + 0.3665129 β, of p = 0.99 is
/// u + 4.600149 β. Round trip F(F⁻¹(p)) = p over p from 1e-12 to 1 − 1e-12, and survival
/// (1 − p) near 1 keeps its relative precision. Also the normal, lognormal and truncated normal
/// round trips. Parameters: u = 0.015, β = 0.004 (a bump height in m). Tolerance: Gumbel 1e-13
/// relative (closed forms); normal-based 1e-9 relative (statrs `erfc`), for truncated normals
/// plus an absolute floor from the erfc error of the parent's tail probabilities (see below).
#[test]
fn gumbel_1958_inverse_cdf_round_trip_and_hand_quantiles() {
    let (u, beta) = (0.015, 0.004);
    let gumbel = Distribution::extreme_type_i(u, beta).unwrap();
    assert!((gumbel.inverse_cdf((-1.0f64).exp()).unwrap() - u).abs() < 1e-15);
    assert!((gumbel.inverse_cdf(0.5).unwrap() - (u + 0.366_512_920_581_664_3 * beta)).abs() < 1e-15);
    assert!((gumbel.inverse_cdf(0.99).unwrap() - (u + 4.600_149_226_776_59 * beta)).abs() < 1e-14);
    for p in [1e-12, 1e-6, 0.01, 0.3, 0.5, 0.9, 0.999, 1.0 - 1e-9, 1.0 - 1e-12] {
        let x = gumbel.inverse_cdf(p).unwrap();
        assert!(relative(gumbel.cdf(x), p) < 1e-13, "p = {p}");
        assert!(relative(gumbel.survival(x), 1.0 - p) < 1e-13, "p = {p}: {} vs {}", gumbel.survival(x), 1.0 - p);
    }

    let others = [
        Distribution::normal(0.25, 0.05).unwrap(),
        Distribution::lognormal(-1.4, 0.2).unwrap(),
        Distribution::truncated_normal(60.0, 15.0, 40.0, 100.0).unwrap(),
        Distribution::truncated_normal(0.0, 1.0, 4.0, 6.0).unwrap(),
        Distribution::uniform(-1.0, 3.0).unwrap(),
    ];
    for distribution in others {
        // Truncated normals: the CDF is a difference of parent tail probabilities, each with
        // statrs's ~1e-10 relative erfc error, so the absolute error in p is ~1e-10 × the
        // parent's tail beyond the nearer bound / Z (allow 3e-10); others 1e-9 relative, and
        // the uniform an absolute floor of round-off in x near its bounds.
        let floor = match distribution {
            Distribution::TruncatedNormal { mean, std, lower, upper } => {
                let parent = Distribution::normal(mean, std).unwrap();
                let mass = parent.cdf(upper) - parent.cdf(lower);
                let tail = if lower > mean { parent.survival(lower) } else { parent.cdf(lower) };
                3e-10 * tail / mass
            }
            // A quantile near a bound of magnitude 1 is resolved to ulp(1): p to ε |bound| / width.
            Distribution::Uniform { lower, upper } => {
                2.0 * f64::EPSILON * lower.abs().max(upper.abs()) / (upper - lower)
            }
            _ => 0.0,
        };
        for p in [1e-10, 1e-4, 0.2, 0.5, 0.8, 1.0 - 1e-4] {
            let x = distribution.inverse_cdf(p).unwrap();
            let error = (distribution.cdf(x) - p).abs();
            assert!(error < 1e-9 * p + floor, "{} p = {p}: error {error:e}, floor {floor:e}", distribution.name());
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Reliability
// ---------------------------------------------------------------------------------------------

/// Standard normal tables (Abramowitz & Stegun 1964, Table 26.5; EN 1990 Table C1 for the β–P
/// pairs): Φ⁻¹(0.95) = 1.644854, Φ⁻¹(0.975) = 1.959964, Φ⁻¹(0.99) = 2.326348, Φ⁻¹(0.995) =
/// 2.575829, Φ⁻¹(0.999) = 3.090232, Φ⁻¹(0.9999) = 3.719016; β = 1.5 ↔ P = 6.681e-2, 3.5 ↔
/// 2.326e-4, 3.8 ↔ 7.235e-5, 4.7 ↔ 1.301e-6. Tolerance: half a unit of the printed digit.
/// Also: β(0) = +∞, β(1) = −∞, β(½) = 0.
#[test]
fn normal_tables_inverse_phi_and_reliability_index() {
    for (p, z) in [
        (0.95, 1.644_854),
        (0.975, 1.959_964),
        (0.99, 2.326_348),
        (0.995, 2.575_829),
        (0.999, 3.090_232),
        (0.9999, 3.719_016),
    ] {
        assert!((standard_normal_inverse_cdf(p).unwrap() - z).abs() < 5e-7, "p = {p}");
        assert!((reliability_index(1.0 - p).unwrap() - z).abs() < 5e-7, "P = {}", 1.0 - p);
    }
    for (beta, p, half_unit) in
        [(1.5, 6.681e-2, 5e-6), (3.5, 2.326e-4, 5e-8), (3.8, 7.235e-5, 5e-9), (4.7, 1.301e-6, 5e-10)]
    {
        assert!((exceedance_probability_of_index(beta) - p).abs() < half_unit, "beta = {beta}");
        assert!((reliability_index(exceedance_probability_of_index(beta)).unwrap() - beta).abs() < 1e-9);
    }
    assert_eq!(reliability_index(0.0).unwrap(), f64::INFINITY);
    assert_eq!(reliability_index(1.0).unwrap(), f64::NEG_INFINITY);
    assert!(reliability_index(0.5).unwrap().abs() < 1e-15);
}

/// Source eqs. 4.3-4.5 against direct CDF evaluations: P = 1 − Φ((i − μ)/σ) (normal),
/// 1 − Φ((ln i − μ_ln)/σ_ln) (lognormal), 1 − exp(−exp(−α (i − u))) (extreme type I), for the
/// four code impact factors of Table 4-6 at the deck-panel span L = 2.65 m, with impact-factor
/// distributions of mean 0.25 and std 0.06 in each family. The reference Φ is statrs's
/// `Normal` (a separate code path from the library's erfc form). Hand values: i = μ + 2σ
/// (normal), exp(μ_ln + 2σ_ln) (lognormal) give P = Φ(−2) = 0.0227501 and β = 2; the Gumbel
/// 0.99 quantile gives P = 0.01 and β = Φ⁻¹(0.99) = 2.326348. Tolerance: 1e-9 relative.
#[test]
fn source_eqs_4_3_to_4_5_exceedance_of_code_impact_factors() {
    use statrs::distribution::{ContinuousCDF, Normal};
    let phi = Normal::new(0.0, 1.0).unwrap();
    let (mean, std) = (0.25, 0.06);
    let normal = Distribution::normal(mean, std).unwrap();
    let lognormal = Distribution::lognormal_from_mean_std(mean, std).unwrap();
    let gumbel = Distribution::extreme_type_i_from_mean_std(mean, std).unwrap();
    let (mu_ln, sigma_ln) = match lognormal {
        Distribution::Lognormal { mu_ln, sigma_ln } => (mu_ln, sigma_ln),
        _ => unreachable!(),
    };
    let (u, scale) = match gumbel {
        Distribution::ExtremeTypeI { location, scale } => (location, scale),
        _ => unreachable!(),
    };
    assert!(relative(scale, std * 6f64.sqrt() / PI) < 1e-15 && relative(u, mean - EULER_GAMMA * scale) < 1e-15);
    for code in DesignCode::ALL {
        let i = code_impact_factor(code, 2.65);
        let direct = [
            1.0 - phi.cdf((i - mean) / std),
            1.0 - phi.cdf((i.ln() - mu_ln) / sigma_ln),
            1.0 - (-(-(i - u) / scale).exp()).exp(),
        ];
        for (distribution, reference) in [normal, lognormal, gumbel].iter().zip(direct) {
            let p = exceedance_probability(distribution, i).unwrap();
            assert!(relative(p, reference) < 1e-9, "{} {}: {p} vs {reference}", code.name(), distribution.name());
            let beta = reliability_index(p).unwrap();
            assert!(relative(beta, -standard_normal_inverse_cdf(reference).unwrap()) < 1e-8);
        }
    }
    let two_sigma = exceedance_probability(&normal, mean + 2.0 * std).unwrap();
    assert!((two_sigma - 0.022_750_1).abs() < 5e-8);
    assert!((reliability_index(two_sigma).unwrap() - 2.0).abs() < 1e-9);
    let two_sigma_ln = exceedance_probability(&lognormal, (mu_ln + 2.0 * sigma_ln).exp()).unwrap();
    assert!(relative(two_sigma_ln, two_sigma) < 1e-12);
    let p99 = exceedance_probability(&gumbel, u + 4.600_149_226_776_59 * scale).unwrap();
    assert!(relative(p99, 0.01) < 1e-12);
    assert!((reliability_index(p99).unwrap() - 2.326_348).abs() < 5e-7);
}

/// Source §4.3: daily exceedances = N × P from a traffic volume of 862 vehicles/h/lane, 20 %
/// heavy, 30 % of those three-axle; over 24 h that is 862 × 24 × 0.2 × 0.3 = 1241.28 three-axle
/// passages a day. With P = Φ(−2) (an impact factor two standard deviations above the mean of
/// a normal fit), N P = 28.24 a day. The probability of at least one exceedance in N
/// passages, 1 − (1 − P)^N, is checked against the direct power for a moderate P and against
/// N P for P = 1e-12, N = 1000 (where the direct power loses all digits). Comparison with the
/// source's targets: β = 2 meets serviceability (1.5), is within the fatigue range 1.5-3.8 and
/// below ultimate (3.8). Tolerance: round-off (1e-12 relative).
#[test]
fn source_daily_exceedances_and_target_comparison() {
    let traffic = TrafficVolume {
        vehicles_per_hour_per_lane: 862.0,
        hours_per_day: 24.0,
        heavy_fraction: 0.2,
        class_fraction: 0.3,
    };
    let per_day = traffic.vehicles_per_day().unwrap();
    assert!(relative(per_day, 1241.28) < 1e-12);
    let normal = Distribution::normal(0.25, 0.06).unwrap();
    let code = 0.25 + 2.0 * 0.06;
    let assessment = assess_code_value(&normal, code, Some(per_day), &SOURCE_TARGETS).unwrap();
    let p = assessment.exceedance_probability;
    assert!(relative(assessment.expected_exceedances_per_day.unwrap(), per_day * p) < 1e-12);
    assert!((assessment.expected_exceedances_per_day.unwrap() - 28.239).abs() < 1e-3);
    let verdicts: Vec<TargetVerdict> = assessment.targets.iter().map(|t| t.verdict).collect();
    assert_eq!(verdicts, [TargetVerdict::Meets, TargetVerdict::WithinRange, TargetVerdict::Below]);
    assert_eq!(EN1990_RC2_TARGETS.iter().filter(|t| t.beta_low == 4.7 && t.reference_period_years == 1.0).count(), 1);

    assert!(relative(probability_of_any_exceedance(0.01, 50.0).unwrap(), 1.0 - 0.99f64.powi(50)) < 1e-12);
    let tiny = probability_of_any_exceedance(1e-12, 1000.0).unwrap();
    assert!(relative(tiny, 1e-9 * (1.0 - 0.5 * 999.0 * 1e-12)) < 1e-12);
    assert_eq!(expected_exceedances_per_day(1e-3, 0.0).unwrap(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Fits and goodness of fit
// ---------------------------------------------------------------------------------------------

/// Fits recover known parameters from synthetic samples. Parameters: n = 2000 draws of
/// N(0.25, 0.06), lognormal (μ_ln = −1.4, σ_ln = 0.2) and extreme type I (u = 0.015,
/// β = 0.004). Tolerance: 4 standard errors of each estimator, computed from the *true*
/// parameters: normal σ/√n and σ/√(2(n − 1)); Gumbel MLE β √(1.1087/n) and β √(0.6079/n)
/// (inverse Fisher information), moments β √(1.168/n) and β √(1.1/n) (delta method). The
/// reported standard errors must agree with those to 10 %: they scale with the estimated σ or β
/// instead of the true one, which is within 4 × √(1.1/2000) = 9.4 % of it.
#[test]
fn fits_recover_known_parameters_within_their_standard_errors() {
    let n = 2000;
    let nf = n as f64;
    let check = |estimate: [f64; 2], truth: [f64; 2], se: [f64; 2], reported: [f64; 2], label: &str| {
        for k in 0..2 {
            assert!(
                (estimate[k] - truth[k]).abs() < 4.0 * se[k],
                "{label} parameter {k}: {} vs {}",
                estimate[k],
                truth[k]
            );
            assert!(relative(reported[k], se[k]) < 0.10, "{label} se {k}: {} vs {}", reported[k], se[k]);
        }
    };
    let samples = draw(&Distribution::normal(0.25, 0.06).unwrap(), n, 11);
    let fit = fit_normal(&samples).unwrap();
    let Distribution::Normal { mean, std } = fit.distribution else { panic!() };
    check(
        [mean, std],
        [0.25, 0.06],
        [0.06 / nf.sqrt(), 0.06 / (2.0 * (nf - 1.0)).sqrt()],
        fit.standard_errors,
        "normal",
    );

    let samples = draw(&Distribution::lognormal(-1.4, 0.2).unwrap(), n, 12);
    let fit = fit_lognormal(&samples).unwrap();
    let Distribution::Lognormal { mu_ln, sigma_ln } = fit.distribution else { panic!() };
    check(
        [mu_ln, sigma_ln],
        [-1.4, 0.2],
        [0.2 / nf.sqrt(), 0.2 / (2.0 * (nf - 1.0)).sqrt()],
        fit.standard_errors,
        "lognormal",
    );

    let (u, beta) = (0.015, 0.004);
    let samples = draw(&Distribution::extreme_type_i(u, beta).unwrap(), n, 13);
    for (method, se) in [
        (FitMethod::MaximumLikelihood, [beta * (1.1087 / nf).sqrt(), beta * (0.6079 / nf).sqrt()]),
        (FitMethod::Moments, [beta * (1.168 / nf).sqrt(), beta * (1.1 / nf).sqrt()]),
    ] {
        let fit = fit_extreme_type_i(&samples, method).unwrap();
        assert_eq!(fit.method, method);
        let Distribution::ExtremeTypeI { location, scale } = fit.distribution else { panic!() };
        check([location, scale], [u, beta], se, fit.standard_errors, &format!("{method:?}"));
    }
}

/// The standard errors the fits report are right: over 4000 independent replicates of n = 500
/// extreme type I samples (u = 0, β = 1), the empirical standard deviation of each estimator
/// (MLE and moments, location and scale) matches the mean reported standard error. This checks
/// the inverse-Fisher and delta-method formulas, which the tolerances of the other fit tests
/// rely on. Tolerance: the relative standard error of a standard deviation from 4000
/// replicates of a near-normal estimator is 1/√(2 × 3999) = 1.1 %, 4 of them 4.5 %, plus 1.5 %
/// for the O(1/n) error of asymptotic formulas at n = 500: 6 %. (A 12 % error in the moment
/// estimator's Var(s), e.g. κ + 1 instead of κ + 2, fails this.)
#[test]
fn fitted_standard_errors_match_replicate_scatter() {
    let gumbel = Distribution::extreme_type_i(0.0, 1.0).unwrap();
    for method in [FitMethod::MaximumLikelihood, FitMethod::Moments] {
        let fits: Vec<_> = (0..4000u64)
            .into_par_iter()
            .map(|replicate| {
                let mut rng = sample_stream(77, replicate);
                let samples: Vec<f64> = (0..500).map(|_| gumbel.sample(&mut rng)).collect();
                fit_extreme_type_i(&samples, method).unwrap()
            })
            .collect();
        for k in 0..2 {
            let estimates: Vec<f64> = fits
                .iter()
                .map(|f| match f.distribution {
                    Distribution::ExtremeTypeI { location, scale } => [location, scale][k],
                    _ => f64::NAN,
                })
                .collect();
            let (_, scatter) = mean_and_std(&estimates);
            let reported = fits.iter().map(|f| f.standard_errors[k]).sum::<f64>() / fits.len() as f64;
            assert!(relative(scatter, reported) < 0.06, "{method:?} parameter {k}: scatter {scatter} vs {reported}");
        }
    }
}

/// Gumbel (1958), §6.2: at the maximum-likelihood estimate the likelihood equations hold,
/// 1/α = x̄ − Σ x e^{−αx}/Σ e^{−αx} and u = −(1/α) ln(Σ e^{−αx}/n). Parameters: 500 samples of
/// extreme type I (u = 1000, β = 3), an offset large enough that an unshifted exponential
/// would overflow e^{α x} sums badly. Tolerance: 1e-10 relative (the solver stops at 1e-14).
#[test]
fn gumbel_1958_likelihood_equations_hold_at_the_mle() {
    let samples = draw(&Distribution::extreme_type_i(1000.0, 3.0).unwrap(), 500, 21);
    let fit = fit_extreme_type_i(&samples, FitMethod::MaximumLikelihood).unwrap();
    let Distribution::ExtremeTypeI { location, scale } = fit.distribution else { panic!() };
    let n = samples.len() as f64;
    let mean = samples.iter().sum::<f64>() / n;
    let shift = 1000.0;
    let weights: Vec<f64> = samples.iter().map(|x| (-(x - shift) / scale).exp()).collect();
    let sum_w: f64 = weights.iter().sum();
    let sum_xw: f64 = samples.iter().zip(&weights).map(|(x, w)| x * w).sum();
    assert!(relative(scale, mean - sum_xw / sum_w) < 1e-10, "{scale} vs {}", mean - sum_xw / sum_w);
    assert!(relative(location, shift - scale * (sum_w / n).ln()) < 1e-10);
}

/// Kolmogorov (1933) / Smirnov (1948): critical values of the limiting distribution
/// (Q_KS(λ) = 0.20, 0.10, 0.05, 0.01 at λ = 1.0727, 1.2238, 1.3581, 1.6276; e.g. Press et al.,
/// Numerical Recipes, §14.3, or any KS table), both series against mpmath to 1e-15 on either
/// side of λ = 1.18 where they meet, and agreement with statrs's `ks_onesample` (`TwoSidedAsymptotic`) on the statistic (to
/// round-off) and the uncorrected p-value (statrs stops its series at terms < 1e-10: 1e-9).
/// Power: 2000 normal samples against the right distribution give p > 0.001 (fails with
/// probability 0.001 for a correct CDF), against a mean shifted by 0.2 σ p < 1e-6 (expected
/// D ≈ 0.08, √n D ≈ 3.6). Table tolerance: 5e-5 (the λ values are rounded to 4 decimals).
#[test]
fn kolmogorov_1933_distribution_and_ks_test() {
    use statrs::stats_tests::NaNPolicy;
    use statrs::stats_tests::ks_test::{KSOneSampleAlternativeMethod, ks_onesample};
    for (lambda, q) in [(1.0727, 0.20), (1.2238, 0.10), (1.3581, 0.05), (1.6276, 0.01)] {
        assert!((kolmogorov_survival(lambda) - q).abs() < 5e-5, "lambda = {lambda}: {}", kolmogorov_survival(lambda));
    }
    // Both series (theta form below 1.18, alternating from 1.18) against mpmath's sum of the
    // alternating series at 30 digits.
    for (lambda, q) in [
        (0.5, 0.963_945_243_664_875_1),
        (0.8, 0.544_142_411_574_198_2),
        (1.17, 0.129_390_042_185_618_8),
        (1.18, 0.123_453_809_429_765_7),
        (1.5, 0.022_217_962_616_525_13),
        (2.5, 7.453_306_344_157_342e-6),
    ] {
        assert!((kolmogorov_survival(lambda) - q).abs() < 1e-15, "lambda = {lambda}: {}", kolmogorov_survival(lambda));
    }
    assert_eq!(kolmogorov_survival(0.0), 1.0);
    assert!(kolmogorov_survival(0.2) > 0.999_999 && kolmogorov_survival(4.0) < 1e-13);

    let normal = Distribution::normal(0.25, 0.06).unwrap();
    let samples = draw(&normal, 2000, 31);
    let ours = kolmogorov_smirnov(&samples, &normal).unwrap();
    let reference = Normal::new(0.25, 0.06).unwrap();
    let (statistic, p_value) =
        ks_onesample(samples.clone(), &reference, KSOneSampleAlternativeMethod::TwoSidedAsymptotic, NaNPolicy::Error)
            .unwrap();
    assert!((ours.statistic - statistic).abs() < 1e-9, "{} vs {statistic}", ours.statistic);
    assert!((ours.asymptotic_p_value - p_value).abs() < 1e-9);
    assert!(ours.p_value > 0.001, "p = {}", ours.p_value);
    let shifted = Distribution::normal(0.25 + 0.2 * 0.06, 0.06).unwrap();
    assert!(kolmogorov_smirnov(&samples, &shifted).unwrap().p_value < 1e-6);
}

/// Ang & Tang (2007), §7.1.2: on its own probability paper a distribution is a straight line.
/// Samples placed exactly at the quantiles of the plotting positions i/(n + 1) (n = 50) lie on
/// the line: correlation 1 and intercept/slope equal to (μ, σ), (μ_ln, σ_ln) or (u, 1/α).
/// Hand values: positions for n = 4 are 0.2, 0.4, 0.6, 0.8; the Gumbel reduced variate of e⁻¹
/// is 0, the normal one of 0.975 is 1.959964. Random extreme type I samples (n = 2000) are
/// straighter on Gumbel paper than on normal paper, and goodness_of_fit picks the matching
/// paper. Tolerance: exact quantiles 1e-9 relative (statrs `erfc` is not involved, Φ⁻¹ is ~1e-16,
/// but the least-squares sums of 50 terms are: 1e-12 on the correlation).
#[test]
fn ang_tang_2007_probability_papers() {
    assert_eq!(plotting_positions(4), [0.2, 0.4, 0.6, 0.8]);
    assert_eq!(ProbabilityPaper::ExtremeTypeI.reduced_variate((-1.0f64).exp()).unwrap(), 0.0);
    assert!((ProbabilityPaper::Normal.reduced_variate(0.975).unwrap() - 1.959_964).abs() < 5e-7);
    let cases = [
        (ProbabilityPaper::Normal, Distribution::normal(0.25, 0.06).unwrap(), [0.25, 0.06]),
        (ProbabilityPaper::Lognormal, Distribution::lognormal(-1.4, 0.2).unwrap(), [-1.4, 0.2]),
        (ProbabilityPaper::ExtremeTypeI, Distribution::extreme_type_i(0.015, 0.004).unwrap(), [0.015, 0.004]),
    ];
    for (paper, distribution, parameters) in cases {
        let samples: Vec<f64> =
            plotting_positions(50).iter().rev().map(|p| distribution.inverse_cdf(*p).unwrap()).collect();
        let plot = probability_paper(&samples, paper).unwrap();
        assert!((plot.correlation - 1.0).abs() < 1e-12, "{paper:?}: {}", plot.correlation);
        assert!(relative(plot.line.intercept, parameters[0]) < 1e-9, "{paper:?} intercept {}", plot.line.intercept);
        assert!(relative(plot.line.slope, parameters[1]) < 1e-9, "{paper:?} slope {}", plot.line.slope);
        assert_eq!(plot.line_distribution().unwrap().name(), distribution.name());
        assert!(plot.points.windows(2).all(|w| w[0].value <= w[1].value));
    }
    let gumbel = Distribution::extreme_type_i(0.015, 0.004).unwrap();
    let samples = draw(&gumbel, 2000, 41);
    let on_gumbel = probability_paper(&samples, ProbabilityPaper::ExtremeTypeI).unwrap().correlation;
    let on_normal = probability_paper(&samples, ProbabilityPaper::Normal).unwrap().correlation;
    assert!(on_gumbel > on_normal, "{on_gumbel} vs {on_normal}");
    let fit = goodness_of_fit(&samples, &gumbel).unwrap();
    assert_eq!(fit.paper, Some(ProbabilityPaper::ExtremeTypeI));
    assert_eq!(fit.probability_paper_correlation, Some(on_gumbel));
}

/// Hyndman & Fan (1996), "Sample quantiles in statistical packages", The American Statistician
/// 50(4), 361-365, definition 6: the sample quantile at the Weibull plotting positions
/// i/(n + 1), linear between them, clamped beyond the outermost ones. Goal: the quantile the
/// study summary's 95th percentiles use reproduces hand values and NumPy 2.4's
/// `quantile(..., method="weibull")` (computed while writing this test).
/// Parameters: {2, 8, 4, 6} (n = 4: h = p (n + 1)); 100 values (k · 37 mod 101)/7, k = 0..99;
/// their first 19 (h = 0.95 · 20 = 19 = n: the largest). Tolerance: 1e-15 relative (one
/// multiplication and one addition of exact operands); the clamped and exact-position cases
/// are compared exactly.
#[test]
fn hyndman_fan_1996_definition_6_quantiles_at_the_plotting_positions() {
    let four = [2.0, 8.0, 4.0, 6.0];
    for (p, expected) in [(0.1, 2.0), (0.3, 3.0), (0.5, 5.0), (0.7, 7.0), (0.9, 8.0)] {
        let value = plotting_position_quantile(&four, p).unwrap();
        assert!((value - expected).abs() <= 1e-15 * expected, "p = {p}: {value} vs {expected}");
    }
    let hundred: Vec<f64> = (0..100).map(|k| ((k * 37) % 101) as f64 / 7.0).collect();
    let value = plotting_position_quantile(&hundred, 0.95).unwrap();
    assert!(relative(value, 13.707_142_857_142_857) < 1e-15, "{value}");
    assert_eq!(plotting_position_quantile(&hundred[..19], 0.95).unwrap(), 13.428_571_428_571_429);
    assert_eq!(plotting_position_quantile(&[0.25], 0.95).unwrap(), 0.25);
    assert_eq!(plotting_position_quantile(&[], 0.5), Err(StatsError::TooFewSamples { got: 0, needed: 1 }));
    assert!(matches!(plotting_position_quantile(&four, 1.0), Err(StatsError::ProbabilityOutOfRange { .. })));
    assert!(matches!(
        plotting_position_quantile(&[1.0, f64::NAN], 0.5),
        Err(StatsError::NonFiniteSample { index: 1, .. })
    ));
}

// ---------------------------------------------------------------------------------------------
// Running statistics and histograms
// ---------------------------------------------------------------------------------------------

/// Welford (1962): the running mean and standard deviation equal the two-pass values at every
/// count, also for data with a large offset (1e9 + N(0, 1)), where the naive Σx² − n x̄² formula
/// loses all digits (checked: it is off by more than 1 %); a merge of two halves (Chan et al.
/// 1979) equals the whole. Parameters: 1000 samples. Tolerance: each Welford update rounds the
/// running mean to ulp(1e9) = 1.2e-7, which perturbs the deviations by that much relative to
/// σ = 1, so the std is good to ~1e-7 relative: allow 1e-6 (8 ulps); the two-pass reference is
/// exact to ~1e-15. Mean: 1e-12 relative.
#[test]
fn welford_1962_running_mean_and_std() {
    let samples: Vec<f64> = draw(&Distribution::normal(0.0, 1.0).unwrap(), 1000, 51).iter().map(|x| 1e9 + x).collect();
    let running = running_statistics(&samples).unwrap();
    assert_eq!(running.len(), 1000);
    assert_eq!(running[0].std, None);
    for count in [2, 3, 10, 100, 1000] {
        let (mean, std) = mean_and_std(&samples[..count]);
        let point = running[count - 1];
        assert_eq!(point.count, count);
        assert!(relative(point.mean, mean) < 1e-12);
        assert!(relative(point.std.unwrap(), std) < 1e-6, "count {count}: {} vs {std}", point.std.unwrap());
    }
    let n = samples.len() as f64;
    let naive_mean = samples.iter().sum::<f64>() / n;
    let naive_variance = (samples.iter().map(|x| x * x).sum::<f64>() - n * naive_mean * naive_mean) / (n - 1.0);
    let (_, two_pass_std) = mean_and_std(&samples);
    assert!(relative(naive_variance.abs().sqrt(), two_pass_std) >= 0.01, "naive {naive_variance}");
    let mut first = RunningStatistics::new();
    let mut second = RunningStatistics::new();
    samples[..400].iter().for_each(|x| first.push(*x));
    samples[400..].iter().for_each(|x| second.push(*x));
    first.merge(&second);
    let (mean, std) = mean_and_std(&samples);
    assert_eq!(first.count(), 1000);
    assert!(relative(first.mean().unwrap(), mean) < 1e-12);
    assert!(relative(first.std().unwrap(), std) < 1e-6);
    assert!(relative(first.standard_error().unwrap(), std / 1000f64.sqrt()) < 1e-6);
}

/// Histogram conventions: bins [e_j, e_{j+1}), the last closed; samples outside counted
/// separately; the density integrates to the fraction inside. Hand case: samples 0, 0.5, 1,
/// 1.5, 2, 2, 3 in 3 equal bins from 0 to 3 → counts 2, 3, 2 (1 goes to the second bin, 3 to
/// the last). Then 100,000 normal samples: the density of 40 bins over ±4σ matches the pdf at
/// the bin centres within 4 standard errors of a bin's density, √(p(1 − p)/n)/width, plus the
/// bias of comparing a bin average with the centre value, |φ''| w²/24 ≤ φ(0) × 0.2²/24 = 6.6e-4.
#[test]
fn histogram_bins_and_density() {
    let hand = histogram(&[0.0, 0.5, 1.0, 1.5, 2.0, 2.0, 3.0], 3).unwrap();
    assert_eq!(hand.edges, [0.0, 1.0, 2.0, 3.0]);
    assert_eq!(hand.counts, [2, 2, 3]);
    let outside = histogram_with_edges(&[-1.0, 0.0, 0.99, 1.0, 2.5], &[0.0, 1.0, 2.0]).unwrap();
    assert_eq!((outside.below, outside.counts.clone(), outside.above), (1, vec![2, 1], 1));

    let normal = Distribution::normal(0.0, 1.0).unwrap();
    let samples = draw(&normal, 100_000, 61);
    let edges: Vec<f64> = (0..=40).map(|j| -4.0 + 0.2 * j as f64).collect();
    let h = histogram_with_edges(&samples, &edges).unwrap();
    let density = h.density();
    let inside: f64 = density.iter().map(|d| d * 0.2).sum();
    let fraction_inside = h.counts.iter().sum::<usize>() as f64 / samples.len() as f64;
    assert!(relative(inside, fraction_inside) < 1e-12);
    for (j, d) in density.iter().enumerate() {
        let centre = -3.9 + 0.2 * j as f64;
        let p = normal.cdf(edges[j + 1]) - normal.cdf(edges[j]);
        let se = (p * (1.0 - p) / samples.len() as f64).sqrt() / 0.2;
        assert!(
            (d - normal.pdf(centre)).abs() < 4.0 * se + normal.pdf(0.0) * 0.04 / 24.0,
            "bin {j}: {d} vs {}",
            normal.pdf(centre)
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Bad input
// ---------------------------------------------------------------------------------------------

/// Bad parameters give typed errors naming the parameter, never a panic: σ ≤ 0 or NaN, lower ≥
/// upper, a truncation 40σ away from the mean, a lognormal of negative mean, a Gumbel of
/// negative scale, probabilities outside (0, 1), fits on too few, non-finite, non-positive or
/// constant samples, empty histograms, rates that are negative. An invalid distribution built
/// literally fails `validate` and samples NaN.
#[test]
fn bad_parameters_give_typed_errors() {
    assert!(matches!(Distribution::normal(1.0, 0.0), Err(StatsError::NotPositive { parameter: Parameter::Std, .. })));
    assert!(matches!(
        Distribution::normal(f64::NAN, 1.0),
        Err(StatsError::NotFinite { parameter: Parameter::Mean, .. })
    ));
    assert!(matches!(
        Distribution::truncated_normal(0.0, 1.0, 2.0, 2.0),
        Err(StatsError::BoundsNotOrdered { lower: 2.0, upper: 2.0, .. })
    ));
    assert!(matches!(Distribution::truncated_normal(0.0, 1.0, 40.0, 41.0), Err(StatsError::EmptyTruncation { .. })));
    assert!(matches!(
        Distribution::lognormal_from_mean_std(-1.0, 0.1),
        Err(StatsError::NotPositive { parameter: Parameter::Mean, .. })
    ));
    assert!(matches!(
        Distribution::lognormal(0.0, -0.1),
        Err(StatsError::NotPositive { parameter: Parameter::SigmaLn, .. })
    ));
    assert!(matches!(
        Distribution::extreme_type_i(0.0, -1.0),
        Err(StatsError::NotPositive { parameter: Parameter::Scale, .. })
    ));
    assert!(matches!(
        Distribution::extreme_type_i_from_mean_std(0.0, 0.0),
        Err(StatsError::NotPositive { parameter: Parameter::Std, .. })
    ));
    assert!(matches!(Distribution::uniform(1.0, 1.0), Err(StatsError::BoundsNotOrdered { .. })));
    assert!(matches!(
        Distribution::deterministic(f64::INFINITY),
        Err(StatsError::NotFinite { parameter: Parameter::Value, .. })
    ));
    let normal = Distribution::normal(0.0, 1.0).unwrap();
    for p in [0.0, 1.0, -0.1, 1.1, f64::NAN] {
        assert!(matches!(normal.inverse_cdf(p), Err(StatsError::ProbabilityOutOfRange { .. })), "p = {p}");
    }
    assert!(matches!(reliability_index(1.5), Err(StatsError::ProbabilityOutOfRange { .. })));
    assert!(matches!(reliability_index(f64::NAN), Err(StatsError::ProbabilityOutOfRange { .. })));

    assert!(matches!(fit_normal(&[1.0]), Err(StatsError::TooFewSamples { got: 1, needed: 2 })));
    assert!(matches!(fit_normal(&[1.0, f64::NAN, 2.0]), Err(StatsError::NonFiniteSample { index: 1, .. })));
    assert!(matches!(fit_normal(&[2.0, 2.0, 2.0]), Err(StatsError::ZeroSpread { .. })));
    assert!(matches!(fit_lognormal(&[1.0, 0.0, 2.0]), Err(StatsError::NonPositiveSample { index: 1, .. })));
    assert!(matches!(
        fit_extreme_type_i(&[1.0, 2.0], FitMethod::MaximumLikelihood),
        Err(StatsError::TooFewSamples { needed: 3, .. })
    ));
    assert!(matches!(
        probability_paper(&[1.0, -1.0], ProbabilityPaper::Lognormal),
        Err(StatsError::NonPositiveSample { .. })
    ));
    assert!(matches!(kolmogorov_smirnov(&[], &normal), Err(StatsError::TooFewSamples { .. })));
    assert!(matches!(histogram(&[1.0, 2.0], 0), Err(StatsError::InvalidHistogram { .. })));
    assert!(matches!(histogram_with_edges(&[1.0], &[0.0, 0.0]), Err(StatsError::InvalidHistogram { .. })));
    assert!(matches!(expected_exceedances_per_day(0.1, -5.0), Err(StatsError::InvalidRate { .. })));
    let bad_traffic = TrafficVolume {
        vehicles_per_hour_per_lane: 862.0,
        hours_per_day: 24.0,
        heavy_fraction: 1.2,
        class_fraction: 0.3,
    };
    assert!(bad_traffic.vehicles_per_day().is_err());

    let literal = Distribution::Normal { mean: 0.0, std: -1.0 };
    assert!(matches!(literal.validate(), Err(StatsError::NotPositive { parameter: Parameter::Std, .. })));
    assert!(literal.sample(&mut sample_stream(1, 1)).is_nan());
    assert!(matches!(literal.inverse_cdf(0.5), Err(StatsError::NotPositive { .. })));
    assert!(exceedance_probability(&literal, 0.5).is_err());
    let message = Distribution::normal(1.0, -2.0).unwrap_err().to_string();
    assert!(message.contains("`std`") && message.contains("-2"), "{message}");
}

/// Steele, Lea & Flood (2014), SplitMix64: `derived_seed(0, k)` is the (k + 1)-th output of
/// SplitMix64 from state 0, whose first outputs are 0xe220a8397b1dcdaf and 0x6e789e6aa1b965f4
/// (the reference implementation's published values). Derived seeds of 10,000 purposes are all
/// distinct and differ from the study seed. Tolerance: exact.
#[test]
fn steele_2014_splitmix64_derived_seeds() {
    assert_eq!(derived_seed(0, 0), 0xe220_a839_7b1d_cdaf);
    assert_eq!(derived_seed(0, 1), 0x6e78_9e6a_a1b9_65f4);
    let mut seeds: Vec<u64> = (0..10_000).map(|purpose| derived_seed(2026, purpose)).collect();
    assert!(!seeds.contains(&2026));
    seeds.sort_unstable();
    seeds.dedup();
    assert_eq!(seeds.len(), 10_000);
}
