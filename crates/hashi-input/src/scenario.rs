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
//! speed_kmh = 72.0                  # or speed = { initial_kmh = 60.0, acceleration_m_per_s2 = -1.5 }
//!                                   # or speed = { table = [[0.0, 60.0], [3.0, 40.0]] }  (s, km/h)
//! direction = "increasing"          # along +x; "decreasing": along -x, entering at the far end
//! lateral_offset_m = 0.0            # y of its centre line (left of +x positive)
//! # where it is: one of
//! start_m = -5.0                    # x of the reference point at t = 0
//! # entry_time_s = 0.5              # when its front tyre reaches the bridge (default: after
//! #                                 # [analysis] approach_m on the road)
//! # follows = "truck 1", headway_m = 30.0         # front tyre this far behind the leader's
//! # follows = "truck 1", critical_headway = { mode = 1, periods = 1.0 }   # L = n v T_i
//! model = { kind = "sprung_mass", mass_kg = 5000.0, stiffness_n_per_m = 2.0e6, damping_n_s_per_m = 2.0e4 }
//! # or model = { kind = "moving_force", load_n = 1.0e5 }
//! # or model = { kind = "preset", name = "kim2003-three-axle" }    (`hashi vehicle --list`)
//! # or model = { kind = "file", path = "vehicles/my-truck.toml" }  (relative to this file)
//!
//! [road]                            # smooth unless roughness or bumps are given
//! spacing_m = 0.01
//! roughness = { iso_class = "B", seed = 1, tracks = "independent" }
//! # or roughness = { power_law = { alpha_cm2_per_cycle_per_m = 0.001, beta_cycles_per_m = 0.05,
//! #                                exponent = 2.0 }, seed = 1 }      (the source's eq. 4.1)
//! bumps = [{ shape = "half_sine", start_m = 10.0, height_m = 0.02, length_m = 1.0, track = "all" }]
//!
//! [analysis]
//! time_step_s = 0.0005              # optional: automatic from the highest mode and the bumps
//! approach_m = 10.0                 # default road run before the bridge (for entry_time_s)
//! run_out_s = 0.5                   # after the last tyre leaves the bridge
//! convective = true
//! scheme = { kind = "newmark" }     # or { kind = "hht", alpha = -0.05 },
//!                                   # { kind = "generalized_alpha", spectral_radius = 0.8 }
//! solver = { kind = "woodbury" }    # or { kind = "iterative", tolerance = 1e-8 }, { kind = "dense" }
//! tyre_contact = "linear"           # the source's model (a tyre may pull); or "unilateral":
//!                                   # a tyre leaves the road instead of pulling, and lands again
//!
//! [levels]                          # how acceleration outputs' vibration levels are read
//! window = "whole"                  # (default) or "vehicle_on_bridge", or { from_s = 2.0, to_s = 5.0 }
//! time_constant_s = 0.63            # exponential running level vl_max_db (JIS C 1510)
//! integration_s = 1.0               # linear running RMS of the MTVV (ISO 2631-1)
//! weightings = ["wk"]               # weighted levels beside the unweighted ones: "wk", "wd", "jis_vertical"
//!
//! [[outputs]]
//! name = "midspan"
//! x_m = 15.0
//! y_m = 0.0
//! quantity = "displacement"         # or "velocity", "acceleration" (vertical, deck point)
//!
//! [[outputs]]
//! name = "V3"                       # a named point of a girder bridge (its node)
//! point = "V3"
//! quantity = "acceleration"
//! direction = "vertical"            # or "lateral", "longitudinal"
//!
//! [[outputs]]
//! name = "left_bearing"
//! quantity = "reaction"             # N, force of the support on the bridge, up positive
//! support = 0                       # bearing line, 0 at x = 0
//! girder = 0                        # girder bridges: the bearing under girder 0 (lowest y)
//! direction = "vertical"            # or "lateral", "longitudinal"
//! ```

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::InputError;
use crate::model_file::{
    BridgeInput, Context, DampingInput, GeneratedBridge, ModesInput, NoKeys, validate_model_bridge,
};
use crate::road_profile_file::{CsvProfileOptions, ElevationUnit, parse_road_profile};
use hashi_core::bridges::{Fidelity, GirderBridgeModel};
use hashi_core::eigen::{EigenMethod, ModeSelection};
use hashi_core::fem::shell::shell_containing_point;
use hashi_core::fem::{Dof, NodeId, ShellNodes, ShellResultant};
use hashi_core::interaction::{
    ContactModel, Direction, Scheme, SpeedProfile, StepSolver, TransitVehicle, Traveller, critical_headway,
};
use hashi_core::modal::ModalDamping;
use hashi_core::road::{
    Amplitudes, Bump, BumpShape, BumpTracks, FrequencyBand, IsoClass, Profile, RoadSpectrum, RoughnessParameters,
    SpectralAlpha, Surface, SynthesisMethod, TrackCorrelation, generate_roughness,
};
use hashi_core::vehicle::{AssembledVehicle, Vehicle};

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
    /// How acceleration outputs' vibration levels are read.
    #[serde(default)]
    pub levels: LevelsInput,
    /// The outputs.
    #[serde(default)]
    pub outputs: Vec<OutputInput>,
    /// Static load cases (`hashi static`, see [`crate::static_loads`]); other commands ignore them.
    #[serde(default)]
    pub load_cases: Vec<crate::static_loads::LoadCaseInput>,
    /// Factored combinations of the load cases (`hashi static`).
    #[serde(default)]
    pub combinations: Vec<crate::static_loads::CombinationInput>,
    /// How code live loads are placed (`hashi influence --code`, see [`crate::design_loads`]).
    pub design_loads: Option<crate::design_loads::DesignLoadsInput>,
}

/// `[levels]` as written: the window and meter settings of the acceleration outputs' levels.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LevelsInput {
    /// `"whole"` (default), `"vehicle_on_bridge"` or `{ from_s, to_s }`.
    pub window: Option<LevelWindowInput>,
    /// Exponential time constant of the running level (s, default 0.63).
    pub time_constant_s: Option<f64>,
    /// Integration time of the MTVV's linear running RMS (s, default 1).
    pub integration_s: Option<f64>,
    /// Frequency-weighted levels to add beside the unweighted ones: `"wk"`, `"wd"`, `"jis_vertical"`.
    #[serde(default)]
    pub weightings: Vec<String>,
}

/// A level window as written: a name or an interval.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum LevelWindowInput {
    /// `"whole"` or `"vehicle_on_bridge"`.
    Named(String),
    /// From `from_s` to `to_s` (s).
    Between(BetweenInput),
}

/// An interval of time as written.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BetweenInput {
    /// Start (s, >= 0).
    pub from_s: f64,
    /// End (s, > from_s).
    pub to_s: f64,
}

/// The part of a record over which the acceleration outputs' levels are read.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum LevelWindowSetting {
    /// The whole record, approach and run-out included (the source's definition).
    #[default]
    Whole,
    /// From the moment the first vehicle's foremost tyre reaches the bridge to the moment the
    /// last vehicle's rearmost tyre has left it.
    VehicleOnBridge,
    /// From `from_s` to `to_s` (s from the start of the record).
    Between {
        /// Start (s).
        from_s: f64,
        /// End (s).
        to_s: f64,
    },
}

/// How the acceleration outputs' vibration levels are read (`[levels]`): the window, the
/// meters' time constants and the frequency weightings added beside the unweighted levels.
#[derive(Clone, Debug, PartialEq)]
pub struct LevelSettings {
    /// The window of every level (RMS, VL, OAL, running levels).
    pub window: LevelWindowSetting,
    /// Exponential time constant τ (s) of the running level `vl_max_db` (JIS C 1510: 0.63).
    pub time_constant_s: f64,
    /// Integration time τ_I (s) of the MTVV's linear running RMS (ISO 2631-1: 1).
    pub integration_s: f64,
    /// Weighted levels added per output (ISO 2631-1 Wk vertical, Wd horizontal), in order.
    pub weightings: Vec<hashi_core::signal::FrequencyWeighting>,
}

impl Default for LevelSettings {
    /// The whole record, τ = 0.63 s, τ_I = 1 s, unweighted only.
    fn default() -> Self {
        LevelSettings {
            window: LevelWindowSetting::Whole,
            time_constant_s: hashi_core::signal::JAPANESE_METER_TIME_CONSTANT_S,
            integration_s: hashi_core::signal::ISO_2631_MTVV_INTEGRATION_S,
            weightings: Vec::new(),
        }
    }
}

