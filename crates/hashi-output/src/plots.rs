//! Plots (PNG and SVG), a thin adapter over `plotters` in the one style of
//! [`crate::chart_style`]: line charts with linear or logarithmic axes (more than four series
//! become small multiples, one panel per series on shared axes), scatter charts with fitted
//! straight lines, bar charts, grouped bar charts, heat maps and histograms, and the standard
//! plot sets of a transit (`hashi run`) and of a Monte Carlo study (`hashi mcs`).
//!
//! Text is drawn with the bundled DejaVu Sans (`assets/DejaVuSans.ttf`, Bitstream Vera licence,
//! `assets/DejaVuSans-LICENSE.txt`), so no system font library is needed; PNG text goes through
//! [`crate::bitmap_text`]. Long histories are thinned to the smallest and largest value per
//! horizontal bucket before drawing, so peaks survive and SVG files stay small.

use std::path::{Path, PathBuf};

use hashi_engine::core::fem::{Dof, DofMap, NodeId};
use hashi_engine::core::signal::{
    ISO_2631_MTVV_INTEGRATION_S, JAPANESE_METER_TIME_CONSTANT_S, amplitude_spectrum, periodogram, running_linear_rms,
    running_rms, vibration_level_db,
};
use hashi_engine::core::stats::ProbabilityPaper;
pub use hashi_engine::core::stats::StraightLine;
use hashi_engine::spectra::{octave_levels, spectrum_range};
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::bitmap_text::PngCanvas;
use crate::chart_style::{
    AXIS_SIZE, Axis, BOTH_DESCRIPTIONS, Coordinates, FAMILY, LEGEND_SIZE, LegendEntry, NO_DESCRIPTIONS, SIZE, Swatch,
    TICK_SIZE, TITLE_SIZE, aligned_frame, colour, draw_marker, frame, legend_beside, legend_room, register_font, text,
    tick_label_width,
};
use crate::labels::{BAND_AXIS, LEVEL_UNIT, code_words, output_words, quantity_label, quantity_words, words};
use crate::writers::write_atomically;
use hashi_engine::input::model_file::GeneratedBridge;
use hashi_engine::study::{CodeValue, Metric, StudyTables};
use hashi_engine::transit_run::{LevelWindowRecord, OutputPart, TransitHistories, TransitSummary};

/// Buckets when thinning a long history (two points each).
const BUCKETS: usize = 1500;
/// Series above which a line chart becomes small multiples.
pub const MOST_SERIES_IN_ONE_PANEL: usize = 4;

/// A plot that could not be drawn or written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The bundled font was refused by the font library.
    #[error("the bundled font could not be loaded")]
    Font,
    /// Drawing failed.
    #[error("{path}: cannot draw the plot: {message}")]
    Draw {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// Writing failed.
    #[error("{path}: cannot write: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A CSV text could not be read.
    #[error("{path}: {message}")]
    Data {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// The image formats written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlotFormat {
    /// Portable Network Graphics (raster).
    Png,
    /// Scalable Vector Graphics (text is kept as text).
    Svg,
}

impl PlotFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            PlotFormat::Png => "png",
            PlotFormat::Svg => "svg",
        }
    }
}

/// A constant value drawn as a dashed line in its series' colour (e.g. a tyre's static load).
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// Legend text, e.g. `static load`.
    pub label: String,
    /// The value, in the unit of the vertical axis.
    pub value: f64,
}

/// A shaded band around a series: ordinate ± half-width at each abscissa.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// Legend text, e.g. `mean ± 2 standard errors`.
    pub label: String,
    /// Half-widths, one per point of the series (non-finite: no band there).
    pub half_widths: Vec<f64>,
}

/// One named curve.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// A constant reference value drawn dashed (none: `None`).
    pub reference: Option<Reference>,
    /// A band around the curve (none: `None`).
    pub band: Option<Band>,
}

/// A line chart.
#[derive(Clone, Debug, PartialEq)]
pub struct LineChart {
    /// Caption.
    pub title: String,
    /// Horizontal axis label with its unit, e.g. `time (s)`.
    pub x_label: String,
    /// Vertical axis label with its unit.
    pub y_label: String,
    /// Logarithmic horizontal axis (non-positive abscissae are left out).
    pub x_logarithmic: bool,
    /// Logarithmic vertical axis (non-positive ordinates are left out).
    pub y_logarithmic: bool,
    /// The curves (more than [`MOST_SERIES_IN_ONE_PANEL`]: one panel each, shared axes).
    pub series: Vec<Series>,
}

/// A bar chart over labelled categories (e.g. 1/3-octave bands).
#[derive(Clone, Debug, PartialEq)]
pub struct BarChart {
    /// Caption.
    pub title: String,
    /// Horizontal axis label (what the categories are, with the unit).
    pub x_label: String,
    /// Vertical axis label with its unit.
    pub y_label: String,
    /// Category labels.
    pub categories: Vec<String>,
    /// One value per category.
    pub values: Vec<f64>,
}

/// A histogram from given bin edges and counts, with an optional fitted density.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    /// Caption.
    pub title: String,
    /// Horizontal axis label with its unit.
    pub x_label: String,
    /// Bin edges (one more than the counts, increasing).
    pub edges: Vec<f64>,
    /// Counts per bin.
    pub counts: Vec<usize>,
    /// A fitted density scaled to counts per bin (samples × bin width × density), with its
    /// legend text.
    pub fit: Option<Series>,
    /// Values to compare with (e.g. the codes' impact factors), drawn as vertical dashed lines
    /// over the whole height, each in its own colour and named with its value in the legend;
    /// the horizontal axis includes them.
    pub code_values: Vec<Reference>,
}

/// One group of points of a scatter chart, with an optional fitted straight line.
#[derive(Clone, Debug, PartialEq)]
pub struct ScatterGroup {
    /// Legend text (the caller puts a correlation coefficient in it if wanted).
    pub label: String,
    /// Abscissae, in the unit of the chart's horizontal axis.
    pub x: Vec<f64>,
    /// Ordinates, in the unit of the chart's vertical axis (one per abscissa).
    pub y: Vec<f64>,
    /// A fitted line y = intercept + slope x (intercept in the vertical axis' unit, slope in
    /// vertical per horizontal unit), drawn over the abscissae of the group's drawn points.
    pub fit: Option<StraightLine>,
}

/// A scatter chart: markers only (a distinct colour and marker per group), each group's fitted
/// line over its own range. Points with a non-finite coordinate are left out.
#[derive(Clone, Debug, PartialEq)]
pub struct ScatterChart {
    /// Caption.
    pub title: String,
    /// Horizontal axis label with its unit.
    pub x_label: String,
    /// Vertical axis label with its unit.
    pub y_label: String,
    /// The groups of points.
    pub groups: Vec<ScatterGroup>,
}

/// A bar chart of several groups over labelled categories: per category one bar per group,
/// side by side, drawn from 0 (values may be negative; the vertical axis always includes 0).
#[derive(Clone, Debug, PartialEq)]
pub struct GroupedBarChart {
    /// Caption.
    pub title: String,
    /// Horizontal axis label (what the categories are).
    pub x_label: String,
    /// Vertical axis label with its unit.
    pub y_label: String,
    /// Category labels (more than 24 are written vertically).
    pub categories: Vec<String>,
    /// Per group its legend text and one value per category (NaN or infinite: no bar).
    pub groups: Vec<(String, Vec<f64>)>,
}

/// A heat map: one coloured cell per column and row (e.g. 1/3-octave bands × cases), with a
/// colour bar.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatMap {
    /// Caption.
    pub title: String,
    /// Horizontal axis label (what the columns are).
    pub x_label: String,
    /// Vertical axis label (what the rows are).
    pub y_label: String,
    /// Column labels.
    pub columns: Vec<String>,
    /// Row labels (the first row is drawn at the top).
    pub rows: Vec<String>,
    /// Per row one value per column (NaN or infinite: an empty cell).
    pub values: Vec<Vec<f64>>,
    /// The colour bar's label, with the unit.
    pub value_label: String,
}

/// Formats a number outside an axis (notes, nominal band names): short, with an exponent for
/// very small or large magnitudes, and a true minus sign.
fn tick(value: f64) -> String {
    let size = value.abs();
    let text = if value == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&size) {
        format!("{value:.1e}")
    } else {
        let text = format!("{value:.4}");
        let text = text.trim_end_matches('0').trim_end_matches('.');
        if text == "-0" { "0".into() } else { text.to_string() }
    };
    text.replace('-', "\u{2212}")
}

/// The points of a series kept for drawing: finite, positive on logarithmic axes, and for a
/// long series the smallest and largest ordinate of each of [`BUCKETS`] runs, in order.
fn drawn_points(series: &Series, x_logarithmic: bool, y_logarithmic: bool) -> Vec<(f64, f64)> {
    let points: Vec<(f64, f64)> = series
        .x
        .iter()
        .zip(&series.y)
        .map(|(x, y)| (*x, *y))
        .filter(|(x, y)| x.is_finite() && y.is_finite() && (!x_logarithmic || *x > 0.0) && (!y_logarithmic || *y > 0.0))
        .collect();
    thin(points)
}

/// The smallest and largest ordinate of each of [`BUCKETS`] runs of a long list, in order.
fn thin(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    if points.len() <= 2 * BUCKETS {
        return points;
    }
    let mut kept = Vec::with_capacity(2 * BUCKETS + 2);
    let run = points.len().div_ceil(BUCKETS);
    for chunk in points.chunks(run) {
        let mut lowest = 0;
        let mut highest = 0;
        for (index, point) in chunk.iter().enumerate() {
            if point.1 < chunk[lowest].1 {
                lowest = index;
            }
            if point.1 > chunk[highest].1 {
                highest = index;
            }
        }
        let (first, second) = if lowest <= highest { (lowest, highest) } else { (highest, lowest) };
        kept.push(chunk[first]);
        if second != first {
            kept.push(chunk[second]);
        }
    }
    kept
}

