//! Plots written through the public API: the files exist, the SVG text carries the title, the
//! axis labels and the legend (and for a study's probability papers the points of its table), and bad or empty input is an error or an empty plot, never a
//! panic.

use std::path::{Path, PathBuf};

use hashi_core::eigen::{EigenOptions, ModeSelection, solve_eigen};
use hashi_core::fem::assemble;
use hashi_engine::study::parse_study;
use hashi_input::model_file::{ValidatedModel, load_model_file, parse_model_file};
use hashi_output::plots::{
    GroupedBarChart, PlotError, PlotFormat, ScatterChart, ScatterGroup, StraightLine, write_grouped_bar_chart,
    write_mode_shape_plots, write_scatter_chart, write_study_plots,
};

const BOTH: [PlotFormat; 2] = [PlotFormat::Png, PlotFormat::Svg];

fn output_directory(name: &str) -> PathBuf {
    let directory = std::env::temp_dir().join(format!("hashi-plots-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).expect("temporary folder");
    directory
}

/// Removes a test's folder, unless `HASHI_KEEP_PLOTS` is set (to look at the plots).
fn clean_up(directory: &Path) {
    if std::env::var_os("HASHI_KEEP_PLOTS").is_none() {
        let _ = std::fs::remove_dir_all(directory);
    }
}

/// The files are a PNG (by its signature) and an SVG; returns the SVG text.
fn check_files(written: &[PathBuf], stem: &Path) -> String {
    assert_eq!(written, [stem.with_extension("png"), stem.with_extension("svg")]);
    let png = std::fs::read(stem.with_extension("png")).expect("png written");
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "not a PNG");
    let svg = std::fs::read_to_string(stem.with_extension("svg")).expect("svg written");
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "not an SVG");
    svg
}

/// Whether the SVG has a text element of exactly `text` (plotters writes it on a line of its own).
fn has_text(svg: &str, text: &str) -> bool {
    svg.lines().any(|line| line.trim() == text)
}

fn scatter() -> ScatterChart {
    ScatterChart {
        title: "DIF against DLC".into(),
        x_label: "dynamic load coefficient (-)".into(),
        y_label: "DIF - 1 (-)".into(),
        groups: vec![
            ScatterGroup {
                label: "girder 1, r = 0.91".into(),
                x: vec![0.05, 0.1, 0.15, 0.2, f64::NAN],
                y: vec![0.11, 0.19, 0.32, 0.41, 0.3],
                fit: Some(StraightLine { intercept: 0.0, slope: 2.0 }),
            },
            ScatterGroup {
                label: "girder 2, r = 0.80".into(),
                x: vec![0.07, 0.12, 0.18],
                y: vec![0.09, f64::INFINITY, 0.25],
                fit: Some(StraightLine { intercept: -0.02, slope: 1.5 }),
            },
            ScatterGroup { label: "no fit".into(), x: vec![0.1], y: vec![0.5], fit: None },
        ],
    }
}

#[test]
fn scatter_chart_has_markers_lines_labels_and_legend() {
    let directory = output_directory("scatter");
    let stem = directory.join("scatter");
    let written = write_scatter_chart(&scatter(), &stem, &BOTH).expect("written");
    let svg = check_files(&written, &stem);
    for text in [
        "DIF against DLC",
        "dynamic load coefficient (-)",
        "DIF - 1 (-)",
        "girder 1, r = 0.91",
        "girder 2, r = 0.80",
        "no fit",
    ] {
        assert!(svg.contains(text), "`{text}` missing from the SVG");
    }
    // Markers: circles for the first group (4 finite points + the legend's), triangles (polygons)
    // for the second; the two fitted lines are polylines.
    assert!(svg.matches("<circle").count() >= 5, "{} circles", svg.matches("<circle").count());
    assert!(svg.matches("<polyline").count() >= 2);
    clean_up(&directory);
}

#[test]
fn scatter_chart_of_nothing_is_an_empty_plot() {
    let directory = output_directory("scatter-empty");
    let mut chart = scatter();
    chart.groups.iter_mut().for_each(|group| {
        group.x.iter_mut().for_each(|x| *x = f64::NAN);
        group.fit = Some(StraightLine { intercept: f64::NAN, slope: 1.0 });
    });
    write_scatter_chart(&chart, &directory.join("nan"), &BOTH).expect("an empty plot");
    chart.groups.clear();
    write_scatter_chart(&chart, &directory.join("none"), &BOTH).expect("an empty plot");
    clean_up(&directory);
}

fn bars(categories: usize) -> GroupedBarChart {
    let names: Vec<String> = (0..categories).map(|k| format!("node {}", k + 1)).collect();
    GroupedBarChart {
        title: "vibration reduction level per node".into(),
        x_label: "output node".into(),
        y_label: "VRL (dB)".into(),
        groups: vec![
            ("tuned mass damper".into(), (0..categories).map(|k| 3.0 - k as f64).collect()),
            ("smoother road".into(), (0..categories).map(|k| if k == 1 { f64::NAN } else { 1.5 }).collect()),
        ],
        categories: names,
    }
}

