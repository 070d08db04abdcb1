//! Study files: the inputs drawn reproduce the requested means and standard deviations, the
//! axle weight factor scales the static loads, and variants replace draws.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use hashi_engine::study::{InputValue, Study, Target, parse_study};
use hashi_input::scenario::VehicleModel;

const SCENARIO: &str = r#"
[bridge.continuous_beam]
spans_m = [20.0]
elements_per_span = 10
supports = [{ kind = "pin" }, { kind = "roller" }]
[bridge.continuous_beam.section]
youngs_modulus_pa = 2.1e11
shear_modulus_pa = 8.1e10
area_m2 = 0.1
second_moment_vertical_m4 = 0.02
second_moment_lateral_m4 = 0.05
torsion_constant_m4 = 0.01
mass_per_length_kg_per_m = 800.0
rotary_inertia_kg_m2_per_m = 120.0
[[vehicles]]
name = "truck"
speed_kmh = 60.0
model = { kind = "preset", name = "kim2003-three-axle" }
[road]
roughness = { iso_class = "A", seed = 1 }
bumps = [{ shape = "half_sine", start_m = 0.0, height_m = 0.02, length_m = 1.0 }]
[[outputs]]
name = "midspan"
x_m = 10.0
"#;

const STUDY: &str = r#"
scenario = "scenario.toml"
samples = 10
seed = 7
[[variables]]
target = "vehicles[0].speed_kmh"
distribution = { kind = "truncated_normal", mean = 60.0, std = 15.0, lower = 30.0, upper = 100.0 }
[[variables]]
target = "vehicles[0].lateral_offset_m"
distribution = { kind = "normal", mean = 0.0, std = 0.2 }
[[variables]]
target = "vehicles[0].axle_weight_factor"
distribution = { kind = "lognormal", mean = 1.0, std = 0.15 }
[[variables]]
target = "road.bumps[0].height_m"
distribution = { kind = "extreme_type_i", mean = 0.02, std = 0.008 }
[[variables]]
target = "road.roughness.seed"
[[variants]]
name = "random"
[[variants]]
name = "heavy and slow"
set = { "vehicles[0].speed_kmh" = 40.0, "vehicles[0].axle_weight_factor" = 1.25 }
"#;

/// A directory of its own for a study text (tests run in parallel), with the scenario in it.
fn study_directory(text: &str) -> PathBuf {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3));
    let directory = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("study-io-{hash:016x}"));
    std::fs::create_dir_all(&directory).unwrap();
    // Tests run in parallel and share directories: the scenario is replaced atomically, so a
    // test reading it never sees it half written.
    let partial = directory.join(format!("scenario.toml.{:?}.partial", std::thread::current().id()));
    std::fs::write(&partial, SCENARIO).unwrap();
    std::fs::rename(&partial, directory.join("scenario.toml")).unwrap();
    directory
}

fn study(text: &str) -> Study {
    let path = study_directory(text).join("study.toml");
    std::fs::write(&path, text).unwrap();
    parse_study(&path, text).unwrap()
}

