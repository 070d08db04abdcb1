//! The files of `hashi influence` for output NAME:
//!
//! - `influence_NAME.csv` (`x_m`, then one column per tyre track) and `influence_NAME.npy` (the
//!   same table as a float64 array, rows × columns in the CSV's order), its plot (`.png`,
//!   `.svg`);
//! - `influence_surface_NAME.csv` (`x_m`, then one column `y_Y` per lateral station,
//!   [`crate::tables::influence_surface_csv`]), `influence_surface_NAME.npy` (the same table as
//!   an array), `influence_surface_NAME_y_m.npy` (the lateral stations, m) and its heat map
//!   (`.png`, `.svg`; plan view, +y up);
//! - with `--code`, `design_loads_NAME.json` (the engine's [`DesignLoadsReport`], with
//!   `schema_version` and `units`).
//!
//! Values are the output's unit per N of downward force.

use std::path::{Path, PathBuf};

use hashi_engine::core::live_loads::InfluenceSurface;
use hashi_engine::influence::{DesignLoadsReport, InfluenceLines};

use crate::plots::{HeatMap, LineChart, PlotFormat, Series, write_heat_map, write_line_chart};

/// The files [`write_influence`] wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct WrittenInfluence {
    /// `influence_NAME.csv`.
    pub csv: PathBuf,
    /// `influence_NAME.npy`.
    pub npy: PathBuf,
    /// The plot files of the lines.
    pub plots: Vec<PathBuf>,
    /// The surface's CSV, its two NPY files and its heat map files.
    pub surface: Vec<PathBuf>,
    /// With design loads: `design_loads_NAME.json`.
    pub design: Vec<PathBuf>,
}

/// The most columns (x stations) and rows (y stations) the surface's heat map draws: the
/// stations are thinned evenly to these counts (the CSV and NPY files hold them all).
pub const HEAT_MAP_COLUMNS: usize = 21;
/// See [`HEAT_MAP_COLUMNS`].
pub const HEAT_MAP_ROWS: usize = 21;

/// Indices 0..count thinned evenly to at most `most` (first and last kept).
fn thinned(count: usize, most: usize) -> Vec<usize> {
    if count <= most || most < 2 {
        return (0..count).collect();
    }
    let mut indices: Vec<usize> = (0..most).map(|k| (k * (count - 1) + (most - 1) / 2) / (most - 1)).collect();
    indices.dedup();
    indices
}

/// The heat map of an influence surface in plan (x along, +y up), thinned to
/// [`HEAT_MAP_COLUMNS`] × [`HEAT_MAP_ROWS`] stations.
pub fn influence_surface_chart(output: &str, quantity: &str, unit: &str, surface: &InfluenceSurface) -> HeatMap {
    let y = surface.stations_y();
    let x = surface.rows().first().map_or(&[][..], |row| row.stations());
    let columns = thinned(x.len(), HEAT_MAP_COLUMNS);
    let rows: Vec<usize> = thinned(y.len(), HEAT_MAP_ROWS).into_iter().rev().collect();
    HeatMap {
        title: format!("Influence surface of {output} ({quantity})"),
        x_label: "position of the unit load along the bridge, x (m)".into(),
        y_label: "across the deck, y (m, left positive)".into(),
        columns: columns.iter().map(|c| format!("{:.1}", x[*c])).collect(),
        rows: rows.iter().map(|r| format!("{:.2}", y[*r])).collect(),
        values: rows.iter().map(|r| columns.iter().map(|c| surface.rows()[*r].values()[*c]).collect()).collect(),
        value_label: format!("{quantity} per unit downward load ({unit})"),
    }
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

/// Writes the influence lines, the influence surface and, when given, the design-loads report
/// into `directory` (created if needed), each file atomically (see the module documentation).
pub fn write_influence(
    directory: &Path,
    lines: &InfluenceLines,
    surface: &InfluenceSurface,
    design: Option<&DesignLoadsReport>,
) -> Result<WrittenInfluence, InfluenceWriteError> {
    std::fs::create_dir_all(directory)?;
    let name = format!("influence_{}", lines.output);
    let csv = directory.join(format!("{name}.csv"));
    crate::writers::write_atomically(&csv, &crate::tables::influence_csv(lines)?)?;
    let npy = directory.join(format!("{name}.npy"));
    let table: Vec<Vec<f64>> = lines
        .x_m
        .iter()
        .enumerate()
        .map(|(i, x)| std::iter::once(*x).chain(lines.tracks.iter().map(|track| track.values[i])).collect())
        .collect();
    crate::writers::write_atomically(&npy, &crate::tables::npy_matrix_bytes(&table, 1 + lines.tracks.len())?)?;
    let formats = [PlotFormat::Png, PlotFormat::Svg];
    let plots = write_line_chart(&influence_chart(lines), &directory.join(&name), &formats)?;
    let surface_name = format!("influence_surface_{}", lines.output);
    let surface_csv = directory.join(format!("{surface_name}.csv"));
    crate::writers::write_atomically(&surface_csv, &crate::tables::influence_surface_csv(surface)?)?;
    let x = surface.rows().first().map_or(&[][..], |row| row.stations());
    let table: Vec<Vec<f64>> = x
        .iter()
        .enumerate()
        .map(|(i, x)| std::iter::once(*x).chain(surface.rows().iter().map(|row| row.values()[i])).collect())
        .collect();
    let surface_npy = directory.join(format!("{surface_name}.npy"));
    crate::writers::write_atomically(
        &surface_npy,
        &crate::tables::npy_matrix_bytes(&table, 1 + surface.stations_y().len())?,
    )?;
    let stations_npy = directory.join(format!("{surface_name}_y_m.npy"));
    crate::writers::write_atomically(&stations_npy, &crate::tables::npy_bytes(surface.stations_y())?)?;
    let unit = lines.unit.trim_end_matches("/N");
    let chart = influence_surface_chart(&lines.output, lines.quantity, &format!("{unit}/N"), surface);
    let mut surface_files = vec![surface_csv, surface_npy, stations_npy];
    surface_files.extend(write_heat_map(&chart, &directory.join(&surface_name), &formats)?);
    let design = match design {
        Some(report) => {
            let json = directory.join(format!("design_loads_{}.json", report.output));
            crate::writers::write_atomically(&json, design_loads_json(report)?.as_bytes())?;
            vec![json]
        }
        None => Vec::new(),
    };
    Ok(WrittenInfluence { csv, npy, plots, surface: surface_files, design })
}

/// The report as pretty-printed JSON (the content of `design_loads_NAME.json`).
pub fn design_loads_json(report: &DesignLoadsReport) -> std::io::Result<String> {
    serde_json::to_string_pretty(report).map_err(std::io::Error::other)
}
