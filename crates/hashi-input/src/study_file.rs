//! Monte Carlo study files for `hashi mcs` (TOML): a base scenario, random variables with their
//! distributions, variants run side by side, and what to assess (outputs, code impact factors,
//! traffic), parsed and validated against the base scenario into a [`StudyDefinition`]. The
//! runner (`hashi_engine::study`) draws, runs, resumes, shards, merges and summarises it.
//!
//! ```toml
//! title = "Deck impact factors"
//! scenario = "my-scenario.toml"     # relative to this file
//! samples = 100
//! seed = 2003
//!
//! [[variables]]
//! target = "vehicles[0].speed_kmh"  # km/h
//! distribution = { kind = "truncated_normal", mean = 60.0, std = 10.0, lower = 30.0, upper = 100.0 }
//! [[variables]]
//! target = "vehicles[0].lateral_offset_m"    # m, left of +x positive
//! distribution = { kind = "normal", mean = 0.0, std = 0.2 }
//! [[variables]]
//! target = "vehicles[0].axle_weight_factor"  # multiplies every body mass (so every static load)
//! distribution = { kind = "lognormal", mean = 1.0, std = 0.1 }
//! scale_springs = false                      # true: suspension and tyre springs scale too
//! [[variables]]
//! target = "vehicles[0].axles[1].weight_factor"  # one axle (or rigid axle group), front first:
//! distribution = { kind = "lognormal", mean = 1.0, std = 0.15 }  # a payload over it (statics
//!                                            # checked), scale_springs as above
//! [[variables]]
//! target = "road.bumps[0].height_m"          # m
//! distribution = { kind = "extreme_type_i", mean = 0.01, std = 0.005 }
//! [[variables]]
//! target = "road.roughness.seed"             # no distribution: a new profile per sample
//! [[variables]]
//! target = "scenario.road.bumps[0].length_m" # any numeric field of the scenario file by its
//! distribution = { kind = "uniform", lower = 0.5, upper = 1.5 }  # path (not under bridge,
//!                                            # modes, damping or outputs); integers round
//!
//! [[variants]]                      # default: one variant "base" with no change
//! name = "random"
//! [[variants]]
//! name = "40 km/h, no bump"
//! set = { "vehicles[0].speed_kmh" = 40.0 }
//! without_bumps = true              # also: without_roughness = true
//!
//! [assessment]
//! outputs = ["P1", "P2"]            # outputs with an impact factor: displacements, reactions,
//!                                   # section forces, deck resultants such as plate_moment_y
//!                                   # (default: every displacement and reaction output)
//! metric = "impact_factor"          # or "dif_increment" (DIF − 1)
//! span_m = 2.65                     # the loaded length for the codes (m)
//! codes = ["aashto", "din1072", "jshb", "ohbdc"]   # also lrfd_deck_joints, lrfd_fatigue,
//!                                   # lrfd_other, en1991_joint (needs joint_distance_m)
//! targets = ["source"]              # or en1990_rc2, aashto_lrfd
//! traffic = { vehicles_per_hour_per_lane = 862.0, hours_per_day = 24.0, heavy_fraction = 0.2, class_fraction = 0.3 }
//!
//! [design_loads]                    # optional: code live loads beside the samples' extremes
//! codes = ["hl93", "lm1", "jshb"]   # as `hashi influence --code` (at least one)
//! outputs = ["P1"]                  # default: the assessment's outputs (each must be one)
//! spacing_m = 0.1                   # stations of the influence surfaces along the bridge (m,
//!                                   # at least 0.01)
//! ```
//!
//! `[design_loads]` places the codes' live loads on each named output's influence surface once
//! per study, as `hashi influence --code` does (carriageway, lateral step, span and factors from
//! the scenario's own `[design_loads]`), and sets every sample's largest and smallest dynamic
//! value beside the design effects: `samples.csv` then has `<name>_max_dynamic` and
//! `<name>_min_dynamic` for those outputs, and `summary.json` the ratios
//! (`hashi_engine::study_design`). Without it, none of this is computed or written.
//!
//!
//! Every error names the study file, line and column of the field at fault
//! ([`InputError`]); a column of `samples.csv` is named after each variable, so two columns
//! with one name are refused here too ([`sample_columns`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hashi_core::road::BumpShape;
use hashi_core::stats::{
    AASHTO_LRFD_TARGETS, DesignCode, Distribution, EN1990_RC2_TARGETS, LrfdComponent, SOURCE_TARGETS, StatsError,
    TargetIndex, TrafficVolume, aashto_lrfd_dynamic_load_allowance, code_impact_factor,
    eurocode_expansion_joint_factor,
};
use hashi_core::vehicle::{Rotation, assemble, scale_axle_load};
use serde::Deserialize;

use crate::design_loads::DesignCodeChoice;
use crate::error::InputError;
use crate::model_file::Context;
use crate::scenario::{Quantity, Scenario, VehicleModel, load_scenario};
use crate::toml_path::field_at;

/// A study file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Free text.
    #[serde(default)]
    pub title: String,
    /// The base scenario, relative to the study file.
    pub scenario: String,
    /// Number of samples (per variant).
    pub samples: u64,
    /// The study seed.
    pub seed: u64,
    /// Random variables.
    #[serde(default)]
    pub variables: Vec<VariableInput>,
    /// Variants run side by side.
    #[serde(default)]
    pub variants: Vec<VariantInput>,
    /// What to assess.
    #[serde(default)]
    pub assessment: AssessmentInput,
    /// Code live loads set beside the samples' extremes.
    pub design_loads: Option<StudyDesignLoadsInput>,
}

/// A study file's `[design_loads]` as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyDesignLoadsInput {
    /// The codes (`hl93`, `lm1`, `jshb`).
    pub codes: Vec<DesignCodeChoice>,
    /// The outputs (default: the assessment's).
    pub outputs: Option<Vec<String>>,
    /// The largest spacing of the influence surfaces' stations along the bridge (m).
    pub spacing_m: Option<f64>,
}

/// The default spacing of a study's influence surfaces along the bridge (m): `hashi influence`'s
/// default `--spacing`.
pub const DEFAULT_DESIGN_SPACING_M: f64 = 0.1;

