//! CSV tables of typed results, written through the `csv` crate (a field is quoted when it
//! holds a comma, a quote or a line break), and NPY arrays through `npyz`.
//!
//! Number formats, kept so that files stay comparable across versions: transit histories
//! `time_s` to 9 decimals and values in 10-digit scientific notation (`1.234567890e-3`);
//! ride histories, comparison cases and road profiles as their writers document.

use std::path::Path;

use hashi_engine::compare::{ColumnValue, Comparison};
use hashi_engine::core::road::Profile;
use hashi_engine::core::vehicle::AssembledVehicle;
use hashi_engine::ride::RideRunOutcome;
use hashi_engine::transit_run::{RunOutcome, TransitSummary};

/// A CSV writer into memory (LF line ends).
fn writer() -> csv::Writer<Vec<u8>> {
    csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new())
}

fn finish(writer: csv::Writer<Vec<u8>>) -> std::io::Result<Vec<u8>> {
    writer.into_inner().map_err(|error| std::io::Error::other(error.to_string()))
}

fn io(error: csv::Error) -> std::io::Error {
    std::io::Error::other(error.to_string())
}

/// `histories.csv` of a transit: `time_s` (s), then one column per history in the outcome's
/// order (each in its output's unit, `summary.json`'s `units`), one row per time step.
pub fn histories_csv(outcome: &RunOutcome) -> std::io::Result<Vec<u8>> {
    let mut csv = writer();
    csv.write_record(std::iter::once("time_s").chain(outcome.columns.iter().map(|(name, _)| name.as_str())))
        .map_err(io)?;
    let mut record = Vec::with_capacity(outcome.columns.len() + 1);
    for (step, time) in outcome.times.iter().enumerate() {
        record.clear();
        record.push(format!("{time:.9}"));
        record.extend(outcome.columns.iter().map(|(_, values)| format!("{:.9e}", values[step])));
        csv.write_record(&record).map_err(io)?;
    }
    finish(csv)
}

/// The wheel loads of one `hashi ride` run: `time_s` (s), `x_m` (the reference point, m), then
/// one column per tyre (N, compression positive), numbers in Rust's shortest exact form.
pub fn ride_histories_csv(outcome: &RideRunOutcome, vehicle: &AssembledVehicle) -> std::io::Result<Vec<u8>> {
    let mut csv = writer();
    let header = hashi_engine::ride::history_columns(vehicle).into_iter().map(|(name, _)| name);
    csv.write_record(header).map_err(io)?;
    let response = &outcome.response;
    for (sample, time) in response.time_s.iter().enumerate() {
        let loads = response.wheel_loads_n.iter().map(|loads| loads[sample].to_string());
        csv.write_record([time.to_string(), response.reference_x_m[sample].to_string()].into_iter().chain(loads))
            .map_err(io)?;
    }
    finish(csv)
}

/// `cases.csv` of a comparison: `case` (1-based), `name`, one column per axis (the level's
/// label), then every column of [`Comparison::all_columns`] (numbers in Rust's shortest exact
/// form; empty where the case does not define it).
pub fn cases_csv(comparison: &Comparison, summaries: &[TransitSummary]) -> std::io::Result<Vec<u8>> {
    let mut csv = writer();
    let header = ["case".to_string(), "name".to_string()]
        .into_iter()
        .chain(comparison.axes.iter().map(|axis| axis.name.clone()))
        .chain(comparison.all_columns.iter().map(|column| column.text()));
    csv.write_record(header).map_err(io)?;
    for (index, (case, summary)) in comparison.cases.iter().zip(summaries).enumerate() {
        let labels = comparison.axes.iter().zip(&case.levels).map(|(axis, level)| axis.labels[*level].clone());
        let values = comparison
            .all_columns
            .iter()
            .map(|column| column.value(summary).map(|v| v.to_string()).unwrap_or_default());
        csv.write_record([(index + 1).to_string(), case.name.clone()].into_iter().chain(labels).chain(values))
            .map_err(io)?;
    }
    finish(csv)
}

