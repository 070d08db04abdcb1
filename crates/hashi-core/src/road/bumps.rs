//! Bumps, joints and faulting: local shapes added to the roughness of chosen tracks.
//!
//! Every shape starts at the bump's `start_x_m` (m) and is given by its offset s = x - start
//! (m). Heights are plain `f64` in m, up positive (a negative height is a dip), so that they
//! can be drawn at random per sample.

use super::error::{RoadError, RoadResult, require_finite, require_positive};

/// The shape of a bump as a function of the offset s (m) from its start.
#[derive(Debug, Clone, PartialEq)]
pub enum BumpShape {
    /// height * sin(pi s / length) for 0 <= s <= length, 0 elsewhere (e.g. the source's
    /// chapter 5 joint, 16 mm x 780 mm).
    HalfSine {
        /// Peak height, m (negative: a dip).
        height_m: f64,
        /// Length along the road, m (> 0).
        length_m: f64,
    },
    /// height for 0 <= s < length, 0 elsewhere (e.g. the source's chapter 6 bump, 20 mm x 300 mm).
    Rectangular {
        /// Height, m.
        height_m: f64,
        /// Length along the road, m (> 0).
        length_m: f64,
    },
    /// Faulting: 0 for s < 0, height for s >= 0 (a permanent change of level).
    Step {
        /// Change of level, m.
        height_m: f64,
    },
    /// A ramp to a new level: 0 for s < 0, height * s / length for 0 <= s <= length, height
    /// beyond.
    Ramp {
        /// Change of level, m.
        height_m: f64,
        /// Length of the ramp, m (> 0).
        length_m: f64,
    },
    /// A user-given shape: points (offset s in m, elevation in m) with strictly increasing s,
    /// linearly interpolated, 0 before the first and after the last point (give end points at
    /// elevation 0 for a shape without jumps).
    Table {
        /// The points (offset m, elevation m); at least 2.
        points: Vec<(f64, f64)>,
    },
}

impl BumpShape {
    /// Checks the parameters (finite heights, positive lengths, a valid table).
    pub fn validate(&self) -> RoadResult<()> {
        match self {
            BumpShape::HalfSine { height_m, length_m }
            | BumpShape::Rectangular { height_m, length_m }
            | BumpShape::Ramp { height_m, length_m } => {
                require_finite("height_m", *height_m)?;
                require_positive("length_m", *length_m)?;
            }
            BumpShape::Step { height_m } => {
                require_finite("height_m", *height_m)?;
            }
            BumpShape::Table { points } => {
                if points.len() < 2 {
                    return Err(RoadError::InvalidShapeTable {
                        index: points.len(),
                        reason: "at least 2 points are needed",
                    });
                }
                for (index, &(offset, elevation)) in points.iter().enumerate() {
                    if !(offset.is_finite() && elevation.is_finite()) {
                        return Err(RoadError::InvalidShapeTable {
                            index,
                            reason: "offset and elevation must be finite",
                        });
                    }
                    if index > 0 && offset <= points[index - 1].0 {
                        return Err(RoadError::InvalidShapeTable { index, reason: "offsets must strictly increase" });
                    }
                }
            }
        }
        Ok(())
    }

    /// Elevation (m) at offset s = x - start (m).
    pub fn elevation_at_offset(&self, offset_m: f64) -> f64 {
        let s = offset_m;
        match self {
            BumpShape::HalfSine { height_m, length_m } => {
                if (0.0..=*length_m).contains(&s) {
                    height_m * (std::f64::consts::PI * s / length_m).sin()
                } else {
                    0.0
                }
            }
            BumpShape::Rectangular { height_m, length_m } => {
                if s >= 0.0 && s < *length_m {
                    *height_m
                } else {
                    0.0
                }
            }
            BumpShape::Step { height_m } => {
                if s >= 0.0 {
                    *height_m
                } else {
                    0.0
                }
            }
            BumpShape::Ramp { height_m, length_m } => {
                if s < 0.0 {
                    0.0
                } else if s <= *length_m {
                    height_m * s / length_m
                } else {
                    *height_m
                }
            }
            BumpShape::Table { points } => table_value(points, s),
        }
    }
}

/// Linear interpolation in a table, 0 outside.
fn table_value(points: &[(f64, f64)], s: f64) -> f64 {
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return 0.0;
    };
    if s < first.0 || s > last.0 {
        return 0.0;
    }
    let index = points.partition_point(|point| point.0 <= s);
    if index == 0 {
        return first.1;
    }
    if index >= points.len() {
        return last.1;
    }
    let (x0, z0) = points[index - 1];
    let (x1, z1) = points[index];
    z0 + (z1 - z0) * (s - x0) / (x1 - x0)
}

/// Which tracks a bump is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BumpTracks {
    /// Every track.
    All,
    /// One track (0-based index; for generated roughness 0 = left, 1 = right).
    Only(usize),
}

/// A bump of a given shape starting at a position (m) on some tracks.
#[derive(Debug, Clone, PartialEq)]
pub struct Bump {
    /// Position where the shape starts (offset 0), m.
    pub start_x_m: f64,
    /// The shape.
    pub shape: BumpShape,
    /// The tracks it is on.
    pub tracks: BumpTracks,
}

impl Bump {
    /// Checks the position and the shape.
    pub fn validate(&self) -> RoadResult<()> {
        require_finite("start_x_m", self.start_x_m)?;
        self.shape.validate()
    }

    /// Whether the bump is on track `track` (0-based).
    pub fn is_on_track(&self, track: usize) -> bool {
        match self.tracks {
            BumpTracks::All => true,
            BumpTracks::Only(only) => only == track,
        }
    }

    /// Elevation (m) of the bump at position x (m), whatever the track.
    pub fn elevation(&self, x_m: f64) -> f64 {
        self.shape.elevation_at_offset(x_m - self.start_x_m)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn shapes() {
        let half = BumpShape::HalfSine { height_m: 0.016, length_m: 0.78 };
        assert!((half.elevation_at_offset(0.39) - 0.016).abs() < 1e-15);
        assert_eq!(half.elevation_at_offset(-0.01), 0.0);
        let ramp = BumpShape::Ramp { height_m: 0.01, length_m: 0.5 };
        assert!((ramp.elevation_at_offset(0.25) - 0.005).abs() < 1e-15);
        assert_eq!(ramp.elevation_at_offset(2.0), 0.01);
        let table = BumpShape::Table { points: vec![(0.0, 0.0), (0.1, 0.02), (0.3, 0.0)] };
        table.validate().unwrap();
        assert!((table.elevation_at_offset(0.2) - 0.01).abs() < 1e-15);
        assert_eq!(table.elevation_at_offset(0.31), 0.0);
        let bad = BumpShape::Table { points: vec![(0.0, 0.0), (0.0, 0.02)] };
        assert!(matches!(bad.validate(), Err(RoadError::InvalidShapeTable { index: 1, .. })));
    }
}
