//! A Monte Carlo study's code live loads (issue 20, item 3): the design static effects of a
//! study file's `[design_loads]`, placed once per study on the influence surfaces, and each
//! variant's dynamic extremes over them (`hashi_engine::study_design`).
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use hashi_engine::influence::{DesignCodeChoice, design_loads};
use hashi_engine::study::{Study, StudyError, parse_study};
use hashi_engine::study_design::{SenseDesignEffect, SenseRatios, StudyDesignEffects};
use hashi_engine::transit_run::{PreparedBridge, prepare_bridge};

mod common;

/// A 20 m simple span (elements of 1 m) crossed by a 200 kN sprung mass over a bump, with a
/// mid-span deflection and a mid-span moment, and the scenario's `[design_loads]` on a 3.6 m
/// carriageway (one HL-93 design lane) whose one-lane multiple presence factor is
/// `presence`.
fn scenario(presence: f64) -> String {
    format!(
        r#"{bridge}
[modes]
count = 4

[damping]
uniform = 0.02

[[vehicles]]
name = "mass"
speed_kmh = 60.0
start_m = -2.0
model = {{ kind = "sprung_mass", mass_kg = 20000.0, stiffness_n_per_m = 4.0e6, damping_n_s_per_m = 4.0e4 }}

[road]
spacing_m = 0.05
bumps = [{{ shape = "half_sine", start_m = 0.5, height_m = 0.02, length_m = 1.0 }}]

[analysis]
time_step_s = 0.004
run_out_s = 0.2

[[outputs]]
name = "midspan"
x_m = 10.0

[[outputs]]
name = "midspan_moment"
quantity = "bending_moment"
x_m = 10.0

[design_loads]
carriageway_y_m = [-1.8, 1.8]
hl93 = {{ multiple_presence = [{presence}] }}
"#,
        bridge = common::simple_span(20.0, 20),
    )
}

/// 20 samples per variant: the 0.95 quantile at the plotting positions i/21 falls between the
/// 19th and 20th smallest (h = 19.95), so the percentile is interpolated, not the largest.
const STUDY: &str = r#"
scenario = "scenario.toml"
samples = 20
seed = 11
[[variables]]
name = "speed_kmh"
target = "vehicles[0].speed_kmh"
distribution = { kind = "truncated_normal", mean = 60.0, std = 20.0, lower = 20.0, upper = 110.0 }
[[variables]]
name = "bump_height_m"
target = "road.bumps[0].height_m"
distribution = { kind = "uniform", lower = 0.0, upper = 0.04 }
[[variants]]
name = "random"
[[variants]]
name = "slow"
set = { "vehicles[0].speed_kmh" = 30.0 }
[assessment]
outputs = ["midspan", "midspan_moment"]
codes = ["aashto"]
[design_loads]
codes = ["hl93", "lm1", "jshb"]
"#;

/// The folder `name` under the test binary's temporary folder, with the scenario (its HL-93
/// one-lane factor `presence`) and the study text written into it.
fn study_in(name: &str, presence: f64, study: &str) -> Study {
    let directory = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("study-design-{name}"));
    std::fs::create_dir_all(&directory).unwrap();
    std::fs::write(directory.join("scenario.toml"), scenario(presence)).unwrap();
    let path = directory.join("study.toml");
    std::fs::write(&path, study).unwrap();
    parse_study(&path, study).unwrap_or_else(|error| panic!("{error}"))
}

/// Each job's row, and each job's largest and smallest dynamic values per output, read from
/// the transit's own summary (not from the rows).
struct Rows {
    text: String,
    /// Per job: (variant, output, max_dynamic, min_dynamic).
    extremes: Vec<(String, String, f64, f64)>,
}

fn run_all(study: &Study, bridge: &PreparedBridge) -> Rows {
    let mut text = study.csv_header();
    let mut extremes = Vec::new();
    for job in 0..study.job_count() {
        let outcome = study.run_job(bridge, job).unwrap();
        text.push_str(&study.csv_row(&outcome));
        let variant = study.variants[study.job_place(job).1].name.clone();
        for (name, output) in &outcome.summary.outputs {
            extremes.push((variant.clone(), name.clone(), output.max_dynamic, output.min_dynamic));
        }
    }
    Rows { text, extremes }
}

/// The sample quantile at the Weibull plotting positions, written out here on its own:
/// x₍ₖ₎ + (h − k)(x₍ₖ₊₁₎ − x₍ₖ₎) with h = p (n + 1), clamped to the extreme samples.
fn weibull_quantile(values: &[f64], p: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    let h = p * (n as f64 + 1.0);
    if h < 1.0 {
        return sorted[0];
    }
    if h >= n as f64 {
        return sorted[n - 1];
    }
    let k = h.floor() as usize;
    sorted[k - 1] + (h - k as f64) * (sorted[k] - sorted[k - 1])
}

