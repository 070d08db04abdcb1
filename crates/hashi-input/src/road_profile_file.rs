//! Measured road-profile CSV files (a scenario's `[road] profile = { path = ... }`, `hashi road
//! analyse`): read, parsed and checked into a [`MeasuredProfile`] (the numerical type lives in
//! `hashi-core`, which resamples and analyses it), with errors that name the file, the line, the
//! column and the field ([`RoadProfileError`]).
//!
//! Format: a header line `x_m, <track name>, <track name>, ...` then one line per position with
//! x (m, strictly increasing) and one elevation per track (m or mm: [`ElevationUnit`]). Fields
//! are separated by commas and trimmed; blank lines and lines starting with `#` are skipped.
//! Line and column numbers are 1-based and count every line of the file (blank and comment
//! lines too).
//!
//! Checked, in file order (the first fault is reported): the header (first column `x_m` in any
//! case, at least one track column, track names not empty and not repeated); on every data line
//! the number of fields, each field a finite number, x strictly above the previous line's and at
//! most [`CsvProfileOptions::max_gap_m`] beyond it, x within ±[`MAX_COORDINATE_M`] and each
//! elevation (after the unit conversion) within ±[`MAX_ROAD_ELEVATION_M`]; at least two data
//! lines.

use std::path::{Path, PathBuf};

use hashi_core::road::{MeasuredProfile, RoadError};

use crate::error::InputError;
use crate::limits::{MAX_COORDINATE_M, MAX_DATA_BYTES, MAX_ROAD_ELEVATION_M, read_text_checked};

/// The unit of the elevation columns of a profile file (x is always in m).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElevationUnit {
    /// Elevations in m.
    Metre,
    /// Elevations in mm (converted to m on reading).
    Millimetre,
}

impl ElevationUnit {
    /// Metres per unit: 1 for m, 1e-3 for mm (an elevation as read times this is in m).
    pub fn metres_per_unit(self) -> f64 {
        match self {
            ElevationUnit::Metre => 1.0,
            ElevationUnit::Millimetre => 1.0e-3,
        }
    }
}

/// Options for reading a profile file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CsvProfileOptions {
    /// Largest allowed gap between consecutive positions, m (finite, > 0); a larger gap is an
    /// error naming its line ([`RoadProfileError::GapTooLarge`]).
    pub max_gap_m: f64,
    /// Unit of the elevation columns.
    pub elevation_unit: ElevationUnit,
}

/// What is wrong with the header line of a profile file.
#[derive(Clone, Debug, PartialEq)]
pub enum HeaderProblem {
    /// The first column is not `x_m`.
    FirstColumnNotX {
        /// The first column's name as written.
        found: String,
    },
    /// No track column after `x_m`.
    NoTrackColumns,
    /// A track column without a name.
    EmptyTrackName,
    /// Two track columns with the same name.
    DuplicateTrackName {
        /// The name.
        name: String,
    },
}

impl std::fmt::Display for HeaderProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HeaderProblem::FirstColumnNotX { found } => write!(f, "first column must be `x_m`, found `{found}`"),
            HeaderProblem::NoTrackColumns => write!(f, "no track columns after `x_m`"),
            HeaderProblem::EmptyTrackName => write!(f, "a track column has an empty name"),
            HeaderProblem::DuplicateTrackName { name } => write!(f, "track name `{name}` appears twice"),
        }
    }
}

