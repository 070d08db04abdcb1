//! Text for a terminal made from typed results: the aligned tables `hashi` prints without
//! `--json` for a run, a modes solution, a vehicle, a ride, a spectrum, a road analysis and a
//! study. Pure functions of the results (nothing is read or written), so another program (a
//! notebook, a log) prints the same text; the command line adds its timings and the paths it
//! wrote. Every text ends with a line break.

use std::fmt::Write;

use hashi_engine::compare::ComparisonSummary;
use hashi_engine::influence::{DesignEffectRecord, DesignLoadsReport, InfluenceLines};
use hashi_engine::modes::ModesSummary;
use hashi_engine::ride::RideSummary;
use hashi_engine::road::ProfileAnalysis;
use hashi_engine::spectra::SpectrumReport;
use hashi_engine::study::{StudySummary, VariantSummary};
use hashi_engine::study_design::StudyDesignEffects;
use hashi_engine::transit_run::TransitSummary;
use hashi_engine::vehicle::VehicleDescription;

/// The table of `header` and `rows` as lines of text (without a final line break): the first
/// column left-aligned (names), the others right-aligned (numbers), two spaces between
/// columns, trailing spaces removed.
pub fn aligned(header: &[&str], rows: &[Vec<String>]) -> String {
    let columns = header.len();
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (width, cell) in widths.iter_mut().zip(row) {
            *width = (*width).max(cell.chars().count());
        }
    }
    let line = |cells: Vec<&str>| {
        let mut text = String::new();
        for (index, cell) in cells.iter().enumerate().take(columns) {
            let pad = widths[index].saturating_sub(cell.chars().count());
            if index == 0 {
                text.push_str(cell);
                text.push_str(&" ".repeat(pad));
            } else {
                text.push_str("  ");
                text.push_str(&" ".repeat(pad));
                text.push_str(cell);
            }
        }
        text.trim_end().to_string()
    };
    let mut lines = vec![line(header.to_vec())];
    lines.extend(rows.iter().map(|row| line(row.iter().map(String::as_str).collect())));
    lines.join("\n")
}

/// A number with four significant digits ([`crate::report::short_number`]), or "-" when
/// absent.
pub fn number(value: Option<f64>) -> String {
    value.map_or_else(|| "-".to_string(), crate::report::short_number)
}

/// The title, or `fallback` (the input file) when it is empty.
fn title_or<'a>(title: &'a str, fallback: &'a str) -> &'a str {
    if title.is_empty() { fallback } else { title }
}

/// A run without `--json`: the title (or `fallback`), the modes and steps, per output its
/// quantity, unit, extremes, static and dynamic extremes, DIF, impact factor, RMS and VL; per
/// tyre its static load, extreme loads (N), DLC, steps in tension and time in the air (s);
/// the tension notice and the warnings.
pub fn run_tables(summary: &TransitSummary, fallback: &str) -> String {
    let mut text = String::new();
    let _ = writeln!(text, "{}", title_or(&summary.title, fallback));
    let _ = writeln!(
        text,
        "{} modes (up to {:.2} Hz), {} steps of {:.2e} s",
        summary.modes, summary.highest_mode_hz, summary.steps, summary.time_step_s
    );
    if let Some(reason) = &summary.settings.modes.reason {
        let _ = writeln!(text, "modes: {reason}");
    }
    let outputs: Vec<Vec<String>> = summary
        .outputs
        .iter()
        .map(|(name, output)| {
            let unit = summary.units.get(name).cloned().unwrap_or_else(|| "-".to_string());
            let mut row = vec![name.clone(), output.quantity.clone(), unit];
            row.extend([Some(output.max_dynamic), Some(output.min_dynamic), output.static_extreme].map(number));
            row.extend(
                [output.dynamic_extreme, output.dif, output.impact_factor, output.rms, output.vl_db].map(number),
            );
            row
        })
        .collect();
    let header =
        ["output", "quantity", "unit", "max", "min", "static", "dynamic", "DIF", "impact factor", "RMS", "VL dB"];
    let _ = writeln!(text, "\n{}", aligned(&header, &outputs));
    let tyres: Vec<Vec<String>> = summary
        .wheels
        .iter()
        .map(|wheel| {
            let mut row = vec![format!("{} {}", wheel.vehicle, wheel.tyre_name)];
            row.extend(
                [Some(wheel.static_load_n), Some(wheel.max_load_n), Some(wheel.min_load_n), wheel.dlc].map(number),
            );
            row.extend([wheel.lift_off_steps.to_string(), number(Some(wheel.airborne_time_s))]);
            row
        })
        .collect();
    let header = ["tyre", "static load N", "max load N", "min load N", "DLC", "tension steps", "airborne s"];
    let _ = writeln!(text, "\n{}", aligned(&header, &tyres));
    if summary.contact.tension {
        let _ = writeln!(
            text,
            "\nevery figure above is affected by tension (contact `{}`: a tyre pulled where it would lift off); \
             rerun with [analysis] tyre_contact = \"unilateral\"",
            summary.contact.model
        );
    }
    text.push('\n');
    for warning in &summary.warnings {
        let _ = writeln!(text, "warning: {warning}");
    }
    text
}