/// Validates `[levels]`; errors name the field.
fn validate_levels(context: &Context, input: &LevelsInput) -> Result<LevelSettings, InputError> {
    let window = match &input.window {
        None => LevelWindowSetting::Whole,
        Some(LevelWindowInput::Named(name)) => match name.as_str() {
            "whole" => LevelWindowSetting::Whole,
            "vehicle_on_bridge" => LevelWindowSetting::VehicleOnBridge,
            other => {
                return Err(context.error(
                    "levels.window",
                    format!("`{other}`: use \"whole\", \"vehicle_on_bridge\" or {{ from_s = ..., to_s = ... }}"),
                ));
            }
        },
        Some(LevelWindowInput::Between(BetweenInput { from_s, to_s })) => {
            if !(from_s.is_finite() && *from_s >= 0.0) {
                return Err(context.error("levels.window.from_s", format!("must be zero or positive, got {from_s}")));
            }
            if !(to_s.is_finite() && to_s > from_s) {
                return Err(context.error("levels.window.to_s", format!("must be after from_s = {from_s}, got {to_s}")));
            }
            LevelWindowSetting::Between { from_s: *from_s, to_s: *to_s }
        }
    };
    let mut settings = LevelSettings { window, ..LevelSettings::default() };
    if let Some(tau) = input.time_constant_s {
        positive(context, "levels.time_constant_s", tau)?;
        settings.time_constant_s = tau;
    }
    if let Some(integration) = input.integration_s {
        positive(context, "levels.integration_s", integration)?;
        settings.integration_s = integration;
    }
    for (index, name) in input.weightings.iter().enumerate() {
        let weighting = match hashi_core::signal::FrequencyWeighting::from_name(name) {
            Some(weighting) if weighting != hashi_core::signal::FrequencyWeighting::None => weighting,
            _ => {
                return Err(context.error(
                    &format!("levels.weightings[{index}]"),
                    format!(
                        "`{name}`: use \"wk\" (ISO 2631-1, vertical), \"wd\" (horizontal) or \"jis_vertical\" (JIS C 1510 vertical characteristic)"
                    ),
                ));
            }
        };
        if settings.weightings.contains(&weighting) {
            return Err(context.error(&format!("levels.weightings[{index}]"), format!("`{name}` is given twice")));
        }
        settings.weightings.push(weighting);
    }
    Ok(settings)
}

/// A vehicle of the traffic as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleInput {
    /// Name used in outputs.
    pub name: String,
    /// Constant speed (km/h).
    pub speed_kmh: Option<f64>,
    /// A varying speed.
    pub speed: Option<SpeedInput>,
    /// Direction of travel (default `increasing`).
    #[serde(default)]
    pub direction: DirectionInput,
    /// x of the reference point at t = 0 (m).
    pub start_m: Option<f64>,
    /// When the front tyre reaches the bridge (s).
    pub entry_time_s: Option<f64>,
    /// Name of the vehicle this one follows.
    pub follows: Option<String>,
    /// Distance (m) from the leader's front tyre to this one's, at t = 0.
    pub headway_m: Option<f64>,
    /// The source's critical headway L_cr = n v T_i.
    pub critical_headway: Option<CriticalHeadwayInput>,
    /// y of the centre line (m, left positive).
    #[serde(default)]
    pub lateral_offset_m: f64,
    /// The model.
    pub model: VehicleModelInput,
}

/// A varying speed as written: a constant acceleration, or a table.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedInput {
    /// Speed at t = 0 (km/h), with `acceleration_m_per_s2`.
    pub initial_kmh: Option<f64>,
    /// Constant acceleration (m/s², negative for braking).
    pub acceleration_m_per_s2: Option<f64>,
    /// Rows of [time s, speed km/h], times increasing from 0.
    pub table: Option<Vec<[f64; 2]>>,
}

/// The direction of travel as written.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DirectionInput {
    /// Along +x.
    #[default]
    Increasing,
    /// Along −x.
    Decreasing,
}

/// The critical headway as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriticalHeadwayInput {
    /// The bridge mode i (1-based, in the retained modes).
    pub mode: usize,
    /// n, the number of periods (default 1).
    #[serde(default = "default_periods")]
    pub periods: f64,
}

fn default_periods() -> f64 {
    1.0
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
    /// A preset vehicle (`hashi vehicle --list`).
    Preset {
        /// Preset name.
        name: String,
    },
    /// A vehicle file, relative to the scenario file.
    File {
        /// Path.
        path: String,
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
    /// A measured profile instead of random roughness.
    pub profile: Option<ProfileInput>,
    /// Bumps.
    #[serde(default)]
    pub bumps: Vec<BumpInput>,
}

/// A measured road profile as written: a CSV file (header, then x in m in the scenario's axes
/// and one elevation column per track: left, then right; one column is used for both tracks),
/// read by [`crate::road_profile_file`].
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileInput {
    /// The CSV file, relative to the scenario file.
    pub path: String,
    /// Elevations in millimetres (default metres).
    #[serde(default)]
    pub millimetres: bool,
    /// Largest allowed gap between positions (m, default 1).
    #[serde(default = "default_gap")]
    pub max_gap_m: f64,
}

fn default_gap() -> f64 {
    1.0
}

fn default_spacing() -> f64 {
    0.01
}

impl Default for RoadInput {
    fn default() -> Self {
        RoadInput { spacing_m: default_spacing(), roughness: None, profile: None, bumps: Vec::new() }
    }
}

/// Roughness as written: an ISO 8608 class, or the source's power law (eq. 4.1).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoughnessInput {
    /// ISO 8608 class letter, A to H.
    pub iso_class: Option<String>,
    /// The source's S(W) = α / (W^n + β^n).
    pub power_law: Option<PowerLawInput>,
    /// Seed of the random profile.
    #[serde(default)]
    pub seed: u64,
    /// `identical` or `independent` tracks.
    #[serde(default = "default_tracks")]
    pub tracks: String,
}

/// The source's roughness PSD S(W) = α / (W^n + β^n), W in cycles/m.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowerLawInput {
    /// α in cm²/(cycle/m), the source's unit (0.001 in chapters 4 and 5).
    pub alpha_cm2_per_cycle_per_m: f64,
    /// β (cycles/m).
    pub beta_cycles_per_m: f64,
    /// n.
    pub exponent: f64,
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
    /// Road run (m) before the front tyre reaches the bridge, for vehicles placed by neither
    /// `start_m` nor `entry_time_s` nor `follows` (default 10 m).
    pub approach_m: Option<f64>,
    /// Time after the last tyre leaves the bridge (s).
    pub run_out_s: Option<f64>,
    /// Convective terms (default true).
    pub convective: Option<bool>,
    /// Time-integration scheme (default Newmark average acceleration).
    pub scheme: Option<SchemeInput>,
    /// Linear solver of each step (default Woodbury).
    pub solver: Option<SolverInput>,
    /// Tyre-road contact (default linear, the source's model).
    pub tyre_contact: Option<TyreContactInput>,
}

/// The tyre-road contact as written: `"linear"` (the source's model: the contact spring also
/// pulls, and a tyre in tension is reported) or `"unilateral"` (a tyre leaves the road instead
/// of pulling and lands again).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TyreContactInput {
    /// The contact spring acts in tension too.
    Linear,
    /// A tyre cannot pull: it lifts off and lands.
    Unilateral,
}

/// A time-integration scheme as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SchemeInput {
    /// Newmark (default β = 1/4, γ = 1/2).
    Newmark {
        /// β.
        #[serde(default = "default_beta")]
        beta: f64,
        /// γ.
        #[serde(default = "default_gamma")]
        gamma: f64,
    },
    /// HHT-α.
    Hht {
        /// α ∈ [−1/3, 0].
        alpha: f64,
    },
    /// Generalised-α.
    GeneralizedAlpha {
        /// ρ∞ ∈ [0, 1].
        spectral_radius: f64,
    },
}

fn default_beta() -> f64 {
    0.25
}

fn default_gamma() -> f64 {
    0.5
}

/// A step solver as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SolverInput {
    /// Woodbury identity (default; no keys but `kind`).
    Woodbury(NoKeys),
    /// Dense LU of the coupled matrix per step (reference; no keys but `kind`).
    Dense(NoKeys),
    /// The source's iterative scheme.
    Iterative {
        /// ε (default 1e-8).
        #[serde(default = "default_tolerance")]
        tolerance: f64,
        /// Iterations per step (default 50).
        #[serde(default = "default_iterations")]
        max_iterations: usize,
    },
}

fn default_tolerance() -> f64 {
    1e-8
}

fn default_iterations() -> usize {
    50
}

/// An output as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputInput {
    /// Name (a CSV column and a key of the summary).
    pub name: String,
    /// x of the deck point (m); not used by reactions.
    pub x_m: Option<f64>,
    /// y of the deck point (m).
    #[serde(default)]
    pub y_m: f64,
    /// `displacement`, `velocity` or `acceleration` (vertical, at a deck point), `reaction`,
    /// `bending_moment` or `shear_force` (beam bridges), or a deck resultant of a girder bridge
    /// (see [`DECK_RESULTANTS`] and [`Quantity::DeckResultant`]).
    #[serde(default = "default_quantity")]
    pub quantity: String,
    /// For reactions: the bearing line, 0 for the first (x = 0).
    pub support: Option<usize>,
    /// For reactions: `vertical` (default), `lateral` or `longitudinal`.
    pub direction: Option<String>,
    /// For reactions on girder bridges: the girder (0 for the one at the lowest y).
    pub girder: Option<usize>,
    /// A named output point of the bridge (e.g. the source's `V3`, `H1`) instead of a deck
    /// point; its `direction` (vertical default, lateral, longitudinal) is a global axis.
    pub point: Option<String>,
}

fn default_quantity() -> String {
    "displacement".into()
}

/// A validated vehicle model.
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
    /// A multibody vehicle (preset or file) as described and as assembled.
    Multibody {
        /// The description (bodies, suspensions, tyres), e.g. to scale masses and re-assemble.
        vehicle: Box<Vehicle>,
        /// Its assembled matrices and tyres.
        assembled: Box<AssembledVehicle>,
    },
}

impl VehicleModel {
    /// The transit view of the model.
    pub fn transit_vehicle(&self) -> TransitVehicle {
        match self {
            VehicleModel::MovingForce(load) => TransitVehicle::moving_force(*load),
            VehicleModel::SprungMass { mass, stiffness, damping } => {
                TransitVehicle::sprung_mass(*mass, *stiffness, *damping)
            }
            VehicleModel::Multibody { assembled, .. } => TransitVehicle::from_assembled(assembled),
        }
    }

