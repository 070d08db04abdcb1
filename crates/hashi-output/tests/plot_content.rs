//! What each plot kind says, read back from its SVG: axis labels with units, tick values
//! written once per axis format (no `e-17`, true minus signs), legend entries, and legends
//! outside the plotted data (the legend box, the only rectangle stroked #787878, does not meet
//! the extent of the plotted curves or markers).

use std::path::{Path, PathBuf};

use hashi_output::plots::{
    Band, GroupedBarChart, HeatMap, Histogram, LineChart, PlotFormat, Reference, ScatterChart, ScatterGroup, Series,
    StraightLine, write_grouped_bar_chart, write_heat_map, write_histogram, write_line_chart, write_scatter_chart,
};

fn directory(name: &str) -> PathBuf {
    let directory = std::env::temp_dir().join(format!("hashi-plot-content-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).expect("temporary folder");
    directory
}

fn clean_up(directory: &Path) {
    if std::env::var_os("HASHI_KEEP_PLOTS").is_none() {
        let _ = std::fs::remove_dir_all(directory);
    }
}

/// The value of attribute `name` in an SVG element's text.
fn attribute<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let start = element.find(&format!(" {name}=\""))? + name.len() + 3;
    let end = element[start..].find('"')? + start;
    Some(&element[start..end])
}

fn number(element: &str, name: &str) -> f64 {
    attribute(element, name).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN)
}

/// The elements `<tag …>` of an SVG text.
fn elements<'a>(svg: &'a str, tag: &str) -> Vec<&'a str> {
    let open = format!("<{tag} ");
    svg.match_indices(&open).map(|(at, _)| &svg[at..at + svg[at..].find('>').unwrap_or(0) + 1]).collect()
}

/// The texts of the SVG's `<text>` elements.
fn svg_texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(at) = rest.find("<text") {
        let after = &rest[at..];
        let (Some(open), Some(close)) = (after.find('>'), after.find("</text>")) else { break };
        out.push(after[open + 1..close].trim().replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">"));
        rest = &after[close..];
    }
    out
}

/// A rectangle (left, top, right, bottom) in pixels.
type Box = (f64, f64, f64, f64);

/// The legend boxes: the rectangles stroked in the legend's border colour.
fn legend_boxes(svg: &str) -> Vec<Box> {
    elements(svg, "rect")
        .into_iter()
        .filter(|r| attribute(r, "stroke") == Some("#787878"))
        .map(|r| {
            let (x, y) = (number(r, "x"), number(r, "y"));
            (x, y, x + number(r, "width"), y + number(r, "height"))
        })
        .collect()
}

/// The points of the polylines with at least `least` points (curves, not legend swatches).
fn curve_points(svg: &str, least: usize) -> Vec<(f64, f64)> {
    elements(svg, "polyline")
        .into_iter()
        .filter_map(|p| attribute(p, "points"))
        .map(|points| {
            points
                .split_whitespace()
                .filter_map(|pair| {
                    let (x, y) = pair.split_once(',')?;
                    Some((x.parse().ok()?, y.parse().ok()?))
                })
                .collect::<Vec<(f64, f64)>>()
        })
        .filter(|points| points.len() >= least)
        .flatten()
        .collect()
}

fn extent(points: &[(f64, f64)]) -> Box {
    points.iter().fold((f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY), |b, p| {
        (b.0.min(p.0), b.1.min(p.1), b.2.max(p.0), b.3.max(p.1))
    })
}

fn overlaps(a: Box, b: Box) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

fn inside(point: (f64, f64), b: Box) -> bool {
    point.0 >= b.0 && point.0 <= b.2 && point.1 >= b.1 && point.1 <= b.3
}

/// Written as PNG and SVG; returns the SVG text.
fn svg_of(written: &[PathBuf]) -> String {
    assert_eq!(written.len(), 2);
    let png = std::fs::read(&written[0]).expect("png");
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
    std::fs::read_to_string(&written[1]).expect("svg")
}

const BOTH: [PlotFormat; 2] = [PlotFormat::Png, PlotFormat::Svg];

/// No tick or other number is written with an exponent or a hyphen for a minus.
fn assert_clean_numbers(texts: &[String]) {
    for text in texts {
        let numeric = text.chars().all(|c| c.is_ascii_digit() || ".−×⁰¹²³⁴⁵⁶⁷⁸⁹⁻e-".contains(c));
        if numeric {
            assert!(!text.contains('e') && !text.contains('-'), "tick `{text}`");
        }
    }
}

