//! Measured road-profile CSV files (`hashi_input::road_profile_file`): the format, the checks
//! and the located errors (file, line, column, field). Moved here with the parser from
//! `hashi-core` (its `tests/road.rs` and the unit tests of `road/measured.rs`); the numerical
//! type `MeasuredProfile` and its resampling stay in `hashi-core`.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use hashi_core::road::{MeasuredProfile, RoadError};
use hashi_input::InputError;
use hashi_input::road_profile_file::{
    CsvProfileOptions, ElevationUnit, HeaderProblem, RoadProfileError, load_road_profile, parse_road_profile,
};

/// The name errors give the parsed text.
const FILE: &str = "road.csv";

fn file() -> PathBuf {
    PathBuf::from(FILE)
}

fn options() -> CsvProfileOptions {
    CsvProfileOptions { max_gap_m: 0.5, elevation_unit: ElevationUnit::Millimetre }
}

fn parse(text: &str, options: &CsvProfileOptions) -> Result<MeasuredProfile, RoadProfileError> {
    parse_road_profile(Path::new(FILE), text, options)
}

// Source: design.md, "clear errors that point at the line of the input that is wrong".
// Goal: bad CSV text gives the right error with the right (1-based) line and column; comment
// and blank lines count in the line numbers; a good file resamples.
// Parameters: small CSV texts, max gap 0.5 m, elevations in mm.
// Tolerance: exact (error variants and line numbers); resampled values to 1e-15 m (a few ulps
// of 4e-3 m: one linear interpolation and the mm-to-m conversion).
#[test]
fn design_bad_csv_errors_name_the_line() {
    let good = "# measured on the approach\nx_m, left, right\n0.0, 1.0, 2.0\n\n0.1, 2.0, 3.0\n0.3, 4.0, 5.0\n";
    let measured = parse(good, &options()).unwrap();
    assert_eq!(measured.track_names(), &["left".to_string(), "right".to_string()]);
    let profile = measured.resample(0.1).unwrap();
    assert_eq!(profile.sample_count(), 4);
    assert!((profile.track(1).unwrap()[2] - 0.004).abs() < 1e-15);

    let header = "x_m, left, right\n";
    let cases: Vec<(String, RoadProfileError)> = vec![
        (
            format!("{header}0.0, 1, 2\n0.1, 1, 2\n0.1, 1, 2\n"),
            RoadProfileError::NonMonotonicX { file: file(), line: 4, x_m: 0.1, previous_x_m: 0.1 },
        ),
        (
            format!("{header}0.0, 1, 2\n# note\n1.0, 1, 2\n"),
            RoadProfileError::GapTooLarge { file: file(), line: 4, x_m: 1.0, gap_m: 1.0, max_gap_m: 0.5 },
        ),
        (
            format!("{header}0.0, 1, 2\n0.1, abc, 2\n"),
            RoadProfileError::InvalidNumber {
                file: file(),
                line: 3,
                column: 2,
                field: "left".to_string(),
                text: "abc".to_string(),
            },
        ),
        (
            format!("{header}0.0, 1, 2\n0.1, 1, NaN\n"),
            RoadProfileError::NonFiniteValue {
                file: file(),
                line: 3,
                column: 3,
                field: "right".to_string(),
                text: "NaN".to_string(),
            },
        ),
        (
            format!("{header}0.0, 1, 2\n0.1, 1\n"),
            RoadProfileError::WrongFieldCount { file: file(), line: 3, expected: 3, found: 2 },
        ),
        ("\n# nothing\n".to_string(), RoadProfileError::MissingHeader { file: file() }),
        (format!("{header}0.0, 1, 2\n"), RoadProfileError::NotEnoughData { file: file(), data_lines: 1 }),
    ];
    for (text, expected) in cases {
        let error = parse(&text, &options()).unwrap_err();
        println!("{error}");
        assert_eq!(error, expected);
    }
    let bad_header = parse("distance, left\n0, 1\n1, 2\n", &options()).unwrap_err();
    assert!(matches!(bad_header, RoadProfileError::InvalidHeader { line: 1, .. }));
    let duplicate = parse("\nx_m, a, a\n0, 1, 1\n", &options()).unwrap_err();
    assert!(matches!(duplicate, RoadProfileError::InvalidHeader { line: 2, .. }));
}

