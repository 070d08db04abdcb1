//! Scenario files for `hashi run` (TOML): a bridge (as in model files), vehicles, a road,
//! the analysis and the outputs.
//!
//! ```toml
//! title = "One sprung mass on a simply supported beam"
//!
//! [bridge.continuous_beam]          # exactly as in a model file
//! # ...
//! [modes]
//! up_to_hz = 60.0
//! [damping]
//! uniform = 0.02
//!
//! [[vehicles]]
//! name = "sprung mass"
//! speed_kmh = 72.0
//! start_m = -5.0                    # x of the vehicle's reference point at t = 0
//! lateral_offset_m = 0.0            # y of its centre line (left positive)
//! model = { kind = "sprung_mass", mass_kg = 5000.0, stiffness_n_per_m = 2.0e6, damping_n_s_per_m = 2.0e4 }
//! # or model = { kind = "moving_force", load_n = 1.0e5 }
//!
//! [road]                            # smooth unless roughness or bumps are given
//! spacing_m = 0.01
//! roughness = { iso_class = "B", seed = 1, tracks = "independent" }
//! bumps = [{ shape = "half_sine", start_m = 10.0, height_m = 0.02, length_m = 1.0, track = "all" }]
//!
//! [analysis]
//! time_step_s = 0.0005              # optional: automatic from the highest mode and the bumps
//! run_out_s = 0.5                   # after the last tyre leaves the bridge
//! convective = true
//!
//! [[outputs]]
//! name = "midspan"
//! x_m = 15.0
//! y_m = 0.0
//! quantity = "displacement"         # or "velocity", "acceleration" (vertical, deck point)
//! ```

use std::path::Path;

use serde::Deserialize;

use crate::error::InputError;
use crate::model_file::{BridgeInput, Context, DampingInput, ModesInput, validate_bridge};
use hashi_core::bridges::BeamBridge;
use hashi_core::eigen::ModeSelection;
use hashi_core::modal::ModalDamping;

/// A scenario as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Free text.
    #[serde(default)]
    pub title: String,
    /// The bridge.
    pub bridge: BridgeInput,
    /// Modes to retain.
    #[serde(default)]
    pub modes: ModesInput,
    /// Damping of the modes.
    pub damping: Option<DampingInput>,
    /// The traffic.
    pub vehicles: Vec<VehicleInput>,
    /// The road.
    #[serde(default)]
    pub road: RoadInput,
    /// The analysis.
    #[serde(default)]
    pub analysis: AnalysisInput,
    /// The outputs.
    #[serde(default)]
    pub outputs: Vec<OutputInput>,
}

/// A vehicle of the traffic as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleInput {
    /// Name used in outputs.
    pub name: String,
    /// Constant speed (km/h).
    pub speed_kmh: f64,
    /// x of the reference point at t = 0 (m).
    #[serde(default)]
    pub start_m: f64,
    /// y of the centre line (m, left positive).
    #[serde(default)]
    pub lateral_offset_m: f64,
    /// The model.
    pub model: VehicleModelInput,
}

/// A vehicle model as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum VehicleModelInput {
    /// A constant moving force.
    MovingForce {
        /// The force (N, downward).
        load_n: f64,
    },
    /// One mass on a spring and dashpot to the contact point.
    SprungMass {
        /// Mass (kg).
        mass_kg: f64,
        /// Spring (N/m).
        stiffness_n_per_m: f64,
        /// Dashpot (N s/m).
        #[serde(default)]
        damping_n_s_per_m: f64,
    },
}

/// The road as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadInput {
    /// Sample spacing of the profile (m).
    #[serde(default = "default_spacing")]
    pub spacing_m: f64,
    /// Random roughness.
    pub roughness: Option<RoughnessInput>,
    /// Bumps.
    #[serde(default)]
    pub bumps: Vec<BumpInput>,
}

fn default_spacing() -> f64 {
    0.01
}

impl Default for RoadInput {
    fn default() -> Self {
        RoadInput { spacing_m: default_spacing(), roughness: None, bumps: Vec::new() }
    }
}