#[test]
fn grouped_bar_chart_has_categories_and_legend() {
    let directory = output_directory("bars");
    let stem = directory.join("bars");
    let written = write_grouped_bar_chart(&bars(5), &stem, &BOTH).expect("written");
    let svg = check_files(&written, &stem);
    for text in ["vibration reduction level per node", "VRL (dB)", "output node", "tuned mass damper", "smoother road"]
    {
        assert!(svg.contains(text), "`{text}` missing from the SVG");
    }
    for k in 1..=5 {
        assert!(has_text(&svg, &format!("node {k}")), "category `node {k}` missing");
    }
    // 5 + 4 bars, two legend boxes, the legend's frame and the plot's background.
    assert!(svg.matches("<rect").count() >= 11);
    // Many categories: labels written vertically, all present.
    let stem = directory.join("many");
    let svg = check_files(&write_grouped_bar_chart(&bars(30), &stem, &BOTH).expect("written"), &stem);
    assert!(has_text(&svg, "node 1") && has_text(&svg, "node 30") && svg.contains("rotate(90"));
    clean_up(&directory);
}

#[test]
fn grouped_bar_chart_refuses_mismatched_groups_and_draws_nothing_quietly() {
    let directory = output_directory("bars-bad");
    let mut chart = bars(3);
    chart.groups[1].1.pop();
    match write_grouped_bar_chart(&chart, &directory.join("bad"), &BOTH) {
        Err(PlotError::Data { message, .. }) => assert!(message.contains("smoother road"), "{message}"),
        other => panic!("expected a data error, got {other:?}"),
    }
    // All NaN, no categories, no groups: empty plots.
    let mut chart = bars(3);
    chart.groups.iter_mut().for_each(|(_, values)| values.iter_mut().for_each(|v| *v = f64::NAN));
    write_grouped_bar_chart(&chart, &directory.join("nan"), &BOTH).expect("an empty plot");
    let chart = GroupedBarChart { categories: Vec::new(), groups: vec![("a".into(), Vec::new())], ..bars(0) };
    write_grouped_bar_chart(&chart, &directory.join("empty"), &BOTH).expect("an empty plot");
    let chart = GroupedBarChart { groups: Vec::new(), ..bars(2) };
    write_grouped_bar_chart(&chart, &directory.join("no-groups"), &BOTH).expect("an empty plot");
    clean_up(&directory);
}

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
[[outputs]]
name = "midspan"
x_m = 10.0
"#;

const STUDY: &str = r#"
scenario = "scenario.toml"
samples = 13
seed = 7
[[variables]]
target = "vehicles[0].speed_kmh"
distribution = { kind = "lognormal", mean = 60.0, std = 10.0 }
[[variants]]
name = "random"
[[variants]]
name = "heavy and slow"
set = { "vehicles[0].speed_kmh" = 40.0 }
"#;

/// The study plots of a synthetic samples table (13 samples of two variants; the second has
/// values ≤ 0, so no lognormal paper): histograms, the three papers of the first variant and
/// two of the second, one convergence plot with the running mean and standard deviation. Each
/// paper's SVG has one marker per sample (13 circles + 1 in the legend), the reduced variate's
/// name and the probability axis; the convergence SVG names both statistics.
#[test]
fn study_plots_have_probability_papers_and_running_statistics() {
    let directory = output_directory("study");
    std::fs::write(directory.join("scenario.toml"), SCENARIO).expect("scenario written");
    let study = parse_study(&directory.join("study.toml"), STUDY).expect("study");
    let header = study.csv_header();
    let columns: Vec<&str> = header.trim_end().split(',').collect();
    let impact = columns.iter().position(|c| *c == "midspan_impact_factor").expect("column");
    let mut text = header.clone();
    for k in 0..13 {
        let random = 0.2 + 0.07 * (1.3 * k as f64).sin() + 0.01 * k as f64;
        let slow = 0.05 * (0.9 * k as f64).cos() + 0.01;
        for (variant, value) in [("random", random), ("heavy and slow", slow)] {
            let mut fields = vec![String::new(); columns.len()];
            fields[0] = k.to_string();
            fields[1] = variant.to_string();
            fields[impact] = format!("{value}");
            text.push_str(&(fields.join(",") + "\n"));
        }
    }
    let tables = study.tables(&text).expect("tables");
    let variants: Vec<String> = study.variants.iter().map(|v| v.name.clone()).collect();
    let plots = directory.join("plots");
    let written = write_study_plots(
        &tables,
        &study.assessment.outputs,
        study.assessment.metric,
        &study.assessment.codes,
        &variants,
        &plots,
        &BOTH,
    )
    .expect("written");
    let mut names: Vec<String> =
        written.iter().filter_map(|p| p.file_name()).map(|n| n.to_string_lossy().into_owned()).collect();
    names.sort();
    let expected = [
        "convergence_midspan",
        "histogram_midspan_heavy_and_slow",
        "histogram_midspan_random",
        "probability_paper_midspan_heavy_and_slow_extreme_type_i",
        "probability_paper_midspan_heavy_and_slow_normal",
        "probability_paper_midspan_random_extreme_type_i",
        "probability_paper_midspan_random_lognormal",
        "probability_paper_midspan_random_normal",
    ];
    let mut expected: Vec<String> =
        expected.iter().flat_map(|stem| [format!("{stem}.png"), format!("{stem}.svg")]).collect();
    expected.sort();
    assert_eq!(names, expected);
    for (stem, variate) in [
        ("probability_paper_midspan_random_normal", "standard normal variate Φ⁻¹(p) (–)"),
        ("probability_paper_midspan_random_lognormal", "standard normal variate Φ⁻¹(p) (–)"),
        ("probability_paper_midspan_random_extreme_type_i", "reduced variate −ln(−ln p) (–)"),
    ] {
        let svg =
            check_files(&[plots.join(format!("{stem}.png")), plots.join(format!("{stem}.svg"))], &plots.join(stem));
        for text in [
            variate,
            "midspan: impact factor Y_dyn/Y_st − 1 (–)",
            "non-exceedance probability p (–)",
            "samples at i/(n + 1)",
            "0.5",
        ] {
            assert!(svg.contains(text) || has_text(&svg, text), "`{text}` missing from {stem}");
        }
        assert_eq!(svg.matches("<circle").count(), 14, "{stem}");
    }
    let svg = std::fs::read_to_string(plots.join("convergence_midspan.svg")).expect("convergence");
    for text in ["random: mean", "random: standard deviation", "heavy and slow: standard deviation"] {
        assert!(has_text(&svg, text), "`{text}` missing from the convergence plot");
    }
    clean_up(&directory);
}

