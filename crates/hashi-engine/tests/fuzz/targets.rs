//! One fuzz target per file format: bytes in, the real parser entry point called, and the
//! outcome checked (a refusal must say something and point inside the file it names).

use std::path::{Path, PathBuf};

use hashi_input::InputError;
use hashi_input::road_profile_file::{CsvProfileOptions, ElevationUnit, parse_road_profile};

/// The file formats fuzzed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A scenario (`hashi run`): `hashi_input::scenario::parse_scenario`.
    Scenario,
    /// A model file (`hashi modes`): `hashi_input::parse_model_file`.
    Model,
    /// A vehicle file: `hashi_input::vehicle_file::parse_vehicle_file`.
    Vehicle,
    /// A study (`hashi mcs`): `hashi_engine::study::parse_study` (reads its scenario).
    Study,
    /// A comparison (`hashi compare`): `hashi_engine::compare::parse_comparison`.
    Comparison,
    /// A ride file (`hashi ride`): `hashi_engine::ride::parse_ride`.
    Ride,
    /// A Gmsh mesh, ASCII or binary: `hashi_input::gmsh::parse_gmsh`.
    Gmsh,
    /// A measured road profile CSV: `hashi_input::road_profile_file::parse_road_profile`
    /// (with its range checks) and the resampling a scenario does.
    RoadProfile,
    /// A time-history CSV (`hashi spectrum`): `hashi_input::history_csv::parse_time_histories`.
    History,
}

impl Format {
    /// Every format, in campaign order.
    pub const ALL: [Format; 9] = [
        Format::Scenario,
        Format::Model,
        Format::Vehicle,
        Format::Study,
        Format::Comparison,
        Format::Ride,
        Format::Gmsh,
        Format::RoadProfile,
        Format::History,
    ];

    /// The folder name under `fuzz/corpus/`, `fuzz/regressions/` and `fuzz/seeds/`.
    pub fn name(self) -> &'static str {
        match self {
            Format::Scenario => "scenario",
            Format::Model => "model",
            Format::Vehicle => "vehicle",
            Format::Study => "study",
            Format::Comparison => "comparison",
            Format::Ride => "ride",
            Format::Gmsh => "gmsh",
            Format::RoadProfile => "road_profile",
            Format::History => "history",
        }
    }

    /// The path the input is parsed as: in `examples/`, so that the files a scenario, study,
    /// comparison or ride names (vehicle files, the mesh, the study's scenario) are the shipped
    /// ones. Nothing is written there.
    pub fn input_path(self) -> PathBuf {
        let file = match self {
            Format::Gmsh => "fuzz-input.msh",
            Format::RoadProfile | Format::History => "fuzz-input.csv",
            _ => "fuzz-input.toml",
        };
        examples().join(file)
    }
}

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The shipped examples' folder.
pub fn examples() -> PathBuf {
    root().join("examples")
}

/// What a target made of an input.
#[derive(Debug)]
pub enum Outcome {
    /// Parsed.
    Accepted,
    /// Refused with this message (the error's Display).
    Refused(String),
    /// The parser returned, but broke an invariant (a bug, like a panic).
    Broken(String),
}

/// Checks a located input error: a message, and a line and column inside the text when the
/// error names the file that was parsed.
fn check_input_error(error: &InputError, path: &Path, source: &str) -> Outcome {
    let shown = error.to_string();
    if error.message.trim().is_empty() || shown.trim().is_empty() {
        return Outcome::Broken(format!("an error without a message: {error:?}"));
    }
    if error.file == path {
        let lines = source.lines().count().max(1) + 1;
        if let Some(line) = error.line
            && (line == 0 || line > lines)
        {
            return Outcome::Broken(format!("line {line} outside the file's {} lines: {shown}", lines - 1));
        }
        if error.column == Some(0) {
            return Outcome::Broken(format!("column 0 (columns count from 1): {shown}"));
        }
    }
    Outcome::Refused(shown)
}

