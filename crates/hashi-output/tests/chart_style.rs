//! The chart style: ticks at round values with zero exactly zero, one number format per axis,
//! logarithmic axes by decades, true minus signs, labels in words with units, and PNG text on
//! one baseline (the decimal point of `0.2` level with the digits' feet).

use hashi_output::bitmap_text::{font_has, render_label, render_label_scaled};
use hashi_output::chart_style::{Axis, MINUS, TickFormat, linear_ticks, logarithmic_ticks, with_minus};
use hashi_output::labels::{metric_label, quantity_label};

/// Groups of adjacent columns with ink (darker than half grey) in an RGB bitmap, each with its
/// lowest and highest inked row.
fn glyph_columns(buffer: &[u8], width: u32, height: u32) -> Vec<(u32, u32, u32, u32)> {
    let inked = |x: u32, y: u32| buffer[((y * width + x) * 3) as usize] < 128;
    let mut groups = Vec::new();
    let mut current: Option<(u32, u32, u32, u32)> = None;
    for x in 0..width {
        let rows: Vec<u32> = (0..height).filter(|y| inked(x, *y)).collect();
        match (rows.first(), rows.last(), current.as_mut()) {
            (Some(top), Some(bottom), Some(group)) => {
                group.1 = x;
                group.2 = group.2.min(*top);
                group.3 = group.3.max(*bottom);
            }
            (Some(top), Some(bottom), None) => current = Some((x, x, *top, *bottom)),
            (None, _, _) | (_, None, _) => {
                if let Some(group) = current.take() {
                    groups.push(group);
                }
            }
        }
    }
    groups.extend(current);
    groups
}

/// PNGs are drawn at 2 device pixels per logical pixel (issue 19 item 6): a label on a 2x
/// canvas has its glyphs where the 1x canvas has them, twice as large (each glyph's ink box
/// within 2 device px of twice the 1x box: the outlines are rasterised at the device size,
/// so the two differ by the rounding of each edge), and still on one baseline.
#[test]
fn png_text_at_twice_the_resolution_is_twice_as_large_and_sharp() {
    let (width, height) = (120, 50);
    let label = "0.25";
    let single = glyph_columns(&render_label(label, 15.0, width, height), width, height);
    let double = glyph_columns(&render_label_scaled(label, 15.0, width, height, 2), 2 * width, 2 * height);
    assert_eq!(single.len(), 4, "{single:?}");
    assert_eq!(double.len(), 4, "{double:?}");
    for (one, two) in single.iter().zip(&double) {
        for (a, b) in [(one.0, two.0), (one.1, two.1), (one.2, two.2), (one.3, two.3)] {
            assert!((2 * a).abs_diff(b) <= 2, "{single:?} against {double:?}");
        }
    }
    // Sharp, not enlarged: the 2x glyphs have partly covered (grey) edge pixels of their own,
    // which a pixel-doubled 1x label would have only in 2 x 2 blocks.
    let buffer = render_label_scaled(label, 15.0, width, height, 2);
    let odd_edges = (0..2 * height)
        .flat_map(|y| (0..2 * width).map(move |x| (x, y)))
        .filter(|(x, y)| {
            let at = |x: u32, y: u32| buffer[((y * 2 * width + x) * 3) as usize];
            x % 2 == 0 && *x + 1 < 2 * width && at(*x, *y) != at(*x + 1, *y)
        })
        .count();
    assert!(odd_edges > 10, "the 2x label looks pixel-doubled ({odd_edges} split blocks)");
}

/// The decimal point's lowest ink row is within 1 px of the digits' lowest ink row, at every
/// text size the plots use and for a label with a minus sign; plotters' own bitmap text put it
/// up to 2 px higher (`0·2`).
#[test]
fn the_decimal_point_sits_on_the_baseline_in_png() {
    for size in [12.0, 13.0, 14.0, 15.0, 17.0, 18.0, 21.0, 22.0] {
        for (label, point) in [("0.2", 1), ("10.5", 2), ("\u{2212}0.25", 2)] {
            let (width, height) = (120, 50);
            let buffer = render_label(label, size, width, height);
            let groups = glyph_columns(&buffer, width, height);
            let glyphs = label.chars().count();
            assert_eq!(groups.len(), glyphs, "{label} at {size} px: {groups:?}");
            let dot = groups[point];
            let minus = usize::from(label.starts_with(MINUS));
            let digits: Vec<_> =
                groups.iter().enumerate().filter(|(i, _)| *i != point && *i >= minus).map(|(_, g)| *g).collect();
            let feet = digits.iter().map(|g| g.3).max().unwrap_or(0);
            assert!(
                dot.3.abs_diff(feet) <= 1,
                "{label} at {size} px: the point's lowest row {} against the digits' {feet}",
                dot.3
            );
            // The point is a dot: no higher than a fifth of the digits.
            let tops = digits.iter().map(|g| g.2).min().unwrap_or(0);
            assert!(dot.3 - dot.2 <= (feet - tops) / 3 + 1, "{label} at {size} px: {dot:?}");
        }
    }
}

