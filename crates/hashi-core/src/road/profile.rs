//! Uniformly sampled multi-track elevation profiles with linear interpolation.

use super::error::{RoadError, RoadResult, require_finite, require_positive};

/// Tolerance on positions at the ends of a profile, as a fraction of the spacing.
const END_TOLERANCE_FRACTION: f64 = 1e-9;

/// Elevations (m, up positive) of one or more wheel tracks, sampled at the same uniformly spaced
/// positions x_i = start_x_m + i * spacing_m (m) along the road.
///
/// Between samples the profile is the linear interpolant, so [`Profile::slope`] is the exact
/// derivative of [`Profile::elevation`] (piecewise constant).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    start_x_m: f64,
    spacing_m: f64,
    track_names: Vec<String>,
    elevations_m: Vec<Vec<f64>>,
}

impl Profile {
    /// A profile from its first position (m), spacing (m, > 0), one name per track and the
    /// elevations of each track (m). Every track needs the same number (at least 2) of finite
    /// samples.
    pub fn new(
        start_x_m: f64,
        spacing_m: f64,
        track_names: Vec<String>,
        elevations_m: Vec<Vec<f64>>,
    ) -> RoadResult<Profile> {
        require_finite("start_x_m", start_x_m)?;
        require_positive("spacing_m", spacing_m)?;
        if track_names.len() != elevations_m.len() {
            return Err(RoadError::InvalidParameter {
                name: "track_names",
                value: track_names.len() as f64,
                reason: "need one name per track",
            });
        }
        let Some(first) = elevations_m.first() else {
            return Err(RoadError::TooFewSamples { what: "profile tracks", samples: 0, required: 1 });
        };
        let expected = first.len();
        if expected < 2 {
            return Err(RoadError::TooFewSamples { what: "profile", samples: expected, required: 2 });
        }
        for (track, samples) in elevations_m.iter().enumerate() {
            if samples.len() != expected {
                return Err(RoadError::TrackLengthMismatch { track, samples: samples.len(), expected });
            }
            if let Some(index) = samples.iter().position(|value| !value.is_finite()) {
                return Err(RoadError::NonFiniteSample { track, index });
            }
        }
        Ok(Profile { start_x_m, spacing_m, track_names, elevations_m })
    }

    /// A flat (zero) profile covering [start_x_m, end_x_m] (m) at `spacing_m` (m), with tracks
    /// named `track 0`, `track 1`, ... The last sample is at or just beyond `end_x_m`.
    pub fn flat(start_x_m: f64, end_x_m: f64, spacing_m: f64, track_count: usize) -> RoadResult<Profile> {
        let samples = sample_count_covering(start_x_m, end_x_m, spacing_m)?;
        Profile::new(
            start_x_m,
            spacing_m,
            (0..track_count).map(|i| format!("track {i}")).collect(),
            vec![vec![0.0; samples]; track_count],
        )
    }

    /// Position of the first sample, m.
    pub fn start_x_m(&self) -> f64 {
        self.start_x_m
    }

    /// Position of the last sample, m.
    pub fn end_x_m(&self) -> f64 {
        self.x_m(self.sample_count() - 1)
    }

    /// Sample spacing, m.
    pub fn spacing_m(&self) -> f64 {
        self.spacing_m
    }

    /// Number of samples per track.
    pub fn sample_count(&self) -> usize {
        self.elevations_m.first().map_or(0, Vec::len)
    }

    /// Number of tracks.
    pub fn track_count(&self) -> usize {
        self.elevations_m.len()
    }

    /// Names of the tracks (e.g. `left`, `right`, or the CSV header's names).
    pub fn track_names(&self) -> &[String] {
        &self.track_names
    }

    /// Position of sample `index`, m (not range-checked: any index gives start + index * spacing).
    pub fn x_m(&self, index: usize) -> f64 {
        self.start_x_m + index as f64 * self.spacing_m
    }

    /// The elevations of track `track`, m.
    pub fn track(&self, track: usize) -> RoadResult<&[f64]> {
        self.elevations_m
            .get(track)
            .map(Vec::as_slice)
            .ok_or(RoadError::TrackOutOfRange { track, track_count: self.track_count() })
    }

    /// All tracks' elevations, m (outer index: track).
    pub fn tracks(&self) -> &[Vec<f64>] {
        &self.elevations_m
    }

    pub(crate) fn tracks_mut(&mut self) -> &mut [Vec<f64>] {
        &mut self.elevations_m
    }