/// Checks any other error: its Display says something.
fn check_display(error: &dyn std::fmt::Display) -> Outcome {
    let shown = error.to_string();
    if shown.trim().is_empty() {
        Outcome::Broken("an error whose message is empty".into())
    } else {
        Outcome::Refused(shown)
    }
}

/// Runs `format`'s parser on `bytes`. A panic propagates (the campaign catches it).
pub fn run(format: Format, bytes: &[u8]) -> Outcome {
    let path = format.input_path();
    // The readers refuse text that is not UTF-8 before any parser sees it
    // (`read_text_checked`); a lossy conversion still gives the parsers the rest.
    let text = String::from_utf8_lossy(bytes);
    let source: &str = &text;
    let input = |result: Result<(), InputError>| match result {
        Ok(()) => Outcome::Accepted,
        Err(error) => check_input_error(&error, &path, source),
    };
    match format {
        Format::Scenario => input(hashi_input::scenario::parse_scenario(&path, source).map(drop)),
        Format::Model => input(hashi_input::parse_model_file(&path, source).map(drop)),
        Format::Vehicle => input(hashi_input::vehicle_file::parse_vehicle_file(&path, source).map(drop)),
        Format::Study => input(hashi_engine::study::parse_study(&path, source).map(drop)),
        Format::Comparison => input(hashi_engine::compare::parse_comparison(&path, source).map(drop)),
        Format::Ride => input(hashi_engine::ride::parse_ride(&path, source).map(drop)),
        Format::History => input(hashi_input::history_csv::parse_time_histories(&path, source).map(drop)),
        Format::Gmsh => match hashi_input::gmsh::parse_gmsh(&path, bytes) {
            Ok(_) => Outcome::Accepted,
            Err(error) => check_display(&error),
        },
        Format::RoadProfile => road_profile(&path, source, bytes.first().copied().unwrap_or(0)),
    }
}

/// A measured profile as a scenario reads it: parsed (its ranges checked), resampled at a
/// spacing (and in a unit) picked by the input's first byte.
fn road_profile(path: &Path, text: &str, pick: u8) -> Outcome {
    let options = CsvProfileOptions {
        max_gap_m: [1.0, 0.01, 100.0][usize::from(pick % 3)],
        elevation_unit: if pick & 4 == 0 { ElevationUnit::Metre } else { ElevationUnit::Millimetre },
    };
    let measured = match parse_road_profile(path, text, &options) {
        Ok(measured) => measured,
        Err(error) => return check_input_error(&InputError::from(error), path, text),
    };
    let spacing = [0.05, 0.25, 0.01][usize::from((pick >> 3) % 3)];
    // A profile of up to 2e6 m at 0.01 m would be 2e8 samples: resample only what a road of a
    // bridge scenario would (a few km), as the scenario's road length bounds it there.
    let (Some(first), Some(last)) = (measured.positions_m().first(), measured.positions_m().last()) else {
        return Outcome::Broken("a parsed profile without positions".into());
    };
    if (last - first) / spacing > 1e6 {
        return Outcome::Accepted;
    }
    match measured.resample(spacing) {
        Ok(profile) => {
            if profile.tracks().iter().flatten().any(|z| !z.is_finite()) {
                Outcome::Broken("a resampled elevation is not finite".into())
            } else {
                Outcome::Accepted
            }
        }
        Err(error) => check_display(&error),
    }
}

/// Keeps the tables of a model file (`title`, `[bridge.*]`, `[modes]`, `[damping]`) of a
/// scenario's text, so that every scenario example seeds the model target too.
pub fn model_tables(text: &str) -> String {
    let mut keep = true;
    let mut out = String::new();
    for line in text.lines() {
        let trimmed = line.trim_start();
        if trimmed.starts_with('[') {
            let name = trimmed.trim_start_matches('[').trim_start();
            keep = ["bridge", "modes", "damping"]
                .iter()
                .any(|table| name.strip_prefix(table).is_some_and(|rest| rest.starts_with(['.', ']', ' '])));
        }
        if keep {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}