/// A generated road profile: `x_m` (m, 6 decimals), then one elevation column per track (m,
/// positive up, 10 significant digits); the first two tracks are named `left_m` and `right_m`.
pub fn road_profile_csv(profile: &Profile) -> std::io::Result<Vec<u8>> {
    let mut csv = writer();
    let tracks = profile.tracks();
    let names = (0..tracks.len()).map(|track| match track {
        0 => "left_m".to_string(),
        1 => "right_m".to_string(),
        other => format!("track_{other}_m"),
    });
    csv.write_record(std::iter::once("x_m".to_string()).chain(names)).map_err(io)?;
    for index in 0..profile.sample_count() {
        let elevations = tracks.iter().map(|track| format!("{:.9e}", track[index]));
        csv.write_record(std::iter::once(format!("{:.6}", profile.x_m(index))).chain(elevations)).map_err(io)?;
    }
    finish(csv)
}

/// An output's influence lines: `x_m` (m), then one column per tyre track (the output's unit
/// per N, 10 significant digits).
pub fn influence_csv(lines: &hashi_engine::influence::InfluenceLines) -> std::io::Result<Vec<u8>> {
    let mut csv = writer();
    csv.write_record(std::iter::once("x_m").chain(lines.tracks.iter().map(|track| track.name.as_str()))).map_err(io)?;
    for (index, x) in lines.x_m.iter().enumerate() {
        let values = lines.tracks.iter().map(|track| format!("{:.9e}", track.values[index]));
        csv.write_record(std::iter::once(format!("{x:.6}")).chain(values)).map_err(io)?;
    }
    finish(csv)
}

/// An influence surface over the carriageway: `x_m` (m), then one column per row of the
/// surface, `y_Y` with Y its y (m, 3 decimals), the output's unit per N (10 significant digits).
pub fn influence_surface_csv(surface: &hashi_engine::core::live_loads::InfluenceSurface) -> std::io::Result<Vec<u8>> {
    let mut csv = writer();
    let header = surface.stations_y().iter().map(|y| format!("y_{y:.3}"));
    csv.write_record(std::iter::once("x_m".to_string()).chain(header)).map_err(io)?;
    let Some(first) = surface.rows().first() else {
        return finish(csv);
    };
    for (index, x) in first.stations().iter().enumerate() {
        let values = surface.rows().iter().map(|row| format!("{:.9e}", row.values()[index]));
        csv.write_record(std::iter::once(format!("{x:.6}")).chain(values)).map_err(io)?;
    }
    finish(csv)
}

/// Writes a transit's histories as NPY files in `folder` (created if needed): `time_s.npy`
/// and one `NAME.npy` per column of `histories.csv` (little-endian float64, one value per time
/// step; names are identifier-like, so they are valid file names), each written atomically.
/// Returns the files written.
pub fn write_histories_npy(folder: &Path, outcome: &RunOutcome) -> std::io::Result<Vec<std::path::PathBuf>> {
    std::fs::create_dir_all(folder)?;
    let mut written = Vec::new();
    for (name, values) in std::iter::once(("time_s", &outcome.times))
        .chain(outcome.columns.iter().map(|(name, values)| (name.as_str(), values)))
    {
        let path = folder.join(format!("{name}.npy"));
        crate::writers::write_atomically(&path, &npy_bytes(values)?)?;
        written.push(path);
    }
    Ok(written)
}

/// A 1-D float64 array in NPY format.
pub fn npy_bytes(values: &[f64]) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    {
        use npyz::WriterBuilder;
        let mut writer = npyz::WriteOptions::<f64>::new()
            .default_dtype()
            .shape(&[values.len() as u64])
            .writer(&mut bytes)
            .begin_nd()?;
        writer.extend(values.iter().copied())?;
        writer.finish()?;
    }
    Ok(bytes)
}

/// A 2-D float64 array (rows of `columns` values, C order) in NPY format; every row must have
/// `columns` values.
pub fn npy_matrix_bytes(rows: &[Vec<f64>], columns: usize) -> std::io::Result<Vec<u8>> {
    if let Some(row) = rows.iter().position(|row| row.len() != columns) {
        return Err(std::io::Error::other(format!("row {row} of an NPY table does not have {columns} values")));
    }
    let mut bytes = Vec::new();
    {
        use npyz::WriterBuilder;
        let mut writer = npyz::WriteOptions::<f64>::new()
            .default_dtype()
            .shape(&[rows.len() as u64, columns as u64])
            .writer(&mut bytes)
            .begin_nd()?;
        writer.extend(rows.iter().flatten().copied())?;
        writer.finish()?;
    }
    Ok(bytes)
}

