//! Text for the PNG plots: a drawing backend that is plotters' bitmap backend except for text,
//! which it lays out and rasterises itself with `ab_glyph` on a common baseline.
//!
//! Plotters 0.3.7 draws each glyph of a bitmap text with its top at `(size / 2 + top) as i32`,
//! `top` being the glyph's whole-pixel bounds (negative above the baseline). The cast truncates
//! towards zero, so a glyph whose top lies above the middle of the line (a digit) is moved down
//! by up to a pixel and one whose top lies below it (the decimal point, a comma, a low minus)
//! is moved up by up to a pixel: the point of `0.2` sits a pixel or two above the digits' feet
//! and reads as `0·2`. It also drops each glyph's left side bearing and places glyphs at whole
//! pixels. Here every glyph is outlined at its exact (sub-pixel) pen position on one baseline,
//! so the rows of ink are those of the font. The anchors follow what the SVG backend writes:
//! the baseline 0.76 em below a top anchor, 0.5 ex below a centre anchor and 0.5 ex above a
//! bottom anchor, with 1 em = the text size in pixels (as the SVG's `font-size`).

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind};

use crate::chart_style::FONT;

/// The bundled font, parsed once (`None` if it were refused; then no text is drawn).
fn font() -> Option<&'static FontRef<'static>> {
    static PARSED: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    PARSED.get_or_init(|| FontRef::try_from_slice(FONT).ok()).as_ref()
}

/// The `ab_glyph` scale that makes 1 em `size` pixels (as `font-size` in SVG).
fn em_scale(font: &FontRef<'_>, size: f64) -> PxScale {
    let units = font.units_per_em().unwrap_or(2048.0);
    PxScale::from((size as f32) * font.height_unscaled() / units)
}

/// Whether the bundled font has a glyph for `c` (e.g. U+2212 MINUS SIGN, superscript digits).
pub fn font_has(c: char) -> bool {
    font().is_some_and(|font| font.glyph_id(c).0 != 0)
}

/// The advance width of `text` in pixels at `size` (px per em), with kerning.
pub fn text_width(text: &str, size: f64) -> f64 {
    let Some(font) = font() else { return 0.6 * size * text.chars().count() as f64 };
    let scaled = font.as_scaled(em_scale(font, size));
    let mut width = 0.0f32;
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(previous) = previous {
            width += scaled.kern(previous, id);
        }
        width += scaled.h_advance(id);
        previous = Some(id);
    }
    f64::from(width)
}

/// Half the x-height (px) at `size` (px per em): the SVG's `0.5ex`.
fn half_ex(font: &FontRef<'_>, size: f64) -> f64 {
    let scaled = font.as_scaled(em_scale(font, size));
    let glyph = scaled.scaled_glyph('x');
    match scaled.outline_glyph(glyph) {
        Some(outline) => -0.5 * f64::from(outline.px_bounds().min.y),
        None => 0.25 * size,
    }
}

/// Rasterises `text` with its pen starting at x = 0 on the baseline y = 0; calls `ink(x, y,
/// coverage)` per touched pixel (offsets from the pen's start, y down).
fn rasterise(text: &str, size: f64, mut ink: impl FnMut(i32, i32, f32)) {
    let Some(font) = font() else { return };
    let scaled = font.as_scaled(em_scale(font, size));
    let mut pen = 0.0f32;
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(previous) = previous {
            pen += scaled.kern(previous, id);
        }
        let glyph = id.with_scale_and_position(scaled.scale(), point(pen, 0.0));
        if let Some(outline) = scaled.outline_glyph(glyph) {
            let bounds = outline.px_bounds();
            let (left, top) = (bounds.min.x as i32, bounds.min.y as i32);
            outline.draw(|x, y, coverage| {
                if coverage > 0.0 {
                    ink(left + x as i32, top + y as i32, coverage);
                }
            });
        }
        pen += scaled.h_advance(id);
        previous = Some(id);
    }
}

/// Plotters' bitmap backend with the text of this module, drawing at `scale` device pixels per
/// logical pixel (2 for high-DPI screens): plotters lays a chart out in logical pixels
/// ([`DrawingBackend::get_size`] is the logical size), and every coordinate, line width, radius
/// and text size is multiplied by the scale here, so lines and glyphs are drawn sharp at the
/// device resolution rather than enlarged.
pub struct PngCanvas<'a> {
    inner: BitMapBackend<'a>,
    scale: i32,
}

impl<'a> PngCanvas<'a> {
    /// A canvas on an RGB buffer of `size` device pixels, drawn at 1 device pixel per logical one.
    pub fn with_buffer(buffer: &'a mut [u8], size: (u32, u32)) -> PngCanvas<'a> {
        PngCanvas { inner: BitMapBackend::with_buffer(buffer, size), scale: 1 }
    }

    /// A canvas on an RGB buffer of `logical` × `scale` device pixels (3 bytes each) whose
    /// charts are laid out in `logical` pixels.
    pub fn scaled(buffer: &'a mut [u8], logical: (u32, u32), scale: u32) -> PngCanvas<'a> {
        let scale = scale.max(1);
        PngCanvas {
            inner: BitMapBackend::with_buffer(buffer, (logical.0 * scale, logical.1 * scale)),
            scale: scale as i32,
        }
    }

    fn at(&self, point: BackendCoord) -> BackendCoord {
        (point.0 * self.scale, point.1 * self.scale)
    }
}

/// A style with its stroke width multiplied by the canvas scale.
struct Scaled<'s, S> {
    style: &'s S,
    scale: u32,
}

impl<S: BackendStyle> BackendStyle for Scaled<'_, S> {
    fn color(&self) -> BackendColor {
        self.style.color()
    }

