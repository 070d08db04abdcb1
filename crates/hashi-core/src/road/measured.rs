//! Measured profiles: parsing CSV text and resampling to a uniform spacing.
//!
//! Format: a header line `x_m, <track name>, <track name>, ...` then one line per position with
//! x (m, strictly increasing) and one elevation per track. Fields are separated by commas and
//! trimmed; blank lines and lines starting with `#` are skipped. Line and column numbers in
//! errors are 1-based and count every line of the text.

use super::error::{RoadError, RoadResult, require_finite, require_positive};
use super::profile::{Profile, sample_count_covering};

/// The unit of the elevation columns of a CSV profile (x is always in m).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElevationUnit {
    /// Elevations in m.
    Metre,
    /// Elevations in mm (converted to m on reading).
    Millimetre,
}

impl ElevationUnit {
    fn to_metres(self) -> f64 {
        match self {
            ElevationUnit::Metre => 1.0,
            ElevationUnit::Millimetre => 1.0e-3,
        }
    }
}

/// Options for reading a CSV profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CsvProfileOptions {
    /// Largest allowed gap between consecutive positions, m (> 0); a larger gap is an error
    /// naming its line.
    pub max_gap_m: f64,
    /// Unit of the elevation columns.
    pub elevation_unit: ElevationUnit,
}

/// A measured profile as read: strictly increasing positions (m), possibly non-uniform, and one
/// elevation per track and position (m).
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    positions_m: Vec<f64>,
    track_names: Vec<String>,
    elevations_m: Vec<Vec<f64>>,
}

impl MeasuredProfile {
    /// A measured profile from its positions (m, finite, strictly increasing, at least 2), one
    /// name per track and each track's elevations (m, finite, one per position), as arrays
    /// rather than a file (no largest gap: the positions are interpolated linearly however far
    /// apart).
    pub fn new(
        positions_m: Vec<f64>,
        track_names: Vec<String>,
        elevations_m: Vec<Vec<f64>>,
    ) -> RoadResult<MeasuredProfile> {
        let invalid =
            |name: &'static str, value: f64, reason: &'static str| RoadError::InvalidParameter { name, value, reason };
        if positions_m.len() < 2 {
            return Err(RoadError::TooFewSamples { what: "measured profile", samples: positions_m.len(), required: 2 });
        }
        if track_names.is_empty() || track_names.len() != elevations_m.len() {
            return Err(invalid("track_names", track_names.len() as f64, "need one name per track, at least one"));
        }
        for (index, x) in positions_m.iter().enumerate() {
            require_finite("positions_m", *x)?;
            if index > 0 && *x <= positions_m[index - 1] {
                return Err(invalid("positions_m", *x, "must be strictly increasing"));
            }
        }
        for track in &elevations_m {
            if track.len() != positions_m.len() {
                return Err(invalid("elevations_m", track.len() as f64, "need one elevation per position"));
            }
            for z in track {
                require_finite("elevations_m", *z)?;
            }
        }
        Ok(MeasuredProfile { positions_m, track_names, elevations_m })
    }

    /// Checks that no two consecutive positions are more than `max_gap_m` (m, > 0) apart, as
    /// the CSV reader does for a file ([`CsvProfileOptions::max_gap_m`]): over a longer gap the
    /// linear interpolation invents a straight road. The error names the sample after the gap.
    pub fn check_largest_gap(&self, max_gap_m: f64) -> RoadResult<()> {
        require_positive("max_gap_m", max_gap_m)?;
        for (index, pair) in self.positions_m.windows(2).enumerate() {
            let gap_m = pair[1] - pair[0];
            if gap_m > max_gap_m {
                return Err(RoadError::SampleGapTooLarge { index: index + 1, x_m: pair[1], gap_m, max_gap_m });
            }
        }
        Ok(())
    }

    /// Positions x, m.
    pub fn positions_m(&self) -> &[f64] {
        &self.positions_m
    }

    /// Track names from the header.
    pub fn track_names(&self) -> &[String] {
        &self.track_names
    }