/// `hashi static`'s points table: one row per load case or combination and named point:
/// `result, kind, point, node, ux_m, uy_m, uz_m, rx_rad, ry_rad, rz_rad` (10 significant digits).
pub fn static_points_csv(results: &hashi_engine::statics::StaticResults) -> std::io::Result<Vec<u8>> {
    let mut csv = writer();
    csv.write_record(["result", "kind", "point", "node", "ux_m", "uy_m", "uz_m", "rx_rad", "ry_rad", "rz_rad"])
        .map_err(io)?;
    for result in &results.results {
        for point in &result.points {
            let mut row =
                vec![result.name.clone(), result.kind.to_string(), point.name.clone(), point.node.to_string()];
            row.extend(point.displacement_m.iter().chain(&point.rotation_rad).map(|v| format!("{v:.9e}")));
            csv.write_record(&row).map_err(io)?;
        }
    }
    finish(csv)
}

/// `hashi static`'s table of a scenario's outputs: one row per load case or combination and
/// output: `result, kind, output, quantity, unit, value` (SI, the transit's sign convention).
pub fn static_outputs_csv(results: &hashi_engine::statics::StaticResults) -> std::io::Result<Vec<u8>> {
    let mut csv = writer();
    csv.write_record(["result", "kind", "output", "quantity", "unit", "value"]).map_err(io)?;
    for result in &results.results {
        for output in &result.outputs {
            csv.write_record([
                result.name.as_str(),
                result.kind,
                output.name.as_str(),
                output.quantity,
                output.unit,
                &format!("{:.9e}", output.value),
            ])
            .map_err(io)?;
        }
    }
    finish(csv)
}

/// `hashi static`'s reactions table: one row per load case or combination and fixed DOF:
/// `result, kind, node, dof, value` (N or N m, on the structure, global axes).
pub fn static_reactions_csv(results: &hashi_engine::statics::StaticResults) -> std::io::Result<Vec<u8>> {
    let mut csv = writer();
    csv.write_record(["result", "kind", "node", "dof", "value"]).map_err(io)?;
    for result in &results.results {
        for reaction in &result.reactions {
            csv.write_record([
                result.name.clone(),
                result.kind.to_string(),
                reaction.node.to_string(),
                reaction.dof.clone(),
                format!("{:.9e}", reaction.value),
            ])
            .map_err(io)?;
        }
    }
    finish(csv)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The NPY header npyz writes is the one numpy reads: magic, version 1.0, a dict naming
    /// `<f8`, C order and the shape, padded so the data starts on a 64-byte boundary; the data
    /// are the values' little-endian bytes.
    #[test]
    fn npy_bytes_are_a_little_endian_float64_vector_with_a_numpy_header() {
        let values = [1.5, -2.0, 1e-300];
        let bytes = npy_bytes(&values).expect("in memory");
        assert_eq!(&bytes[..6], b"\x93NUMPY");
        let header_length = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        let header = std::str::from_utf8(&bytes[10..10 + header_length]).expect("ASCII");
        assert!(header.contains("'descr': '<f8'") && header.contains("'shape': (3,"), "{header}");
        assert!(header.contains("'fortran_order': False"), "{header}");
        assert_eq!((10 + header_length) % 64, 0);
        let data = &bytes[10 + header_length..];
        let read: Vec<f64> =
            data.chunks_exact(8).map(|chunk| f64::from_le_bytes(chunk.try_into().expect("8 bytes"))).collect();
        assert_eq!(read, values);
    }

    #[test]
    fn a_field_with_a_comma_is_quoted() {
        let mut csv = writer();
        csv.write_record(["a,b", "plain", "say \"hi\""]).expect("in memory");
        assert_eq!(finish(csv).expect("in memory"), b"\"a,b\",plain,\"say \"\"hi\"\"\"\n");
    }
}