    /// Locates x (m): the segment index i (samples i and i + 1) and the fraction t in [0, 1].
    fn locate(&self, x_m: f64) -> RoadResult<(usize, f64)> {
        let tolerance = END_TOLERANCE_FRACTION * self.spacing_m;
        let end = self.end_x_m();
        if !(x_m >= self.start_x_m - tolerance && x_m <= end + tolerance) {
            return Err(RoadError::OutsideProfile { x_m, start_x_m: self.start_x_m, end_x_m: end });
        }
        let last_segment = self.sample_count() - 2;
        let position = ((x_m - self.start_x_m) / self.spacing_m).max(0.0);
        let index = (position.floor() as usize).min(last_segment);
        let fraction = (position - index as f64).clamp(0.0, 1.0);
        Ok((index, fraction))
    }

    /// Elevation of track `track` at x (m), m: linear interpolation between samples.
    pub fn elevation(&self, track: usize, x_m: f64) -> RoadResult<f64> {
        let samples = self.track(track)?;
        let (index, fraction) = self.locate(x_m)?;
        Ok(samples[index] + fraction * (samples[index + 1] - samples[index]))
    }

    /// Slope dz/dx (m/m) of track `track` at x (m): the slope of the sampled segment that
    /// contains x (at a sample, the segment to its right; at the last sample, the last segment).
    pub fn slope(&self, track: usize, x_m: f64) -> RoadResult<f64> {
        let samples = self.track(track)?;
        let (index, _) = self.locate(x_m)?;
        Ok((samples[index + 1] - samples[index]) / self.spacing_m)
    }

    /// The part of the profile with samples in [from_x_m, to_x_m] (m), e.g. the bridge only.
    pub fn section(&self, from_x_m: f64, to_x_m: f64) -> RoadResult<Profile> {
        require_finite("from_x_m", from_x_m)?;
        require_finite("to_x_m", to_x_m)?;
        let tolerance = END_TOLERANCE_FRACTION * self.spacing_m;
        let first = ((from_x_m - self.start_x_m - tolerance) / self.spacing_m).ceil().max(0.0) as usize;
        let last_position = (to_x_m - self.start_x_m + tolerance) / self.spacing_m;
        if last_position < 0.0 {
            return Err(RoadError::OutsideProfile { x_m: to_x_m, start_x_m: self.start_x_m, end_x_m: self.end_x_m() });
        }
        let last = (last_position.floor() as usize).min(self.sample_count() - 1);
        if last < first + 1 {
            return Err(RoadError::TooFewSamples {
                what: "profile section",
                samples: (last + 1).saturating_sub(first),
                required: 2,
            });
        }
        Profile::new(
            self.x_m(first),
            self.spacing_m,
            self.track_names.clone(),
            self.elevations_m.iter().map(|track| track[first..=last].to_vec()).collect(),
        )
    }
}

/// Number of samples at `spacing_m` needed to cover [start, end] (m): the last sample is at or
/// beyond `end` (within 1e-9 of a spacing).
pub(crate) fn sample_count_covering(start_x_m: f64, end_x_m: f64, spacing_m: f64) -> RoadResult<usize> {
    require_finite("start_x_m", start_x_m)?;
    require_finite("end_x_m", end_x_m)?;
    require_positive("spacing_m", spacing_m)?;
    if end_x_m <= start_x_m {
        return Err(RoadError::InvalidParameter {
            name: "end_x_m",
            value: end_x_m,
            reason: "must be greater than the start position",
        });
    }
    let intervals = ((end_x_m - start_x_m) / spacing_m - END_TOLERANCE_FRACTION).ceil();
    if intervals > 1.0e9 {
        return Err(RoadError::InvalidParameter {
            name: "spacing_m",
            value: spacing_m,
            reason: "gives more than 1e9 samples",
        });
    }
    Ok(intervals.max(1.0) as usize + 1)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn interpolation_and_slope() {
        let profile = Profile::new(-1.0, 0.5, vec!["a".into()], vec![vec![0.0, 1.0, 1.0, -1.0]]).unwrap();
        assert_eq!(profile.end_x_m(), 0.5);
        assert!((profile.elevation(0, -0.75).unwrap() - 0.5).abs() < 1e-15);
        assert!((profile.slope(0, -0.75).unwrap() - 2.0).abs() < 1e-15);
        assert!((profile.slope(0, 0.5).unwrap() + 4.0).abs() < 1e-15);
        assert!((profile.elevation(0, 0.5).unwrap() + 1.0).abs() < 1e-15);
        assert!(matches!(profile.elevation(0, 0.6), Err(RoadError::OutsideProfile { .. })));
        assert!(matches!(profile.elevation(1, 0.0), Err(RoadError::TrackOutOfRange { .. })));
        let section = profile.section(-0.5, 0.5).unwrap();
        assert_eq!(section.track(0).unwrap(), &[1.0, 1.0, -1.0]);
        assert_eq!(sample_count_covering(0.0, 1.0, 0.1).unwrap(), 11);
        assert_eq!(sample_count_covering(0.0, 1.05, 0.1).unwrap(), 12);
    }
}