fn relative(value: f64, expected: f64) -> f64 {
    (value - expected).abs() / expected.abs()
}

/// Checks one sense against the samples' extremes `extremes` (output's unit) and the design
/// effect `effect`; returns the number of samples beyond the effect with the allowance.
fn check_sense(ratios: &SenseRatios, effect: &SenseDesignEffect, extremes: &[f64], maximum: bool, what: &str) -> usize {
    let n = extremes.len();
    assert_eq!(ratios.samples, n, "{what}");
    for (statistics, design) in
        [(&ratios.over_static, effect.static_effect), (&ratios.over_with_allowance, effect.with_allowance)]
    {
        let ratio: Vec<f64> = extremes.iter().map(|x| x / design).collect();
        let mean = ratio.iter().sum::<f64>() / n as f64;
        let largest = ratio.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(relative(statistics.mean, mean) < 1e-14, "{what}: mean {} vs {mean}", statistics.mean);
        assert!(relative(statistics.p95, weibull_quantile(&ratio, 0.95)) < 1e-14, "{what}: p95 {}", statistics.p95);
        assert_eq!(statistics.max, largest, "{what}");
        // n = 20: the percentile is interpolated between the two largest, so below the largest.
        assert!(statistics.p95 < largest, "{what}: p95 {} is not interpolated", statistics.p95);
    }
    // The most adverse extreme: the largest value of a maximum, the smallest of a minimum.
    let worst = if maximum {
        extremes.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    } else {
        extremes.iter().copied().fold(f64::INFINITY, f64::min)
    };
    assert_eq!(ratios.extreme, worst, "{what}");
    // A direct count of the extremes beyond the design value in its own sense.
    let beyond = extremes
        .iter()
        .filter(|x| if maximum { **x > effect.with_allowance } else { **x < effect.with_allowance })
        .count();
    assert_eq!(ratios.exceedances, beyond, "{what}");
    assert_eq!(ratios.exceedance_fraction, beyond as f64 / n as f64, "{what}");
    beyond
}