/// The finest spacing a study file may ask for (m): the surface holds a station every spacing
/// along the bridge on every lateral row, so a spacing near zero would ask for more memory
/// than any machine has (1 cm already samples a 100 m bridge 10,000 times a row).
pub const MIN_DESIGN_SPACING_M: f64 = 0.01;

/// A validated `[design_loads]` of a study file: which code live loads are placed on which
/// outputs' influence surfaces (where and with which factors is the scenario's `[design_loads]`,
/// [`crate::design_loads::DesignLoads`]).
#[derive(Clone, Debug, PartialEq)]
pub struct StudyDesignLoads {
    /// The codes, as listed (at least one, each once).
    pub codes: Vec<DesignCodeChoice>,
    /// The outputs, each an assessed output, each once.
    pub outputs: Vec<String>,
    /// The largest spacing of the surfaces' stations along the bridge (m, ≥ [`MIN_DESIGN_SPACING_M`]).
    pub spacing_m: f64,
}

/// A random variable as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariableInput {
    /// Column name in `samples.csv` (default: the target).
    pub name: Option<String>,
    /// What it changes, e.g. `vehicles[0].speed_kmh`.
    pub target: String,
    /// Its distribution (none for `road.roughness.seed`).
    pub distribution: Option<DistributionInput>,
    /// For `axle_weight_factor`: scale the suspension and tyre springs with the load.
    #[serde(default)]
    pub scale_springs: bool,
}

/// A distribution as written (units of the target).
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DistributionInput {
    /// Normal.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        std: f64,
    },
    /// A normal restricted to [lower, upper] (mean and std of the parent normal).
    TruncatedNormal {
        /// Mean of the parent normal.
        mean: f64,
        /// Standard deviation of the parent normal.
        std: f64,
        /// Lower bound (default −∞).
        lower: Option<f64>,
        /// Upper bound (default +∞).
        upper: Option<f64>,
    },
    /// Lognormal by the mean and standard deviation of the variable.
    Lognormal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        std: f64,
    },
    /// Extreme type I (largest) by mean and standard deviation.
    ExtremeTypeI {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        std: f64,
    },
    /// Uniform.
    Uniform {
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A fixed value.
    Deterministic {
        /// The value.
        value: f64,
    },
}

/// A variant as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantInput {
    /// Name (the `variant` column of `samples.csv`).
    pub name: String,
    /// Targets fixed in this variant (the value replaces the draw).
    #[serde(default)]
    pub set: BTreeMap<String, f64>,
    /// Remove every bump of the scenario.
    #[serde(default)]
    pub without_bumps: bool,
    /// Remove the roughness (a smooth road).
    #[serde(default)]
    pub without_roughness: bool,
}

/// The assessment as written.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AssessmentInput {
    /// Outputs to assess: any with an impact factor (default: every displacement and reaction).
    pub outputs: Option<Vec<String>>,
    /// `impact_factor` (default) or `dif_increment`.
    pub metric: Option<String>,
    /// Loaded length for the codes (m).
    pub span_m: Option<f64>,
    /// Code names.
    pub codes: Option<Vec<String>>,
    /// For `en1991_joint`: distance of the section from the joint (m).
    pub joint_distance_m: Option<f64>,
    /// Target sets.
    pub targets: Option<Vec<String>>,
    /// Traffic for the expected exceedances per day.
    pub traffic: Option<TrafficInput>,
}

/// Traffic as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrafficInput {
    /// All vehicles per hour on the lane (1/h).
    pub vehicles_per_hour_per_lane: f64,
    /// Hours of that traffic a day (h, default 24).
    #[serde(default = "default_hours")]
    pub hours_per_day: f64,
    /// Fraction of heavy vehicles, in [0, 1].
    pub heavy_fraction: f64,
    /// Fraction of the heavy vehicles of the studied class, in [0, 1].
    pub class_fraction: f64,
}

fn default_hours() -> f64 {
    24.0
}

/// What a variable changes in the scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// A vehicle's constant speed (km/h in the study, m/s in the scenario).
    SpeedKmh {
        /// Vehicle index.
        vehicle: usize,
    },
    /// A vehicle's lateral offset (m).
    LateralOffset {
        /// Vehicle index.
        vehicle: usize,
    },
    /// A factor on every body mass of a vehicle (so on its static loads), re-assembled.
    AxleWeightFactor {
        /// Vehicle index.
        vehicle: usize,
        /// Scale the suspension and tyre springs by the same factor.
        scale_springs: bool,
    },
    /// A factor on the static load of one axle (or rigid axle group) of a vehicle, as a payload
    /// on the body over it ([`hashi_core::vehicle::scale_axle_load`]); a moving force or sprung
    /// mass has one axle, the whole vehicle.
    AxleLoadFactor {
        /// Vehicle index.
        vehicle: usize,
        /// Axle index: the vehicle's axle bodies in order, front first (0-based).
        axle: usize,
        /// Scale that axle's suspension and tyre springs by the same factor.
        scale_springs: bool,
    },
    /// The height of a bump (m).
    BumpHeight {
        /// Bump index.
        bump: usize,
    },
    /// The roughness seed: a new profile per sample.
    RoughnessSeed,
    /// Any numeric field of the scenario file by its path (`scenario.road.bumps[0].length_m`);
    /// the index is into [`StudyDefinition::scenario_fields`].
    ScenarioField {
        /// Index into [`StudyDefinition::scenario_fields`].
        field: usize,
    },
}

/// A numeric field of the scenario file changed by a study (see [`Target::ScenarioField`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioField {
    /// The path as written after `scenario.` (e.g. `road.bumps[0].length_m`).
    pub path: String,
    /// Whether the file holds an integer there (values are then rounded to the nearest integer).
    pub integer: bool,
}

