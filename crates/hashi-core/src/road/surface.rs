//! The road surface seen by the wheels: roughness per track plus bumps, optionally smoothed by
//! the tyre footprint.

use super::bumps::Bump;
use super::error::{RoadError, RoadResult};
use super::footprint::TyreFootprint;
use super::profile::Profile;

/// The road surface: a sampled profile per wheel track (roughness, generated or measured) with
/// bumps added at the samples and then, optionally, the tyre-footprint moving average.
///
/// [`Surface::elevation`] and [`Surface::slope`] interpolate the combined samples linearly
/// (elevation in m, up positive; slope in m/m), so a step becomes a ramp over one spacing and
/// the slope is always finite and consistent with the elevation.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    combined: Profile,
}

impl Surface {
    /// Combines `roughness` with `bumps` (each validated; a bump on a missing track is an
    /// error) and applies `footprint` if given.
    pub fn new(roughness: Profile, bumps: &[Bump], footprint: Option<TyreFootprint>) -> RoadResult<Surface> {
        let track_count = roughness.track_count();
        for bump in bumps {
            bump.validate()?;
            if let super::bumps::BumpTracks::Only(track) = bump.tracks
                && track >= track_count
            {
                return Err(RoadError::TrackOutOfRange { track, track_count });
            }
        }
        let mut combined = roughness;
        let start = combined.start_x_m();
        let spacing = combined.spacing_m();
        for (track, samples) in combined.tracks_mut().iter_mut().enumerate() {
            for bump in bumps.iter().filter(|bump| bump.is_on_track(track)) {
                for (index, value) in samples.iter_mut().enumerate() {
                    *value += bump.elevation(start + index as f64 * spacing);
                }
            }
        }
        if let Some(footprint) = footprint {
            combined = footprint.smooth(&combined)?;
        }
        Ok(Surface { combined })
    }

    /// A surface that is only the given profile (no bumps, no smoothing).
    pub fn from_profile(profile: Profile) -> Surface {
        Surface { combined: profile }
    }

    /// The combined sampled profile (roughness + bumps, smoothed if asked), elevations in m.
    pub fn profile(&self) -> &Profile {
        &self.combined
    }

    /// Number of wheel tracks.
    pub fn track_count(&self) -> usize {
        self.combined.track_count()
    }

    /// Elevation (m, up positive) of track `track` at position x (m).
    pub fn elevation(&self, track: usize, x_m: f64) -> RoadResult<f64> {
        self.combined.elevation(track, x_m)
    }

    /// Slope dz/dx (m/m) of track `track` at position x (m).
    pub fn slope(&self, track: usize, x_m: f64) -> RoadResult<f64> {
        self.combined.slope(track, x_m)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::road::bumps::{BumpShape, BumpTracks};

    #[test]
    fn bumps_on_chosen_tracks() {
        let flat = Profile::flat(-5.0, 5.0, 0.01, 2).unwrap();
        let bumps = [
            Bump {
                start_x_m: 0.0,
                shape: BumpShape::HalfSine { height_m: -0.016, length_m: 0.78 },
                tracks: BumpTracks::Only(0),
            },
            Bump { start_x_m: 2.0, shape: BumpShape::Step { height_m: 0.01 }, tracks: BumpTracks::All },
        ];
        let surface = Surface::new(flat.clone(), &bumps, None).unwrap();
        assert!((surface.elevation(0, 0.39).unwrap() + 0.016).abs() < 1e-15);
        assert_eq!(surface.elevation(1, 0.39).unwrap(), 0.0);
        assert!((surface.elevation(1, 3.0).unwrap() - 0.01).abs() < 1e-15);
        // The step becomes a ramp over one spacing (slope 0.01 / 0.01 = 1) next to x = 2: on
        // one side or the other depending on the rounding of the sample position.
        let slopes = surface.slope(1, 1.995).unwrap() + surface.slope(1, 2.005).unwrap();
        assert!((slopes - 1.0).abs() < 1e-9);
        let bad = [Bump { start_x_m: 0.0, shape: BumpShape::Step { height_m: 0.01 }, tracks: BumpTracks::Only(2) }];
        assert!(matches!(Surface::new(flat, &bad, None), Err(RoadError::TrackOutOfRange { track: 2, .. })));
    }
}
