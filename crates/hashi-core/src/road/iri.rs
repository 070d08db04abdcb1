//! International Roughness Index (IRI) by the golden quarter car.
//!
//! The algorithm of ASTM E1926 and Sayers (1995), "On the calculation of International
//! Roughness Index from longitudinal road profile", Transportation Research Record 1501
//! (also World Bank Technical Paper 46, Sayers, Gillespie and Queiroz 1986):
//!
//! 1. Smooth the profile by a moving average of base b = 250 mm: with k = max(1, round(b / dx))
//!    the smoothed slope is u_i = (y_(i+k) - y_i) / (k dx).
//! 2. Run the golden quarter car (per unit sprung mass: k1 = 653 s^-2, k2 = 63.3 s^-2,
//!    c = 6.0 s^-1, mu = 0.15) at 80 km/h over the slope input, in the exact discrete form
//!    z_(i+1) = ST z_i + PR u_i with ST = exp(A dt) and PR = integral over [0, dt] of
//!    exp(A t) B dt (zero-order hold), dt = dx / V, states z = (sprung displacement, sprung
//!    velocity, unsprung displacement, unsprung velocity) in slope units.
//! 3. Start from z1 = z3 = (y(11 m) - y(0)) / 11 m, z2 = z4 = 0 (11 m initialisation).
//! 4. IRI = mean over the steps of |z1 - z3| (m/m), reported in m/km.

use nalgebra::{Matrix4, Matrix5, Vector4};

use super::error::{RoadError, RoadResult, require_positive};
use super::profile::Profile;

/// A quarter car per unit sprung mass (the IRI reference vehicle is [`QuarterCar::GOLDEN`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCar {
    /// Tyre stiffness / sprung mass, k1, 1/s^2.
    pub tyre_stiffness_per_sprung_mass: f64,
    /// Suspension stiffness / sprung mass, k2, 1/s^2.
    pub suspension_stiffness_per_sprung_mass: f64,
    /// Suspension damping / sprung mass, c, 1/s.
    pub suspension_damping_per_sprung_mass: f64,
    /// Unsprung mass / sprung mass, mu, dimensionless.
    pub unsprung_mass_ratio: f64,
}

impl QuarterCar {
    /// The golden car of the IRI: k1 = 653 s^-2, k2 = 63.3 s^-2, c = 6.0 s^-1, mu = 0.15.
    pub const GOLDEN: QuarterCar = QuarterCar {
        tyre_stiffness_per_sprung_mass: 653.0,
        suspension_stiffness_per_sprung_mass: 63.3,
        suspension_damping_per_sprung_mass: 6.0,
        unsprung_mass_ratio: 0.15,
    };

    /// Checks that all parameters are finite and positive.
    pub fn validate(&self) -> RoadResult<()> {
        require_positive("tyre_stiffness_per_sprung_mass", self.tyre_stiffness_per_sprung_mass)?;
        require_positive("suspension_stiffness_per_sprung_mass", self.suspension_stiffness_per_sprung_mass)?;
        require_positive("suspension_damping_per_sprung_mass", self.suspension_damping_per_sprung_mass)?;
        require_positive("unsprung_mass_ratio", self.unsprung_mass_ratio)?;
        Ok(())
    }

    /// The continuous state matrix A (1/s and 1/s^2 entries) and input vector B (1/s^2) for the
    /// states (z_s, z_s', z_u, z_u') and the road input.
    pub fn state_space(&self) -> (Matrix4<f64>, Vector4<f64>) {
        let k1 = self.tyre_stiffness_per_sprung_mass;
        let k2 = self.suspension_stiffness_per_sprung_mass;
        let c = self.suspension_damping_per_sprung_mass;
        let mu = self.unsprung_mass_ratio;
        let a = Matrix4::new(
            0.0,
            1.0,
            0.0,
            0.0,
            -k2,
            -c,
            k2,
            c,
            0.0,
            0.0,
            0.0,
            1.0,
            k2 / mu,
            c / mu,
            -(k1 + k2) / mu,
            -c / mu,
        );
        let b = Vector4::new(0.0, 0.0, 0.0, k1 / mu);
        (a, b)
    }
}

