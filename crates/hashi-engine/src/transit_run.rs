//! The `hashi run` pipeline as a library: prepare the bridge once (assembly, checks, modes,
//! deck, static factor), then run any number of transit cases on it (traffic, road, time
//! stepping, outputs with their static counterparts and metrics). The Monte Carlo runner
//! reuses one [`PreparedBridge`] for every sample.

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use hashi_core::eigen::{EigenError, EigenOptions, EigenSolution, ModeSelection, solve_eigen_observed};
use hashi_core::fem::{
    AssembledSystem, Dof, ModelError, NodeId, ShellResultant, assemble, check_connectivity, check_stiffness,
    restraint_row,
};
use hashi_core::interaction::{
    ContactModel, Deck, InfluenceField, ModalProperties, ReactionOutput, RecordedStep, Recorder, Scheme, StepSolver,
    TransitError, TransitOptions, TransitResult, Traveller, simulate_recorded, stiffness_factor, superpose_step,
};
use hashi_core::linalg::{LinalgError, SparseFactor};
use hashi_core::metrics::{MajorPeriod, dynamic_load_coefficient, impact};
use hashi_core::signal::{
    FrequencyWeighting, LevelOptions, LevelWindow, ThirdOctaveOptions, dominant_frequency_hz, overall_level_db,
    periodogram, root_mean_square, running_levels, third_octave_levels, vibration_level_db,
};
use serde::{Deserialize, Serialize};

use crate::warning::Warning;
use hashi_input::error::InputError;
use hashi_input::model_file::GeneratedBridge;
use hashi_input::scenario::{LevelWindowSetting, Quantity, ReactionAt, Scenario, VehicleModel};

use crate::progress::{self, Observer, Phase, Silent};

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario is inconsistent with the bridge or the modes.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The bridge model.
    #[error("the bridge: {0}")]
    Model(#[from] ModelError),
    /// The eigen-analysis.
    #[error("the eigen-analysis: {0}")]
    Eigen(#[from] EigenError),
    /// The static factorisation.
    #[error("the static solve: {0}")]
    Linalg(#[from] LinalgError),
    /// The transit.
    #[error("the transit: {0}")]
    Transit(#[from] TransitError),
    /// No mode below the cut-off.
    #[error("no mode below the frequency cut-off; raise [modes]")]
    NoModes,
    /// The observer cancelled the run (nothing was written).
    #[error("cancelled during the {}", phase.label())]
    Cancelled {
        /// The phase that was running.
        phase: Phase,
    },
    /// No beam joins the axis nodes around a section-force output.
    #[error("no beam element of the bridge axis ends at x = {x_m} m for a section force")]
    NoSectionElement {
        /// The section (m).
        x_m: f64,
    },
    /// A vehicle stops before it has crossed.
    #[error("vehicle `{0}` stops before it has crossed the bridge")]
    VehicleStops(String),
    /// A result is NaN or infinite: the run stops rather than write it.
    #[error("{}{quantity} is not a finite number, so nothing is written; likely cause: {cause}",
        step.map_or(String::new(), |(step, time)| format!("step {step} (t = {time} s): ")))]
    NonFinite {
        /// The step and its time (s), for histories.
        step: Option<(usize, f64)>,
        /// What is not finite (e.g. `modal acceleration of mode 3`, `output \`midspan\` rms`).
        quantity: String,
        /// The likely cause and what to check.
        cause: String,
    },
}

/// The bridge, analysed once for any number of transits.
pub struct PreparedBridge {
    /// Assembled K and M.
    pub system: AssembledSystem,
    /// The retained modes.
    pub modes: EigenSolution,
    /// The deck seen through the modes (a beam axis or a plate grid).
    pub deck: Box<dyn Deck>,
    /// Modal frequencies and damping ratios.
    pub modal: ModalProperties,
    /// Cholesky factor of K for static counterparts.
    pub factor: SparseFactor,
    /// Periods of the retained modes (s).
    pub periods: Vec<f64>,
    /// Highest retained frequency (Hz).
    pub highest_hz: f64,
    /// The modes' selection and, for the default, why (`summary.json`'s `settings.modes`).
    pub modes_used: ModesRecord,
}

/// Assembles, checks and analyses the scenario's bridge.
pub fn prepare_bridge(scenario: &Scenario) -> Result<PreparedBridge, RunError> {
    prepare_bridge_observed(scenario, &mut Silent)
}

/// [`prepare_bridge`] reporting to `observer`: assembly, the eigen-analysis (converged modes of
/// the wanted count, at each Lanczos convergence check) and the static solutions; the observer
/// can cancel ([`RunError::Cancelled`]).
///
/// When the scenario omits `[modes]`, the modes are chosen here ([`default_cut_off_hz`]): all
/// below a cut-off that covers the run's excitation, doubled (at most
/// [`MAX_DEFAULT_DOUBLINGS`] times, at most [`MAX_DEFAULT_MODES`] modes) while some deck
/// output's [`modal static ratio`](modal_static_ratio) is off by more than
/// [`MODAL_STATIC_TOLERANCE`]; [`PreparedBridge::modes_used`] says what was chosen and why.
pub fn prepare_bridge_observed(scenario: &Scenario, observer: &mut dyn Observer) -> Result<PreparedBridge, RunError> {
    let cancelled = |phase| RunError::Cancelled { phase };
    let model = scenario.bridge.model();
    progress::report(observer, Phase::Assembly, 0, None).map_err(cancelled)?;
    check_connectivity(model)?;
    let system = assemble(model)?;
    check_stiffness(&system)?;
    let factor = stiffness_factor(&system)?;
    if !scenario.defaulted.modes {
        let analysis = analyse_modes(scenario, &system, scenario.selection, observer)?;
        let modes_used = ModesRecord::given(scenario.selection);
        return Ok(analysis.into_bridge(system, factor, modes_used));
    }
    let (mut cut_off, mut reason) = default_cut_off_hz(scenario);
    let mut analysis = analyse_modes(scenario, &system, ModeSelection::UpToFrequency(cut_off), observer)?;
    let mut selection = ModeSelection::UpToFrequency(cut_off);
    for _ in 0..MAX_DEFAULT_DOUBLINGS {
        // The check needs the run's traffic and times; a plan that fails (a given time step
        // too coarse, a vehicle that stops) fails again, with its message, in the run.
        let Ok(failing) = failing_outputs(scenario, &system, &factor, &analysis) else { break };
        let Some((worst, ratio)) = failing else { break };
        if analysis.modes.count() >= MAX_DEFAULT_MODES {
            break;
        }
        let mut next_selection = ModeSelection::UpToFrequency(2.0 * cut_off);
        let mut next = analyse_modes(scenario, &system, next_selection, observer)?;
        let capped = next.modes.count() > MAX_DEFAULT_MODES;
        if capped {
            next_selection = ModeSelection::Lowest(MAX_DEFAULT_MODES);
            next = analyse_modes(scenario, &system, next_selection, observer)?;
        }
        // A raised set the run would refuse (a given time step too coarse for it) is not used.
        if plan_transit_parts(&*next.deck, &next.periods, next.highest_hz, scenario).is_err() {
            break;
        }
        reason.push_str(&format!(
            "; raised to {} because output `{worst}` had modal_static_ratio {ratio:.4}",
            if capped { format!("the lowest {MAX_DEFAULT_MODES} modes") } else { format!("{:.4} Hz", 2.0 * cut_off) }
        ));
        cut_off *= 2.0;
        analysis = next;
        selection = next_selection;
        if capped {
            break;
        }
    }
    let modes_used = ModesRecord { default: true, reason: Some(reason), ..ModesRecord::given(selection) };
    Ok(analysis.into_bridge(system, factor, modes_used))
}

/// The modes of one selection, with what the transit needs of them.
struct ModalAnalysis {
    modes: EigenSolution,
    deck: Box<dyn Deck>,
    modal: ModalProperties,
    periods: Vec<f64>,
    highest_hz: f64,
}

impl ModalAnalysis {
    fn into_bridge(self, system: AssembledSystem, factor: SparseFactor, modes_used: ModesRecord) -> PreparedBridge {
        PreparedBridge {
            system,
            modes: self.modes,
            deck: self.deck,
            modal: self.modal,
            factor,
            periods: self.periods,
            highest_hz: self.highest_hz,
            modes_used,
        }
    }
}

/// The eigen-analysis of `selection`, the damping and the deck seen through the modes.
fn analyse_modes(
    scenario: &Scenario,
    system: &AssembledSystem,
    selection: ModeSelection,
    observer: &mut dyn Observer,
) -> Result<ModalAnalysis, RunError> {
    let cancelled = |phase| RunError::Cancelled { phase };
    let options = EigenOptions { selection, method: scenario.method, ..Default::default() };
    let modes = solve_eigen_observed(system.stiffness.as_ref(), system.mass.as_ref(), &options, &mut |eigen| {
        match progress::report(observer, Phase::EigenAnalysis, eigen.converged as u64, Some(eigen.wanted as u64)) {
            Ok(()) => ControlFlow::Continue(()),
            Err(_) => ControlFlow::Break(()),
        }
    })
    .map_err(|error| match error {
        EigenError::Cancelled { .. } => cancelled(Phase::EigenAnalysis),
        other => RunError::Eigen(other),
    })?;
    progress::report(observer, Phase::StaticSolutions, 0, None).map_err(cancelled)?;
    if modes.count() == 0 {
        return Err(RunError::NoModes);
    }
    let omega = modes.circular_frequencies();
    let ratios = scenario.damping.ratios(&omega).map_err(|error| InputError {
        file: scenario.path.clone(),
        line: None,
        column: None,
        field: Some("damping".into()),
        message: error.to_string(),
    })?;
    let deck = scenario.bridge.deck(&system.dofs, modes.shapes.as_ref()).map_err(|error| InputError {
        file: scenario.path.clone(),
        line: None,
        column: None,
        field: Some("bridge.mesh.deck_group".into()),
        message: error.to_string(),
    })?;
    let periods: Vec<f64> = omega.iter().map(|w| 2.0 * std::f64::consts::PI / w).collect();
    let highest_hz = omega.iter().copied().fold(0.0, f64::max) / (2.0 * std::f64::consts::PI);
    Ok(ModalAnalysis {
        modes,
        deck,
        modal: ModalProperties { circular_frequencies: omega, damping_ratios: ratios },
        periods,
        highest_hz,
    })
}

/// The largest |modal_static_ratio − 1| of a deck output accepted without a
/// [`Warning::ModalTruncation`]: the retained modes must give the output's exact static
/// response to within 2 %.
pub const MODAL_STATIC_TOLERANCE: f64 = 0.02;
/// The floor of the default cut-off (Hz) when `[modes]` is omitted.
pub const DEFAULT_CUT_OFF_HZ: f64 = 30.0;
/// The default cut-off covers this multiple of the vehicles' highest natural frequency (on a
/// rigid road), so that the bridge modes the vehicles drive are retained.
pub const VEHICLE_FREQUENCY_FACTOR: f64 = 1.5;
/// The shortest roughness wavelength (m) the default cut-off covers at the run's speed: shorter
/// wavelengths carry little of a road spectrum's power and are smoothed by the tyre's contact
/// patch (0.2 to 0.3 m long).
pub const SHORT_ROUGHNESS_WAVELENGTH_M: f64 = 1.0;
/// At most this many doublings of the default cut-off to pass the modal static check.
pub const MAX_DEFAULT_DOUBLINGS: usize = 4;
/// The default mode set never has more modes than this (it is then the lowest this many).
pub const MAX_DEFAULT_MODES: usize = 200;

/// The starting cut-off (Hz) of the default mode set and why: the largest of
/// [`DEFAULT_CUT_OFF_HZ`], [`VEHICLE_FREQUENCY_FACTOR`] × the vehicles' highest natural
/// frequency (on a rigid road), the passage frequency v / l of the shortest bump and, on a rough
/// road, v / [`SHORT_ROUGHNESS_WAVELENGTH_M`], at the highest initial (or tabulated) speed v.
pub fn default_cut_off_hz(scenario: &Scenario) -> (f64, String) {
    let mut cut_off = DEFAULT_CUT_OFF_HZ;
    let mut reason = format!("default: the modes below {DEFAULT_CUT_OFF_HZ} Hz");
    let mut cover = |hz: f64, what: String| {
        if hz.is_finite() && hz > cut_off {
            cut_off = hz;
            reason = format!("default: the modes below {hz:.4} Hz ({what})");
        }
    };
    let vehicle_hz = scenario
        .vehicles
        .iter()
        .flat_map(|vehicle| vehicle_frequencies_hz(&vehicle.model.transit_vehicle()))
        .fold(0.0, f64::max);
    cover(
        VEHICLE_FREQUENCY_FACTOR * vehicle_hz,
        format!("{VEHICLE_FREQUENCY_FACTOR} x the vehicles' highest frequency {vehicle_hz:.4} Hz"),
    );
    let fastest = scenario.vehicles.iter().map(|vehicle| highest_speed(&vehicle.speed, 0.0)).fold(0.0, f64::max);
    if let Some(length) = scenario.shortest_bump {
        cover(fastest / length, format!("the passage of the {length} m bump at {:.2} km/h", 3.6 * fastest));
    }
    if scenario.road.roughness.is_some() || scenario.road.measured.is_some() {
        cover(
            fastest / SHORT_ROUGHNESS_WAVELENGTH_M,
            format!("roughness of {SHORT_ROUGHNESS_WAVELENGTH_M} m wavelength at {:.2} km/h", 3.6 * fastest),
        );
    }
    (cut_off, reason)
}

/// The natural frequencies (Hz) of a vehicle on a rigid road: of (K_v + Σ k_t d dᵀ, M_v).
fn vehicle_frequencies_hz(vehicle: &hashi_core::interaction::TransitVehicle) -> Vec<f64> {
    if vehicle.dof_count() == 0 {
        return Vec::new();
    }
    let mut stiffness = vehicle.stiffness.clone();
    for tyre in &vehicle.tyres {
        stiffness += &tyre.displacement_map * tyre.displacement_map.transpose() * tyre.stiffness;
    }
    let Some(cholesky) = vehicle.mass.clone().cholesky() else { return Vec::new() };
    let Some(inverse) = cholesky.l().try_inverse() else { return Vec::new() };
    let reduced = &inverse * stiffness * inverse.transpose();
    let symmetric = (&reduced + reduced.transpose()) * 0.5;
    symmetric
        .symmetric_eigenvalues()
        .iter()
        .filter(|value| **value > 0.0)
        .map(|value| value.sqrt() / (2.0 * std::f64::consts::PI))
        .collect()
}

/// The retained modes and how they were chosen, as `summary.json` echoes them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModesRecord {
    /// `count` or `up_to_hz`.
    pub selection: String,
    /// The lowest this many modes (`selection = "count"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    /// All modes below this frequency (Hz; `selection = "up_to_hz"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub up_to_hz: Option<f64>,
    /// The scenario omitted `[modes]` and the engine chose them.
    pub default: bool,
    /// Why the default is what it is (the excitation it covers, and any raise for the modal
    /// static check).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

impl ModesRecord {
    fn given(selection: ModeSelection) -> ModesRecord {
        let (name, count, up_to_hz) = match selection {
            ModeSelection::Lowest(count) => ("count", Some(count), None),
            ModeSelection::UpToFrequency(hz) => ("up_to_hz", None, Some(hz)),
        };
        ModesRecord { selection: name.into(), count, up_to_hz, default: false, reason: None }
    }
}

/// Coefficients over the model's equations.
type Terms = Vec<(usize, f64)>;

/// The deck outputs whose static shape the modal check reads: their equations (a node's
/// expansion or the deck's distribution at the point) and their modal values.
fn shape_terms(
    output: &hashi_input::scenario::ScenarioOutput,
    system: &AssembledSystem,
    deck: &dyn Deck,
    modes: &EigenSolution,
) -> Option<(Terms, Vec<f64>)> {
    let internal_force = output.section.is_some() || output.member.is_some() || output.shell.is_some();
    let shape_quantity =
        matches!(output.quantity, Quantity::Displacement | Quantity::Velocity | Quantity::Acceleration);
    if output.support.is_some() || internal_force || !shape_quantity {
        return None;
    }
    let (m, shapes) = (modes.count(), &modes.shapes);
    let terms = match output.node {
        Some((node, dof)) => system.dofs.expansion(node, dof).to_vec(),
        None => deck.distribution(output.x, output.y)?,
    };
    let mut phi = vec![0.0; m];
    match output.node {
        Some(_) => {
            for (mode, value) in phi.iter_mut().enumerate() {
                *value = terms.iter().map(|(eq, c)| c * shapes[(*eq, mode)]).sum();
            }
        }
        None => {
            let mut slope = vec![0.0; m];
            deck.modal_vectors(output.x, output.y, &mut phi, &mut slope);
        }
    }
    Some((terms, phi))
}

/// The modal static ratio of an output: its static response from the retained modes,
/// r_modal = Σ_i (cᵀφ_i)(φ_iᵀ f)/ω_i² (M-normalised φ_i), over the exact one r = cᵀK⁻¹f, both
/// under the vehicles' static wheel loads f at the time of the exact static extreme (the
/// largest |r| of `exact`, the output's static counterpart history at `times`). `phi` holds
/// cᵀφ_i. None when the exact history is zero throughout.
pub fn modal_static_ratio(
    deck: &dyn Deck,
    modes: &EigenSolution,
    circular_frequencies: &[f64],
    phi: &[f64],
    traffic: &[hashi_core::interaction::Traveller],
    times: &[f64],
    exact: &[f64],
) -> Option<f64> {
    let (step, peak) =
        exact.iter().copied().enumerate().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).filter(|(_, v)| *v != 0.0)?;
    let time = times[step];
    let weights: Vec<f64> = phi.iter().zip(circular_frequencies).map(|(p, w)| p / (w * w)).collect();
    let mut modal = 0.0;
    for traveller in traffic {
        for tyre in &traveller.vehicle.tyres {
            let (x, y) = traveller.tyre_position(tyre, time);
            let Some(terms) = deck.distribution(x, y) else { continue };
            // A downward load W at (x, y): generalised force −W ψᵀφ_i on mode i.
            let response: f64 = weights
                .iter()
                .enumerate()
                .map(|(mode, weight)| weight * terms.iter().map(|(eq, c)| c * modes.shapes[(*eq, mode)]).sum::<f64>())
                .sum();
            modal -= tyre.static_load * response;
        }
    }
    Some(modal / peak)
}

