//! Code live loads beside a Monte Carlo study (issue 20, item 3): a study file's
//! `[design_loads]` names codes (`hl93`, `lm1`, `jshb`) and outputs; the codes' live loads are
//! placed on each output's influence surface for the worst effect once per study, on the study's
//! prepared bridge ([`study_design_effects`], the same placement as `hashi influence --code`:
//! [`crate::influence::design_loads`]), and each variant's samples are set beside the design
//! effects ([`design_ratios`], a pure function of the samples' extremes).
//!
//! Per output, code and sense (maximum: the largest effect, ≥ 0; minimum: the smallest, ≤ 0),
//! the sample's dynamic extreme of that sense (its largest dynamic value for the maximum, its
//! smallest for the minimum: `samples.csv`'s `<name>_max_dynamic` and `<name>_min_dynamic`) is
//! divided by the design static effect without and with the code's dynamic allowance. A ratio
//! above 1 is an extreme beyond the design effect in its own sense. Over the samples: the mean,
//! the 95th percentile ([`PERCENTILE`]) and the largest ratio, the extreme that gives the
//! largest, and the count and fraction of samples whose ratio to the effect with the allowance
//! exceeds 1 (the dynamic extreme exceeds the code's design value). A sense whose design effect
//! is zero (no adverse part of the influence surface: a simple span's upward deflection) has no
//! ratios.
//!
//! Units: effects and extremes in the output's unit (m, N, N m, N m/m, ...; displacements up
//! positive, reactions upward, moments sagging positive); ratios and fractions dimensionless.

use std::collections::BTreeMap;

use hashi_core::stats::plotting_position_quantile;
use hashi_input::design_loads::DesignCodeChoice;
use hashi_input::scenario::Scenario;
use hashi_input::study_file::StudyDesignLoads;
use serde::{Deserialize, Serialize};

use crate::influence::{
    CodeDesignRecord, DesignEffectRecord, InfluenceError, TRANSVERSAL_MODEL, design_loads_observed,
};
use crate::progress::{Observer, Progress};
use crate::transit_run::PreparedBridge;

/// The non-exceedance probability of the percentile reported beside the mean and the largest.
pub const PERCENTILE: f64 = 0.95;

/// How the percentile is read from the samples (`summary.json`'s `design_loads.percentile`).
pub const PERCENTILE_DEFINITION: &str = "p95: the sample quantile of non-exceedance probability 0.95 at the Weibull \
     plotting positions i/(n + 1) of the probability papers, linear between them and the largest sample beyond \
     n/(n + 1) (Hyndman & Fan 1996, definition 6)";

/// The design effect of one sense (output's unit, signed).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SenseDesignEffect {
    /// The design static effect: the governing placement without a dynamic allowance, times the
    /// multiple presence factor (≥ 0 for the maximum, ≤ 0 for the minimum).
    pub static_effect: f64,
    /// The same with the code's dynamic allowance (the design value the code asks for).
    pub with_allowance: f64,
    /// Lanes loaded.
    pub loaded_lanes: usize,
    /// The multiple presence factor applied.
    pub multiple_presence_factor: f64,
}

impl From<&DesignEffectRecord> for SenseDesignEffect {
    fn from(record: &DesignEffectRecord) -> SenseDesignEffect {
        SenseDesignEffect {
            static_effect: record.static_effect,
            with_allowance: record.with_allowance,
            loaded_lanes: record.loaded_lanes,
            multiple_presence_factor: record.multiple_presence_factor,
        }
    }
}

/// A code's dynamic allowance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignAllowance {
    /// `increment` or `included` (in the load model's values).
    pub kind: String,
    /// The increment (0.33 = +33 %), if one.
    pub value: Option<f64>,
    /// The loads it multiplies.
    pub applies_to: Option<String>,
}

/// One code's design effects on one output.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CodeDesignEffects {
    /// `hl93`, `lm1` or `jshb`.
    pub code: DesignCodeChoice,
    /// Its name.
    pub name: String,
    /// Where its values come from.
    pub citation: String,
    /// Its dynamic allowance.
    pub allowance: DesignAllowance,
    /// The largest effect.
    pub maximum: SenseDesignEffect,
    /// The smallest effect.
    pub minimum: SenseDesignEffect,
}