    /// Names of the vehicle's DOFs (for history columns).
    pub fn dof_names(&self) -> Vec<String> {
        match self {
            VehicleModel::MovingForce(_) => Vec::new(),
            VehicleModel::SprungMass { .. } => vec!["bounce".into()],
            VehicleModel::Multibody { assembled, .. } => assembled.dofs.iter().map(|dof| dof.name.clone()).collect(),
        }
    }

    /// Names of the tyres.
    pub fn tyre_names(&self) -> Vec<String> {
        match self {
            VehicleModel::MovingForce(_) => vec!["force".into()],
            VehicleModel::SprungMass { .. } => vec!["tyre".into()],
            VehicleModel::Multibody { assembled, .. } => assembled.tyres.iter().map(|tyre| tyre.name.clone()).collect(),
        }
    }
}

/// Where a vehicle is at t = 0.
#[derive(Clone, Debug, PartialEq)]
pub enum Placement {
    /// Its reference point at x (m).
    Start(f64),
    /// Its front tyre reaches the bridge at this time (s).
    EntryTime(f64),
    /// Its front tyre `distance` behind the front tyre of vehicle `leader` (index).
    Follows {
        /// Leader index (earlier in the list).
        leader: usize,
        /// The headway.
        headway: Headway,
    },
}

/// A headway.
#[derive(Clone, Debug, PartialEq)]
pub enum Headway {
    /// Metres.
    Distance(f64),
    /// L_cr = n v T_i: mode i (0-based) of the retained modes, n periods, v this vehicle's
    /// speed at t = 0.
    Critical {
        /// Mode index (0-based).
        mode: usize,
        /// n.
        periods: f64,
    },
}

/// A validated vehicle of the traffic.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioVehicle {
    /// Name.
    pub name: String,
    /// Speed profile (m/s).
    pub speed: SpeedProfile,
    /// Direction.
    pub direction: Direction,
    /// Where it starts.
    pub placement: Placement,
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
    /// A support reaction (N, the force of the support on the bridge, + along the axis).
    Reaction,
    /// Vertical bending moment at a section of a beam bridge (N m, sagging positive).
    BendingMoment,
    /// Vertical shear force at a section of a beam bridge (N, positive when the part to the
    /// left of the section pushes the part to the right downward: V = R_A − loads to the left).
    ShearForce,
    /// Axial force at a section of a beam bridge or of a girder of a plane girder bridge (N,
    /// tension positive).
    AxialForce,
    /// A stress resultant of the deck shell under a deck point (girder bridges, and mesh
    /// bridges with a deck group), at the element's centre, in the deck's axes (x along the bridge, y across, z up): membrane
    /// forces (N/m, tension positive); plate moments (N m/m) positive when they put the deck's
    /// bottom face in tension (sagging), the twisting moment with the same sign change;
    /// transverse shear (N/m, quadrilaterals only) positive upward on a face whose outward
    /// normal is +x (or +y).
    DeckResultant(ShellResultant),
}

/// Scenario names of the deck resultants.
pub const DECK_RESULTANTS: [(&str, ShellResultant); 8] = [
    ("membrane_force_x", ShellResultant::MembraneForceX),
    ("membrane_force_y", ShellResultant::MembraneForceY),
    ("membrane_shear_force", ShellResultant::MembraneShearForce),
    ("plate_moment_x", ShellResultant::BendingMomentX),
    ("plate_moment_y", ShellResultant::BendingMomentY),
    ("twisting_moment", ShellResultant::TwistingMoment),
    ("plate_shear_x", ShellResultant::TransverseShearX),
    ("plate_shear_y", ShellResultant::TransverseShearY),
];

impl Quantity {
    /// The scenario's name of the quantity.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Displacement => "displacement",
            Quantity::Velocity => "velocity",
            Quantity::Acceleration => "acceleration",
            Quantity::Reaction => "reaction",
            Quantity::BendingMoment => "bending_moment",
            Quantity::ShearForce => "shear_force",
            Quantity::AxialForce => "axial_force",
            Quantity::DeckResultant(resultant) => {
                DECK_RESULTANTS.iter().find(|(_, r)| *r == resultant).map_or("deck_resultant", |(name, _)| name)
            }
        }
    }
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
    /// For reactions: where and in which direction.
    pub support: Option<ReactionAt>,
    /// For named points: the node and the global direction.
    pub node: Option<(NodeId, Dof)>,
    /// For section forces of beam bridges: the beam segment and its end (0 = A, 1 = B) whose
    /// end force gives the section force at the axis node nearest `x_m` (`x` is that node's x).
    pub section: Option<(usize, usize)>,
    /// For deck resultants: the index (into the model's shells) of the deck shell under the
    /// point.
    pub shell: Option<usize>,
    /// For section forces of a girder (plane girder bridges): the girder beam element (index
    /// into the model's beams) and its end (0 = A, 1 = B) at the girder's deck node nearest
    /// `x_m` (`x` is that node's x).
    pub member: Option<(usize, usize)>,
}

/// The bearing and direction of a reaction output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReactionAt {
    /// Bearing line (0 at the start of the bridge).
    pub line: usize,
    /// Bearing on the line (girder index, from the lowest y; 0 for a beam).
    pub girder: usize,
    /// The global direction.
    pub dof: Dof,
}

/// A validated road: synthesised over the range the traffic needs by [`RoadSpec::surface`].
#[derive(Clone, Debug, PartialEq)]
pub struct RoadSpec {
    /// Sample spacing (m).
    pub spacing: f64,
    /// Spectrum, seed and track correlation of the roughness, if any.
    pub roughness: Option<(RoadSpectrum, u64, TrackCorrelation)>,
    /// A measured profile (two tracks, resampled to `spacing`), if given instead.
    pub measured: Option<Profile>,
    /// Bumps.
    pub bumps: Vec<Bump>,
}

impl RoadSpec {
    /// The road surface over x ∈ [lower, upper] (m); an error gives the field at fault and the
    /// message. With roughness, the profile is generated over that range from the seed, so the
    /// same input always gives the same profile.
    pub fn surface(&self, lower: f64, upper: f64) -> Result<Surface, (&'static str, String)> {
        let road = self;
        let profile = match (&road.measured, &road.roughness) {
            (Some(measured), _) => {
                if measured.start_x_m() > lower || measured.end_x_m() < upper {
                    return Err((
                        "road.profile",
                        format!(
                            "the measured profile covers x = {:.2} to {:.2} m but the traffic needs {lower:.2} to {upper:.2} m \
                             (extend the profile, or shorten the approach and run-out)",
                            measured.start_x_m(),
                            measured.end_x_m()
                        ),
                    ));
                }
                measured.clone()
            }
            (None, None) => {
                Profile::flat(lower, upper, road.spacing, 2).map_err(|error| ("road", error.to_string()))?
            }
            (None, Some((spectrum, seed, tracks))) => {
                let band = FrequencyBand::new(0.011, 2.83_f64.min(0.5 / road.spacing))
                    .map_err(|error| ("road.spacing_m", error.to_string()))?;
                let parameters = RoughnessParameters {
                    spectrum: *spectrum,
                    band,
                    method: SynthesisMethod::InverseFft { amplitudes: Amplitudes::Rayleigh },
                    tracks: *tracks,
                    length_m: upper,
                    approach_length_m: -lower,
                    spacing_m: road.spacing,
                };
                generate_roughness(&parameters, *seed, 0).map_err(|error| ("road.roughness", error.to_string()))?
            }
        };
        Surface::new(profile, &road.bumps, None).map_err(|error| ("road", error.to_string()))
    }
}

/// A validated scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The file it came from (for messages).
    pub path: PathBuf,
    /// Title.
    pub title: String,
    /// The bridge (a continuous beam or a girder bridge).
    pub bridge: GeneratedBridge,
    /// Modes to retain (default: all below 30 Hz; when [`DefaultedSettings::modes`], the engine
    /// raises the cut-off to cover the run, see `docs/scenario-reference.toml`).
    pub selection: ModeSelection,
    /// Eigen-solver, from `[modes] method` (default automatic: dense up to 600 equations, else
    /// Lanczos).
    pub method: EigenMethod,
    /// Damping (default: 2 % in every mode).
    pub damping: ModalDamping,
    /// Traffic.
    pub vehicles: Vec<ScenarioVehicle>,
    /// The road.
    pub road: RoadSpec,
    /// Time step (s), if given.
    pub time_step: Option<f64>,
    /// Default approach (m) on the road before the bridge.
    pub approach: f64,
    /// Run-out (s).
    pub run_out: f64,
    /// Convective terms.
    pub convective: bool,
    /// Time-integration scheme.
    pub scheme: Scheme,
    /// Step solver.
    pub solver: StepSolver,
    /// Tyre-road contact.
    pub tyre_contact: ContactModel,
    /// Outputs.
    pub outputs: Vec<ScenarioOutput>,
    /// How the acceleration outputs' vibration levels are read (`[levels]`).
    pub levels: LevelSettings,
    /// Shortest bump length (m), for the automatic time step.
    pub shortest_bump: Option<f64>,
    /// Which settings were omitted and take their default (echoed in `summary.json`).
    pub defaulted: DefaultedSettings,
    /// `[design_loads]`, validated (defaults when absent).
    pub design_loads: crate::design_loads::DesignLoads,
}

/// The settings a scenario omitted, so that their defaults apply (every default is written in
/// `docs/scenario-reference.toml`; `summary.json` echoes the value used).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DefaultedSettings {
    /// `[modes]` gave neither `count` nor `up_to_hz`: the engine chooses the modes (the
    /// [`Scenario::selection`] of 30 Hz is only its starting cut-off; see
    /// `hashi_engine::transit_run::default_cut_off_hz`).
    pub modes: bool,
    /// `[damping]` was omitted: 2 % in every mode.
    pub damping: bool,
    /// `[analysis] approach_m` was omitted: 10 m.
    pub approach: bool,
    /// `[analysis] run_out_s` was omitted: 0.5 s.
    pub run_out: bool,
}

