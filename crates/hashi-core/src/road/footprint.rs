//! Tyre footprint smoothing: a moving average of the profile over the tyre's contact length.

use super::error::{RoadResult, require_positive};
use super::profile::Profile;

/// A tyre footprint that smooths the road under it: the elevation felt by the tyre at x is the
/// mean of the profile over [x - L/2, x + L/2], L the contact length (m).
///
/// The average is exact for the linearly interpolated profile (any L, not only multiples of
/// the spacing); near the ends the window is cut to the profile. Its frequency response is
/// sin(pi n L) / (pi n L) (n in cycles/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreFootprint {
    /// Contact length L along the road, m (> 0).
    pub contact_length_m: f64,
}

impl TyreFootprint {
    /// Applies the moving average to every track of `profile`.
    pub fn smooth(&self, profile: &Profile) -> RoadResult<Profile> {
        let mut smoothed = profile.clone();
        for track in smoothed.tracks_mut() {
            *track = moving_average(track, profile.spacing_m(), self.contact_length_m)?;
        }
        Ok(smoothed)
    }
}

/// Centred moving average over `window_m` (m, > 0) of the linear interpolant of `samples`
/// (uniform spacing `spacing_m`, m); same length as the input, window cut at the ends.
pub fn moving_average(samples: &[f64], spacing_m: f64, window_m: f64) -> RoadResult<Vec<f64>> {
    require_positive("spacing_m", spacing_m)?;
    require_positive("window_m", window_m)?;
    let count = samples.len();
    if count < 2 {
        return Ok(samples.to_vec());
    }
    // Cumulative trapezoid integral at the samples (m^2).
    let mut cumulative = Vec::with_capacity(count);
    let mut running = 0.0;
    cumulative.push(0.0);
    for pair in samples.windows(2) {
        running += 0.5 * spacing_m * (pair[0] + pair[1]);
        cumulative.push(running);
    }
    let last_position = (count - 1) as f64;
    // Integral from the first sample to index coordinate u in [0, count - 1].
    let integral_to = |u: f64| -> f64 {
        let u = u.clamp(0.0, last_position);
        let index = (u.floor() as usize).min(count - 2);
        let t = u - index as f64;
        let z0 = samples[index];
        let z1 = samples[index + 1];
        cumulative[index] + spacing_m * (z0 * t + 0.5 * (z1 - z0) * t * t)
    };
    let half_window = 0.5 * window_m / spacing_m;
    let output = (0..count)
        .map(|j| {
            let a = (j as f64 - half_window).max(0.0);
            let b = (j as f64 + half_window).min(last_position);
            if b - a <= 0.0 { samples[j] } else { (integral_to(b) - integral_to(a)) / ((b - a) * spacing_m) }
        })
        .collect();
    Ok(output)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn linear_is_preserved_and_sinusoid_is_attenuated() {
        let spacing = 0.01;
        let line: Vec<f64> = (0..200).map(|i| 0.3 + 0.002 * i as f64).collect();
        let smoothed = moving_average(&line, spacing, 0.137).unwrap();
        // Away from the ends (half window 6.85 samples) a straight line is unchanged.
        for j in 7..193 {
            assert!((line[j] - smoothed[j]).abs() < 1e-12);
        }
        // A sinusoid of wavelength 1 m sampled every 0.01 m, window 0.25 m: the average of the
        // linear interpolant has the gain sinc(0.25) of the window times sinc(0.01)^2 of the
        // linear interpolation (sinc(u) = sin(pi u) / (pi u)); the interpolation images
        // (at 99 and 101 c/m) are below 1e-6 after the window.
        let sinc = |u: f64| (std::f64::consts::PI * u).sin() / (std::f64::consts::PI * u);
        let wave: Vec<f64> = (0..2000).map(|i| (2.0 * std::f64::consts::PI * i as f64 * spacing).sin()).collect();
        let smoothed = moving_average(&wave, spacing, 0.25).unwrap();
        let gain = sinc(0.25) * sinc(0.01).powi(2);
        for j in 500..1500 {
            assert!((smoothed[j] - gain * wave[j]).abs() < 1e-5);
        }
    }
}