/// Why a profile file could not be read. Every variant names the file; the others the line
/// (1-based, counting every line of the file) and, where one column is at fault, the column
/// (1-based) and its field (the header's name of that column; `x_m` for the positions).
/// [`InputError::from`] gives the same location as the fields of an [`InputError`], and the
/// error's text is that `InputError`'s (`FILE:LINE:COLUMN: field `NAME`: what is wrong`).
#[derive(Clone, Debug, PartialEq)]
pub enum RoadProfileError {
    /// The file cannot be read (missing, not a regular file, too large, not UTF-8).
    Read {
        /// The file.
        file: PathBuf,
        /// What went wrong (`cannot read the file: ...`).
        message: String,
    },
    /// The largest allowed gap of the options is not finite and positive.
    InvalidMaxGap {
        /// The file.
        file: PathBuf,
        /// The value given, m.
        max_gap_m: f64,
    },
    /// The file has no header line (only blank and comment lines).
    MissingHeader {
        /// The file.
        file: PathBuf,
    },
    /// The header line is malformed.
    InvalidHeader {
        /// The file.
        file: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// Column number (1-based) of the faulty name, when one is.
        column: Option<usize>,
        /// What is wrong.
        problem: HeaderProblem,
    },
    /// A data line with another number of fields than the header.
    WrongFieldCount {
        /// The file.
        file: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// Number of fields of the header.
        expected: usize,
        /// Number of fields found.
        found: usize,
    },
    /// A field that is not a number.
    InvalidNumber {
        /// The file.
        file: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// Column number (1-based).
        column: usize,
        /// The column's name in the header.
        field: String,
        /// The offending text.
        text: String,
    },
    /// A field that is NaN or infinite.
    NonFiniteValue {
        /// The file.
        file: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// Column number (1-based).
        column: usize,
        /// The column's name in the header.
        field: String,
        /// The offending text.
        text: String,
    },
    /// A position x that is not above the previous data line's (column 1).
    NonMonotonicX {
        /// The file.
        file: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// The position on this line, m.
        x_m: f64,
        /// The position on the previous data line, m.
        previous_x_m: f64,
    },
    /// A gap to the previous data line's position larger than allowed (column 1).
    GapTooLarge {
        /// The file.
        file: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// The position on this line, m.
        x_m: f64,
        /// The gap to the previous data line, m.
        gap_m: f64,
        /// The allowed gap, m.
        max_gap_m: f64,
    },
    /// A position beyond ±[`MAX_COORDINATE_M`] or an elevation (in m, after the unit
    /// conversion) beyond ±[`MAX_ROAD_ELEVATION_M`].
    OutOfRange {
        /// The file.
        file: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// Column number (1-based; 1 is x).
        column: usize,
        /// The column's name in the header.
        field: String,
        /// The value, m.
        value_m: f64,
        /// The largest magnitude accepted, m.
        limit_m: f64,
    },
    /// A header but fewer than two data lines.
    NotEnoughData {
        /// The file.
        file: PathBuf,
        /// Number of data lines found.
        data_lines: usize,
    },
    /// The positions and elevations read were refused as a profile (not expected after the
    /// checks above).
    Profile {
        /// The file.
        file: PathBuf,
        /// The reason.
        source: RoadError,
    },
}

impl RoadProfileError {
    /// The file.
    pub fn file(&self) -> &Path {
        match self {
            RoadProfileError::Read { file, .. }
            | RoadProfileError::InvalidMaxGap { file, .. }
            | RoadProfileError::MissingHeader { file }
            | RoadProfileError::InvalidHeader { file, .. }
            | RoadProfileError::WrongFieldCount { file, .. }
            | RoadProfileError::InvalidNumber { file, .. }
            | RoadProfileError::NonFiniteValue { file, .. }
            | RoadProfileError::NonMonotonicX { file, .. }
            | RoadProfileError::GapTooLarge { file, .. }
            | RoadProfileError::OutOfRange { file, .. }
            | RoadProfileError::NotEnoughData { file, .. }
            | RoadProfileError::Profile { file, .. } => file,
        }
    }

    /// The line (1-based), when one is at fault.
    pub fn line(&self) -> Option<usize> {
        match self {
            RoadProfileError::InvalidHeader { line, .. }
            | RoadProfileError::WrongFieldCount { line, .. }
            | RoadProfileError::InvalidNumber { line, .. }
            | RoadProfileError::NonFiniteValue { line, .. }
            | RoadProfileError::NonMonotonicX { line, .. }
            | RoadProfileError::GapTooLarge { line, .. }
            | RoadProfileError::OutOfRange { line, .. } => Some(*line),
            RoadProfileError::Read { .. }
            | RoadProfileError::InvalidMaxGap { .. }
            | RoadProfileError::MissingHeader { .. }
            | RoadProfileError::NotEnoughData { .. }
            | RoadProfileError::Profile { .. } => None,
        }
    }

