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
//! Parsed and validated here into a [`RideDefinition`] (errors name the ride file, line, column
//! and field, [`InputError`]); the runner is `hashi_engine::ride`.

use std::path::Path;

use hashi_core::vehicle::AssembledVehicle;
use serde::Deserialize;

use crate::error::{InputError, parse_toml, read_input};
use crate::model_file::Context;
use crate::scenario::{
    ADVISED_STEPS, MIN_STEPS_PER_BUMP, RoadInput, RoadSpec, VehicleModel, VehicleModelInput, validate_road,
    vehicle_model,
};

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

/// A validated ride file: the vehicle assembled, speeds and distance, the road.
#[derive(Clone, Debug)]
pub struct RideDefinition {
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
pub fn load_ride_file(path: &Path) -> Result<RideDefinition, InputError> {
    let source = read_input(path)?;
    parse_ride_file(path, &source)
}

/// Parses and validates ride text; `path` is used in messages and to find vehicle files.
pub fn parse_ride_file(path: &Path, source: &str) -> Result<RideDefinition, InputError> {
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
        let minimum = MIN_STEPS_PER_BUMP;
        if per_bump < minimum {
            return Err(context.error(
                "time_step_s",
                format!(
                    "time step {time_step} s gives {per_bump:.2} steps over the passage of the shortest bump ({length} m \
                     at {:.2} km/h), fewer than {minimum}: the bump's force pulse is not resolved; use time_step_s <= \
                     {:.3e} s",
                    fastest * 3.6,
                    length / (fastest * ADVISED_STEPS)
                ),
            ));
        }
    }
    // Each speed's run keeps the histories of every DOF (three) and tyre load per step.
    let slowest = file.speeds_kmh.iter().copied().fold(f64::INFINITY, f64::min) / 3.6;
    let steps = file.distance_m / (slowest * time_step);
    let values = 3.0 * vehicle.dofs.len() as f64 + 2.0 * vehicle.tyres.len() as f64 + 1.0;
    crate::limits::check_memory(steps * values * 8.0, &format!("a run of {steps:e} steps of {time_step} s"))
        .map_err(|message| context.error("time_step_s", format!("{message}; use a longer time_step_s")))?;
    Ok(RideDefinition {
        path: path.to_path_buf(),
        title: file.title,
        vehicle,
        speeds: file.speeds_kmh.iter().map(|v| v / 3.6).collect(),
        distance: file.distance_m,
        time_step,
        road,
    })
}