/// The (lower, upper) edges of a series' band, where both ends are finite (and positive on a
/// logarithmic axis), thinned like the series.
fn band_edges(series: &Series, x_logarithmic: bool, y_logarithmic: bool) -> Vec<(f64, f64, f64)> {
    let Some(band) = &series.band else { return Vec::new() };
    let edges: Vec<(f64, f64, f64)> = series
        .x
        .iter()
        .zip(&series.y)
        .zip(&band.half_widths)
        .map(|((x, y), h)| (*x, y - h.abs(), y + h.abs()))
        .filter(|(x, low, high)| {
            x.is_finite()
                && low.is_finite()
                && high.is_finite()
                && (!x_logarithmic || *x > 0.0)
                && (!y_logarithmic || *low > 0.0)
        })
        .collect();
    if edges.len() <= 2 * BUCKETS {
        return edges;
    }
    let run = edges.len().div_ceil(BUCKETS);
    edges.chunks(run).map(|c| c[0]).collect()
}

fn draw_error(path: &Path, error: impl std::fmt::Display) -> PlotError {
    PlotError::Draw { path: path.to_path_buf(), message: error.to_string() }
}

/// The legend of a line chart: each series' line (if more than one, or if anything else is
/// named), each band, and each distinct reference label as a dashed grey line.
fn line_legend(series: &[Series]) -> Vec<LegendEntry> {
    let mut entries = Vec::new();
    let extras = series.iter().any(|s| s.reference.is_some() || s.band.is_some());
    if series.len() > 1 || extras {
        for (index, s) in series.iter().enumerate() {
            entries.push(LegendEntry { label: s.label.clone(), swatch: Swatch::Line(colour(index)) });
            if let Some(band) = &s.band {
                entries.push(LegendEntry { label: band.label.clone(), swatch: Swatch::Band(colour(index)) });
            }
        }
    }
    let mut references: Vec<&str> = Vec::new();
    for reference in series.iter().filter_map(|s| s.reference.as_ref()) {
        if !references.contains(&reference.label.as_str()) {
            references.push(&reference.label);
        }
    }
    for label in references {
        entries.push(LegendEntry { label: format!("{label} (dashed)"), swatch: Swatch::Dashed(RGBColor(90, 90, 90)) });
    }
    entries
}

/// The axes of a line chart over every series' points, bands and references.
fn line_axes(chart: &LineChart) -> (Axis, Axis) {
    let (xl, yl) = (chart.x_logarithmic, chart.y_logarithmic);
    let points: Vec<Vec<(f64, f64)>> = chart.series.iter().map(|s| drawn_points(s, xl, yl)).collect();
    let bands: Vec<Vec<(f64, f64, f64)>> = chart.series.iter().map(|s| band_edges(s, xl, yl)).collect();
    let x = Axis::fitted(&chart.x_label, points.iter().flatten().map(|p| p.0), xl);
    let references = chart.series.iter().filter_map(|s| s.reference.as_ref().map(|r| r.value));
    let ys =
        points.iter().flatten().map(|p| p.1).chain(bands.iter().flatten().flat_map(|b| [b.1, b.2])).chain(references);
    let y = Axis::fitted(&chart.y_label, ys, yl);
    (x, y)
}

/// Draws series `index` of a line chart (its band, curve and reference) in `chart`.
fn draw_series_parts<DB: DrawingBackend>(
    area: &mut ChartContext<'_, DB, Coordinates>,
    series: &Series,
    index: usize,
    axes: (&Axis, &Axis),
    path: &Path,
) -> Result<(), PlotError> {
    let (x, y) = axes;
    let colour = colour(index);
    // Curves 2 px wide, 1 px in a narrow panel (plotters' wide polylines break up at the sharp
    // turns of a thinned noisy history).
    let width = if area.plotting_area().dim_in_pixel().0 < 500 { 1 } else { 2 };
    let band = band_edges(series, x.logarithmic, y.logarithmic);
    if band.len() > 1 {
        let outline: Vec<(f64, f64)> = band
            .iter()
            .map(|(px, _, high)| (x.at(*px), y.at(*high)))
            .chain(band.iter().rev().map(|(px, low, _)| (x.at(*px), y.at(*low))))
            .collect();
        area.draw_series(std::iter::once(Polygon::new(outline, colour.mix(0.22).filled())))
            .map_err(|e| draw_error(path, e))?;
    }
    let points = drawn_points(series, x.logarithmic, y.logarithmic);
    area.draw_series(LineSeries::new(points.iter().map(|(px, py)| (x.at(*px), y.at(*py))), colour.stroke_width(width)))
        .map_err(|e| draw_error(path, e))?;
    if let Some(reference) = &series.reference {
        let level = y.at(reference.value);
        if level.is_finite() {
            area.draw_series(DashedLineSeries::new([(x.low, level), (x.high, level)], 9, 6, colour.stroke_width(2)))
                .map_err(|e| draw_error(path, e))?;
        }
    }
    Ok(())
}

fn draw_line_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &LineChart,
    path: &Path,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(|e| draw_error(path, e))?;
    draw_line_chart_body(root, chart, None, path)?;
    root.present().map_err(|e| draw_error(path, e))
}

/// What charts stacked one above the other share: the horizontal axis, the legend room right
/// of the plot area (px) and the room for the vertical tick labels (px).
struct SharedFrame {
    x: Axis,
    legend_room: u32,
    tick_width: u32,
}

/// A line chart on `root` without filling or presenting it (so that several share an image),
/// on the `shared` horizontal axis and margins when given.
fn draw_line_chart_body<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &LineChart,
    shared: Option<&SharedFrame>,
    path: &Path,
) -> Result<(), PlotError> {
    if chart.series.len() > MOST_SERIES_IN_ONE_PANEL {
        return draw_panels(root, chart, path);
    }
    let (mut x, y) = line_axes(chart);
    let legend = line_legend(&chart.series);
    let (mut right, mut tick_width) = (legend_room(&legend), 0);
    if let Some(shared) = shared {
        (x, right, tick_width) = (shared.x.clone(), shared.legend_room, shared.tick_width);
    }
    let mut area = aligned_frame(root, &chart.title, TITLE_SIZE, &x, &y, right, BOTH_DESCRIPTIONS, tick_width)
        .map_err(|e| draw_error(path, e))?;
    for (index, series) in chart.series.iter().enumerate() {
        draw_series_parts(&mut area, series, index, (&x, &y), path)?;
    }
    legend_beside(root, &area, &legend).map_err(|e| draw_error(path, e))
}

/// Line charts one above the other in one image (e.g. an acceleration history over its
/// running vibration level), each with its own title, vertical axis and legend, on one
/// horizontal axis over all their points with the plot areas' edges aligned (charts of more
/// than [`MOST_SERIES_IN_ONE_PANEL`] series keep their own small multiples).
fn draw_stacked_line_charts<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    charts: &[LineChart],
    path: &Path,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(|e| draw_error(path, e))?;
    let logarithmic = charts.iter().any(|chart| chart.x_logarithmic);
    let abscissae: Vec<f64> = charts
        .iter()
        .flat_map(|chart| chart.series.iter().flat_map(|s| drawn_points(s, logarithmic, chart.y_logarithmic)))
        .map(|point| point.0)
        .collect();
    let label = charts.first().map_or(String::new(), |chart| chart.x_label.clone());
    let shared = SharedFrame {
        x: Axis::fitted(&label, abscissae.into_iter(), logarithmic),
        legend_room: charts.iter().map(|chart| legend_room(&line_legend(&chart.series))).max().unwrap_or(0),
        tick_width: charts.iter().map(|chart| tick_label_width(&line_axes(chart).1)).max().unwrap_or(0),
    };
    let heights: Vec<u32> = charts.iter().map(|chart| line_chart_size(chart).1).collect();
    let mut rest = root.clone();
    for (index, chart) in charts.iter().enumerate() {
        let (panel, below) = if index + 1 < charts.len() {
            let (top, bottom) = rest.split_vertically(heights[index]);
            (top, Some(bottom))
        } else {
            (rest.clone(), None)
        };
        draw_line_chart_body(&panel, chart, Some(&shared), path)?;
        if let Some(below) = below {
            rest = below;
        }
    }
    root.present().map_err(|e| draw_error(path, e))
}

/// Columns of small multiples of `count` panels.
fn panel_columns(count: usize) -> usize {
    if count <= 8 { 2 } else { 3 }
}

/// The image size of a line chart: taller for small multiples (a row of panels 250 px).
fn line_chart_size(chart: &LineChart) -> (u32, u32) {
    let count = chart.series.len();
    if count <= MOST_SERIES_IN_ONE_PANEL {
        return SIZE;
    }
    let rows = count.div_ceil(panel_columns(count)) as u32;
    (SIZE.0, 90 + 250 * rows)
}