    /// The column (1-based), when one is at fault.
    pub fn column(&self) -> Option<usize> {
        match self {
            RoadProfileError::InvalidHeader { column, .. } => *column,
            RoadProfileError::InvalidNumber { column, .. }
            | RoadProfileError::NonFiniteValue { column, .. }
            | RoadProfileError::OutOfRange { column, .. } => Some(*column),
            RoadProfileError::NonMonotonicX { .. } | RoadProfileError::GapTooLarge { .. } => Some(1),
            _ => None,
        }
    }

    /// The field at fault: the header's name of the column (`x_m` for the positions).
    pub fn field(&self) -> Option<&str> {
        match self {
            RoadProfileError::InvalidNumber { field, .. }
            | RoadProfileError::NonFiniteValue { field, .. }
            | RoadProfileError::OutOfRange { field, .. } => Some(field),
            RoadProfileError::NonMonotonicX { .. } | RoadProfileError::GapTooLarge { .. } => Some("x_m"),
            _ => None,
        }
    }

    /// What is wrong, without the location.
    fn message(&self) -> String {
        match self {
            RoadProfileError::Read { message, .. } => message.clone(),
            RoadProfileError::InvalidMaxGap { max_gap_m, .. } => {
                format!("the largest gap between positions, max_gap_m = {max_gap_m} m, must be finite and > 0")
            }
            RoadProfileError::MissingHeader { .. } => "no header line (expected `x_m, <track names>...`)".to_string(),
            RoadProfileError::InvalidHeader { problem, .. } => format!("bad header: {problem}"),
            RoadProfileError::WrongFieldCount { expected, found, .. } => {
                format!("{found} fields, expected {expected} (as many as the header)")
            }
            RoadProfileError::InvalidNumber { text, .. } => format!("`{text}` is not a number"),
            RoadProfileError::NonFiniteValue { text, .. } => format!("value `{text}` is not finite"),
            RoadProfileError::NonMonotonicX { x_m, previous_x_m, .. } => {
                format!("x = {x_m} m does not increase (previous x = {previous_x_m} m)")
            }
            RoadProfileError::GapTooLarge { x_m, gap_m, max_gap_m, .. } => {
                format!("gap of {gap_m} m before x = {x_m} m exceeds the allowed {max_gap_m} m")
            }
            RoadProfileError::OutOfRange { column: 1, value_m, limit_m, .. } => {
                format!("x = {value_m} m is beyond ±{limit_m:e} m")
            }
            RoadProfileError::OutOfRange { value_m, limit_m, .. } => {
                format!("elevation {value_m} m is beyond ±{limit_m:e} m (are the units right?)")
            }
            RoadProfileError::NotEnoughData { data_lines, .. } => {
                format!("found {data_lines} data line(s), at least 2 needed")
            }
            RoadProfileError::Profile { source, .. } => source.to_string(),
        }
    }
}

impl From<&RoadProfileError> for InputError {
    fn from(error: &RoadProfileError) -> InputError {
        InputError {
            file: error.file().to_path_buf(),
            line: error.line(),
            column: error.column(),
            field: error.field().map(str::to_string),
            message: error.message(),
        }
    }
}

impl From<RoadProfileError> for InputError {
    fn from(error: RoadProfileError) -> InputError {
        InputError::from(&error)
    }
}

impl std::fmt::Display for RoadProfileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        InputError::from(self).fmt(f)
    }
}