/// Goal: a study with `[design_loads]` reports, per variant, output, code and sense, the
/// samples' dynamic extremes over the design static effect (without and with the allowance):
/// the mean, the 95th percentile at the plotting positions i/(n + 1) and the largest ratio, and
/// the fraction of samples beyond the effect with the allowance; all of them equal what this
/// test computes from the transits' own extremes (each job's `TransitSummary`, not the rows)
/// and a separate call of `influence::design_loads` on the prepared bridge.
///
/// Parameters: a 20 m simple span (E I = 4.2e9 N m², 800 kg/m, 4 modes, 2 % damping), a
/// 200 kN sprung mass at 20-110 km/h over a 0-40 mm bump, 20 samples per variant, two
/// variants; HL-93, LM1 and JSHB on a 3.6 m carriageway (one lane), the deflection (design
/// minimum only: the maximum is zero) and the moment (design maximum only). The HL-93
/// one-lane multiple presence factor is set, from a first pass with 1.0, to the median ratio of
/// the mid-span deflection, so that about half the samples exceed the HL-93 design value with
/// its allowance and the count is not trivially zero.
///
/// Tolerance: 1e-14 relative on the mean and the percentile (the same divisions, summed and
/// interpolated in another order); the largest ratio, the extreme, the counts and the design
/// effects themselves are exact (the same operations on the same numbers).
#[test]
fn study_design_ratios_equal_the_samples_extremes_over_a_separately_computed_design_effect() {
    // First pass: the factor that puts the HL-93 design deflection at the samples' median.
    let first = study_in("first", 1.0, STUDY);
    let bridge = prepare_bridge(&first.scenario).unwrap();
    let rows = run_all(&first, &bridge);
    let unit = design_loads(&bridge, &first.scenario, "midspan", 0.1, &[DesignCodeChoice::Hl93], None).unwrap();
    let minimum = unit.report.codes[0].minimum.with_allowance;
    let mut ratios: Vec<f64> =
        rows.extremes.iter().filter(|(_, o, _, _)| o == "midspan").map(|(_, _, _, low)| low / minimum).collect();
    ratios.sort_by(f64::total_cmp);
    let presence = (ratios[ratios.len() / 2] * 1000.0).round() / 1000.0;

    let study = study_in("second", presence, STUDY);
    let bridge = prepare_bridge(&study.scenario).unwrap();
    // The rows do not depend on [design_loads] (a transit ignores it): the first pass's rows
    // are this study's, column for column.
    assert_eq!(study.csv_header(), first.csv_header());
    let header: Vec<&str> = rows.text.lines().next().unwrap().split(',').collect();
    for name in ["midspan_max_dynamic", "midspan_min_dynamic", "midspan_moment_max_dynamic"] {
        assert!(header.contains(&name), "{header:?}");
    }
    let design = study.design_effects(&bridge).unwrap().expect("design effects");
    let summary = study.summarize(&rows.text, Some(&design)).unwrap();
    assert_eq!(summary.design_loads.as_ref(), Some(&design));
    assert_eq!(summary.units["design_ratio"], "-");

    let codes = [DesignCodeChoice::Hl93, DesignCodeChoice::Lm1, DesignCodeChoice::Jshb];
    let mut exceeded = 0;
    for output in ["midspan", "midspan_moment"] {
        // The design effects by a call of their own.
        let separate = design_loads(&bridge, &study.scenario, output, 0.1, &codes, None).unwrap().report;
        let effects = &design.outputs[output];
        assert_eq!(effects.unit, if output == "midspan" { "m" } else { "N m" });
        for (code, record) in effects.codes.iter().zip(&separate.codes) {
            assert_eq!(code.code, record.code);
            for (mine, theirs) in [(&code.maximum, &record.maximum), (&code.minimum, &record.minimum)] {
                assert_eq!((mine.static_effect, mine.with_allowance), (theirs.static_effect, theirs.with_allowance));
            }
        }
        for variant in &summary.variants {
            let mine: Vec<&(String, String, f64, f64)> =
                rows.extremes.iter().filter(|(v, o, _, _)| *v == variant.name && o == output).collect();
            assert_eq!(mine.len(), 20);
            let largest: Vec<f64> = mine.iter().map(|(_, _, high, _)| *high).collect();
            let smallest: Vec<f64> = mine.iter().map(|(_, _, _, low)| *low).collect();
            let found = variant.outputs[output].design_loads.as_ref().expect("ratios of a design output");
            assert_eq!(found.len(), 3);
            for (ratios, record) in found.iter().zip(&separate.codes) {
                assert_eq!(ratios.code, record.code);
                let what = |sense: &str| format!("{} / {output} / {:?} / {sense}", variant.name, record.code);
                let maximum = SenseDesignEffect::from(&record.maximum);
                let minimum = SenseDesignEffect::from(&record.minimum);
                if output == "midspan" {
                    // A simple span's deflection under downward loads: no design maximum.
                    assert_eq!(maximum.static_effect, 0.0);
                    assert_eq!(ratios.maximum, None, "{}", what("max"));
                    let sense = ratios.minimum.as_ref().expect("a design minimum");
                    let beyond = check_sense(sense, &minimum, &smallest, false, &what("min"));
                    if record.code == DesignCodeChoice::Hl93 && variant.name == "random" {
                        exceeded = beyond;
                    }
                } else {
                    assert_eq!(minimum.static_effect, 0.0, "no hogging moment in a simple span");
                    assert_eq!(ratios.minimum, None, "{}", what("min"));
                    let sense = ratios.maximum.as_ref().expect("a design maximum");
                    check_sense(sense, &maximum, &largest, true, &what("max"));
                }
            }
        }
    }
    // The factor was chosen so that the count is neither none nor all.
    assert!((3..=17).contains(&exceeded), "{exceeded} of 20 beyond the HL-93 value (factor {presence})");
}

/// The study without `[design_loads]` from the one above: no extra columns in `samples.csv`,
/// no design effects, and no `design_loads` key anywhere in its `summary.json` (nothing that
/// looks like a result). Design effects given to a study without design loads, or missing for
/// one with them, are refused.
#[test]
fn a_study_without_design_loads_has_none_of_it() {
    let text = STUDY
        .replace("[design_loads]\ncodes = [\"hl93\", \"lm1\", \"jshb\"]\n", "")
        .replace("samples = 20", "samples = 2");
    assert!(!text.contains("design_loads"));
    let plain = study_in("plain", 1.0, &text);
    assert!(!plain.csv_header().contains("_max_dynamic") && !plain.csv_header().contains("_min_dynamic"));
    let bridge = prepare_bridge(&plain.scenario).unwrap();
    assert_eq!(plain.design_effects(&bridge).unwrap(), None);
    let rows = run_all(&plain, &bridge);
    let summary = plain.summarize(&rows.text, None).unwrap();
    let json = serde_json::to_value(&summary).unwrap();
    fn has_key(value: &serde_json::Value, key: &str) -> bool {
        match value {
            serde_json::Value::Object(map) => map.iter().any(|(k, v)| k == key || has_key(v, key)),
            serde_json::Value::Array(items) => items.iter().any(|v| has_key(v, key)),
            _ => false,
        }
    }
    assert!(!has_key(&json, "design_loads"), "{json}");
    assert!(!summary.units.contains_key("design_ratio"));

    let with = study_in("with", 1.0, &STUDY.replace("samples = 20", "samples = 2"));
    let design: StudyDesignEffects = with.design_effects(&bridge).unwrap().unwrap();
    assert!(matches!(plain.summarize(&rows.text, Some(&design)), Err(StudyError::OtherDesignEffects(_))));
    let rows = run_all(&with, &bridge);
    assert!(matches!(with.summarize(&rows.text, None), Err(StudyError::NoDesignEffects)));
    let mut other = design.clone();
    other.codes.pop();
    assert!(matches!(with.summarize(&rows.text, Some(&other)), Err(StudyError::OtherDesignEffects(_))));
}

