//! The one chart style of every plot: the font, sizes and colours, axes with ticks at round
//! values (zero exactly zero), one number format per axis, logarithmic axes labelled by
//! decades, and legends drawn outside the plotted data. A plot says what it shows (its axes and
//! series); how it looks is decided here.
//!
//! Logarithmic axes are drawn as linear axes of log10 of the value (ticks and grid placed and
//! labelled here), so every chart has the same coordinate type.

use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A drawing backend refused to draw (plotters' error is generic over the backend, so its
/// message is kept).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct DrawingError {
    /// The backend's message.
    pub message: String,
}

impl DrawingError {
    /// The error of a backend.
    pub fn new(error: impl std::fmt::Display) -> Self {
        DrawingError { message: error.to_string() }
    }
}

/// The bundled font (DejaVu Sans).
pub const FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// The family name plotters is asked for; registered with [`FONT`].
pub const FAMILY: &str = "sans-serif";
/// The size of a single chart (pixels).
pub const SIZE: (u32, u32) = (1000, 600);
/// Text sizes (px per em): title, axis descriptions, tick labels, legend and panel captions.
pub const TITLE_SIZE: u32 = 21;
/// Axis description text size.
pub const AXIS_SIZE: u32 = 17;
/// Tick label text size.
pub const TICK_SIZE: u32 = 14;
/// Legend text size.
pub const LEGEND_SIZE: u32 = 14;
/// The minus sign of numbers (U+2212 MINUS SIGN, which the bundled font has).
pub const MINUS: char = '\u{2212}';
/// The sign of a dimensionless unit, `(–)`.
pub const NO_UNIT: &str = "–";
/// The border colour of a legend box (#787878), which nothing else uses.
pub const LEGEND_BORDER: RGBColor = RGBColor(120, 120, 120);
/// Grid lines at ticks and at minor ticks.
const GRID: RGBColor = RGBColor(222, 222, 222);
const MINOR_GRID: RGBColor = RGBColor(242, 242, 242);

/// Registers the bundled font with plotters (once).
pub fn register_font() -> Result<(), crate::plots::PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let loaded = *REGISTERED.get_or_init(|| {
        let normal = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok();
        let bold = plotters::style::register_font(FAMILY, FontStyle::Bold, FONT).is_ok();
        normal && bold
    });
    if loaded { Ok(()) } else { Err(crate::plots::PlotError::Font) }
}

/// Sixteen distinguishable colours (the "tab10" set without grey, then olive, grey and lighter
/// shades), so that comparisons of up to 16 cases repeat none.
pub const COLOURS: [RGBColor; 16] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(127, 127, 127),
    RGBColor(174, 199, 232),
    RGBColor(255, 152, 150),
    RGBColor(152, 223, 138),
    RGBColor(255, 187, 120),
    RGBColor(197, 176, 213),
    RGBColor(0, 0, 0),
];

/// The colour of series `index`.
pub fn colour(index: usize) -> RGBColor {
    COLOURS[index % COLOURS.len()]
}

/// A text style of the chart font.
pub fn text(size: u32) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font())
}

/// `text` with every hyphen-minus before a digit, a point or at the start replaced by U+2212.
pub fn with_minus(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len() + 2);
    for (index, c) in chars.iter().enumerate() {
        let next = chars.get(index + 1).copied();
        let before_number = next.is_some_and(|n| n.is_ascii_digit() || n == '.');
        let after_space = index == 0 || chars[index - 1] == ' ' || chars[index - 1] == '(';
        if *c == '-' && before_number && after_space { out.push(MINUS) } else { out.push(*c) }
    }
    out
}

/// `n` in superscript digits, e.g. `⁻³`.
pub fn superscript(n: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut out = String::new();
    if n < 0 {
        out.push('⁻');
    }
    for digit in n.unsigned_abs().to_string().bytes() {
        out.push(DIGITS[usize::from(digit - b'0')]);
    }
    out
}