/// The modes of a model without `--json`: the title (or `fallback`), equations and modes, the
/// Guyan reduction, per mode its frequency (Hz), damping ratio (%) and motion, then the
/// residual, orthonormality and Sylvester checks.
pub fn modes_table(summary: &ModesSummary, fallback: &str) -> String {
    let mut text = String::new();
    let _ = writeln!(text, "{}", title_or(&summary.title, fallback));
    let _ = writeln!(text, "{} equations, {} modes ({})", summary.equations, summary.count, summary.method);
    if let Some(reduction) = &summary.guyan_reduction {
        let _ = writeln!(
            text,
            "Guyan-reduced onto {} master equations ({}); frequencies are upper bounds",
            reduction.master_equations, reduction.masters
        );
    }
    text.push('\n');
    let (frequencies, labels) = (&summary.frequencies_hz, &summary.mode_labels);
    match &summary.damping_ratios {
        Some(ratios) => {
            let _ = writeln!(text, "{:>5}  {:>12}  {:>9}  motion", "mode", "frequency Hz", "damping");
            for mode in 0..summary.count {
                let (frequency, ratio) = (frequencies[mode], 100.0 * ratios[mode]);
                let _ = writeln!(text, "{:>5}  {frequency:>12.4}  {ratio:>8.3}%  {}", mode + 1, labels[mode]);
            }
        }
        None => {
            let _ = writeln!(text, "{:>5}  {:>12}  motion", "mode", "frequency Hz");
            for mode in 0..summary.count {
                let _ = writeln!(text, "{:>5}  {:>12.4}  {}", mode + 1, frequencies[mode], labels[mode]);
            }
        }
    }
    let sturm = &summary.sturm_check;
    let _ = writeln!(
        text,
        "\nlargest relative residual |K phi - lambda M phi| / |K phi|: {:.2e}",
        summary.max_relative_residual
    );
    let _ = writeln!(text, "largest M-orthonormality error: {:.2e}", summary.max_orthonormality_error);
    let _ = writeln!(
        text,
        "Sylvester check: {} eigenvalues below {:.4} Hz, {} computed",
        sturm.eigenvalues_below_shift,
        sturm.shift_rad2_per_s2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
        sturm.computed_below_shift
    );
    text
}

/// A vehicle without `--json`: its name and description, DOFs, per mode on a rigid road its
/// frequency (Hz), damping ratio (%) and motion, per tyre its position (m) and static load
/// (kN), and the gross weight (kN).
pub fn vehicle_table(description: &VehicleDescription) -> String {
    let VehicleDescription { vehicle, assembled, modes } = description;
    let mut text = String::new();
    let _ = writeln!(text, "{}", vehicle.name);
    if !vehicle.description.is_empty() {
        let _ = writeln!(text, "{}", vehicle.description);
    }
    let dofs: Vec<&str> = assembled.dofs.iter().map(|d| d.name.as_str()).collect();
    let _ = writeln!(text, "{} DOFs: {}", assembled.dof_count(), dofs.join(", "));
    let _ = writeln!(text, "\n{:>5}  {:>12}  {:>9}  motion", "mode", "frequency Hz", "damping");
    for mode in 0..modes.count() {
        let (frequency, ratio) = (modes.frequencies_hz[mode], 100.0 * modes.damping_ratios[mode]);
        let _ = writeln!(text, "{:>5}  {frequency:>12.4}  {ratio:>8.3}%  {}", mode + 1, modes.labels[mode].text);
    }
    let _ = writeln!(text, "\n{:<28} {:>10} {:>10}  static load kN", "tyre", "x m", "y m");
    for tyre in &assembled.tyres {
        let load = tyre.static_load_n / 1e3;
        let _ = writeln!(text, "{:<28} {:>10.3} {:>10.3}  {load:>14.3}", tyre.name, tyre.x_m, tyre.y_m);
    }
    let _ = writeln!(text, "gross weight: {:.3} kN", assembled.gross_weight_n / 1e3);
    text
}