    fn stroke_width(&self) -> u32 {
        self.style.stroke_width() * self.scale
    }
}

type Failure = DrawingErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;

impl DrawingBackend for PngCanvas<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        let (width, height) = self.inner.get_size();
        (width / self.scale as u32, height / self.scale as u32)
    }

    fn ensure_prepared(&mut self) -> Result<(), Failure> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), Failure> {
        self.inner.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), Failure> {
        let (x, y) = self.at(point);
        for dy in 0..self.scale {
            for dx in 0..self.scale {
                self.inner.draw_pixel((x + dx, y + dy), color)?;
            }
        }
        Ok(())
    }

    fn draw_line<S: BackendStyle>(&mut self, from: BackendCoord, to: BackendCoord, style: &S) -> Result<(), Failure> {
        let style = Scaled { style, scale: self.scale as u32 };
        self.inner.draw_line(self.at(from), self.at(to), &style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Failure> {
        let corner = self.at(bottom_right);
        // A filled rectangle covers its last logical pixel's whole device block.
        let corner = if fill { (corner.0 + self.scale - 1, corner.1 + self.scale - 1) } else { corner };
        let style = Scaled { style, scale: self.scale as u32 };
        self.inner.draw_rect(self.at(upper_left), corner, &style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Failure> {
        let scale = self.scale;
        let style = Scaled { style, scale: scale as u32 };
        self.inner.draw_path(path.into_iter().map(|(x, y)| (x * scale, y * scale)), &style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), Failure> {
        let style = Scaled { style, scale: self.scale as u32 };
        self.inner.draw_circle(self.at(center), radius * self.scale as u32, &style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), Failure> {
        let scale = self.scale;
        let style = Scaled { style, scale: scale as u32 };
        self.inner.fill_polygon(vert.into_iter().map(|(x, y)| (x * scale, y * scale)), &style)
    }

    fn blit_bitmap(&mut self, pos: BackendCoord, size: (u32, u32), src: &[u8]) -> Result<(), Failure> {
        if self.scale == 1 {
            return self.inner.blit_bitmap(pos, size, src);
        }
        // Each source pixel becomes a block of scale × scale device pixels.
        for y in 0..size.1 as usize {
            for x in 0..size.0 as usize {
                let at = 3 * (y * size.0 as usize + x);
                let Some(rgb) = src.get(at..at + 3) else { continue };
                let color = BackendColor { alpha: 1.0, rgb: (rgb[0], rgb[1], rgb[2]) };
                self.draw_pixel((pos.0 + x as i32, pos.1 + y as i32), color)?;
            }
        }
        Ok(())
    }

    fn draw_text<T: BackendTextStyle>(&mut self, text: &str, style: &T, pos: BackendCoord) -> Result<(), Failure> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let size = style.size() * f64::from(self.scale);
        let width = text_width(text, size);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -0.5 * width,
            HPos::Right => -width,
        };
        let half_ex = font().map_or(0.25 * size, |font| half_ex(font, size));
        let baseline = match style.anchor().v_pos {
            VPos::Top => 0.76 * size,
            VPos::Center => half_ex,
            VPos::Bottom => -half_ex,
        };
        let (dx, dy) = (dx.round() as i32, baseline.round() as i32);
        let transform = style.transform();
        let pos = self.at(pos);
        let mut result = Ok(());
        rasterise(text, size, |x, y, coverage| {
            if result.is_ok() {
                let (x, y) = transform.transform(x + dx, y + dy);
                let ink = BackendColor { alpha: color.alpha * f64::from(coverage.min(1.0)), rgb: color.rgb };
                result = self.inner.draw_pixel((pos.0 + x, pos.1 + y), ink);
            }
        });
        result
    }

    fn estimate_text_size<T: BackendTextStyle>(&self, text: &str, style: &T) -> Result<(u32, u32), Failure> {
        let size = style.size();
        Ok((text_width(text, size).ceil() as u32, size.ceil() as u32))
    }
}

/// Draws `text` (size `size` px per em, black, anchored at its left end and vertical centre at
/// the middle of the left edge plus 4 px) on a white RGB bitmap of `width` × `height` pixels
/// through the PNG plots' text path; returns the buffer (3 bytes per pixel, rows top down).
/// For checking the glyphs' placement.
pub fn render_label(text: &str, size: f64, width: u32, height: u32) -> Vec<u8> {
    render_label_scaled(text, size, width, height, 1)
}

/// [`render_label`] on a canvas of `scale` device pixels per logical pixel: the buffer is
/// `width × scale` by `height × scale` pixels.
pub fn render_label_scaled(text: &str, size: f64, width: u32, height: u32, scale: u32) -> Vec<u8> {
    let scale = scale.max(1);
    let mut buffer = vec![255u8; (width * height * scale * scale * 3) as usize];
    {
        let root = PngCanvas::scaled(&mut buffer, (width, height), scale).into_drawing_area();
        crate::chart_style::register_font().ok();
        let style = TextStyle::from((crate::chart_style::FAMILY, size).into_font())
            .pos(plotters::style::text_anchor::Pos::new(HPos::Left, VPos::Center));
        let _ = root.draw(&Text::new(text, (4, height as i32 / 2), style));
        let _ = root.present();
    }
    buffer
}