/// Sampled inputs reproduce the distributions' means and standard deviations within 4.5
/// standard errors (n = 20,000): SE(mean) = σ/√n, SE(std) = σ √((κ − 1)/(4n)) with κ the
/// kurtosis (3 for the normal and, as an upper bound, the truncated normal; 5.4 for the extreme
/// type I; e^{4s²} + 2e^{3s²} + 3e^{2s²} − 3 for the lognormal with s = σ_ln). A mistake of a few
/// percent in a mean or a deviation fails.
#[test]
fn sampled_inputs_reproduce_the_requested_means_and_deviations() {
    let study = study(STUDY);
    let n = 20_000u64;
    let mut columns = vec![Vec::new(); study.variables.len()];
    let mut seeds = std::collections::BTreeSet::new();
    for sample in 0..n {
        for (k, value) in study.draw(sample).into_iter().enumerate() {
            match value {
                InputValue::Number(x) => columns[k].push(x),
                InputValue::Seed(seed) => {
                    seeds.insert(seed);
                }
                InputValue::Unused => panic!("unused in draw"),
            }
        }
    }
    assert_eq!(seeds.len() as u64, n, "every sample has its own road profile");
    let sigma_ln = (1.0 + 0.15f64.powi(2)).ln().sqrt();
    let s2 = sigma_ln * sigma_ln;
    let lognormal_kurtosis = (4.0 * s2).exp() + 2.0 * (3.0 * s2).exp() + 3.0 * (2.0 * s2).exp() - 3.0;
    let kurtosis = [3.0, 3.0, lognormal_kurtosis, 5.4];
    for (k, variable) in study.variables.iter().enumerate().take(4) {
        let distribution = variable.distribution.unwrap();
        let values = &columns[k];
        let count = values.len() as f64;
        let mean = values.iter().sum::<f64>() / count;
        let std = (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (count - 1.0)).sqrt();
        let (mu, sigma) = (distribution.mean(), distribution.std());
        let se_mean = sigma / count.sqrt();
        let se_std = sigma * ((kurtosis[k] - 1.0) / (4.0 * count)).sqrt();
        assert!((mean - mu).abs() < 4.5 * se_mean, "{}: mean {mean} vs {mu} (SE {se_mean})", variable.name);
        assert!((std - sigma).abs() < 4.5 * se_std, "{}: std {std} vs {sigma} (SE {se_std})", variable.name);
    }
    // The requested values themselves (the truncated normal's moments are the truncated ones).
    let lognormal = study.variables[2].distribution.unwrap();
    assert!((lognormal.mean() - 1.0).abs() < 1e-12 && (lognormal.std() - 0.15).abs() < 1e-12);
    let gumbel = study.variables[3].distribution.unwrap();
    assert!((gumbel.mean() - 0.02).abs() < 1e-12 && (gumbel.std() - 0.008).abs() < 1e-12);
    let truncated = study.variables[0].distribution.unwrap();
    assert!(columns[0].iter().all(|v| (30.0..=100.0).contains(v)));
    assert!(truncated.mean() > 60.0 && truncated.std() < 15.0);
}

#[test]
fn the_axle_weight_factor_scales_the_static_loads_and_variants_replace_draws() {
    let study = study(STUDY);
    assert_eq!(study.variables[2].target, Target::AxleWeightFactor { vehicle: 0, scale_springs: false });
    let static_loads = |model: &VehicleModel| match model {
        VehicleModel::Multibody { assembled, .. } => {
            assembled.tyres.iter().map(|t| t.static_load_n).collect::<Vec<f64>>()
        }
        _ => panic!("a multibody vehicle"),
    };
    let base = static_loads(&study.scenario.vehicles[0].model);
    // Job 3 = sample 1, variant 1 (heavy and slow).
    let (random, random_inputs) = study.job_scenario(2).unwrap();
    let (heavy, heavy_inputs) = study.job_scenario(3).unwrap();
    let drawn = study.draw(1);
    assert_eq!(random_inputs, drawn);
    let InputValue::Number(factor) = drawn[2] else { panic!() };
    for (scaled, original) in static_loads(&random.vehicles[0].model).iter().zip(&base) {
        assert!((scaled / original - factor).abs() < 1e-9, "{scaled} / {original} vs {factor}");
    }
    for (scaled, original) in static_loads(&heavy.vehicles[0].model).iter().zip(&base) {
        assert!((scaled / original - 1.25).abs() < 1e-9);
    }
    assert_eq!(heavy_inputs[0], InputValue::Number(40.0));
    assert_eq!(heavy_inputs[2], InputValue::Number(1.25));
    assert_eq!(heavy_inputs[1], drawn[1], "common random numbers across variants");
    assert_eq!(heavy.vehicles[0].speed.speed(0.0), 40.0 / 3.6);
    let InputValue::Number(offset) = drawn[1] else { panic!() };
    assert_eq!(random.vehicles[0].lateral_offset, offset);
    let InputValue::Seed(seed) = drawn[4] else { panic!() };
    assert_eq!(random.road.roughness.as_ref().unwrap().1, seed);
    let InputValue::Number(height) = drawn[3] else { panic!() };
    let bump_height = match random.road.bumps[0].shape {
        hashi_core::road::BumpShape::HalfSine { height_m, .. } => height_m,
        _ => panic!(),
    };
    assert_eq!(bump_height, height);
}