/// About `count` round values (1, 2 or 5 × 10ᵏ apart) in [low, high]; a tick of round-off size
/// against the range (|t| < 1e-9 × range) is exactly 0.
pub fn linear_ticks(low: f64, high: f64, count: usize) -> Vec<f64> {
    if !(low.is_finite() && high.is_finite() && high > low) {
        return Vec::new();
    }
    let rough = (high - low) / count.max(1) as f64;
    let power = 10f64.powf(rough.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * power).find(|s| *s >= rough * 0.999).unwrap_or(10.0 * power);
    let first = (low / step - 1e-9).ceil() as i64;
    let last = (high / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).map(|t| if t.abs() < 1e-9 * (high - low) { 0.0 } else { t }).collect()
}

/// The tick values of a logarithmic axis over [low, high] (low > 0): the decades, with 2 and 5
/// times them when fewer than three decades are in range, and round linear values when not
/// even those give two ticks. Also the minor (grid) values, 2–9 times each decade, when at most
/// six decades are in range.
pub fn logarithmic_ticks(low: f64, high: f64) -> (Vec<f64>, Vec<f64>) {
    if !(low > 0.0 && high > low && high.is_finite()) {
        return (Vec::new(), Vec::new());
    }
    let (first, last) = (low.log10().floor() as i32, high.log10().ceil() as i32);
    let inside = |v: &f64| *v >= low * (1.0 - 1e-9) && *v <= high * (1.0 + 1e-9);
    let decades: Vec<f64> = (first..=last).map(|k| 10f64.powi(k)).filter(inside).collect();
    let mut ticks = decades.clone();
    if decades.len() < 3 {
        ticks = (first..=last).flat_map(|k| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(k))).filter(inside).collect();
    }
    if ticks.len() < 2 {
        ticks = linear_ticks(low, high, 4).into_iter().filter(|t| *t > 0.0).collect();
    }
    let minor = if last - first <= 6 {
        (first..=last)
            .flat_map(|k| (2..10).map(move |m| f64::from(m) * 10f64.powi(k)))
            .filter(inside)
            .filter(|v| !ticks.iter().any(|t| (t / v - 1.0).abs() < 1e-9))
            .collect()
    } else {
        Vec::new()
    };
    (ticks, minor)
}

/// How the ticks of one axis are written (the same for all its ticks).
#[derive(Clone, Debug, PartialEq)]
pub enum TickFormat {
    /// Fixed point with this many decimals.
    Fixed(usize),
    /// A mantissa with this many decimals × 10ⁿ, the same n on every tick (very small or large
    /// magnitudes): (decimals, n).
    Scientific(usize, i32),
    /// Plain decimals, as many as each value needs (logarithmic axes within 0.001–10 000).
    Plain,
    /// Decades as 10ⁿ, other values as m×10ⁿ (logarithmic axes).
    Decades,
}

impl TickFormat {
    /// The format of the linear ticks `ticks` (evenly spaced).
    pub fn linear(ticks: &[f64]) -> TickFormat {
        let largest = ticks.iter().map(|t| t.abs()).fold(0.0, f64::max);
        let step = match ticks {
            [a, b, ..] => (b - a).abs(),
            _ => largest,
        };
        if largest == 0.0 || step == 0.0 {
            return TickFormat::Fixed(0);
        }
        let step_power = (step.log10() + 1e-9).floor() as i32;
        // Decimals that resolve the step (5 × 10ᵏ and 2 × 10ᵏ need k, 1 × 10ᵏ too).
        let decimals = (-step_power).max(0) as usize;
        if !(1e-3..1e5).contains(&largest) || decimals > 5 {
            let largest_power = (largest.log10() + 1e-9).floor() as i32;
            TickFormat::Scientific((largest_power - step_power).clamp(0, 4) as usize, largest_power)
        } else {
            TickFormat::Fixed(decimals)
        }
    }

    /// The format of the logarithmic ticks `ticks`.
    pub fn logarithmic(ticks: &[f64]) -> TickFormat {
        if ticks.iter().all(|t| (1e-3 * (1.0 - 1e-9)..=1e4 * (1.0 + 1e-9)).contains(t)) {
            TickFormat::Plain
        } else {
            TickFormat::Decades
        }
    }