/// The exact discrete form of a quarter car for one profile step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateTransition {
    /// ST = exp(A dt), dimensionless 4 x 4 (row-major: `state_transition[row][column]`).
    pub state_transition: [[f64; 4]; 4],
    /// PR = integral over [0, dt] of exp(A t) B dt, the response to a unit input held over the
    /// step (zero-order hold).
    pub partial_response: [f64; 4],
}

/// ST and PR for a quarter car at `speed_m_per_s` (m/s, positive) and a profile step `step_m`
/// (m, positive), from the exponential of the augmented matrix [[A, B], [0, 0]] dt (nalgebra's Pade
/// scaling-and-squaring), which gives PR without inverting A.
pub fn state_transition_matrices(
    quarter_car: &QuarterCar,
    speed_m_per_s: f64,
    step_m: f64,
) -> RoadResult<StateTransition> {
    quarter_car.validate()?;
    require_positive("speed_m_per_s", speed_m_per_s)?;
    require_positive("step_m", step_m)?;
    let time_step_s = step_m / speed_m_per_s;
    let (a, b) = quarter_car.state_space();
    let mut augmented = Matrix5::<f64>::zeros();
    for row in 0..4 {
        for column in 0..4 {
            augmented[(row, column)] = a[(row, column)] * time_step_s;
        }
        augmented[(row, 4)] = b[row] * time_step_s;
    }
    if augmented.iter().any(|value| !value.is_finite()) || augmented.norm() > 1.0e6 {
        return Err(RoadError::InvalidParameter {
            name: "step_m",
            value: step_m,
            reason: "time step too long for this quarter car (|A dt| > 1e6)",
        });
    }
    let exponential = augmented.exp();
    let mut state_transition = [[0.0; 4]; 4];
    let mut partial_response = [0.0; 4];
    for row in 0..4 {
        for column in 0..4 {
            state_transition[row][column] = exponential[(row, column)];
        }
        partial_response[row] = exponential[(row, 4)];
    }
    Ok(StateTransition { state_transition, partial_response })
}

/// Options of the IRI computation (the defaults are the standard IRI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IriOptions {
    /// The reference vehicle (standard: [`QuarterCar::GOLDEN`]).
    pub quarter_car: QuarterCar,
    /// Simulated speed, m/s (standard: 80 km/h = 22.2 m/s).
    pub speed_m_per_s: f64,
    /// Base length of the moving average, m (standard: 0.25 m); the average spans
    /// k = max(1, round(base / dx)) samples.
    pub moving_average_base_m: f64,
    /// Length over which the initial slope is taken, m (standard: 11 m; the whole profile if
    /// shorter).
    pub initialisation_length_m: f64,
    /// Length of the segments for which the IRI is also reported, m (`None`: no segments).
    pub segment_length_m: Option<f64>,
}

impl Default for IriOptions {
    fn default() -> IriOptions {
        IriOptions {
            quarter_car: QuarterCar::GOLDEN,
            speed_m_per_s: 80.0 / 3.6,
            moving_average_base_m: 0.25,
            initialisation_length_m: 11.0,
            segment_length_m: None,
        }
    }
}

/// The IRI of one segment of a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IriSegment {
    /// Segment start, m.
    pub start_x_m: f64,
    /// Segment end, m (the last segment ends where the profile's steps end).
    pub end_x_m: f64,
    /// IRI over the segment, m/km (= mm/m).
    pub iri_m_per_km: f64,
}

/// The IRI of one track.
#[derive(Debug, Clone, PartialEq)]
pub struct IriResult {
    /// IRI over the whole profile, m/km (= mm/m).
    pub iri_m_per_km: f64,
    /// IRI per segment (empty when no segment length was asked for).
    pub segments: Vec<IriSegment>,
}