/// Small multiples: one panel per series, on shared axes, captioned with the series' label; the
/// axis descriptions once, left of and below the panels.
fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &LineChart,
    path: &Path,
) -> Result<(), PlotError> {
    let (x, y) = line_axes(chart);
    let count = chart.series.len();
    let columns = panel_columns(count);
    let rows = count.div_ceil(columns);
    let body = root.titled(&chart.title, text(TITLE_SIZE)).map_err(|e| draw_error(path, e))?;
    // The shared axis descriptions once, left of and below the panels.
    let (left, rest) = body.split_horizontally(30);
    let height = rest.dim_in_pixel().1;
    let (grid, bottom) = rest.split_vertically(height.saturating_sub(30));
    let (left_width, left_height) = left.dim_in_pixel();
    let vertical = text(AXIS_SIZE).transform(FontTransform::Rotate270).pos(Pos::new(HPos::Center, VPos::Center));
    left.draw(&Text::new(y.label.as_str(), (left_width as i32 / 2, left_height as i32 / 2), vertical))
        .map_err(|e| draw_error(path, e))?;
    let (bottom_width, bottom_height) = bottom.dim_in_pixel();
    let horizontal = text(AXIS_SIZE).pos(Pos::new(HPos::Center, VPos::Center));
    bottom
        .draw(&Text::new(x.label.as_str(), (bottom_width as i32 / 2, bottom_height as i32 / 2), horizontal))
        .map_err(|e| draw_error(path, e))?;
    let panels = grid.split_evenly((rows, columns));
    for (index, (series, panel)) in chart.series.iter().zip(&panels).enumerate() {
        let caption = match &series.reference {
            Some(reference) => format!("{} (dashed: {})", series.label, reference.label),
            None => series.label.clone(),
        };
        let mut area =
            frame(panel, &caption, LEGEND_SIZE + 1, &x, &y, 0, NO_DESCRIPTIONS).map_err(|e| draw_error(path, e))?;
        draw_series_parts(&mut area, series, index, (&x, &y), path)?;
        if let Some(band) = &series.band {
            let (columns, rows) = area.plotting_area().get_pixel_range();
            let (bx, by) = panel.get_base_pixel();
            let entries = [LegendEntry { label: band.label.clone(), swatch: Swatch::Band(colour(index)) }];
            crate::chart_style::draw_legend(
                panel,
                &entries,
                (columns.end - bx - 4 - crate::chart_style::legend_size(&entries).0 as i32, rows.start - by + 4),
            )
            .map_err(|e| draw_error(path, e))?;
        }
    }
    Ok(())
}

/// A bar chart is a grouped bar chart of one unnamed group (no legend).
fn draw_bar_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &BarChart,
    path: &Path,
) -> Result<(), PlotError> {
    let grouped = GroupedBarChart {
        title: chart.title.clone(),
        x_label: chart.x_label.clone(),
        y_label: chart.y_label.clone(),
        categories: chart.categories.clone(),
        groups: vec![(String::new(), chart.values.clone())],
    };
    draw_grouped_bar_chart(root, &grouped, path)
}

fn draw_histogram<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &Histogram,
    path: &Path,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(|e| draw_error(path, e))?;
    let fit: Vec<(f64, f64)> = chart.fit.as_ref().map(|s| drawn_points(s, false, false)).unwrap_or_default();
    let codes: Vec<&Reference> = chart.code_values.iter().filter(|code| code.value.is_finite()).collect();
    let abscissae = chart.edges.iter().copied().chain(fit.iter().map(|p| p.0)).chain(codes.iter().map(|c| c.value));
    let x = Axis::fitted(&chart.x_label, abscissae, false);
    let most = chart.counts.iter().copied().max().unwrap_or(1).max(1) as f64;
    let top = fit.iter().map(|p| p.1).fold(most, f64::max) * 1.08;
    let y = Axis::over("samples per bin (count)", 0.0, top, false);
    let mut legend = Vec::new();
    if let Some(series) = &chart.fit {
        let total: usize = chart.counts.iter().sum();
        legend.push(LegendEntry { label: format!("samples ({total})"), swatch: Swatch::Bar(colour(0)) });
        legend.push(LegendEntry { label: series.label.clone(), swatch: Swatch::Line(colour(1)) });
    }
    // The code values' colours follow the bars' and the fit's.
    let code_colour = |index: usize| colour(index + 2);
    for (index, code) in codes.iter().enumerate() {
        legend.push(LegendEntry { label: code.label.clone(), swatch: Swatch::Dashed(code_colour(index)) });
    }
    let mut area = frame(root, &chart.title, TITLE_SIZE, &x, &y, legend_room(&legend), BOTH_DESCRIPTIONS)
        .map_err(|e| draw_error(path, e))?;
    area.draw_series(chart.edges.windows(2).zip(&chart.counts).map(|(edge, count)| {
        let mut rectangle = Rectangle::new([(edge[0], 0.0), (edge[1], *count as f64)], colour(0).mix(0.7).filled());
        rectangle.set_margin(0, 0, 1, 1);
        rectangle
    }))
    .map_err(|e| draw_error(path, e))?;
    if !fit.is_empty() {
        area.draw_series(LineSeries::new(fit.iter().copied(), colour(1).stroke_width(2)))
            .map_err(|e| draw_error(path, e))?;
    }
    for (index, code) in codes.iter().enumerate() {
        let line = [(code.value, 0.0), (code.value, top)];
        area.draw_series(DashedLineSeries::new(line, 6, 4, code_colour(index).stroke_width(2)))
            .map_err(|e| draw_error(path, e))?;
    }
    legend_beside(root, &area, &legend).map_err(|e| draw_error(path, e))?;
    root.present().map_err(|e| draw_error(path, e))
}

/// The finite points of a scatter group.
fn scatter_points(group: &ScatterGroup) -> Vec<(f64, f64)> {
    group.x.iter().zip(&group.y).map(|(x, y)| (*x, *y)).filter(|(x, y)| x.is_finite() && y.is_finite()).collect()
}

/// The two ends of a group's fitted line over the abscissae of `points`, if it can be drawn.
fn fit_ends(fit: Option<&StraightLine>, points: &[(f64, f64)]) -> Option<[(f64, f64); 2]> {
    let fit = fit?;
    let low = points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let high = points.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    let ends = [(low, fit.at(low)), (high, fit.at(high))];
    ends.iter().all(|(x, y)| x.is_finite() && y.is_finite()).then_some(ends)
}

fn draw_scatter_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &ScatterChart,
    path: &Path,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(|e| draw_error(path, e))?;
    let points: Vec<Vec<(f64, f64)>> = chart.groups.iter().map(scatter_points).collect();
    let lines: Vec<Option<[(f64, f64); 2]>> =
        chart.groups.iter().zip(&points).map(|(group, points)| fit_ends(group.fit.as_ref(), points)).collect();
    let every = || points.iter().flatten().copied().chain(lines.iter().flatten().flatten().copied());
    let x = Axis::fitted(&chart.x_label, every().map(|p| p.0), false);
    let y = Axis::fitted(&chart.y_label, every().map(|p| p.1), false);
    let legend: Vec<LegendEntry> = chart
        .groups
        .iter()
        .zip(&lines)
        .enumerate()
        .map(|(index, (group, line))| LegendEntry {
            label: group.label.clone(),
            swatch: Swatch::Marker(index, line.is_some()),
        })
        .collect();
    let mut area = frame(root, &chart.title, TITLE_SIZE, &x, &y, legend_room(&legend), BOTH_DESCRIPTIONS)
        .map_err(|e| draw_error(path, e))?;
    let origin = root.get_base_pixel();
    for (index, (points, ends)) in points.iter().zip(&lines).enumerate() {
        if let Some(ends) = ends {
            area.draw_series(LineSeries::new(ends.iter().copied(), colour(index).stroke_width(2)))
                .map_err(|e| draw_error(path, e))?;
        }
        for point in points {
            let (px, py) = area.backend_coord(point);
            draw_marker(root, (px - origin.0, py - origin.1), index).map_err(|e| draw_error(path, e))?;
        }
    }
    legend_beside(root, &area, &legend).map_err(|e| draw_error(path, e))?;
    root.present().map_err(|e| draw_error(path, e))
}

/// Categories above which the labels of a bar chart are written vertically.
const UPRIGHT_CATEGORIES: usize = 24;

fn draw_grouped_bar_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &GroupedBarChart,
    path: &Path,
) -> Result<(), PlotError> {
    for (label, values) in &chart.groups {
        if values.len() != chart.categories.len() {
            return Err(PlotError::Data {
                path: path.to_path_buf(),
                message: format!(
                    "group `{label}` has {} values for {} categories",
                    values.len(),
                    chart.categories.len()
                ),
            });
        }
    }
    root.fill(&WHITE).map_err(|e| draw_error(path, e))?;
    let count = chart.categories.len().max(1);
    let finite = chart.groups.iter().flat_map(|(_, values)| values.iter().copied()).filter(|v| v.is_finite());
    let y = Axis::fitted(&chart.y_label, finite.chain([0.0]), false);
    let x = Axis::categories(&chart.x_label, &chart.categories, chart.categories.len() > UPRIGHT_CATEGORIES);
    let legend: Vec<LegendEntry> = if chart.groups.iter().any(|(label, _)| !label.is_empty()) {
        chart
            .groups
            .iter()
            .enumerate()
            .map(|(index, (label, _))| LegendEntry { label: label.clone(), swatch: Swatch::Bar(colour(index)) })
            .collect()
    } else {
        Vec::new()
    };
    let mut area = frame(root, &chart.title, TITLE_SIZE, &x, &y, legend_room(&legend), BOTH_DESCRIPTIONS)
        .map_err(|e| draw_error(path, e))?;
    let width = 0.8 / chart.groups.len().max(1) as f64;
    for (index, (_, values)) in chart.groups.iter().enumerate() {
        let fill = colour(index).filled();
        area.draw_series(values.iter().enumerate().filter(|(_, v)| v.is_finite()).map(|(category, value)| {
            let left = category as f64 - 0.4 + index as f64 * width;
            Rectangle::new([(left, 0.0), (left + width, *value)], fill)
        }))
        .map_err(|e| draw_error(path, e))?;
    }
    area.draw_series(std::iter::once(PathElement::new(vec![(-0.5, 0.0), (count as f64 - 0.5, 0.0)], BLACK)))
        .map_err(|e| draw_error(path, e))?;
    legend_beside(root, &area, &legend).map_err(|e| draw_error(path, e))?;
    root.present().map_err(|e| draw_error(path, e))
}