#[test]
fn the_font_has_the_minus_sign_and_superscripts() {
    for c in [MINUS, '⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹', '⁻', '×', '–', 'Φ'] {
        assert!(font_has(c), "{c} missing from the bundled font");
    }
}

/// Ticks over a range crossing zero include 0 exactly (not 1.4e-17), and every tick of an axis
/// has the same number of decimals.
#[test]
fn linear_ticks_are_round_with_an_exact_zero_and_one_format() {
    for (low, high) in [(-0.7, 0.7), (-0.31, 0.29), (-1.0e-3, 2.5e-3), (-6.3, 17.0), (0.1 - 0.3, 0.3)] {
        let ticks = linear_ticks(low, high, 6);
        assert!(ticks.len() >= 3, "{low}..{high}: {ticks:?}");
        assert!(ticks.contains(&0.0), "{low}..{high}: {ticks:?}");
        let format = TickFormat::linear(&ticks);
        let labels: Vec<String> = ticks.iter().map(|t| format.format(*t)).collect();
        let decimals = |l: &String| l.split('.').nth(1).map_or(0, |d| d.len());
        let nonzero: Vec<&String> = labels.iter().filter(|l| *l != "0").collect();
        assert!(nonzero.windows(2).all(|w| decimals(w[0]) == decimals(w[1])), "{labels:?}");
        for label in &labels {
            assert!(!label.contains('e') && !label.contains('-'), "{label} in {labels:?}");
        }
        assert!(labels.iter().any(|l| l.starts_with(MINUS)), "{labels:?}");
    }
    let axis = Axis::over("x", -0.25, 0.25, false);
    assert_eq!(axis.tick_labels(), ["\u{2212}0.2", "\u{2212}0.1", "0", "0.1", "0.2"]);
    // Very small or large magnitudes: mantissas with the same decimals × the same 10ⁿ.
    let axis = Axis::over("x", 0.0, 3.2e-5, false);
    assert_eq!(axis.tick_labels(), ["0", "0.5×10⁻⁵", "1.0×10⁻⁵", "1.5×10⁻⁵", "2.0×10⁻⁵", "2.5×10⁻⁵", "3.0×10⁻⁵"]);
}

/// Logarithmic axes: decades as 10ⁿ over a wide range, plain decimals (never mixed with an
/// exponent) within 0.001–10 000, and 2 and 5 times the decades over a short range.
#[test]
fn logarithmic_axes_are_labelled_by_decades() {
    let axis = Axis::over("PSD", 3e-9, 2e-2, true);
    let labels = axis.tick_labels();
    assert!(labels.contains(&"10⁻⁵".to_string()) && labels.contains(&"10⁻²".to_string()), "{labels:?}");
    assert!(labels.iter().all(|l| l.starts_with("10")), "{labels:?}");
    let axis = Axis::over("f", 0.0008, 12.0, true);
    assert_eq!(axis.tick_labels(), ["0.001", "0.01", "0.1", "1", "10"]);
    let (ticks, minor) = logarithmic_ticks(1.5, 40.0);
    assert_eq!(ticks, [2.0, 5.0, 10.0, 20.0]);
    assert!(minor.contains(&3.0) && !minor.contains(&5.0));
}

#[test]
fn labels_are_words_with_units() {
    assert_eq!(metric_label("displacement", "dif_increment", Some("G1_mid")), "G1 mid: DIF − 1 (–)");
    assert_eq!(metric_label("acceleration", "oal_db", Some("V2")), "V2: overall 1/3-octave level (dB re 10⁻⁵ m/s²)");
    assert_eq!(metric_label("acceleration", "rms", None), "RMS vertical acceleration (m/s²)");
    assert_eq!(quantity_label("acceleration", "V2"), "vertical acceleration at V2 (m/s²)");
    assert_eq!(quantity_label("bending_moment", "G1_mid"), "bending moment at G1 mid (N m)");
    assert_eq!(with_minus("-0.5 to -1"), "\u{2212}0.5 to \u{2212}1");
    assert_eq!(with_minus("tyre-1"), "tyre-1");
}
