//! Generalized symmetric eigen-analysis K φ = ω² M φ.
//!
//! Both paths work on the shifted and inverted problem: with A = K − σ M = L Lᵀ (σ below the
//! lowest eigenvalue, so A is positive definite even when K is only semi-definite), the operator
//! C = L⁻¹ M L⁻ᵀ is symmetric positive semi-definite with eigenvalues θ = 1 / (λ − σ). Massless
//! DOFs (a lumped mass without rotary terms) give θ = 0, i.e. infinite λ, and are discarded.
//!
//! - [`dense`]: the whole spectrum of C by faer's dense symmetric eigen-decomposition (small
//!   models).
//! - [`lanczos`]: block Lanczos on C with full block reorthogonalisation, thick restart and
//!   locking (bounded memory), for the lowest modes of large sparse models; "all modes below f"
//!   for many modes by spectrum slicing (opt-in, [`EigenOptions::slice_modes`]): [σ, (2πf)²] is cut into slices whose counts come from
//!   inertia counts, each slice is solved by Lanczos at its centre (an indefinite L D Lᵀ, M inner
//!   product), the slices in parallel, and the counts prove the stitched set complete.
//!
//! Eigenvalues and vectors are bitwise the same whatever the thread count (see [`lanczos`]).
//!
//! Every solution is checked: relative residuals ‖K φ − λ M φ‖ / ‖K φ‖, M-orthonormality, and a
//! Sylvester inertia count of K − s M at a shift s just above the highest returned eigenvalue
//! (in the gap to the next one), which proves that no eigenvalue below s was missed.

pub mod dense;
pub mod lanczos;

use faer::reborrow::{Reborrow, ReborrowMut};
use faer::sparse::SparseColMatRef;
use faer::{Mat, MatRef};

use crate::linalg::{FactorKind, LinalgError, SparseFactor, linear_combination, symmetric_product, transpose_product};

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
    /// Largest number of Lanczos basis vectors (memory n × this × 8 bytes); `None`: the wanted
    /// count plus as many again, at least four blocks. Clamped to at least the wanted count
    /// plus two blocks.
    pub max_basis: Option<usize>,
    /// Spectrum slicing for [`ModeSelection::UpToFrequency`] (opt-in): when more modes than
    /// this lie below the cut, the range is cut into slices of at most about this many modes,
    /// solved in parallel. `None` (the default): one restarted Lanczos run for all of them.
    /// Limitation: the slices above the first factor an indefinite K − σ M by L D Lᵀ without
    /// pivoting, whose backward error (up to the probe's 1e-10) limits those eigenvalues to
    /// about 1e-7 relative on ill-conditioned models (measured 8e-8 on a 24k-equation beam
    /// with 6 mm elements), against 1e-10 for the unsliced solver.
    pub slice_modes: Option<usize>,
    /// Worker threads of the solve (`None`: the caller's rayon pool, by default one per core).
    /// The results do not depend on it, bit for bit.
    pub threads: Option<usize>,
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
            max_basis: None,
            slice_modes: None,
            threads: None,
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
    /// Largest Krylov basis (Lanczos; columns) or the order of the dense problem.
    pub subspace_dimension: usize,
    /// Thick restarts of the Lanczos iteration (summed over slices).
    pub restarts: usize,
    /// Slices of the spectrum solved separately (1 without slicing).
    pub slices: usize,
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
    /// Lanczos stopped converging: restarts in a row without one more converged pair.
    #[error(
        "Lanczos stagnated: {converged} of {requested} modes converged in a basis of {subspace} after {restarts} restarts; raise max_basis or the block size, or loosen the tolerance"
    )]
    NotConverged {
        /// Requested.
        requested: usize,
        /// Converged.
        converged: usize,
        /// Basis capacity (columns).
        subspace: usize,
        /// Restarts done.
        restarts: usize,
    },
    /// A slice of spectrum slicing did not return the count its inertia counts gave.
    #[error(
        "spectrum slice [{lower}, {upper}) rad^2/s^2 holds {expected} eigenvalues by inertia but Lanczos found {found}"
    )]
    SliceIncomplete {
        /// Lower end (rad²/s²).
        lower: f64,
        /// Upper end (rad²/s²).
        upper: f64,
        /// Count by inertia.
        expected: usize,
        /// Count found.
        found: usize,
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
    /// The observer asked the solver to stop ([`solve_eigen_observed`]).
    #[error("the eigen-analysis was cancelled with {converged} of {wanted} modes converged")]
    Cancelled {
        /// Pairs converged when it stopped.
        converged: usize,
        /// Pairs wanted.
        wanted: usize,
    },
}