// Source: issue 14 (engine layer), "every file format is parsed in crates/hashi-input with
// located errors (file, line, column, field)".
// Goal: the message of a refused file starts with `FILE:LINE:COLUMN: field `NAME`` (as every
// `InputError` of hashi-input does), and the `InputError` made from it carries the same file,
// line, column and field; errors without a column or field leave them out.
// Parameters: a two-track text with max gap 0.5 m, elevations in mm.
// Tolerance: exact (text).
#[test]
fn issue_14_errors_name_the_file_line_column_and_field() {
    let header = "# a profile\nx_m, left, right\n";
    let gap = parse(&format!("{header}0.0, 1, 2\n1.0, 1, 2\n"), &options()).unwrap_err();
    assert_eq!(gap.to_string(), "road.csv:4:1: field `x_m`: gap of 1 m before x = 1 m exceeds the allowed 0.5 m");
    let located = InputError::from(&gap);
    assert_eq!(
        (located.file.as_path(), located.line, located.column, located.field.as_deref()),
        (Path::new(FILE), Some(4), Some(1), Some("x_m"))
    );
    let word = parse(&format!("{header}0.0, 1, 2\n0.1, 1, two\n"), &options()).unwrap_err();
    assert_eq!(word.to_string(), "road.csv:4:3: field `right`: `two` is not a number");
    let count = parse(&format!("{header}0.0, 1, 2\n0.1, 1\n"), &options()).unwrap_err();
    assert_eq!(count.to_string(), "road.csv:4: 2 fields, expected 3 (as many as the header)");
    let repeated = parse("x_m, a, b, a\n0, 1, 1, 1\n1, 1, 1, 1\n", &options()).unwrap_err();
    assert_eq!(
        repeated,
        RoadProfileError::InvalidHeader {
            file: file(),
            line: 1,
            column: Some(4),
            problem: HeaderProblem::DuplicateTrackName { name: "a".to_string() },
        }
    );
    assert_eq!(repeated.to_string(), "road.csv:1:4: bad header: track name `a` appears twice");
    let short = parse(&format!("{header}0.0, 1, 2\n"), &options()).unwrap_err();
    assert_eq!(short.to_string(), "road.csv: found 1 data line(s), at least 2 needed");
    let missing = std::env::temp_dir().join(format!("hashi-road-profile-missing-{}.csv", std::process::id()));
    let unread = load_road_profile(&missing, &options()).unwrap_err();
    assert!(matches!(&unread, RoadProfileError::Read { file, .. } if *file == missing), "{unread}");
    assert!(unread.to_string().starts_with(&format!("{}: cannot read the file", missing.display())), "{unread}");
}

// Source: docs/guarantees.md, "coordinates out of range" (issue 15, bullet 3).
// Goal: x beyond ±1e6 m and elevations beyond ±1e4 m after the unit conversion are refused at
// their line, column and field; the limits are inclusive (a value at the limit passes), and
// the conversion comes first (9e6 mm = 9 km passes, 2e7 mm = 20 km does not).
// Parameters: two-track texts, max gap 1 m; elevations in mm and m.
// Tolerance: exact (located errors, values as read times 1e-3).
#[test]
fn guarantees_values_beyond_the_range_are_refused_at_their_column() {
    let millimetres = CsvProfileOptions { max_gap_m: 1.0, elevation_unit: ElevationUnit::Millimetre };
    let metres = CsvProfileOptions { max_gap_m: 1.0, elevation_unit: ElevationUnit::Metre };
    let text = |x: f64, z: f64| format!("x_m, left, right\n{x}, 0, 0\n{}, 1, {z}\n", x + 0.5);
    assert!(parse(&text(0.0, 9.0e6), &millimetres).is_ok());
    assert!(parse(&text(0.0, 1.0e4), &metres).is_ok());
    assert!(parse(&text(-1.0e6, 0.0), &metres).is_ok());
    assert_eq!(
        parse(&text(0.0, 2.0e7), &millimetres).unwrap_err(),
        RoadProfileError::OutOfRange {
            file: file(),
            line: 3,
            column: 3,
            field: "right".to_string(),
            value_m: 2.0e7 * 1e-3,
            limit_m: 1e4
        }
    );
    let far = parse(&text(1.0e6, 0.0), &metres).unwrap_err();
    assert_eq!(far.to_string(), "road.csv:3:1: field `x_m`: x = 1000000.5 m is beyond ±1e6 m");
    let high = parse(&text(0.0, -2.0e4), &metres).unwrap_err();
    assert_eq!(
        high.to_string(),
        "road.csv:3:3: field `right`: elevation -20000 m is beyond ±1e4 m (are the units right?)"
    );
    // A largest gap that is not positive is refused before anything is read.
    let zero = CsvProfileOptions { max_gap_m: 0.0, elevation_unit: ElevationUnit::Metre };
    assert!(matches!(parse(&text(0.0, 0.0), &zero), Err(RoadProfileError::InvalidMaxGap { .. })));
}