/// A ride without `--json`: the title (or `fallback`), then per speed (km/h) and tyre the
/// static and extreme loads (N), DLC and dominant frequency (Hz; NaN where there is none).
pub fn ride_table(summary: &RideSummary, fallback: &str) -> String {
    let mut text = String::new();
    let _ = writeln!(text, "{}", title_or(&summary.title, fallback));
    let _ = writeln!(
        text,
        "{:>9}  {:<22} {:>10} {:>10} {:>10} {:>7} {:>8}",
        "km/h", "tyre", "static N", "max N", "min N", "DLC", "f_dom Hz"
    );
    for run in &summary.runs {
        for wheel in &run.wheels {
            let _ = writeln!(
                text,
                "{:>9.2}  {:<22} {:>10.0} {:>10.0} {:>10.0} {:>7.4} {:>8.2}",
                run.speed_kmh,
                wheel.tyre,
                wheel.static_load_n,
                wheel.max_load_n,
                wheel.min_load_n,
                wheel.dlc.unwrap_or(f64::NAN),
                wheel.dominant_frequency_hz.unwrap_or(f64::NAN),
            );
        }
    }
    text
}

/// A spectrum without `--json`: the signal of `file`, its dominant frequency (with the
/// periodogram's resolution `resolution_hz`, Hz), RMS, VL and OAL, then per 1/3-octave band its
/// centre (Hz) and level (dB; "-" for an empty band).
pub fn spectrum_table(file: &str, report: &SpectrumReport, resolution_hz: f64) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{file}: column `{}`, {} samples at {:.3} Hz, weighting {}",
        report.column, report.samples, report.sample_rate_hz, report.weighting
    );
    match report.dominant_frequency_hz {
        Some(frequency) => {
            let _ = writeln!(text, "dominant frequency: {frequency:.4} Hz (resolution {resolution_hz:.4} Hz)");
        }
        None => text.push_str("dominant frequency: none\n"),
    }
    let _ = writeln!(
        text,
        "RMS (mean removed): {:.6e}; VL = {:.2} dB re 1e-5; OAL (1-100 Hz) = {:.2} dB",
        report.rms, report.vl_db, report.oal_db
    );
    let _ = writeln!(text, "\n{:>10}  {:>10}", "centre Hz", "VAL dB");
    for band in &report.third_octave {
        let _ = match band.level_db {
            Some(level) => writeln!(text, "{:>10.3}  {level:>10.2}", band.centre_hz),
            None => writeln!(text, "{:>10.3}  {:>10}", band.centre_hz, "-"),
        };
    }
    text
}

/// A road analysis without `--json`: the file, samples and spacing (m), then per track its
/// ISO 8608 class, Gd(n0) (m³), RMS (mm) and IRI (m/km).
pub fn road_table(analysis: &ProfileAnalysis) -> String {
    let rows: Vec<Vec<String>> = analysis
        .tracks
        .iter()
        .map(|track| {
            vec![
                track.name.clone(),
                track.iso_class.clone(),
                format!("{:.3e}", track.gd_n0_m3),
                format!("{:.3}", track.rms_m * 1e3),
                format!("{:.3}", track.iri_m_per_km),
            ]
        })
        .collect();
    let table = aligned(&["track", "class", "Gd(n0) m^3", "RMS mm", "IRI m/km"], &rows);
    format!("{}: {} samples at {} m\n{table}\n", analysis.file, analysis.samples, analysis.spacing_m)
}

