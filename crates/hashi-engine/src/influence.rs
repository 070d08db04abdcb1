//! Influence lines of a transit output along the vehicles' paths (`hashi influence`): the
//! output under a unit downward force (1 N) moved along each tyre track, from the same exact
//! static solutions the DIF's static counterparts use (one solve per output by reciprocity:
//! [`crate::transit_run::static_response`]). The static counterpart of a transit is the sum of
//! the static wheel loads times this line at the tyres' positions.
//!
//! Units: x and y in m; values in the output's unit per N (m/N for a displacement, N/N for a
//! reaction, N m/N for a bending moment), with the output's sign convention (displacements up
//! positive, so a downward load gives negative values; reactions upward positive; moments
//! sagging positive).

use std::collections::BTreeMap;

use hashi_core::fem::ShellResultant;
use hashi_core::interaction::Direction;
use hashi_core::live_loads::{
    CodeDesign, CodeModel, DesignEffect, DynamicAllowance, InfluenceSurface, JshbEffect, JshbLLoading, LaneLoading,
    LiveLoadClass, LiveLoadError, design_effects,
};
use hashi_input::scenario::{Quantity, Scenario, ScenarioOutput, quantity_unit, sanitised_name};
use serde::Serialize;

use crate::progress::{Observer, Phase, Silent};
use crate::transit_run::{OutputSummary, PreparedBridge, RunError, StaticResponse, static_response};

/// One tyre track: the line at a constant y.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Track {
    /// The column name (`VEHICLE_y_Y`, Y in m with `m` for a minus sign and `p` for a point).
    pub name: String,
    /// The vehicle whose tyres run here.
    pub vehicle: String,
    /// y of the track (m).
    pub y_m: f64,
    /// The output per N of downward force at each x (output's unit / N).
    pub values: Vec<f64>,
}

/// The influence lines of one output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InfluenceLines {
    /// The output's name.
    pub output: String,
    /// Its quantity (`displacement`, `reaction`, ...).
    pub quantity: &'static str,
    /// The unit of the values: the output's unit per N (e.g. `m/N`).
    pub unit: String,
    /// The positions along the bridge (m), from its first to its last x.
    pub x_m: Vec<f64>,
    /// One line per distinct tyre track of the scenario's vehicles.
    pub tracks: Vec<Track>,
}

/// Why influence lines could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum InfluenceError {
    /// No output of that name.
    #[error("no output `{name}`; the outputs are: {known}")]
    UnknownOutput {
        /// The name asked for.
        name: String,
        /// The scenario's outputs.
        known: String,
    },
    /// The output has no static counterpart (a velocity or an acceleration).
    #[error("output `{0}` is a {1}: it has no static response, so no influence line")]
    NoStaticResponse(String, &'static str),
    /// The spacing is not a positive length.
    #[error("the spacing {0} m is not a positive length")]
    Spacing(f64),
    /// The static solution could not be formed.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The code loads could not be placed.
    #[error("{code}: {error}")]
    LiveLoad {
        /// The code.
        code: &'static str,
        /// Why.
        error: LiveLoadError,
    },
    /// JSHB's span is unknown (a bridge with fewer than two support lines).
    #[error("JSHB L loading: the bridge has no span; give [design_loads] span_m (m)")]
    NoSpan,
}