/// Why a drawn or set value cannot be applied to the scenario (the message of
/// `hashi_engine::study::StudyError::Value`, or of a located error when the study file is read).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ValueError {
    /// A table that a study may not change.
    #[error(
        "`{root}` is fixed in a study: the bridge and its modes are computed once, the outputs are the columns of \
         samples.csv, and the design loads are placed once per study"
    )]
    FixedTable {
        /// The table (`bridge`, `modes`, `damping`, `outputs`, `design_loads`).
        root: String,
    },
    /// The field holds something other than a number.
    #[error("`{path}` holds a {found}, not a number")]
    NotANumber {
        /// The field path.
        path: String,
        /// The TOML type found.
        found: &'static str,
    },
    /// The base scenario has no such field.
    #[error("the scenario has no field `{path}` (write it in the scenario file first)")]
    NoField {
        /// The field path.
        path: String,
    },
    /// A value out of its range (`speed 0 km/h is not positive`).
    #[error("{what} {value}{unit} is not {requirement}")]
    OutOfRange {
        /// The quantity (`speed`, `lateral offset`, `` `scenario.road.spacing_m` = ``).
        what: String,
        /// The value.
        value: f64,
        /// Its unit with a leading space (` km/h`), or empty.
        unit: &'static str,
        /// `positive` or `finite`.
        requirement: &'static str,
    },
    /// A bump height drawn for a tabulated bump.
    #[error("a tabulated bump has no single height")]
    TabulatedBump,
    /// A road seed that is not an integer.
    #[error("a road seed must be an integer")]
    SeedNotInteger,
    /// An axle the vehicle does not have.
    #[error("the vehicle has no axle {axle}")]
    NoAxle {
        /// The axle index.
        axle: usize,
    },
    /// The vehicle cannot be scaled or re-assembled.
    #[error(transparent)]
    Vehicle(#[from] hashi_core::vehicle::VehicleError),
    /// The scenario with the values is not a valid scenario.
    #[error("the scenario with these values is not valid: {0}")]
    InvalidScenario(String),
}

/// Top-level scenario tables a study may not change: they define the bridge and its modal
/// basis, computed once per study, the outputs, which are the columns of `samples.csv`, and
/// the design loads, placed once per study (and without effect on a transit).
const FIXED_SCENARIO_TABLES: [&str; 5] = ["bridge", "modes", "damping", "outputs", "design_loads"];

/// Validates a `scenario.` path against the base scenario's text; returns the field.
fn scenario_field(table: &toml::Table, path: &str) -> Result<ScenarioField, ValueError> {
    let root = path.split(['.', '[']).next().unwrap_or("");
    if FIXED_SCENARIO_TABLES.contains(&root) {
        return Err(ValueError::FixedTable { root: root.to_string() });
    }
    let mut copy = table.clone();
    match field_at(&mut copy, path) {
        Some(toml::Value::Float(_)) => Ok(ScenarioField { path: path.to_string(), integer: false }),
        Some(toml::Value::Integer(_)) => Ok(ScenarioField { path: path.to_string(), integer: true }),
        Some(other) => Err(ValueError::NotANumber { path: path.to_string(), found: other.type_str() }),
        None => Err(ValueError::NoField { path: path.to_string() }),
    }
}

/// A validated random variable.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyVariable {
    /// Column name.
    pub name: String,
    /// What it changes.
    pub target: Target,
    /// Its distribution (`None` for [`Target::RoughnessSeed`]).
    pub distribution: Option<Distribution>,
}

/// A validated variant.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    /// Name.
    pub name: String,
    /// Fixed targets and their values (units of the target).
    pub set: Vec<(Target, f64)>,
    /// Remove the bumps.
    pub without_bumps: bool,
    /// Remove the roughness.
    pub without_roughness: bool,
}

/// The quantity compared with the code impact factors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// Y_dyn,max / Y_st,max − 1.
    ImpactFactor,
    /// DIF − 1 = ΔY / |Y_st,max| (the source's Fig. 4-1).
    DifIncrement,
}

impl Metric {
    /// Its name in files.
    pub fn name(self) -> &'static str {
        match self {
            Metric::ImpactFactor => "impact_factor",
            Metric::DifIncrement => "dif_increment",
        }
    }
}

/// A code value to compare with.
#[derive(Clone, Debug, PartialEq)]
pub struct CodeValue {
    /// The code's name.
    pub code: String,
    /// Its impact factor (an increment, e.g. 0.3).
    pub value: f64,
}

/// A validated assessment.
#[derive(Clone, Debug, PartialEq)]
pub struct Assessment {
    /// Output names (outputs with a static counterpart, so with impact factors).
    pub outputs: Vec<String>,
    /// What is compared.
    pub metric: Metric,
    /// Loaded length (m).
    pub span_m: f64,
    /// Code values.
    pub codes: Vec<CodeValue>,
    /// Target indices.
    pub targets: Vec<TargetIndex>,
    /// Passages of the studied class per day, if traffic was given.
    pub vehicles_per_day: Option<f64>,
}

/// The base scenario of a study as text (its file and parsed TOML table), re-validated with
/// numeric fields changed by path ([`Target::ScenarioField`]) for each job that changes them.
#[derive(Clone, Debug)]
pub struct ScenarioSource {
    /// The scenario file (joined to the study file's folder).
    pub path: PathBuf,
    /// Its parsed text.
    table: toml::Table,
}

impl ScenarioSource {
    /// The scenario with the numeric fields `changes` (each field with its value, in the
    /// field's unit) set and validated again; a value that is not finite, a field the scenario
    /// lacks, or a scenario the values make invalid is a [`ValueError`]. An integer field takes
    /// the value rounded to the nearest integer.
    pub fn with_fields(&self, changes: &[(&ScenarioField, f64)]) -> Result<Scenario, ValueError> {
        let mut table = self.table.clone();
        for (field, number) in changes {
            if !number.is_finite() {
                return Err(ValueError::OutOfRange {
                    what: format!("`scenario.{}` =", field.path),
                    value: *number,
                    unit: "",
                    requirement: "finite",
                });
            }
            let value =
                field_at(&mut table, &field.path).ok_or_else(|| ValueError::NoField { path: field.path.clone() })?;
            *value =
                if field.integer { toml::Value::Integer(number.round() as i64) } else { toml::Value::Float(*number) };
        }
        let text = toml::to_string(&table).map_err(|error| ValueError::InvalidScenario(error.to_string()))?;
        crate::scenario::parse_scenario(&self.path, &text).map_err(|error| ValueError::InvalidScenario(error.message))
    }
}