/// A study's summary without `--json`: the title (or the study file), then per variant its
/// samples and per assessed output the metric's mean and standard deviation. With design
/// loads: first the design static effects (per output, code and sense, without and with the
/// code's allowance), then per variant the samples' dynamic extremes over them (mean, 95th
/// percentile and largest ratio to the static effect, the largest to the effect with the
/// allowance, and the samples beyond that).
pub fn study_lines(summary: &StudySummary) -> String {
    let mut text = String::new();
    let _ = writeln!(text, "{}", title_or(&summary.title, &summary.study));
    if let Some(design) = &summary.design_loads {
        study_design_effects_text(&mut text, design);
    }
    for variant in &summary.variants {
        let _ = writeln!(text, "variant `{}`: {} samples", variant.name, variant.samples);
        for (name, output) in &variant.outputs {
            let statistics = &output.statistics;
            let _ = writeln!(text, "  {name}: {} mean {:?}, std {:?}", output.metric, statistics.mean, statistics.std);
        }
        study_design_ratios_text(&mut text, summary, variant);
    }
    text
}

/// `table` with every line indented by `indent` and a final line break.
fn indented(text: &mut String, indent: &str, table: &str) {
    for line in table.lines() {
        let _ = writeln!(text, "{indent}{line}");
    }
}

/// The design static effects of a study, one row per output, code and sense.
fn study_design_effects_text(text: &mut String, design: &StudyDesignEffects) {
    let _ = writeln!(
        text,
        "design static effects (code live loads on the influence surfaces, carriageway y = {} to {} m):",
        design.carriageway_y_m[0], design.carriageway_y_m[1]
    );
    let mut rows = Vec::new();
    for (name, output) in &design.outputs {
        for code in &output.codes {
            for (sense, effect) in [("max", &code.maximum), ("min", &code.minimum)] {
                rows.push(vec![
                    name.clone(),
                    output.unit.clone(),
                    code.code.name().to_string(),
                    sense.to_string(),
                    number(Some(effect.static_effect)),
                    number(Some(effect.with_allowance)),
                    effect.loaded_lanes.to_string(),
                ]);
            }
        }
    }
    let header = ["output", "unit", "code", "sense", "static", "with allowance", "lanes"];
    indented(text, "  ", &aligned(&header, &rows));
}

/// One variant's dynamic extremes over the design effects, one row per output, code and sense
/// with a design effect (a sense whose design effect is zero has no ratios and no row).
fn study_design_ratios_text(text: &mut String, summary: &StudySummary, variant: &VariantSummary) {
    let mut rows = Vec::new();
    let mut without = 0;
    for (name, output) in &variant.outputs {
        for code in output.design_loads.iter().flatten() {
            for (sense, ratios) in [("max", &code.maximum), ("min", &code.minimum)] {
                let Some(r) = ratios else {
                    without += 1;
                    continue;
                };
                rows.push(vec![
                    name.clone(),
                    code.code.name().to_string(),
                    sense.to_string(),
                    number(Some(r.over_static.mean)),
                    number(Some(r.over_static.p95)),
                    number(Some(r.over_static.max)),
                    number(Some(r.over_with_allowance.max)),
                    format!("{} of {} ({})", r.exceedances, r.samples, number(Some(r.exceedance_fraction))),
                ]);
            }
        }
    }
    if summary.design_loads.is_none() || rows.len() + without == 0 {
        return;
    }
    let _ = writeln!(
        text,
        "  dynamic extreme / design static effect over the samples (exceeding: beyond the effect with allowance):"
    );
    let header = ["output", "code", "sense", "mean", "p95", "max", "max / with allowance", "exceeding"];
    if !rows.is_empty() {
        indented(text, "    ", &aligned(&header, &rows));
    }
    if without > 0 {
        let _ = writeln!(text, "    ({without} output/code/sense combinations have a zero design effect: no ratios)");
    }
}

/// The first warning of each case of a comparison that has any, and how many more its
/// `summary.json` holds.
pub fn comparison_warnings(summary: &ComparisonSummary) -> String {
    let mut text = String::new();
    for case in summary.cases.iter().filter(|case| !case.warnings.is_empty()) {
        let more = match case.warnings.len() {
            1 => String::new(),
            n => format!(" (and {} more in summary.json)", n - 1),
        };
        let _ = writeln!(text, "warning ({}): {}{more}", case.name, case.warnings[0]);
    }
    text
}

