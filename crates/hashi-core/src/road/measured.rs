//! Measured profiles: positions and elevations as measured (possibly non-uniform), checked, and
//! resampled to a uniform spacing. No text parsing here: profile files (CSV) are read by
//! `hashi_input::road_profile_file` into a [`MeasuredProfile`] (through [`MeasuredProfile::new`]).

use super::error::{RoadError, RoadResult, require_finite, require_positive};
use super::profile::{Profile, sample_count_covering};

/// A measured profile: strictly increasing positions (m), possibly non-uniform, and one
/// elevation per track and position (m, up positive).
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    positions_m: Vec<f64>,
    track_names: Vec<String>,
    elevations_m: Vec<Vec<f64>>,
}

impl MeasuredProfile {
    /// A measured profile from its positions (m, finite, strictly increasing, at least 2), one
    /// name per track and each track's elevations (m, finite, one per position); the values are
    /// kept as given. No largest gap is checked here (the positions are interpolated linearly
    /// however far apart): see [`MeasuredProfile::check_largest_gap`].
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
    /// the reader of profile files does for a file (`hashi_input::road_profile_file`, its
    /// `max_gap_m` option): over a longer gap the linear interpolation invents a straight road.
    /// The error names the sample (0-based) after the gap.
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

    /// Track names (a file's header names).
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
            return Err(RoadError::TooFewSamples { what: "measured profile", samples: 0, required: 2 });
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// Resampling is linear interpolation between the positions: the left track (0, 3, 10 mm
    /// at 0, 0.3, 1.0 m, slope 10 mm/m) gives 2.5 mm per 0.25 m; the right one 1 mm at 0.25 m
    /// and -6 mm at 1.0 m. (The same profile read from a file is tested in hashi-input's
    /// `tests/road_profile_file.rs`.) Tolerance 1e-15 m: a few ulps of 1e-2 m.
    #[test]
    fn resampling_is_linear() {
        let names = vec!["left".to_string(), "right".to_string()];
        let measured =
            MeasuredProfile::new(vec![0.0, 0.3, 1.0], names, vec![vec![0.0, 0.003, 0.01], vec![0.001, 0.001, -0.006]])
                .unwrap();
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

    /// The largest-gap check of arrays (the file reader's is checked against it in hashi-input's
    /// `tests/road_profile_file.rs`): a gap of exactly the limit passes, one above it names the
    /// sample after it, and a limit that is not positive is refused.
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