    /// `value` written in this format (a true minus sign; 0 as `0`).
    pub fn format(&self, value: f64) -> String {
        if value == 0.0 {
            return "0".into();
        }
        if !value.is_finite() {
            return String::new();
        }
        let text = match self {
            TickFormat::Fixed(decimals) => format!("{value:.decimals$}"),
            TickFormat::Scientific(decimals, power) => {
                let mantissa = value / 10f64.powi(*power);
                format!("{mantissa:.decimals$}×10{}", superscript(*power))
            }
            TickFormat::Plain => {
                let power = (value.abs().log10() + 1e-9).floor() as i32;
                let decimals = (-power).max(0) as usize;
                let text = format!("{value:.decimals$}");
                // 0.02 needs 2 decimals, 1.5 one: trim beyond what the value needs.
                if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_string() } else { text }
            }
            TickFormat::Decades => {
                let power = (value.abs().log10() + 1e-9).floor() as i32;
                let mantissa = value / 10f64.powi(power);
                if (mantissa - 1.0).abs() < 1e-6 {
                    format!("10{}", superscript(power))
                } else {
                    format!("{}×10{}", mantissa.round(), superscript(power))
                }
            }
        };
        text.replace('-', &MINUS.to_string())
    }
}

/// The bounds of `values`, widened a little (and made non-empty).
pub fn bounds(values: impl Iterator<Item = f64>, logarithmic: bool) -> (f64, f64) {
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    for value in values.filter(|v| v.is_finite() && (!logarithmic || *v > 0.0)) {
        low = low.min(value);
        high = high.max(value);
    }
    if !low.is_finite() {
        return if logarithmic { (0.1, 10.0) } else { (-1.0, 1.0) };
    }
    if logarithmic {
        if high <= low * 1.0001 {
            return (low / 2.0, high * 2.0);
        }
        let ratio = (high / low).powf(0.03);
        return (low / ratio, high * ratio);
    }
    if high - low <= f64::EPSILON * high.abs().max(low.abs()).max(1e-300) {
        let pad = if low == 0.0 { 1.0 } else { 0.1 * low.abs() };
        return (low - pad, high + pad);
    }
    let pad = 0.05 * (high - low);
    (low - pad, high + pad)
}

/// One axis: its description, range, ticks and their format.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Description with the unit, e.g. `time (s)`.
    pub label: String,
    /// Logarithmic (drawn as log10 of the value).
    pub logarithmic: bool,
    /// The drawn range, in drawing coordinates (log10 of the value on logarithmic axes).
    pub low: f64,
    /// Upper end of the drawn range (drawing coordinates).
    pub high: f64,
    /// Tick values (values, not drawing coordinates).
    pub ticks: Vec<f64>,
    /// Minor grid values (values).
    pub minor: Vec<f64>,
    /// The format of every tick of this axis.
    pub format: TickFormat,
    /// Category names, one per integer position 0, 1, … (a category axis; else empty).
    pub categories: Vec<String>,
    /// Category names written vertically (many categories).
    pub upright: bool,
}

impl Axis {
    /// An axis over [low, high] (values; positive on a logarithmic axis).
    pub fn over(label: &str, low: f64, high: f64, logarithmic: bool) -> Axis {
        let label = label.to_string();
        if logarithmic {
            let (ticks, minor) = logarithmic_ticks(low, high);
            let format = TickFormat::logarithmic(&ticks);
            let (low, high) = (low.log10(), high.log10());
            Axis { label, logarithmic, low, high, ticks, minor, format, categories: Vec::new(), upright: false }
        } else {
            let ticks = linear_ticks(low, high, 8);
            let format = TickFormat::linear(&ticks);
            Axis {
                label,
                logarithmic,
                low,
                high,
                ticks,
                minor: Vec::new(),
                format,
                categories: Vec::new(),
                upright: false,
            }
        }
    }

    /// A category axis: `names` at positions 0, 1, …, written vertically if `upright`.
    pub fn categories(label: &str, names: &[String], upright: bool) -> Axis {
        let count = names.len().max(1);
        Axis {
            label: label.to_string(),
            logarithmic: false,
            low: -0.5,
            high: count as f64 - 0.5,
            ticks: (0..names.len()).map(|k| k as f64).collect(),
            minor: Vec::new(),
            format: TickFormat::Fixed(0),
            categories: names.to_vec(),
            upright,
        }
    }

    /// An axis over the finite (and on a logarithmic axis positive) `values`, padded a little.
    pub fn fitted(label: &str, values: impl Iterator<Item = f64>, logarithmic: bool) -> Axis {
        let (low, high) = bounds(values, logarithmic);
        Axis::over(label, low, high, logarithmic)
    }