/// The fewest road samples over a bump's length (refused below: the bump is not resolved, and
/// at a spacing at or above its length it vanishes from the sampled profile).
pub const MIN_SAMPLES_PER_BUMP: f64 = 10.0;

/// The fewest time steps per period of the highest retained mode, and per bump passage, below
/// which a run is refused: fewer than 2 per period put the mode above the Nyquist frequency of
/// the histories, and a bump crossed in fewer than 4 steps is not a pulse any more but a few
/// samples of it (the results would be meaningless, not merely inaccurate).
pub const MIN_STEPS_PER_PERIOD: f64 = 2.0;
/// See [`MIN_STEPS_PER_PERIOD`].
pub const MIN_STEPS_PER_BUMP: f64 = 4.0;
/// Fewer time steps than this per period of the highest mode, or per bump passage, give a
/// warning (the response is resolved, but inaccurately); the automatic step gives 20 and 10.
pub const ADVISED_STEPS: f64 = 10.0;

/// Validates a `[road]` table into a [`RoadSpec`] and the shortest bump length (m, for the
/// automatic time step); errors name the field.
pub fn validate_road(context: &Context<'_>, road: &RoadInput) -> Result<(RoadSpec, Option<f64>), InputError> {
    if !(road.spacing_m.is_finite() && road.spacing_m > 0.0) {
        return Err(context.error("road.spacing_m", "must be positive"));
    }
    let measured = match &road.profile {
        None => None,
        Some(_) if road.roughness.is_some() => {
            return Err(context.error("road.profile", "give `roughness` or `profile`, not both"));
        }
        Some(input) => Some(measured_profile(context, input, road.spacing_m)?),
    };
    let roughness = match &road.roughness {
        None => None,
        Some(roughness) => {
            let spectrum = match (&roughness.iso_class, &roughness.power_law) {
                (Some(letter_input), None) => {
                    let letter = letter_input.trim().to_ascii_uppercase();
                    let class = IsoClass::ALL
                        .into_iter()
                        .find(|class| class.letter().to_string() == letter)
                        .ok_or_else(|| {
                            context.error(
                                "road.roughness.iso_class",
                                format!("`{letter_input}` is not an ISO 8608 class (A to H)"),
                            )
                        })?;
                    RoadSpectrum::iso_class(class)
                }
                (None, Some(law)) => RoadSpectrum::source_power_law(
                    SpectralAlpha::SquareCentimetresPerCyclePerMetre(law.alpha_cm2_per_cycle_per_m),
                    law.beta_cycles_per_m,
                    law.exponent,
                )
                .map_err(|error| context.error("road.roughness.power_law", error.to_string()))?,
                _ => {
                    return Err(context.error("road.roughness", "give exactly one of `iso_class` and `power_law`"));
                }
            };
            let tracks = match roughness.tracks.as_str() {
                "identical" => TrackCorrelation::Identical,
                "independent" => TrackCorrelation::Independent,
                other => {
                    return Err(
                        context.error("road.roughness.tracks", format!("`{other}`: use `identical` or `independent`"))
                    );
                }
            };
            Some((spectrum, roughness.seed, tracks))
        }
    };
    let mut bumps = Vec::new();
    let mut shortest_bump: Option<f64> = None;
    for (index, bump) in road.bumps.iter().enumerate() {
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
    if let Some(shortest) = shortest_bump {
        for (index, bump) in road.bumps.iter().enumerate().filter(|(_, bump)| bump.shape != "step") {
            let samples = bump.length_m / road.spacing_m;
            if samples < MIN_SAMPLES_PER_BUMP * (1.0 - 1e-9) {
                return Err(context.error(
                    "road.spacing_m",
                    format!(
                        "{} m leaves {samples:.2} road samples over bump {index} ({} m long): at least \
                         {MIN_SAMPLES_PER_BUMP} are needed to resolve a bump (at or above its length it vanishes \
                         from the profile); use spacing_m <= {} m",
                        road.spacing_m,
                        bump.length_m,
                        shortest / MIN_SAMPLES_PER_BUMP
                    ),
                ));
            }
        }
    }

    Ok((RoadSpec { spacing: road.spacing_m, roughness, measured, bumps }, shortest_bump))
}

/// Reads and validates a scenario file.
pub fn load_scenario(path: &Path) -> Result<Scenario, InputError> {
    let source = crate::error::read_input(path)?;
    parse_scenario(path, &source)
}

/// The half-width (m) of a beam bridge's deck, whose model has no width: a beam bridge's deck
/// is taken as |y| <= 10 m about its axis (a 20 m deck: four 3.5 m lanes and shoulders), and
/// every tyre path and deck output must lie on it. (The beam's twist θx gives w + y θx at a
/// point off the axis; it is a rigid cross-section, meaningful only on the deck.)
pub const BEAM_DECK_HALF_WIDTH_M: f64 = 10.0;

/// Where tyres may run and deck outputs may lie across a bridge (m, global y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeckWidth {
    /// The y range (m) of tyre paths: the carriageway if one is given, else the deck.
    pub carriageway: (f64, f64),
    /// The y range (m) of the deck (for outputs).
    pub deck: (f64, f64),
    /// How the range was found (for messages).
    pub rule: &'static str,
}

/// The y ranges of a bridge's deck: a beam bridge's assumed |y| <= [`BEAM_DECK_HALF_WIDTH_M`];
/// a girder bridge's deck grid and carriageway; a mesh's deck shells (all nodes without a deck
/// group) and its carriageway.
pub fn deck_width(bridge: &GeneratedBridge) -> DeckWidth {
    match bridge {
        GeneratedBridge::Beam(_) => DeckWidth {
            carriageway: (-BEAM_DECK_HALF_WIDTH_M, BEAM_DECK_HALF_WIDTH_M),
            deck: (-BEAM_DECK_HALF_WIDTH_M, BEAM_DECK_HALF_WIDTH_M),
            rule: "a beam bridge has no width; its deck is taken as |y| <= 10 m about the axis",
        },
        GeneratedBridge::Girder(girder) => {
            let stations = &girder.y_stations;
            let deck = (stations.first().copied().unwrap_or(0.0), stations.last().copied().unwrap_or(0.0));
            DeckWidth {
                carriageway: (girder.carriageway[0], girder.carriageway[1]),
                deck,
                rule: "the girder bridge's deck (its carriageway for tyres)",
            }
        }
        GeneratedBridge::Mesh(mesh) => {
            let (lower, upper) = bridge
                .deck_nodes()
                .iter()
                .map(|node| mesh.model.position(*node)[1])
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), y| (low.min(y), high.max(y)));
            let carriageway = mesh.carriageway.map_or((lower, upper), |[low, high]| (low, high));
            DeckWidth {
                carriageway,
                deck: (lower, upper),
                rule: "the y extent of the mesh's deck shells (its carriageway for tyres)",
            }
        }
    }
}