/// A validated study file: its base scenario (validated), variables, variants and assessment,
/// and every file it reads with its content hash.
#[derive(Clone, Debug)]
pub struct StudyDefinition {
    /// The study file.
    pub path: PathBuf,
    /// Title.
    pub title: String,
    /// The base scenario.
    pub scenario: Scenario,
    /// Samples per variant (at least 1).
    pub samples: u64,
    /// Seed.
    pub seed: u64,
    /// Variables.
    pub variables: Vec<StudyVariable>,
    /// Variants (at least one: `base` with no change when the file has none).
    pub variants: Vec<Variant>,
    /// Assessment.
    pub assessment: Assessment,
    /// The code live loads set beside the samples' extremes, if the study file asks for them.
    pub design_loads: Option<StudyDesignLoads>,
    /// Every file the study reads, with its content hash: the study file, the scenario, and the
    /// files the scenario references (vehicle files, a Gmsh mesh, a measured road profile).
    pub inputs: Vec<InputFile>,
    /// Scenario fields changed by path ([`Target::ScenarioField`]).
    pub scenario_fields: Vec<ScenarioField>,
    /// The base scenario's file and text, for the jobs that change fields by path.
    pub scenario_source: ScenarioSource,
}

/// Reads and validates a study file and its scenario.
pub fn load_study_file(path: &Path) -> Result<StudyDefinition, InputError> {
    let source = crate::error::read_input(path)?;
    parse_study_file(path, &source)
}

/// A file a study reads.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputFile {
    /// What it is: `study`, `scenario`, or the scenario's field naming it
    /// (`vehicles[1].model.path`, `bridge.mesh.file`, `road.profile.path`).
    pub role: String,
    /// The file, as the study or scenario names it (joined to its folder).
    pub path: PathBuf,
    /// FNV-1a (64-bit) hash of its bytes.
    pub hash: u64,
}

/// The files a scenario table references, by the field naming them, joined to the scenario's
/// folder: vehicle files (`vehicles[i].model` of kind `file`), the Gmsh mesh of a mesh bridge
/// and a measured road profile.
fn referenced_files(scenario_path: &Path, table: &toml::Table) -> Vec<(String, PathBuf)> {
    let folder = scenario_path.parent().unwrap_or(Path::new("."));
    let text = |value: Option<&toml::Value>| value.and_then(toml::Value::as_str).map(|path| folder.join(path));
    let mut files = Vec::new();
    if let Some(vehicles) = table.get("vehicles").and_then(toml::Value::as_array) {
        for (index, vehicle) in vehicles.iter().enumerate() {
            let model = vehicle.get("model");
            if model.and_then(|model| model.get("kind")).and_then(toml::Value::as_str) == Some("file")
                && let Some(path) = text(model.and_then(|model| model.get("path")))
            {
                files.push((format!("vehicles[{index}].model.path"), path));
            }
        }
    }
    let mesh = table.get("bridge").and_then(|bridge| bridge.get("mesh"));
    if let Some(path) = text(mesh.and_then(|mesh| mesh.get("file"))) {
        files.push(("bridge.mesh.file".into(), path));
    }
    let profile = table.get("road").and_then(|road| road.get("profile"));
    if let Some(path) = text(profile.and_then(|profile| profile.get("path"))) {
        files.push(("road.profile.path".into(), path));
    }
    files
}

/// The FNV-1a (64-bit) offset basis: the hash of no bytes.
pub const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a (64-bit) of some bytes, continuing from `hash` ([`FNV_OFFSET`] to start).
pub fn fnv1a(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |hash, byte| (hash ^ u64::from(*byte)).wrapping_mul(0x0100_0000_01b3))
}

fn parse_index(text: &str) -> Option<(usize, &str)> {
    let close = text.find(']')?;
    Some((text[..close].parse().ok()?, &text[close + 1..]))
}

/// Parses a target path (see the module documentation).
fn parse_target(text: &str, scale_springs: bool) -> Option<Target> {
    if text == "road.roughness.seed" {
        return Some(Target::RoughnessSeed);
    }
    if let Some(rest) = text.strip_prefix("vehicles[") {
        let (vehicle, field) = parse_index(rest)?;
        return match field {
            ".speed_kmh" => Some(Target::SpeedKmh { vehicle }),
            ".lateral_offset_m" => Some(Target::LateralOffset { vehicle }),
            ".axle_weight_factor" => Some(Target::AxleWeightFactor { vehicle, scale_springs }),
            _ => {
                let (axle, rest) = parse_index(field.strip_prefix(".axles[")?)?;
                (rest == ".weight_factor").then_some(Target::AxleLoadFactor { vehicle, axle, scale_springs })
            }
        };
    }
    if let Some(rest) = text.strip_prefix("road.bumps[") {
        let (bump, field) = parse_index(rest)?;
        return (field == ".height_m").then_some(Target::BumpHeight { bump });
    }
    None
}

const TARGETS: &str = "vehicles[i].speed_kmh, vehicles[i].lateral_offset_m, vehicles[i].axle_weight_factor, \
                       vehicles[i].axles[a].weight_factor, road.bumps[i].height_m, road.roughness.seed";

/// Whether two targets change the same thing (axle weight factors of one vehicle, or of one
/// axle, whatever their `scale_springs`): a variant's `set` replaces the variable's draw there.
pub fn same_place(a: Target, b: Target) -> bool {
    match (a, b) {
        (Target::AxleWeightFactor { vehicle: x, .. }, Target::AxleWeightFactor { vehicle: y, .. }) => x == y,
        (Target::AxleLoadFactor { vehicle: x, axle: a, .. }, Target::AxleLoadFactor { vehicle: y, axle: b, .. }) => {
            x == y && a == b
        }
        _ => a == b,
    }
}