/// The output's definition, its exact static response and the stations along the bridge
/// (m, every `spacing_m` at most).
fn output_response<'a>(
    bridge: &PreparedBridge,
    scenario: &'a Scenario,
    output: &str,
    spacing_m: f64,
) -> Result<(&'a ScenarioOutput, StaticResponse, Vec<f64>), InfluenceError> {
    if !(spacing_m.is_finite() && spacing_m > 0.0) {
        return Err(InfluenceError::Spacing(spacing_m));
    }
    let Some(definition) = scenario.outputs.iter().find(|candidate| candidate.name == output) else {
        let known = scenario.outputs.iter().map(|o| o.name.as_str()).collect::<Vec<_>>().join(", ");
        return Err(InfluenceError::UnknownOutput { name: output.to_string(), known });
    };
    let response = static_response(bridge, scenario, definition)?
        .ok_or_else(|| InfluenceError::NoStaticResponse(output.to_string(), definition.quantity.name()))?;
    let (start, end) = bridge.deck.extent_x();
    let intervals = ((end - start) / spacing_m).ceil().max(1.0) as usize;
    let x_m: Vec<f64> = (0..=intervals).map(|i| start + (end - start) * i as f64 / intervals as f64).collect();
    Ok((definition, response, x_m))
}

/// The influence lines of output `output` of `scenario` on its prepared `bridge`, sampled every
/// `spacing_m` (m, at most; the bridge's length is divided evenly) along each distinct tyre
/// track of its vehicles (lateral offset ± each tyre's position, mirrored for vehicles along
/// −x).
pub fn influence_lines(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    output: &str,
    spacing_m: f64,
) -> Result<InfluenceLines, InfluenceError> {
    let (definition, response, x_m) = output_response(bridge, scenario, output, spacing_m)?;
    let quantity = definition.quantity.name();
    let mut tracks: Vec<Track> = Vec::new();
    for vehicle in &scenario.vehicles {
        let sign = vehicle.direction.sign();
        for tyre in &vehicle.model.transit_vehicle().tyres {
            let y = vehicle.lateral_offset + sign * tyre.lateral_position;
            if tracks.iter().any(|track| (track.y_m - y).abs() < 1e-9) {
                continue;
            }
            let label = format!("{y}").replace('-', "m").replace('.', "p");
            tracks.push(Track {
                name: format!("{}_y_{label}", sanitised_name(&vehicle.name)),
                vehicle: vehicle.name.clone(),
                y_m: y,
                values: x_m.iter().map(|x| response.unit_load_response(bridge.deck.as_ref(), *x, y)).collect(),
            });
        }
    }
    Ok(InfluenceLines {
        output: output.to_string(),
        quantity,
        unit: format!("{}/N", quantity_unit(quantity)),
        x_m,
        tracks,
    })
}

/// The layout version of a design-loads report ([`DesignLoadsReport`]).
pub const DESIGN_LOADS_SCHEMA_VERSION: u32 = 1;

/// The transversal simplification, as the report states it.
pub const TRANSVERSAL_MODEL: &str = "influence surface: the output under a unit load at the grid's (x, y), linear \
     between rows across and between stations along; lanes side by side as one block shifted across the \
     carriageway in lateral steps (the remaining area at its edges); distributed loads on the adverse part of \
     every row only; HL-93 vehicles moved across their lane (wheels 0.6 m inside its edges) with the 3.0 m lane \
     load centred on them; LM1 tandems on the lane axes, lanes numbered for the worst effect; JSHB's 5.5 m main \
     loading moved across, p1 one window along the bridge over the whole width";

/// A code model of `hashi influence --code` and of a study's `[design_loads] codes`.
pub use hashi_input::design_loads::DesignCodeChoice;

/// The figures of the same output in a transit (from its summary).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TransitFigures {
    /// The largest dynamic value (output's unit).
    pub max_dynamic: f64,
    /// The smallest dynamic value (output's unit).
    pub min_dynamic: f64,
    /// The static extreme of the transit's own vehicles (output's unit), if any.
    pub static_extreme: Option<f64>,
    /// The transit's DIF = 1 + ΔY / |Y_st|, if any.
    pub dif: Option<f64>,
}

impl From<&OutputSummary> for TransitFigures {
    fn from(summary: &OutputSummary) -> TransitFigures {
        TransitFigures {
            max_dynamic: summary.max_dynamic,
            min_dynamic: summary.min_dynamic,
            static_extreme: summary.static_extreme,
            dif: summary.dif,
        }
    }
}