impl From<&CodeDesignRecord> for CodeDesignEffects {
    fn from(record: &CodeDesignRecord) -> CodeDesignEffects {
        CodeDesignEffects {
            code: record.code,
            name: record.name.to_string(),
            citation: record.citation.to_string(),
            allowance: DesignAllowance {
                kind: record.allowance.kind.to_string(),
                value: record.allowance.value,
                applies_to: record.allowance.applies_to.map(str::to_string),
            },
            maximum: SenseDesignEffect::from(&record.maximum),
            minimum: SenseDesignEffect::from(&record.minimum),
        }
    }
}

/// The design effects of the codes on one output.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OutputDesignEffects {
    /// Its quantity (`displacement`, `reaction`, `bending_moment`, ...).
    pub quantity: String,
    /// The unit of its effects and extremes (`m`, `N`, `N m`, ...).
    pub unit: String,
    /// Per code, in the study file's order.
    pub codes: Vec<CodeDesignEffects>,
}

/// The design static effects of a study (`summary.json`'s `design_loads`), computed once per
/// study on its prepared bridge.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudyDesignEffects {
    /// The codes, in the study file's order.
    pub codes: Vec<DesignCodeChoice>,
    /// The carriageway (m) of the scenario's `[design_loads]`.
    pub carriageway_y_m: [f64; 2],
    /// Its lateral step (m).
    pub lateral_step_m: f64,
    /// The largest spacing of the influence surfaces' stations along the bridge (m).
    pub spacing_m: f64,
    /// How loads are placed across ([`TRANSVERSAL_MODEL`]).
    pub transversal_model: String,
    /// How the 95th percentiles of the variants' ratios are read ([`PERCENTILE_DEFINITION`]).
    pub percentile: String,
    /// Per output of the study's `[design_loads]`.
    pub outputs: BTreeMap<String, OutputDesignEffects>,
}

/// The mean, 95th percentile and largest of a set of ratios (dimensionless).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RatioStatistics {
    /// Mean.
    pub mean: f64,
    /// The 95th percentile ([`PERCENTILE_DEFINITION`]).
    pub p95: f64,
    /// Largest.
    pub max: f64,
}

/// One variant's samples beside one code's design effect of one sense.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SenseRatios {
    /// Samples with a dynamic extreme of this sense.
    pub samples: usize,
    /// The most adverse of their extremes: the largest dynamic value for the maximum, the
    /// smallest for the minimum (output's unit).
    pub extreme: f64,
    /// Extreme / design static effect.
    pub over_static: RatioStatistics,
    /// Extreme / design effect with the code's allowance.
    pub over_with_allowance: RatioStatistics,
    /// Samples whose extreme lies beyond the design effect with the allowance (ratio > 1).
    pub exceedances: usize,
    /// `exceedances / samples`: the probability per passage of exceeding the code's design
    /// value, estimated by counting.
    pub exceedance_fraction: f64,
}

/// One variant's samples beside one code's design effects on one output
/// (`summary.json`'s `variants[i].outputs.NAME.design_loads[k]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CodeDesignRatios {
    /// `hl93`, `lm1` or `jshb`.
    pub code: DesignCodeChoice,
    /// The maximum sense (the samples' largest dynamic values); `null` when the design maximum
    /// is zero or there are no samples.
    pub maximum: Option<SenseRatios>,
    /// The minimum sense (the samples' smallest dynamic values); `null` likewise.
    pub minimum: Option<SenseRatios>,
}

/// The design loads of a study could not be placed on an output's influence surface.
#[derive(Debug, thiserror::Error)]
#[error("design loads on output `{output}`: {error}")]
pub struct DesignLoadsError {
    /// The output.
    pub output: String,
    /// Why (boxed: a run error is large).
    #[source]
    pub error: Box<InfluenceError>,
}