/// The deck output of the modal check whose ratio is furthest from 1, if it is off by more
/// than [`MODAL_STATIC_TOLERANCE`], for the run `scenario` would make with `analysis`.
fn failing_outputs(
    scenario: &Scenario,
    system: &AssembledSystem,
    factor: &SparseFactor,
    analysis: &ModalAnalysis,
) -> Result<Option<(String, f64)>, RunError> {
    let plan = plan_transit_parts(&*analysis.deck, &analysis.periods, analysis.highest_hz, scenario)?;
    let times: Vec<f64> = (0..=plan.steps).map(|step| step as f64 * plan.time_step).collect();
    let shapes = &analysis.modes;
    let mut worst: Option<(String, f64)> = None;
    for output in &scenario.outputs {
        let Some((terms, phi)) = shape_terms(output, system, &*analysis.deck, shapes) else { continue };
        let exact = InfluenceField::new(factor, &terms).static_history(&*analysis.deck, &plan.traffic, &times);
        let Some(ratio) = modal_static_ratio(
            &*analysis.deck,
            shapes,
            &analysis.modal.circular_frequencies,
            &phi,
            &plan.traffic,
            &times,
            &exact,
        ) else {
            continue;
        };
        if (ratio - 1.0).abs() > MODAL_STATIC_TOLERANCE
            && worst.as_ref().is_none_or(|(_, other)| (ratio - 1.0).abs() > (other - 1.0).abs())
        {
            worst = Some((output.name.clone(), ratio));
        }
    }
    Ok(worst)
}

/// Summary of one deck output.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct OutputSummary {
    /// `displacement`, `velocity` or `acceleration`.
    pub quantity: String,
    /// Deck point x (m).
    pub x_m: f64,
    /// Deck point y (m).
    pub y_m: f64,
    /// Largest dynamic value (m, m/s or m/s², up positive).
    pub max_dynamic: f64,
    /// Smallest dynamic value.
    pub min_dynamic: f64,
    /// Static extreme Y_st (displacements; m, signed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_extreme: Option<f64>,
    /// Dynamic extreme in the direction of the static one (m, signed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dynamic_extreme: Option<f64>,
    /// DIF = 1 + ΔY/|Y_st| (the source's Fig. 4-1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dif: Option<f64>,
    /// ΔY/|Y_st|.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dif_increment_ratio: Option<f64>,
    /// Impact factor Y_dyn/Y_st − 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impact_factor: Option<f64>,
    /// RMS (accelerations, m/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms: Option<f64>,
    /// Vibration level VL (dB re 1e-5 m/s²).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vl_db: Option<f64>,
    /// Overall level of the 1/3-octave bands (dB).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub oal_db: Option<f64>,
    /// Dominant frequency (Hz).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dominant_frequency_hz: Option<f64>,
    /// Reactions: RMS of the part due to the bridge's inertia (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertia_rms: Option<f64>,
    /// Reactions: largest |part due to the bridge's inertia| (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertia_max_abs: Option<f64>,
    /// ISO 2631-1 maximum transient vibration value: the largest 1 s linear running RMS
    /// (accelerations, m/s², unweighted, over `level_window`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mtvv_m_per_s2: Option<f64>,
    /// The largest exponentially time-weighted vibration level (τ = 0.63 s as in JIS C 1510
    /// meters; dB re 1e-5 m/s², unweighted, over `level_window`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vl_max_db: Option<f64>,
    /// The time window and meter settings of every level of this output (`rms`, `vl_db`,
    /// `oal_db`, `dominant_frequency_hz`, `mtvv_m_per_s2`, `vl_max_db` and the weighted ones).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub level_window: Option<LevelWindowRecord>,
    /// Frequency-weighted levels asked for by `[levels] weightings`, by weighting (`wk`: ISO
    /// 2631-1 Wk, vertical; `wd`: Wd, horizontal), over `level_window`; absent when none.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub weighted_levels: BTreeMap<String, WeightedLevelsRecord>,
    /// The output's static response from the retained modes over its exact static solution,
    /// both under the static wheel loads at the time of the exact static extreme
    /// ([`modal_static_ratio`]); 1 when the modes miss nothing, warned
    /// ([`Warning::ModalTruncation`]) when off by more than [`MODAL_STATIC_TOLERANCE`].
    /// Displacements, velocities and accelerations of a deck point or node read the point's
    /// displacement shape; null for reactions and internal forces (their static part is the
    /// exact static solution whatever the modes: the mode-acceleration method) and where the
    /// static response is zero throughout.
    pub modal_static_ratio: Option<f64>,
    /// Every figure of this output is affected by a tyre in tension: with the linear contact
    /// (the source's model) a tyre pulled the bridge down where it would have lifted off, so
    /// the run is not the physical one there (rerun with `tyre_contact = "unilateral"`).
    pub affected_by_tension: bool,
}