/// The code factors used.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FactorsRecord {
    /// HL-93.
    Hl93 {
        /// Multiple presence factors for 1, 2, … loaded lanes.
        multiple_presence: Vec<f64>,
        /// IM on the truck and tandem.
        dynamic_load_allowance: f64,
    },
    /// LM1.
    Lm1 {
        /// α_Q1..3.
        alpha_tandem: [f64; 3],
        /// α_q1, α_q2, … (the last for further lanes).
        alpha_udl: Vec<f64>,
        /// α_qr.
        alpha_remaining: f64,
    },
    /// JSHB.
    Jshb {
        /// `A` or `B`.
        live_load: &'static str,
        /// The span L (m).
        span_m: f64,
        /// p1 (Pa) and its loaded length D (m).
        p1_pa: f64,
        /// D (m).
        loaded_length_m: f64,
        /// p2 (Pa).
        p2_pa: f64,
        /// The impact coefficient i = 20 / (50 + L).
        impact: f64,
    },
}

/// The code's dynamic allowance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AllowanceRecord {
    /// `increment` or `included` (in the load model's values).
    pub kind: &'static str,
    /// The increment (0.33 = +33 %), if one.
    pub value: Option<f64>,
    /// The loads it multiplies.
    pub applies_to: Option<&'static str>,
    /// 1 + the increment: what stands beside a transit's DIF.
    pub dif_equivalent: Option<f64>,
}

/// An axle group in the governing placement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VehicleRecord {
    /// `design truck`, `design tandem`, `tandem system`.
    pub vehicle: &'static str,
    /// `increasing` (lead axle toward +x) or `decreasing`.
    pub direction: &'static str,
    /// Axle loads (N), lead first.
    pub axle_loads_n: Vec<f64>,
    /// Axle positions x (m), lead first.
    pub axle_x_m: Vec<f64>,
    /// Gaps between consecutive axles (m).
    pub gaps_m: Vec<f64>,
    /// Whether each axle counts (HL-93 neglects those off the adverse part).
    pub counted: Vec<bool>,
    /// y of the two wheel lines (m).
    pub wheel_y_m: [f64; 2],
    /// Its static effect (output's unit, signed).
    pub static_effect: f64,
}

/// A distributed load in the governing placement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DistributedRecord {
    /// `lane load`, `UDL`, `p1`, `p2`.
    pub load: &'static str,
    /// Intensity (Pa, downward).
    pub intensity_pa: f64,
    /// The strip across (m).
    pub y_m: [f64; 2],
    /// A fixed-length load's window along x (m): JSHB's p1.
    pub window_x_m: Option<[f64; 2]>,
    /// The loaded parts along the strip's centre line (m).
    pub loaded_x_m: Vec<[f64; 2]>,
    /// Their total length (m).
    pub loaded_length_m: f64,
    /// Its static effect (output's unit, signed).
    pub static_effect: f64,
}

/// A lane (or strip) in the governing placement.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LaneRecord {
    /// `design lane 1`, `notional lane 1`, `remaining area`, `main loading`, `half intensity`.
    pub name: String,
    /// The strip across (m).
    pub y_m: [f64; 2],
    /// Its static effect (output's unit, signed; before a multiple presence factor).
    pub static_effect: f64,
    /// The vehicle, if any.
    pub vehicle: Option<VehicleRecord>,
    /// The distributed loads.
    pub distributed: Vec<DistributedRecord>,
}

/// The design effect of one sense.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DesignEffectRecord {
    /// The design static effect (output's unit, signed): the governing placement without a
    /// dynamic allowance, times the multiple presence factor.
    pub static_effect: f64,
    /// The same with the code's dynamic allowance (the design effect the code asks for).
    pub with_allowance: f64,
    /// Lanes loaded.
    pub loaded_lanes: usize,
    /// The multiple presence factor applied.
    pub multiple_presence_factor: f64,
    /// The transit's dynamic extreme of this sense over the design static effect (when a
    /// transit is given and the design effect is not zero).
    pub dynamic_over_static: Option<f64>,
    /// The transit's dynamic extreme over the effect with the allowance.
    pub dynamic_over_with_allowance: Option<f64>,
    /// What each loaded lane carries.
    pub lanes: Vec<LaneRecord>,
}

