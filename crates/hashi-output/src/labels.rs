//! Axis labels in words with units, from what a summary carries (an output's quantity, a
//! metric's name, the output's name), e.g. `G1 mid: DIF − 1 (–)` for the metric
//! `dif_increment` of output `G1_mid`, or `vertical acceleration at V2 (m/s²)`.

use hashi_engine::compare::Column;
use hashi_engine::input::scenario::quantity_unit;
use hashi_engine::transit_run::TransitSummary;

use crate::chart_style::NO_UNIT;

/// The reference of the vibration levels, `dB re 10⁻⁵ m/s²`.
pub const LEVEL_UNIT: &str = "dB re 10⁻⁵ m/s²";

/// A unit as written in a label: `-` (dimensionless) is `–`.
pub fn unit_text(unit: &str) -> &str {
    if unit == "-" || unit.is_empty() { NO_UNIT } else { unit }
}

/// A design code's name as written in a figure (`aashto` is `AASHTO Standard`, `lrfd_fatigue` is
/// `AASHTO LRFD, fatigue`), from the names a study's `assessment.codes` takes.
pub fn code_words(code: &str) -> String {
    match code {
        "aashto" => "AASHTO Standard".into(),
        "din1072" => "DIN 1072".into(),
        "jshb" => "JSHB".into(),
        "ohbdc" => "OHBDC".into(),
        "lrfd_deck_joints" => "AASHTO LRFD, deck joints".into(),
        "lrfd_fatigue" => "AASHTO LRFD, fatigue".into(),
        "lrfd_other" => "AASHTO LRFD".into(),
        "en1991_joint" => "EN 1991-2 near a joint".into(),
        other => words(other),
    }
}

/// A name as words: underscores are spaces.
pub fn words(name: &str) -> String {
    name.replace('_', " ")
}

/// A quantity in words, e.g. `vertical acceleration`, `bending moment`. Deck displacements,
/// velocities and accelerations are vertical (up positive).
pub fn quantity_words(quantity: &str) -> String {
    match quantity {
        "displacement" | "velocity" | "acceleration" => format!("vertical {quantity}"),
        "reaction" => "support reaction".into(),
        other => words(other),
    }
}

/// A quantity's label at an output, e.g. `vertical acceleration at V2 (m/s²)`; an output name
/// that ends in its own quantity (`midspan_acceleration`) is not repeated
/// (`vertical acceleration at midspan`).
pub fn quantity_label(quantity: &str, output: &str) -> String {
    format!(
        "{} at {} ({})",
        quantity_words(quantity),
        output_words(output, quantity),
        unit_text(quantity_unit(quantity))
    )
}

/// An output's name as words, without a trailing `_<quantity>` that the label says already.
pub fn output_words(output: &str, quantity: &str) -> String {
    let trimmed = output.strip_suffix(quantity).and_then(|rest| rest.strip_suffix('_')).filter(|rest| !rest.is_empty());
    words(trimmed.unwrap_or(output))
}

/// A metric's description and unit, for an output of `quantity` (its unit for the extremes
/// and the RMS).
pub fn metric_words(metric: &str, quantity: &str) -> (String, String) {
    let unit = unit_text(quantity_unit(quantity)).to_string();
    let quantity = quantity_words(quantity);
    match metric {
        "dif" => ("DIF".into(), NO_UNIT.into()),
        "dif_increment" => ("DIF − 1".into(), NO_UNIT.into()),
        "impact_factor" => ("impact factor".into(), NO_UNIT.into()),
        "max_dynamic" => (format!("largest {quantity}"), unit),
        "min_dynamic" => (format!("smallest {quantity}"), unit),
        "peak_abs" => (format!("peak |{quantity}|"), unit),
        "static_extreme" => (format!("static extreme {quantity}"), unit),
        "dynamic_extreme" => (format!("dynamic extreme {quantity}"), unit),
        "rms" => (format!("RMS {quantity}"), unit),
        "vl_db" => ("vibration level VL".into(), LEVEL_UNIT.into()),
        "oal_db" => ("overall 1/3-octave level".into(), LEVEL_UNIT.into()),
        "vl_max_db" => ("largest running level (τ = 0.63 s)".into(), LEVEL_UNIT.into()),
        "mtvv_m_per_s2" => ("MTVV (1 s)".into(), "m/s²".into()),
        "dominant_frequency_hz" => ("dominant frequency".into(), "Hz".into()),
        "inertia_rms" => ("RMS of the reaction's inertia part".into(), "N".into()),
        "inertia_max_abs" => ("largest |inertia part of the reaction|".into(), "N".into()),
        other => (words(other), unit),
    }
}

/// The label of a metric of an output: `G1 mid: DIF − 1 (–)`; without an output name the metric
/// alone, `DIF − 1 (–)`. `quantity` is the output's (for the unit of extremes and RMS).
pub fn metric_label(quantity: &str, metric: &str, output: Option<&str>) -> String {
    let (what, unit) = metric_words(metric, quantity);
    match output {
        Some(output) if !output.is_empty() => format!("{}: {what} ({unit})", words(output)),
        _ => format!("{what} ({unit})"),
    }
}

/// The label of a comparison column, the output's quantity taken from `summaries`.
pub fn column_label(column: &Column, summaries: &[TransitSummary]) -> String {
    match column {
        Column::Output { output, metric } => {
            let quantity =
                summaries.iter().find_map(|s| s.outputs.get(output)).map_or(String::new(), |o| o.quantity.clone());
            metric_label(&quantity, metric, Some(output))
        }
        Column::MeanDlc { vehicle } => format!("{vehicle}: mean dynamic load coefficient ({NO_UNIT})"),
        Column::TyreDlc { vehicle, tyre } => {
            format!("{vehicle}, {}: dynamic load coefficient ({NO_UNIT})", words(tyre))
        }
        Column::MaxWheelLoad { vehicle } => format!("{vehicle}: largest wheel load (N)"),
    }
}

/// The label of a 1/3-octave band axis.
pub const BAND_AXIS: &str = "1/3-octave band centre (Hz)";