#[test]
fn unknown_targets_and_missing_distributions_are_located() {
    let bad = STUDY.replace("target = \"road.bumps[0].height_m\"", "target = \"road.bumps[0].width_m\"");
    let directory = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study-io-bad");
    std::fs::create_dir_all(&directory).unwrap();
    std::fs::write(directory.join("scenario.toml"), SCENARIO).unwrap();
    let path = directory.join("study.toml");
    let error = parse_study(&path, &bad).unwrap_err();
    let line = bad.lines().position(|l| l.contains("width_m")).unwrap() + 1;
    assert_eq!(error.line, Some(line));
    assert_eq!(error.field.as_deref(), Some("variables[3].target"));
    let bad = STUDY.replace("distribution = { kind = \"normal\", mean = 0.0, std = 0.2 }\n", "");
    let error = parse_study(&path, &bad).unwrap_err();
    assert_eq!(error.field.as_deref(), Some("variables[1].target"));
    assert!(error.message.contains("needs a `distribution`"), "{}", error.message);
    let bad = STUDY.replace("\"vehicles[0].axle_weight_factor\" = 1.25", "\"vehicles[0].axle_weight_factor\" = -1.0");
    let error = parse_study(&path, &bad).unwrap_err();
    assert_eq!(error.field.as_deref(), Some("variants[1].set"));
}

/// Issue 15, bullet 8: names that are equal once sanitised for columns and plot files are
/// refused: variants `heavy and slow` and `heavy_and_slow` (their histograms would share a
/// file), and a variable `midspan_dif` beside output `midspan`'s DIF column of samples.csv
/// (one would get the other's statistics).
#[test]
fn study_names_equal_once_sanitised_are_refused() {
    let directory = study_directory("names equal once sanitised");
    let path = directory.join("study.toml");
    let bad = format!("{STUDY}[[variants]]\nname = \"heavy_and_slow\"\n");
    let error = parse_study(&path, &bad).unwrap_err();
    assert_eq!(error.field.as_deref(), Some("variants[2].name"), "{error}");
    assert!(error.line.is_some() && error.message.contains("both are `heavy_and_slow`"), "{error}");
    let bad = STUDY.replacen(
        "target = \"vehicles[0].speed_kmh\"",
        "name = \"midspan_dif\"\ntarget = \"vehicles[0].speed_kmh\"",
        1,
    );
    let error = parse_study(&path, &bad).unwrap_err();
    assert_eq!(error.field.as_deref(), Some("variables[0].name"), "{error}");
    assert!(error.message.contains("`midspan_dif`") && error.message.contains("samples.csv"), "{error}");
    assert_eq!(error.line, Some(6), "{error}");
}

/// Per-axle weights (lever rule, as in `hashi_core::vehicle::scale_axle_load`): a lognormal
/// factor on axle 1 (the rear tandem of the three-axle preset) scales that axle's tyre loads by
/// the drawn value and leaves the front axle's unchanged, for every sample (to 1e-9: exact
/// statics after re-assembly); an axle index beyond the vehicle's is a located error.
#[test]
fn per_axle_weight_factors_scale_only_their_axle() {
    let text = r#"
scenario = "scenario.toml"
samples = 5
seed = 11
[[variables]]
target = "vehicles[0].axles[1].weight_factor"
distribution = { kind = "lognormal", mean = 1.0, std = 0.2 }
scale_springs = true
"#;
    let study = study(text);
    assert_eq!(study.variables[0].target, Target::AxleLoadFactor { vehicle: 0, axle: 1, scale_springs: true });
    let tyres = |model: &VehicleModel| match model {
        VehicleModel::Multibody { assembled, .. } => {
            assembled.tyres.iter().map(|t| (t.body, t.static_load_n)).collect::<Vec<(usize, f64)>>()
        }
        _ => panic!("a multibody vehicle"),
    };
    let base = tyres(&study.scenario.vehicles[0].model);
    let axle_bodies: Vec<usize> = {
        let mut bodies: Vec<usize> = base.iter().map(|(body, _)| *body).collect();
        bodies.dedup();
        bodies
    };
    assert_eq!(axle_bodies.len(), 2);
    for job in 0..study.job_count() {
        let (scenario, inputs) = study.job_scenario(job).unwrap();
        let InputValue::Number(factor) = inputs[0] else { panic!() };
        for ((body, scaled), (_, original)) in tyres(&scenario.vehicles[0].model).iter().zip(&base) {
            let expected = if *body == axle_bodies[1] { factor * original } else { *original };
            assert!((scaled - expected).abs() < 1e-9 * original, "job {job}: {scaled} vs {expected}");
        }
    }
    let directory = study_directory(text);
    let bad = text.replace("axles[1]", "axles[2]");
    let error = parse_study(&directory.join("study.toml"), &bad).unwrap_err();
    assert_eq!(error.field.as_deref(), Some("variables[0].target"));
    assert!(error.message.contains("has 2 axles"), "{}", error.message);
}