/// A history crossing zero: the vertical ticks include `0` and `−0.2`, never `e-17`; the
/// legend of three series and the static reference is right of the curves.
#[test]
fn line_chart_ticks_and_legend_outside_the_curves() {
    let directory = directory("lines");
    let times: Vec<f64> = (0..400).map(|k| k as f64 * 0.005).collect();
    let series: Vec<Series> = (0..3)
        .map(|s| Series {
            label: format!("part {s}"),
            x: times.clone(),
            y: times.iter().map(|t| 0.3 * (7.0 * t + s as f64).sin() - 0.1 + 0.1 * s as f64).collect(),
            reference: (s == 0).then(|| Reference { label: "static value".into(), value: -0.1 }),
            band: None,
        })
        .collect();
    let chart = LineChart {
        title: "G1 mid: vertical displacement".into(),
        x_label: "time (s)".into(),
        y_label: "vertical displacement at G1 mid (m)".into(),
        x_logarithmic: false,
        y_logarithmic: false,
        series,
    };
    let svg = svg_of(&write_line_chart(&chart, &directory.join("history"), &BOTH).expect("written"));
    let texts = svg_texts(&svg);
    for text in [
        "time (s)",
        "vertical displacement at G1 mid (m)",
        "part 0",
        "part 2",
        "static value (dashed)",
        "0",
        "−0.2",
        "0.2",
        "1.0",
    ] {
        assert!(texts.iter().any(|t| t == text), "`{text}` missing: {texts:?}");
    }
    assert_clean_numbers(&texts);
    let legends = legend_boxes(&svg);
    assert_eq!(legends.len(), 1);
    let curves = extent(&curve_points(&svg, 20));
    assert!(curves.2 > curves.0, "no curves found");
    assert!(!overlaps(legends[0], curves), "legend {:?} over the curves {curves:?}", legends[0]);
    clean_up(&directory);
}

/// Six tyres: six panels on shared axes, each captioned with its tyre and the static load, the
/// axis descriptions once, no legend box.
#[test]
fn many_series_become_small_multiples() {
    let directory = directory("panels");
    let times: Vec<f64> = (0..200).map(|k| k as f64 * 0.01).collect();
    let series: Vec<Series> = (0..6)
        .map(|s| Series {
            label: format!("axle {} {}", s / 2 + 1, if s % 2 == 0 { "left" } else { "right" }),
            x: times.clone(),
            y: times.iter().map(|t| 40.0 + 5.0 * (9.0 * t + s as f64).sin()).collect(),
            reference: Some(Reference { label: "static load".into(), value: 40.0 }),
            band: None,
        })
        .collect();
    let chart = LineChart {
        title: "truck: wheel loads".into(),
        x_label: "time (s)".into(),
        y_label: "wheel load, compression positive (kN)".into(),
        x_logarithmic: false,
        y_logarithmic: false,
        series,
    };
    let svg = svg_of(&write_line_chart(&chart, &directory.join("wheels"), &BOTH).expect("written"));
    let texts = svg_texts(&svg);
    for s in ["axle 1 left", "axle 3 right"] {
        let caption = format!("{s} (dashed: static load)");
        assert!(texts.contains(&caption), "`{caption}` missing");
    }
    assert_eq!(texts.iter().filter(|t| *t == "time (s)").count(), 1, "shared");
    assert_eq!(texts.iter().filter(|t| *t == "wheel load, compression positive (kN)").count(), 1, "shared");
    assert!(legend_boxes(&svg).is_empty());
    assert!(svg.contains("height=\"840\""), "taller for three rows");
    clean_up(&directory);
}