// Source: moved from the unit tests of hashi-core's road/measured.rs (the reader's resampling).
// Goal: a non-uniform profile read in mm resamples by linear interpolation: the left track
// (0, 3, 10 mm at 0, 0.3, 1.0 m: a straight line of slope 10 mm/m) gives 2.5 mm per 0.25 m,
// and the right track 1 mm at 0.25 m and -6 mm at 1.0 m.
// Parameters: three positions, spacing 0.25 m, max gap 1 m, elevations in mm.
// Tolerance: 1e-15 m (a few ulps of 1e-2 m).
#[test]
fn measured_resampling_is_linear() {
    let text = "x_m, left, right\n0, 0, 1\n0.3, 3, 1\n1.0, 10, -6\n";
    let options = CsvProfileOptions { max_gap_m: 1.0, elevation_unit: ElevationUnit::Millimetre };
    let measured = parse(text, &options).unwrap();
    let profile = measured.resample(0.25).unwrap();
    assert_eq!(profile.sample_count(), 5);
    let left = profile.track(0).unwrap();
    for (i, value) in left.iter().enumerate() {
        assert!((value - 0.01 * 0.25 * i as f64).abs() < 1e-15);
    }
    let right = profile.track(1).unwrap();
    assert!((right[1] - 0.001).abs() < 1e-15);
    assert!((right[4] + 0.006).abs() < 1e-15);
}

// Source: moved from the unit tests of hashi-core's road/measured.rs.
// Goal: a profile built from arrays equals the one read from its CSV (in m), field for field;
// arrays that a file could not hold (repeated or NaN positions, a short track, one position,
// no track) are refused by `MeasuredProfile::new`.
// Parameters: three positions, two tracks, max gap 1 m, elevations in m.
// Tolerance: exact (equality of the profiles, error variants).
#[test]
fn measured_a_profile_from_arrays_is_the_one_read_from_its_csv() {
    let text = "x_m, left, right\n0, 0, 1\n0.3, 3, 1\n1.0, 10, -6\n";
    let options = CsvProfileOptions { max_gap_m: 1.0, elevation_unit: ElevationUnit::Metre };
    let read = parse(text, &options).unwrap();
    let names = vec!["left".to_string(), "right".to_string()];
    let built =
        MeasuredProfile::new(vec![0.0, 0.3, 1.0], names.clone(), vec![vec![0.0, 3.0, 10.0], vec![1.0, 1.0, -6.0]])
            .unwrap();
    assert_eq!(built, read);
    let refused = |x: Vec<f64>, z: Vec<Vec<f64>>| MeasuredProfile::new(x, names.clone(), z).unwrap_err();
    let flat = || vec![vec![0.0; 3]; 2];
    assert!(matches!(refused(vec![0.0, 0.3, 0.3], flat()), RoadError::InvalidParameter { name: "positions_m", .. }));
    assert!(matches!(refused(vec![0.0, f64::NAN, 1.0], flat()), RoadError::InvalidParameter { .. }));
    assert!(matches!(
        refused(vec![0.0, 0.3, 1.0], vec![vec![0.0; 3], vec![0.0; 2]]),
        RoadError::InvalidParameter { name: "elevations_m", .. }
    ));
    assert!(matches!(refused(vec![0.0], vec![vec![0.0]; 2]), RoadError::TooFewSamples { .. }));
    assert!(MeasuredProfile::new(vec![0.0, 1.0], vec![], vec![]).is_err());
}

// Source: hashi-core's `MeasuredProfile::check_largest_gap` (arrays), which refuses what the
// reader refuses in a file.
// Goal: the same positions with the same largest gap pass or fail alike in a file and in
// arrays: a gap of exactly the limit passes, one above it names the line after the gap (file)
// and the sample after it (arrays).
// Parameters: positions 0, 0.5, 1.5, 3.0 m, limits 1.5 m and 1.0 m, one track in m.
// Tolerance: exact.
#[test]
fn measured_a_gap_in_a_file_is_refused_as_in_arrays() {
    let text = "x_m, z\n0, 0\n0.5, 0\n1.5, 0\n3.0, 0\n";
    let with_gap = |max_gap_m: f64| CsvProfileOptions { max_gap_m, elevation_unit: ElevationUnit::Metre };
    let read = parse(text, &with_gap(1.5)).unwrap();
    assert_eq!(read.check_largest_gap(1.5), Ok(()));
    assert_eq!(
        parse(text, &with_gap(1.0)).unwrap_err(),
        RoadProfileError::GapTooLarge { file: file(), line: 5, x_m: 3.0, gap_m: 1.5, max_gap_m: 1.0 }
    );
    assert_eq!(
        read.check_largest_gap(1.0),
        Err(RoadError::SampleGapTooLarge { index: 3, x_m: 3.0, gap_m: 1.5, max_gap_m: 1.0 })
    );
}