/// Any numeric scenario field by path: `scenario.road.bumps[0].length_m` drawn uniformly is set
/// in each job's scenario to the drawn value exactly, and a variant may fix it (3 m) while the
/// rest of the scenario is kept; located errors for a field the scenario file does not hold
/// (`road.spacing_m`, defaulted), a path under `bridge` (the modal basis is computed once) and a
/// field that is not a number (`vehicles[0].name`).
#[test]
fn scenario_fields_by_path_are_drawn_set_and_checked() {
    let text = r#"
scenario = "scenario.toml"
samples = 4
seed = 5
[[variables]]
target = "scenario.road.bumps[0].length_m"
distribution = { kind = "uniform", lower = 0.5, upper = 1.5 }
[[variants]]
name = "drawn"
[[variants]]
name = "long bump"
set = { "scenario.road.bumps[0].length_m" = 3.0 }
"#;
    let study = study(text);
    assert_eq!(study.scenario_fields.len(), 1);
    assert_eq!(study.scenario_fields[0].path, "road.bumps[0].length_m");
    let bump_length = |scenario: &hashi_input::scenario::Scenario| match scenario.road.bumps[0].shape {
        hashi_core::road::BumpShape::HalfSine { length_m, .. } => length_m,
        _ => panic!("a half-sine bump"),
    };
    for job in 0..study.job_count() {
        let (scenario, inputs) = study.job_scenario(job).unwrap();
        let InputValue::Number(length) = inputs[0] else { panic!() };
        if job % 2 == 0 {
            assert!((0.5..=1.5).contains(&length));
        } else {
            assert_eq!(length, 3.0);
        }
        assert_eq!(bump_length(&scenario), length, "job {job}");
        assert_eq!(scenario.vehicles[0].speed.speed(0.0), 60.0 / 3.6, "the rest of the scenario is kept");
    }
    let directory = study_directory(text);
    for (bad, message) in [
        ("scenario.road.bumps[0].length_m\"\ndistribution", "scenario.road.spacing_m\"\ndistribution"),
        (
            "scenario.road.bumps[0].length_m\"\ndistribution",
            "scenario.bridge.continuous_beam.spans_m[0]\"\ndistribution",
        ),
        ("scenario.road.bumps[0].length_m\"\ndistribution", "scenario.vehicles[0].name\"\ndistribution"),
    ]
    .map(|(from, to)| (text.replace(from, to), to.to_string()))
    {
        let error = parse_study(&directory.join("study.toml"), &bad).unwrap_err();
        assert_eq!(error.field.as_deref(), Some("variables[0].target"), "{message}");
        let expected = if message.contains("bridge") {
            "fixed in a study"
        } else if message.contains("name") {
            "not a number"
        } else {
            "has no field"
        };
        assert!(error.message.contains(expected), "{}", error.message);
    }
}

