//! Plots and `hashi report`: the teaching example run into a folder writes valid PNG and SVG
//! plots with unit-bearing axis labels; `hashi report` writes a self-contained report.html whose
//! tables hold exactly summary.json's numbers and whose images are the plots; a small study gets
//! its histograms and running means and a report with its variant table.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use base64::Engine as _;

fn hashi(arguments: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hashi")).args(arguments).output().expect("hashi runs")
}

fn run_ok(arguments: &[&str]) -> Output {
    let output = hashi(arguments);
    assert!(
        output.status.success(),
        "hashi {arguments:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

fn scratch(name: &str) -> PathBuf {
    let directory = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report").join(name);
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).unwrap();
    directory
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name)
}

/// Checks a PNG file: signature, 2000 x 1200 (1000 x 600 logical pixels at 2x), decodes, and is not blank (some pixels far from
/// white, and more than two colours).
fn check_png(path: &Path) {
    check_png_of(path, (2000, 1200));
}

/// [`check_png`] for an image of `size` device pixels (an acceleration's history over its
/// running level is two charts high: 2000 x 2400).
fn check_png_of(path: &Path, size: (u32, u32)) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    let image = image::load_from_memory(&bytes).unwrap().to_rgb8();
    assert_eq!((image.width(), image.height()), size, "{}", path.display());
    let dark = image.pixels().filter(|p| p.0.iter().map(|c| *c as u32).sum::<u32>() < 3 * 128).count();
    assert!(dark > 2000, "{}: only {dark} dark pixels", path.display());
    let mut colours: Vec<[u8; 3]> = image.pixels().map(|p| p.0).collect();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 2, "{}", path.display());
}

/// Parses an SVG file as XML; returns the texts of its `<text>` elements.
fn svg_texts(path: &Path) -> Vec<String> {
    let source = std::fs::read_to_string(path).unwrap();
    let mut reader = quick_xml::Reader::from_str(&source);
    let mut texts = Vec::new();
    let mut inside_text = false;
    let mut root = None;
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Start(element)) => {
                let name = String::from_utf8_lossy(element.name().as_ref()).into_owned();
                root.get_or_insert(name.clone());
                inside_text = name == "text";
            }
            Ok(quick_xml::events::Event::Text(content)) if inside_text => {
                texts.push(content.unescape().unwrap().trim().to_string());
            }
            Ok(quick_xml::events::Event::End(_)) => inside_text = false,
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(_) => {}
            Err(error) => panic!("{}: not XML at {}: {error}", path.display(), reader.buffer_position()),
        }
    }
    assert_eq!(root.as_deref(), Some("svg"), "{}", path.display());
    texts
}

/// The `data-value` numbers of the table row headed `name` in table `id`.
fn row_values(html: &str, id: &str, name: &str) -> Vec<f64> {
    let table_start = html.find(&format!("<table id=\"{id}\">")).unwrap_or_else(|| panic!("no table {id}"));
    let table = &html[table_start..table_start + html[table_start..].find("</table>").unwrap()];
    let header = format!("<tr><th scope=\"row\">{name}</th>");
    let row_start = table.find(&header).unwrap_or_else(|| panic!("no row {name} in table {id}"));
    let row = &table[row_start..row_start + table[row_start..].find("</tr>").unwrap()];
    row.split("data-value=\"").skip(1).map(|part| part[..part.find('"').unwrap()].parse::<f64>().unwrap()).collect()
}

const OUTPUT_FIELDS: [&str; 14] = [
    "x_m",
    "y_m",
    "max_dynamic",
    "min_dynamic",
    "static_extreme",
    "dynamic_extreme",
    "dif",
    "impact_factor",
    "rms",
    "vl_db",
    "oal_db",
    "dominant_frequency_hz",
    "inertia_rms",
    "inertia_max_abs",
];