/// A study file's `[design_loads]` is checked where it is read: each error names the study
/// file, the line and the field.
#[test]
fn bad_study_design_loads_are_located() {
    let directory = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("study-design-bad");
    std::fs::create_dir_all(&directory).unwrap();
    std::fs::write(directory.join("scenario.toml"), scenario(1.0)).unwrap();
    let path = directory.join("study.toml");
    let base = STUDY.replace("[design_loads]\ncodes = [\"hl93\", \"lm1\", \"jshb\"]\n", "");
    for (table, field, words) in [
        ("[design_loads]\ncodes = []\n", "design_loads.codes", "at least one code"),
        ("[design_loads]\ncodes = [\"lm1\", \"lm1\"]\n", "design_loads.codes[1]", "twice"),
        ("[design_loads]\ncodes = [\"lm1\"]\noutputs = [\"quarter\"]\n", "design_loads.outputs[0]", "not an assessed"),
        ("[design_loads]\ncodes = [\"lm1\"]\noutputs = []\n", "design_loads.outputs", "at least one output"),
        ("[design_loads]\ncodes = [\"lm1\"]\nspacing_m = 0.0\n", "design_loads.spacing_m", "positive length"),
        ("[design_loads]\ncodes = [\"lm1\"]\nspacing_m = 1e-6\n", "design_loads.spacing_m", "at least 0.01 m"),
    ] {
        let text = format!("{base}{table}");
        let error = parse_study(&path, &text).expect_err(table);
        assert_eq!(error.field.as_deref(), Some(field), "{error}");
        assert!(error.line.is_some() && error.to_string().contains(words), "{error}");
        assert!(error.to_string().contains(&path.display().to_string()), "{error}");
    }
    for table in ["[design_loads]\ncodes = [\"bs5400\"]\n", "[design_loads]\ncodes = [\"lm1\"]\nstep = 1.0\n"] {
        let error = parse_study(&path, &format!("{base}{table}")).expect_err(table);
        assert!(error.line.is_some(), "{error}");
    }
    // A variable on the scenario's [design_loads] would change nothing the study computes per
    // sample: the table is fixed, like the bridge.
    let variable = "[[variables]]\ntarget = \"scenario.design_loads.lateral_step_m\"\n\
                    distribution = { kind = \"uniform\", lower = 0.05, upper = 0.2 }\n";
    let text = base.replacen("[[variants]]", &format!("{variable}[[variants]]"), 1);
    let error = parse_study(&path, &text).expect_err("fixed table");
    assert!(error.to_string().contains("`design_loads` is fixed in a study"), "{error}");
}

/// The design effects report their progress (static solutions: after the surface of each
/// output and after each code, `done` of outputs × codes, ending at the total) and stop at the
/// first report when the observer cancels, as a cancelled run.
#[test]
fn the_design_effects_report_progress_and_can_be_cancelled() {
    use hashi_engine::influence::InfluenceError;
    use hashi_engine::progress::{Control, Phase, Progress};
    use hashi_engine::transit_run::RunError;
    let study = study_in("progress", 1.0, &STUDY.replace("samples = 20", "samples = 1"));
    let bridge = prepare_bridge(&study.scenario).unwrap();
    let mut reports: Vec<Progress> = Vec::new();
    study
        .design_effects_observed(&bridge, &mut |progress: Progress| {
            reports.push(progress);
            Control::Continue
        })
        .unwrap()
        .unwrap();
    assert!(reports.iter().all(|p| p.phase == Phase::StaticSolutions && p.total == Some(6)), "{reports:?}");
    let done: Vec<u64> = reports.iter().map(|p| p.done).collect();
    assert_eq!(done, [0, 1, 2, 3, 3, 4, 5, 6]);
    let error = study.design_effects_observed(&bridge, &mut |_: Progress| Control::Cancel).unwrap_err();
    match error {
        StudyError::DesignLoads(error) => {
            assert_eq!(error.output, "midspan");
            assert!(
                matches!(*error.error, InfluenceError::Run(RunError::Cancelled { phase: Phase::StaticSolutions })),
                "{}",
                error.error
            );
        }
        other => panic!("{other}"),
    }
}