/// Checks that every tyre of every vehicle runs on the deck across the bridge (see
/// [`deck_width`]); the error names the vehicle's `lateral_offset_m`.
pub fn check_vehicles_on_deck(
    bridge: &GeneratedBridge,
    vehicles: &[ScenarioVehicle],
    error: &dyn Fn(&str, String) -> InputError,
) -> Result<(), InputError> {
    let width = deck_width(bridge);
    let (lower, upper) = width.carriageway;
    for (index, vehicle) in vehicles.iter().enumerate() {
        let transit = vehicle.model.transit_vehicle();
        let sign = vehicle.direction.sign();
        for (tyre_index, tyre) in transit.tyres.iter().enumerate() {
            let y = vehicle.lateral_offset + sign * tyre.lateral_position;
            if !(y >= lower - 1e-9 && y <= upper + 1e-9) {
                let tyre_name = vehicle.model.tyre_names().get(tyre_index).cloned().unwrap_or_default();
                return Err(error(
                    &format!("vehicles[{index}].lateral_offset_m"),
                    format!(
                        "with lateral offset {} m, tyre `{tyre_name}` runs at y = {y} m, off the deck: tyres must \
                         run within y = {lower} to {upper} m ({})",
                        vehicle.lateral_offset, width.rule
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// The form of a name in history columns, summary keys and plot file names: ASCII letters,
/// digits, `-` and `_` kept, anything else `_` (so `P 1` and `P_1` are the same).
pub fn sanitised_name(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}

/// The SI unit of a quantity named as in the scenario file (`"displacement"` is `m`, a reaction
/// `N`, a plate moment `N m/m`, ...); `-` for a name it does not know.
pub fn quantity_unit(quantity: &str) -> &'static str {
    match quantity {
        "displacement" => "m",
        "velocity" => "m/s",
        "acceleration" => "m/s²",
        "reaction" | "shear_force" | "axial_force" => "N",
        "bending_moment" => "N m",
        "plate_moment_x" | "plate_moment_y" | "twisting_moment" => "N m/m",
        "membrane_force_x" | "membrane_force_y" | "membrane_shear_force" | "plate_shear_x" | "plate_shear_y" => "N/m",
        _ => "-",
    }
}

/// Refuses an empty name, and one equal to an earlier name once sanitised ([`sanitised_name`]):
/// the two would share a column of `histories.csv` or `samples.csv` and a plot file.
pub fn check_name<'a>(
    context: &Context<'_>,
    field: &str,
    name: &str,
    earlier: impl Iterator<Item = &'a str>,
    what: &str,
) -> Result<(), InputError> {
    if name.trim().is_empty() {
        return Err(context.error(field, format!("a {what} needs a name that is not empty")));
    }
    let sanitised = sanitised_name(name);
    for (index, other) in earlier.enumerate() {
        if sanitised_name(other) == sanitised {
            let how = if other == name {
                "is used twice".to_string()
            } else {
                format!(
                    "is the same as {what} {index}'s `{other}` in columns and file names, where both are \
                     `{sanitised}` (letters, digits, - and _ are kept, anything else becomes _)"
                )
            };
            return Err(context.error(field, format!("the name `{name}` {how}: give each {what} a distinct name")));
        }
    }
    Ok(())
}

/// Refuses a name that is not identifier-like: ASCII letters, digits, `_`, `-` and `.` only,
/// so that it is one CSV cell, one JSON key, one file name and one Python attribute path as
/// written (an output named `P 1` or `a,b` would be changed or split in those).
pub fn check_identifier(context: &Context<'_>, field: &str, name: &str, what: &str) -> Result<(), InputError> {
    match name.chars().find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))) {
        Some(bad) => Err(context.error(
            field,
            format!(
                "the name `{name}` of {what} has `{bad}`: use ASCII letters, digits, `_`, `-` and `.` only (it names a \
                 column of histories.csv and samples.csv, a summary key and plot files)"
            ),
        )),
        None => Ok(()),
    }
}

/// The columns of `histories.csv` each output and vehicle makes (as `run_transit` names them),
/// with the field of the name that makes it: an output, `_static` for displacements and
/// internal forces, `_static`, `_quasi_static` and `_inertia` for reactions; per vehicle each
/// tyre's load and each DOF with its acceleration.
fn history_columns(outputs: &[ScenarioOutput], vehicles: &[ScenarioVehicle]) -> Vec<(String, String)> {
    let mut columns = Vec::new();
    for (index, output) in outputs.iter().enumerate() {
        let field = format!("outputs[{index}].name");
        let internal_force = output.section.is_some() || output.member.is_some() || output.shell.is_some();
        let suffixes: &[&str] = if output.support.is_some() {
            &["", "_static", "_quasi_static", "_inertia"]
        } else if internal_force || output.quantity == Quantity::Displacement {
            &["", "_static"]
        } else {
            &[""]
        };
        columns.extend(suffixes.iter().map(|suffix| (format!("{}{suffix}", output.name), field.clone())));
    }
    for (index, vehicle) in vehicles.iter().enumerate() {
        let field = format!("vehicles[{index}].name");
        let prefix = vehicle.name.replace([' ', ','], "_");
        for tyre in 0..vehicle.model.tyre_names().len() {
            columns.push((format!("{prefix}_tyre{tyre}_load_n"), field.clone()));
        }
        for dof in vehicle.model.dof_names() {
            let dof = dof.replace([' ', ','], "_");
            columns.push((format!("{prefix}_{dof}"), field.clone()));
            columns.push((format!("{prefix}_{dof}_acceleration"), field.clone()));
        }
    }
    columns
}

/// Refuses two columns of `histories.csv` with one name once sanitised (an output
/// `midspan_static` beside output `midspan`'s static counterpart), at the later name.
fn check_history_columns(
    context: &Context<'_>,
    outputs: &[ScenarioOutput],
    vehicles: &[ScenarioVehicle],
) -> Result<(), InputError> {
    let mut seen: std::collections::BTreeMap<String, String> = std::collections::BTreeMap::new();
    for (column, field) in history_columns(outputs, vehicles) {
        if let Some(first) = seen.insert(sanitised_name(&column), column.clone()) {
            return Err(context.error(
                &field,
                format!(
                    "the history columns `{first}` and `{column}` would have one name: rename the output or vehicle \
                     (outputs add `_static`, `_quasi_static` and `_inertia`; vehicles `_tyreN_load_n` and their \
                     DOFs' names)"
                ),
            ));
        }
    }
    Ok(())
}

fn positive(context: &Context<'_>, field: &str, value: f64) -> Result<f64, InputError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(context.error(field, format!("must be positive, got {value}")))
    }
}

fn speed_profile(
    context: &Context<'_>,
    vehicle: &VehicleInput,
    field: &dyn Fn(&str) -> String,
) -> Result<SpeedProfile, InputError> {
    match (vehicle.speed_kmh, &vehicle.speed) {
        (Some(speed), None) => Ok(SpeedProfile::Constant(positive(context, &field("speed_kmh"), speed)? / 3.6)),
        (None, Some(input)) => match (input.initial_kmh, input.acceleration_m_per_s2, &input.table) {
            (Some(initial), Some(acceleration), None) => {
                let initial = positive(context, &field("speed.initial_kmh"), initial)? / 3.6;
                if !acceleration.is_finite() {
                    return Err(context.error(&field("speed.acceleration_m_per_s2"), "must be a finite number"));
                }
                Ok(SpeedProfile::ConstantAcceleration { initial_speed: initial, acceleration })
            }
            (None, None, Some(table)) => {
                if table.is_empty() {
                    return Err(context.error(&field("speed.table"), "needs at least one [time_s, speed_kmh] row"));
                }
                let mut rows = Vec::with_capacity(table.len());
                for (row, [time, speed]) in table.iter().enumerate() {
                    let previous = rows.last().map_or(-1.0, |r: &(f64, f64)| r.0);
                    if !(time.is_finite() && *time >= 0.0 && *time > previous) {
                        return Err(context.error(
                            &field(&format!("speed.table[{row}]")),
                            format!("times must be zero or positive and increasing, got {time} s"),
                        ));
                    }
                    if !(speed.is_finite() && *speed >= 0.0) {
                        return Err(context.error(
                            &field(&format!("speed.table[{row}]")),
                            format!("speeds must be zero or positive, got {speed} km/h"),
                        ));
                    }
                    rows.push((*time, speed / 3.6));
                }
                if rows[0].1 <= 0.0 {
                    return Err(context.error(&field("speed.table[0]"), "the speed at the start must be positive"));
                }
                Ok(SpeedProfile::Table(rows))
            }
            _ => Err(context.error(
                &field("speed"),
                "give either `initial_kmh` and `acceleration_m_per_s2`, or `table` ([[time_s, speed_kmh], ...])",
            )),
        },
        (Some(_), Some(_)) => Err(context.error(&field("speed"), "give `speed_kmh` or `speed`, not both")),
        (None, None) => Err(context.error(&field("name"), "the vehicle needs `speed_kmh` or `speed`")),
    }
}

/// A vehicle's model from its `model` entry (a preset name, a vehicle file, or an inline
/// table); `field` names a key of this vehicle for located errors.
pub fn vehicle_model(
    context: &Context<'_>,
    input: &VehicleModelInput,
    field: &dyn Fn(&str) -> String,
) -> Result<VehicleModel, InputError> {
    let assembled = |vehicle: hashi_core::vehicle::Vehicle, name: &str| {
        hashi_core::vehicle::assemble(&vehicle)
            .map(|assembled| VehicleModel::Multibody { vehicle: Box::new(vehicle), assembled: Box::new(assembled) })
            .map_err(|error| context.error(&field(name), error.to_string()))
    };
    match input {
        VehicleModelInput::MovingForce { load_n } => {
            Ok(VehicleModel::MovingForce(positive(context, &field("model.load_n"), *load_n)?))
        }
        VehicleModelInput::SprungMass { mass_kg, stiffness_n_per_m, damping_n_s_per_m } => {
            let mass = positive(context, &field("model.mass_kg"), *mass_kg)?;
            let stiffness = positive(context, &field("model.stiffness_n_per_m"), *stiffness_n_per_m)?;
            if !(damping_n_s_per_m.is_finite() && *damping_n_s_per_m >= 0.0) {
                return Err(context.error(
                    &field("model.damping_n_s_per_m"),
                    format!("must be zero or positive, got {damping_n_s_per_m}"),
                ));
            }
            Ok(VehicleModel::SprungMass { mass, stiffness, damping: *damping_n_s_per_m })
        }
        VehicleModelInput::Preset { name } => {
            let vehicle = hashi_core::vehicle::preset(name).map_err(|_| {
                let names: Vec<&str> = hashi_core::vehicle::PRESETS.iter().map(|p| p.name).collect();
                context.error(&field("model.name"), format!("no preset `{name}`; presets: {}", names.join(", ")))
            })?;
            assembled(vehicle, "model.name")
        }
        VehicleModelInput::File { path } => {
            let resolved = context.file.parent().unwrap_or(Path::new(".")).join(path);
            let vehicle = crate::vehicle_file::load_vehicle_file(&resolved)?;
            assembled(vehicle, "model.path")
        }
    }
}

/// Parses and validates scenario text; `path` is used in error messages and to resolve
/// vehicle files.
pub fn parse_scenario(path: &Path, source: &str) -> Result<Scenario, InputError> {
    let file: ScenarioFile = crate::error::parse_toml(path, source)?;
    let context = Context { file: path, source };
    let (bridge, selection, damping) =
        validate_model_bridge(&context, &file.bridge, &file.modes, file.damping.as_ref())?;
    let damping_defaulted = damping.is_none();
    if file.vehicles.is_empty() {
        return Err(context.error("vehicles", "at least one [[vehicles]] entry is needed"));
    }
    let approach_defaulted = file.analysis.approach_m.is_none();
    let approach = file.analysis.approach_m.unwrap_or(10.0);
    if !(approach.is_finite() && approach >= 0.0) {
        return Err(context.error("analysis.approach_m", "must be zero or positive"));
    }
    let mut vehicles: Vec<ScenarioVehicle> = Vec::new();
    for (index, vehicle) in file.vehicles.iter().enumerate() {
        let field = |name: &str| format!("vehicles[{index}].{name}");
        check_name(&context, &field("name"), &vehicle.name, vehicles.iter().map(|v| v.name.as_str()), "vehicle")?;
        let speed = speed_profile(&context, vehicle, &field)?;
        let direction = match vehicle.direction {
            DirectionInput::Increasing => Direction::Increasing,
            DirectionInput::Decreasing => Direction::Decreasing,
        };
        if !vehicle.lateral_offset_m.is_finite() {
            return Err(context.error(&field("lateral_offset_m"), "must be a finite number"));
        }
        let placement = match (vehicle.start_m, vehicle.entry_time_s, &vehicle.follows) {
            (Some(start), None, None) => {
                if !start.is_finite() {
                    return Err(context.error(&field("start_m"), "must be a finite number"));
                }
                Placement::Start(start)
            }
            (None, Some(time), None) => {
                if !(time.is_finite() && time >= 0.0) {
                    return Err(context.error(&field("entry_time_s"), format!("must be zero or positive, got {time}")));
                }
                Placement::EntryTime(time)
            }
            (None, None, Some(leader_name)) => {
                let leader = vehicles.iter().position(|v| &v.name == leader_name).ok_or_else(|| {
                    context.error(
                        &field("follows"),
                        format!("no vehicle `{leader_name}` before this one (a leader must come first)"),
                    )
                })?;
                if vehicles[leader].direction != direction {
                    return Err(context.error(&field("follows"), "a follower must travel in its leader's direction"));
                }
                let headway = match (vehicle.headway_m, &vehicle.critical_headway) {
                    (Some(distance), None) => Headway::Distance(positive(&context, &field("headway_m"), distance)?),
                    (None, Some(critical)) => {
                        if critical.mode == 0 {
                            return Err(context.error(&field("critical_headway.mode"), "modes are numbered from 1"));
                        }
                        let periods = positive(&context, &field("critical_headway.periods"), critical.periods)?;
                        Headway::Critical { mode: critical.mode - 1, periods }
                    }
                    _ => {
                        return Err(context.error(
                            &field("follows"),
                            "a follower needs exactly one of `headway_m` and `critical_headway`",
                        ));
                    }
                };
                Placement::Follows { leader, headway }
            }
            // Default: the front tyre runs `approach_m` on the road first.
            (None, None, None) => Placement::EntryTime(speed.time_to_travel(approach).unwrap_or(0.0)),
            _ => {
                return Err(
                    context.error(&field("name"), "give at most one of `start_m`, `entry_time_s` and `follows`")
                );
            }
        };
        if !matches!(placement, Placement::Follows { .. })
            && (vehicle.headway_m.is_some() || vehicle.critical_headway.is_some())
        {
            return Err(context.error(&field("name"), "`headway_m` and `critical_headway` need `follows`"));
        }
        let model = vehicle_model(&context, &vehicle.model, &field)?;
        vehicles.push(ScenarioVehicle {
            name: vehicle.name.clone(),
            speed,
            direction,
            placement,
            lateral_offset: vehicle.lateral_offset_m,
            model,
        });
    }

    check_vehicles_on_deck(&bridge, &vehicles, &|field, message| context.error(field, message))?;

    let analysis = &file.analysis;
    if let Some(step) = analysis.time_step_s {
        positive(&context, "analysis.time_step_s", step)?;
    }
    let run_out_defaulted = analysis.run_out_s.is_none();
    let run_out = analysis.run_out_s.unwrap_or(0.5);
    if !(run_out.is_finite() && run_out >= 0.0) {
        return Err(context.error("analysis.run_out_s", "must be zero or positive"));
    }
    let scheme = match analysis.scheme.clone().unwrap_or(SchemeInput::Newmark { beta: 0.25, gamma: 0.5 }) {
        SchemeInput::Newmark { beta, gamma } => Scheme::Newmark { beta, gamma },
        SchemeInput::Hht { alpha } => {
            if !(-1.0 / 3.0..=0.0).contains(&alpha) {
                return Err(context.error("analysis.scheme.alpha", format!("must lie in [-1/3, 0], got {alpha}")));
            }
            Scheme::Hht { alpha }
        }
        SchemeInput::GeneralizedAlpha { spectral_radius } => {
            if !(0.0..=1.0).contains(&spectral_radius) {
                return Err(context
                    .error("analysis.scheme.spectral_radius", format!("must lie in [0, 1], got {spectral_radius}")));
            }
            Scheme::GeneralizedAlpha { spectral_radius }
        }
    };
    if let Scheme::Newmark { beta, gamma } = scheme
        && !(beta > 0.0 && gamma >= 0.5 && beta.is_finite() && gamma.is_finite())
    {
        return Err(context.error("analysis.scheme", "Newmark needs beta > 0 and gamma >= 1/2"));
    }
    let solver = match analysis.solver.clone().unwrap_or(SolverInput::Woodbury(NoKeys)) {
        SolverInput::Woodbury(_) => StepSolver::Woodbury,
        SolverInput::Dense(_) => StepSolver::Dense,
        SolverInput::Iterative { tolerance, max_iterations } => {
            positive(&context, "analysis.solver.tolerance", tolerance)?;
            if max_iterations == 0 {
                return Err(context.error("analysis.solver.max_iterations", "must be at least 1"));
            }
            StepSolver::Iterative { tolerance, max_iterations }
        }
    };

    let (road, shortest_bump) = validate_road(&context, &file.road)?;
    let levels = validate_levels(&context, &file.levels)?;

    let mut outputs = Vec::new();
    let (first, last) = bridge.deck_x_range();
    for (index, output) in file.outputs.iter().enumerate() {
        let field = |name: &str| format!("outputs[{index}].{name}");
        let quantity = match output.quantity.as_str() {
            "displacement" => Quantity::Displacement,
            "velocity" => Quantity::Velocity,
            "acceleration" => Quantity::Acceleration,
            "reaction" => Quantity::Reaction,
            "bending_moment" => Quantity::BendingMoment,
            "shear_force" => Quantity::ShearForce,
            "axial_force" => Quantity::AxialForce,
            other => match DECK_RESULTANTS.iter().find(|(name, _)| *name == other) {
                Some((_, resultant)) => Quantity::DeckResultant(*resultant),
                None => {
                    let resultants: Vec<&str> = DECK_RESULTANTS.iter().map(|(name, _)| *name).collect();
                    return Err(context.error(
                        &field("quantity"),
                        format!(
                            "`{other}`: use displacement, velocity, acceleration, reaction, bending_moment, \
                             shear_force, axial_force or a deck resultant ({})",
                            resultants.join(", ")
                        ),
                    ));
                }
            },
        };
        let mut section = None;
        let mut shell = None;
        let mut member = None;
        let mut node_output = None;
        let mut point_y = None;
        let (x, support) = if quantity == Quantity::Reaction {
            let lines = bridge.support_positions().len();
            let support = output.support.ok_or_else(|| {
                context.error(&field("quantity"), format!("a reaction needs `support` (0 to {})", lines - 1))
            })?;
            if support >= lines {
                return Err(context.error(
                    &field("support"),
                    format!("the bridge has {lines} bearing lines, numbered 0 to {}", lines - 1),
                ));
            }
            let dof = match output.direction.as_deref().unwrap_or("vertical") {
                "vertical" => Dof::TranslationZ,
                "lateral" => Dof::TranslationY,
                "longitudinal" => Dof::TranslationX,
                other => {
                    return Err(
                        context.error(&field("direction"), format!("`{other}`: use vertical, lateral or longitudinal"))
                    );
                }
            };
            let bearings = bridge.bearings_per_line();
            let girder = output.girder.unwrap_or(0);
            if girder >= bearings {
                return Err(context.error(
                    &field("girder"),
                    format!("each bearing line has {bearings} bearings, numbered 0 to {}", bearings - 1),
                ));
            }
            (bridge.support_positions()[support], Some(ReactionAt { line: support, girder, dof }))
        } else if let Some(point) = &output.point {
            let (found, names): (Option<NodeId>, Vec<&str>) = match &bridge {
                GeneratedBridge::Girder(girder) => {
                    (girder.output_point(point), girder.output_points.keys().map(String::as_str).collect())
                }
                GeneratedBridge::Mesh(mesh) => {
                    (mesh.output_point(point), mesh.output_points.keys().map(String::as_str).collect())
                }
                GeneratedBridge::Beam(_) => {
                    return Err(
                        context.error(&field("point"), "named points exist on girder and mesh bridges only; give x_m")
                    );
                }
            };
            if output.x_m.is_some() {
                return Err(context.error(&field("point"), "give `point` or `x_m`, not both"));
            }
            let node = found.ok_or_else(|| {
                let listed = if names.is_empty() { "no named points".to_string() } else { names.join(", ") };
                context.error(&field("point"), format!("no output point `{point}`; the bridge has {listed}"))
            })?;
            let dof = direction_dof(&context, &field("direction"), output.direction.as_deref())?;
            if quantity == Quantity::Reaction || output.support.is_some() || output.girder.is_some() {
                return Err(context.error(&field("point"), "a named point has no reaction; use `support`"));
            }
            node_output = Some((node, dof));
            let position = bridge.model().position(node);
            point_y = Some(position[1]);
            (position[0], None)
        } else {
            let x = output.x_m.ok_or_else(|| context.error(&field("name"), "a deck output needs `x_m` or `point`"))?;
            if !(x >= first && x <= last) {
                return Err(context.error(&field("x_m"), format!("{x} m is off the deck ({first} to {last} m)")));
            }
            let section_force =
                matches!(quantity, Quantity::BendingMoment | Quantity::ShearForce | Quantity::AxialForce);
            let girder_section = section_force && matches!(bridge, GeneratedBridge::Girder(_));
            if output.support.is_some() || output.direction.is_some() || (output.girder.is_some() && !girder_section) {
                return Err(context.error(
                    &field("name"),
                    "`support`, `girder` and `direction` are for reactions, points and girder section forces",
                ));
            }
            if let (true, GeneratedBridge::Girder(girder)) = (section_force, &bridge) {
                let (beam, end, node_x) = girder_member(&context, &field, girder, output.girder, x)?;
                member = Some((beam, end));
                (node_x, None)
            } else if section_force {
                let GeneratedBridge::Beam(beam) = &bridge else {
                    return Err(context.error(
                        &field("quantity"),
                        "section forces exist on beam bridges and on the girders of plane girder bridges",
                    ));
                };
                let positions: Vec<f64> = beam.axis_nodes.iter().map(|n| beam.model.position(*n)[0]).collect();
                let nearest = positions
                    .iter()
                    .enumerate()
                    .min_by(|a, b| (a.1 - x).abs().total_cmp(&(b.1 - x).abs()))
                    .map_or(0, |(index, _)| index);
                section = Some(if nearest == 0 { (0, 0) } else { (nearest - 1, 1) });
                (positions[nearest], None)
            } else if let Quantity::DeckResultant(resultant) = quantity {
                let Some(deck_shells) = bridge.deck_shells() else {
                    return Err(context.error(
                        &field("quantity"),
                        "deck resultants need a shell deck (a girder bridge, or a mesh with a deck group)",
                    ));
                };
                let model = bridge.model();
                let found = shell_containing_point(model, deck_shells, x, output.y_m).ok_or_else(|| {
                    context.error(&field("y_m"), format!("no deck shell under ({x}, {}) m", output.y_m))
                })?;
                let transverse_shear =
                    matches!(resultant, ShellResultant::TransverseShearX | ShellResultant::TransverseShearY);
                if transverse_shear && !matches!(model.shells[found].nodes, ShellNodes::Quad(_)) {
                    return Err(context.error(
                        &field("quantity"),
                        "the deck shell there is a triangle (a Kirchhoff plate): it has no transverse shear",
                    ));
                }
                shell = Some(found);
                (x, None)
            } else {
                (x, None)
            }
        };
        if !output.y_m.is_finite() {
            return Err(context.error(&field("y_m"), "must be a finite number"));
        }
        if node_output.is_none() && support.is_none() {
            let width = deck_width(&bridge);
            let (lower, upper) = width.deck;
            if !(output.y_m >= lower - 1e-9 && output.y_m <= upper + 1e-9) {
                return Err(context.error(
                    &field("y_m"),
                    format!(
                        "{} m is off the deck: outputs must lie within y = {lower} to {upper} m ({})",
                        output.y_m, width.rule
                    ),
                ));
            }
            if let (GeneratedBridge::Mesh(_), Some(deck_shells)) = (&bridge, bridge.deck_shells())
                && shell_containing_point(bridge.model(), deck_shells, x, output.y_m).is_none()
            {
                return Err(context.error(
                    &field("y_m"),
                    format!("({x}, {}) m is on no deck shell of the mesh: an output must lie on the deck", output.y_m),
                ));
            }
        }
        check_identifier(&context, &field("name"), &output.name, "an output")?;
        check_name(
            &context,
            &field("name"),
            &output.name,
            outputs.iter().map(|o: &ScenarioOutput| o.name.as_str()),
            "output",
        )?;
        let y = point_y.unwrap_or(output.y_m);
        outputs.push(ScenarioOutput {
            name: output.name.clone(),
            x,
            y,
            quantity,
            support,
            node: node_output,
            section,
            shell,
            member,
        });
    }
    check_history_columns(&context, &outputs, &vehicles)?;
    let design_loads = crate::design_loads::validate_design_loads(&context, file.design_loads.as_ref(), &bridge)?;
    Ok(Scenario {
        path: path.to_path_buf(),
        title: file.title,
        bridge,
        selection: selection.unwrap_or(ModeSelection::UpToFrequency(30.0)),
        method: file.modes.method.into(),
        damping: damping.unwrap_or(ModalDamping::Uniform(0.02)),
        vehicles,
        road,
        time_step: analysis.time_step_s,
        approach,
        run_out,
        convective: analysis.convective.unwrap_or(true),
        scheme,
        solver,
        tyre_contact: match analysis.tyre_contact {
            None | Some(TyreContactInput::Linear) => ContactModel::Linear,
            Some(TyreContactInput::Unilateral) => ContactModel::Unilateral,
        },
        outputs,
        levels,
        shortest_bump,
        defaulted: DefaultedSettings {
            modes: selection.is_none(),
            damping: damping_defaulted,
            approach: approach_defaulted,
            run_out: run_out_defaulted,
        },
        design_loads,
    })
}

/// Reads, checks and resamples a measured profile ([`crate::road_profile_file`]); errors name
/// the CSV file, its line, column and field.
fn measured_profile(context: &Context<'_>, input: &ProfileInput, spacing: f64) -> Result<Profile, InputError> {
    let path = context.file.parent().unwrap_or(Path::new(".")).join(&input.path);
    let located = |message: String| InputError { file: path.clone(), line: None, column: None, field: None, message };
    let text = crate::limits::read_text_checked(&path, crate::limits::MAX_DATA_BYTES)?;
    if !(input.max_gap_m.is_finite() && input.max_gap_m > 0.0) {
        return Err(context.error("road.profile.max_gap_m", "must be positive"));
    }
    let options = CsvProfileOptions {
        max_gap_m: input.max_gap_m,
        elevation_unit: if input.millimetres { ElevationUnit::Millimetre } else { ElevationUnit::Metre },
    };
    let measured = parse_road_profile(&path, &text, &options)?;
    let resampled = measured.resample(spacing).map_err(|error| located(error.to_string()))?;
    let tracks = resampled.tracks();
    let (left, right) = match tracks.len() {
        1 => (tracks[0].clone(), tracks[0].clone()),
        _ => (tracks[0].clone(), tracks[1].clone()),
    };
    Profile::new(resampled.start_x_m(), spacing, vec!["left".into(), "right".into()], vec![left, right])
        .map_err(|error| located(error.to_string()))
}

/// The girder beam element and end at girder `girder`'s deck node nearest `x` (m): the element
/// to the left of the node (its end B), or for the first node the element to its right (end A);
/// also the node's x (m).
fn girder_member(
    context: &Context<'_>,
    field: &dyn Fn(&str) -> String,
    bridge: &GirderBridgeModel,
    girder: Option<usize>,
    x: f64,
) -> Result<(usize, usize, f64), InputError> {
    let count = bridge.girder_nodes.len();
    let girder = girder.ok_or_else(|| {
        context.error(&field("girder"), format!("a girder section force needs `girder` (0 to {})", count - 1))
    })?;
    let nodes = bridge.girder_nodes.get(girder).ok_or_else(|| {
        context.error(&field("girder"), format!("the bridge has {count} girders, numbered 0 to {}", count - 1))
    })?;
    if bridge.fidelity != Fidelity::Plane {
        return Err(context.error(
            &field("quantity"),
            "girder section forces need the plane fidelity (in the full model the girders are shells)",
        ));
    }
    let positions: Vec<f64> = nodes.iter().map(|node| bridge.model.position(*node)[0]).collect();
    let nearest = positions
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - x).abs().total_cmp(&(b.1 - x).abs()))
        .map_or(0, |(index, _)| index);
    let (pair, end) = if nearest == 0 { ([nodes[0], nodes[1]], 0) } else { ([nodes[nearest - 1], nodes[nearest]], 1) };
    let beam = bridge.model.beams.iter().position(|beam| beam.nodes == pair).ok_or_else(|| {
        context.error(&field("x_m"), format!("no girder element ends at x = {} m", positions[nearest]))
    })?;
    Ok((beam, end, positions[nearest]))
}

