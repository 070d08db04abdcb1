//! The example images of `docs/images/`, drawn by the plot code from real runs of
//! `examples/kim2003-ch4-three-axle-transit.toml` (the three-axle truck over the 40.4 m beam):
//!
//! - `transit_history.png`: the mid-span displacement history (dynamic and static parts);
//! - `acceleration_levels.png`: the mid-span acceleration history over its running vibration
//!   level (exponential τ = 0.63 s and 1 s linear, largest values dashed);
//! - `wheel_loads.png`: the six tyre loads with their static loads (small multiples);
//! - `octave_comparison.png`: the mid-span acceleration's 1/3-octave band levels at 40, 60 and
//!   80 km/h;
//! - `study_histogram.png`: the histogram of the mid-span impact factor over 40 samples of a
//!   Monte Carlo study (speed and road profile random), with its normal density.
//!
//! The PNGs are drawn at 2× (`plots::PNG_SCALE`). Ignored by default (the runs take a while);
//! regenerate with
//! `CARGO_BUILD_JOBS=1 cargo test -p hashi-output --test docs_images -- --ignored`.

use std::path::{Path, PathBuf};

use hashi_engine::input::scenario::parse_scenario;
use hashi_engine::spectra::octave_levels;
use hashi_engine::study::parse_study;
use hashi_engine::transit_run::{prepare_bridge, run_transit};
use hashi_output::plots::{
    GroupedBarChart, PlotFormat, nominal_frequency, write_grouped_bar_chart, write_study_plots, write_transit_plots,
};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const SCENARIO: &str = "examples/kim2003-ch4-three-axle-transit.toml";

fn scenario_text() -> String {
    std::fs::read_to_string(root().join(SCENARIO)).expect("the example scenario")
}

/// Copies `plots/<name>.png` to `docs/images/<target>.png`.
fn publish(plots: &Path, name: &str, target: &str) {
    let images = root().join("docs/images");
    std::fs::create_dir_all(&images).expect("docs/images");
    std::fs::copy(plots.join(format!("{name}.png")), images.join(format!("{target}.png"))).expect("copied");
}

#[test]
#[ignore = "runs four transits and a 40-sample study; writes docs/images"]
fn docs_images() {
    let work = std::env::temp_dir().join(format!("hashi-docs-images-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    let path = root().join(SCENARIO);
    // The transit of the example as it is: history and wheel loads.
    let scenario = parse_scenario(&path, &scenario_text()).expect("scenario");
    let bridge = prepare_bridge(&scenario).expect("bridge");
    let outcome = run_transit(&bridge, &scenario, &mut hashi_engine::progress::Silent).expect("transit");
    let plots = work.join("transit");
    write_transit_plots(&outcome.summary, &outcome.histories(), &plots, &[PlotFormat::Png]).expect("transit plots");
    publish(&plots, "history_midspan", "transit_history");
    publish(&plots, "history_midspan_acceleration", "acceleration_levels");
    publish(&plots, "wheels_truck", "wheel_loads");
    // The mid-span acceleration's band levels at three speeds.
    let mut groups = Vec::new();
    let mut bands: Vec<f64> = Vec::new();
    for speed in [40.0, 60.0, 80.0] {
        let text = scenario_text().replace("speed_kmh = 60.0", &format!("speed_kmh = {speed:.1}"));
        let scenario = parse_scenario(&path, &text).expect("scenario");
        let outcome = run_transit(&bridge, &scenario, &mut hashi_engine::progress::Silent).expect("transit");
        let acceleration =
            &outcome.columns.iter().find(|(name, _)| name == "midspan_acceleration").expect("acceleration").1;
        let (centres, levels) = octave_levels(acceleration, 1.0 / outcome.summary.time_step_s).expect("band levels");
        if centres.len() > bands.len() {
            bands = centres.clone();
        }
        groups.push((format!("{speed:.0} km/h"), centres, levels));
    }
    let chart = GroupedBarChart {
        title: "midspan acceleration: 1/3-octave band levels at three speeds".into(),
        x_label: hashi_output::labels::BAND_AXIS.into(),
        y_label: format!("band level at midspan ({})", hashi_output::labels::LEVEL_UNIT),
        categories: bands.iter().map(|f| nominal_frequency(*f)).collect(),
        groups: groups
            .into_iter()
            .map(|(name, centres, levels)| {
                let values = bands
                    .iter()
                    .map(|band| centres.iter().position(|c| c == band).map_or(f64::NAN, |i| levels[i]))
                    .collect();
                (name, values)
            })
            .collect(),
    };
    let comparison = work.join("comparison");
    std::fs::create_dir_all(&comparison).expect("folder");
    write_grouped_bar_chart(&chart, &comparison.join("octave_midspan_acceleration"), &[PlotFormat::Png])
        .expect("comparison plot");
    publish(&comparison, "octave_midspan_acceleration", "octave_comparison");
    // A small Monte Carlo study of the mid-span impact factor.
    let study_text = r#"
scenario = "kim2003-ch4-three-axle-transit.toml"
samples = 40
seed = 2003
[[variables]]
target = "vehicles[0].speed_kmh"
distribution = { kind = "truncated_normal", mean = 60.0, std = 15.0, lower = 30.0, upper = 100.0 }
[[variables]]
target = "road.roughness.seed"
[[variants]]
name = "random"
[assessment]
outputs = ["midspan"]
metric = "impact_factor"
"#;
    let study = parse_study(&root().join("examples/docs-images-study.toml"), study_text).expect("study");
    let mut samples = study.csv_header();
    for job in 0..study.job_count() {
        let outcome = study.run_job(&bridge, job).expect("sample");
        samples.push_str(&study.csv_row(&outcome));
    }
    let tables = study.tables(&samples).expect("tables");
    let variants: Vec<String> = study.variants.iter().map(|v| v.name.clone()).collect();
    let plots = work.join("study");
    write_study_plots(
        &tables,
        &study.assessment.outputs,
        study.assessment.metric,
        &study.assessment.codes,
        &variants,
        &plots,
        &[PlotFormat::Png],
    )
    .expect("study plots");
    publish(&plots, "histogram_midspan_random", "study_histogram");
    let _ = std::fs::remove_dir_all(&work);
}