/// Roughness as written: an ISO 8608 class.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoughnessInput {
    /// ISO 8608 class letter, A to H.
    pub iso_class: String,
    /// Seed of the random profile.
    #[serde(default)]
    pub seed: u64,
    /// `identical` or `independent` tracks.
    #[serde(default = "default_tracks")]
    pub tracks: String,
}

fn default_tracks() -> String {
    "independent".into()
}

/// A bump as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BumpInput {
    /// `half_sine`, `rectangular`, `ramp` or `step`.
    pub shape: String,
    /// Where the shape starts (m).
    pub start_m: f64,
    /// Height (m, up positive).
    pub height_m: f64,
    /// Length (m); not used by `step`.
    #[serde(default)]
    pub length_m: f64,
    /// `all`, `left` or `right`.
    #[serde(default = "default_track")]
    pub track: String,
}

fn default_track() -> String {
    "all".into()
}

/// The analysis as written.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisInput {
    /// Time step (s); automatic if absent.
    pub time_step_s: Option<f64>,
    /// Time after the last tyre leaves the bridge (s).
    pub run_out_s: Option<f64>,
    /// Convective terms (default true).
    pub convective: Option<bool>,
}

/// An output as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputInput {
    /// Name (a CSV column and a key of the summary).
    pub name: String,
    /// x of the deck point (m).
    pub x_m: f64,
    /// y of the deck point (m).
    #[serde(default)]
    pub y_m: f64,
    /// `displacement`, `velocity` or `acceleration` (vertical).
    #[serde(default = "default_quantity")]
    pub quantity: String,
}

fn default_quantity() -> String {
    "displacement".into()
}

/// A validated vehicle.
#[derive(Clone, Debug, PartialEq)]
pub enum VehicleModel {
    /// A moving force (N).
    MovingForce(f64),
    /// A sprung mass: mass (kg), stiffness (N/m), damping (N s/m).
    SprungMass {
        /// kg.
        mass: f64,
        /// N/m.
        stiffness: f64,
        /// N s/m.
        damping: f64,
    },
}

/// A validated vehicle of the traffic.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioVehicle {
    /// Name.
    pub name: String,
    /// Speed (m/s).
    pub speed: f64,
    /// Start position (m).
    pub start: f64,
    /// Lateral offset (m).
    pub lateral_offset: f64,
    /// Model.
    pub model: VehicleModel,
}

/// The quantity of an output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Vertical displacement (m, up positive).
    Displacement,
    /// Vertical velocity (m/s).
    Velocity,
    /// Vertical acceleration (m/s²).
    Acceleration,
}

/// A validated output.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioOutput {
    /// Name.
    pub name: String,
    /// Deck point (m).
    pub x: f64,
    /// Deck point (m).
    pub y: f64,
    /// Quantity.
    pub quantity: Quantity,
}

/// A validated scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Title.
    pub title: String,
    /// The bridge.
    pub bridge: BeamBridge,
    /// Modes to retain (default: all below 30 Hz).
    pub selection: ModeSelection,
    /// Damping (default: 2 % in every mode).
    pub damping: ModalDamping,
    /// Traffic.
    pub vehicles: Vec<ScenarioVehicle>,
    /// The road surface over the whole travelled range.
    pub road: hashi_core::road::Surface,
    /// Time step (s), if given.
    pub time_step: Option<f64>,
    /// Run-out (s).
    pub run_out: f64,
    /// Convective terms.
    pub convective: bool,
    /// Outputs.
    pub outputs: Vec<ScenarioOutput>,
    /// Shortest bump length (m), for the automatic time step.
    pub shortest_bump: Option<f64>,
}

/// Reads and validates a scenario file.
pub fn load_scenario(path: &Path) -> Result<Scenario, InputError> {
    let source = std::fs::read_to_string(path).map_err(|error| InputError {
        file: path.to_path_buf(),
        line: None,
        column: None,
        field: None,
        message: format!("cannot read the file: {error}"),
    })?;
    parse_scenario(path, &source)
}