fn direction_dof(context: &Context<'_>, field: &str, direction: Option<&str>) -> Result<Dof, InputError> {
    match direction.unwrap_or("vertical") {
        "vertical" => Ok(Dof::TranslationZ),
        "lateral" => Ok(Dof::TranslationY),
        "longitudinal" => Ok(Dof::TranslationX),
        other => Err(context.error(field, format!("`{other}`: use vertical, lateral or longitudinal"))),
    }
}

impl Scenario {
    fn error(&self, field: &str, message: impl Into<String>) -> InputError {
        Context::error_in_file(&self.path, field, message)
    }

    /// The travellers of the transit, placed on the deck whose x range is `extent` (m), with
    /// `periods` (s) of the retained bridge modes for critical headways.
    pub fn traffic(&self, extent: (f64, f64), periods: &[f64]) -> Result<Vec<Traveller>, InputError> {
        let mut travellers: Vec<Traveller> = Vec::with_capacity(self.vehicles.len());
        for (index, vehicle) in self.vehicles.iter().enumerate() {
            let transit = vehicle.model.transit_vehicle();
            let front = transit.tyre_extent().0;
            let sign = vehicle.direction.sign();
            let entrance = match vehicle.direction {
                Direction::Increasing => extent.0,
                Direction::Decreasing => extent.1,
            };
            let start = match &vehicle.placement {
                Placement::Start(start) => *start,
                // The front tyre, at reference + sign × front, reaches the entrance at t.
                Placement::EntryTime(time) => entrance - sign * (front + vehicle.speed.distance(*time)),
                Placement::Follows { leader, headway } => {
                    let distance = match headway {
                        Headway::Distance(distance) => *distance,
                        Headway::Critical { mode, periods: n } => {
                            let period = periods.get(*mode).copied().ok_or_else(|| {
                                self.error(
                                    &format!("vehicles[{index}].critical_headway.mode"),
                                    format!("mode {} is not among the {} retained modes", mode + 1, periods.len()),
                                )
                            })?;
                            critical_headway(*n, vehicle.speed.speed(0.0), period)
                        }
                    };
                    let ahead = &travellers[*leader];
                    let leader_front = ahead.start_position + sign * ahead.vehicle.tyre_extent().0;
                    leader_front - sign * (distance + front)
                }
            };
            travellers.push(Traveller {
                vehicle: transit,
                start_position: start,
                speed: vehicle.speed.clone(),
                direction: vehicle.direction,
                lateral_offset: vehicle.lateral_offset,
            });
        }
        Ok(travellers)
    }

