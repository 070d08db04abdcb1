//! Rides for `hashi ride`: one vehicle alone on a rigid road at several constant speeds (the
//! source's chapter 3: wheel-load histories, their spectra, DLC and dominant frequency per wheel).
//! The ride file is read and validated by [`hashi_input::ride_file`] (its format is documented
//! there); this module runs it.
//!
//! Every speed drives over the same road (the profile is generated once over the range the
//! runs need, from the seed). The vehicle starts in static equilibrium on the road under its
//! tyres with its reference point at x = 0 and drives in +x. Wheel loads are compression
//! positive (N); the DLC is the RMS of P − W over the static load W; the dominant frequency is
//! the largest peak of the periodogram of P − W (DC excluded).

use std::collections::BTreeMap;

use hashi_core::metrics::dynamic_load_coefficient;
use hashi_core::signal::{dominant_frequency_hz, periodogram};
use hashi_core::vehicle::{AssembledVehicle, InitialState, RigidRoadOptions, RigidRoadResponse, run_on_rigid_road};
use serde::Serialize;

use hashi_input::error::InputError;
use hashi_input::model_file::Context;
/// A ride file as written, and the validated ride the runner runs ([`hashi_input::ride_file`]).
pub use hashi_input::ride_file::{
    RideDefinition as Ride, RideFile, load_ride_file as load_ride, parse_ride_file as parse_ride,
};

/// One wheel of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RideWheel {
    /// Tyre name.
    pub tyre: String,
    /// Static load W (N).
    pub static_load_n: f64,
    /// Largest load (N).
    pub max_load_n: f64,
    /// Smallest load (N).
    pub min_load_n: f64,
    /// DLC = RMS(P − W) / W.
    pub dlc: Option<f64>,
    /// Largest peak of the periodogram of P − W (Hz).
    pub dominant_frequency_hz: Option<f64>,
    /// Samples with P < 0 (the tyre would lift off; the model keeps it on the road).
    pub lift_off_samples: usize,
}

/// One run (one speed).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RideRun {
    /// Speed (km/h).
    pub speed_kmh: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Per wheel.
    pub wheels: Vec<RideWheel>,
}

/// The version of the layout of a ride's `summary.json` (raised when a field changes meaning
/// or shape).
pub const RIDE_SCHEMA_VERSION: u32 = 1;

/// The unit of each figure of a [`RideRun`] and [`RideWheel`], by field name.
pub const RIDE_UNITS: [(&str, &str); 8] = [
    ("speed_kmh", "km/h"),
    ("duration_s", "s"),
    ("static_load_n", "N"),
    ("max_load_n", "N"),
    ("min_load_n", "N"),
    ("dlc", "-"),
    ("dominant_frequency_hz", "Hz"),
    ("lift_off_samples", "-"),
];

/// The columns of a ride's histories files (`histories_I_SPEEDkmh.csv`) with their units:
/// `time_s` (s), `x_m` (m, the vehicle's reference point along the road), then each tyre's load
/// (N, compression positive) under the tyre's name with spaces and commas made `_`.
pub fn history_columns(vehicle: &AssembledVehicle) -> Vec<(String, &'static str)> {
    let mut columns = vec![("time_s".to_string(), "s"), ("x_m".to_string(), "m")];
    columns.extend(vehicle.tyres.iter().map(|tyre| (tyre.name.replace([' ', ','], "_"), "N")));
    columns
}

/// The summary of a ride (`summary.json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RideSummary {
    /// [`RIDE_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Title.
    pub title: String,
    /// Hashi's version.
    pub version: String,
    /// The unit of each figure of a run and wheel ([`RIDE_UNITS`]).
    pub units: BTreeMap<&'static str, &'static str>,
    /// The unit of each column of the histories files ([`history_columns`]).
    pub history_units: BTreeMap<String, &'static str>,
    /// Per speed.
    pub runs: Vec<RideRun>,
}

/// Runs every speed of a ride; returns the summary and each run's response.
pub fn run_ride(ride: &Ride) -> Result<(RideSummary, Vec<RideRunOutcome>), InputError> {
    let rearmost = ride.vehicle.tyres.iter().map(|t| t.x_m).fold(0.0, f64::min);
    let foremost = ride.vehicle.tyres.iter().map(|t| t.x_m).fold(0.0, f64::max);
    let surface = ride
        .road
        .surface(rearmost - 5.0, ride.distance + foremost + 5.0)
        .map_err(|(field, message)| error(ride, field, message))?;
    let mut runs = Vec::new();
    let mut outcomes = Vec::new();
    for speed in &ride.speeds {
        let steps = (ride.distance / speed / ride.time_step).ceil() as usize;
        let options = RigidRoadOptions {
            speed_m_per_s: *speed,
            start_x_m: 0.0,
            time_step_s: ride.time_step,
            step_count: steps,
            initial: InitialState::StaticOnRoad,
        };
        let response =
            run_on_rigid_road(&ride.vehicle, &surface, &options).map_err(|e| error(ride, "vehicle", e.to_string()))?;
        let sample_rate = 1.0 / ride.time_step;
        let wheels = ride
            .vehicle
            .tyres
            .iter()
            .zip(&response.wheel_loads_n)
            .map(|(tyre, loads)| {
                let fluctuation: Vec<f64> = loads.iter().map(|p| p - tyre.static_load_n).collect();
                let dominant = periodogram(&fluctuation, sample_rate).ok().and_then(|s| dominant_frequency_hz(&s));
                RideWheel {
                    tyre: tyre.name.clone(),
                    static_load_n: tyre.static_load_n,
                    max_load_n: loads.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    min_load_n: loads.iter().copied().fold(f64::INFINITY, f64::min),
                    dlc: dynamic_load_coefficient(loads, tyre.static_load_n).ok(),
                    dominant_frequency_hz: dominant,
                    lift_off_samples: loads.iter().filter(|p| **p < 0.0).count(),
                }
            })
            .collect();
        runs.push(RideRun { speed_kmh: speed * 3.6, duration_s: steps as f64 * ride.time_step, wheels });
        outcomes.push(RideRunOutcome { speed_kmh: speed * 3.6, response });
    }
    let summary = RideSummary {
        schema_version: RIDE_SCHEMA_VERSION,
        title: ride.title.clone(),
        version: env!("CARGO_PKG_VERSION").into(),
        units: RIDE_UNITS.into_iter().collect(),
        history_units: history_columns(&ride.vehicle).into_iter().collect(),
        runs,
    };
    Ok((summary, outcomes))
}

/// The response of one run.
#[derive(Clone, Debug)]
pub struct RideRunOutcome {
    /// Speed (km/h).
    pub speed_kmh: f64,
    /// Histories.
    pub response: RigidRoadResponse,
}

fn error(ride: &Ride, field: &str, message: impl Into<String>) -> InputError {
    Context::error_in_file(&ride.path, field, message)
}