/// Checks that a target exists in the scenario.
fn check_target(context: &Context<'_>, field: &str, target: Target, scenario: &Scenario) -> Result<(), InputError> {
    let vehicles = scenario.vehicles.len();
    match target {
        Target::SpeedKmh { vehicle } | Target::LateralOffset { vehicle } | Target::AxleWeightFactor { vehicle, .. } => {
            if vehicle >= vehicles {
                return Err(context.error(field, format!("vehicle {vehicle}: the scenario has {vehicles} vehicles")));
            }
        }
        Target::AxleLoadFactor { vehicle, axle, scale_springs } => {
            let Some(found) = scenario.vehicles.get(vehicle) else {
                return Err(context.error(field, format!("vehicle {vehicle}: the scenario has {vehicles} vehicles")));
            };
            let axles = axle_bodies(&found.model);
            if axle >= axles.len() {
                return Err(context.error(
                    field,
                    format!("vehicle {vehicle} has {} axles, numbered 0 to {}", axles.len(), axles.len() - 1),
                ));
            }
            // A trial change with a factor of 1.1 tells at once whether the body can take it.
            let mut trial = found.model.clone();
            scale_axle(&mut trial, axle, 1.1, scale_springs)
                .map_err(|reason| context.error(field, reason.to_string()))?;
        }
        Target::BumpHeight { bump } => match scenario.road.bumps.get(bump) {
            None => {
                return Err(
                    context.error(field, format!("bump {bump}: the scenario has {} bumps", scenario.road.bumps.len()))
                );
            }
            Some(found) if matches!(found.shape, BumpShape::Table { .. }) => {
                return Err(context.error(field, "a tabulated bump has no single height"));
            }
            Some(_) => {}
        },
        Target::RoughnessSeed => {
            if scenario.road.roughness.is_none() {
                return Err(context.error(field, "the scenario's road has no roughness"));
            }
        }
        // Checked against the scenario's text when registered.
        Target::ScenarioField { .. } => {}
    }
    Ok(())
}

/// Whether a target needs strictly positive values.
fn needs_positive(target: Target) -> bool {
    matches!(target, Target::SpeedKmh { .. } | Target::AxleWeightFactor { .. } | Target::AxleLoadFactor { .. })
}

fn distribution(context: &Context<'_>, field: &str, input: &DistributionInput) -> Result<Distribution, InputError> {
    let made = match *input {
        DistributionInput::Normal { mean, std } => Distribution::normal(mean, std),
        DistributionInput::TruncatedNormal { mean, std, lower, upper } => Distribution::truncated_normal(
            mean,
            std,
            lower.unwrap_or(f64::NEG_INFINITY),
            upper.unwrap_or(f64::INFINITY),
        ),
        DistributionInput::Lognormal { mean, std } => Distribution::lognormal_from_mean_std(mean, std),
        DistributionInput::ExtremeTypeI { mean, std } => Distribution::extreme_type_i_from_mean_std(mean, std),
        DistributionInput::Uniform { lower, upper } => Distribution::uniform(lower, upper),
        DistributionInput::Deterministic { value } => Distribution::deterministic(value),
    };
    made.and_then(|d| d.validate().map(|_| d)).map_err(|error: StatsError| context.error(field, error.to_string()))
}

/// Whether every value the distribution can give is > 0.
fn positive_support(distribution: &Distribution) -> bool {
    match *distribution {
        Distribution::Normal { .. } | Distribution::ExtremeTypeI { .. } => false,
        Distribution::TruncatedNormal { lower, .. } => lower > 0.0,
        Distribution::Lognormal { .. } => true,
        Distribution::Uniform { lower, .. } => lower > 0.0,
        Distribution::Deterministic { value } => value > 0.0,
    }
}

/// Refuses an empty name and a name with a line break: a row of `samples.csv` is one line (a
/// resume finds a torn last row by its missing line break). Commas and quotes are allowed:
/// every table of a study is written and read by the `csv` crate, which quotes such a field.
fn plain_name(context: &Context<'_>, field: &str, name: &str) -> Result<(), InputError> {
    if name.is_empty() || name.contains(['\n', '\r']) {
        Err(context.error(
            field,
            format!("`{name}`: a name must be non-empty and on one line (a row of samples.csv is one line)"),
        ))
    } else {
        Ok(())
    }
}