impl std::error::Error for RoadProfileError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            RoadProfileError::Profile { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Reads the profile file at `path` (a regular file of at most
/// [`MAX_DATA_BYTES`]) and parses it ([`parse_road_profile`]).
pub fn load_road_profile(path: &Path, options: &CsvProfileOptions) -> Result<MeasuredProfile, RoadProfileError> {
    let text = read_text_checked(path, MAX_DATA_BYTES)
        .map_err(|error| RoadProfileError::Read { file: path.to_path_buf(), message: error.message })?;
    parse_road_profile(path, &text, options)
}

/// Parses and checks the text of a profile file (see the module documentation for the format
/// and the checks); `path` names the file in errors. Positions are in m as written, elevations
/// converted to m ([`ElevationUnit::metres_per_unit`]).
pub fn parse_road_profile(
    path: &Path,
    text: &str,
    options: &CsvProfileOptions,
) -> Result<MeasuredProfile, RoadProfileError> {
    let file = || path.to_path_buf();
    if !(options.max_gap_m.is_finite() && options.max_gap_m > 0.0) {
        return Err(RoadProfileError::InvalidMaxGap { file: file(), max_gap_m: options.max_gap_m });
    }
    let scale = options.elevation_unit.metres_per_unit();
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(index, line)| (index + 1, line.trim()))
        .filter(|(_, line)| !line.is_empty() && !line.starts_with('#'));

    let Some((header_line, header)) = lines.next() else {
        return Err(RoadProfileError::MissingHeader { file: file() });
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let header_error = |column: Option<usize>, problem: HeaderProblem| RoadProfileError::InvalidHeader {
        file: file(),
        line: header_line,
        column,
        problem,
    };
    if !names.first().is_some_and(|first| first.eq_ignore_ascii_case("x_m")) {
        let found = names.first().copied().unwrap_or_default().to_string();
        return Err(header_error(Some(1), HeaderProblem::FirstColumnNotX { found }));
    }
    if names.len() < 2 {
        return Err(header_error(None, HeaderProblem::NoTrackColumns));
    }
    for (index, name) in names.iter().enumerate().skip(1) {
        if name.is_empty() {
            return Err(header_error(Some(index + 1), HeaderProblem::EmptyTrackName));
        }
        if names[1..index].contains(name) {
            return Err(header_error(Some(index + 1), HeaderProblem::DuplicateTrackName { name: name.to_string() }));
        }
    }
    let track_count = names.len() - 1;
    let mut positions_m: Vec<f64> = Vec::new();
    let mut elevations_m = vec![Vec::new(); track_count];

    for (line, content) in lines {
        let fields: Vec<&str> = content.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(RoadProfileError::WrongFieldCount {
                file: file(),
                line,
                expected: names.len(),
                found: fields.len(),
            });
        }
        let mut values = Vec::with_capacity(fields.len());
        for (index, field) in fields.iter().enumerate() {
            let (column, name, text) = (index + 1, || names[index].to_string(), || field.to_string());
            let value: f64 = field.parse().map_err(|_| RoadProfileError::InvalidNumber {
                file: file(),
                line,
                column,
                field: name(),
                text: text(),
            })?;
            if !value.is_finite() {
                return Err(RoadProfileError::NonFiniteValue {
                    file: file(),
                    line,
                    column,
                    field: name(),
                    text: text(),
                });
            }
            values.push(value);
        }
        let x_m = values[0];
        if let Some(&previous_x_m) = positions_m.last() {
            if x_m <= previous_x_m {
                return Err(RoadProfileError::NonMonotonicX { file: file(), line, x_m, previous_x_m });
            }
            let gap_m = x_m - previous_x_m;
            if gap_m > options.max_gap_m {
                return Err(RoadProfileError::GapTooLarge {
                    file: file(),
                    line,
                    x_m,
                    gap_m,
                    max_gap_m: options.max_gap_m,
                });
            }
        }
        let beyond = |column: usize, value_m: f64, limit_m: f64| RoadProfileError::OutOfRange {
            file: file(),
            line,
            column,
            field: names[column - 1].to_string(),
            value_m,
            limit_m,
        };
        if x_m.abs() > MAX_COORDINATE_M {
            return Err(beyond(1, x_m, MAX_COORDINATE_M));
        }
        positions_m.push(x_m);
        for (index, (track, value)) in elevations_m.iter_mut().zip(&values[1..]).enumerate() {
            let z_m = value * scale;
            if z_m.abs() > MAX_ROAD_ELEVATION_M {
                return Err(beyond(index + 2, z_m, MAX_ROAD_ELEVATION_M));
            }
            track.push(z_m);
        }
    }
    if positions_m.len() < 2 {
        return Err(RoadProfileError::NotEnoughData { file: file(), data_lines: positions_m.len() });
    }
    let track_names = names[1..].iter().map(|name| name.to_string()).collect();
    MeasuredProfile::new(positions_m, track_names, elevations_m)
        .map_err(|source| RoadProfileError::Profile { file: file(), source })
}