/// A log-log spectrum is labelled by decades, and a convergence plot carries its band.
#[test]
fn logarithmic_axes_and_bands() {
    let directory = directory("log");
    let x: Vec<f64> = (1..2000).map(|k| k as f64 * 0.05).collect();
    let y: Vec<f64> = x.iter().map(|f| 1e-3 / (1.0 + f * f)).collect();
    let chart = LineChart {
        title: "PSD".into(),
        x_label: "frequency (Hz)".into(),
        y_label: "PSD of the vertical acceleration at V2 ((m/s²)²/Hz)".into(),
        x_logarithmic: true,
        y_logarithmic: true,
        series: vec![Series { label: "V2".into(), x, y, ..Series::default() }],
    };
    let svg = svg_of(&write_line_chart(&chart, &directory.join("psd"), &BOTH).expect("written"));
    let texts = svg_texts(&svg);
    for text in ["10⁻⁷", "10⁻⁵", "10⁻³", "0.1", "1", "10"] {
        assert!(texts.iter().any(|t| t == text), "`{text}` missing: {texts:?}");
    }
    assert_clean_numbers(&texts);
    assert!(legend_boxes(&svg).is_empty(), "one series needs no legend");
    let counts: Vec<f64> = (1..=50).map(f64::from).collect();
    let chart = LineChart {
        title: "convergence".into(),
        x_label: "samples (count)".into(),
        y_label: "mean, standard deviation of DIF − 1 (–)".into(),
        x_logarithmic: false,
        y_logarithmic: false,
        series: vec![
            Series {
                label: "random: mean".into(),
                x: counts.clone(),
                y: counts.iter().map(|n| 0.2 + 0.05 / n).collect(),
                reference: None,
                band: Some(Band {
                    label: "random: mean ± 2 standard errors".into(),
                    half_widths: counts.iter().map(|n| 0.1 / n.sqrt()).collect(),
                }),
            },
            Series {
                label: "random: standard deviation".into(),
                x: counts.clone(),
                y: vec![0.05; 50],
                ..Series::default()
            },
        ],
    };
    let svg = svg_of(&write_line_chart(&chart, &directory.join("convergence"), &BOTH).expect("written"));
    let texts = svg_texts(&svg);
    assert!(texts.iter().any(|t| t == "random: mean ± 2 standard errors"), "{texts:?}");
    assert_eq!(elements(&svg, "polygon").len(), 1, "the band");
    let legend = legend_boxes(&svg)[0];
    assert!(!overlaps(legend, extent(&curve_points(&svg, 20))));
    clean_up(&directory);
}

/// The DLC–DIF scatter: the correlation coefficients in the legend, which no marker of the data
/// is under.
#[test]
fn scatter_legend_has_the_correlation_and_is_beside_the_markers() {
    let directory = directory("scatter");
    let chart = ScatterChart {
        title: "DIF against DLC".into(),
        x_label: "truck: mean dynamic load coefficient (–)".into(),
        y_label: "G1 mid: DIF − 1 (–)".into(),
        groups: vec![
            ScatterGroup {
                label: "60 km/h (r = 0.91, n = 5)".into(),
                x: vec![0.05, 0.1, 0.15, 0.2, 0.25],
                y: vec![0.11, 0.19, 0.32, 0.41, 0.52],
                fit: Some(StraightLine { intercept: 0.0, slope: 2.0 }),
            },
            ScatterGroup {
                label: "80 km/h (r = −0.20, n = 3)".into(),
                x: vec![0.07, 0.12, 0.18],
                y: vec![0.5, 0.45, 0.48],
                fit: None,
            },
        ],
    };
    let svg = svg_of(&write_scatter_chart(&chart, &directory.join("dlc_dif"), &BOTH).expect("written"));
    let texts = svg_texts(&svg);
    for text in ["60 km/h (r = 0.91, n = 5)", "80 km/h (r = −0.20, n = 3)", "G1 mid: DIF − 1 (–)"] {
        assert!(texts.iter().any(|t| t == text), "`{text}` missing: {texts:?}");
    }
    assert_clean_numbers(&texts);
    let legend = legend_boxes(&svg)[0];
    let circles: Vec<(f64, f64)> =
        elements(&svg, "circle").iter().map(|c| (number(c, "cx"), number(c, "cy"))).collect();
    assert_eq!(circles.len(), 6, "5 markers and the legend's");
    assert_eq!(circles.iter().filter(|c| inside(**c, legend)).count(), 1, "only the legend's marker in the legend");
    clean_up(&directory);
}

