//! Generalized symmetric eigen-analysis K φ = ω² M φ.
//!
//! Both paths work on the shifted and inverted problem: with A = K − σ M = L Lᵀ (σ below the
//! lowest eigenvalue, so A is positive definite even when K is only semi-definite), the operator
//! C = L⁻¹ M L⁻ᵀ is symmetric positive semi-definite with eigenvalues θ = 1 / (λ − σ). Massless
//! DOFs (a lumped mass without rotary terms) give θ = 0, i.e. infinite λ, and are discarded.
//!
//! - [`dense`]: the whole spectrum of C by faer's dense symmetric eigen-decomposition (small
//!   models).
//! - [`lanczos`]: block Lanczos on C with full block reorthogonalisation, for the lowest modes of
//!   large sparse models.
//!
//! Every solution is checked: relative residuals ‖K φ − λ M φ‖ / ‖K φ‖, M-orthonormality, and a
//! Sylvester inertia count of K − s M at a shift s just above the highest returned eigenvalue
//! (in the gap to the next one), which proves that no eigenvalue below s was missed.

pub mod dense;
pub mod lanczos;

use faer::Mat;
use faer::sparse::SparseColMatRef;

use crate::linalg::{LinalgError, SparseFactor, linear_combination, symmetric_product};

/// Which modes to compute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ModeSelection {
    /// The lowest `count` modes.
    Lowest(usize),
    /// All modes with natural frequency below this value (Hz).
    UpToFrequency(f64),
}

/// Which algorithm to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EigenMethod {
    /// Dense when the model has at most [`EigenOptions::dense_limit`] equations, else Lanczos.
    #[default]
    Automatic,
    /// Dense symmetric eigen-decomposition of the shifted-inverted operator.
    Dense,
    /// Shift-invert block Lanczos.
    Lanczos,
}

/// Options of [`solve_eigen`].
#[derive(Clone, Debug, PartialEq)]
pub struct EigenOptions {
    /// Modes to compute.
    pub selection: ModeSelection,
    /// Algorithm.
    pub method: EigenMethod,
    /// Largest model (equations) solved densely by [`EigenMethod::Automatic`].
    pub dense_limit: usize,
    /// Lanczos block size.
    pub block_size: usize,
    /// Convergence tolerance of a Ritz pair: residual of the inverted problem relative to θ.
    pub tolerance: f64,
    /// Shift σ (rad²/s²), below the lowest eigenvalue. Default −1 (ω = 1 rad/s, 0.16 Hz).
    pub shift: f64,
    /// Seed of the random starting block.
    pub seed: u64,
}

impl Default for EigenOptions {
    fn default() -> Self {
        EigenOptions {
            selection: ModeSelection::Lowest(10),
            method: EigenMethod::Automatic,
            dense_limit: 600,
            block_size: 8,
            tolerance: 1e-10,
            shift: -1.0,
            seed: 0x4841_5348_4921,
        }
    }
}

/// The algorithm that produced a solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodUsed {
    /// Dense.
    Dense,
    /// Block Lanczos.
    Lanczos,
}

/// The Sylvester inertia check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SturmCheck {
    /// Shift s (rad²/s²) at which K − s M was factored.
    pub shift: f64,
    /// Number of eigenvalues below s by the inertia count.
    pub count_below: usize,
    /// Number of computed eigenvalues below s.
    pub computed_below: usize,
}

/// Figures of merit of a solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EigenReport {
    /// Algorithm used.
    pub method: MethodUsed,
    /// Largest ‖K φ − λ M φ‖ / ‖K φ‖ over the returned modes.
    pub max_relative_residual: f64,
    /// Largest |(Φᵀ M Φ − I)ᵢⱼ|.
    pub max_orthonormality_error: f64,
    /// The inertia check.
    pub sturm: SturmCheck,
    /// Applications of the operator to one vector (Lanczos) or the order of the dense problem.
    pub operator_applications: usize,
    /// Dimension of the final Krylov subspace (Lanczos) or of the dense problem.
    pub subspace_dimension: usize,
}

/// Eigenvalues and M-orthonormal mode shapes, sorted by increasing eigenvalue.
#[derive(Clone, Debug)]
pub struct EigenSolution {
    /// Eigenvalues λ = ω² (rad²/s²).
    pub eigenvalues: Vec<f64>,
    /// Mode shapes, one column per mode, over the model's free equations, Φᵀ M Φ = I.
    pub shapes: Mat<f64>,
    /// Checks and figures.
    pub report: EigenReport,
}

impl EigenSolution {
    /// Number of modes.
    pub fn count(&self) -> usize {
        self.eigenvalues.len()
    }

    /// Natural frequencies (Hz).
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.eigenvalues.iter().map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect()
    }

    /// Circular frequencies ω (rad/s).
    pub fn circular_frequencies(&self) -> Vec<f64> {
        self.eigenvalues.iter().map(|l| l.max(0.0).sqrt()).collect()
    }
}