/// How far a Lanczos eigen-analysis has come, reported to the observer of
/// [`solve_eigen_observed`] at every convergence check (every few blocks and at each restart).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EigenProgress {
    /// Ritz pairs converged so far (locked plus converged active ones).
    pub converged: usize,
    /// Pairs wanted (the modes asked for, plus one to bound the next eigenvalue).
    pub wanted: usize,
    /// Thick restarts done.
    pub restarts: usize,
    /// Applications of the operator (K − σM)⁻¹ M to one vector so far.
    pub operator_applications: usize,
}

/// What the observer of an eigen-analysis says after each report: go on, or stop with
/// [`EigenError::Cancelled`].
pub type EigenControl = std::ops::ControlFlow<()>;

/// An observer of an eigen-analysis. It is called from the solving thread (`Send`, since the
/// solve may run inside its own thread pool).
pub type EigenObserver<'a> = dyn FnMut(&EigenProgress) -> EigenControl + Send + 'a;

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
    solve_eigen_observed(stiffness, mass, options, &mut |_| EigenControl::Continue(()))
}

/// [`solve_eigen`] that reports its progress to `observer` at every Lanczos convergence check;
/// the observer returning `Break` stops the solve with [`EigenError::Cancelled`]. The dense
/// solver and spectrum slices (which run in parallel) do not report; the result does not
/// depend on the observer.
pub fn solve_eigen_observed(
    stiffness: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    options: &EigenOptions,
    observer: &mut EigenObserver<'_>,
) -> Result<EigenSolution, EigenError> {
    match options.threads {
        None => solve_in_pool(stiffness, mass, options, observer),
        Some(threads) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads.max(1))
                .build()
                .map_err(|_| EigenError::InvalidOption("the worker threads could not be started"))?;
            pool.install(|| solve_in_pool(stiffness, mass, options, observer))
        }
    }
}