/// Writes the mode-shape views of the lowest 3 modes of `model` (with `count` = 5, so the count
/// is capped by the modes given) and returns the SVG texts. Each view has its title with the
/// frequency (4 decimals, Hz) and label, the three axis names, and two polylines per cell (the
/// undeformed and the displaced mesh).
fn mode_views(model: &ValidatedModel, name: &str) -> Vec<String> {
    let system = assemble(model.bridge.model()).expect("assembles");
    let options = EigenOptions { selection: ModeSelection::Lowest(3), ..Default::default() };
    let solution = solve_eigen(system.stiffness.as_ref(), system.mass.as_ref(), &options).expect("modes");
    let frequencies = solution.frequencies_hz();
    let labels: Vec<String> = (0..3).map(|k| format!("label {k}")).collect();
    let directory = output_directory(name);
    let written = write_mode_shape_plots(
        &model.bridge,
        &system.dofs,
        solution.shapes.as_ref(),
        &frequencies,
        &labels,
        5,
        &directory,
        &BOTH,
    )
    .expect("written");
    assert_eq!(written.len(), 6);
    let cells = model.bridge.model().shells.len() + model.bridge.model().beams.len();
    let mut texts = Vec::new();
    for mode in 1..=3 {
        let stem = directory.join(format!("mode_{mode:02}"));
        let svg = check_files(&written[2 * mode - 2..2 * mode], &stem);
        let title = format!("mode {mode}: f = {:.4} Hz (label {})", frequencies[mode - 1], mode - 1);
        for text in [title.as_str(), "x (m)", "y (m)", "z (m)"] {
            assert!(has_text(&svg, text), "`{text}` missing from {name} mode {mode}");
        }
        assert!(svg.matches("<polyline").count() >= 2 * cells, "{name} mode {mode}: too few polylines");
        texts.push(svg);
    }
    // Mismatched shapes are an error, not a panic.
    let error = write_mode_shape_plots(
        &model.bridge,
        &system.dofs,
        solution.shapes.as_ref(),
        &[1.0; 9],
        &[],
        1,
        &directory,
        &BOTH,
    );
    assert!(matches!(error, Err(PlotError::Data { .. })), "{error:?}");
    clean_up(&directory);
    texts
}

#[test]
fn mode_shapes_of_a_beam_bridge_are_drawn() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let model = load_model_file(&root.join("examples/kim2003-ch4-girder-beam.toml")).expect("model");
    mode_views(&model, "modes-beam");
}

#[test]
fn mode_shapes_of_a_shell_plate_are_drawn() {
    let source = r#"
title = "Gmsh plate"
[bridge.mesh]
file = "plate_triangles.msh"
[[bridge.mesh.shells]]
group = "plate"
thickness_m = 0.002
material = { youngs_modulus_pa = 2.1e11, poisson_ratio = 0.3, density_kg_per_m3 = 7850.0 }
[[bridge.mesh.supports]]
group = "edges_x"
kind = "pin"
[[bridge.mesh.supports]]
group = "edges_y"
kind = "pin"
"#;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../hashi-engine/tests/data/model.toml");
    let model = parse_model_file(&path, source).expect("model");
    mode_views(&model, "modes-plate");
}