impl OutputSummary {
    /// A summary with the extremes of `dynamic`.
    fn new(quantity: &str, x_m: f64, y_m: f64, dynamic: &[f64]) -> OutputSummary {
        OutputSummary {
            quantity: quantity.into(),
            x_m,
            y_m,
            max_dynamic: dynamic.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            min_dynamic: dynamic.iter().copied().fold(f64::INFINITY, f64::min),
            ..Default::default()
        }
    }

    /// Adds the static extreme, DIF (Fig. 4-1) and impact factor of `dynamic` against its
    /// static counterpart.
    fn add_impact(
        &mut self,
        dynamic: &[f64],
        static_history: &[f64],
        sample_rate: f64,
    ) -> Result<(), hashi_core::metrics::MetricError> {
        let metrics = impact(dynamic, static_history, sample_rate, MajorPeriod::Dominant)?;
        self.static_extreme = Some(metrics.static_extreme);
        self.dynamic_extreme = Some(metrics.dynamic_extreme);
        self.dif = Some(metrics.dynamic_increment_factor);
        self.dif_increment_ratio = Some(metrics.increment_ratio);
        self.impact_factor = Some(metrics.impact_factor);
        Ok(())
    }
}

/// Summary of one tyre.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WheelSummary {
    /// Vehicle name.
    pub vehicle: String,
    /// Tyre index in the vehicle.
    pub tyre: usize,
    /// Tyre name.
    pub tyre_name: String,
    /// Static load W (N).
    pub static_load_n: f64,
    /// Largest load (N, compression positive).
    pub max_load_n: f64,
    /// Smallest load (N).
    pub min_load_n: f64,
    /// Dynamic load coefficient (std of P over W).
    pub dlc: Option<f64>,
    /// Steps with the tyre in tension (linear contact only; 0 under the unilateral contact).
    pub lift_off_steps: usize,
    /// Steps the tyre was off the road (unilateral contact only).
    pub airborne_steps: usize,
    /// Time the tyre was off the road (s; unilateral contact only).
    pub airborne_time_s: f64,
    /// Times the tyre left the road (unilateral contact only).
    pub lift_off_events: usize,
    /// The tyre's figures are affected by tension (see [`OutputSummary::affected_by_tension`]).
    pub affected_by_tension: bool,
}

/// An output's frequency-weighted levels over its `level_window`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightedLevelsRecord {
    /// RMS of the weighted acceleration (m/s²).
    pub rms_m_per_s2: f64,
    /// Its vibration level (dB re 1e-5 m/s²).
    pub vl_db: f64,
    /// The largest weighted linear running RMS (m/s², ISO 2631-1's MTVV with this weighting).
    pub mtvv_m_per_s2: f64,
    /// The largest weighted exponentially averaged level (dB re 1e-5 m/s²).
    pub vl_max_db: f64,
}

/// The window (s, from the start of the record) and meter settings of an output's running
/// levels.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LevelWindowRecord {
    /// Start (s).
    pub from_s: f64,
    /// End (s).
    pub to_s: f64,
    /// Exponential time constant of `vl_max_db` (s).
    pub time_constant_s: f64,
    /// Linear integration time of `mtvv_m_per_s2` (s).
    pub integration_s: f64,
}

/// The tyre-road contact of a run as data in `summary.json`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ContactRecord {
    /// `linear` (the source's model) or `unilateral`.
    pub model: String,
    /// Some tyre went into tension (linear contact): every output and tyre figure is marked
    /// `affected_by_tension`.
    pub tension: bool,
    /// Some tyre left the road (unilateral contact).
    pub flight: bool,
    /// Steps whose contact set did not settle within the allowed passes (unilateral contact).
    pub unsettled_steps: usize,
}

/// The version of the layout of `summary.json` (raised when a field changes meaning or shape).
/// 2: `road_seed` added (version 1 had none; the report read the seed from the scenario's text).
pub const SUMMARY_SCHEMA_VERSION: u32 = 2;

/// The time-integration scheme as data in `summary.json`, e.g.
/// `{"kind": "newmark", "beta": 0.25, "gamma": 0.5}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SchemeRecord {
    /// Newmark's β and γ.
    Newmark {
        /// β.
        beta: f64,
        /// γ.
        gamma: f64,
    },
    /// HHT-α.
    Hht {
        /// α (≤ 0).
        alpha: f64,
    },
    /// Generalised-α with its high-frequency spectral radius ρ∞.
    GeneralizedAlpha {
        /// ρ∞.
        spectral_radius: f64,
    },
}

impl From<Scheme> for SchemeRecord {
    fn from(scheme: Scheme) -> Self {
        match scheme {
            Scheme::Newmark { beta, gamma } => SchemeRecord::Newmark { beta, gamma },
            Scheme::Hht { alpha } => SchemeRecord::Hht { alpha },
            Scheme::GeneralizedAlpha { spectral_radius } => SchemeRecord::GeneralizedAlpha { spectral_radius },
        }
    }
}

/// The step solver as data in `summary.json`, e.g. `{"kind": "woodbury"}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SolverRecord {
    /// Woodbury identity on the rank-r tyre update.
    Woodbury,
    /// Dense LU per step.
    Dense,
    /// The source's iterative scheme.
    Iterative {
        /// Relative tolerance ε.
        tolerance: f64,
        /// Iterations allowed per step.
        max_iterations: usize,
    },
}

impl From<StepSolver> for SolverRecord {
    fn from(solver: StepSolver) -> Self {
        match solver {
            StepSolver::Woodbury => SolverRecord::Woodbury,
            StepSolver::Dense => SolverRecord::Dense,
            StepSolver::Iterative { tolerance, max_iterations } => {
                SolverRecord::Iterative { tolerance, max_iterations }
            }
        }
    }
}

/// A setting's value as used and whether it is the default (the scenario omitted it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SettingRecord {
    /// The value used.
    pub value: f64,
    /// The scenario omitted the setting: this is its default (`docs/scenario-reference.toml`).
    pub default: bool,
}

/// The modal damping as used.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DampingRecord {
    /// `uniform`, `rayleigh` or `per_mode`.
    pub kind: String,
    /// The ratios given (uniform: one; Rayleigh: those of its two modes; per mode: one a mode).
    pub ratios: Vec<f64>,
    /// Rayleigh: the two reference modes (1-based).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes: Option<[usize; 2]>,
    /// The ratio of each retained mode, in mode order.
    pub mode_ratios: Vec<f64>,
    /// `[damping]` was omitted: 2 % in every mode.
    pub default: bool,
}

/// The time step as used.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeStepRecord {
    /// The step (s).
    pub value: f64,
    /// `analysis.time_step_s` was omitted: the automatic step, 1/20 of the highest retained
    /// mode's period and at most 1/10 of the shortest bump's passage at the highest speed.
    pub default: bool,
}

/// Every setting that has a default, with the value used (`summary.json`'s `settings`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SettingsRecord {
    /// The retained modes and how they were chosen.
    pub modes: ModesRecord,
    /// The modal damping.
    pub damping: DampingRecord,
    /// The time step.
    pub time_step_s: TimeStepRecord,
    /// The road run before the bridge of a vehicle without a placement (m).
    pub approach_m: SettingRecord,
    /// The run after the last tyre leaves the bridge (s).
    pub run_out_s: SettingRecord,
    /// The gravity (m/s²) of each vehicle whose wheel loads come from its masses (moving forces
    /// give their load), by vehicle name: 9.80665 unless a vehicle file gives `gravity_m_per_s2`.
    pub gravity_m_per_s2: BTreeMap<String, f64>,
}

impl SettingsRecord {
    fn new(bridge: &PreparedBridge, scenario: &Scenario, time_step: f64) -> SettingsRecord {
        use hashi_core::modal::ModalDamping;
        use hashi_input::scenario::VehicleModel;
        let (kind, ratios, modes) = match &scenario.damping {
            ModalDamping::Uniform(ratio) => ("uniform", vec![*ratio], None),
            ModalDamping::Rayleigh { modes, ratios } => ("rayleigh", ratios.to_vec(), Some(*modes)),
            ModalDamping::PerMode(ratios) => ("per_mode", ratios.clone(), None),
        };
        let gravity = scenario
            .vehicles
            .iter()
            .filter_map(|vehicle| match &vehicle.model {
                VehicleModel::MovingForce(_) => None,
                VehicleModel::SprungMass { .. } => {
                    Some((vehicle.name.clone(), hashi_core::vehicle::STANDARD_GRAVITY_M_PER_S2))
                }
                VehicleModel::Multibody { vehicle: model, .. } => Some((vehicle.name.clone(), model.gravity_m_per_s2)),
            })
            .collect();
        SettingsRecord {
            modes: bridge.modes_used.clone(),
            damping: DampingRecord {
                kind: kind.into(),
                ratios,
                modes,
                mode_ratios: bridge.modal.damping_ratios.clone(),
                default: scenario.defaulted.damping,
            },
            time_step_s: TimeStepRecord { value: time_step, default: scenario.time_step.is_none() },
            approach_m: SettingRecord { value: scenario.approach, default: scenario.defaulted.approach },
            run_out_s: SettingRecord { value: scenario.run_out, default: scenario.defaulted.run_out },
            gravity_m_per_s2: gravity,
        }
    }
}

/// The summary of a transit (`summary.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TransitSummary {
    /// The layout version of this file ([`SUMMARY_SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// Scenario title.
    pub title: String,
    /// Scenario file.
    pub scenario: String,
    /// Version of Hashi.
    pub hashi_version: String,
    /// Retained modes.
    pub modes: usize,
    /// Highest retained frequency (Hz).
    pub highest_mode_hz: f64,
    /// Time step (s).
    pub time_step_s: f64,
    /// Steps.
    pub steps: usize,
    /// Duration (s).
    pub duration_s: f64,
    /// Time-integration scheme.
    pub scheme: SchemeRecord,
    /// Step solver.
    pub solver: SolverRecord,
    /// The tyre-road contact and whether tension or flight occurred.
    pub contact: ContactRecord,
    /// Most iterations in a step.
    pub max_iterations_per_step: usize,
    /// The seed of the road roughness's random phases (`road.roughness.seed`); `null` when the
    /// road has no random roughness (smooth, bumps only, or a measured profile).
    pub road_seed: Option<u64>,
    /// The SI unit of each output's values (extremes, RMS; DIF and impact factor are
    /// dimensionless, levels in dB re 1e-5 m/s²), by output name.
    pub units: BTreeMap<String, String>,
    /// The SI unit of each column of `histories.csv` (and of each `histories/NAME.npy`), by
    /// column: `time_s` in s, an output and its counterparts (`NAME_static`, ...) in the
    /// output's unit, tyre loads in N, vehicle DOFs in m or rad and their accelerations in m/s²
    /// or rad/s².
    pub history_units: BTreeMap<String, String>,
    /// Per output.
    pub outputs: BTreeMap<String, OutputSummary>,
    /// Per tyre.
    pub wheels: Vec<WheelSummary>,
    /// Every setting that has a default, with the value used and whether it was defaulted.
    pub settings: SettingsRecord,
    /// What limits this run's figures (typed; `summary.json` stores each with its message).
    #[serde(serialize_with = "crate::warning::serialize_warnings")]
    pub warnings: Vec<Warning>,
}