fn solve_in_pool(
    stiffness: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    options: &EigenOptions,
    observer: &mut EigenObserver<'_>,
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
    if let (Some(cut), Some(per_slice)) = (cut, options.slice_modes)
        && !use_dense
        && count > per_slice.max(1)
    {
        let raw = sliced(stiffness, mass, options, cut, count, per_slice.max(1))?;
        return finish(stiffness, mass, raw, Some(cut));
    }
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
        let mut raw = lowest(shifted.as_ref(), mass, &retry_options, wanted, observer)?;
        if raw.eigenvalues.len() > count {
            raw.next_eigenvalue = Some(raw.eigenvalues[count]);
            raw.eigenvalues.truncate(count);
            raw.shapes.truncate(n, count);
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

fn settings(options: &EigenOptions) -> lanczos::Settings {
    lanczos::Settings {
        block: options.block_size,
        tolerance: options.tolerance,
        capacity: options.max_basis,
        seed: options.seed,
    }
}

/// The lowest `count` eigenpairs (plus the next eigenvalue when the model has it) by Lanczos on
/// the Cholesky transformation, `shifted` = K − σ M with σ below the spectrum.
fn lowest(
    shifted: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    options: &EigenOptions,
    count: usize,
    observer: &mut EigenObserver<'_>,
) -> Result<RawSolution, EigenError> {
    let n = shifted.nrows();
    let shift = options.shift;
    if count > n {
        return Err(EigenError::TooManyModes { requested: count, available: n });
    }
    let factor = SparseFactor::sequential(shifted, FactorKind::Cholesky).map_err(|error| match error {
        LinalgError::NonPositivePivot { index } => EigenError::ShiftNotBelowSpectrum { shift, equation: index },
        other => EigenError::Linalg(other),
    })?;
    let wanted = (count + 1).min(n);
    // A basis of the wanted pairs plus two blocks must fit in the space for a restart to make
    // room; a model that small is solved densely (exactly), and the report says so.
    if n < wanted + 4 * options.block_size.max(1) {
        return dense::solve(shifted, mass, shift, count);
    }
    // The operator works in the factor's numbering: y = P φ-like vectors, M stored as P M Pᵀ.
    let permuted_mass = lanczos::permuted(mass, factor.forward_permutation());
    let transform = lanczos::Transform::Cholesky { factor: &factor, permuted_mass: permuted_mass.as_ref() };
    let krylov = lanczos::iterate(&transform, wanted, &settings(options), observer)?;
    let theta_max = krylov.theta.iter().fold(0.0_f64, |a, b| a.max(*b));
    let finite = krylov.theta.iter().take_while(|theta| **theta > lanczos::MASSLESS_THETA_RATIO * theta_max).count();
    if finite < count {
        return Err(EigenError::TooManyModes { requested: count, available: finite });
    }
    // φ = Pᵀ L⁻ᵀ y, formed in the Krylov vectors' own storage (no n × count copies).
    let lanczos::Krylov { theta, vectors, applications, restarts, capacity } = krylov;
    let mut shapes = vectors;
    shapes.truncate(n, count);
    lanczos::apply_rows(shapes.as_mut(), &lanczos::TransposeSolveRows(&factor));
    let forward = factor.forward_permutation();
    let mut scratch = vec![0.0; n];
    for mode in 0..count {
        let mut column = shapes.as_mut().col_mut(mode);
        for (position, value) in scratch.iter_mut().enumerate() {
            *value = column[position];
        }
        for (position, row) in forward.iter().enumerate() {
            column[*row] = scratch[position];
        }
    }
    Ok(RawSolution {
        eigenvalues: theta[..count].iter().map(|theta| shift + 1.0 / theta).collect(),
        shapes,
        next_eigenvalue: (finite > count).then(|| shift + 1.0 / theta[count]),
        method: MethodUsed::Lanczos,
        operator_applications: applications,
        subspace_dimension: capacity,
        restarts,
        slices: 1,
    })
}

/// A slice [lower, upper) of the spectrum and its eigenvalue count by inertia.
#[derive(Clone, Copy, Debug)]
struct Slice {
    lower: f64,
    upper: f64,
    count: usize,
}

/// All `total` eigenpairs below `cut` by spectrum slicing.
fn sliced(
    stiffness: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    options: &EigenOptions,
    cut: f64,
    total: usize,
    per_slice: usize,
) -> Result<RawSolution, EigenError> {
    use rayon::prelude::*;
    let n = stiffness.nrows();
    // Cut points uniform in frequency first, then any slice above 1.5 × per_slice is halved
    // (in frequency) until none is; every cut point's count is an inertia count.
    let first = total.div_ceil(per_slice).max(2);
    let mut points: Vec<(f64, usize)> = vec![(options.shift, 0)];
    for i in 1..first {
        let lambda = cut * (i as f64 / first as f64).powi(2);
        points.push((lambda, count_below(stiffness, mass, lambda)?));
    }
    points.push((cut, total));
    let limit = per_slice + per_slice / 2;
    let mut index = 0;
    while index + 1 < points.len() {
        let ((low, low_count), (high, high_count)) = (points[index], points[index + 1]);
        if high_count - low_count > limit {
            let middle = (0.5 * (low.max(0.0).sqrt() + high.sqrt())).powi(2);
            if middle > low && middle < high && (high - low) > 1e-9 * high.abs() {
                points.insert(index + 1, (middle, count_below(stiffness, mass, middle)?));
                continue;
            }
        }
        index += 1;
    }
    let slices: Vec<Slice> = points
        .windows(2)
        .map(|pair| Slice { lower: pair[0].0, upper: pair[1].0, count: pair[1].1 - pair[0].1 })
        .filter(|slice| slice.count > 0)
        .collect();
    let solved: Vec<Result<RawSolution, EigenError>> =
        slices.par_iter().map(|slice| solve_slice(stiffness, mass, options, *slice)).collect();
    let mut eigenvalues = Vec::with_capacity(total);
    let mut shapes = Mat::<f64>::zeros(n, total);
    let (mut applications, mut restarts, mut largest_basis) = (0, 0, 0);
    for raw in solved {
        let raw = raw?;
        let start = eigenvalues.len();
        if start + raw.eigenvalues.len() > total {
            return Err(EigenError::MissedModes {
                shift: cut,
                count_below: total,
                computed_below: start + raw.eigenvalues.len(),
            });
        }
        shapes.as_mut().subcols_mut(start, raw.eigenvalues.len()).copy_from(&raw.shapes);
        eigenvalues.extend(raw.eigenvalues);
        applications += raw.operator_applications;
        restarts += raw.restarts;
        largest_basis = largest_basis.max(raw.subspace_dimension);
    }
    let found = eigenvalues.len();
    Ok(RawSolution {
        eigenvalues,
        shapes: shapes.subcols(0, found).to_owned(),
        next_eigenvalue: None,
        method: MethodUsed::Lanczos,
        operator_applications: applications,
        subspace_dimension: largest_basis,
        restarts,
        slices: slices.len(),
    })
}

/// The eigenpairs of one slice, ascending. The lowest slice (from the shift below the spectrum)
/// uses the Cholesky transformation; the others an L D Lᵀ of K − σ M at the slice's centre and
/// the M inner product, asking for a few more pairs than the slice holds (those just outside
/// converge with the edge ones), and keep those inside.
fn solve_slice(
    stiffness: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    options: &EigenOptions,
    slice: Slice,
) -> Result<RawSolution, EigenError> {
    let n = stiffness.nrows();
    if slice.lower <= options.shift {
        let shifted = linear_combination(1.0, stiffness, -options.shift, mass)?;
        let mut raw = lowest(shifted.as_ref(), mass, options, slice.count, &mut |_| EigenControl::Continue(()))?;
        raw.next_eigenvalue = None;
        let found = raw.eigenvalues.iter().filter(|l| **l < slice.upper).count();
        if found != slice.count {
            return Err(EigenError::SliceIncomplete {
                lower: slice.lower,
                upper: slice.upper,
                expected: slice.count,
                found,
            });
        }
        return Ok(raw);
    }
    let centre = 0.5 * (slice.lower + slice.upper);
    let shifted = linear_combination(1.0, stiffness, -centre, mass)?;
    let factor = SparseFactor::sequential(shifted.as_ref(), FactorKind::Ldlt)?;
    let transform = lanczos::Transform::MassInnerProduct { factor: &factor, mass };
    let extra = options.block_size.max(slice.count / 10).max(4);
    let wanted = (slice.count + extra).min(n);
    let krylov = lanczos::iterate(&transform, wanted, &settings(options), &mut |_| EigenControl::Continue(()))?;
    let mut inside: Vec<(f64, usize)> = krylov
        .theta
        .iter()
        .enumerate()
        .filter(|(_, theta)| theta.abs() > 0.0)
        .map(|(index, theta)| (centre + 1.0 / theta, index))
        .filter(|(lambda, _)| *lambda >= slice.lower && *lambda < slice.upper)
        .collect();
    if inside.len() != slice.count {
        return Err(EigenError::SliceIncomplete {
            lower: slice.lower,
            upper: slice.upper,
            expected: slice.count,
            found: inside.len(),
        });
    }
    inside.sort_by(|a, b| a.0.total_cmp(&b.0));
    let shapes = Mat::<f64>::from_fn(n, inside.len(), |row, column| krylov.vectors[(row, inside[column].1)]);
    Ok(RawSolution {
        eigenvalues: inside.iter().map(|(lambda, _)| *lambda).collect(),
        shapes,
        next_eigenvalue: None,
        method: MethodUsed::Lanczos,
        operator_applications: krylov.applications,
        subspace_dimension: krylov.capacity,
        restarts: krylov.restarts,
        slices: 1,
    })
}

/// Eigenpairs before the checks: eigenvalues ascending, shapes of any scale (M-normalised by
/// [`finish`]), plus the next
/// converged eigenvalue above the returned ones (if any), which brackets the Sturm shift.
pub(crate) struct RawSolution {
    pub eigenvalues: Vec<f64>,
    pub shapes: Mat<f64>,
    pub next_eigenvalue: Option<f64>,
    pub method: MethodUsed,
    pub operator_applications: usize,
    pub subspace_dimension: usize,
    pub restarts: usize,
    pub slices: usize,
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
            restarts: 0,
            slices: 0,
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
    let mut raw = raw;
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
    // The Sylvester count and the normalisation and checks are independent: on two or more
    // threads they run side by side (neither result depends on it).
    let check_inertia = !(raw.eigenvalues.is_empty() && cut.is_none());
    let ((max_relative_residual, max_orthonormality_error), count_below_shift) = rayon::join(
        || normalise_and_check(stiffness, mass, &raw.eigenvalues, &mut raw.shapes),
        || if check_inertia { count_below(stiffness, mass, sturm_shift) } else { Ok(0) },
    );
    let count_below_shift = count_below_shift?;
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
            restarts: raw.restarts,
            slices: raw.slices,
        },
    })
}