/// `hashi influence`'s text: each track's range, then per code the design effects (maximum and
/// minimum, with the governing placement lane by lane).
pub fn influence_text(lines: &InfluenceLines, design: Option<&DesignLoadsReport>) -> String {
    let mut text = String::new();
    for track in &lines.tracks {
        let (low, high) =
            track.values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
        let _ =
            writeln!(text, "{} track y = {} m: from {low:.4e} to {high:.4e} {}", track.vehicle, track.y_m, lines.unit);
    }
    if let Some(report) = design {
        design_text(&mut text, report);
    }
    text
}

/// The design effects as a short table per code.
fn design_text(text: &mut String, report: &DesignLoadsReport) {
    let unit = report.units.get("effect").copied().unwrap_or("-");
    let _ = writeln!(
        text,
        "\ndesign live loads on {} ({}), carriageway y = {} to {} m:",
        report.output, report.quantity, report.carriageway_y_m[0], report.carriageway_y_m[1]
    );
    if let Some(transit) = &report.transit {
        let dif = transit.dif.map_or("-".to_string(), |d| format!("{d:.4}"));
        let _ = writeln!(
            text,
            "  transit: dynamic {:.4e} to {:.4e} {unit}, DIF {dif}",
            transit.min_dynamic, transit.max_dynamic
        );
    }
    for code in &report.codes {
        let allowance = match (code.allowance.value, code.allowance.applies_to) {
            (Some(value), Some(on)) => format!("dynamic allowance +{:.1} % on {on}", 100.0 * value),
            _ => "dynamic amplification included in the model".to_string(),
        };
        let _ = writeln!(text, "  {} ({allowance}):", code.name);
        for (label, effect) in [("max", &code.maximum), ("min", &code.minimum)] {
            effect_text(text, label, effect, unit);
        }
    }
}

fn effect_text(text: &mut String, label: &str, effect: &DesignEffectRecord, unit: &str) {
    let ratio =
        effect.dynamic_over_static.map_or(String::new(), |r| format!(", transit dynamic / static design {r:.4}"));
    let _ = writeln!(
        text,
        "    {label}: static {:.4e} {unit}, with allowance {:.4e} {unit}, {} lane(s), m = {}{ratio}",
        effect.static_effect, effect.with_allowance, effect.loaded_lanes, effect.multiple_presence_factor
    );
    for lane in &effect.lanes {
        let mut parts = Vec::new();
        if let Some(vehicle) = &lane.vehicle {
            let axles: Vec<String> = vehicle.axle_x_m.iter().map(|x| format!("{x:.2}")).collect();
            parts.push(format!("{} {} at x = [{}] m", vehicle.vehicle, vehicle.direction, axles.join(", ")));
        }
        for load in &lane.distributed {
            parts.push(format!("{} {:.3} kPa over {:.2} m", load.load, load.intensity_pa / 1e3, load.loaded_length_m));
        }
        let _ =
            writeln!(text, "      {} (y {:.2} to {:.2} m): {}", lane.name, lane.y_m[0], lane.y_m[1], parts.join("; "));
    }
}

#[cfg(test)]
mod tests {
    use super::{aligned, number};

    /// Names left-aligned, numbers right-aligned under their headers.
    #[test]
    fn columns_line_up() {
        let text =
            aligned(&["output", "DIF"], &[vec!["midspan".into(), "1.05".into()], vec!["a".into(), "12.5".into()]]);
        assert_eq!(text, "output    DIF\nmidspan  1.05\na        12.5");
    }

    /// A cell counts characters, not bytes (a unit `m/s²`), and an absent number is a dash.
    #[test]
    fn cells_are_measured_in_characters_and_absent_numbers_are_dashes() {
        let text = aligned(&["unit", "RMS"], &[vec!["m/s²".into(), number(None)], vec!["m".into(), number(Some(0.5))]]);
        assert_eq!(text, "unit     RMS\nm/s²       -\nm     0.5000");
    }
}