/// A transit's results.
pub struct RunOutcome {
    /// The summary.
    pub summary: TransitSummary,
    /// Times (s).
    pub times: Vec<f64>,
    /// Named histories, one value per time (the columns of `histories.csv`).
    pub columns: Vec<(String, Vec<f64>)>,
    /// What each of [`RunOutcome::columns`] holds, in the same order.
    pub kinds: Vec<HistoryKind>,
    /// The raw transit result.
    pub result: TransitResult,
    /// The vehicles as placed for this transit (positions over time by
    /// [`Traveller::tyre_position`](hashi_core::interaction::Traveller::tyre_position)).
    pub traffic: Vec<hashi_core::interaction::Traveller>,
    /// The road surface the tyres ran on (elevations in m).
    pub road: hashi_core::road::Surface,
}

/// The part of an output's response a history holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputPart {
    /// The dynamic response (the output's unit, up positive).
    Dynamic,
    /// Its static counterpart under the static wheel loads at each time.
    Static,
    /// A reaction's or internal force's quasi-static part (its static solution under the
    /// step's wheel loads, the mode-acceleration method's first term).
    QuasiStatic,
    /// A reaction's part due to the bridge's inertia (dynamic − quasi-static).
    Inertia,
}

impl OutputPart {
    /// The suffix of its column after the output's name (`""`, `_static`, `_quasi_static`,
    /// `_inertia`).
    pub fn suffix(self) -> &'static str {
        match self {
            OutputPart::Dynamic => "",
            OutputPart::Static => "_static",
            OutputPart::QuasiStatic => "_quasi_static",
            OutputPart::Inertia => "_inertia",
        }
    }
}

/// What a history column holds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum HistoryKind {
    /// A part of an output's response (the output's unit).
    Output {
        /// The output's name.
        output: String,
        /// Which part.
        part: OutputPart,
    },
    /// A tyre's load (N, compression positive).
    TyreLoad {
        /// The vehicle's name.
        vehicle: String,
        /// The tyre's index in the vehicle.
        tyre: usize,
    },
    /// A vehicle DOF's displacement (m or rad) or, with `acceleration`, its acceleration
    /// (m/s² or rad/s²).
    VehicleDof {
        /// The vehicle's name.
        vehicle: String,
        /// The DOF's index in the vehicle.
        dof: usize,
        /// The acceleration rather than the displacement.
        acceleration: bool,
    },
}

/// An output's histories, typed: each part with its values (one per time).
#[derive(Clone, Debug, PartialEq)]
pub struct OutputHistories<'a> {
    /// The output's name.
    pub output: &'a str,
    /// Its parts in column order (the dynamic response first).
    pub parts: Vec<(OutputPart, &'a [f64])>,
}

/// A tyre's load history (N, compression positive, one value per time).
#[derive(Clone, Debug, PartialEq)]
pub struct TyreHistory<'a> {
    /// The vehicle's name.
    pub vehicle: &'a str,
    /// The tyre's index in the vehicle ([`WheelSummary::tyre`]).
    pub tyre: usize,
    /// The loads (N).
    pub loads_n: &'a [f64],
}

/// The histories of a transit as typed series ([`RunOutcome::histories`]): what the plots
/// draw, with no column name to match.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitHistories<'a> {
    /// The times (s).
    pub times: &'a [f64],
    /// Per output, in the scenario's order.
    pub outputs: Vec<OutputHistories<'a>>,
    /// Per tyre of every vehicle, in order.
    pub tyres: Vec<TyreHistory<'a>>,
}

impl TransitHistories<'_> {
    /// The histories of output `name`, if it has any.
    pub fn output(&self, name: &str) -> Option<&OutputHistories<'_>> {
        self.outputs.iter().find(|histories| histories.output == name)
    }

    /// The load history of tyre `tyre` of vehicle `vehicle`.
    pub fn tyre(&self, vehicle: &str, tyre: usize) -> Option<&[f64]> {
        self.tyres.iter().find(|history| history.vehicle == vehicle && history.tyre == tyre).map(|h| h.loads_n)
    }
}

impl RunOutcome {
    /// The histories as typed series, from [`RunOutcome::columns`] and [`RunOutcome::kinds`].
    pub fn histories(&self) -> TransitHistories<'_> {
        let mut outputs: Vec<OutputHistories<'_>> = Vec::new();
        let mut tyres = Vec::new();
        for ((_, values), kind) in self.columns.iter().zip(&self.kinds) {
            match kind {
                HistoryKind::Output { output, part } => {
                    match outputs.iter_mut().find(|histories| histories.output == output) {
                        Some(histories) => histories.parts.push((*part, values)),
                        None => outputs.push(OutputHistories { output, parts: vec![(*part, values)] }),
                    }
                }
                HistoryKind::TyreLoad { vehicle, tyre } => {
                    tyres.push(TyreHistory { vehicle, tyre: *tyre, loads_n: values })
                }
                HistoryKind::VehicleDof { .. } => {}
            }
        }
        TransitHistories { times: &self.times, outputs, tyres }
    }

    /// The `part` history of output `output` (its unit, one value per time), if recorded.
    pub fn output_history(&self, output: &str, part: OutputPart) -> Option<&[f64]> {
        self.columns.iter().zip(&self.kinds).find_map(|((_, values), kind)| match kind {
            HistoryKind::Output { output: name, part: found } if name == output && *found == part => {
                Some(values.as_slice())
            }
            _ => None,
        })
    }
}

/// What a transit keeps of the bridge's modal response ([`run_transit_recorded`]). Every
/// output, summary and history column is the same, bit for bit, either way; only
/// [`RunOutcome::result`]'s modal histories differ.
///
/// Memory, at 8 bytes a value, for `s` recorded steps (steps + 1), `m` retained modes and `o`
/// outputs: `Everything` holds 3 × s × m modal values (200 modes over 10,000 steps: 48 MB per
/// transit), `Outputs` at most 2 × s × o (5 outputs over 10,000 steps: 0.8 MB). The vehicle
/// DOFs' histories, the wheel loads and the output columns are kept by both.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Recording {
    /// Every modal displacement, velocity and acceleration at every step
    /// ([`TransitResult::modal_displacements`], ...): what the VTK mode animations of
    /// `hashi run` read. The default of [`run_transit`].
    #[default]
    Everything,
    /// Only what the scenario's outputs need, computed at each step as the transit goes: a
    /// displacement, velocity or acceleration's projection of the modal state, and a reaction's
    /// or internal force's quasi-static and dynamic value (the mode-acceleration method needs
    /// the step's modal accelerations and wheel loads). The modal histories of
    /// [`RunOutcome::result`] stay empty. A study sample, which keeps only each output's
    /// extremes, DIF and levels, records this.
    Outputs,
}

/// What an output reads of the transit, fixed before it runs.
enum Probe {
    /// A section force or deck resultant (the reaction machinery's row) and the sign of its
    /// convention.
    InternalForce(ReactionOutput, f64),
    /// A support reaction at bearing line (support) `.1`.
    Reaction(ReactionOutput, usize),
    /// A displacement, velocity or acceleration: its modal participation (the shapes at the
    /// point), which modal history it projects (0, 1, 2) and a node output's equations.
    Modal { phi: Vec<f64>, derivative: usize, node_terms: Option<Terms> },
}

/// An output's histories as the transit gave them.
enum Recorded {
    /// A reaction or internal force before its sign: quasi-static and dynamic (N or N m).
    Force { quasi_static: Vec<f64>, dynamic: Vec<f64> },
    /// A projection of the modal response.
    Modal(Vec<f64>),
}

/// The probes of the scenario's outputs, in output order.
fn output_probes(bridge: &PreparedBridge, scenario: &Scenario) -> Result<Vec<Probe>, RunError> {
    let deck: &dyn Deck = &*bridge.deck;
    let m = bridge.modes.count();
    // One pair of buffers for every output, as the deck fills them.
    let (mut phi, mut slope) = (vec![0.0; m], vec![0.0; m]);
    let mut probes = Vec::with_capacity(scenario.outputs.len());
    for output in &scenario.outputs {
        // Internal forces: a row over the equations, read by the reaction machinery (exact
        // static part by reciprocity, modal inertia correction), times a sign.
        if let Some((force, sign)) = internal_force_output(bridge, scenario, output)? {
            probes.push(Probe::InternalForce(force, sign));
            continue;
        }
        if let Some(at) = output.support {
            probes.push(Probe::Reaction(reaction_force(bridge, scenario, at)?, at.line));
            continue;
        }
        let node_terms = output.node.map(|(node, dof)| bridge.system.dofs.expansion(node, dof).to_vec());
        match &node_terms {
            Some(terms) => {
                for (mode, value) in phi.iter_mut().enumerate() {
                    *value = terms.iter().map(|(eq, c)| c * bridge.modes.shapes[(*eq, mode)]).sum();
                }
            }
            None => {
                deck.modal_vectors(output.x, output.y, &mut phi, &mut slope);
            }
        }
        let derivative = match output.quantity {
            Quantity::Displacement => 0,
            Quantity::Velocity => 1,
            Quantity::Acceleration
            | Quantity::Reaction
            | Quantity::BendingMoment
            | Quantity::ShearForce
            | Quantity::AxialForce
            | Quantity::DeckResultant(_) => 2,
        };
        probes.push(Probe::Modal { phi: phi.clone(), derivative, node_terms });
    }
    Ok(probes)
}

/// The outputs' histories from a transit that kept every modal history.
fn recorded_from_histories(
    probes: &[Probe],
    deck: &dyn Deck,
    modal: &ModalProperties,
    traffic: &[hashi_core::interaction::Traveller],
    result: &TransitResult,
) -> Vec<Recorded> {
    probes
        .iter()
        .map(|probe| match probe {
            Probe::InternalForce(force, _) | Probe::Reaction(force, _) => {
                let quasi_static = force.quasi_static_history(deck, traffic, result);
                let dynamic = force.dynamic_history(modal, result, &quasi_static);
                Recorded::Force { quasi_static, dynamic }
            }
            Probe::Modal { phi, derivative, .. } => Recorded::Modal(result.superpose(phi, *derivative)),
        })
        .collect()
}

/// [`Recording::Outputs`]: the outputs' histories computed at each recorded step, by the same
/// per-step sums as [`recorded_from_histories`] (so bit for bit the same), and the first
/// non-finite modal value of each kind for [`check_finite_transit`].
struct OutputRecorder<'a> {
    probes: &'a [Probe],
    deck: &'a dyn Deck,
    modal: &'a ModalProperties,
    traffic: &'a [hashi_core::interaction::Traveller],
    histories: Vec<Recorded>,
    non_finite: ModalNonFinite,
}

