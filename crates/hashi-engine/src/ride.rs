//! Ride files for `hashi ride`: one vehicle alone on a rigid road at several constant speeds (the
//! source's chapter 3: wheel-load histories, their spectra, DLC and dominant frequency per wheel).
//!
//! ```toml
//! title = "Two-axle truck on a rough road"
//! vehicle = { kind = "preset", name = "kim2003-two-axle" }   # or { kind = "file", path = ".." }
//! speeds_kmh = [30.0, 50.0, 70.0]
//! distance_m = 400.0        # driven at each speed by the vehicle's reference point (front axle)
//! time_step_s = 0.001       # default 0.001 s
//!
//! [road]                    # as in scenarios: roughness or a measured profile, bumps
//! spacing_m = 0.01
//! roughness = { power_law = { alpha_cm2_per_cycle_per_m = 0.001, beta_cycles_per_m = 0.05, exponent = 2.0 }, seed = 3 }
//! ```
//!
//! Every speed drives over the same road (the profile is generated once over the range the
//! runs need, from the seed). The vehicle starts in static equilibrium on the road under its
//! tyres with its reference point at x = 0 and drives in +x. Wheel loads are compression
//! positive (N); the DLC is the RMS of P − W over the static load W; the dominant frequency is
//! the largest peak of the periodogram of P − W (DC excluded).

use std::collections::BTreeMap;
use std::path::Path;

use hashi_core::metrics::dynamic_load_coefficient;
use hashi_core::signal::{dominant_frequency_hz, periodogram};
use hashi_core::vehicle::{AssembledVehicle, InitialState, RigidRoadOptions, RigidRoadResponse, run_on_rigid_road};
use serde::{Deserialize, Serialize};

use hashi_input::error::{InputError, parse_toml, read_input};
use hashi_input::model_file::Context;
use hashi_input::scenario::{RoadInput, RoadSpec, VehicleModel, VehicleModelInput, validate_road, vehicle_model};

/// A ride file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RideFile {
    /// Free text.
    #[serde(default)]
    pub title: String,
    /// The vehicle (a preset or a vehicle file).
    pub vehicle: VehicleModelInput,
    /// Speeds (km/h), one run each.
    pub speeds_kmh: Vec<f64>,
    /// Distance driven at each speed (m).
    pub distance_m: f64,
    /// Time step (s).
    pub time_step_s: Option<f64>,
    /// The road.
    pub road: RoadInput,
}

/// A validated ride.
#[derive(Clone, Debug)]
pub struct Ride {
    /// The file it came from.
    pub path: std::path::PathBuf,
    /// Title.
    pub title: String,
    /// The assembled vehicle.
    pub vehicle: AssembledVehicle,
    /// Speeds (m/s).
    pub speeds: Vec<f64>,
    /// Distance (m).
    pub distance: f64,
    /// Time step (s).
    pub time_step: f64,
    /// The road.
    pub road: RoadSpec,
}

/// Reads and validates a ride file.
pub fn load_ride(path: &Path) -> Result<Ride, InputError> {
    let source = read_input(path)?;
    parse_ride(path, &source)
}

/// Parses and validates ride text; `path` is used in messages and to find vehicle files.
pub fn parse_ride(path: &Path, source: &str) -> Result<Ride, InputError> {
    let file: RideFile = parse_toml(path, source)?;
    let context = Context { file: path, source };
    let vehicle = match vehicle_model(&context, &file.vehicle, &|name: &str| format!("vehicle.{name}"))? {
        VehicleModel::Multibody { assembled, .. } => *assembled,
        VehicleModel::MovingForce(_) | VehicleModel::SprungMass { .. } => {
            return Err(context.error("vehicle", "a ride needs a vehicle with suspension: a preset or a vehicle file"));
        }
    };
    if file.speeds_kmh.is_empty() {
        return Err(context.error("speeds_kmh", "give at least one speed"));
    }
    for (index, speed) in file.speeds_kmh.iter().enumerate() {
        if !(speed.is_finite() && *speed > 0.0) {
            return Err(context.error(&format!("speeds_kmh[{index}]"), format!("{speed} km/h: must be positive")));
        }
    }
    if !(file.distance_m.is_finite() && file.distance_m > 0.0) {
        return Err(context.error("distance_m", "must be positive"));
    }
    let time_step = file.time_step_s.unwrap_or(0.001);
    if !(time_step.is_finite() && time_step > 0.0) {
        return Err(context.error("time_step_s", "must be positive"));
    }
    let (road, shortest_bump) = validate_road(&context, &file.road)?;
    let fastest = file.speeds_kmh.iter().copied().fold(0.0, f64::max) / 3.6;
    if let Some(length) = shortest_bump {
        let per_bump = length / (fastest * time_step);
        let minimum = crate::transit_run::MIN_STEPS_PER_BUMP;
        if per_bump < minimum {
            return Err(context.error(
                "time_step_s",
                format!(
                    "time step {time_step} s gives {per_bump:.2} steps over the passage of the shortest bump ({length} m \
                     at {:.2} km/h), fewer than {minimum}: the bump's force pulse is not resolved; use time_step_s <= \
                     {:.3e} s",
                    fastest * 3.6,
                    length / (fastest * crate::transit_run::ADVISED_STEPS)
                ),
            ));
        }
    }
    // Each speed's run keeps the histories of every DOF (three) and tyre load per step.
    let slowest = file.speeds_kmh.iter().copied().fold(f64::INFINITY, f64::min) / 3.6;
    let steps = file.distance_m / (slowest * time_step);
    let values = 3.0 * vehicle.dofs.len() as f64 + 2.0 * vehicle.tyres.len() as f64 + 1.0;
    hashi_input::limits::check_memory(steps * values * 8.0, &format!("a run of {steps:e} steps of {time_step} s"))
        .map_err(|message| context.error("time_step_s", format!("{message}; use a longer time_step_s")))?;
    Ok(Ride {
        path: path.to_path_buf(),
        title: file.title,
        vehicle,
        speeds: file.speeds_kmh.iter().map(|v| v / 3.6).collect(),
        distance: file.distance_m,
        time_step,
        road,
    })
}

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