    /// Elevations of track `track` (0-based, header order), m.
    pub fn track(&self, track: usize) -> RoadResult<&[f64]> {
        self.elevations_m
            .get(track)
            .map(Vec::as_slice)
            .ok_or(RoadError::TrackOutOfRange { track, track_count: self.elevations_m.len() })
    }

    /// Resamples every track to a uniform spacing (m, > 0) by linear interpolation, from the
    /// first position to the last position (the last sample at or before it).
    pub fn resample(&self, spacing_m: f64) -> RoadResult<Profile> {
        require_positive("spacing_m", spacing_m)?;
        let (Some(&first), Some(&last)) = (self.positions_m.first(), self.positions_m.last()) else {
            return Err(RoadError::NotEnoughData { data_lines: 0 });
        };
        // Samples covering [first, last], minus the last one if it overshoots.
        let mut count = sample_count_covering(first, last, spacing_m)?;
        if first + (count - 1) as f64 * spacing_m > last + 1e-9 * spacing_m {
            count -= 1;
        }
        if count < 2 {
            return Err(RoadError::TooFewSamples {
                what: "resampled profile (spacing longer than the profile)",
                samples: count,
                required: 2,
            });
        }
        let mut tracks = vec![Vec::with_capacity(count); self.elevations_m.len()];
        let mut segment = 0;
        for i in 0..count {
            let x = (first + i as f64 * spacing_m).min(last);
            while segment + 2 < self.positions_m.len() && self.positions_m[segment + 1] < x {
                segment += 1;
            }
            let x0 = self.positions_m[segment];
            let x1 = self.positions_m[segment + 1];
            let t = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
            for (output, input) in tracks.iter_mut().zip(&self.elevations_m) {
                output.push(input[segment] + t * (input[segment + 1] - input[segment]));
            }
        }
        Profile::new(first, spacing_m, self.track_names.clone(), tracks)
    }
}