    /// The drawing coordinate of a value (NaN for a non-positive value on a logarithmic axis).
    pub fn at(&self, value: f64) -> f64 {
        if self.logarithmic { if value > 0.0 { value.log10() } else { f64::NAN } } else { value }
    }

    /// The tick labels (or the category names), in order.
    pub fn tick_labels_or_categories(&self) -> Vec<String> {
        if self.categories.is_empty() { self.tick_labels() } else { self.categories.clone() }
    }

    /// The tick labels, in order.
    pub fn tick_labels(&self) -> Vec<String> {
        self.ticks.iter().map(|t| self.format.format(*t)).collect()
    }

    /// The label of the tick at drawing coordinate `coordinate`.
    fn label_at(&self, coordinate: f64) -> String {
        if !self.categories.is_empty() {
            let nearest = coordinate.round();
            return if (coordinate - nearest).abs() < 1e-6 && nearest >= 0.0 {
                self.categories.get(nearest as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            };
        }
        let value = if self.logarithmic { 10f64.powf(coordinate) } else { coordinate };
        let nearest = self.ticks.iter().copied().min_by(|a, b| {
            (self.at(*a) - coordinate)
                .abs()
                .partial_cmp(&(self.at(*b) - coordinate).abs())
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        self.format.format(nearest.unwrap_or(value))
    }

    /// The plotters coordinate of this axis, with its ticks as key points.
    fn coordinate(&self) -> Ticked {
        let (low, high) = if self.high > self.low { (self.low, self.high) } else { (self.low - 1.0, self.low + 1.0) };
        Ticked {
            low,
            high,
            ticks: self.ticks.iter().map(|t| self.at(*t)).collect(),
            minor: self.minor.iter().map(|t| self.at(*t)).collect(),
        }
    }
}

/// A linear plotters coordinate (drawing coordinates) whose key points are given: the ticks
/// (bold grid lines and labels) and the minor values (light grid lines).
#[derive(Clone, Debug, PartialEq)]
pub struct Ticked {
    low: f64,
    high: f64,
    ticks: Vec<f64>,
    minor: Vec<f64>,
}

impl Ranged for Ticked {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let fraction = (value - self.low) / (self.high - self.low);
        let length = f64::from(limit.1 - limit.0);
        if !fraction.is_finite() {
            return if fraction > 0.0 { limit.1 } else { limit.0 };
        }
        // As plotters' own f64 coordinate, with positions far outside the area clamped.
        let offset = (length * fraction + if length >= 0.0 { 1e-3 } else { -1e-3 }).clamp(-1e6, 1e6);
        limit.0 + if length >= 0.0 { offset.floor() as i32 } else { offset.ceil() as i32 }
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() { self.minor.clone() } else { self.ticks.clone() }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.low..self.high
    }
}

/// The coordinates of every chart.
pub type Coordinates = Cartesian2d<Ticked, Ticked>;

/// What a chart frame shows of its axes (small multiples write descriptions once per row or
/// column).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Descriptions {
    /// Draw the horizontal axis' description.
    pub x: bool,
    /// Draw the vertical axis' description.
    pub y: bool,
}

/// Both axis descriptions.
pub const BOTH_DESCRIPTIONS: Descriptions = Descriptions { x: true, y: true };
/// No axis descriptions (panels of small multiples, whose descriptions are shared).
pub const NO_DESCRIPTIONS: Descriptions = Descriptions { x: false, y: false };

/// Space (px) left right of the plot area for a legend of `entries`.
pub fn legend_room(entries: &[LegendEntry]) -> u32 {
    if entries.is_empty() { 0 } else { legend_size(entries).0 + 20 }
}

/// Draws the frame of a chart on `area`: the title (if not empty), the axes with their ticks,
/// grid and descriptions, and `right` pixels left free right of the plot area (for a legend).
pub fn frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    title: &str,
    title_size: u32,
    x: &Axis,
    y: &Axis,
    right: u32,
    descriptions: Descriptions,
) -> Result<ChartContext<'a, DB, Coordinates>, DrawingError> {
    aligned_frame(area, title, title_size, x, y, right, descriptions, 0)
}