/// One code's design effects.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CodeDesignRecord {
    /// `hl93`, `lm1` or `jshb`.
    pub code: DesignCodeChoice,
    /// Its name.
    pub name: &'static str,
    /// Where its values come from.
    pub citation: &'static str,
    /// The factors used.
    pub factors: FactorsRecord,
    /// The dynamic allowance.
    pub allowance: AllowanceRecord,
    /// The largest effect.
    pub maximum: DesignEffectRecord,
    /// The smallest effect.
    pub minimum: DesignEffectRecord,
}

/// `hashi influence --code`'s result: the design static effects of the code models on one
/// output's influence surface, and beside a transit the ratios of its dynamic extremes to them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DesignLoadsReport {
    /// [`DESIGN_LOADS_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The scenario file.
    pub scenario: String,
    /// The output.
    pub output: String,
    /// Its quantity.
    pub quantity: &'static str,
    /// The units of the figures, by kind: `effect` (the output's), `position` (m), `load` (N),
    /// `intensity` (Pa).
    pub units: BTreeMap<&'static str, &'static str>,
    /// The carriageway (m).
    pub carriageway_y_m: [f64; 2],
    /// The lateral step (m).
    pub lateral_step_m: f64,
    /// The largest spacing of the stations along the bridge (m).
    pub spacing_m: f64,
    /// How loads are placed across ([`TRANSVERSAL_MODEL`]).
    pub transversal_model: &'static str,
    /// The transit's figures of the output, if one was given.
    pub transit: Option<TransitFigures>,
    /// Per code.
    pub codes: Vec<CodeDesignRecord>,
}

/// A design-loads report and the influence surface it was computed on.
#[derive(Clone, Debug)]
pub struct DesignLoadsOutcome {
    /// The report.
    pub report: DesignLoadsReport,
    /// The influence surface over the carriageway (output's unit per N).
    pub surface: InfluenceSurface,
}

/// The code model `choice` for `scenario`'s `[design_loads]` and an output of `quantity`.
fn code_model(choice: DesignCodeChoice, scenario: &Scenario, quantity: Quantity) -> Result<CodeModel, InfluenceError> {
    let loads = &scenario.design_loads;
    Ok(match choice {
        DesignCodeChoice::Hl93 => CodeModel::Hl93(loads.hl93.clone()),
        DesignCodeChoice::Lm1 => CodeModel::Lm1(loads.lm1.clone()),
        DesignCodeChoice::Jshb => {
            let span = loads.span_m.ok_or(InfluenceError::NoSpan)?;
            let effect = match quantity {
                Quantity::Reaction
                | Quantity::ShearForce
                | Quantity::DeckResultant(ShellResultant::TransverseShearX | ShellResultant::TransverseShearY) => {
                    JshbEffect::ShearForce
                }
                _ => JshbEffect::BendingMoment,
            };
            CodeModel::Jshb(JshbLLoading { class: loads.jshb_class, ..JshbLLoading::b_live_load(effect, span) })
        }
    })
}

fn factors(model: &CodeModel) -> FactorsRecord {
    match model {
        CodeModel::Hl93(hl93) => FactorsRecord::Hl93 {
            multiple_presence: hl93.multiple_presence.clone(),
            dynamic_load_allowance: hl93.dynamic_load_allowance,
        },
        CodeModel::Lm1(lm1) => FactorsRecord::Lm1 {
            alpha_tandem: lm1.alpha_tandem,
            alpha_udl: lm1.alpha_udl.clone(),
            alpha_remaining: lm1.alpha_remaining,
        },
        CodeModel::Jshb(jshb) => FactorsRecord::Jshb {
            live_load: match jshb.class {
                LiveLoadClass::A => "A",
                LiveLoadClass::B => "B",
            },
            span_m: jshb.span_m,
            p1_pa: jshb.p1_pa(),
            loaded_length_m: jshb.loaded_length_m(),
            p2_pa: jshb.p2_pa(),
            impact: jshb.impact(),
        },
    }
}