/// `Study::tables` on a synthetic samples set (issue 8, results): `convergence.csv` holds the
/// running mean and standard deviation (n − 1) after every sample, checked against a two-pass
/// computation of each prefix; `probability_papers.csv` the sorted samples at the Weibull
/// plotting positions i/(n + 1), with reduced variates checked by the forward CDFs
/// (Φ(s) = p through statrs' erfc, to 1e-10 relative, the accuracy ARCHITECTURE.md states for
/// it; −ln(−ln p) in closed form), the fitted lines against the sample
/// moments (normal, lognormal) and against the maximum-likelihood equations of the Gumbel
/// distribution (Ang & Tang 2007, §6.2), and the regression line against a direct least-squares
/// fit. Tolerances: 1e-13 absolute on numbers of order 0.1-1 (Welford against two-pass sums and
/// the inverse against the forward CDF differ by rounding only); the Gumbel equations to 1e-9
/// (the ML fit stops at a relative step of about 1e-12 on the scale). A variant with a value ≤ 0
/// has no lognormal paper.
#[test]
fn study_tables_match_a_direct_computation_on_synthetic_samples() {
    let study = study(STUDY);
    let header = study.csv_header();
    let columns: Vec<&str> = header.trim_end().split(',').collect();
    let impact = columns.iter().position(|c| *c == "midspan_impact_factor").unwrap();
    let random: Vec<f64> = (0..13).map(|k| 0.2 + 0.07 * (1.3 * k as f64).sin() + 0.01 * k as f64).collect();
    let slow: Vec<f64> = (0..13).map(|k| 0.05 * (0.9 * k as f64).cos() + 0.01).collect();
    assert!(slow.iter().any(|x| *x <= 0.0));
    let mut text = header.clone();
    for k in 0..13 {
        for (variant, value) in [("random", random[k]), ("heavy and slow", slow[k])] {
            let mut fields = vec![String::new(); columns.len()];
            fields[0] = k.to_string();
            fields[1] = variant.to_string();
            fields[impact] = format!("{value}");
            text.push_str(&(fields.join(",") + "\n"));
        }
    }
    let tables = study.tables(&text).unwrap();

    let convergence: Vec<Vec<&str>> = tables.convergence.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(convergence[0], ["variant", "output", "metric", "count", "mean", "std"]);
    assert_eq!(convergence.len(), 1 + 2 * 13);
    for (variant, values, first) in [("random", &random, 1), ("heavy and slow", &slow, 14)] {
        for count in 1..=13 {
            let row = &convergence[first + count - 1];
            assert_eq!(&row[..4], [variant, "midspan", "impact_factor", &count.to_string()]);
            let prefix = &values[..count];
            let mean = prefix.iter().sum::<f64>() / count as f64;
            assert!((row[4].parse::<f64>().unwrap() - mean).abs() < 1e-13, "{row:?}");
            if count == 1 {
                assert_eq!(row[5], "");
            } else {
                let std = (prefix.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (count as f64 - 1.0)).sqrt();
                assert!((row[5].parse::<f64>().unwrap() - std).abs() < 1e-13, "{row:?}");
            }
        }
    }

    let papers: Vec<Vec<&str>> = tables.probability_papers.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        papers[0],
        [
            "variant",
            "output",
            "paper",
            "rank",
            "value",
            "abscissa",
            "plotting_position",
            "reduced_variate",
            "fit_abscissa",
            "regression_abscissa"
        ]
    );
    // 3 papers for `random`, 2 for the variant with values <= 0.
    assert_eq!(papers.len(), 1 + 5 * 13);
    let moments = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        (mean, (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0)).sqrt())
    };
    let mut start = 1;
    for (variant, values, names) in [
        ("random", &random, vec!["normal", "lognormal", "extreme_type_i"]),
        ("heavy and slow", &slow, vec!["normal", "extreme_type_i"]),
    ] {
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        for paper in names {
            let rows = &papers[start..start + 13];
            start += 13;
            let number = |row: &Vec<&str>, k: usize| row[k].parse::<f64>().unwrap();
            let abscissae: Vec<f64> = sorted.iter().map(|x| if paper == "lognormal" { x.ln() } else { *x }).collect();
            let (mut s, mut fit, mut regression) = (Vec::new(), Vec::new(), Vec::new());
            for (i, row) in rows.iter().enumerate() {
                assert_eq!(&row[..4], [variant, "midspan", paper, &(i + 1).to_string()]);
                assert_eq!(number(row, 4), sorted[i]);
                assert!((number(row, 5) - abscissae[i]).abs() < 1e-13);
                let p = (i + 1) as f64 / 14.0;
                assert_eq!(number(row, 6), p);
                let reduced = number(row, 7);
                if paper == "extreme_type_i" {
                    assert!((reduced - (-(-p.ln()).ln())).abs() < 1e-13);
                } else {
                    let error = (hashi_core::stats::standard_normal_cdf(reduced) - p).abs();
                    assert!(error < 1e-10 * p, "Phi(s) - p = {error:e} at p = {p}");
                }
                s.push(reduced);
                fit.push(number(row, 8));
                regression.push(number(row, 9));
            }
            // The regression line: least squares of abscissa on s.
            let (ms, mx) = (s.iter().sum::<f64>() / 13.0, abscissae.iter().sum::<f64>() / 13.0);
            let slope = s.iter().zip(&abscissae).map(|(a, b)| (a - ms) * (b - mx)).sum::<f64>()
                / s.iter().map(|a| (a - ms).powi(2)).sum::<f64>();
            for (k, value) in regression.iter().enumerate() {
                assert!((value - (mx + slope * (s[k] - ms))).abs() < 1e-13, "{paper} regression");
            }
            // The fitted line, straight on its paper: intercept and slope from two points.
            let fit_slope = (fit[12] - fit[0]) / (s[12] - s[0]);
            let intercept = fit[0] - fit_slope * s[0];
            for k in 0..13 {
                assert!((fit[k] - (intercept + fit_slope * s[k])).abs() < 1e-13, "{paper} fit not straight");
            }
            if paper == "extreme_type_i" {
                // Maximum-likelihood equations of the largest-value Gumbel (u, beta):
                // beta = mean(x) - sum x e^(-x/beta) / sum e^(-x/beta); u = -beta ln(mean e^(-x/beta)).
                let beta = fit_slope;
                let weights: Vec<f64> = sorted.iter().map(|x| (-x / beta).exp()).collect();
                let w: f64 = weights.iter().sum();
                let xw: f64 = sorted.iter().zip(&weights).map(|(x, e)| x * e).sum();
                let mean = sorted.iter().sum::<f64>() / 13.0;
                assert!((beta - (mean - xw / w)).abs() < 1e-9 * beta, "{variant}: Gumbel scale {beta}");
                assert!((intercept - (-beta * (w / 13.0).ln())).abs() < 1e-9, "{variant}: Gumbel location");
            } else {
                let (mean, std) = moments(&abscissae);
                assert!((intercept - mean).abs() < 1e-13 && (fit_slope - std).abs() < 1e-12, "{paper} fit");
            }
        }
    }
}

