//! The eigen-analysis of a model file as `hashi modes` runs it: assembly and checks, an
//! optional Guyan reduction onto master DOFs (the source's approach), the modes, their labels
//! and damping ratios. Progress goes to an [`Observer`]; writing matrices, VTK files and plots
//! is the caller's (`hashi-output`).

use std::collections::BTreeMap;
use std::ops::ControlFlow;

use hashi_core::eigen::{EigenError, EigenMethod, EigenOptions, EigenSolution, ModeSelection, solve_eigen_observed};
use hashi_core::fem::{
    AssembledSystem, Dof, DofMap, ModelError, NodeId, assemble, check_connectivity, check_stiffness, guyan_reduce,
};
use hashi_core::linalg::LinalgError;
use hashi_core::modal::{DampingError, label_modes};
use hashi_input::model_file::{GeneratedBridge, ValidatedModel};

use serde::Serialize;

use crate::progress::{self, Observer, Phase};

/// The master DOFs of a Guyan reduction. Frequencies of the reduced model are upper bounds of
/// the full model's; the shapes are expanded back to every equation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MasterDofs {
    /// The vertical translation uz of every node.
    Vertical,
    /// uz of the deck nodes.
    DeckVertical,
    /// ux, uy and uz of the deck nodes.
    DeckTranslations,
}

impl MasterDofs {
    /// The name used on the command line and in JSON (`vertical`, `deck-vertical`,
    /// `deck-translations`).
    pub fn name(self) -> &'static str {
        match self {
            MasterDofs::Vertical => "vertical",
            MasterDofs::DeckVertical => "deck-vertical",
            MasterDofs::DeckTranslations => "deck-translations",
        }
    }
}

/// What to compute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModesRequest {
    /// Which modes.
    pub selection: ModeSelection,
    /// The algorithm.
    pub method: EigenMethod,
    /// Worker threads of the eigen-analysis (`None`: the current pool); the modes do not depend
    /// on it, bit for bit.
    pub threads: Option<usize>,
    /// Reduce onto these masters first.
    pub reduce: Option<MasterDofs>,
}

/// A Guyan reduction that was done.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reduction {
    /// The masters chosen.
    pub masters: MasterDofs,
    /// Their number of equations.
    pub master_equations: usize,
}

/// The modes of a model.
#[derive(Debug)]
pub struct ModesResult {
    /// The solution: eigenvalues (rad²/s²), M-orthonormal shapes over every equation of the
    /// full model, and the verification report (residuals, orthonormality, Sylvester check).
    pub solution: EigenSolution,
    /// Each mode's motion in words (`vertical bending 1`, `torsion`, ...).
    pub labels: Vec<String>,
    /// Each mode's damping ratio (–) from the file's `[damping]`, if it has one.
    pub damping_ratios: Option<Vec<f64>>,
    /// The Guyan reduction, if one was asked for.
    pub reduction: Option<Reduction>,
}

/// The version of the layout of `hashi modes --json`'s object (raised when a field changes
/// meaning or shape).
pub const MODES_SCHEMA_VERSION: u32 = 1;

/// The unit of each figure of a [`ModesSummary`] (and its [`SturmRecord`]), by field name;
/// counts (`equations`, `count`, `eigenvalues_below_shift`, ...) are numbers of things.
pub const MODES_UNITS: [(&str, &str); 5] = [
    ("frequencies_hz", "Hz"),
    ("max_relative_residual", "-"),
    ("max_orthonormality_error", "-"),
    ("shift_rad2_per_s2", "rad²/s²"),
    ("damping_ratios", "-"),
];