/// IRI of a profile track given as samples (m) at spacing `spacing_m` (m), the first sample at
/// `start_x_m` (m; used for the segment positions only).
pub fn international_roughness_index(
    samples: &[f64],
    spacing_m: f64,
    start_x_m: f64,
    options: &IriOptions,
) -> RoadResult<IriResult> {
    require_positive("spacing_m", spacing_m)?;
    require_positive("moving_average_base_m", options.moving_average_base_m)?;
    require_positive("initialisation_length_m", options.initialisation_length_m)?;
    if let Some(length) = options.segment_length_m {
        require_positive("segment_length_m", length)?;
    }
    if !start_x_m.is_finite() {
        return Err(RoadError::InvalidParameter { name: "start_x_m", value: start_x_m, reason: "must be finite" });
    }
    if let Some(index) = samples.iter().position(|value| !value.is_finite()) {
        return Err(RoadError::NonFiniteSample { track: 0, index });
    }
    let base_samples = ((options.moving_average_base_m / spacing_m).round() as usize).max(1);
    if samples.len() < base_samples + 2 {
        return Err(RoadError::TooFewSamples {
            what: "IRI (moving-average base plus one step)",
            samples: samples.len(),
            required: base_samples + 2,
        });
    }
    let transition = state_transition_matrices(&options.quarter_car, options.speed_m_per_s, spacing_m)?;
    let st = transition.state_transition;
    let pr = transition.partial_response;

    // Initial state: slope over the initialisation length.
    let initial_index = ((options.initialisation_length_m / spacing_m).round() as usize).clamp(1, samples.len() - 1);
    let initial_slope = (samples[initial_index] - samples[0]) / (initial_index as f64 * spacing_m);
    let mut state = [initial_slope, 0.0, initial_slope, 0.0];

    let steps = samples.len() - base_samples;
    let smoothing_length = base_samples as f64 * spacing_m;
    let segment_length = options.segment_length_m;
    let mut segments: Vec<IriSegment> = Vec::new();
    let mut segment_sum = 0.0;
    let mut segment_steps = 0usize;
    let mut segment_index = 0usize;
    let mut total = 0.0;
    for i in 0..steps {
        let input = (samples[i + base_samples] - samples[i]) / smoothing_length;
        let mut next = [0.0; 4];
        for row in 0..4 {
            next[row] = st[row][0] * state[0]
                + st[row][1] * state[1]
                + st[row][2] * state[2]
                + st[row][3] * state[3]
                + pr[row] * input;
        }
        state = next;
        let rectified = (state[0] - state[2]).abs();
        total += rectified;
        if let Some(length) = segment_length {
            // The step from sample i to i + 1 belongs to the segment holding its midpoint.
            let midpoint = (i as f64 + 0.5) * spacing_m;
            let index = (midpoint / length).floor() as usize;
            if index != segment_index && segment_steps > 0 {
                segments.push(IriSegment {
                    start_x_m: start_x_m + segment_index as f64 * length,
                    end_x_m: start_x_m + (segment_index + 1) as f64 * length,
                    iri_m_per_km: 1000.0 * segment_sum / segment_steps as f64,
                });
                segment_sum = 0.0;
                segment_steps = 0;
            }
            segment_index = index;
            segment_sum += rectified;
            segment_steps += 1;
        }
    }
    if let Some(length) = segment_length
        && segment_steps > 0
    {
        segments.push(IriSegment {
            start_x_m: start_x_m + segment_index as f64 * length,
            end_x_m: (start_x_m + (segment_index + 1) as f64 * length).min(start_x_m + steps as f64 * spacing_m),
            iri_m_per_km: 1000.0 * segment_sum / segment_steps as f64,
        });
    }
    Ok(IriResult { iri_m_per_km: 1000.0 * total / steps as f64, segments })
}

/// IRI of every track of a profile (same order as the tracks).
pub fn iri_per_track(profile: &Profile, options: &IriOptions) -> RoadResult<Vec<IriResult>> {
    profile
        .tracks()
        .iter()
        .map(|track| international_roughness_index(track, profile.spacing_m(), profile.start_x_m(), options))
        .collect()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn flat_and_straight_profiles_give_zero() {
        let flat = vec![0.0; 1000];
        let result = international_roughness_index(&flat, 0.25, 0.0, &IriOptions::default());
        assert_eq!(result.unwrap().iri_m_per_km, 0.0);
        // A constant grade: the 11 m initialisation puts the car in its steady state.
        let grade: Vec<f64> = (0..1000).map(|i| 0.02 * 0.25 * i as f64).collect();
        let result = international_roughness_index(&grade, 0.25, 0.0, &IriOptions::default()).unwrap();
        assert!(result.iri_m_per_km.abs() < 1e-12);
        assert!(international_roughness_index(&flat[..2], 0.25, 0.0, &IriOptions::default()).is_err());
    }
}