/// Per modal history (displacements, velocities, accelerations): the first step and mode at
/// which it is not finite.
type ModalNonFinite = [Option<(usize, usize)>; 3];

impl<'a> OutputRecorder<'a> {
    fn new(
        probes: &'a [Probe],
        deck: &'a dyn Deck,
        modal: &'a ModalProperties,
        traffic: &'a [hashi_core::interaction::Traveller],
        steps: usize,
    ) -> OutputRecorder<'a> {
        let histories = probes
            .iter()
            .map(|probe| match probe {
                Probe::InternalForce(..) | Probe::Reaction(..) => Recorded::Force {
                    quasi_static: Vec::with_capacity(steps + 1),
                    dynamic: Vec::with_capacity(steps + 1),
                },
                Probe::Modal { .. } => Recorded::Modal(Vec::with_capacity(steps + 1)),
            })
            .collect();
        OutputRecorder { probes, deck, modal, traffic, histories, non_finite: [None; 3] }
    }

    fn record(&mut self, step: &RecordedStep<'_>) {
        let sources = [step.modal_displacements, step.modal_velocities, step.modal_accelerations];
        for (first, values) in self.non_finite.iter_mut().zip(sources) {
            if first.is_none()
                && let Some(mode) = values.iter().position(|value| !value.is_finite())
            {
                *first = Some((step.step, mode));
            }
        }
        for (probe, history) in self.probes.iter().zip(&mut self.histories) {
            match (probe, history) {
                (
                    Probe::InternalForce(force, _) | Probe::Reaction(force, _),
                    Recorded::Force { quasi_static, dynamic },
                ) => {
                    let value = force.quasi_static_value(self.deck, self.traffic, step.time, step.wheel_loads);
                    quasi_static.push(value);
                    dynamic.push(force.dynamic_value(self.modal, value, step.modal_accelerations));
                }
                (Probe::Modal { phi, derivative, .. }, Recorded::Modal(history)) => {
                    history.push(superpose_step(phi, sources[(*derivative).min(2)]));
                }
                _ => unreachable!("the histories are made from the probes"),
            }
        }
    }
}

/// Runs the scenario's transit on a prepared bridge, reporting each step to `observer`
/// ([`Phase::Transit`], `done` of `total` steps); the observer can cancel
/// ([`RunError::Cancelled`]). Keeps every modal history ([`Recording::Everything`]).
pub fn run_transit(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    observer: &mut dyn Observer,
) -> Result<RunOutcome, RunError> {
    run_transit_recorded(bridge, scenario, Recording::Everything, observer)
}

/// [`run_transit`] keeping what `recording` says of the modal response; the summary and the
/// history columns are the same, bit for bit, whatever it is.
pub fn run_transit_recorded(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    recording: Recording,
    observer: &mut dyn Observer,
) -> Result<RunOutcome, RunError> {
    let deck: &dyn Deck = &*bridge.deck;
    let TransitPlan { traffic, time_step, steps, end_time, mut warnings } = plan_transit(bridge, scenario)?;
    // The road must cover every tyre from t = 0 to the end, with a margin.
    let (mut lower, mut upper) = deck.extent_x();
    for traveller in &traffic {
        for tyre in &traveller.vehicle.tyres {
            for time in [0.0, end_time] {
                let x = traveller.tyre_position(tyre, time).0;
                lower = lower.min(x);
                upper = upper.max(x);
            }
        }
    }
    let road = scenario.road_surface(lower - 5.0, upper + 5.0)?;
    let options = TransitOptions {
        time_step,
        steps,
        scheme: scenario.scheme,
        solver: scenario.solver,
        convective: scenario.convective,
        tyre_contact: scenario.tyre_contact,
    };
    let estimate = transit_bytes(scenario, bridge.modes.count(), steps, recording);
    check_transit_memory(scenario, estimate, steps, time_step)?;
    let probes = output_probes(bridge, scenario)?;
    let mut output_recorder = OutputRecorder::new(&probes, deck, &bridge.modal, &traffic, steps);
    let mut record_step = |step: &RecordedStep<'_>| output_recorder.record(step);
    let recorder = match recording {
        Recording::Everything => Recorder::Everything,
        Recording::Outputs => Recorder::Steps(&mut record_step),
    };
    let result = simulate_recorded(deck, &bridge.modal, Some(&road), &traffic, &options, recorder, &mut |step| {
        match progress::report(observer, Phase::Transit, step as u64, Some(steps as u64)) {
            Ok(()) => ControlFlow::Continue(()),
            Err(_) => ControlFlow::Break(()),
        }
    })
    .map_err(|error| match error {
        TransitError::Cancelled { .. } => RunError::Cancelled { phase: Phase::Transit },
        other => RunError::Transit(other),
    })?;
    let (recorded, modal_non_finite) = match recording {
        Recording::Everything => {
            (recorded_from_histories(&probes, deck, &bridge.modal, &traffic, &result), modal_non_finite_in(&result))
        }
        Recording::Outputs => (output_recorder.histories, output_recorder.non_finite),
    };
    check_finite_transit(&result, modal_non_finite, scenario)?;
    let sample_rate = 1.0 / time_step;

    let level_window = level_window(&scenario.levels.window, &traffic, deck.extent_x());
    let mut columns: Vec<(String, Vec<f64>)> = Vec::new();
    let mut kinds: Vec<HistoryKind> = Vec::new();
    let part = |output: &str, part: OutputPart| HistoryKind::Output { output: output.to_string(), part };
    // The unit of each column, filled up to `columns.len()` with the unit of the output whose
    // columns (its own and its counterparts') were pushed last.
    let (mut column_units, mut unit): (Vec<&'static str>, &'static str) = (Vec::new(), "-");
    let mut outputs = BTreeMap::new();
    let m = bridge.modes.count();
    for ((output, probe), recorded) in scenario.outputs.iter().zip(&probes).zip(recorded) {
        column_units.resize(columns.len(), unit);
        unit = hashi_input::scenario::quantity_unit(output.quantity.name());
        let (node_terms, dynamic) = match (probe, recorded) {
            (Probe::InternalForce(force, sign), Recorded::Force { dynamic, .. }) => {
                let sign = *sign;
                let scale = |values: Vec<f64>| values.into_iter().map(|v| sign * v).collect::<Vec<f64>>();
                let static_history = scale(force.static_history(deck, &traffic, &result.times));
                let dynamic = scale(dynamic);
                let mut summary = OutputSummary::new(output.quantity.name(), output.x, output.y, &dynamic);
                if let Err(error) = summary.add_impact(&dynamic, &static_history, sample_rate) {
                    warnings.push(Warning::NoImpactMetrics { output: output.name.clone(), reason: error.to_string() });
                }
                columns.push((output.name.clone(), dynamic));
                columns.push((format!("{}{}", output.name, OutputPart::Static.suffix()), static_history));
                kinds.extend([part(&output.name, OutputPart::Dynamic), part(&output.name, OutputPart::Static)]);
                outputs.insert(output.name.clone(), summary);
                continue;
            }
            (Probe::Reaction(reaction, support), Recorded::Force { quasi_static, dynamic }) => {
                let (histories, summary) = reaction_output(
                    bridge,
                    scenario,
                    &traffic,
                    &result.times,
                    (reaction, *support),
                    (quasi_static, dynamic),
                    sample_rate,
                );
                for (which, values) in histories {
                    columns.push((format!("{}{}", output.name, which.suffix()), values));
                    kinds.push(part(&output.name, which));
                }
                outputs.insert(output.name.clone(), summary);
                continue;
            }
            (Probe::Modal { node_terms, .. }, Recorded::Modal(dynamic)) => (node_terms, dynamic),
            _ => unreachable!("the histories are made from the probes"),
        };
        columns.push((output.name.clone(), dynamic.clone()));
        kinds.push(part(&output.name, OutputPart::Dynamic));
        let mut summary = OutputSummary::new(output.quantity.name(), output.x, output.y, &dynamic);
        // The exact static history of the point's displacement, and the modal check against it.
        let exact_static = shape_terms(output, &bridge.system, deck, &bridge.modes).map(|(terms, shape)| {
            let exact = InfluenceField::new(&bridge.factor, &terms).static_history(deck, &traffic, &result.times);
            let circular = &bridge.modal.circular_frequencies;
            let ratio = modal_static_ratio(deck, &bridge.modes, circular, &shape, &traffic, &result.times, &exact);
            (exact, ratio)
        });
        summary.modal_static_ratio = exact_static.as_ref().and_then(|(_, ratio)| *ratio);
        if let Some(ratio) = summary.modal_static_ratio
            && (ratio - 1.0).abs() > MODAL_STATIC_TOLERANCE
        {
            warnings.push(Warning::ModalTruncation {
                output: output.name.clone(),
                ratio,
                modes: m,
                highest_mode_hz: bridge.highest_hz,
            });
        }
        match output.quantity {
            Quantity::Displacement => {
                let static_history = match exact_static {
                    Some((history, _)) => history,
                    None => {
                        let distribution = match &node_terms {
                            Some(terms) => terms.clone(),
                            None => deck.distribution(output.x, output.y).unwrap_or_default(),
                        };
                        InfluenceField::new(&bridge.factor, &distribution).static_history(deck, &traffic, &result.times)
                    }
                };
                if let Err(error) = summary.add_impact(&dynamic, &static_history, sample_rate) {
                    warnings.push(Warning::NoImpactMetrics { output: output.name.clone(), reason: error.to_string() });
                }
                columns.push((format!("{}{}", output.name, OutputPart::Static.suffix()), static_history));
                kinds.push(part(&output.name, OutputPart::Static));
            }
            Quantity::Acceleration => {
                // Every level over the window `[levels]` names (default the whole record, the
                // source's definition); the running meters run from the record's start, so
                // their reading at the window's start includes what came before.
                let options = LevelOptions {
                    weighting: FrequencyWeighting::None,
                    time_constant_s: scenario.levels.time_constant_s,
                    integration_s: scenario.levels.integration_s,
                    window: level_window,
                };
                let levels =
                    options.window.resolve(dynamic.len(), sample_rate).map_err(|e| e.to_string()).and_then(|window| {
                        let record = &dynamic[window.first..=window.last];
                        let spectrum = periodogram(record, sample_rate).map_err(|e| e.to_string())?;
                        let bands = third_octave_levels(record, sample_rate, &ThirdOctaveOptions::default())
                            .map_err(|e| e.to_string())?;
                        Ok((record, spectrum, bands))
                    });
                match levels {
                    Ok((record, spectrum, bands)) => {
                        let band_levels: Vec<f64> = bands.iter().filter(|b| b.rms > 0.0).map(|b| b.level_db).collect();
                        let rms = root_mean_square(record);
                        summary.rms = Some(rms);
                        summary.vl_db = Some(vibration_level_db(rms));
                        summary.oal_db = Some(overall_level_db(&band_levels));
                        summary.dominant_frequency_hz = dominant_frequency_hz(&spectrum);
                    }
                    Err(reason) => warnings.push(Warning::NoVibrationLevels { output: output.name.clone(), reason }),
                }
                // Running levels as a level meter reads them (issue 18): ISO 2631-1's MTVV (the
                // largest linear running RMS, 1 s) and the largest exponentially weighted level
                // (τ = 0.63 s, JIS C 1510 meters), unweighted, then per asked weighting.
                match running_levels(&dynamic, sample_rate, &options) {
                    Ok(levels) => {
                        summary.mtvv_m_per_s2 = Some(levels.mtvv);
                        summary.vl_max_db = Some(levels.vl_max_db);
                        summary.level_window = Some(LevelWindowRecord {
                            from_s: levels.window.from_s,
                            to_s: levels.window.to_s,
                            time_constant_s: options.time_constant_s,
                            integration_s: options.integration_s,
                        });
                    }
                    Err(error) => warnings
                        .push(Warning::NoRunningLevels { output: output.name.clone(), reason: error.to_string() }),
                }
                for weighting in &scenario.levels.weightings {
                    let weighted = LevelOptions { weighting: *weighting, ..options };
                    match running_levels(&dynamic, sample_rate, &weighted) {
                        Ok(levels) => {
                            summary.weighted_levels.insert(
                                weighting.name().to_string(),
                                WeightedLevelsRecord {
                                    rms_m_per_s2: levels.rms,
                                    vl_db: levels.vl_db,
                                    mtvv_m_per_s2: levels.mtvv,
                                    vl_max_db: levels.vl_max_db,
                                },
                            );
                        }
                        Err(error) => warnings.push(Warning::NoRunningLevels {
                            output: output.name.clone(),
                            reason: format!("{} weighting: {error}", weighting.name()),
                        }),
                    }
                }
            }
            Quantity::Velocity
            | Quantity::Reaction
            | Quantity::BendingMoment
            | Quantity::ShearForce
            | Quantity::AxialForce
            | Quantity::DeckResultant(_) => {}
        }
        outputs.insert(output.name.clone(), summary);
    }

    let tension = result.has_tension();
    for output in outputs.values_mut() {
        output.affected_by_tension = tension;
    }
    if result.unsettled_contact_steps > 0 {
        warnings.push(Warning::UnsettledContact {
            steps: result.unsettled_contact_steps,
            first_time_s: result.first_unsettled_contact_time,
            passes: hashi_core::interaction::MAX_CONTACT_PASSES,
        });
    }
    column_units.resize(columns.len(), unit);
    let mut wheels = Vec::new();
    for (index, (vehicle, traveller)) in scenario.vehicles.iter().zip(&traffic).enumerate() {
        let tyres = traveller.vehicle.tyres.len();
        let tyre_names = vehicle.model.tyre_names();
        let prefix = vehicle.name.replace([' ', ','], "_");
        for (tyre_index, tyre) in traveller.vehicle.tyres.iter().enumerate() {
            let loads: Vec<f64> = result.wheel_loads[index].iter().skip(tyre_index).step_by(tyres).copied().collect();
            let lift_off = result.lift_off_steps[index][tyre_index];
            let tyre_name = tyre_names.get(tyre_index).cloned().unwrap_or_else(|| format!("tyre {tyre_index}"));
            if lift_off > 0 {
                warnings.push(Warning::TyreTension {
                    vehicle: vehicle.name.clone(),
                    tyre: tyre_name.clone(),
                    steps: lift_off,
                });
            }
            wheels.push(WheelSummary {
                vehicle: vehicle.name.clone(),
                tyre: tyre_index,
                tyre_name,
                static_load_n: tyre.static_load,
                max_load_n: loads.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                min_load_n: loads.iter().copied().fold(f64::INFINITY, f64::min),
                dlc: dynamic_load_coefficient(&loads, tyre.static_load).ok(),
                lift_off_steps: lift_off,
                airborne_steps: result.airborne_steps[index][tyre_index],
                airborne_time_s: result.airborne_time[index][tyre_index],
                lift_off_events: result.lift_off_events[index][tyre_index],
                affected_by_tension: tension,
            });
            columns.push((format!("{prefix}_tyre{tyre_index}_load_n"), loads));
            kinds.push(HistoryKind::TyreLoad { vehicle: vehicle.name.clone(), tyre: tyre_index });
            column_units.push("N");
        }
        let dofs = traveller.vehicle.dof_count();
        for (dof, name) in vehicle.model.dof_names().iter().enumerate() {
            let dof_name = name.replace([' ', ','], "_");
            let pick = |values: &[f64]| values.iter().skip(dof).step_by(dofs).copied().collect::<Vec<f64>>();
            columns.push((format!("{prefix}_{dof_name}"), pick(&result.vehicle_displacements[index])));
            columns.push((format!("{prefix}_{dof_name}_acceleration"), pick(&result.vehicle_accelerations[index])));
            kinds.extend([false, true].map(|acceleration| HistoryKind::VehicleDof {
                vehicle: vehicle.name.clone(),
                dof,
                acceleration,
            }));
            // A sprung mass's one DOF is its bounce; a multibody vehicle's DOFs say their motion.
            let translation = match &vehicle.model {
                VehicleModel::Multibody { assembled, .. } => {
                    assembled.dofs.get(dof).is_none_or(|dof| dof.motion == hashi_core::vehicle::Motion::Bounce)
                }
                VehicleModel::MovingForce(_) | VehicleModel::SprungMass { .. } => true,
            };
            column_units.extend(if translation { ["m", "m/s²"] } else { ["rad", "rad/s²"] });
        }
    }
    let history_units = std::iter::once(("time_s".to_string(), "s"))
        .chain(columns.iter().map(|(name, _)| name.clone()).zip(column_units))
        .map(|(name, unit)| (name, unit.to_string()))
        .collect();
    let units = outputs
        .iter()
        .map(|(name, output)| (name.clone(), hashi_input::scenario::quantity_unit(&output.quantity).to_string()))
        .collect();
    let summary = TransitSummary {
        schema_version: SUMMARY_SCHEMA_VERSION,
        title: scenario.title.clone(),
        scenario: scenario.path.display().to_string(),
        hashi_version: env!("CARGO_PKG_VERSION").to_string(),
        modes: m,
        highest_mode_hz: bridge.highest_hz,
        time_step_s: time_step,
        steps,
        duration_s: steps as f64 * time_step,
        scheme: scenario.scheme.into(),
        solver: scenario.solver.into(),
        contact: ContactRecord {
            model: match scenario.tyre_contact {
                ContactModel::Linear => "linear",
                ContactModel::Unilateral => "unilateral",
            }
            .into(),
            tension,
            flight: result.has_flight(),
            unsettled_steps: result.unsettled_contact_steps,
        },
        max_iterations_per_step: result.max_iterations,
        road_seed: scenario.road.roughness.as_ref().map(|(_, seed, _)| *seed),
        units,
        history_units,
        outputs,
        wheels,
        settings: SettingsRecord::new(bridge, scenario, time_step),
        warnings,
    };
    check_distinct_columns(scenario, &columns)?;
    check_finite_outcome(&summary, &result.times, &columns)?;
    Ok(RunOutcome { summary, times: result.times.clone(), columns, kinds, result, traffic, road })
}