#[test]
fn teaching_run_writes_plots_and_report_holds_the_summary() {
    let directory = scratch("teaching");
    let out = directory.join("run");
    let scenario = example("teaching-sprung-mass-beam.toml");
    run_ok(&["run", text(&scenario), "--out", text(&out)]);
    let plots = out.join("plots");
    let expected = [
        ("history_midspan", vec!["time (s)", "vertical displacement at midspan (m)", "dynamic", "static"]),
        (
            "history_midspan_acceleration",
            vec!["time (s)", "vertical acceleration at midspan (m/s²)", "running level (dB re 10⁻⁵ m/s²)"],
        ),
        (
            "psd_midspan_acceleration",
            vec!["frequency (Hz)", "PSD of the vertical acceleration at midspan ((m/s²)²/Hz)"],
        ),
        ("fourier_midspan_acceleration", vec!["frequency (Hz)", "Fourier amplitude at midspan (m/s²)"]),
        (
            "octave_midspan_acceleration",
            vec!["1/3-octave band centre (Hz)", "band level at midspan (dB re 10⁻⁵ m/s²)", "3.15"],
        ),
        ("wheels_sprung_mass", vec!["time (s)", "wheel load, compression positive (kN)"]),
        ("mode_01", vec!["x (m)", "y (m)", "z (m)"]),
    ];
    for (stem, labels) in &expected {
        let stacked = *stem == "history_midspan_acceleration";
        check_png_of(&plots.join(format!("{stem}.png")), if stacked { (2000, 2400) } else { (2000, 1200) });
        let texts = svg_texts(&plots.join(format!("{stem}.svg")));
        for label in labels {
            assert!(texts.iter().any(|t| t == label), "{stem}.svg has no text `{label}`: {texts:?}");
        }
    }
    // The PSD's axes are logarithmic: decade ticks 1, 10 and 100 Hz.
    let psd = svg_texts(&plots.join("psd_midspan_acceleration.svg"));
    for decade in ["1", "10", "100"] {
        assert!(psd.iter().any(|t| t == decade), "no {decade} Hz tick: {psd:?}");
    }
    let copied = std::fs::read_to_string(out.join("inputs/teaching-sprung-mass-beam.toml")).unwrap();
    assert_eq!(copied, std::fs::read_to_string(&scenario).unwrap());

    let printed = run_ok(&["report", text(&out)]);
    assert!(String::from_utf8_lossy(&printed.stdout).contains("report.html"));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let outputs = summary["outputs"].as_object().unwrap();
    assert_eq!(outputs.len(), 2);
    for (name, output) in outputs {
        let expected: Vec<f64> =
            OUTPUT_FIELDS.iter().filter_map(|key| output.get(*key)).map(|v| v.as_f64().unwrap()).collect();
        assert!(expected.len() >= 6, "{name}: {expected:?}");
        assert_eq!(row_values(&html, "outputs", name), expected, "output {name}");
    }
    // The numbers are summary.json's text, not a re-rounded parse of it.
    let summary_text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let table_start = html.find("<table id=\"outputs\">").unwrap();
    let table = &html[table_start..table_start + html[table_start..].find("</table>").unwrap()];
    for part in table.split("data-value=\"").skip(1) {
        let value = &part[..part.find('"').unwrap()];
        let in_summary =
            summary_text.contains(&format!(": {value},")) || summary_text.contains(&format!(": {value}\n"));
        assert!(in_summary, "data-value {value} is not in summary.json");
    }
    let wheel = &summary["wheels"][0];
    let expected: Vec<f64> = ["static_load_n", "max_load_n", "min_load_n", "dlc", "lift_off_steps"]
        .iter()
        .map(|key| wheel[*key].as_f64().unwrap())
        .collect();
    assert_eq!(row_values(&html, "wheels", "sprung mass / tyre"), expected);
    for header in ["DIF", "impact factor", "VL (dB)", "OAL (dB)", "DLC", "lift-off steps"] {
        assert!(html.contains(&format!("<th>{header}</th>")), "no column {header}");
    }
    // Every PNG is embedded, byte for byte; no file is referenced from outside the page.
    let embedded: Vec<Vec<u8>> = html
        .split("src=\"data:image/png;base64,")
        .skip(1)
        .map(|part| base64::engine::general_purpose::STANDARD.decode(&part[..part.find('"').unwrap()]).unwrap())
        .collect();
    assert_eq!(embedded.len(), expected_pngs(&plots));
    assert!(embedded.contains(&std::fs::read(plots.join("psd_midspan_acceleration.png")).unwrap()));
    assert!(!html.contains("src=\"plots/"));
    assert!(html.matches("href=\"").count() == html.matches("href=\"#").count(), "only links within the page");
    // Sections a reader expects, listed in a table of contents, each figure captioned in words
    // (the manifest of the run: nothing else in plots/ is shown).
    for (id, heading) in [
        ("what-was-run", "What was run"),
        ("time-histories", "Time histories"),
        ("spectra-and-levels", "Spectra and vibration levels"),
        ("wheel-loads-plots", "Wheel loads"),
        ("modes", "Mode shapes"),
        ("input-files", "Input files"),
    ] {
        assert!(html.contains(&format!("<h2 id=\"{id}\">{heading}</h2>")), "no section {heading}");
        assert!(html.contains(&format!("<li><a href=\"#{id}\">{heading}</a></li>")), "{heading} not in the contents");
    }
    assert!(html.contains("<figcaption>Time history of the vertical displacement at midspan (m), with its static counterpart dashed where it has one <span class=\"file\">(plots/history_midspan.png)</span></figcaption>"));
    assert!(html.contains("<figcaption>Power spectral density of the vertical acceleration at midspan (m/s²)"));
    // Inputs, version and seed.
    assert!(html.contains("title = &quot;Teaching: sprung mass over a simply supported beam with a bump&quot;"));
    assert!(
        html.contains(&format!("<span id=\"hashi-version\">{}</span>", summary["hashi_version"].as_str().unwrap()))
    );
    assert!(html.contains("<span id=\"seed\">none (no random road in the scenario)</span>"));

    // --no-plots writes none.
    let bare = directory.join("bare");
    run_ok(&["run", text(&scenario), "--out", text(&bare), "--no-plots"]);
    assert!(!bare.join("plots").exists());
    run_ok(&["report", text(&bare)]);
    assert!(std::fs::read_to_string(bare.join("report.html")).unwrap().contains("<p>No plots (written by"));
    // A plot another program (or an older run) left in plots/ is not the run's: not shown.
    std::fs::create_dir_all(bare.join("plots")).unwrap();
    std::fs::copy(plots.join("psd_midspan_acceleration.png"), bare.join("plots/stale.png")).unwrap();
    run_ok(&["report", text(&bare)]);
    let html = std::fs::read_to_string(bare.join("report.html")).unwrap();
    assert!(!html.contains("stale.png") && !html.contains("data:image/png"), "a file outside the manifest is shown");
}