/// Goal (issue 14): the engine runs a study's samples. `run_rows` hands rows over in job order
/// with `Phase::Samples` progress (done of the shard's jobs), equal to running the jobs one by
/// one; resuming after `done` rows gives the remaining rows; a cancel after three rows stops
/// with exactly those delivered and the report marked stopped.
#[test]
fn the_engine_runs_rows_in_order_with_progress_resume_and_cancel() {
    use hashi_engine::progress::{Control, Phase, Progress, Silent};
    use hashi_engine::transit_run::prepare_bridge;
    let text = STUDY.replace("samples = 10", "samples = 3");
    let study = study(&text);
    let bridge = prepare_bridge(&study.scenario).unwrap();
    let jobs = 0..study.job_count();
    let direct: Vec<String> = jobs.clone().map(|job| study.csv_row(&study.run_job(&bridge, job).unwrap())).collect();
    let mut rows = Vec::new();
    let mut reports: Vec<Progress> = Vec::new();
    let report = study
        .run_rows(
            &bridge,
            jobs.clone(),
            0,
            2,
            &mut |progress: Progress| {
                reports.push(progress);
                Control::Continue
            },
            |job, row| -> Result<(), std::convert::Infallible> {
                rows.push((job, row));
                Ok(())
            },
        )
        .unwrap();
    assert!(!report.stopped);
    assert_eq!(rows.iter().map(|(job, _)| *job).collect::<Vec<_>>(), jobs.clone().collect::<Vec<_>>());
    assert_eq!(rows.iter().map(|(_, row)| row.clone()).collect::<Vec<_>>(), direct);
    assert!(reports.iter().all(|p| p.phase == Phase::Samples && p.total == Some(6)));
    assert_eq!(reports.iter().map(|p| p.done).collect::<Vec<_>>(), (1..=6).collect::<Vec<_>>());

    let mut resumed = Vec::new();
    study
        .run_rows(&bridge, jobs.clone(), 4, 1, &mut Silent, |_, row| -> Result<(), std::convert::Infallible> {
            resumed.push(row);
            Ok(())
        })
        .unwrap();
    assert_eq!(resumed, direct[4..]);

    let mut delivered = 0;
    let report = study
        .run_rows(
            &bridge,
            jobs,
            0,
            2,
            &mut |progress: Progress| if progress.done == 3 { Control::Cancel } else { Control::Continue },
            |_, _| -> Result<(), std::convert::Infallible> {
                delivered += 1;
                Ok(())
            },
        )
        .unwrap();
    assert!(report.stopped);
    assert_eq!(delivered, 3);
}