/// A histogram with its fitted density and two code values (vertical dashed lines): all named
/// in the legend, the legend right of the bars and the curve.
#[test]
fn histogram_with_a_fitted_density() {
    let directory = directory("histogram");
    let x: Vec<f64> = (0..=80).map(|k| 0.05 + 0.25 * k as f64 / 80.0).collect();
    let y = x.iter().map(|v| 30.0 * (-0.5 * ((v - 0.17) / 0.04f64).powi(2)).exp()).collect();
    let chart = Histogram {
        title: "G1 mid, variant random: 100 samples".into(),
        x_label: "G1 mid: DIF − 1 (–)".into(),
        edges: (0..=10).map(|k| 0.05 + 0.025 * k as f64).collect(),
        counts: vec![1, 3, 8, 15, 22, 20, 15, 9, 5, 2],
        fit: Some(Series { label: "normal fit, μ = 0.170, σ = 0.0400".into(), x, y, ..Series::default() }),
        code_values: vec![
            Reference { label: "AASHTO Standard 0.300".into(), value: 0.3 },
            Reference { label: "JSHB 0.250".into(), value: 0.25 },
        ],
    };
    let svg = svg_of(&write_histogram(&chart, &directory.join("histogram"), &BOTH).expect("written"));
    let texts = svg_texts(&svg);
    for text in [
        "samples (100)",
        "normal fit, μ = 0.170, σ = 0.0400",
        "samples per bin (count)",
        "0.10",
        "0.20",
        "AASHTO Standard 0.300",
        "JSHB 0.250",
        "0.30",
    ] {
        assert!(texts.iter().any(|t| t == text), "`{text}` missing: {texts:?}");
    }
    assert_clean_numbers(&texts);
    let legend = legend_boxes(&svg)[0];
    assert!(!overlaps(legend, extent(&curve_points(&svg, 20))));
    clean_up(&directory);
}

/// Bars per band and case with the legend outside; more cases as a heat map with case and band
/// names and the level's label.
#[test]
fn octave_levels_as_bars_and_as_a_heat_map() {
    let directory = directory("octave");
    let bands: Vec<String> = ["1", "1.25", "1.6", "2", "2.5", "3.15", "4", "5"].iter().map(|s| s.to_string()).collect();
    let chart = GroupedBarChart {
        title: "V2: 1/3-octave band levels per case".into(),
        x_label: "1/3-octave band centre (Hz)".into(),
        y_label: "band level at V2 (dB re 10⁻⁵ m/s²)".into(),
        categories: bands.clone(),
        groups: vec![
            ("without TMD".into(), (0..8).map(|k| 60.0 + k as f64).collect()),
            ("with TMD".into(), (0..8).map(|k| 55.0 + k as f64).collect()),
        ],
    };
    let svg = svg_of(&write_grouped_bar_chart(&chart, &directory.join("bars"), &BOTH).expect("written"));
    let texts = svg_texts(&svg);
    for text in ["1/3-octave band centre (Hz)", "band level at V2 (dB re 10⁻⁵ m/s²)", "without TMD", "with TMD", "3.15"]
    {
        assert!(texts.iter().any(|t| t == text), "`{text}` missing: {texts:?}");
    }
    let legend = legend_boxes(&svg)[0];
    let bars: Vec<Box> = elements(&svg, "rect")
        .into_iter()
        .filter(|r| attribute(r, "fill").is_some_and(|f| f == "#1F77B4" || f == "#D62728"))
        .map(|r| {
            (number(r, "x"), number(r, "y"), number(r, "x") + number(r, "width"), number(r, "y") + number(r, "height"))
        })
        .filter(|b| b.2 - b.0 > 16.5)
        .collect();
    assert_eq!(bars.len(), 16, "{bars:?}");
    assert!(bars.iter().all(|b| !overlaps(*b, legend)));
    let cases: Vec<String> = (1..=6).map(|k| format!("case {k}")).collect();
    let map = HeatMap {
        title: "V2: 1/3-octave band levels per case".into(),
        x_label: "1/3-octave band centre (Hz)".into(),
        y_label: "case".into(),
        columns: bands.clone(),
        rows: cases.clone(),
        values: (0..6).map(|r| (0..8).map(|c| 50.0 + (r * c) as f64).collect()).collect(),
        value_label: "band level at V2 (dB re 10⁻⁵ m/s²)".into(),
    };
    let svg = svg_of(&write_heat_map(&map, &directory.join("heat"), &BOTH).expect("written"));
    let texts = svg_texts(&svg);
    for text in ["case 1", "case 6", "3.15", "band level at V2 (dB re 10⁻⁵ m/s²)", "50", "80"] {
        assert!(texts.iter().any(|t| t == text), "`{text}` missing: {texts:?}");
    }
    assert_clean_numbers(&texts);
    let bad = HeatMap { values: vec![vec![1.0]], ..map };
    assert!(write_heat_map(&bad, &directory.join("bad"), &BOTH).is_err());
    clean_up(&directory);
}