/// The modes of a model as `hashi modes --json` prints them. Frequencies in Hz, shifts in
/// rad²/s², residuals relative (|K φ − λ M φ| / |K φ|), damping ratios dimensionless.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModesSummary {
    /// The layout version of this object ([`MODES_SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// The unit of each figure, by field name ([`MODES_UNITS`]).
    pub units: BTreeMap<&'static str, &'static str>,
    /// The model's title.
    pub title: String,
    /// Equations of the full model.
    pub equations: usize,
    /// Modes computed.
    pub count: usize,
    /// Natural frequencies (Hz), ascending.
    pub frequencies_hz: Vec<f64>,
    /// Each mode's motion in words.
    pub mode_labels: Vec<String>,
    /// The largest relative residual of any mode.
    pub max_relative_residual: f64,
    /// The largest |Φᵀ M Φ − I| entry.
    pub max_orthonormality_error: f64,
    /// `dense` or `lanczos`.
    pub method: &'static str,
    /// The Sylvester inertia check: no mode below the shift was missed.
    pub sturm_check: SturmRecord,
    /// The Guyan reduction, if one was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub guyan_reduction: Option<ReductionRecord>,
    /// Each mode's damping ratio (–), if the file has a `[damping]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratios: Option<Vec<f64>>,
}

/// The Sylvester check of [`ModesSummary`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SturmRecord {
    /// The shift σ (rad²/s²).
    pub shift_rad2_per_s2: f64,
    /// Eigenvalues below σ by the inertia of K − σM.
    pub eigenvalues_below_shift: usize,
    /// Computed eigenvalues below σ.
    pub computed_below_shift: usize,
}

/// The reduction of [`ModesSummary`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ReductionRecord {
    /// The master choice (`vertical`, ...).
    pub masters: &'static str,
    /// Master equations.
    pub master_equations: usize,
}

impl ModesResult {
    /// The summary of these modes of the model titled `title` with `equations` equations.
    pub fn summary(&self, title: &str, equations: usize) -> ModesSummary {
        let report = &self.solution.report;
        ModesSummary {
            schema_version: MODES_SCHEMA_VERSION,
            units: MODES_UNITS.into_iter().collect(),
            title: title.to_string(),
            equations,
            count: self.solution.count(),
            frequencies_hz: self.solution.frequencies_hz(),
            mode_labels: self.labels.clone(),
            max_relative_residual: report.max_relative_residual,
            max_orthonormality_error: report.max_orthonormality_error,
            method: match report.method {
                hashi_core::eigen::MethodUsed::Dense => "dense",
                hashi_core::eigen::MethodUsed::Lanczos => "lanczos",
            },
            sturm_check: SturmRecord {
                shift_rad2_per_s2: report.sturm.shift,
                eigenvalues_below_shift: report.sturm.count_below,
                computed_below_shift: report.sturm.computed_below,
            },
            guyan_reduction: self.reduction.map(|reduction| ReductionRecord {
                masters: reduction.masters.name(),
                master_equations: reduction.master_equations,
            }),
            damping_ratios: self.damping_ratios.clone(),
        }
    }
}