/// The traffic, time step (s), steps and duration (s) of a transit, with the warnings of the
/// time-step checks.
struct TransitPlan {
    traffic: Vec<hashi_core::interaction::Traveller>,
    time_step: f64,
    steps: usize,
    end_time: f64,
    warnings: Vec<Warning>,
}

/// The level window of `[levels] window` for this traffic on a deck spanning `extent` (m) in
/// x: `vehicle_on_bridge` runs from the first vehicle's foremost tyre reaching the deck to the
/// last vehicle's rearmost tyre leaving it (the run's end when a vehicle never does).
fn level_window(setting: &LevelWindowSetting, traffic: &[Traveller], extent: (f64, f64)) -> LevelWindow {
    match *setting {
        LevelWindowSetting::Whole => LevelWindow::Whole,
        LevelWindowSetting::Between { from_s, to_s } => LevelWindow::Between { from_s, to_s },
        LevelWindowSetting::VehicleOnBridge => {
            let from_s = traffic.iter().filter_map(|t| t.time_to_enter(extent)).fold(f64::INFINITY, f64::min);
            let to_s = traffic.iter().filter_map(|t| t.time_to_clear(extent)).fold(f64::NEG_INFINITY, f64::max);
            LevelWindow::Between { from_s, to_s }
        }
    }
}

/// Places the traffic (checked on the deck again: a study may have drawn a lateral offset after
/// reading), finds the duration and the time step and checks the step ([`check_time_step`]).
fn plan_transit(bridge: &PreparedBridge, scenario: &Scenario) -> Result<TransitPlan, RunError> {
    plan_transit_parts(&*bridge.deck, &bridge.periods, bridge.highest_hz, scenario)
}

/// [`plan_transit`] on a deck, the modes' periods (s) and the highest retained frequency (Hz).
fn plan_transit_parts(
    deck: &dyn Deck,
    periods: &[f64],
    highest_hz: f64,
    scenario: &Scenario,
) -> Result<TransitPlan, RunError> {
    hashi_input::scenario::check_vehicles_on_deck(&scenario.bridge, &scenario.vehicles, &|field, message| {
        hashi_input::model_file::Context::error_in_file(&scenario.path, field, message)
    })?;
    let traffic = scenario.traffic(deck.extent_x(), periods)?;
    let mut warnings = Vec::new();
    let mut end_time: f64 = 0.0;
    for (vehicle, traveller) in scenario.vehicles.iter().zip(&traffic) {
        let clear =
            traveller.time_to_clear(deck.extent_x()).ok_or_else(|| RunError::VehicleStops(vehicle.name.clone()))?;
        end_time = end_time.max(clear);
    }
    end_time += scenario.run_out;
    let fastest = scenario.vehicles.iter().map(|v| highest_speed(&v.speed, end_time)).fold(0.0, f64::max);
    let automatic = (1.0 / (20.0 * highest_hz))
        .min(scenario.shortest_bump.map_or(f64::INFINITY, |length| length / (10.0 * fastest)));
    let time_step = scenario.time_step.unwrap_or(automatic);
    check_time_step(scenario, time_step, highest_hz, fastest, &mut warnings)?;
    let steps = (end_time / time_step).ceil() as usize;
    Ok(TransitPlan { traffic, time_step, steps, end_time, warnings })
}

/// The estimated memory (bytes) of one transit of `scenario` on `bridge` recording
/// `recording` (see [`transit_bytes`]), for running several at once: the Monte Carlo and comparison runners run
/// at most as many in parallel as the free memory holds.
pub fn transit_memory_bytes(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    recording: Recording,
) -> Result<f64, RunError> {
    let plan = plan_transit(bridge, scenario)?;
    Ok(transit_bytes(scenario, bridge.modes.count(), plan.steps, recording))
}

/// The estimated memory (bytes) of a transit's histories: `steps` × what `recording` keeps of
/// the bridge (the modes' three histories, or at most two per output), each vehicle DOF's three
/// histories, each tyre's load, and the output columns (four per output at most) with their CSV
/// text (about 17 characters a value).
fn transit_bytes(scenario: &Scenario, modes: usize, steps: usize, recording: Recording) -> f64 {
    let bridge_values = match recording {
        Recording::Everything => 3.0 * modes as f64,
        Recording::Outputs => 2.0 * scenario.outputs.len() as f64,
    };
    let mut values_per_step = 1.0 + bridge_values;
    let mut columns = 4.0 * scenario.outputs.len() as f64;
    for vehicle in &scenario.vehicles {
        let (dofs, tyres) = (vehicle.model.dof_names().len() as f64, vehicle.model.tyre_names().len() as f64);
        values_per_step += 3.0 * dofs + tyres;
        columns += tyres + 2.0 * dofs;
    }
    // 8 bytes per stored value, 8 more per column value and about 17 characters of CSV text.
    steps as f64 * (8.0 * values_per_step + (8.0 + 8.0 + 17.0) * columns)
}