/// Parses and validates scenario text; `path` is used in error messages.
pub fn parse_scenario(path: &Path, source: &str) -> Result<Scenario, InputError> {
    let file: ScenarioFile = toml::from_str(source).map_err(|error| {
        let position = error.span().map(|span| crate::locate::line_column(source, span.start));
        InputError {
            file: path.to_path_buf(),
            line: position.map(|p| p.0),
            column: position.map(|p| p.1),
            field: None,
            message: error.message().to_string(),
        }
    })?;
    let context = Context { file: path, source };
    let (bridge, selection, damping) = validate_bridge(&context, &file.bridge, &file.modes, file.damping.as_ref())?;
    if file.vehicles.is_empty() {
        return Err(context.error("vehicles", "at least one [[vehicles]] entry is needed"));
    }
    let mut vehicles = Vec::new();
    for (index, vehicle) in file.vehicles.iter().enumerate() {
        let field = |name: &str| format!("vehicles[{index}].{name}");
        if !(vehicle.speed_kmh.is_finite() && vehicle.speed_kmh > 0.0) {
            return Err(context.error(&field("speed_kmh"), format!("must be positive, got {}", vehicle.speed_kmh)));
        }
        for (name, value) in [("start_m", vehicle.start_m), ("lateral_offset_m", vehicle.lateral_offset_m)] {
            if !value.is_finite() {
                return Err(context.error(&field(name), "must be a finite number"));
            }
        }
        let model = match vehicle.model {
            VehicleModelInput::MovingForce { load_n } => {
                if !(load_n.is_finite() && load_n > 0.0) {
                    return Err(context.error(&field("model.load_n"), "must be positive"));
                }
                VehicleModel::MovingForce(load_n)
            }
            VehicleModelInput::SprungMass { mass_kg, stiffness_n_per_m, damping_n_s_per_m } => {
                for (name, value, strictly) in [
                    ("mass_kg", mass_kg, true),
                    ("stiffness_n_per_m", stiffness_n_per_m, true),
                    ("damping_n_s_per_m", damping_n_s_per_m, false),
                ] {
                    if !(value.is_finite() && (value > 0.0 || (!strictly && value == 0.0))) {
                        return Err(
                            context.error(&field(&format!("model.{name}")), format!("must be positive, got {value}"))
                        );
                    }
                }
                VehicleModel::SprungMass { mass: mass_kg, stiffness: stiffness_n_per_m, damping: damping_n_s_per_m }
            }
        };
        vehicles.push(ScenarioVehicle {
            name: vehicle.name.clone(),
            speed: vehicle.speed_kmh / 3.6,
            start: vehicle.start_m,
            lateral_offset: vehicle.lateral_offset_m,
            model,
        });
    }

    let analysis = &file.analysis;
    if let Some(step) = analysis.time_step_s
        && !(step.is_finite() && step > 0.0)
    {
        return Err(context.error("analysis.time_step_s", "must be positive"));
    }
    let run_out = analysis.run_out_s.unwrap_or(0.5);
    if !(run_out.is_finite() && run_out >= 0.0) {
        return Err(context.error("analysis.run_out_s", "must be zero or positive"));
    }

    // The road must cover every tyre from t = 0 to the end of the run.
    let bridge_end = *bridge.support_positions.last().unwrap_or(&0.0);
    let start = vehicles.iter().map(|v| v.start).fold(0.0_f64, f64::min) - 5.0;
    let end = bridge_end + 5.0 + run_out * vehicles.iter().map(|v| v.speed).fold(0.0, f64::max) + 5.0;
    let road = &file.road;
    if !(road.spacing_m.is_finite() && road.spacing_m > 0.0) {
        return Err(context.error("road.spacing_m", "must be positive"));
    }
    let roughness = match &road.roughness {
        None => hashi_core::road::Profile::flat(start, end, road.spacing_m, 2)
            .map_err(|error| context.error("road.spacing_m", error.to_string()))?,
        Some(roughness) => {
            use hashi_core::road::{
                Amplitudes, FrequencyBand, IsoClass, RoadSpectrum, RoughnessParameters, SynthesisMethod,
                TrackCorrelation, generate_roughness,
            };
            let letter = roughness.iso_class.trim().to_ascii_uppercase();
            let class =
                IsoClass::ALL.into_iter().find(|class| class.letter().to_string() == letter).ok_or_else(|| {
                    context.error(
                        "road.roughness.iso_class",
                        format!("`{}` is not an ISO 8608 class (A to H)", roughness.iso_class),
                    )
                })?;
            let tracks = match roughness.tracks.as_str() {
                "identical" => TrackCorrelation::Identical,
                "independent" => TrackCorrelation::Independent,
                other => {
                    return Err(
                        context.error("road.roughness.tracks", format!("`{other}`: use `identical` or `independent`"))
                    );
                }
            };
            let upper = 2.83_f64.min(0.5 / road.spacing_m);
            let parameters = RoughnessParameters {
                spectrum: RoadSpectrum::iso_class(class),
                band: FrequencyBand::new(0.011, upper)
                    .map_err(|error| context.error("road.spacing_m", error.to_string()))?,
                method: SynthesisMethod::InverseFft { amplitudes: Amplitudes::Rayleigh },
                tracks,
                length_m: end,
                approach_length_m: -start,
                spacing_m: road.spacing_m,
            };
            generate_roughness(&parameters, roughness.seed, 0)
                .map_err(|error| context.error("road.roughness", error.to_string()))?
        }
    };
    let mut bumps = Vec::new();
    let mut shortest_bump: Option<f64> = None;
    for (index, bump) in road.bumps.iter().enumerate() {
        use hashi_core::road::{Bump, BumpShape, BumpTracks};
        let field = |name: &str| format!("road.bumps[{index}].{name}");
        let shape = match bump.shape.as_str() {
            "half_sine" => BumpShape::HalfSine { height_m: bump.height_m, length_m: bump.length_m },
            "rectangular" => BumpShape::Rectangular { height_m: bump.height_m, length_m: bump.length_m },
            "ramp" => BumpShape::Ramp { height_m: bump.height_m, length_m: bump.length_m },
            "step" => BumpShape::Step { height_m: bump.height_m },
            other => {
                return Err(
                    context.error(&field("shape"), format!("`{other}`: use half_sine, rectangular, ramp or step"))
                );
            }
        };
        let tracks = match bump.track.as_str() {
            "all" => BumpTracks::All,
            "left" => BumpTracks::Only(0),
            "right" => BumpTracks::Only(1),
            other => return Err(context.error(&field("track"), format!("`{other}`: use all, left or right"))),
        };
        let bump_value = Bump { start_x_m: bump.start_m, shape, tracks };
        bump_value.validate().map_err(|error| context.error(&format!("road.bumps[{index}]"), error.to_string()))?;
        if bump.shape != "step" {
            shortest_bump = Some(shortest_bump.map_or(bump.length_m, |s: f64| s.min(bump.length_m)));
        }
        bumps.push(bump_value);
    }
    let surface = hashi_core::road::Surface::new(roughness, &bumps, None)
        .map_err(|error| context.error("road", error.to_string()))?;

    let mut outputs = Vec::new();
    let (first, last) = (bridge.support_positions[0], bridge_end);
    for (index, output) in file.outputs.iter().enumerate() {
        let field = |name: &str| format!("outputs[{index}].{name}");
        if !(output.x_m >= first && output.x_m <= last) {
            return Err(context.error(&field("x_m"), format!("{} m is off the deck ({first} to {last} m)", output.x_m)));
        }
        if !output.y_m.is_finite() {
            return Err(context.error(&field("y_m"), "must be a finite number"));
        }
        let quantity = match output.quantity.as_str() {
            "displacement" => Quantity::Displacement,
            "velocity" => Quantity::Velocity,
            "acceleration" => Quantity::Acceleration,
            other => {
                return Err(
                    context.error(&field("quantity"), format!("`{other}`: use displacement, velocity or acceleration"))
                );
            }
        };
        if outputs.iter().any(|o: &ScenarioOutput| o.name == output.name) {
            return Err(context.error(&field("name"), format!("the name `{}` is used twice", output.name)));
        }
        outputs.push(ScenarioOutput { name: output.name.clone(), x: output.x_m, y: output.y_m, quantity });
    }
    Ok(Scenario {
        title: file.title,
        bridge,
        selection: selection.unwrap_or(ModeSelection::UpToFrequency(30.0)),
        damping: damping.unwrap_or(ModalDamping::Uniform(0.02)),
        vehicles,
        road: surface,
        time_step: analysis.time_step_s,
        run_out,
        convective: analysis.convective.unwrap_or(true),
        outputs,
        shortest_bump,
    })
}