/// The width (px) of an axis' widest tick label.
pub fn tick_label_width(axis: &Axis) -> u32 {
    axis.tick_labels_or_categories()
        .iter()
        .map(|l| crate::bitmap_text::text_width(l, f64::from(TICK_SIZE)))
        .fold(0.0, f64::max)
        .ceil() as u32
}

/// [`frame`] with room for vertical tick labels at least `least_tick_width` px wide, so that
/// charts stacked one above the other put their plot areas' left edges at the same place.
#[allow(clippy::too_many_arguments)]
pub fn aligned_frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    title: &str,
    title_size: u32,
    x: &Axis,
    y: &Axis,
    right: u32,
    descriptions: Descriptions,
    least_tick_width: u32,
) -> Result<ChartContext<'a, DB, Coordinates>, DrawingError> {
    // The title centred over the whole area (a legend's room included), above the chart.
    let mut top = 12;
    if !title.is_empty() {
        let (width, _) = area.dim_in_pixel();
        let style = text(title_size).pos(Pos::new(HPos::Center, VPos::Top));
        area.draw(&Text::new(title, (width as i32 / 2, 6), style)).map_err(DrawingError::new)?;
        top += title_size + 10;
    }
    let mut builder = ChartBuilder::on(area);
    let y_tick_width = tick_label_width(y).max(least_tick_width);
    let longest =
        x.categories.iter().map(|c| crate::bitmap_text::text_width(c, f64::from(TICK_SIZE - 1))).fold(0.0, f64::max);
    let x_label_area = if x.upright { longest.min(300.0).ceil() as u32 + 12 } else { 22 };
    let mut chart = builder
        .margin(12)
        .margin_top(top)
        .margin_right(12 + right)
        .x_label_area_size(x_label_area + if descriptions.x { 30 } else { 6 })
        .y_label_area_size(y_tick_width + if descriptions.y { 42 } else { 14 })
        .build_cartesian_2d(x.coordinate(), y.coordinate())
        .map_err(DrawingError::new)?;
    let x_labels = |v: &f64| x.label_at(*v);
    let y_labels = |v: &f64| y.label_at(*v);
    let mut mesh = chart.configure_mesh();
    mesh.bold_line_style(GRID)
        .light_line_style(MINOR_GRID)
        .axis_style(BLACK)
        .axis_desc_style(text(AXIS_SIZE))
        .label_style(text(TICK_SIZE))
        .x_label_formatter(&x_labels)
        .y_label_formatter(&y_labels);
    if !x.categories.is_empty() {
        mesh.disable_x_mesh().x_labels(x.categories.len().max(1));
        if x.upright {
            mesh.x_label_style(text(TICK_SIZE - 1).transform(FontTransform::Rotate90));
        } else {
            mesh.x_label_style(text(TICK_SIZE - 1));
        }
    }
    if !y.categories.is_empty() {
        mesh.disable_y_mesh().y_labels(y.categories.len().max(1));
    }
    if descriptions.x {
        mesh.x_desc(x.label.as_str());
    }
    if descriptions.y {
        mesh.y_desc(y.label.as_str());
    }
    mesh.draw().map_err(DrawingError::new)?;
    Ok(chart)
}

/// What a legend entry shows beside its text.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Swatch {
    /// A solid line.
    Line(RGBColor),
    /// A dashed line.
    Dashed(RGBColor),
    /// A shaded band.
    Band(RGBColor),
    /// A filled box (bars).
    Bar(RGBColor),
    /// The marker of scatter group `index`, with its fitted line if `true`.
    Marker(usize, bool),
}

/// One legend entry.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// The text.
    pub label: String,
    /// What is drawn beside it.
    pub swatch: Swatch,
}

const LEGEND_ROW: u32 = 22;
const LEGEND_SWATCH: u32 = 30;
/// Widest legend text (px); longer texts are cut with `…`.
const LEGEND_TEXT: f64 = 260.0;

fn legend_text(label: &str) -> String {
    let size = f64::from(LEGEND_SIZE);
    if crate::bitmap_text::text_width(label, size) <= LEGEND_TEXT {
        return label.to_string();
    }
    let mut cut: String = label.to_string();
    while !cut.is_empty() && crate::bitmap_text::text_width(&format!("{cut}…"), size) > LEGEND_TEXT {
        cut.pop();
    }
    format!("{}…", cut.trim_end())
}