/// Resume and merge run a few kept rows again: the first, the last and one between (at most
/// three); rows as the runner wrote them pass, and a result value changed in one of them is
/// refused naming the line and the column.
#[test]
fn recomputed_rows_must_be_byte_identical_to_a_new_run() {
    use hashi_engine::transit_run::prepare_bridge;
    let text = STUDY.replace("samples = 10", "samples = 2");
    let study = study(&text);
    assert!(study.rows_to_recompute(3, 0).is_empty());
    assert_eq!(study.rows_to_recompute(3, 1), [3]);
    assert_eq!(study.rows_to_recompute(3, 2), [3, 4]);
    let picked = study.rows_to_recompute(3, 10);
    assert_eq!((picked.len(), picked[0], picked[2]), (3, 3, 12));
    assert!((4..12).contains(&picked[1]), "{picked:?}");

    let bridge = prepare_bridge(&study.scenario).unwrap();
    let rows: Vec<String> =
        (0..study.job_count()).map(|job| study.csv_row(&study.run_job(&bridge, job).unwrap())).collect();
    let samples = study.csv_header() + &rows.concat();
    let all: Vec<u64> = (0..study.job_count()).collect();
    study.recompute_rows(&bridge, &samples, 0, &all).unwrap();
    // Rows from job 2 on (a shard's text) are checked against their own jobs.
    let shard = study.csv_header() + &rows[2..].concat();
    study.recompute_rows(&bridge, &shard, 2, &[2, 3]).unwrap();

    let fields: Vec<&str> = rows[3].trim_end().split(',').collect();
    let column = study.csv_header().trim_end().split(',').position(|name| name == "midspan_dynamic_extreme").unwrap();
    let value: f64 = fields[column].parse().unwrap();
    let mut changed: Vec<String> = fields.iter().map(ToString::to_string).collect();
    changed[column] = format!("{}", value * (1.0 + 1e-12));
    assert_ne!(changed[column], fields[column]);
    let edited = study.csv_header() + &rows[..3].concat() + &changed.join(",") + "\n";
    // The rows before it still pass; the edited one does not.
    study.recompute_rows(&bridge, &edited, 0, &[0, 1, 2]).unwrap();
    let error = study.recompute_rows(&bridge, &edited, 0, &[0, 3]).unwrap_err().to_string();
    assert!(
        error.starts_with("samples.csv line 5: job 3 ") && error.contains("column `midspan_dynamic_extreme`"),
        "{error}"
    );
    assert!(error.contains(&format!("the row has `{}`", changed[column])), "{error}");
    // A job without a complete row is an error, not a pass.
    assert!(study.recompute_rows(&bridge, &edited, 0, &[4]).is_err());
}