/// Why an eigen-analysis failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EigenError {
    /// A factorisation failed.
    #[error(transparent)]
    Linalg(#[from] LinalgError),
    /// K − σ M is not positive definite: the shift is not below the lowest eigenvalue, or the
    /// model has a mechanism without mass.
    #[error(
        "K - sigma M is not positive definite at shift {shift} rad^2/s^2 (equation {equation}): lower the shift or remove the massless mechanism"
    )]
    ShiftNotBelowSpectrum {
        /// The shift (rad²/s²).
        shift: f64,
        /// Equation of the failing pivot.
        equation: usize,
    },
    /// More modes were asked for than the model has (finite eigenvalues).
    #[error("{requested} modes requested but the model has only {available} modes with mass")]
    TooManyModes {
        /// Requested.
        requested: usize,
        /// Available.
        available: usize,
    },
    /// Lanczos did not converge within its largest subspace.
    #[error("Lanczos converged {converged} of {requested} modes in a subspace of {subspace}")]
    NotConverged {
        /// Requested.
        requested: usize,
        /// Converged.
        converged: usize,
        /// Subspace dimension reached.
        subspace: usize,
    },
    /// The inertia count found eigenvalues that the solver did not return.
    #[error("Sylvester check failed: {count_below} eigenvalues below {shift} rad^2/s^2 but {computed_below} computed")]
    MissedModes {
        /// Shift (rad²/s²).
        shift: f64,
        /// Count by inertia.
        count_below: usize,
        /// Count computed.
        computed_below: usize,
    },
    /// An option is out of range.
    #[error("invalid eigen option: {0}")]
    InvalidOption(&'static str),
}

/// Number of eigenvalues of K φ = λ M φ below `shift` (rad²/s²), by Sylvester's law of inertia
/// applied to an L D Lᵀ factorisation of K − shift M.
pub fn count_below(
    stiffness: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    shift: f64,
) -> Result<usize, EigenError> {
    let shifted = linear_combination(1.0, stiffness, -shift, mass)?;
    let factor = SparseFactor::ldlt(shifted.as_ref())?;
    Ok(factor.inertia().map_or(0, |inertia| inertia.negative + inertia.zero))
}

/// Solves K φ = ω² M φ for the selected modes (K, M symmetric, full storage, same order).
pub fn solve_eigen(
    stiffness: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    options: &EigenOptions,
) -> Result<EigenSolution, EigenError> {
    if options.block_size == 0 {
        return Err(EigenError::InvalidOption("block_size must be at least 1"));
    }
    if !(options.tolerance > 0.0 && options.tolerance < 1e-2) {
        return Err(EigenError::InvalidOption("tolerance must be in (0, 0.01)"));
    }
    if !options.shift.is_finite() {
        return Err(EigenError::InvalidOption("shift must be finite"));
    }
    let n = stiffness.nrows();
    let (count, cut) = match options.selection {
        ModeSelection::Lowest(count) => (count, None),
        ModeSelection::UpToFrequency(frequency) => {
            if !(frequency.is_finite() && frequency > 0.0) {
                return Err(EigenError::InvalidOption("frequency cut-off must be positive"));
            }
            let cut = (2.0 * std::f64::consts::PI * frequency).powi(2);
            (count_below(stiffness, mass, cut)?, Some(cut))
        }
    };
    let use_dense = match options.method {
        EigenMethod::Dense => true,
        EigenMethod::Lanczos => false,
        EigenMethod::Automatic => n <= options.dense_limit,
    };
    let shifted = linear_combination(1.0, stiffness, -options.shift, mass)?;
    if count == 0 {
        return finish(stiffness, mass, RawSolution::empty(n), cut);
    }
    if use_dense {
        let raw = dense::solve(shifted.as_ref(), mass, options.shift, count)?;
        return finish(stiffness, mass, raw, cut);
    }
    // Lanczos without restarts can miss a member of a tight cluster at the top of the wanted
    // range; the Sylvester check detects it. Then the solve is repeated for more modes than
    // wanted (the miss plus a margin, new starting block) and cut back to the wanted ones, at
    // most twice; a miss that survives is reported.
    let mut extra = 0;
    let mut attempt = 0;
    loop {
        let mut retry_options = options.clone();
        retry_options.seed = options.seed.wrapping_add(attempt as u64);
        let wanted = (count + extra).min(n);
        let mut raw = lanczos::solve(shifted.as_ref(), mass, &retry_options, wanted)?;
        if raw.eigenvalues.len() > count {
            raw.next_eigenvalue = Some(raw.eigenvalues[count]);
            raw.eigenvalues.truncate(count);
            raw.shapes = raw.shapes.subcols(0, count).to_owned();
        }
        match finish(stiffness, mass, raw, cut) {
            Err(EigenError::MissedModes { count_below, computed_below, .. }) if attempt < 2 && wanted < n => {
                attempt += 1;
                extra += (count_below.saturating_sub(computed_below) + 1).max(count / 10).max(4);
            }
            other => return other,
        }
    }
}

