//! A vehicle on its own (`hashi vehicle`, `hashi.vehicle` in Python): a preset or a vehicle
//! file, assembled (mass, damping and stiffness over its DOFs, tyres and their static loads)
//! and its natural modes on a rigid road (frequencies in Hz, damping ratios, labels).

use std::path::Path;

use hashi_core::vehicle::{AssembledVehicle, Vehicle, VehicleError, VehicleModes, modal_analysis, preset};
use hashi_input::InputError;
use hashi_input::vehicle_file::load_vehicle_file;

/// Where a vehicle comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VehicleSource<'a> {
    /// A preset by name (`hashi_core::vehicle::PRESETS`).
    Preset(&'a str),
    /// A vehicle file (TOML).
    File(&'a Path),
}

/// A vehicle as `hashi vehicle` describes it.
#[derive(Clone, Debug)]
pub struct VehicleDescription {
    /// The vehicle as read.
    pub vehicle: Vehicle,
    /// Assembled: DOFs, M, C, K (SI units), tyres with their static loads (N, compression
    /// positive), gross weight (N).
    pub assembled: AssembledVehicle,
    /// The modes on a rigid road (tyre springs and dampers to the ground), by frequency.
    pub modes: VehicleModes,
}

/// Why a vehicle could not be described.
#[derive(Debug, thiserror::Error)]
pub enum VehicleDescribeError {
    /// The vehicle file could not be read or is not valid.
    #[error(transparent)]
    Input(#[from] InputError),
    /// No preset of that name (the message lists the presets).
    #[error(transparent)]
    Preset(VehicleError),
    /// The vehicle could not be assembled or its modes computed.
    #[error("{origin}: {source}")]
    Analysis {
        /// The file, or `preset NAME`.
        origin: String,
        /// The reason.
        source: VehicleError,
    },
}

/// Reads the vehicle, assembles it and computes its modes on a rigid road.
pub fn describe_vehicle(source: VehicleSource<'_>) -> Result<VehicleDescription, VehicleDescribeError> {
    let (vehicle, origin) = match source {
        VehicleSource::Preset(name) => {
            let vehicle = preset(name).map_err(VehicleDescribeError::Preset)?;
            let origin = format!("preset {}", vehicle.name);
            (vehicle, origin)
        }
        VehicleSource::File(path) => (load_vehicle_file(path)?, path.display().to_string()),
    };
    let analysis = |source: VehicleError| VehicleDescribeError::Analysis { origin: origin.clone(), source };
    let assembled = vehicle.assemble().map_err(analysis)?;
    let modes = modal_analysis(&assembled).map_err(analysis)?;
    Ok(VehicleDescription { vehicle, assembled, modes })
}