/// Refuses a transit whose histories would need more memory (`estimate`, bytes) than the
/// machine has free; the error names `analysis.time_step_s` and the estimate.
fn check_transit_memory(scenario: &Scenario, estimate: f64, steps: usize, time_step: f64) -> Result<(), RunError> {
    let what = format!("the transit's {steps} steps of {time_step} s");
    hashi_input::limits::check_memory(estimate, &what).map_err(|message| {
        hashi_input::model_file::Context::error_in_file(
            &scenario.path,
            "analysis.time_step_s",
            format!("{message}; use a longer time_step_s, fewer modes or a shorter run"),
        )
        .into()
    })
}

/// Refuses two history columns with one name once sanitised (for example an output `a_static`
/// beside output `a`'s static counterpart `a_static`), before anything is written.
fn check_distinct_columns(scenario: &Scenario, columns: &[(String, Vec<f64>)]) -> Result<(), RunError> {
    let mut seen: BTreeMap<String, &str> = BTreeMap::new();
    for (name, _) in columns {
        if let Some(first) = seen.insert(hashi_input::scenario::sanitised_name(name), name.as_str()) {
            return Err(hashi_input::model_file::Context::error_in_file(
                &scenario.path,
                "outputs",
                format!(
                    "the history columns `{first}` and `{name}` would have one name: rename the output or vehicle \
                     whose name makes one of them (outputs add `_static`, `_quasi_static` and `_inertia`; vehicles \
                     `_tyreN_load_n` and their DOFs' names)"
                ),
            )
            .into());
        }
    }
    Ok(())
}

/// The first step at which any of `values` (row-major, `width` per step) is not finite, with
/// its index in the row.
fn first_non_finite(values: &[f64], width: usize) -> Option<(usize, usize)> {
    let index = values.iter().position(|value| !value.is_finite())?;
    Some((index / width.max(1), index % width.max(1)))
}

/// The first non-finite value of each modal history a transit kept ([`Recording::Everything`]).
fn modal_non_finite_in(result: &TransitResult) -> ModalNonFinite {
    [&result.modal_displacements, &result.modal_velocities, &result.modal_accelerations]
        .map(|values| first_non_finite(values, result.modes))
}

/// Stops the run at the first step where a modal coordinate, a vehicle DOF or a wheel load is
/// NaN or infinite, naming the step, the quantity and the likely cause.
fn check_finite_transit(
    result: &TransitResult,
    modal_non_finite: ModalNonFinite,
    scenario: &Scenario,
) -> Result<(), RunError> {
    let time = |step: usize| result.times.get(step).copied().unwrap_or(f64::NAN);
    let bridge_cause = "the bridge's response overflowed: check the magnitudes of the loads, masses and \
                        stiffnesses, and that the time step resolves the highest retained mode and the vehicles";
    let mut first: Option<(usize, String, String)> = None;
    let mut consider = |step: usize, quantity: String, cause: String| {
        if first.as_ref().is_none_or(|(earliest, _, _)| step < *earliest) {
            first = Some((step, quantity, cause));
        }
    };
    for (first, kind) in
        modal_non_finite.into_iter().zip(["modal displacement", "modal velocity", "modal acceleration"])
    {
        if let Some((step, mode)) = first {
            consider(step, format!("the {kind} of mode {}", mode + 1), bridge_cause.into());
        }
    }
    for (index, vehicle) in scenario.vehicles.iter().enumerate() {
        let dofs = vehicle.model.dof_names();
        let cause = format!(
            "vehicle `{}` overflowed: check its masses, springs and dampers, and that the time step resolves its \
             highest frequency",
            vehicle.name
        );
        for (values, kind) in [
            (result.vehicle_displacements.get(index), "displacement"),
            (result.vehicle_velocities.get(index), "velocity"),
            (result.vehicle_accelerations.get(index), "acceleration"),
        ] {
            if let Some((step, dof)) = values.and_then(|values| first_non_finite(values, dofs.len())) {
                let name = dofs.get(dof).cloned().unwrap_or_default();
                consider(step, format!("the {kind} of vehicle `{}` DOF `{name}`", vehicle.name), cause.clone());
            }
        }
        let tyres = vehicle.model.tyre_names();
        if let Some((step, tyre)) = result.wheel_loads.get(index).and_then(|loads| first_non_finite(loads, tyres.len()))
        {
            let name = tyres.get(tyre).cloned().unwrap_or_default();
            consider(step, format!("the wheel load of vehicle `{}` tyre `{name}`", vehicle.name), cause.clone());
        }
    }
    match first {
        None => Ok(()),
        Some((step, quantity, cause)) => Err(RunError::NonFinite { step: Some((step, time(step))), quantity, cause }),
    }
}

/// The final guard: no history column and no number of the summary may be NaN or infinite.
fn check_finite_outcome(
    summary: &TransitSummary,
    times: &[f64],
    columns: &[(String, Vec<f64>)],
) -> Result<(), RunError> {
    let cause = "a value far beyond the physical range overflowed in the output's computation: check the \
                 magnitudes of the loads, masses and stiffnesses";
    let mut first: Option<(usize, &str)> = None;
    for (name, values) in columns {
        if let Some(step) = values.iter().position(|value| !value.is_finite())
            && first.is_none_or(|(earliest, _)| step < earliest)
        {
            first = Some((step, name));
        }
    }
    if let Some((step, name)) = first {
        return Err(RunError::NonFinite {
            step: Some((step, times.get(step).copied().unwrap_or(f64::NAN))),
            quantity: format!("history `{name}`"),
            cause: cause.into(),
        });
    }
    for (name, output) in &summary.outputs {
        let metrics = [
            ("max_dynamic", Some(output.max_dynamic)),
            ("min_dynamic", Some(output.min_dynamic)),
            ("static_extreme", output.static_extreme),
            ("dynamic_extreme", output.dynamic_extreme),
            ("dif", output.dif),
            ("dif_increment_ratio", output.dif_increment_ratio),
            ("impact_factor", output.impact_factor),
            ("rms", output.rms),
            ("vl_db", output.vl_db),
            ("oal_db", output.oal_db),
            ("dominant_frequency_hz", output.dominant_frequency_hz),
            ("inertia_rms", output.inertia_rms),
            ("inertia_max_abs", output.inertia_max_abs),
            ("modal_static_ratio", output.modal_static_ratio),
        ];
        if let Some((metric, _)) = metrics.iter().find(|(_, value)| value.is_some_and(|v| !v.is_finite())) {
            return Err(RunError::NonFinite {
                step: None,
                quantity: format!("output `{name}` {metric}"),
                cause: cause.into(),
            });
        }
    }
    for wheel in &summary.wheels {
        let metrics = [
            ("static_load_n", Some(wheel.static_load_n)),
            ("max_load_n", Some(wheel.max_load_n)),
            ("min_load_n", Some(wheel.min_load_n)),
            ("dlc", wheel.dlc),
        ];
        if let Some((metric, _)) = metrics.iter().find(|(_, value)| value.is_some_and(|v| !v.is_finite())) {
            return Err(RunError::NonFinite {
                step: None,
                quantity: format!("vehicle `{}` tyre `{}` {metric}", wheel.vehicle, wheel.tyre_name),
                cause: cause.into(),
            });
        }
    }
    Ok(())
}

/// The time-step thresholds of a run (defined with the scenario, which the ride file shares).
pub use hashi_input::scenario::{ADVISED_STEPS, MIN_STEPS_PER_BUMP, MIN_STEPS_PER_PERIOD};

/// The highest speed (m/s) of a profile over [0, end] (s): at the ends and at the table's rows
/// (a constant acceleration is monotonic, a table linear between rows).
fn highest_speed(profile: &hashi_core::interaction::SpeedProfile, end: f64) -> f64 {
    let mut fastest = profile.speed(0.0).max(profile.speed(end));
    if let hashi_core::interaction::SpeedProfile::Table(rows) = profile {
        fastest = rows.iter().map(|row| row.1).fold(fastest, f64::max);
    }
    fastest
}

/// Checks the time step (s) against the highest retained mode (Hz) and the passage of the
/// shortest bump at the highest speed (m/s): refused where the result would be meaningless
/// (the error names `analysis.time_step_s` and the step that would do), warned where it is
/// only inaccurate.
fn check_time_step(
    scenario: &Scenario,
    time_step: f64,
    highest_hz: f64,
    fastest: f64,
    warnings: &mut Vec<Warning>,
) -> Result<(), RunError> {
    let given = if scenario.time_step.is_some() { "" } else { " (the automatic step)" };
    let refuse = |message: String| -> RunError {
        hashi_input::model_file::Context::error_in_file(&scenario.path, "analysis.time_step_s", message).into()
    };
    let per_period = 1.0 / (time_step * highest_hz);
    if per_period < MIN_STEPS_PER_PERIOD {
        return Err(refuse(format!(
            "time step {time_step} s{given} gives {per_period:.2} steps per period of the highest retained mode \
             ({highest_hz:.2} Hz), fewer than {MIN_STEPS_PER_PERIOD}: that mode is above the Nyquist frequency of the \
             histories; use time_step_s <= {:.3e} s, or retain fewer modes (up to {:.2} Hz)",
            1.0 / (ADVISED_STEPS * highest_hz),
            1.0 / (MIN_STEPS_PER_PERIOD * time_step)
        )));
    }
    if per_period < ADVISED_STEPS * (1.0 - 1e-9) {
        warnings.push(Warning::CoarseStepForMode {
            time_step_s: time_step,
            highest_mode_hz: highest_hz,
            advised_step_s: 1.0 / (ADVISED_STEPS * highest_hz),
        });
    }
    if let Some(length) = scenario.shortest_bump
        && fastest > 0.0
    {
        let passage = length / fastest;
        let per_bump = passage / time_step;
        if per_bump < MIN_STEPS_PER_BUMP {
            return Err(refuse(format!(
                "time step {time_step} s{given} gives {per_bump:.2} steps over the passage of the shortest bump \
                 ({length} m at {:.2} km/h: {passage:.3e} s), fewer than {MIN_STEPS_PER_BUMP}: the bump's force pulse \
                 is not resolved; use time_step_s <= {:.3e} s",
                fastest * 3.6,
                passage / ADVISED_STEPS
            )));
        }
        if per_bump < ADVISED_STEPS * (1.0 - 1e-9) {
            warnings.push(Warning::CoarseStepForBump {
                time_step_s: time_step,
                steps_per_passage: per_bump,
                bump_length_m: length,
                speed_kmh: fastest * 3.6,
                advised_step_s: passage / ADVISED_STEPS,
            });
        }
    }
    Ok(())
}

/// An output's histories by their part.
type PartHistories = Vec<(OutputPart, Vec<f64>)>;