/// Parses a measured profile from CSV text (see the module documentation for the format).
///
/// Errors name the line (and column): [`RoadError::MissingHeader`],
/// [`RoadError::InvalidHeader`], [`RoadError::WrongFieldCount`], [`RoadError::InvalidNumber`],
/// [`RoadError::NonFiniteValue`], [`RoadError::NonMonotonicX`], [`RoadError::GapTooLarge`],
/// [`RoadError::NotEnoughData`].
pub fn parse_profile_csv(text: &str, options: &CsvProfileOptions) -> RoadResult<MeasuredProfile> {
    require_positive("max_gap_m", options.max_gap_m)?;
    let scale = options.elevation_unit.to_metres();
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(index, line)| (index + 1, line.trim()))
        .filter(|(_, line)| !line.is_empty() && !line.starts_with('#'));

    let Some((header_line, header)) = lines.next() else {
        return Err(RoadError::MissingHeader);
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if !names.first().is_some_and(|first| first.eq_ignore_ascii_case("x_m")) {
        return Err(RoadError::InvalidHeader {
            line: header_line,
            reason: format!("first column must be `x_m`, found `{}`", names.first().copied().unwrap_or_default()),
        });
    }
    if names.len() < 2 {
        return Err(RoadError::InvalidHeader { line: header_line, reason: "no track columns after `x_m`".to_string() });
    }
    for (index, name) in names.iter().enumerate().skip(1) {
        if name.is_empty() {
            return Err(RoadError::InvalidHeader {
                line: header_line,
                reason: format!("column {} has an empty name", index + 1),
            });
        }
        if names[1..index].contains(name) {
            return Err(RoadError::InvalidHeader {
                line: header_line,
                reason: format!("track name `{name}` appears twice"),
            });
        }
    }
    let track_count = names.len() - 1;
    let mut positions_m: Vec<f64> = Vec::new();
    let mut elevations_m = vec![Vec::new(); track_count];

    for (line, content) in lines {
        let fields: Vec<&str> = content.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(RoadError::WrongFieldCount { line, expected: names.len(), found: fields.len() });
        }
        let mut values = Vec::with_capacity(fields.len());
        for (index, field) in fields.iter().enumerate() {
            let value: f64 = field.parse().map_err(|_| RoadError::InvalidNumber {
                line,
                column: index + 1,
                text: (*field).to_string(),
            })?;
            if !value.is_finite() {
                return Err(RoadError::NonFiniteValue { line, column: index + 1, text: (*field).to_string() });
            }
            values.push(value);
        }
        let x_m = values[0];
        if let Some(&previous_x_m) = positions_m.last() {
            if x_m <= previous_x_m {
                return Err(RoadError::NonMonotonicX { line, x_m, previous_x_m });
            }
            let gap_m = x_m - previous_x_m;
            if gap_m > options.max_gap_m {
                return Err(RoadError::GapTooLarge { line, x_m, gap_m, max_gap_m: options.max_gap_m });
            }
        }
        positions_m.push(x_m);
        for (track, value) in elevations_m.iter_mut().zip(&values[1..]) {
            track.push(value * scale);
        }
    }
    if positions_m.len() < 2 {
        return Err(RoadError::NotEnoughData { data_lines: positions_m.len() });
    }
    Ok(MeasuredProfile {
        positions_m,
        track_names: names[1..].iter().map(|name| name.to_string()).collect(),
        elevations_m,
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn resampling_is_linear() {
        let text = "x_m, left, right\n0, 0, 1\n0.3, 3, 1\n1.0, 10, -6\n";
        let options = CsvProfileOptions { max_gap_m: 1.0, elevation_unit: ElevationUnit::Millimetre };
        let measured = parse_profile_csv(text, &options).unwrap();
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

    #[test]
    fn a_profile_from_arrays_is_the_one_read_from_its_csv() {
        let text = "x_m, left, right\n0, 0, 1\n0.3, 3, 1\n1.0, 10, -6\n";
        let options = CsvProfileOptions { max_gap_m: 1.0, elevation_unit: ElevationUnit::Metre };
        let read = parse_profile_csv(text, &options).unwrap();
        let names = vec!["left".to_string(), "right".to_string()];
        let built =
            MeasuredProfile::new(vec![0.0, 0.3, 1.0], names.clone(), vec![vec![0.0, 3.0, 10.0], vec![1.0, 1.0, -6.0]])
                .unwrap();
        assert_eq!(built, read);
        let refused = |x: Vec<f64>, z: Vec<Vec<f64>>| MeasuredProfile::new(x, names.clone(), z).unwrap_err();
        let flat = || vec![vec![0.0; 3]; 2];
        assert!(matches!(
            refused(vec![0.0, 0.3, 0.3], flat()),
            RoadError::InvalidParameter { name: "positions_m", .. }
        ));
        assert!(matches!(refused(vec![0.0, f64::NAN, 1.0], flat()), RoadError::InvalidParameter { .. }));
        assert!(matches!(
            refused(vec![0.0, 0.3, 1.0], vec![vec![0.0; 3], vec![0.0; 2]]),
            RoadError::InvalidParameter { name: "elevations_m", .. }
        ));
        assert!(matches!(refused(vec![0.0], vec![vec![0.0]; 2]), RoadError::TooFewSamples { .. }));
        assert!(MeasuredProfile::new(vec![0.0, 1.0], vec![], vec![]).is_err());
    }

    /// The largest-gap check of arrays is the CSV reader's: a gap of exactly the limit passes,
    /// one above it names the sample after it, and a limit that is not positive is refused.
    #[test]
    fn a_gap_in_arrays_is_refused_as_in_a_file() {
        let profile =
            MeasuredProfile::new(vec![0.0, 0.5, 1.5, 3.0], vec!["z".to_string()], vec![vec![0.0; 4]]).unwrap();
        assert_eq!(profile.check_largest_gap(1.5), Ok(()));
        assert_eq!(
            profile.check_largest_gap(1.0),
            Err(RoadError::SampleGapTooLarge { index: 3, x_m: 3.0, gap_m: 1.5, max_gap_m: 1.0 })
        );
        assert!(matches!(profile.check_largest_gap(0.0), Err(RoadError::InvalidParameter { name: "max_gap_m", .. })));
    }
}