/// The design effects of the codes of `design` on each of its outputs of `scenario` on its
/// prepared `bridge`: each output's influence surface sampled once (stations every
/// `design.spacing_m` at most along, the lateral step of the scenario's `[design_loads]`
/// across) and every code placed on it for the worst effect ([`design_loads`]).
///
/// Reports to `observer` after each code on each output
/// ([`crate::progress::Phase::StaticSolutions`], `done` of outputs × codes), which can cancel
/// between them (`RunError::Cancelled` inside the error).
pub fn study_design_effects(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    design: &StudyDesignLoads,
    observer: &mut dyn Observer,
) -> Result<StudyDesignEffects, DesignLoadsError> {
    let mut outputs = BTreeMap::new();
    let codes = design.codes.len() as u64;
    let total = Some(design.outputs.len() as u64 * codes);
    for (index, output) in design.outputs.iter().enumerate() {
        let before = index as u64 * codes;
        let mut overall =
            |progress: Progress| observer.report(Progress { done: before + progress.done, total, ..progress });
        let outcome =
            design_loads_observed(bridge, scenario, output, design.spacing_m, &design.codes, None, &mut overall)
                .map_err(|error| DesignLoadsError { output: output.clone(), error: Box::new(error) })?;
        let report = outcome.report;
        outputs.insert(
            output.clone(),
            OutputDesignEffects {
                quantity: report.quantity.to_string(),
                unit: report.units.get("effect").copied().unwrap_or("-").to_string(),
                codes: report.codes.iter().map(CodeDesignEffects::from).collect(),
            },
        );
    }
    let loads = &scenario.design_loads;
    Ok(StudyDesignEffects {
        codes: design.codes.clone(),
        carriageway_y_m: [loads.carriageway.0, loads.carriageway.1],
        lateral_step_m: loads.lateral_step_m,
        spacing_m: design.spacing_m,
        transversal_model: TRANSVERSAL_MODEL.to_string(),
        percentile: PERCENTILE_DEFINITION.to_string(),
        outputs,
    })
}

/// The mean, [`PERCENTILE`] quantile and largest of `ratios` (non-empty, finite).
fn ratio_statistics(ratios: &[f64]) -> Option<RatioStatistics> {
    let p95 = plotting_position_quantile(ratios, PERCENTILE).ok()?;
    Some(RatioStatistics {
        mean: ratios.iter().sum::<f64>() / ratios.len() as f64,
        p95,
        max: ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    })
}

/// The samples' dynamic extremes of one sense (`extremes`, output's unit: each sample's largest
/// dynamic value for the maximum, its smallest for the minimum) beside the design effect of
/// that sense: `None` when the design effect is zero (no adverse part to compare with) or there
/// is no finite extreme.
pub fn sense_ratios(effect: &SenseDesignEffect, extremes: &[f64]) -> Option<SenseRatios> {
    if effect.static_effect == 0.0 || effect.with_allowance == 0.0 {
        return None;
    }
    let extremes: Vec<f64> = extremes.iter().copied().filter(|value| value.is_finite()).collect();
    let over_static: Vec<f64> = extremes.iter().map(|value| value / effect.static_effect).collect();
    let over_with_allowance: Vec<f64> = extremes.iter().map(|value| value / effect.with_allowance).collect();
    let statistics_static = ratio_statistics(&over_static)?;
    let statistics_allowance = ratio_statistics(&over_with_allowance)?;
    // The extreme of the largest ratio: the most adverse in this sense.
    let worst = over_static.iter().enumerate().fold(0, |best, (k, r)| if *r > over_static[best] { k } else { best });
    let exceedances = over_with_allowance.iter().filter(|ratio| **ratio > 1.0).count();
    Some(SenseRatios {
        samples: extremes.len(),
        extreme: extremes[worst],
        over_static: statistics_static,
        over_with_allowance: statistics_allowance,
        exceedances,
        exceedance_fraction: exceedances as f64 / extremes.len() as f64,
    })
}

/// One variant's samples of one output beside its design effects, per code in `effects`'
/// order: `max_dynamic` and `min_dynamic` are the samples' largest and smallest dynamic values
/// (output's unit; `samples.csv`'s `<name>_max_dynamic` and `<name>_min_dynamic`).
pub fn design_ratios(effects: &OutputDesignEffects, max_dynamic: &[f64], min_dynamic: &[f64]) -> Vec<CodeDesignRatios> {
    effects
        .codes
        .iter()
        .map(|code| CodeDesignRatios {
            code: code.code,
            maximum: sense_ratios(&code.maximum, max_dynamic),
            minimum: sense_ratios(&code.minimum, min_dynamic),
        })
        .collect()
}