/// Columns of the mode shapes whose K and M products are formed at a time in
/// [`normalise_and_check`] (so that no n × modes products are held).
const CHECK_COLUMNS: usize = 16;

/// M-normalises the columns of `shapes` (φ / √(φᵀ M φ)) and returns the largest relative
/// residual of the normalised shapes ([`relative_residuals`], bit for bit) and the largest
/// |Φᵀ M Φ − I| entry. The products with K and M are formed [`CHECK_COLUMNS`] columns at a time
/// (no n × modes products are held): a first pass normalises, a second forms K Φ and M Φ of
/// the normalised shapes for the residuals and the lower triangle of Φᵀ M Φ.
fn normalise_and_check(
    stiffness: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    eigenvalues: &[f64],
    shapes: &mut Mat<f64>,
) -> (f64, f64) {
    let count = eigenvalues.len();
    let mut start = 0;
    while start < count {
        let width = CHECK_COLUMNS.min(count - start);
        let mut block = shapes.as_mut().subcols_mut(start, width);
        let m_phi = symmetric_product(mass, block.rb());
        for column in 0..width {
            let norm: f64 = block.rb().col(column).iter().zip(m_phi.col(column).iter()).map(|(x, y)| x * y).sum();
            if norm > 0.0 {
                let scale = 1.0 / norm.sqrt();
                for value in block.rb_mut().col_mut(column).iter_mut() {
                    *value *= scale;
                }
            }
        }
        start += width;
    }
    let mut max_relative_residual: f64 = 0.0;
    let mut max_orthonormality_error: f64 = 0.0;
    let mut start = 0;
    while start < count {
        let width = CHECK_COLUMNS.min(count - start);
        let block = shapes.as_ref().subcols(start, width);
        let k_phi = symmetric_product(stiffness, block);
        let m_phi = symmetric_product(mass, block);
        let residuals = residuals_of_products(k_phi.as_ref(), m_phi.as_ref(), &eigenvalues[start..start + width]);
        max_relative_residual = residuals.into_iter().fold(max_relative_residual, f64::max);
        // Rows start.. of columns start..start + width of Φᵀ M Φ (the lower triangle).
        let gram = transpose_product(shapes.as_ref().subcols(start, count - start), m_phi.as_ref());
        for column in 0..width {
            for row in column..count - start {
                let target = if row == column { 1.0 } else { 0.0 };
                max_orthonormality_error = max_orthonormality_error.max((gram[(row, column)] - target).abs());
            }
        }
        start += width;
    }
    (max_relative_residual, max_orthonormality_error)
}