/// The row of an internal-force output (a beam's or girder's section force, a deck shell's
/// resultant) read by the reaction machinery, and the sign that turns it into the output's
/// convention; `None` for any other output.
fn internal_force_output(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    output: &hashi_input::scenario::ScenarioOutput,
) -> Result<Option<(ReactionOutput, f64)>, RunError> {
    let force = match (output.quantity, output.section, output.shell, &scenario.bridge) {
        (quantity, Some((segment, end)), _, GeneratedBridge::Beam(beam)) => {
            let (component, sign) = section_component(quantity, end);
            let beam_index = beam
                .model
                .beams
                .iter()
                .position(|b| b.nodes == [beam.axis_nodes[segment], beam.axis_nodes[segment + 1]])
                .ok_or(RunError::NoSectionElement { x_m: output.x })?;
            let (row, rotation) =
                hashi_core::fem::beam_end_force_row(&beam.model, &bridge.system.dofs, beam_index, end, component)?;
            let force =
                ReactionOutput::section_force(&row, &bridge.factor, bridge.modes.shapes.as_ref(), segment, rotation);
            Some((force, sign))
        }
        (quantity, _, _, GeneratedBridge::Girder(girder)) if output.member.is_some() => {
            let (beam_index, end) = output.member.unwrap_or_default();
            let (component, sign) = section_component(quantity, end);
            // Tyre loads reach the girder's deck nodes only: no load acts inside the element,
            // so its end force is K_e u_e + M_e ü_e without a fixed-end share.
            let (row, _) =
                hashi_core::fem::beam_end_force_row(&girder.model, &bridge.system.dofs, beam_index, end, component)?;
            Some((ReactionOutput::new(&row, &bridge.factor, bridge.modes.shapes.as_ref(), None), sign))
        }
        (Quantity::DeckResultant(resultant), _, Some(shell), bridge_model) => {
            let model = bridge_model.model();
            let row =
                hashi_core::fem::shell_resultant_row(model, &bridge.system.dofs, shell, resultant, [1.0, 0.0, 0.0])?;
            Some((
                ReactionOutput::new(&row, &bridge.factor, bridge.modes.shapes.as_ref(), None),
                deck_resultant_sign(model, shell, resultant),
            ))
        }
        _ => None,
    };
    Ok(force)
}

/// The reaction of support line `at` (a beam's support, a girder's bearing, a mesh support
/// group): the restrained DOFs' rows, exact static part by reciprocity.
fn reaction_force(bridge: &PreparedBridge, scenario: &Scenario, at: ReactionAt) -> Result<ReactionOutput, RunError> {
    let model = scenario.bridge.model();
    let dof = at.dof;
    let (nodes, restrained) = restrained_supports(&scenario.bridge, at);
    let mut row = hashi_core::fem::RestraintRow::default();
    let mut direct = Vec::new();
    for (node, restrained) in &restrained {
        // A support under a deck node takes its share of a load there directly.
        if node == restrained && dof == Dof::TranslationZ {
            match &scenario.bridge {
                GeneratedBridge::Beam(beam) => {
                    if let Some(index) = beam.axis_nodes.iter().position(|n| n == node) {
                        direct.push((index, 0));
                    }
                }
                // The mesh deck numbers its nodes as the model does.
                GeneratedBridge::Mesh(_) => direct.push((node.0, 0)),
                GeneratedBridge::Girder(_) => {}
            }
        }
        // Deck nodes that follow the restrained node (rigid links or ties carrying uz, e.g. a
        // girder bridge's deck over a bearing): a load there reaches the support without
        // passing through the free equations.
        if let GeneratedBridge::Girder(girder) = &scenario.bridge
            && dof == Dof::TranslationZ
        {
            let followers = vertical_followers(model, *restrained);
            for (index, deck_node) in girder.deck_nodes.iter().flatten().enumerate() {
                if followers.contains(deck_node) {
                    direct.push((index, 0));
                }
            }
        }
        let part = restraint_row(model, &bridge.system.dofs, *restrained, dof)?;
        row.stiffness.extend(part.stiffness);
        row.mass.extend(part.mass);
    }
    if row.stiffness.is_empty() && row.mass.is_empty() {
        let node = nodes.first().copied().unwrap_or(NodeId(0));
        return Err(ModelError::NotRestrained { node, dof }.into());
    }
    Ok(ReactionOutput::new(&row, &bridge.factor, bridge.modes.shapes.as_ref(), None).with_direct_supports(direct))
}

/// The nodes whose uz follows `leader`'s uz one to one, through chains of rigid links and of
/// ties that carry uz (the leader itself excluded).
fn vertical_followers(model: &hashi_core::fem::Model, leader: NodeId) -> Vec<NodeId> {
    let mut found = vec![leader];
    let mut next = 0;
    while next < found.len() {
        let current = found[next];
        next += 1;
        let linked = model.rigid_links.iter().filter(|link| link.leader == current).map(|link| link.follower);
        let tied = model
            .ties
            .iter()
            .filter(|tie| tie.leader == current && tie.dofs.contains(Dof::TranslationZ))
            .map(|tie| tie.follower);
        for follower in linked.chain(tied).collect::<Vec<_>>() {
            if !found.contains(&follower) {
                found.push(follower);
            }
        }
    }
    found.remove(0);
    found
}

/// The nodes of support line `at` (a beam's support, a girder's bearing, a mesh support group)
/// and, for each whose DOF `at.dof` is restrained, the node that carries the reaction: itself
/// when a support fixes it there, else the ground node of its spring bearing. A mesh node in
/// several support groups counts in the first of them only, so that the groups' reactions add
/// up to the total.
pub(crate) fn restrained_supports(bridge: &GeneratedBridge, at: ReactionAt) -> (Vec<NodeId>, Vec<(NodeId, NodeId)>) {
    let model = bridge.model();
    let (support, dof) = (at.line, at.dof);
    let nodes: Vec<NodeId> = match bridge {
        GeneratedBridge::Beam(beam) => vec![beam.support_nodes[support]],
        GeneratedBridge::Girder(girder) => vec![girder.bearing_nodes[support][at.girder]],
        GeneratedBridge::Mesh(mesh) => mesh.support_nodes[support]
            .iter()
            .filter(|node| !mesh.support_nodes[..support].iter().any(|earlier| earlier.contains(node)))
            .copied()
            .collect(),
    };
    let fixed = |node: NodeId| model.supports.iter().any(|s| s.node == node && s.fixed.contains(dof));
    let restrained = nodes
        .iter()
        .filter_map(|node| {
            if fixed(*node) {
                return Some((*node, *node));
            }
            model
                .springs
                .iter()
                .filter_map(|spring| match spring.nodes {
                    [a, b] if b == *node => Some(a),
                    [a, b] if a == *node => Some(b),
                    _ => None,
                })
                .find(|candidate| fixed(*candidate))
                .map(|ground| (*node, ground))
        })
        .collect();
    (nodes, restrained)
}

/// An output's exact static response to a load on the deck: the solution of K u = ψ the static
/// counterparts use (one solve per output by reciprocity).
pub enum StaticResponse {
    /// A displacement (up positive, m) at a deck point or node.
    Displacement(InfluenceField),
    /// A reaction or internal force, times the sign of the output's convention.
    Force(ReactionOutput, f64),
}

impl StaticResponse {
    /// The output under a unit downward force (1 N) at (x, y) on the deck (output's unit per N).
    pub fn unit_load_response(&self, deck: &dyn Deck, x: f64, y: f64) -> f64 {
        match self {
            StaticResponse::Displacement(field) => field.unit_load_response(deck, x, y),
            StaticResponse::Force(force, sign) => sign * force.unit_load_response(deck, x, y),
        }
    }
}

/// The exact static response of `output` on the prepared bridge: displacements (and the
/// displacement shape of a velocity or acceleration is not one: `None`), reactions and internal
/// forces.
pub fn static_response(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    output: &hashi_input::scenario::ScenarioOutput,
) -> Result<Option<StaticResponse>, RunError> {
    if let Some((force, sign)) = internal_force_output(bridge, scenario, output)? {
        return Ok(Some(StaticResponse::Force(force, sign)));
    }
    if let Some(at) = output.support {
        return Ok(Some(StaticResponse::Force(reaction_force(bridge, scenario, at)?, 1.0)));
    }
    if output.quantity != Quantity::Displacement {
        return Ok(None);
    }
    let terms = match output.node {
        Some((node, dof)) => bridge.system.dofs.expansion(node, dof).to_vec(),
        None => bridge.deck.distribution(output.x, output.y).unwrap_or_default(),
    };
    Ok(Some(StaticResponse::Displacement(InfluenceField::new(&bridge.factor, &terms))))
}

/// The histories (total, static, quasi-static, inertia part; column suffixes) and summary of a
/// reaction output at bearing line `support`, from its recorded quasi-static and dynamic histories.
fn reaction_output(
    bridge: &PreparedBridge,
    scenario: &Scenario,
    traffic: &[hashi_core::interaction::Traveller],
    times: &[f64],
    (reaction, support): (&ReactionOutput, usize),
    (quasi_static, dynamic): (Vec<f64>, Vec<f64>),
    sample_rate: f64,
) -> (PartHistories, OutputSummary) {
    let static_history = reaction.static_history(&*bridge.deck, traffic, times);
    let inertia: Vec<f64> = dynamic.iter().zip(&quasi_static).map(|(d, q)| d - q).collect();
    let mut summary = OutputSummary::new("reaction", scenario.bridge.support_positions()[support], 0.0, &dynamic);
    summary.inertia_rms = Some(root_mean_square(&inertia));
    summary.inertia_max_abs = Some(inertia.iter().map(|v| v.abs()).fold(0.0, f64::max));
    // A reaction that never departs from zero has no impact metrics; the summary then omits them.
    let _ = summary.add_impact(&dynamic, &static_history, sample_rate);
    let histories = vec![
        (OutputPart::Dynamic, dynamic),
        (OutputPart::Static, static_history),
        (OutputPart::QuasiStatic, quasi_static),
        (OutputPart::Inertia, inertia),
    ];
    (histories, summary)
}

/// The sign that turns a shell resultant (moments ∫σ z dz and shear along the facet's normal n)
/// into the deck convention of [`Quantity::DeckResultant`]: sagging-positive plate moments and
/// upward transverse shear, whichever way the deck shell's normal points.
pub(crate) fn deck_resultant_sign(model: &hashi_core::fem::Model, shell: usize, resultant: ShellResultant) -> f64 {
    let normal_up =
        hashi_core::fem::shell::shell_frame(&hashi_core::fem::shell::shell_positions(model, &model.shells[shell]))
            .map_or(true, |frame| frame.rotation[(2, 2)] >= 0.0);
    let up = if normal_up { 1.0 } else { -1.0 };
    match resultant {
        ShellResultant::BendingMomentX | ShellResultant::BendingMomentY | ShellResultant::TwistingMoment => -up,
        ShellResultant::TransverseShearX | ShellResultant::TransverseShearY => up,
        ShellResultant::MembraneForceX | ShellResultant::MembraneForceY | ShellResultant::MembraneShearForce => 1.0,
    }
}

/// The local end-force component (0 = axial, 2 = vertical shear, 4 = vertical moment) of a
/// section force and the sign that turns the end force on the element into the section-force
/// convention of [`Quantity`]: sagging moment, V = R_A − loads to the left, tension positive.
pub(crate) fn section_component(quantity: Quantity, end: usize) -> (usize, f64) {
    let at_end_b = end == 1;
    match quantity {
        Quantity::AxialForce => (0, if at_end_b { 1.0 } else { -1.0 }),
        Quantity::ShearForce => (2, if at_end_b { -1.0 } else { 1.0 }),
        _ => (4, if at_end_b { -1.0 } else { 1.0 }),
    }
}
