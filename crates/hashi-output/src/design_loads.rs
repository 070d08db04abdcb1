//! The files of `hashi influence`: `influence_NAME.csv` and its plot (`.png`, `.svg`) for the
//! influence lines, and with `--code` `design_loads_NAME.json` (the engine's
//! [`DesignLoadsReport`], with `schema_version` and `units`) and `influence_surface_NAME.csv`
//! (the surface the loads were placed on, [`crate::tables::influence_surface_csv`]).

use std::path::{Path, PathBuf};

use hashi_engine::influence::{DesignLoadsOutcome, DesignLoadsReport, InfluenceLines};

use crate::plots::{LineChart, PlotFormat, Series, write_line_chart};

/// The files [`write_influence`] wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct WrittenInfluence {
    /// `influence_NAME.csv`.
    pub csv: PathBuf,
    /// The plot files.
    pub plots: Vec<PathBuf>,
    /// With design loads: `design_loads_NAME.json` and `influence_surface_NAME.csv`.
    pub design: Vec<PathBuf>,
}

/// Why the influence files could not be written.
#[derive(Debug, thiserror::Error)]
pub enum InfluenceWriteError {
    /// A CSV or JSON file could not be written.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The plot could not be drawn or written.
    #[error(transparent)]
    Plot(#[from] crate::plots::PlotError),
}

/// The chart of the influence lines: one series per tyre track.
pub fn influence_chart(lines: &InfluenceLines) -> LineChart {
    LineChart {
        title: format!("Influence line of {} ({})", lines.output, lines.quantity),
        x_label: "position of the unit load along the bridge, x (m)".into(),
        y_label: format!("{} per unit downward load ({})", lines.quantity, lines.unit),
        x_logarithmic: false,
        y_logarithmic: false,
        series: lines
            .tracks
            .iter()
            .map(|track| Series {
                label: format!("{} track, y = {} m", track.vehicle, track.y_m),
                x: lines.x_m.clone(),
                y: track.values.clone(),
                reference: None,
                band: None,
            })
            .collect(),
    }
}

/// Writes the influence lines (`influence_NAME.csv`, `influence_NAME.png` and `.svg`) and, when
/// given, the design loads' files into `directory` (created if needed), each atomically.
pub fn write_influence(
    directory: &Path,
    lines: &InfluenceLines,
    design: Option<&DesignLoadsOutcome>,
) -> Result<WrittenInfluence, InfluenceWriteError> {
    std::fs::create_dir_all(directory)?;
    let name = format!("influence_{}", lines.output);
    let csv = directory.join(format!("{name}.csv"));
    crate::writers::write_atomically(&csv, &crate::tables::influence_csv(lines)?)?;
    let plots = write_line_chart(&influence_chart(lines), &directory.join(&name), &[PlotFormat::Png, PlotFormat::Svg])?;
    let design = match design {
        Some(outcome) => write_design_loads(directory, outcome)?,
        None => Vec::new(),
    };
    Ok(WrittenInfluence { csv, plots, design })
}

/// The report as pretty-printed JSON (the content of `design_loads_NAME.json`).
pub fn design_loads_json(report: &DesignLoadsReport) -> std::io::Result<String> {
    serde_json::to_string_pretty(report).map_err(std::io::Error::other)
}

/// Writes `design_loads_NAME.json` and `influence_surface_NAME.csv` of output NAME into
/// `directory` (created if needed), each atomically. Returns the files written.
pub fn write_design_loads(directory: &Path, outcome: &DesignLoadsOutcome) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(directory)?;
    let name = &outcome.report.output;
    let json = directory.join(format!("design_loads_{name}.json"));
    crate::writers::write_atomically(&json, design_loads_json(&outcome.report)?.as_bytes())?;
    let csv = directory.join(format!("influence_surface_{name}.csv"));
    crate::writers::write_atomically(&csv, &crate::tables::influence_surface_csv(&outcome.surface)?)?;
    Ok(vec![json, csv])
}