/// A colour of the heat-map scale (viridis, by its five anchor colours) at t in [0, 1].
fn scale_colour(t: f64) -> RGBColor {
    const ANCHORS: [(f64, f64, f64); 5] =
        [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let position = t * (ANCHORS.len() - 1) as f64;
    let index = (position.floor() as usize).min(ANCHORS.len() - 2);
    let f = position - index as f64;
    let (a, b) = (ANCHORS[index], ANCHORS[index + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn draw_heat_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &HeatMap,
    path: &Path,
) -> Result<(), PlotError> {
    if chart.values.len() != chart.rows.len() || chart.values.iter().any(|row| row.len() != chart.columns.len()) {
        return Err(PlotError::Data {
            path: path.to_path_buf(),
            message: format!(
                "a heat map of {} rows × {} columns needs as many values",
                chart.rows.len(),
                chart.columns.len()
            ),
        });
    }
    root.fill(&WHITE).map_err(|e| draw_error(path, e))?;
    let finite = || chart.values.iter().flatten().copied().filter(|v| v.is_finite());
    let low = finite().fold(f64::INFINITY, f64::min);
    let high = finite().fold(f64::NEG_INFINITY, f64::max);
    let (low, high) =
        if low.is_finite() { if high > low { (low, high) } else { (low - 1.0, high + 1.0) } } else { (0.0, 1.0) };
    let x = Axis::categories(&chart.x_label, &chart.columns, chart.columns.len() > UPRIGHT_CATEGORIES);
    // The first row at the top: rows are drawn at reversed positions.
    let reversed: Vec<String> = chart.rows.iter().rev().cloned().collect();
    let y = Axis::categories(&chart.y_label, &reversed, false);
    let mut area =
        frame(root, &chart.title, TITLE_SIZE, &x, &y, 110, BOTH_DESCRIPTIONS).map_err(|e| draw_error(path, e))?;
    let rows = chart.rows.len();
    area.draw_series(chart.values.iter().enumerate().flat_map(|(r, row)| {
        let position = (rows - 1 - r) as f64;
        row.iter().enumerate().filter(|(_, v)| v.is_finite()).map(move |(c, v)| {
            let fill = scale_colour((v - low) / (high - low)).filled();
            Rectangle::new([(c as f64 - 0.5, position - 0.5), (c as f64 + 0.5, position + 0.5)], fill)
        })
    }))
    .map_err(|e| draw_error(path, e))?;
    // The colour bar right of the plot area, with its ticks and label.
    let (columns, pixel_rows) = area.plotting_area().get_pixel_range();
    let origin = root.get_base_pixel();
    let (left, top, bottom) = (columns.end - origin.0 + 20, pixel_rows.start - origin.1, pixel_rows.end - origin.1);
    let height = (bottom - top).max(1);
    for k in 0..height {
        let t = 1.0 - f64::from(k) / f64::from(height);
        root.draw(&Rectangle::new([(left, top + k), (left + 18, top + k + 1)], scale_colour(t).filled()))
            .map_err(|e| draw_error(path, e))?;
    }
    root.draw(&Rectangle::new([(left, top), (left + 18, bottom)], BLACK)).map_err(|e| draw_error(path, e))?;
    let ticks = crate::chart_style::linear_ticks(low, high, 5);
    let format = crate::chart_style::TickFormat::linear(&ticks);
    let label = text(TICK_SIZE).pos(Pos::new(HPos::Left, VPos::Center));
    for value in &ticks {
        let y = bottom - ((value - low) / (high - low) * f64::from(height)).round() as i32;
        root.draw(&PathElement::new(vec![(left + 18, y), (left + 23, y)], BLACK)).map_err(|e| draw_error(path, e))?;
        root.draw(&Text::new(format.format(*value), (left + 26, y), label.clone())).map_err(|e| draw_error(path, e))?;
    }
    let description = text(AXIS_SIZE).transform(FontTransform::Rotate90).pos(Pos::new(HPos::Center, VPos::Center));
    root.draw(&Text::new(chart.value_label.as_str(), (left + 85, (top + bottom) / 2), description))
        .map_err(|e| draw_error(path, e))?;
    root.present().map_err(|e| draw_error(path, e))
}

/// What to draw.
enum Figure<'a> {
    Lines(&'a LineChart),
    Stack(&'a [LineChart]),
    Bars(&'a BarChart),
    Histogram(&'a Histogram),
    Scatter(&'a ScatterChart),
    GroupedBars(&'a GroupedBarChart),
    HeatMap(&'a HeatMap),
    Paper(&'a PaperChart),
    Mode(&'a ModeView<'a>),
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
    path: &Path,
) -> Result<(), PlotError> {
    match figure {
        Figure::Lines(chart) => draw_line_chart(root, chart, path),
        Figure::Stack(charts) => draw_stacked_line_charts(root, charts, path),
        Figure::Bars(chart) => draw_bar_chart(root, chart, path),
        Figure::Histogram(chart) => draw_histogram(root, chart, path),
        Figure::Scatter(chart) => draw_scatter_chart(root, chart, path),
        Figure::GroupedBars(chart) => draw_grouped_bar_chart(root, chart, path),
        Figure::HeatMap(chart) => draw_heat_map(root, chart, path),
        Figure::Paper(chart) => draw_paper(root, chart, path),
        Figure::Mode(view) => draw_mode(root, view, path),
    }
}

/// Device pixels per logical pixel of the PNG plots: 2, for high-DPI screens (a 1000 × 600
/// chart is a 2000 × 1200 PNG, drawn sharp, not enlarged; the SVG keeps the logical size).
pub const PNG_SCALE: u32 = 2;

/// Writes `figure` to `stem.png` and/or `stem.svg`; returns the files written.
fn write_figure(figure: &Figure, stem: &Path, formats: &[PlotFormat]) -> Result<Vec<PathBuf>, PlotError> {
    register_font()?;
    let size = match figure {
        Figure::Lines(chart) => line_chart_size(chart),
        Figure::Stack(charts) => (SIZE.0, charts.iter().map(|chart| line_chart_size(chart).1).sum()),
        _ => SIZE,
    };
    let mut written = Vec::new();
    for format in formats {
        let path = stem.with_extension(format.extension());
        match format {
            PlotFormat::Svg => {
                let mut text = String::new();
                {
                    let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
                    draw_figure(&root, figure, &path)?;
                }
                write_atomically(&path, text.as_bytes())
                    .map_err(|source| PlotError::Write { path: path.clone(), source })?;
            }
            PlotFormat::Png => {
                let pixels = (size.0 * PNG_SCALE, size.1 * PNG_SCALE);
                let mut buffer = vec![255u8; (pixels.0 * pixels.1 * 3) as usize];
                {
                    let root = PngCanvas::scaled(&mut buffer, size, PNG_SCALE).into_drawing_area();
                    draw_figure(&root, figure, &path)?;
                }
                let bytes = encode_png(&buffer, pixels).map_err(|e| draw_error(&path, e))?;
                write_atomically(&path, &bytes).map_err(|source| PlotError::Write { path: path.clone(), source })?;
            }
        }
        written.push(path);
    }
    Ok(written)
}

/// Encodes an RGB buffer as PNG (through the `image` crate plotters' bitmap encoder uses).
fn encode_png(rgb: &[u8], size: (u32, u32)) -> Result<Vec<u8>, image::ImageError> {
    let mut bytes = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut bytes);
    image::ImageEncoder::write_image(encoder, rgb, size.0, size.1, image::ColorType::Rgb8)?;
    Ok(bytes)
}

/// Writes a heat map as `stem.png`/`stem.svg`; returns the files written. Values that do not
/// match the rows and columns are [`PlotError::Data`].
pub fn write_heat_map(chart: &HeatMap, stem: &Path, formats: &[PlotFormat]) -> Result<Vec<PathBuf>, PlotError> {
    write_figure(&Figure::HeatMap(chart), stem, formats)
}

/// Writes a line chart as `stem.png`/`stem.svg`.
pub fn write_line_chart(chart: &LineChart, stem: &Path, formats: &[PlotFormat]) -> Result<Vec<PathBuf>, PlotError> {
    write_figure(&Figure::Lines(chart), stem, formats)
}

/// Writes line charts one above the other (each its own title, axes and legend, the full width
/// and the height of a single chart) as `stem.png`/`stem.svg`.
pub fn write_stacked_line_charts(
    charts: &[LineChart],
    stem: &Path,
    formats: &[PlotFormat],
) -> Result<Vec<PathBuf>, PlotError> {
    write_figure(&Figure::Stack(charts), stem, formats)
}

/// Writes a bar chart as `stem.png`/`stem.svg`.
pub fn write_bar_chart(chart: &BarChart, stem: &Path, formats: &[PlotFormat]) -> Result<Vec<PathBuf>, PlotError> {
    write_figure(&Figure::Bars(chart), stem, formats)
}

/// Writes a histogram as `stem.png`/`stem.svg`.
pub fn write_histogram(chart: &Histogram, stem: &Path, formats: &[PlotFormat]) -> Result<Vec<PathBuf>, PlotError> {
    write_figure(&Figure::Histogram(chart), stem, formats)
}

/// Writes a scatter chart with fitted lines as `stem.png`/`stem.svg`; returns the files written.
/// Groups without a finite point give an empty plot, not an error.
pub fn write_scatter_chart(
    chart: &ScatterChart,
    stem: &Path,
    formats: &[PlotFormat],
) -> Result<Vec<PathBuf>, PlotError> {
    write_figure(&Figure::Scatter(chart), stem, formats)
}

/// Writes a grouped bar chart as `stem.png`/`stem.svg`; returns the files written. A group with
/// a number of values other than the number of categories is [`PlotError::Data`].
pub fn write_grouped_bar_chart(
    chart: &GroupedBarChart,
    stem: &Path,
    formats: &[PlotFormat],
) -> Result<Vec<PathBuf>, PlotError> {
    write_figure(&Figure::GroupedBars(chart), stem, formats)
}

pub use hashi_engine::input::scenario::quantity_unit;

/// The nominal (IEC 61260) name of a base-10 1/3-octave band centre, e.g. 3.15 for 3.1623 Hz.
pub fn nominal_frequency(centre_hz: f64) -> String {
    const MANTISSAS: [f64; 10] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];
    if centre_hz <= 0.0 || !centre_hz.is_finite() {
        return tick(centre_hz);
    }
    let tenths = (10.0 * centre_hz.log10()).round() as i64;
    let decade = tenths.div_euclid(10);
    let value = MANTISSAS[tenths.rem_euclid(10) as usize] * 10f64.powi(decade as i32);
    tick(value)
}

/// A file-name stem from an output or vehicle name (the same stem in every folder's plots).
pub(crate) fn file_name(name: &str) -> String {
    hashi_engine::input::scenario::sanitised_name(name)
}

/// The plots of a transit, written into `directory` (usually `RUN/plots/`): per output its
/// history (dynamic with `_static` and the other parts of a reaction), per vehicle the tyre
/// loads, per acceleration output the PSD (log-log), the Fourier amplitude spectrum
/// (|X_k| 2/N in m/s², whole record) and the 1/3-octave levels. `histories` are the run's
/// typed series ([`RunOutcome::histories`](hashi_engine::transit_run::RunOutcome::histories)):
/// each output's parts and each tyre's loads, one value per time (s).
pub fn write_transit_plots(
    summary: &TransitSummary,
    histories: &TransitHistories<'_>,
    directory: &Path,
    formats: &[PlotFormat],
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(directory).map_err(|source| PlotError::Write { path: directory.to_path_buf(), source })?;
    let mut written = Vec::new();
    let sample_rate = if summary.time_step_s > 0.0 { 1.0 / summary.time_step_s } else { 0.0 };
    let times = histories.times;
    for (name, output) in &summary.outputs {
        // The output's own series, typed by the run (never a column found by its name).
        let Some(own) = histories.output(name) else { continue };
        let series: Vec<Series> = own
            .parts
            .iter()
            .map(|(part, values)| Series {
                label: part_label(*part).into(),
                x: times.to_vec(),
                y: values.to_vec(),
                ..Series::default()
            })
            .collect();
        let Some(dynamic) = own.parts.iter().find(|(part, _)| *part == OutputPart::Dynamic).map(|(_, values)| *values)
        else {
            continue;
        };
        let what = quantity_words(&output.quantity);
        let at = format!("x = {} m, y = {} m", tick(output.x_m), tick(output.y_m));
        let chart = LineChart {
            title: format!("{}: {what} at {at}", words(name)),
            x_label: "time (s)".into(),
            y_label: quantity_label(&output.quantity, name),
            x_logarithmic: false,
            y_logarithmic: false,
            series: series.clone(),
        };
        let stem = directory.join(format!("history_{}", file_name(name)));
        let levels = output.level_window.filter(|_| output.quantity == "acceleration" && sample_rate > 0.0);
        match levels
            .and_then(|window| running_level_chart(name, &output.quantity, times, dynamic, &window, sample_rate))
        {
            Some(levels) => written.extend(write_stacked_line_charts(&[chart, levels], &stem, formats)?),
            None => written.extend(write_line_chart(&chart, &stem, formats)?),
        }
        if output.quantity == "acceleration" && sample_rate > 0.0 {
            let nyquist = 0.5 * sample_rate;
            if let Ok(spectrum) = periodogram(dynamic, sample_rate) {
                let (x, y) = spectrum_range(&spectrum.frequencies_hz, &spectrum.density, nyquist.min(200.0));
                let chart = LineChart {
                    title: format!(
                        "{}: power spectral density of the {what} (periodogram)",
                        output_words(name, &output.quantity)
                    ),
                    x_label: "frequency (Hz)".into(),
                    y_label: format!("PSD of the {what} at {} ((m/s²)²/Hz)", output_words(name, &output.quantity)),
                    x_logarithmic: true,
                    y_logarithmic: true,
                    series: vec![Series { label: name.clone(), x, y, ..Series::default() }],
                };
                written.extend(write_line_chart(&chart, &directory.join(format!("psd_{}", file_name(name))), formats)?);
            }
            if let Ok(spectrum) = amplitude_spectrum(dynamic, sample_rate) {
                let (x, y) = spectrum_range(&spectrum.frequencies_hz, &spectrum.amplitudes, nyquist.min(100.0));
                let chart = LineChart {
                    title: format!(
                        "{}: Fourier amplitude spectrum of the {what} (whole record)",
                        output_words(name, &output.quantity)
                    ),
                    x_label: "frequency (Hz)".into(),
                    y_label: format!("Fourier amplitude at {} (m/s²)", output_words(name, &output.quantity)),
                    x_logarithmic: false,
                    y_logarithmic: false,
                    series: vec![Series { label: name.clone(), x, y, ..Series::default() }],
                };
                written.extend(write_line_chart(
                    &chart,
                    &directory.join(format!("fourier_{}", file_name(name))),
                    formats,
                )?);
            }
            if let Some((centres, levels)) = octave_levels(dynamic, sample_rate) {
                let chart = BarChart {
                    title: format!("{}: 1/3-octave band levels of the {what}", output_words(name, &output.quantity)),
                    x_label: BAND_AXIS.into(),
                    y_label: format!("band level at {} ({LEVEL_UNIT})", output_words(name, &output.quantity)),
                    categories: centres.iter().map(|f| nominal_frequency(*f)).collect(),
                    values: levels,
                };
                written.extend(write_bar_chart(
                    &chart,
                    &directory.join(format!("octave_{}", file_name(name))),
                    formats,
                )?);
            }
        }
    }
    let mut vehicles: Vec<&str> = Vec::new();
    for wheel in &summary.wheels {
        if !vehicles.contains(&wheel.vehicle.as_str()) {
            vehicles.push(&wheel.vehicle);
        }
    }
    for vehicle in vehicles {
        let series: Vec<Series> = summary
            .wheels
            .iter()
            .filter(|w| w.vehicle == vehicle)
            .filter_map(|wheel| {
                histories.tyre(&wheel.vehicle, wheel.tyre).map(|values| Series {
                    label: words(&wheel.tyre_name),
                    x: times.to_vec(),
                    y: values.iter().map(|v| v / 1000.0).collect(),
                    reference: wheel
                        .static_load_n
                        .is_finite()
                        .then(|| Reference { label: "static load".into(), value: wheel.static_load_n / 1000.0 }),
                    band: None,
                })
            })
            .collect();
        if series.is_empty() {
            continue;
        }
        let chart = LineChart {
            title: format!("{vehicle}: wheel loads"),
            x_label: "time (s)".into(),
            y_label: "wheel load, compression positive (kN)".into(),
            x_logarithmic: false,
            y_logarithmic: false,
            series,
        };
        written.extend(write_line_chart(&chart, &directory.join(format!("wheels_{}", file_name(vehicle))), formats)?);
    }
    Ok(written)
}

/// The legend label of an output's part in its history plot.
fn part_label(part: OutputPart) -> &'static str {
    match part {
        OutputPart::Dynamic => "dynamic",
        OutputPart::Static => "static",
        OutputPart::QuasiStatic => "quasi static",
        OutputPart::Inertia => "inertia",
    }
}

/// The range (dB) below its largest value over which a running level is drawn.
const LEVEL_PLOT_RANGE_DB: f64 = 40.0;

/// The running vibration level of an acceleration history (m/s², at `sample_rate` Hz) against
/// `times` (s), as a level meter reads it, unweighted, in dB re 1e-5 m/s²: the exponentially
/// averaged level and the linear running RMS of the MTVV, with the time constant and
/// integration time of the summary's `window`, each with its largest value over that window
/// dashed (the summary's `vl_max_db` and the MTVV as a level: the same functions over the same
/// samples), drawn down to [`LEVEL_PLOT_RANGE_DB`] below it. None when the levels cannot be
/// computed (a record shorter than a sample, a window outside the record).
fn running_level_chart(
    name: &str,
    quantity: &str,
    times: &[f64],
    acceleration: &[f64],
    window: &LevelWindowRecord,
    sample_rate: f64,
) -> Option<LineChart> {
    let (tau, integration) = (window.time_constant_s, window.integration_s);
    let exponential = running_rms(acceleration, sample_rate, tau).ok()?;
    let linear = running_linear_rms(acceleration, sample_rate, integration).ok()?;
    // The window's samples: its ends are sample times (`LevelWindow::resolve`).
    let first = (window.from_s * sample_rate).round() as usize;
    let last = ((window.to_s * sample_rate).round() as usize).min(acceleration.len().checked_sub(1)?);
    if first > last {
        return None;
    }
    let level = |rms: &[f64], label: String, what: &str| {
        let mut y: Vec<f64> = rms.iter().map(|a| vibration_level_db(*a)).collect();
        let largest = y[first..=last].iter().copied().filter(|v| v.is_finite()).fold(f64::NEG_INFINITY, f64::max);
        // The rise from silence (a zero RMS has no level) is left out below LEVEL_PLOT_RANGE_DB
        // under the largest, as a meter's display range would.
        for value in &mut y {
            if value.is_nan() || *value < largest - LEVEL_PLOT_RANGE_DB {
                *value = f64::NAN;
            }
        }
        Series {
            label,
            x: times.to_vec(),
            reference: largest
                .is_finite()
                .then(|| Reference { label: format!("{what} {largest:.1} dB"), value: largest }),
            y,
            band: None,
        }
    };
    let whole = first == 0 && last + 1 == acceleration.len();
    let over = if whole {
        String::new()
    } else {
        format!(", largest over {} to {} s", tick(window.from_s), tick(window.to_s))
    };
    let standard =
        |value: f64, default: f64, name: &str| if value == default { format!(" ({name})") } else { String::new() };
    Some(LineChart {
        title: format!("{}: running vibration level (unweighted{over})", output_words(name, quantity)),
        x_label: "time (s)".into(),
        y_label: format!("running level ({LEVEL_UNIT})"),
        x_logarithmic: false,
        y_logarithmic: false,
        series: vec![
            level(
                &exponential,
                format!("exponential, τ = {tau} s{}", standard(tau, JAPANESE_METER_TIME_CONSTANT_S, "JIS C 1510")),
                "largest VL",
            ),
            level(
                &linear,
                format!("linear, {integration} s{}", standard(integration, ISO_2631_MTVV_INTEGRATION_S, "ISO 2631-1")),
                "MTVV",
            ),
        ],
    })
}

/// The non-exceedance probabilities written as secondary ticks on probability papers.
const PAPER_PROBABILITIES: [f64; 13] = [0.001, 0.01, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99, 0.999];

/// One probability paper of a study: the ordered sample at its reduced variates, with the
/// summary's fitted line and the least-squares line, as in `probability_papers.csv`.
struct PaperChart {
    title: String,
    /// Horizontal axis label (the metric, with its unit).
    x_label: String,
    /// Vertical axis label (the reduced variate).
    y_label: String,
    paper: ProbabilityPaper,
    /// Fitted-line legend text.
    fit_label: String,
    /// (value, reduced variate) of the ordered sample.
    points: Vec<(f64, f64)>,
    /// (value on the fitted line, reduced variate).
    fitted: Vec<(f64, f64)>,
    /// (value on the least-squares line, reduced variate).
    regression: Vec<(f64, f64)>,
}

/// The room (px) right of a probability paper's plot area for its probability axis.
const PROBABILITY_AXIS: u32 = 100;

fn draw_paper<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &PaperChart,
    path: &Path,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(|e| draw_error(path, e))?;
    let every = || chart.points.iter().chain(&chart.fitted).chain(&chart.regression);
    let logarithmic = chart.paper == ProbabilityPaper::Lognormal;
    let x = Axis::fitted(&chart.x_label, every().map(|p| p.0), logarithmic);
    let y = Axis::fitted(&chart.y_label, every().map(|p| p.1), false);
    let legend = vec![
        LegendEntry { label: chart.fit_label.clone(), swatch: Swatch::Line(colour(1)) },
        LegendEntry { label: "least-squares line of the points".into(), swatch: Swatch::Dashed(colour(2)) },
        LegendEntry { label: "samples at i/(n + 1)".into(), swatch: Swatch::Marker(0, false) },
    ];
    let room = PROBABILITY_AXIS + legend_room(&legend);
    let mut area =
        frame(root, &chart.title, TITLE_SIZE, &x, &y, room, BOTH_DESCRIPTIONS).map_err(|e| draw_error(path, e))?;
    let (s_low, s_high) = (y.low, y.high);
    let keys: Vec<(f64, f64)> = PAPER_PROBABILITIES
        .iter()
        .filter_map(|p| chart.paper.reduced_variate(*p).ok().map(|s| (s, *p)))
        .filter(|(s, _)| (s_low..=s_high).contains(s))
        .collect();
    // The right axis: non-exceedance probabilities at their reduced variates.
    let right = x.high;
    let (top, bottom) = (area.backend_coord(&(right, s_high)), area.backend_coord(&(right, s_low)));
    let origin = root.get_base_pixel();
    let local = |p: (i32, i32)| (p.0 - origin.0, p.1 - origin.1);
    let (top, bottom) = (local(top), local(bottom));
    root.draw(&PathElement::new(vec![top, bottom], BLACK)).map_err(|e| draw_error(path, e))?;
    let label = text(TICK_SIZE).pos(Pos::new(HPos::Left, VPos::Center));
    for (s, p) in &keys {
        let (px, py) = local(area.backend_coord(&(right, *s)));
        root.draw(&PathElement::new(vec![(px, py), (px + 6, py)], BLACK)).map_err(|e| draw_error(path, e))?;
        root.draw(&Text::new(tick(*p), (px + 9, py), label.clone())).map_err(|e| draw_error(path, e))?;
    }
    let description = text(AXIS_SIZE).transform(FontTransform::Rotate90).pos(Pos::new(HPos::Center, VPos::Center));
    root.draw(&Text::new("non-exceedance probability p (–)", (top.0 + 75, (top.1 + bottom.1) / 2), description))
        .map_err(|e| draw_error(path, e))?;
    let at = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
        points.iter().map(|(v, s)| (x.at(*v), *s)).filter(|(v, s)| v.is_finite() && s.is_finite()).collect()
    };
    area.draw_series(LineSeries::new(at(&chart.fitted), colour(1).stroke_width(2))).map_err(|e| draw_error(path, e))?;
    area.draw_series(DashedLineSeries::new(at(&chart.regression), 6, 4, colour(2).stroke_width(1)))
        .map_err(|e| draw_error(path, e))?;
    let marker = colour(0).filled();
    area.draw_series(at(&chart.points).into_iter().map(|point| Circle::new(point, 3, marker)))
        .map_err(|e| draw_error(path, e))?;
    let (columns, rows) = area.plotting_area().get_pixel_range();
    crate::chart_style::draw_legend(
        root,
        &legend,
        (columns.end - origin.0 + PROBABILITY_AXIS as i32 + 14, rows.start - origin.1),
    )
    .map_err(|e| draw_error(path, e))?;
    root.present().map_err(|e| draw_error(path, e))
}

fn write_paper(chart: &PaperChart, stem: &Path, formats: &[PlotFormat]) -> Result<Vec<PathBuf>, PlotError> {
    write_figure(&Figure::Paper(chart), stem, formats)
}

/// The plots of a Monte Carlo study, written into `directory`, from its tables as data
/// ([`Study::tables`](hashi_engine::study::Study::tables)): per assessed output and variant the
/// histogram of the metric (`tables.series`) and its probability papers
/// `probability_paper_<output>_<variant>_<paper>` (paper `normal`, `lognormal`,
/// `extreme_type_i`: the ordered sample, the fitted distribution of `summary.json` and the
/// least-squares line, from `tables.paper_rows`); per output the running mean and standard
/// deviation of every variant against the sample count (`convergence_<output>`, from
/// `tables.convergence_rows`). Each histogram shows the `codes`' values (impact factors, the
/// increment the metric is: DIF − 1 or the impact factor) as labelled vertical lines.
pub fn write_study_plots(
    tables: &StudyTables,
    outputs: &[String],
    metric: Metric,
    codes: &[CodeValue],
    variants: &[String],
    directory: &Path,
    formats: &[PlotFormat],
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(directory).map_err(|source| PlotError::Write { path: directory.to_path_buf(), source })?;
    let metric_words = match metric {
        Metric::ImpactFactor => "impact factor Y_dyn/Y_st − 1 (–)",
        Metric::DifIncrement => "DIF − 1 (–)",
    };
    let mut written = Vec::new();
    for output in outputs {
        let axis = format!("{}: {metric_words}", words(output));
        let axis = axis.as_str();
        let mut running = Vec::new();
        for variant in variants {
            let values = tables
                .series
                .iter()
                .find(|series| series.output == *output && series.variant == *variant)
                .map_or(&[][..], |series| series.values.as_slice());
            if values.is_empty() {
                continue;
            }
            let (low, high) =
                values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
            let bins = ((values.len() as f64).sqrt().ceil() as usize).clamp(5, 50);
            let width = if high > low { (high - low) / bins as f64 } else { 1e-3 * low.abs().max(1e-9) };
            let edges: Vec<f64> = (0..=bins).map(|k| low + k as f64 * width).collect();
            let mut counts = vec![0usize; bins];
            for value in values {
                let bin = (((value - low) / width).floor() as usize).min(bins - 1);
                counts[bin] += 1;
            }
            let stem = directory.join(format!("histogram_{}_{}", file_name(output), file_name(variant)));
            let chart = Histogram {
                title: format!("{output}, variant {variant}: {} samples", values.len()),
                x_label: axis.into(),
                fit: normal_density(values, width, (low, low + bins as f64 * width)),
                edges,
                counts,
                code_values: codes
                    .iter()
                    .map(|code| Reference {
                        label: format!("{} {}", code_words(&code.code), tick_3(code.value)),
                        value: code.value,
                    })
                    .collect(),
            };
            written.extend(write_histogram(&chart, &stem, formats)?);
            written.extend(write_study_papers(tables, output, variant, axis, directory, formats)?);
            // Running statistics: count, mean, std after every sample.
            let (mut mean, mut deviation, mut errors) = (Vec::new(), Vec::new(), Vec::new());
            for row in tables.convergence_rows.iter().filter(|row| row.output == *output && row.variant == *variant) {
                let (count, std) = (row.count as f64, row.std);
                if let Some(value) = row.mean {
                    mean.push((count, value));
                    // The standard error of the mean after `count` samples: s/√n.
                    errors.push(std.map_or(f64::NAN, |s| 2.0 * s / count.max(1.0).sqrt()));
                }
                if let Some(value) = std {
                    deviation.push((count, value));
                }
            }
            let (x, y) = mean.into_iter().unzip();
            let band = Band { label: format!("{variant}: ± 2 standard errors"), half_widths: errors };
            running.push(Series { label: format!("{variant}: mean"), x, y, reference: None, band: Some(band) });
            let (x, y) = deviation.into_iter().unzip();
            running.push(Series { label: format!("{variant}: standard deviation"), x, y, ..Series::default() });
        }
        if running.is_empty() {
            continue;
        }
        let chart = LineChart {
            title: format!("{}: running mean and standard deviation of the {}", words(output), words(metric.name())),
            x_label: "samples (count)".into(),
            y_label: metric_words.into(),
            x_logarithmic: false,
            y_logarithmic: false,
            series: running,
        };
        written.extend(write_line_chart(
            &chart,
            &directory.join(format!("convergence_{}", file_name(output))),
            formats,
        )?);
    }
    Ok(written)
}

/// The normal density with the sample mean μ and standard deviation σ of `values`, in counts per bin of
/// `width` (n × width × φ), over the bins `edges` (first, last) and a bin beyond, at most 4
/// standard deviations from the mean; none for fewer than 3 values or no spread.
fn normal_density(values: &[f64], width: f64, edges: (f64, f64)) -> Option<Series> {
    let n = values.len() as f64;
    if values.len() < 3 {
        return None;
    }
    let mean = values.iter().sum::<f64>() / n;
    let std = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    if !(std > 0.0 && std.is_finite() && width > 0.0) {
        return None;
    }
    // Over the bins and a bin beyond each end, at most 4 standard deviations from the mean.
    let low = (mean - 4.0 * std).max(edges.0 - width);
    let high = (mean + 4.0 * std).min(edges.1 + width);
    if !(low.is_finite() && high.is_finite()) || high <= low {
        return None;
    }
    let x: Vec<f64> = (0..=160).map(|k| low + (high - low) * f64::from(k) / 160.0).collect();
    let scale = n * width / (std * (2.0 * std::f64::consts::PI).sqrt());
    let y = x.iter().map(|v| scale * (-0.5 * ((v - mean) / std).powi(2)).exp()).collect();
    let label = format!("normal fit, μ = {}, σ = {}", tick_3(mean), tick_3(std));
    Some(Series { label, x, y, ..Series::default() })
}

/// A number with 3 significant digits and a true minus sign.
fn tick_3(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return tick(value);
    }
    let power = value.abs().log10().floor() as i32;
    let decimals = (2 - power).max(0) as usize;
    if !(-4..5).contains(&power) {
        return tick(value);
    }
    format!("{value:.decimals$}").replace('-', "\u{2212}")
}

/// The probability papers of one output and variant from the rows of `probability_papers.csv`;
/// a paper without rows (the samples cannot go on it) is not drawn.
fn write_study_papers(
    tables: &StudyTables,
    output: &str,
    variant: &str,
    axis: &str,
    directory: &Path,
    formats: &[PlotFormat],
) -> Result<Vec<PathBuf>, PlotError> {
    let rows: Vec<_> = tables.paper_rows.iter().filter(|row| row.output == output && row.variant == variant).collect();
    let mut written = Vec::new();
    for (name, paper) in [
        ("normal", ProbabilityPaper::Normal),
        ("lognormal", ProbabilityPaper::Lognormal),
        ("extreme_type_i", ProbabilityPaper::ExtremeTypeI),
    ] {
        let mut points = Vec::new();
        let mut fitted = Vec::new();
        let mut regression = Vec::new();
        // On lognormal paper the abscissa is ln x; the horizontal axis is x on a log scale.
        let value_of = |abscissa: f64| if paper == ProbabilityPaper::Lognormal { abscissa.exp() } else { abscissa };
        for row in rows.iter().filter(|row| row.paper == name) {
            let (value, reduced) = (row.value, row.reduced_variate);
            points.push((value, reduced));
            fitted.push((value_of(row.fit_abscissa), reduced));
            regression.push((value_of(row.regression_abscissa), reduced));
        }
        if points.is_empty() {
            continue;
        }
        let (paper_name, y_label, fit_label, x_label) = match paper {
            ProbabilityPaper::Normal => {
                ("normal", "standard normal variate Φ⁻¹(p) (–)", "fitted normal: x = μ + σ s", axis.to_string())
            }
            ProbabilityPaper::Lognormal => (
                "lognormal",
                "standard normal variate Φ⁻¹(p) (–)",
                "fitted lognormal: ln x = μ_ln + σ_ln s",
                format!("{axis}, logarithmic scale"),
            ),
            ProbabilityPaper::ExtremeTypeI => (
                "extreme type I",
                "reduced variate −ln(−ln p) (–)",
                "fitted extreme type I: x = u + s/α",
                axis.to_string(),
            ),
        };
        let chart = PaperChart {
            title: format!("{output}, variant {variant}: {paper_name} probability paper, {} samples", points.len()),
            x_label,
            y_label: y_label.into(),
            paper,
            fit_label: fit_label.into(),
            points,
            fitted,
            regression,
        };
        let stem = directory.join(format!("probability_paper_{}_{}_{name}", file_name(output), file_name(variant)));
        written.extend(write_paper(&chart, &stem, formats)?);
    }
    Ok(written)
}

/// The largest displacement of a drawn mode shape, as a fraction of the model's largest
/// dimension.
const MODE_AMPLITUDE: f64 = 0.08;

/// One mode shape in an axonometric view: the mesh's edges undeformed and displaced.
struct ModeView<'a> {
    title: String,
    /// A line under the view (the displacement scale).
    note: String,
    /// Undeformed points (m).
    points: &'a [[f64; 3]],
    /// Displaced points (m): points + scale × the mode's translations.
    displaced: Vec<[f64; 3]>,
    /// Per cell the points of its edges as one polyline (closed for shells) and its group.
    polylines: &'a [(Vec<usize>, usize)],
    /// The drawn box per model axis (m).
    ranges: [(f64, f64); 3],
}

/// The plotters 3-D coordinates of a model point: plotters' second axis is vertical and its
/// third points towards the viewer, so it is −y (a right-handed view, y into the picture).
fn view_point(point: &[f64; 3]) -> (f64, f64, f64) {
    (point[0], point[2], -point[1])
}

/// 0 for a value of round-off size against `scale` (a tick at 0 computed as 2e-16).
fn snap(value: f64, scale: f64) -> f64 {
    if value.abs() <= 1e-12 * scale { 0.0 } else { value }
}

fn draw_mode<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, view: &ModeView, path: &Path) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(|e| draw_error(path, e))?;
    let [x, y, z] = view.ranges;
    let mut chart = ChartBuilder::on(root)
        .caption(&view.title, (FAMILY, 22))
        .margin(20)
        .build_cartesian_3d(x.0..x.1, z.0..z.1, -y.1..-y.0)
        .map_err(|e| draw_error(path, e))?;
    // Box edges in pixels proportional to the model's extents (true aspect), scaled so that the
    // projected box fills the area: probe with the longest edge 1000 pixels, then rescale.
    let lengths = [x.1 - x.0, z.1 - z.0, y.1 - y.0];
    let longest = lengths.iter().copied().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let sizes = |longest_pixels: f64| -> (i32, i32, i32) {
        let size = |length: f64| ((length / longest * longest_pixels).round() as i32).max(2);
        (size(lengths[0]), size(lengths[1]), size(lengths[2]))
    };
    let projection = |mut builder: plotters::coord::ranged3d::ProjectionMatrixBuilder| {
        builder.yaw = 0.45;
        builder.pitch = 0.4;
        builder.scale = 1.0;
        builder.into_matrix()
    };
    let probe = 1000.0;
    chart.set_3d_pixel_range(sizes(probe));
    chart.with_projection(projection);
    let corners: Vec<(i32, i32)> = [x.0, x.1]
        .iter()
        .flat_map(|a| [z.0, z.1].into_iter().flat_map(move |b| [-y.1, -y.0].into_iter().map(move |c| (*a, b, c))))
        .map(|corner| chart.as_coord_spec().translate(&corner))
        .collect();
    let extent = |pick: fn(&(i32, i32)) -> i32| {
        let values = corners.iter().map(pick);
        f64::from(values.clone().max().unwrap_or(1) - values.min().unwrap_or(0)).max(1.0)
    };
    let (width, height) = chart.plotting_area().dim_in_pixel();
    let fit = (0.82 * f64::from(width) / extent(|c| c.0)).min(0.78 * f64::from(height) / extent(|c| c.1));
    chart.set_3d_pixel_range(sizes(probe * fit));
    chart.with_projection(projection);
    chart
        .configure_axes()
        .label_style((FAMILY, 12))
        .light_grid_style(RGBColor(238, 238, 238))
        .bold_grid_style(RGBColor(215, 215, 215))
        .max_light_lines(1)
        .x_formatter(&|v| tick(snap(*v, longest)))
        .y_formatter(&|v| tick(snap(*v, longest)))
        .z_formatter(&|v| tick(snap(-*v, longest)))
        .draw()
        .map_err(|e| draw_error(path, e))?;
    // Axis names beside the box edge each axis is drawn along: plotters draws an axis on the
    // edge, among those on a back panel, of least projected depth (then highest on screen).
    let spec = chart.as_coord_spec();
    let corner = |axis: usize, high: bool, a: bool, b: bool| -> (f64, f64, f64) {
        let pick = |range: (f64, f64), upper: bool| if upper { range.1 } else { range.0 };
        let (v, w) = ((z.0, z.1), (-y.1, -y.0));
        match axis {
            0 => (pick(x, high), pick(v, a), pick(w, b)),
            1 => (pick(x, a), pick(v, high), pick(w, b)),
            _ => (pick(x, a), pick(v, b), pick(w, high)),
        }
    };
    // The back panels: per chart coordinate whether its high end is the farther from the viewer.
    let depth_of = |point: (f64, f64, f64)| spec.projected_depth(&point.0, &point.1, &point.2);
    let all_low = depth_of((x.0, z.0, -y.1));
    let back_high = [
        depth_of((x.1, z.0, -y.1)) > all_low,
        depth_of((x.0, z.1, -y.1)) > all_low,
        depth_of((x.0, z.0, -y.0)) > all_low,
    ];
    let centre = {
        let (columns, rows) = chart.plotting_area().get_pixel_range();
        (0.5 * f64::from(columns.start + columns.end), 0.5 * f64::from(rows.start + rows.end))
    };
    let mut names = Vec::with_capacity(3);
    for (axis, name) in [(0, "x (m)"), (1, "z (m)"), (2, "y (m)")] {
        let others = match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        let depth = |(a, b): (bool, bool)| {
            let (start, end) = (corner(axis, false, a, b), corner(axis, true, a, b));
            let depth =
                spec.projected_depth(&start.0, &start.1, &start.2) + spec.projected_depth(&end.0, &end.1, &end.2);
            (depth, spec.translate(&start).1 + spec.translate(&end).1)
        };
        // Candidates: the edges on a back panel.
        let Some((a, b)) = [(false, false), (false, true), (true, false), (true, true)]
            .into_iter()
            .filter(|(a, b)| *a == back_high[others.0] || *b == back_high[others.1])
            .min_by_key(|e| depth(*e))
        else {
            continue;
        };
        // Beside the middle of the edge, away from the box's centre, past the tick labels.
        let (first, second) = (spec.translate(&corner(axis, false, a, b)), spec.translate(&corner(axis, true, a, b)));
        let middle = (0.5 * f64::from(first.0 + second.0), 0.5 * f64::from(first.1 + second.1));
        let along = (f64::from(second.0 - first.0), f64::from(second.1 - first.1));
        let length = along.0.hypot(along.1).max(1.0);
        let along = (along.0 / length, along.1 / length);
        let outward = (middle.0 - centre.0, middle.1 - centre.1);
        let projection = outward.0 * along.0 + outward.1 * along.1;
        let normal = (outward.0 - projection * along.0, outward.1 - projection * along.1);
        let size = normal.0.hypot(normal.1);
        let normal = if size > 1.0 { (normal.0 / size, normal.1 / size) } else { (0.0, 1.0) };
        let distance = if axis == 1 { 70.0 } else { 48.0 };
        let at = ((middle.0 + distance * normal.0) as i32, (middle.1 + distance * normal.1) as i32);
        names.push((name, at));
    }
    let style = TextStyle::from((FAMILY, 16).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
    for (name, at) in names {
        root.draw(&Text::new(name, at, style.clone())).map_err(|e| draw_error(path, e))?;
    }
    // Edges projected to pixels here, with repeated pixels dropped.
    let pixels = |points: &[[f64; 3]], line: &[usize]| -> Vec<(i32, i32)> {
        let mut pixels: Vec<(i32, i32)> =
            line.iter().filter_map(|p| points.get(*p)).map(|point| spec.translate(&view_point(point))).collect();
        pixels.dedup();
        pixels
    };
    let grey = RGBColor(160, 160, 160).stroke_width(1);
    for deformed in [false, true] {
        for (line, group) in view.polylines {
            let (points, style) = if deformed {
                // Beams 2 pixels wide; shell outlines 1 (plotters' wide polylines spike at sharp
                // turns of a short outline, in PNG).
                (view.displaced.as_slice(), colour(*group).stroke_width(if line.len() == 2 { 2 } else { 1 }))
            } else {
                (view.points, grey)
            };
            let line = pixels(points, line);
            if line.len() > 1 {
                root.draw(&PathElement::new(line, style)).map_err(|e| draw_error(path, e))?;
            }
        }
    }
    let note = TextStyle::from((FAMILY, 15).into_font()).pos(Pos::new(HPos::Left, VPos::Bottom));
    let (_, root_height) = root.dim_in_pixel();
    root.draw(&Text::new(view.note.as_str(), (15, root_height as i32 - 10), note)).map_err(|e| draw_error(path, e))?;
    root.present().map_err(|e| draw_error(path, e))
}

/// The translations (m per unit modal coordinate) of every point of `mesh` in mode `mode`:
/// the point's node's translation plus θ × offset for the offset ends of beams (as
/// [`crate::vtk::write_modes`] writes them).
fn point_translations(
    mesh: &crate::vtk::VtkMesh,
    dofs: &DofMap,
    shapes: faer::MatRef<'_, f64>,
    mode: usize,
) -> Vec<[f64; 3]> {
    let value = |node: usize, dof: Dof| -> f64 {
        dofs.expansion(NodeId(node), dof).iter().map(|(equation, c)| c * shapes[(*equation, mode)]).sum()
    };
    mesh.point_nodes
        .iter()
        .map(|(node, r)| {
            let u = [value(*node, Dof::TranslationX), value(*node, Dof::TranslationY), value(*node, Dof::TranslationZ)];
            let t = [value(*node, Dof::RotationX), value(*node, Dof::RotationY), value(*node, Dof::RotationZ)];
            [u[0] + t[1] * r[2] - t[2] * r[1], u[1] + t[2] * r[0] - t[0] * r[2], u[2] + t[0] * r[1] - t[1] * r[0]]
        })
        .collect()
}

/// The largest rotation (rad per unit modal coordinate) of the nodes of `mesh` in mode `mode`.
fn point_rotations(mesh: &crate::vtk::VtkMesh, dofs: &DofMap, shapes: faer::MatRef<'_, f64>, mode: usize) -> f64 {
    let value = |node: usize, dof: Dof| -> f64 {
        dofs.expansion(NodeId(node), dof).iter().map(|(equation, c)| c * shapes[(*equation, mode)]).sum()
    };
    mesh.point_nodes
        .iter()
        .map(|(node, _)| {
            let t = [value(*node, Dof::RotationX), value(*node, Dof::RotationY), value(*node, Dof::RotationZ)];
            (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt()
        })
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max)
}

/// Writes the first `count` modes of `bridge` as axonometric views, `directory/mode_01.png`,
/// `mode_01.svg`, …: the mesh's edges (beams as lines, shells as their outlines) undeformed in
/// thin grey and displaced by the mode's translations in colour (one colour per element group),
/// scaled so that the largest displacement is 8 % of the model's largest dimension; axes x, y, z
/// in m; title `mode k: f = … Hz (label)`. `shapes` are the mode shapes (equations × modes, as
/// from the eigen-solution on `dofs`), `frequencies_hz` one per mode, `labels` one per mode or
/// empty. Shapes that do not match `dofs` or the frequencies are [`PlotError::Data`].
pub fn write_mode_shape_plots(
    bridge: &GeneratedBridge,
    dofs: &DofMap,
    shapes: faer::MatRef<'_, f64>,
    frequencies_hz: &[f64],
    labels: &[String],
    count: usize,
    directory: &Path,
    formats: &[PlotFormat],
) -> Result<Vec<PathBuf>, PlotError> {
    if shapes.nrows() != dofs.equation_count() || shapes.ncols() < frequencies_hz.len() {
        return Err(PlotError::Data {
            path: directory.to_path_buf(),
            message: format!(
                "{} mode shapes of {} rows for {} frequencies and {} equations",
                shapes.ncols(),
                shapes.nrows(),
                frequencies_hz.len(),
                dofs.equation_count()
            ),
        });
    }
    std::fs::create_dir_all(directory).map_err(|source| PlotError::Write { path: directory.to_path_buf(), source })?;
    let mesh = crate::vtk::vtk_mesh(bridge);
    let polylines: Vec<(Vec<usize>, usize)> = mesh
        .cells
        .iter()
        .zip(&mesh.cell_groups)
        .map(|((_, points), group)| {
            let mut line = points.clone();
            if line.len() > 2 {
                line.push(line[0]);
            }
            (line, usize::try_from(*group).unwrap_or(0))
        })
        .collect();
    let mut low = [f64::INFINITY; 3];
    let mut high = [f64::NEG_INFINITY; 3];
    for point in mesh.points.iter().filter(|p| p.iter().all(|c| c.is_finite())) {
        for axis in 0..3 {
            low[axis] = low[axis].min(point[axis]);
            high[axis] = high[axis].max(point[axis]);
        }
    }
    if !low[0].is_finite() {
        (low, high) = ([0.0; 3], [0.0; 3]);
    }
    let largest = (0..3).map(|axis| high[axis] - low[axis]).fold(0.0, f64::max);
    let largest = if largest > 0.0 { largest } else { 1.0 };
    let amplitude = MODE_AMPLITUDE * largest;
    let ranges: [(f64, f64); 3] =
        std::array::from_fn(|axis| (low[axis] - 1.2 * amplitude, high[axis] + 1.2 * amplitude));
    let mut written = Vec::new();
    for mode in 0..count.min(frequencies_hz.len()) {
        let translations = point_translations(&mesh, dofs, shapes, mode);
        let biggest = translations
            .iter()
            .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
            .filter(|u| u.is_finite())
            .fold(0.0, f64::max);
        let rotations = point_rotations(&mesh, dofs, shapes, mode);
        // A mode of rotations only (e.g. the torsion of a beam on its axis) has translations of
        // round-off size: scaled up they would be noise, so it is drawn undeformed.
        let significant = biggest > 1e-9 * rotations * largest && biggest > 0.0;
        let scale = if significant { amplitude / biggest } else { 0.0 };
        let displaced: Vec<[f64; 3]> = mesh
            .points
            .iter()
            .zip(&translations)
            .map(|(p, u)| std::array::from_fn(|axis| p[axis] + scale * u[axis]))
            .collect();
        let label = labels.get(mode).map(|l| format!(" ({l})")).unwrap_or_default();
        let view = ModeView {
            title: format!("mode {}: f = {:.4} Hz{label}", mode + 1, frequencies_hz[mode]),
            note: if scale > 0.0 {
                format!(
                    "mass-normalised translations × {} (largest displacement {} m = 8 % of {} m)",
                    tick(scale),
                    tick(amplitude),
                    tick(largest)
                )
            } else {
                format!(
                    "translations negligible (largest rotation {} rad per unit modal coordinate): undeformed mesh only",
                    tick(rotations)
                )
            },
            points: &mesh.points,
            displaced,
            polylines: &polylines,
            ranges,
        };
        let width = if frequencies_hz.len() > 99 { 3 } else { 2 };
        let stem = directory.join(format!("mode_{:0width$}", mode + 1));
        written.extend(write_figure(&Figure::Mode(&view), &stem, formats)?);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart_style::bounds;

    #[test]
    fn thinning_keeps_the_extremes_in_order() {
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let mut y: Vec<f64> = x.iter().map(|t| (t * 0.001).sin()).collect();
        y[54_321] = 7.0;
        y[12_345] = -9.0;
        let kept = drawn_points(&Series { label: String::new(), x, y, ..Series::default() }, false, false);
        assert!(kept.len() <= 2 * BUCKETS + 2, "{}", kept.len());
        assert!(kept.contains(&(54_321.0, 7.0)) && kept.contains(&(12_345.0, -9.0)));
        assert!(kept.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn nominal_band_names() {
        let names: Vec<String> =
            [-10, -9, 0, 5, 15, 19, 20].iter().map(|k| nominal_frequency(10f64.powf(*k as f64 / 10.0))).collect();
        assert_eq!(names, ["0.1", "0.125", "1", "3.15", "31.5", "80", "100"]);
    }

    #[test]
    fn logarithmic_axes_leave_out_non_positive_values() {
        let series = Series { x: vec![0.0, 1.0, 2.0, 3.0], y: vec![1.0, -1.0, 0.0, 4.0], ..Series::default() };
        assert_eq!(drawn_points(&series, true, true), vec![(3.0, 4.0)]);
        assert_eq!(bounds([0.0, -2.0].into_iter(), true), (0.1, 10.0));
    }
}