    /// The road surface over x ∈ [lower, upper] (m) (see [`RoadSpec::surface`]).
    pub fn road_surface(&self, lower: f64, upper: f64) -> Result<Surface, InputError> {
        self.road.surface(lower, upper).map_err(|(field, message)| self.error(field, message))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    const BRIDGE: &str = r#"
[bridge.continuous_beam]
spans_m = [30.0]
elements_per_span = 10
supports = [{ kind = "pin" }, { kind = "roller" }]

[bridge.continuous_beam.section]
youngs_modulus_pa = 2.1e11
shear_modulus_pa = 8.1e10
area_m2 = 0.1
second_moment_vertical_m4 = 0.02
second_moment_lateral_m4 = 0.05
torsion_constant_m4 = 0.01
mass_per_length_kg_per_m = 800.0
rotary_inertia_kg_m2_per_m = 120.0
"#;

    fn parse(vehicles: &str) -> Result<Scenario, InputError> {
        parse_scenario(Path::new("test.toml"), &format!("{BRIDGE}\n{vehicles}"))
    }

    /// Placement by entry time, by headway and by the source's critical headway
    /// L_cr = n v T_i (Kim 2003 §5: two vehicles n periods apart): the front tyres are where
    /// the definitions put them. Hand values, tolerance 1e-9 m.
    #[test]
    fn vehicles_are_placed_by_entry_time_headway_and_critical_headway() {
        let scenario = parse(
            r#"
[[vehicles]]
name = "lead"
model = { kind = "preset", name = "kim2003-three-axle" }
speed_kmh = 72.0
entry_time_s = 0.5

[[vehicles]]
name = "second"
model = { kind = "moving_force", load_n = 1.0e5 }
speed_kmh = 72.0
follows = "lead"
headway_m = 25.0

[[vehicles]]
name = "third"
model = { kind = "moving_force", load_n = 1.0e5 }
speed_kmh = 36.0
follows = "second"
critical_headway = { mode = 2, periods = 3.0 }

[[vehicles]]
name = "oncoming"
model = { kind = "moving_force", load_n = 1.0e5 }
speed_kmh = 36.0
direction = "decreasing"
lateral_offset_m = -1.75
"#,
        )
        .unwrap();
        let traffic = scenario.traffic((0.0, 30.0), &[0.25, 0.1]).unwrap();
        // The lead's front tyre reaches x = 0 at t = 0.5 s at 20 m/s: it starts at −10 m.
        let front = |index: usize, time: f64| {
            let traveller = &traffic[index];
            let foremost = traveller
                .vehicle
                .tyres
                .iter()
                .max_by(|a, b| a.longitudinal_position.total_cmp(&b.longitudinal_position))
                .unwrap();
            traveller.tyre_position(foremost, time).0
        };
        assert!((front(0, 0.5) - 0.0).abs() < 1e-9);
        assert!((front(0, 0.0) + 10.0).abs() < 1e-9);
        assert!((front(1, 0.0) - (front(0, 0.0) - 25.0)).abs() < 1e-9);
        // L_cr = 3 × 10 m/s × 0.1 s = 3 m behind the second vehicle.
        assert!((front(2, 0.0) - (front(1, 0.0) - 3.0)).abs() < 1e-9);
        // The oncoming vehicle runs the default 10 m approach beyond x = 30 m.
        assert!((front(3, 0.0) - 40.0).abs() < 1e-9);
        assert!((front(3, 1.0) - 30.0).abs() < 1e-9);
        assert_eq!(traffic[3].direction, Direction::Decreasing);
    }

    /// A measured profile (CSV: x, left, right in mm) is resampled to the road spacing and
    /// read back exactly at its samples and linearly between them (a linear ramp is exact at
    /// any x); bumps add to it; a traffic range beyond the profile is a clear error.
    #[test]
    fn a_measured_profile_is_resampled_and_used() {
        let csv = std::env::temp_dir().join(format!("hashi-profile-{}.csv", std::process::id()));
        let mut text = String::from("x_m,left_mm,right_mm\n");
        for i in 0..=200 {
            let x = -40.0 + 0.5 * i as f64;
            text.push_str(&format!("{x},{},{}\n", 0.1 * x, -0.2 * x));
        }
        std::fs::write(&csv, text).unwrap();
        let scenario = parse(&format!(
            "[[vehicles]]\nname = \"f\"\nspeed_kmh = 36.0\nmodel = {{ kind = \"moving_force\", load_n = 1.0 }}\n\
             [road]\nspacing_m = 0.1\nprofile = {{ path = \"{}\", millimetres = true }}\n\
             bumps = [{{ shape = \"step\", start_m = 20.0, height_m = 0.01, track = \"left\" }}]\n",
            csv.display()
        ))
        .unwrap();
        let surface = scenario.road_surface(-30.0, 50.0).unwrap();
        for x in [-30.0, -12.34, 0.0, 7.77, 19.9] {
            assert!((surface.elevation(0, x).unwrap() - 1e-4 * x).abs() < 1e-12, "{x}");
            assert!((surface.elevation(1, x).unwrap() + 2e-4 * x).abs() < 1e-12, "{x}");
        }
        assert!((surface.elevation(0, 30.0).unwrap() - (3e-3 + 0.01)).abs() < 1e-12);
        let error = scenario.road_surface(-30.0, 70.0).unwrap_err();
        assert!(error.message.contains("covers x = -40.00 to 60.00 m"), "{error}");
        std::fs::remove_file(csv).unwrap();
    }

    /// Bad input names the field and its line: an unknown preset (listing the presets), an
    /// unknown leader, two placements, a mode beyond those retained.
    #[test]
    fn bad_traffic_is_located() {
        let error = parse(
            "[[vehicles]]\nname = \"t\"\nspeed_kmh = 50.0\nmodel = { kind = \"preset\", name = \"kim2003-four-axle\" }\n",
        )
        .unwrap_err();
        assert_eq!(error.field.as_deref(), Some("vehicles[0].model.name"));
        assert!(error.message.contains("kim2003-three-axle"), "{error}");
        assert!(error.line.is_some());
        let error = parse(
            "[[vehicles]]\nname = \"t\"\nspeed_kmh = 50.0\nfollows = \"nobody\"\nheadway_m = 5.0\nmodel = { kind = \"moving_force\", load_n = 1.0 }\n",
        )
        .unwrap_err();
        assert_eq!(error.field.as_deref(), Some("vehicles[0].follows"));
        assert_eq!(error.line, Some(20)); // the `follows` line (the bridge takes lines 1-16)
        let error = parse(
            "[[vehicles]]\nname = \"t\"\nspeed_kmh = 50.0\nstart_m = 0.0\nentry_time_s = 1.0\nmodel = { kind = \"moving_force\", load_n = 1.0 }\n",
        )
        .unwrap_err();
        assert!(error.message.contains("at most one"), "{error}");
        let error = parse(
            "[[vehicles]]\nname = \"t\"\nspeed = { initial_kmh = 50.0 }\nmodel = { kind = \"moving_force\", load_n = 1.0 }\n",
        )
        .unwrap_err();
        assert_eq!(error.field.as_deref(), Some("vehicles[0].speed"));
        let scenario = parse(
            "[[vehicles]]\nname = \"a\"\nspeed_kmh = 50.0\nmodel = { kind = \"moving_force\", load_n = 1.0 }\n[[vehicles]]\nname = \"b\"\nspeed_kmh = 50.0\nfollows = \"a\"\ncritical_headway = { mode = 9 }\nmodel = { kind = \"moving_force\", load_n = 1.0 }\n",
        )
        .unwrap();
        let error = scenario.traffic((0.0, 30.0), &[0.25]).unwrap_err();
        assert!(error.message.contains("mode 9"), "{error}");
    }
}

/// The annotated reference scenario (`docs/scenario-reference.toml`), printed by `hashi schema`.
pub const SCENARIO_REFERENCE: &str = include_str!("../../../docs/scenario-reference.toml");

#[cfg(test)]
mod reference_tests {
    #![allow(clippy::unwrap_used)]

    /// The published reference is a valid scenario, so the documentation cannot fall out of
    /// date with the parser (a renamed or removed key fails here).
    #[test]
    fn the_reference_scenario_parses() {
        let scenario =
            super::parse_scenario(std::path::Path::new("docs/scenario-reference.toml"), super::SCENARIO_REFERENCE)
                .unwrap_or_else(|error| panic!("{error}"));
        assert_eq!(scenario.vehicles.len(), 2);
        assert_eq!(scenario.outputs.len(), 4);
    }
}