fn expected_pngs(plots: &Path) -> usize {
    std::fs::read_dir(plots)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "png"))
        .count()
}

const STUDY_SCENARIO: &str = r#"
title = "report test: sprung mass on a rough road"
[bridge.continuous_beam]
spans_m = [30.0]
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
[modes]
up_to_hz = 30.0
[damping]
uniform = 0.02
[[vehicles]]
name = "sprung mass"
speed_kmh = 72.0
start_m = -2.0
model = { kind = "sprung_mass", mass_kg = 5000.0, stiffness_n_per_m = 2.0e6, damping_n_s_per_m = 2.0e4 }
[road]
spacing_m = 0.05
roughness = { iso_class = "B", seed = 1, tracks = "identical" }
[analysis]
time_step_s = 0.002
run_out_s = 0.1
[[outputs]]
name = "midspan"
x_m = 15.0
"#;

const STUDY: &str = r#"
title = "report test study"
scenario = "scenario.toml"
samples = 12
seed = 7
[[variables]]
name = "speed_kmh"
target = "vehicles[0].speed_kmh"
distribution = { kind = "truncated_normal", mean = 72.0, std = 8.0, lower = 40.0, upper = 100.0 }
[[variables]]
name = "road_seed"
target = "road.roughness.seed"
[[variants]]
name = "random"
[[variants]]
name = "smooth"
without_roughness = true
[assessment]
span_m = 30.0
codes = ["aashto"]
"#;

#[test]
fn study_writes_histograms_and_running_means_and_its_report() {
    let directory = scratch("study");
    std::fs::write(directory.join("scenario.toml"), STUDY_SCENARIO).unwrap();
    std::fs::write(directory.join("study.toml"), STUDY).unwrap();
    let out = directory.join("out");
    run_ok(&["mcs", text(&directory.join("study.toml")), "--out", text(&out), "--threads", "1"]);
    let plots = out.join("plots");
    for stem in ["histogram_midspan_random", "histogram_midspan_smooth", "convergence_midspan"] {
        check_png(&plots.join(format!("{stem}.png")));
        svg_texts(&plots.join(format!("{stem}.svg")));
    }
    let histogram = svg_texts(&plots.join("histogram_midspan_random.svg"));
    assert!(histogram.iter().any(|t| t == "samples per bin (count)"), "{histogram:?}");
    assert!(histogram.iter().any(|t| t.starts_with("midspan: impact factor")), "{histogram:?}");
    let convergence = svg_texts(&plots.join("convergence_midspan.svg"));
    assert!(
        convergence.iter().any(|t| t == "random: mean")
            && convergence.iter().any(|t| t == "smooth: standard deviation")
    );
    assert!(out.join("inputs/study.toml").exists() && out.join("inputs/scenario.toml").exists());

    run_ok(&["report", text(&out)]);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for (index, variant) in summary["variants"].as_array().unwrap().iter().enumerate() {
        let statistics = &variant["outputs"]["midspan"]["statistics"];
        let expected: Vec<f64> =
            ["count", "mean", "std", "min", "max"].iter().map(|key| statistics[*key].as_f64().unwrap()).collect();
        assert_eq!(expected[0], 12.0);
        assert_eq!(row_values(&html, &format!("variant-{index}-outputs"), "midspan"), expected);
    }
    assert!(html.contains("<span id=\"seed\">7</span>"));
    assert!(html.contains("<h3>inputs/study.toml</h3>") && html.contains("<h3>inputs/scenario.toml</h3>"));
    // Every PNG of plots/ is in the page: the two histograms, the convergence plot and the
    // probability papers (the smooth variant has no lognormal paper: some of its values are ≤ 0).
    let pngs = std::fs::read_dir(&plots)
        .unwrap()
        .filter(|entry| entry.as_ref().unwrap().path().extension().is_some_and(|e| e == "png"))
        .count();
    assert!(plots.join("probability_paper_midspan_random_lognormal.png").exists());
    assert_eq!(pngs, 8);
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), pngs);
}

#[test]
fn report_of_a_folder_without_a_summary_names_the_file() {
    let directory = scratch("empty");
    let output = hashi(&["report", text(&directory)]);
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("summary.json"), "{message}");
    std::fs::write(directory.join("summary.json"), "{\"title\": \"x\"}").unwrap();
    let message = String::from_utf8_lossy(&hashi(&["report", text(&directory)]).stderr).into_owned();
    assert!(message.contains("neither a run summary"), "{message}");
}