fn lane_record(lane: &LaneLoading) -> LaneRecord {
    LaneRecord {
        name: lane.name.clone(),
        y_m: [lane.y_m.0, lane.y_m.1],
        static_effect: lane.effect,
        vehicle: lane.vehicle.as_ref().map(|vehicle| VehicleRecord {
            vehicle: vehicle.vehicle,
            direction: match vehicle.placement.direction {
                Direction::Increasing => "increasing",
                Direction::Decreasing => "decreasing",
            },
            axle_loads_n: vehicle.axle_loads_n.clone(),
            axle_x_m: vehicle.placement.axle_x_m.clone(),
            gaps_m: vehicle.placement.gaps_m.clone(),
            counted: vehicle.placement.counted.clone(),
            wheel_y_m: vehicle.wheel_y_m,
            static_effect: vehicle.effect,
        }),
        distributed: lane
            .distributed
            .iter()
            .map(|load| DistributedRecord {
                load: load.load,
                intensity_pa: load.intensity_pa,
                y_m: [load.y_m.0, load.y_m.1],
                window_x_m: load.window_x_m.map(|(a, b)| [a, b]),
                loaded_x_m: load.loaded_x_m.iter().map(|(a, b)| [*a, *b]).collect(),
                loaded_length_m: load.loaded_x_m.iter().fold(0.0, |total, (a, b)| total + (b - a)),
                static_effect: load.effect,
            })
            .collect(),
    }
}

/// `numerator / denominator` when the denominator is not zero.
fn ratio(numerator: f64, denominator: f64) -> Option<f64> {
    (denominator != 0.0).then(|| numerator / denominator)
}

fn effect_record(effect: &DesignEffect, dynamic: Option<f64>) -> DesignEffectRecord {
    DesignEffectRecord {
        static_effect: effect.static_effect,
        with_allowance: effect.with_allowance,
        loaded_lanes: effect.loaded_lanes,
        multiple_presence_factor: effect.multiple_presence_factor,
        dynamic_over_static: dynamic.and_then(|value| ratio(value, effect.static_effect)),
        dynamic_over_with_allowance: dynamic.and_then(|value| ratio(value, effect.with_allowance)),
        lanes: effect.lanes.iter().map(lane_record).collect(),
    }
}

fn code_record(choice: DesignCodeChoice, design: &CodeDesign, transit: Option<&TransitFigures>) -> CodeDesignRecord {
    let allowance = match design.allowance {
        DynamicAllowance::Increment { value, applies_to } => AllowanceRecord {
            kind: "increment",
            value: Some(value),
            applies_to: Some(applies_to),
            dif_equivalent: Some(1.0 + value),
        },
        DynamicAllowance::Included => {
            AllowanceRecord { kind: "included", value: None, applies_to: None, dif_equivalent: None }
        }
    };
    CodeDesignRecord {
        code: choice,
        name: design.model.name(),
        citation: design.model.citation(),
        factors: factors(&design.model),
        allowance,
        maximum: effect_record(&design.maximum, transit.map(|t| t.max_dynamic)),
        minimum: effect_record(&design.minimum, transit.map(|t| t.min_dynamic)),
    }
}