/// Why the modes could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum ModesError {
    /// The model is not connected or not stable.
    #[error("the generated model: {0}")]
    Model(#[from] ModelError),
    /// The eigen-analysis failed.
    #[error("the eigen-analysis: {0}")]
    Eigen(#[from] EigenError),
    /// The Guyan reduction failed.
    #[error("Guyan reduction onto {masters} masters: {source}")]
    Reduction {
        /// Master equations.
        masters: usize,
        /// The factorisation error.
        source: LinalgError,
    },
    /// No master DOF has an equation of its own.
    #[error("--reduce {}: no master DOF has an equation of its own", .0.name())]
    NoMasters(MasterDofs),
    /// The `[damping]` of the file does not fit the modes.
    #[error("[damping]: {0}")]
    Damping(#[from] DampingError),
    /// The observer cancelled.
    #[error("cancelled during the eigen-analysis")]
    Cancelled,
}

/// Assembles the model's stiffness and mass after checking its connectivity (the stiffness is
/// checked by [`solve_modes`], so that a singular model can still be exported).
pub fn assemble_model(model: &ValidatedModel) -> Result<AssembledSystem, ModesError> {
    check_connectivity(model.bridge.model())?;
    Ok(assemble(model.bridge.model())?)
}

/// The modes of `model` (assembled as `system`) as `request` asks, reporting the eigen-analysis
/// to `observer`.
pub fn solve_modes(
    model: &ValidatedModel,
    system: &AssembledSystem,
    request: &ModesRequest,
    observer: &mut dyn Observer,
) -> Result<ModesResult, ModesError> {
    check_stiffness(system)?;
    let options = EigenOptions {
        selection: request.selection,
        method: request.method,
        threads: request.threads,
        ..Default::default()
    };
    let mut eigen_observer = |eigen: &hashi_core::eigen::EigenProgress| match progress::report(
        observer,
        Phase::EigenAnalysis,
        eigen.converged as u64,
        Some(eigen.wanted as u64),
    ) {
        Ok(()) => ControlFlow::Continue(()),
        Err(_) => ControlFlow::Break(()),
    };
    let cancelled = |error: EigenError| match error {
        EigenError::Cancelled { .. } => ModesError::Cancelled,
        other => ModesError::Eigen(other),
    };
    let (solution, reduction) = match request.reduce {
        None => (
            solve_eigen_observed(system.stiffness.as_ref(), system.mass.as_ref(), &options, &mut eigen_observer)
                .map_err(cancelled)?,
            None,
        ),
        Some(masters) => {
            let equations = master_equations(&model.bridge, &system.dofs, masters);
            if equations.is_empty() {
                return Err(ModesError::NoMasters(masters));
            }
            let reduced = guyan_reduce(system.stiffness.as_ref(), system.mass.as_ref(), &equations)
                .map_err(|source| ModesError::Reduction { masters: equations.len(), source })?;
            let (stiffness, mass) = reduced
                .sparse_matrices()
                .map_err(|source| ModesError::Reduction { masters: equations.len(), source })?;
            let mut solution = solve_eigen_observed(stiffness.as_ref(), mass.as_ref(), &options, &mut eigen_observer)
                .map_err(cancelled)?;
            // Expand the shapes to every equation, u = T u_m (M-orthonormal in the full M,
            // since Tᵀ M T is the reduced mass).
            solution.shapes = &reduced.transformation * &solution.shapes;
            (solution, Some(Reduction { masters, master_equations: equations.len() }))
        }
    };
    let labels =
        label_modes(system, solution.shapes.as_ref(), solution.count()).iter().map(ToString::to_string).collect();
    let damping_ratios = match &model.damping {
        Some(damping) => Some(damping.ratios(&solution.circular_frequencies())?),
        None => None,
    };
    Ok(ModesResult { solution, labels, damping_ratios, reduction })
}

/// The master equations of a reduction: a node's DOF is a master if it has an equation of its
/// own (not eliminated by a support, a tie or a rigid link).
fn master_equations(bridge: &GeneratedBridge, dofs: &DofMap, masters: MasterDofs) -> Vec<usize> {
    let model = bridge.model();
    let nodes: Vec<NodeId> = match masters {
        MasterDofs::Vertical => (0..model.node_count()).map(NodeId).collect(),
        MasterDofs::DeckVertical | MasterDofs::DeckTranslations => bridge.deck_nodes(),
    };
    let components: &[Dof] = match masters {
        MasterDofs::DeckTranslations => &[Dof::TranslationX, Dof::TranslationY, Dof::TranslationZ],
        MasterDofs::Vertical | MasterDofs::DeckVertical => &[Dof::TranslationZ],
    };
    let mut equations: Vec<usize> = nodes
        .iter()
        .flat_map(|node| components.iter().map(move |dof| (*node, *dof)))
        .filter_map(|(node, dof)| match dofs.expansion(node, dof) {
            [(equation, coefficient)] if *coefficient == 1.0 => Some(*equation),
            _ => None,
        })
        .collect();
    equations.sort_unstable();
    equations.dedup();
    equations
}