/// The size (px) of the legend box of `entries`.
pub fn legend_size(entries: &[LegendEntry]) -> (u32, u32) {
    let widest = entries
        .iter()
        .map(|e| crate::bitmap_text::text_width(&legend_text(&e.label), f64::from(LEGEND_SIZE)))
        .fold(0.0, f64::max);
    (LEGEND_SWATCH + 18 + widest.ceil() as u32, 8 + LEGEND_ROW * entries.len() as u32)
}

/// Draws the marker of scatter group `index` centred on pixel `at`.
pub fn draw_marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    index: usize,
) -> Result<(), DrawingError> {
    let colour = colour(index);
    // Four shapes, filled for the first four groups and hollow for the next four.
    let style = if (index / 4).is_multiple_of(2) { colour.filled() } else { colour.stroke_width(2) };
    let (x, y) = at;
    let result = match index % 4 {
        0 => root.draw(&Circle::new(at, 5, style)),
        1 => root.draw(&Polygon::new(vec![(x, y - 6), (x + 6, y + 4), (x - 6, y + 4)], style)),
        2 => root.draw(&Rectangle::new([(x - 4, y - 4), (x + 4, y + 4)], style)),
        _ => root.draw(&Cross::new(at, 5, colour.stroke_width(2))),
    };
    result.map_err(DrawingError::new)
}

/// Draws the legend box of `entries` with its upper left corner at pixel `at` of `root`.
pub fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    at: (i32, i32),
) -> Result<(), DrawingError> {
    if entries.is_empty() {
        return Ok(());
    }
    let (width, height) = legend_size(entries);
    let (x, y) = at;
    let corner = (x + width as i32, y + height as i32);
    root.draw(&Rectangle::new([at, corner], WHITE.filled())).map_err(DrawingError::new)?;
    root.draw(&Rectangle::new([at, corner], LEGEND_BORDER)).map_err(DrawingError::new)?;
    let style = text(LEGEND_SIZE).pos(Pos::new(HPos::Left, VPos::Center));
    for (row, entry) in entries.iter().enumerate() {
        let middle = y + 4 + (LEGEND_ROW * row as u32 + LEGEND_ROW / 2) as i32;
        let (left, right) = (x + 8, x + 8 + LEGEND_SWATCH as i32 - 6);
        let error = |e: DrawingAreaErrorKind<DB::ErrorType>| DrawingError::new(e);
        match entry.swatch {
            Swatch::Line(colour) => root
                .draw(&PathElement::new(vec![(left, middle), (right, middle)], colour.stroke_width(2)))
                .map_err(error)?,
            Swatch::Dashed(colour) => {
                for start in (left..right).step_by(8) {
                    let end = (start + 5).min(right);
                    root.draw(&PathElement::new(vec![(start, middle), (end, middle)], colour.stroke_width(2)))
                        .map_err(error)?;
                }
            }
            Swatch::Band(colour) => root
                .draw(&Rectangle::new([(left, middle - 6), (right, middle + 6)], colour.mix(0.25).filled()))
                .map_err(error)?,
            Swatch::Bar(colour) => root
                .draw(&Rectangle::new([(left + 4, middle - 6), (right - 4, middle + 6)], colour.filled()))
                .map_err(error)?,
            Swatch::Marker(index, line) => {
                if line {
                    root.draw(&PathElement::new(vec![(left, middle), (right, middle)], colour(index).stroke_width(2)))
                        .map_err(error)?;
                }
                draw_marker(root, ((left + right) / 2, middle), index)?;
            }
        }
        root.draw(&Text::new(legend_text(&entry.label), (x + LEGEND_SWATCH as i32 + 10, middle), style.clone()))
            .map_err(error)?;
    }
    Ok(())
}

/// Draws `entries` right of the plot area of `chart` (in the room [`frame`] left for them,
/// [`legend_room`]), level with its top.
pub fn legend_beside<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &ChartContext<'_, DB, Coordinates>,
    entries: &[LegendEntry],
) -> Result<(), DrawingError> {
    let (columns, rows) = chart.plotting_area().get_pixel_range();
    let (origin_x, origin_y) = root.get_base_pixel();
    draw_legend(root, entries, (columns.end - origin_x + 14, rows.start - origin_y))
}
