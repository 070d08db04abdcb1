//! A vehicle on its own (`hashi vehicle`, `hashi.vehicle` in Python): a preset or a vehicle
//! file, assembled (mass, damping and stiffness over its DOFs, tyres and their static loads)
//! and its natural modes on a rigid road (frequencies in Hz, damping ratios, labels).

use std::path::Path;

use hashi_core::vehicle::{AssembledVehicle, Vehicle, VehicleError, VehicleModes, modal_analysis, preset};
use hashi_input::InputError;
use hashi_input::vehicle_file::load_vehicle_file;
use serde::Serialize;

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

/// `hashi vehicle --json`: a vehicle as data. The fields are in alphabetical order, the order
/// of the keys of the JSON object `hashi vehicle --json` has printed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VehicleReport {
    /// Damped natural frequencies on a rigid road (Hz), one per mode.
    pub damped_frequencies_hz: Vec<f64>,
    /// Damping ratios (–), one per mode.
    pub damping_ratios: Vec<f64>,
    /// The vehicle's description.
    pub description: String,
    /// The DOFs' names.
    pub dofs: Vec<String>,
    /// Undamped natural frequencies on a rigid road (Hz), ascending.
    pub frequencies_hz: Vec<f64>,
    /// Gross weight (N).
    pub gross_weight_n: f64,
    /// Each mode's motion in words.
    pub mode_labels: Vec<String>,
    /// The vehicle's name.
    pub name: String,
    /// Static wheel loads (N, compression positive), one per tyre.
    pub static_wheel_loads_n: Vec<f64>,
    /// The tyres' names.
    pub tyres: Vec<String>,
}

impl VehicleDescription {
    /// This vehicle as `hashi vehicle --json` prints it.
    pub fn report(&self) -> VehicleReport {
        let VehicleDescription { vehicle, assembled, modes } = self;
        VehicleReport {
            damped_frequencies_hz: modes.damped_frequencies_hz.clone(),
            damping_ratios: modes.damping_ratios.clone(),
            description: vehicle.description.clone(),
            dofs: assembled.dofs.iter().map(|dof| dof.name.clone()).collect(),
            frequencies_hz: modes.frequencies_hz.clone(),
            gross_weight_n: assembled.gross_weight_n,
            mode_labels: modes.labels.iter().map(|label| label.text.clone()).collect(),
            name: vehicle.name.clone(),
            static_wheel_loads_n: assembled.static_wheel_loads_n(),
            tyres: assembled.tyres.iter().map(|tyre| tyre.name.clone()).collect(),
        }
    }
}

/// One preset of `hashi vehicle --list --json`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct PresetRecord {
    /// The name `--preset` takes.
    pub name: &'static str,
    /// What it is and where its data come from.
    pub summary: &'static str,
}

/// The presets (`hashi_core::vehicle::PRESETS`) as records, in display order.
pub fn preset_records() -> Vec<PresetRecord> {
    hashi_core::vehicle::PRESETS
        .iter()
        .map(|preset| PresetRecord { name: preset.name, summary: preset.summary })
        .collect()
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

#[cfg(test)]
mod tests {
    use super::{VehicleSource, describe_vehicle, preset_records};

    /// The report has the description's figures under the keys `hashi vehicle --json` has
    /// always printed, in alphabetical order (the order of a `serde_json::Value` object).
    #[test]
    fn the_report_is_the_description_with_alphabetical_keys() {
        let description = describe_vehicle(VehicleSource::Preset("kim2003-three-axle")).expect("a preset");
        let text = serde_json::to_string_pretty(&description.report()).expect("serialisable");
        let value: serde_json::Value = serde_json::from_str(&text).expect("JSON");
        assert_eq!(serde_json::to_string_pretty(&value).expect("serialisable"), text, "keys are alphabetical");
        let (assembled, modes) = (&description.assembled, &description.modes);
        assert_eq!(value["name"], description.vehicle.name.as_str());
        assert_eq!(value["dofs"].as_array().map(Vec::len), Some(assembled.dof_count()));
        assert_eq!(value["frequencies_hz"][0].as_f64(), Some(modes.frequencies_hz[0]));
        assert_eq!(value["damped_frequencies_hz"][1].as_f64(), Some(modes.damped_frequencies_hz[1]));
        assert_eq!(value["static_wheel_loads_n"][2].as_f64(), Some(assembled.tyres[2].static_load_n));
        assert_eq!(value["gross_weight_n"].as_f64(), Some(assembled.gross_weight_n));
        assert_eq!(value["tyres"][0], assembled.tyres[0].name.as_str());
        assert_eq!(value["mode_labels"][0], modes.labels[0].text.as_str());
    }

    /// Every preset is listed once, in the order of `PRESETS`.
    #[test]
    fn preset_records_list_every_preset() {
        let names: Vec<&str> = preset_records().iter().map(|record| record.name).collect();
        let expected: Vec<&str> = hashi_core::vehicle::PRESETS.iter().map(|preset| preset.name).collect();
        assert_eq!(names, expected);
    }
}