/// Parses and validates study text; `path` is used in messages and to find the scenario.
pub fn parse_study_file(path: &Path, source: &str) -> Result<StudyDefinition, InputError> {
    let file: StudyFile = crate::error::parse_toml(path, source)?;
    let context = Context { file: path, source };
    let scenario_path = path.parent().unwrap_or(Path::new(".")).join(&file.scenario);
    let scenario_source = crate::error::read_input(&scenario_path).map_err(|error| {
        let reason = error.message.trim_start_matches("cannot read the file: ");
        context.error("scenario", format!("cannot read {}: {reason}", scenario_path.display()))
    })?;
    let scenario = load_scenario(&scenario_path)?;
    let scenario_table: toml::Table = toml::from_str(&scenario_source)
        .map_err(|error| context.error("scenario", format!("cannot parse {}: {error}", scenario_path.display())))?;
    let mut scenario_fields: Vec<ScenarioField> = Vec::new();
    if file.samples == 0 {
        return Err(context.error("samples", "must be at least 1"));
    }

    let mut variables: Vec<StudyVariable> = Vec::new();
    for (index, input) in file.variables.iter().enumerate() {
        let field = |name: &str| format!("variables[{index}].{name}");
        let target = match input.target.strip_prefix("scenario.") {
            Some(path) => field_target(&mut scenario_fields, &scenario_table, path)
                .map_err(|reason| context.error(&field("target"), reason.to_string()))?,
            None => parse_target(&input.target, input.scale_springs).ok_or_else(|| {
                context.error(&field("target"), format!("`{}` is not a target; targets: {TARGETS}", input.target))
            })?,
        };
        check_target(&context, &field("target"), target, &scenario)?;
        if variables.iter().any(|v| same_place(v.target, target)) {
            return Err(context.error(&field("target"), format!("`{}` has two variables", input.target)));
        }
        if input.scale_springs && !matches!(target, Target::AxleWeightFactor { .. } | Target::AxleLoadFactor { .. }) {
            return Err(context.error(&field("scale_springs"), "only for axle weight factors"));
        }
        let distribution = match (target, &input.distribution) {
            (Target::RoughnessSeed, None) => None,
            (Target::RoughnessSeed, Some(_)) => {
                return Err(context.error(
                    &field("distribution"),
                    "`road.roughness.seed` takes no distribution: each sample gets a new profile",
                ));
            }
            (_, None) => return Err(context.error(&field("target"), "this variable needs a `distribution`")),
            (_, Some(input)) => {
                let made = distribution(&context, &field("distribution"), input)?;
                if needs_positive(target) && !positive_support(&made) {
                    return Err(context.error(
                        &field("distribution"),
                        "this target must stay positive: use a lognormal, a truncated_normal with lower > 0, \
                         or a uniform with lower > 0",
                    ));
                }
                Some(made)
            }
        };
        let name = input.name.clone().unwrap_or_else(|| input.target.clone());
        plain_name(&context, &field("name"), &name)?;
        crate::scenario::check_name(
            &context,
            &field("name"),
            &name,
            variables.iter().map(|v| v.name.as_str()),
            "variable",
        )?;
        variables.push(StudyVariable { name, target, distribution });
    }

    let mut variants: Vec<Variant> = Vec::new();
    for (index, input) in file.variants.iter().enumerate() {
        let field = |name: &str| format!("variants[{index}].{name}");
        plain_name(&context, &field("name"), &input.name)?;
        crate::scenario::check_name(
            &context,
            &field("name"),
            &input.name,
            variants.iter().map(|v| v.name.as_str()),
            "variant",
        )?;
        let mut set = Vec::new();
        for (key, value) in &input.set {
            let target = match key.strip_prefix("scenario.") {
                Some(path) => field_target(&mut scenario_fields, &scenario_table, path)
                    .map_err(|reason| context.error(&field("set"), reason.to_string()))?,
                None => parse_target(key, false).ok_or_else(|| {
                    context.error(&field("set"), format!("`{key}` is not a target; targets: {TARGETS}"))
                })?,
            };
            // A fixed axle weight factor scales the springs as its variable says.
            let target = match (target, variables.iter().find(|v| same_place(v.target, target))) {
                (Target::AxleWeightFactor { .. } | Target::AxleLoadFactor { .. }, Some(variable)) => variable.target,
                _ => target,
            };
            check_target(&context, &field("set"), target, &scenario)?;
            let valid = match target {
                Target::RoughnessSeed => *value >= 0.0 && value.fract() == 0.0 && *value <= 9.007_199_254_740_992e15,
                _ if needs_positive(target) => value.is_finite() && *value > 0.0,
                _ => value.is_finite(),
            };
            if !valid {
                return Err(context.error(&field("set"), format!("`{key}` = {value} is not valid for this target")));
            }
            set.push((target, *value));
        }
        if input.without_roughness && scenario.road.roughness.is_none() {
            return Err(context.error(&field("without_roughness"), "the scenario's road has no roughness"));
        }
        variants.push(Variant {
            name: input.name.clone(),
            set,
            without_bumps: input.without_bumps,
            without_roughness: input.without_roughness,
        });
    }
    if variants.is_empty() {
        variants.push(Variant { name: "base".into(), set: Vec::new(), without_bumps: false, without_roughness: false });
    }

    let assessment = assessment(&context, &file.assessment, &scenario)?;
    let design_loads = match &file.design_loads {
        Some(input) => Some(design_loads(&context, input, &assessment, &scenario)?),
        None => None,
    };
    let design_outputs: &[String] = design_loads.as_ref().map_or(&[], |design| &design.outputs);
    let mut inputs = vec![
        InputFile { role: "study".into(), path: path.to_path_buf(), hash: fnv1a(FNV_OFFSET, source.as_bytes()) },
        InputFile {
            role: "scenario".into(),
            path: scenario_path.clone(),
            hash: fnv1a(FNV_OFFSET, scenario_source.as_bytes()),
        },
    ];
    for (role, file_path) in referenced_files(&scenario_path, &scenario_table) {
        // The scenario has just read it within these limits.
        let bytes = crate::limits::read_bytes_checked(&file_path, crate::limits::MAX_DATA_BYTES)?;
        inputs.push(InputFile { role, path: file_path, hash: fnv1a(FNV_OFFSET, &bytes) });
    }
    // Two columns of samples.csv with one name (a variable `midspan_dif` beside output
    // `midspan`'s DIF) would give one of them the other's statistics.
    let header = sample_columns(&variables, &scenario, design_outputs);
    let mut seen: BTreeMap<String, &str> = BTreeMap::new();
    for column in &header {
        if let Some(first) = seen.insert(crate::scenario::sanitised_name(column), column) {
            let variable = variables.iter().position(|v| v.name == *column || v.name == first);
            let field = variable.map_or_else(|| "scenario".to_string(), |index| format!("variables[{index}].name"));
            return Err(context.error(
                &field,
                format!(
                    "the columns `{first}` and `{column}` of samples.csv would have one name: rename the variable, \
                     output or vehicle that makes one of them (outputs add `_dif`, `_impact_factor`, \
                     `_dynamic_extreme`, `_static_extreme`, with design loads `_max_dynamic`, `_min_dynamic`; \
                     tyres `VEHICLE_TYRE_dlc`)"
                ),
            ));
        }
    }
    Ok(StudyDefinition {
        path: path.to_path_buf(),
        title: file.title,
        scenario,
        samples: file.samples,
        seed: file.seed,
        variables,
        variants,
        assessment,
        design_loads,
        inputs,
        scenario_fields,
        scenario_source: ScenarioSource { path: scenario_path, table: scenario_table },
    })
}

/// The column names of a study's `samples.csv`: `sample`, `variant`, one per variable (its
/// name), then per scenario output `<name>_dif`, `<name>_impact_factor`,
/// `<name>_dynamic_extreme`, `<name>_static_extreme` ([`output_column`]) and, for the outputs
/// among `design_outputs` (a study's `[design_loads] outputs`), `<name>_max_dynamic` and
/// `<name>_min_dynamic`; then per tyre of each vehicle `<vehicle>_<tyre>_dlc`
/// ([`wheel_column`]).
pub fn sample_columns(variables: &[StudyVariable], scenario: &Scenario, design_outputs: &[String]) -> Vec<String> {
    let mut columns = vec!["sample".to_string(), "variant".to_string()];
    columns.extend(variables.iter().map(|v| v.name.clone()));
    for output in &scenario.outputs {
        for what in ["dif", "impact_factor", "dynamic_extreme", "static_extreme"] {
            columns.push(output_column(&output.name, what));
        }
        if design_outputs.contains(&output.name) {
            for what in DESIGN_COLUMNS {
                columns.push(output_column(&output.name, what));
            }
        }
    }
    for vehicle in &scenario.vehicles {
        for tyre in vehicle.model.tyre_names() {
            columns.push(wheel_column(&vehicle.name, &tyre));
        }
    }
    columns
}