/// Eigenpairs before the checks: eigenvalues ascending, shapes M-normalised, plus the next
/// converged eigenvalue above the returned ones (if any), which brackets the Sturm shift.
pub(crate) struct RawSolution {
    pub eigenvalues: Vec<f64>,
    pub shapes: Mat<f64>,
    pub next_eigenvalue: Option<f64>,
    pub method: MethodUsed,
    pub operator_applications: usize,
    pub subspace_dimension: usize,
}

impl RawSolution {
    fn empty(n: usize) -> Self {
        RawSolution {
            eigenvalues: Vec::new(),
            shapes: Mat::zeros(n, 0),
            next_eigenvalue: None,
            method: MethodUsed::Dense,
            operator_applications: 0,
            subspace_dimension: 0,
        }
    }
}

/// Relative gap below which two eigenvalues count as one cluster for the Sturm shift.
const CLUSTER_GAP: f64 = 1e-8;

fn finish(
    stiffness: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    raw: RawSolution,
    cut: Option<f64>,
) -> Result<EigenSolution, EigenError> {
    let count = raw.eigenvalues.len();
    let k_phi = symmetric_product(stiffness, raw.shapes.as_ref());
    let m_phi = symmetric_product(mass, raw.shapes.as_ref());
    let mut max_relative_residual: f64 = 0.0;
    for mode in 0..count {
        let lambda = raw.eigenvalues[mode];
        let mut residual = 0.0;
        let mut norm = 0.0;
        for i in 0..k_phi.nrows() {
            residual += (k_phi[(i, mode)] - lambda * m_phi[(i, mode)]).powi(2);
            norm += k_phi[(i, mode)].powi(2);
        }
        let relative = if norm > 0.0 { (residual / norm).sqrt() } else { residual.sqrt() };
        max_relative_residual = max_relative_residual.max(relative);
    }
    let gram = raw.shapes.transpose() * &m_phi;
    let mut max_orthonormality_error: f64 = 0.0;
    for i in 0..count {
        for j in 0..count {
            let target = if i == j { 1.0 } else { 0.0 };
            max_orthonormality_error = max_orthonormality_error.max((gram[(i, j)] - target).abs());
        }
    }

    let sturm_shift = match cut {
        Some(cut) => cut,
        None => {
            let highest = raw.eigenvalues.last().copied().unwrap_or(0.0);
            let scale = highest.abs().max(1e-12);
            match raw.next_eigenvalue {
                Some(next) if next > highest + CLUSTER_GAP * scale => 0.5 * (highest + next),
                Some(_) => {
                    // The requested count cuts a cluster of (nearly) equal eigenvalues, e.g. the
                    // same mode in equal spans: check every mode below the cluster instead.
                    let start = raw.eigenvalues.iter().position(|l| *l > highest - CLUSTER_GAP * scale).unwrap_or(0);
                    if start == 0 {
                        highest - 0.5 * scale
                    } else {
                        0.5 * (raw.eigenvalues[start - 1] + raw.eigenvalues[start])
                    }
                }
                None => highest + 1e-6 * scale,
            }
        }
    };
    let count_below_shift = if count == 0 && cut.is_none() { 0 } else { count_below(stiffness, mass, sturm_shift)? };
    let computed_below = raw.eigenvalues.iter().filter(|l| **l < sturm_shift).count()
        + raw.next_eigenvalue.filter(|l| *l < sturm_shift).map_or(0, |_| 1);
    if count_below_shift != computed_below {
        return Err(EigenError::MissedModes { shift: sturm_shift, count_below: count_below_shift, computed_below });
    }
    Ok(EigenSolution {
        eigenvalues: raw.eigenvalues,
        shapes: raw.shapes,
        report: EigenReport {
            method: raw.method,
            max_relative_residual,
            max_orthonormality_error,
            sturm: SturmCheck { shift: sturm_shift, count_below: count_below_shift, computed_below },
            operator_applications: raw.operator_applications,
            subspace_dimension: raw.subspace_dimension,
        },
    })
}

/// M-normalises the columns of `shapes` in place (x / sqrt(xᵀ M x)).
pub(crate) fn mass_normalise(shapes: &mut Mat<f64>, mass: SparseColMatRef<'_, usize, f64>) {
    let m_x = symmetric_product(mass, shapes.as_ref());
    for column in 0..shapes.ncols() {
        let mut norm = 0.0;
        for i in 0..shapes.nrows() {
            norm += shapes[(i, column)] * m_x[(i, column)];
        }
        if norm > 0.0 {
            let scale = 1.0 / norm.sqrt();
            for i in 0..shapes.nrows() {
                shapes[(i, column)] *= scale;
            }
        }
    }
}