/// Each mode's relative residual ‖K φ − λ M φ‖ / ‖K φ‖ (Euclidean norms over the equations;
/// ‖K φ − λ M φ‖ itself when K φ = 0), for `eigenvalues` λ (rad²/s²) and the columns φ of
/// `shapes`: the figures whose largest is [`EigenReport::max_relative_residual`].
pub fn relative_residuals(
    stiffness: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    eigenvalues: &[f64],
    shapes: MatRef<'_, f64>,
) -> Vec<f64> {
    let k_phi = symmetric_product(stiffness, shapes);
    let m_phi = symmetric_product(mass, shapes);
    residuals_of_products(k_phi.as_ref(), m_phi.as_ref(), eigenvalues)
}

/// [`relative_residuals`] from the products K Φ and M Φ.
fn residuals_of_products(k_phi: MatRef<'_, f64>, m_phi: MatRef<'_, f64>, eigenvalues: &[f64]) -> Vec<f64> {
    eigenvalues
        .iter()
        .enumerate()
        .map(|(mode, lambda)| {
            let mut residual = 0.0;
            let mut norm = 0.0;
            for i in 0..k_phi.nrows() {
                residual += (k_phi[(i, mode)] - lambda * m_phi[(i, mode)]).powi(2);
                norm += k_phi[(i, mode)].powi(2);
            }
            if norm > 0.0 { (residual / norm).sqrt() } else { residual.sqrt() }
        })
        .collect()
}