/// The figures `samples.csv` adds for an output of a study's `[design_loads]`: the sample's
/// largest and smallest dynamic value (the output's unit), beside the design effects of the
/// maximum and minimum sense.
pub const DESIGN_COLUMNS: [&str; 2] = ["max_dynamic", "min_dynamic"];

/// Validates a study file's `[design_loads]` against the assessment and the scenario.
fn design_loads(
    context: &Context<'_>,
    input: &StudyDesignLoadsInput,
    assessment: &Assessment,
    scenario: &Scenario,
) -> Result<StudyDesignLoads, InputError> {
    if input.codes.is_empty() {
        return Err(context.error("design_loads.codes", "give at least one code: hl93, lm1 or jshb"));
    }
    for (index, code) in input.codes.iter().enumerate() {
        let field = format!("design_loads.codes[{index}]");
        if input.codes[..index].contains(code) {
            return Err(context.error(&field, format!("`{}` is listed twice", code.name())));
        }
        if *code == DesignCodeChoice::Jshb && scenario.design_loads.span_m.is_none() {
            return Err(context.error(
                &field,
                "JSHB L loading needs a span: the bridge has fewer than two support lines, so give the \
                 scenario's [design_loads] span_m (m)",
            ));
        }
    }
    let outputs = match &input.outputs {
        None => assessment.outputs.clone(),
        Some(names) => {
            if names.is_empty() {
                return Err(context.error("design_loads.outputs", "give at least one output (or leave it out)"));
            }
            for (index, name) in names.iter().enumerate() {
                let field = format!("design_loads.outputs[{index}]");
                if !assessment.outputs.contains(name) {
                    return Err(context.error(
                        &field,
                        format!(
                            "`{name}` is not an assessed output; the assessment's outputs are: {} (add it to \
                             assessment.outputs)",
                            assessment.outputs.join(", ")
                        ),
                    ));
                }
                if names[..index].contains(name) {
                    return Err(context.error(&field, format!("`{name}` is listed twice")));
                }
            }
            names.clone()
        }
    };
    let spacing_m = match input.spacing_m {
        None => DEFAULT_DESIGN_SPACING_M,
        Some(spacing) if spacing.is_finite() && spacing >= MIN_DESIGN_SPACING_M => spacing,
        Some(spacing) => {
            return Err(context.error(
                "design_loads.spacing_m",
                format!("must be a positive length of at least {MIN_DESIGN_SPACING_M} m, got {spacing}"),
            ));
        }
    };
    Ok(StudyDesignLoads { codes: input.codes.clone(), outputs, spacing_m })
}

/// The target of a `scenario.` path, registering the field once.
fn field_target(fields: &mut Vec<ScenarioField>, table: &toml::Table, path: &str) -> Result<Target, ValueError> {
    if let Some(field) = fields.iter().position(|f| f.path == path) {
        return Ok(Target::ScenarioField { field });
    }
    fields.push(scenario_field(table, path)?);
    Ok(Target::ScenarioField { field: fields.len() - 1 })
}

fn assessment(context: &Context<'_>, input: &AssessmentInput, scenario: &Scenario) -> Result<Assessment, InputError> {
    // Outputs with a static counterpart, so with an impact factor; by default only the
    // displacements and reactions are assessed.
    let assessable: Vec<&str> = scenario
        .outputs
        .iter()
        .filter(|o| {
            matches!(
                o.quantity,
                Quantity::Displacement
                    | Quantity::Reaction
                    | Quantity::BendingMoment
                    | Quantity::ShearForce
                    | Quantity::AxialForce
                    | Quantity::DeckResultant(_)
            )
        })
        .map(|o| o.name.as_str())
        .collect();
    let outputs: Vec<String> = match &input.outputs {
        None => scenario
            .outputs
            .iter()
            .filter(|o| matches!(o.quantity, Quantity::Displacement | Quantity::Reaction))
            .map(|o| o.name.clone())
            .collect(),
        Some(names) => {
            for (index, name) in names.iter().enumerate() {
                if !assessable.contains(&name.as_str()) {
                    return Err(context.error(
                        &format!("assessment.outputs[{index}]"),
                        format!(
                            "`{name}` is not an output of the scenario with an impact factor (displacements, \
                             reactions, section forces and deck resultants; those are: {})",
                            assessable.join(", ")
                        ),
                    ));
                }
            }
            names.clone()
        }
    };
    if outputs.is_empty() {
        return Err(
            context.error("assessment.outputs", "the scenario has no displacement or reaction output to assess")
        );
    }
    let metric = match input.metric.as_deref() {
        None | Some("impact_factor") => Metric::ImpactFactor,
        Some("dif_increment") => Metric::DifIncrement,
        Some(other) => {
            return Err(context.error("assessment.metric", format!("`{other}`: use impact_factor or dif_increment")));
        }
    };
    let span_m = match input.span_m {
        None => {
            let supports = scenario.bridge.support_positions();
            supports.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max)
        }
        Some(span) if span.is_finite() && span > 0.0 => span,
        Some(span) => return Err(context.error("assessment.span_m", format!("must be positive, got {span}"))),
    };
    let default_codes = ["aashto", "din1072", "jshb", "ohbdc"].map(String::from).to_vec();
    let mut codes = Vec::new();
    for (index, name) in input.codes.clone().unwrap_or(default_codes).iter().enumerate() {
        let value = match name.as_str() {
            "aashto" => code_impact_factor(DesignCode::AashtoStandard, span_m),
            "din1072" => code_impact_factor(DesignCode::Din1072, span_m),
            "jshb" => code_impact_factor(DesignCode::Jshb, span_m),
            "ohbdc" => code_impact_factor(DesignCode::Ohbdc, span_m),
            "lrfd_deck_joints" => aashto_lrfd_dynamic_load_allowance(LrfdComponent::DeckJoints),
            "lrfd_fatigue" => aashto_lrfd_dynamic_load_allowance(LrfdComponent::Fatigue),
            "lrfd_other" => aashto_lrfd_dynamic_load_allowance(LrfdComponent::Other),
            "en1991_joint" => match input.joint_distance_m {
                Some(distance) if distance.is_finite() && distance >= 0.0 => {
                    eurocode_expansion_joint_factor(distance) - 1.0
                }
                _ => {
                    return Err(context.error(
                        "assessment.joint_distance_m",
                        "`en1991_joint` needs joint_distance_m (m, >= 0): the section's distance from the joint",
                    ));
                }
            },
            other => {
                return Err(context.error(
                    &format!("assessment.codes[{index}]"),
                    format!(
                        "`{other}`: use aashto, din1072, jshb, ohbdc, lrfd_deck_joints, lrfd_fatigue, lrfd_other, en1991_joint"
                    ),
                ));
            }
        };
        codes.push(CodeValue { code: name.clone(), value });
    }
    let mut targets = Vec::new();
    for (index, name) in input.targets.clone().unwrap_or_else(|| vec!["source".into()]).iter().enumerate() {
        match name.as_str() {
            "source" => targets.extend_from_slice(&SOURCE_TARGETS),
            "en1990_rc2" => targets.extend_from_slice(&EN1990_RC2_TARGETS),
            "aashto_lrfd" => targets.extend_from_slice(&AASHTO_LRFD_TARGETS),
            other => {
                return Err(context.error(
                    &format!("assessment.targets[{index}]"),
                    format!("`{other}`: use source, en1990_rc2 or aashto_lrfd"),
                ));
            }
        }
    }
    let vehicles_per_day = match &input.traffic {
        None => None,
        Some(traffic) => Some(
            TrafficVolume {
                vehicles_per_hour_per_lane: traffic.vehicles_per_hour_per_lane,
                hours_per_day: traffic.hours_per_day,
                heavy_fraction: traffic.heavy_fraction,
                class_fraction: traffic.class_fraction,
            }
            .vehicles_per_day()
            .map_err(|error| context.error("assessment.traffic", error.to_string()))?,
        ),
    };
    Ok(Assessment { outputs, metric, span_m, codes, targets, vehicles_per_day })
}