/// The influence surface of output `output` of `scenario` on its prepared `bridge`: the output
/// (its unit per N) under a unit downward force at (x, y), with x every `spacing_m` at most
/// along the deck and y across the carriageway of `[design_loads]` (by default the bridge's) every
/// lateral step at most, each read from the one reciprocal solve the DIF uses, through the deck's
/// own interpolation (the surface over a shell deck's grid; on a beam deck it is linear in y,
/// the eccentricity acting through the twist).
pub fn influence_surface(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    output: &str,
    spacing_m: f64,
) -> Result<InfluenceSurface, InfluenceError> {
    sampled_surface(bridge, scenario, output, spacing_m).map(|(_, surface)| surface)
}

fn sampled_surface<'s>(
    bridge: &PreparedBridge,
    scenario: &'s Scenario,
    output: &str,
    spacing_m: f64,
) -> Result<(&'s ScenarioOutput, InfluenceSurface), InfluenceError> {
    let (definition, response, x_m) = output_response(bridge, scenario, output, spacing_m)?;
    let loads = &scenario.design_loads;
    let deck = bridge.deck.as_ref();
    let surface = InfluenceSurface::sample(&x_m, loads.carriageway, loads.lateral_step_m, |x, y| {
        response.unit_load_response(deck, x, y)
    })
    .map_err(|error| InfluenceError::LiveLoad { code: "influence surface", error })?;
    Ok((definition, surface))
}

/// The design static effects of the code models `codes` on the influence surface of output
/// `output` over the carriageway of `scenario`'s `[design_loads]` (lines every `spacing_m` at
/// most along the bridge and every lateral step across), with the governing placements; beside
/// `transit` (the same output's summary in a transit) the ratios of its dynamic extremes to
/// them.
pub fn design_loads(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    output: &str,
    spacing_m: f64,
    codes: &[DesignCodeChoice],
    transit: Option<&OutputSummary>,
) -> Result<DesignLoadsOutcome, InfluenceError> {
    design_loads_observed(bridge, scenario, output, spacing_m, codes, transit, &mut Silent)
}

/// [`design_loads`] reporting to `observer` after the surface is sampled and after each code
/// is placed ([`Phase::StaticSolutions`], `done` codes of `total`); the observer can cancel
/// between them ([`RunError::Cancelled`] inside [`InfluenceError::Run`]).
pub fn design_loads_observed(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    output: &str,
    spacing_m: f64,
    codes: &[DesignCodeChoice],
    transit: Option<&OutputSummary>,
    observer: &mut dyn Observer,
) -> Result<DesignLoadsOutcome, InfluenceError> {
    let total = Some(codes.len() as u64);
    let step = |observer: &mut dyn Observer, done: usize| {
        crate::progress::report(observer, Phase::StaticSolutions, done as u64, total)
            .map_err(|phase| InfluenceError::Run(RunError::Cancelled { phase }))
    };
    let (definition, surface) = sampled_surface(bridge, scenario, output, spacing_m)?;
    step(observer, 0)?;
    let loads = &scenario.design_loads;
    let transit = transit.map(TransitFigures::from);
    let mut records = Vec::with_capacity(codes.len());
    for choice in codes {
        let model = code_model(*choice, scenario, definition.quantity)?;
        let design = design_effects(&surface, &model, loads.lateral_step_m)
            .map_err(|error| InfluenceError::LiveLoad { code: model.name(), error })?;
        records.push(code_record(*choice, &design, transit.as_ref()));
        step(observer, records.len())?;
    }
    let quantity = definition.quantity.name();
    let units =
        BTreeMap::from([("effect", quantity_unit(quantity)), ("position", "m"), ("load", "N"), ("intensity", "Pa")]);
    let report = DesignLoadsReport {
        schema_version: DESIGN_LOADS_SCHEMA_VERSION,
        scenario: scenario.path.display().to_string(),
        output: output.to_string(),
        quantity,
        units,
        carriageway_y_m: [loads.carriageway.0, loads.carriageway.1],
        lateral_step_m: loads.lateral_step_m,
        spacing_m,
        transversal_model: TRANSVERSAL_MODEL,
        transit,
        codes: records,
    };
    Ok(DesignLoadsOutcome { report, surface })
}