/// Column name of a tyre's DLC: `<vehicle>_<tyre>_dlc` with anything but ASCII letters, digits,
/// `_` and `-` made `_`.
pub fn wheel_column(vehicle: &str, tyre: &str) -> String {
    format!("{vehicle}_{tyre}_dlc").replace(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'), "_")
}

/// Column name of an output's figure `what` (`dif`, `impact_factor`, `dynamic_extreme`,
/// `static_extreme`): `<name>_<what>` with commas, quotes, line breaks and spaces made `_`.
pub fn output_column(name: &str, what: &str) -> String {
    format!("{name}_{what}").replace([',', '"', '\n', '\r', ' '], "_")
}

/// The axle bodies (indices into the vehicle's bodies) of a multibody vehicle, front first as
/// listed; a moving force or a sprung mass counts as one axle (index 0).
pub fn axle_bodies(model: &VehicleModel) -> Vec<usize> {
    match model {
        VehicleModel::Multibody { assembled, .. } => {
            assembled.is_axle.iter().enumerate().filter(|(_, axle)| **axle).map(|(body, _)| body).collect()
        }
        VehicleModel::MovingForce(_) | VehicleModel::SprungMass { .. } => vec![0],
    }
}

/// Scales the static load of axle `axle` (see [`Target::AxleLoadFactor`]) by `factor`.
pub fn scale_axle(model: &mut VehicleModel, axle: usize, factor: f64, scale_springs: bool) -> Result<(), ValueError> {
    let body = *axle_bodies(model).get(axle).ok_or(ValueError::NoAxle { axle })?;
    match model {
        VehicleModel::Multibody { vehicle, assembled } => {
            let changed = scale_axle_load(vehicle, body, factor, scale_springs)?;
            **assembled = assemble(&changed)?;
            **vehicle = changed;
            Ok(())
        }
        VehicleModel::MovingForce(_) | VehicleModel::SprungMass { .. } => scale_vehicle(model, factor, scale_springs),
    }
}

/// Scales a vehicle's masses (and so its static loads) by `factor`, and its suspension and tyre
/// springs too if `scale_springs` (keeping the static deflections and the bounce frequencies).
pub fn scale_vehicle(model: &mut VehicleModel, factor: f64, scale_springs: bool) -> Result<(), ValueError> {
    match model {
        VehicleModel::MovingForce(load) => *load *= factor,
        VehicleModel::SprungMass { mass, stiffness, .. } => {
            *mass *= factor;
            if scale_springs {
                *stiffness *= factor;
            }
        }
        VehicleModel::Multibody { vehicle, assembled } => {
            let mut scaled = (**vehicle).clone();
            for body in &mut scaled.bodies {
                body.mass_kg *= factor;
                for rotation in [&mut body.roll, &mut body.pitch] {
                    if let Rotation::Inertia(inertia) = rotation {
                        *inertia *= factor;
                    }
                }
            }
            if scale_springs {
                for suspension in &mut scaled.suspensions {
                    suspension.stiffness_n_per_m *= factor;
                }
                for tyre in &mut scaled.tyres {
                    tyre.stiffness_n_per_m *= factor;
                }
            }
            **assembled = assemble(&scaled)?;
            **vehicle = scaled;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn referenced_files_are_the_vehicle_files_mesh_and_road_profile_joined_to_the_scenario_folder() {
        let table: toml::Table = toml::from_str(
            r#"
[bridge.mesh]
file = "meshes/deck.msh"
[[vehicles]]
model = { kind = "preset", name = "x" }
[[vehicles]]
model = { kind = "file", path = "truck.toml" }
[road]
profile = { path = "profile.csv" }
"#,
        )
        .unwrap();
        let files = referenced_files(Path::new("runs/scenario.toml"), &table);
        let expected: Vec<(String, PathBuf)> = vec![
            ("vehicles[1].model.path".into(), "runs/truck.toml".into()),
            ("bridge.mesh.file".into(), "runs/meshes/deck.msh".into()),
            ("road.profile.path".into(), "runs/profile.csv".into()),
        ];
        assert_eq!(files, expected);
    }
}
