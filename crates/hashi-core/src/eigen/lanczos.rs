//! Shift-invert block Lanczos with thick restart and locking, in bounded memory.
//!
//! Two spectral transformations of K φ = λ M φ at a shift σ, both with eigenvalues
//! θ = 1 / (λ − σ):
//!
//! - [`Transform::Cholesky`] (σ below the spectrum, A = K − σ M = Pᵀ L Lᵀ P positive definite):
//!   C = L⁻¹ P M Pᵀ L⁻ᵀ, symmetric in the standard inner product, vectors in permuted numbering;
//!   the wanted θ are the largest (the lowest λ).
//! - [`Transform::MassInnerProduct`] (σ inside the spectrum, A = L D Lᵀ indefinite, for spectrum
//!   slicing): C = A⁻¹ M, self-adjoint in the M inner product (ARPACK's mode 3), vectors in the
//!   original numbering; the wanted θ are the largest in magnitude (the λ nearest σ).
//!
//! Each step applies C to a block of b vectors (in parallel pieces of columns; for the
//! Cholesky transformation M is stored once as P M Pᵀ and the vectors stay in the factor's
//! numbering, and the triangular solves and the M product work on the piece held row by row,
//! one vector lane per column: [`crate::linalg::SparseFactor::lower_solve_rows`]),
//! orthogonalises the result against the whole basis twice (classical
//! Gram-Schmidt, CGS2, in fixed row chunks) and takes the next block from a two-pass modified
//! Gram-Schmidt QR; a column that vanishes is replaced by a random direction orthogonal to the
//! basis. The projected matrix T = Vᵀ C V (Vᵀ M C V) of the active part of the basis is kept
//! whole; its eigenpairs (θ, s) give Ritz pairs whose residual ‖C V s − θ V s‖ = ‖R s_last‖
//! (R the last QR factor, s_last the last block of s) is the convergence test,
//! ‖R s_last‖ ≤ tol |θ|.
//!
//! The basis holds at most `capacity` vectors (by default the wanted count plus as many again,
//! at least four blocks). When it is full, the solver restarts (K. Wu, H. Simon, SIAM J. Matrix
//! Anal. Appl. 22 (2000) 602–616, thick restart; G.W. Stewart, SIAM J. Matrix Anal. Appl. 23
//! (2001) 601–614, Krylov-Schur): converged wanted Ritz pairs are locked (kept as basis vectors
//! that later blocks are orthogonalised against but no longer in T: their coupling is below the
//! tolerance), the unconverged wanted ones and a few more are kept as the start of the new
//! basis with T = diag(θ) bordered by the coupling R s_last to the next block, and the
//! iteration goes on. It stops when every wanted pair has converged; there is no iteration cap
//! that returns fewer modes: it either converges or reports a failure ([`EigenError`]).
//!
//! Every kernel either cuts its work into pieces that do not depend on the thread count
//! (columns of the L D Lᵀ operator in pieces of [`PIECE_COLUMNS`], rows in chunks of
//! [`crate::linalg::ROW_CHUNK`], partial sums added in a fixed order, dense
//! eigen-decompositions and factorisations sequential) or gives each column a result that does
//! not depend on the other columns it is computed with (the Cholesky operator's row-major
//! kernels, cut into one piece per thread of at most [`ROW_PIECE_COLUMNS`]), so the
//! eigenvalues and vectors are bitwise the same on one thread and on many.
//!
//! References: G.H. Golub, C.F. Van Loan, *Matrix Computations*, 4th ed., §10.3.6 (block
//! Lanczos); R.G. Grimes, J.G. Lewis, H.D. Simon, SIAM J. Matrix Anal. Appl. 15 (1994) 228–272
//! (shifted block Lanczos for generalized symmetric problems).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::sparse::{SparseColMat, SparseColMatRef};
use faer::{Accum, Mat, MatMut, MatRef, Par, Spec};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::EigenError;
use crate::linalg::{
    LinalgError, ROW_CHUNK, SparseFactor, add_product, columns_from_rows, for_column_pieces, rows_of,
    sparse_product_into, sparse_product_rows, symmetric_product, transpose_product,
};

/// A column whose norm falls below this fraction of the operator's scale after
/// orthogonalisation is taken as linearly dependent.
const BREAKDOWN_RATIO: f64 = 1e-12;

/// θ below this fraction of the largest θ seen is a massless direction (λ = ∞).
pub const MASSLESS_THETA_RATIO: f64 = 1e-12;

/// Restarts in a row without one more converged wanted pair after which the solver reports
/// [`EigenError::NotConverged`] instead of going on (a guard against a loop that cannot end:
/// restarts that make progress go on without limit).
pub const STAGNATION_RESTARTS: usize = 50;

/// Columns per piece of an operator application of the L D Lᵀ transformation (fixed, so that
/// results do not depend on the thread count: faer's solves are not known to give a column
/// the same bits whatever the other columns; 4 keeps the supernodal solves BLAS-3 and gives
/// two pieces per block of 8).
pub const PIECE_COLUMNS: usize = 4;

/// Most columns per piece of the Cholesky transformation's kernels (row-major, one vector
/// lane per column). Their results do not depend on the piece width, so a block is cut into
/// as many pieces as there are threads, each at most this wide.
pub const ROW_PIECE_COLUMNS: usize = 8;

/// The spectral transformation of the generalized problem (see the module documentation).
pub(crate) enum Transform<'a> {
    /// σ below the spectrum, A = K − σ M factored by Cholesky.
    Cholesky {
        /// The factor of A.
        factor: &'a SparseFactor,
        /// P M Pᵀ: M in the factor's (permuted) numbering ([`permuted`]).
        permuted_mass: SparseColMatRef<'a, usize, f64>,
    },
    /// σ inside the spectrum, A = K − σ M factored L D Lᵀ.
    MassInnerProduct {
        /// The factor of A.
        factor: &'a SparseFactor,
        /// M (original numbering).
        mass: SparseColMatRef<'a, usize, f64>,
    },
}

/// P A Pᵀ for the factor's permutation (`forward[i]` = original index of permuted row i),
/// each column's entries sorted by row (duplicates, if A has any, are kept).
pub(crate) fn permuted(matrix: SparseColMatRef<'_, usize, f64>, forward: &[usize]) -> SparseColMat<usize, f64> {
    let n = forward.len();
    let mut inverse = vec![0; n];
    for (position, original) in forward.iter().enumerate() {
        inverse[*original] = position;
    }
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(matrix.compute_nnz());
    let mut values = Vec::with_capacity(matrix.compute_nnz());
    let mut column_entries: Vec<(usize, f64)> = Vec::new();
    col_ptr.push(0);
    for original_column in forward {
        column_entries.clear();
        column_entries.extend(
            matrix
                .row_idx_of_col(*original_column)
                .zip(matrix.val_of_col(*original_column))
                .map(|(row, value)| (inverse[row], *value)),
        );
        column_entries.sort_unstable_by_key(|(row, _)| *row);
        row_idx.extend(column_entries.iter().map(|(row, _)| *row));
        values.extend(column_entries.iter().map(|(_, value)| *value));
        col_ptr.push(row_idx.len());
    }
    let symbolic = faer::sparse::SymbolicSparseColMat::new_unsorted_checked(n, n, col_ptr, None, row_idx);
    SparseColMat::new(symbolic, values)
}

/// The Cholesky transformation on a piece of W columns, row by row: Y = L⁻¹ (P M Pᵀ) L⁻ᵀ X.
struct CholeskyRows<'a> {
    factor: &'a SparseFactor,
    permuted_mass: SparseColMatRef<'a, usize, f64>,
}

impl RowKernel for CholeskyRows<'_> {
    fn run<const W: usize>(&self, mut rows: Vec<[f64; W]>) -> Vec<[f64; W]> {
        self.factor.lower_transpose_solve_rows(&mut rows);
        let mut product = vec![[0.0; W]; rows.len()];
        sparse_product_rows(self.permuted_mass, &rows, &mut product);
        self.factor.lower_solve_rows(&mut product);
        product
    }
}

/// Y = L⁻ᵀ X row by row (the back-transformation of Ritz vectors).
pub(crate) struct TransposeSolveRows<'a>(pub &'a SparseFactor);

impl RowKernel for TransposeSolveRows<'_> {
    fn run<const W: usize>(&self, mut rows: Vec<[f64; W]>) -> Vec<[f64; W]> {
        self.0.lower_transpose_solve_rows(&mut rows);
        rows
    }
}

/// A kernel on W columns held row by row whose every column's result depends on that column
/// only (bit for bit).
pub(crate) trait RowKernel: Sync {
    fn run<const W: usize>(&self, rows: Vec<[f64; W]>) -> Vec<[f64; W]>;
}

/// X ← kernel(X) on pieces of at most [`ROW_PIECE_COLUMNS`] columns, as many pieces as there
/// are threads (in parallel). The piece widths depend on the thread count, the results do not
/// (see [`RowKernel`]).
pub(crate) fn apply_rows<K: RowKernel>(x: MatMut<'_, f64>, kernel: &K) {
    let threads = rayon::current_num_threads().max(1);
    let width = x.ncols().div_ceil(threads).clamp(1, ROW_PIECE_COLUMNS);
    for_column_pieces(x, width, |piece| run_rows(piece, kernel));
}

fn run_rows<K: RowKernel>(mut x: MatMut<'_, f64>, kernel: &K) {
    fn run<const W: usize, K: RowKernel>(x: MatMut<'_, f64>, kernel: &K) {
        let rows = kernel.run(rows_of::<W>(x.rb()));
        columns_from_rows(&rows, x);
    }
    match x.ncols() {
        0 => {}
        1 => run::<1, K>(x, kernel),
        2 => run::<2, K>(x, kernel),
        3 => run::<3, K>(x, kernel),
        4 => run::<4, K>(x, kernel),
        5 => run::<5, K>(x, kernel),
        6 => run::<6, K>(x, kernel),
        7 => run::<7, K>(x, kernel),
        8 => run::<8, K>(x, kernel),
        wide => {
            for start in (0..wide).step_by(8) {
                run_rows(x.rb_mut().subcols_mut(start, 8.min(wide - start)), kernel);
            }
        }
    }
}

impl Transform<'_> {
    fn dimension(&self) -> usize {
        match self {
            Transform::Cholesky { permuted_mass: mass, .. } | Transform::MassInnerProduct { mass, .. } => mass.nrows(),
        }
    }

    /// X ← C X.
    fn apply(&self, x: MatMut<'_, f64>) {
        match self {
            Transform::Cholesky { factor, permuted_mass } => {
                apply_rows(x, &CholeskyRows { factor, permuted_mass: *permuted_mass });
            }
            Transform::MassInnerProduct { factor, mass } => {
                for_column_pieces(x, PIECE_COLUMNS, |mut piece| {
                    let mut z = Mat::<f64>::zeros(piece.nrows(), piece.ncols());
                    sparse_product_into(z.as_mut(), *mass, piece.rb());
                    factor.solve_in_place_with(z.as_mut(), Par::Seq);
                    piece.copy_from(&z);
                });
            }
        }
    }

    /// B X for the inner product's matrix B (I or M).
    fn metric(&self, x: MatRef<'_, f64>) -> Mat<f64> {
        match self {
            Transform::Cholesky { .. } => x.to_owned(),
            Transform::MassInnerProduct { mass, .. } => symmetric_product(*mass, x),
        }
    }

    /// The ordering key of a Ritz value: larger is more wanted.
    fn key(&self, theta: f64) -> f64 {
        match self {
            Transform::Cholesky { .. } => theta,
            Transform::MassInnerProduct { .. } => theta.abs(),
        }
    }
}

/// Settings of one Lanczos run.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Settings {
    /// Block size b.
    pub block: usize,
    /// Convergence tolerance on ‖R s_last‖ / |θ|.
    pub tolerance: f64,
    /// Largest number of basis vectors (clamped to at least the wanted count plus two blocks,
    /// and to the order of the problem).
    pub capacity: Option<usize>,
    /// Seed of the random starting block.
    pub seed: u64,
}

/// The default basis capacity for `wanted` pairs with block size `block`: the wanted count plus
/// as many again, at least four blocks (ARPACK's default is 2 nev + 1).
pub(crate) fn default_capacity(wanted: usize, block: usize) -> usize {
    wanted + wanted.max(4 * block)
}

/// Converged Ritz pairs, most wanted first.
pub(crate) struct Krylov {
    /// θ, by decreasing key.
    pub theta: Vec<f64>,
    /// Ritz vectors in the transformation's numbering, one column per θ.
    pub vectors: Mat<f64>,
    /// Applications of C to one vector.
    pub applications: usize,
    /// Thick restarts done.
    pub restarts: usize,
    /// The basis capacity used.
    pub capacity: usize,
}

/// The `wanted` most wanted eigenpairs of C.
pub(crate) fn iterate(
    transform: &Transform<'_>,
    wanted: usize,
    settings: &Settings,
    observer: &mut super::EigenObserver<'_>,
) -> Result<Krylov, EigenError> {
    let n = transform.dimension();
    let block = settings.block.clamp(1, n.max(1));
    if wanted > n {
        return Err(EigenError::TooManyModes { requested: wanted, available: n });
    }
    let capacity = settings.capacity.unwrap_or_else(|| default_capacity(wanted, block)).max(wanted + 2 * block).min(n);
    let mut random = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut basis = Mat::<f64>::zeros(n, capacity);
    let mut start = Mat::<f64>::from_fn(n, block, |_, _| random.random_range(-1.0..1.0));
    if let Transform::MassInnerProduct { .. } = transform {
        // Into the range of C (no component along massless directions).
        transform.apply(start.as_mut());
    }
    let (first, _) = orthonormalise(transform, basis.as_ref().subcols(0, 0), start, 1.0, &mut random);
    basis.as_mut().subcols_mut(0, block).copy_from(&first);

    let mut state = State {
        locked_theta: Vec::new(),
        filled: block,
        current: 0,
        coupled: 0,
        projected: Mat::<f64>::zeros(capacity, capacity),
        scale: 0.0,
        applications: 0,
        restarts: 0,
    };
    let mut blocks_since_check = 0;
    let mut best_progress = 0;
    let mut restarts_without_progress = 0;
    let check_interval = (wanted / (5 * block)).max(1);
    loop {
        let locked = state.locked_theta.len();
        let current = state.current;
        let filled = state.filled;
        let mut w = basis.as_ref().subcols(current, block).to_owned();
        transform.apply(w.as_mut());
        state.applications += block;
        let coefficients =
            project_out(transform, basis.as_ref().subcols(0, filled), w.as_mut(), filled - state.coupled);
        // Coefficients against locked vectors are below the tolerance and are not kept in T.
        for row in locked..filled {
            for k in 0..block {
                let value = coefficients[(row, k)];
                state.projected[(row - locked, current - locked + k)] = value;
                state.projected[(current - locked + k, row - locked)] = value;
            }
        }
        for k in 0..block {
            let diagonal = state.projected[(current - locked + k, current - locked + k)];
            state.scale = state.scale.max(transform.key(diagonal));
        }
        let (next, r) = orthonormalise(transform, basis.as_ref().subcols(0, filled), w, state.scale, &mut random);
        let full = filled + block > capacity;
        blocks_since_check += 1;
        let active = filled - locked;
        let needed = wanted - locked;
        if full || (active >= needed && blocks_since_check >= check_interval) {
            blocks_since_check = 0;
            let pairs = ritz_pairs(
                transform,
                state.projected.as_ref().submatrix(0, 0, active, active),
                r.as_ref(),
                current - locked,
            )?;
            // A θ at round-off level is a massless direction (λ = ∞): it counts as converged
            // so that the caller can report that the model has fewer modes with mass.
            let massless = MASSLESS_THETA_RATIO * state.scale;
            let converged: Vec<bool> = (0..active)
                .map(|i| {
                    let theta = pairs.theta[i].abs();
                    pairs.residuals[i] <= settings.tolerance * theta
                        || (theta <= massless && pairs.residuals[i] <= settings.tolerance * state.scale)
                })
                .collect();
            let converged_now = locked + converged[..needed.min(active)].iter().filter(|c| **c).count();
            let progress = super::EigenProgress {
                converged: converged_now,
                wanted,
                restarts: state.restarts,
                operator_applications: state.applications,
            };
            if observer(&progress).is_break() {
                return Err(EigenError::Cancelled { converged: converged_now, wanted });
            }
            if active >= needed && converged[..needed].iter().all(|c| *c) {
                let selection: Vec<usize> = (0..needed).collect();
                return Ok(assemble(transform, basis, state, pairs, &selection, capacity));
            }
            if full {
                let converged_wanted = converged[..needed].iter().filter(|c| **c).count();
                if locked + converged_wanted > best_progress {
                    best_progress = locked + converged_wanted;
                    restarts_without_progress = 0;
                } else {
                    restarts_without_progress += 1;
                    if restarts_without_progress > STAGNATION_RESTARTS {
                        return Err(EigenError::NotConverged {
                            requested: wanted,
                            converged: best_progress,
                            subspace: capacity,
                            restarts: state.restarts,
                        });
                    }
                }
                restart(&mut basis, &mut state, &pairs, &converged, next, r.as_ref(), wanted, block, capacity);
                continue;
            }
        }
        // Extend by the next block.
        basis.as_mut().subcols_mut(filled, block).copy_from(&next);
        for row in 0..block {
            for k in 0..block {
                let value = r[(row, k)];
                state.projected[(filled - locked + row, current - locked + k)] = value;
                state.projected[(current - locked + k, filled - locked + row)] = value;
            }
        }
        state.coupled = current;
        state.current = filled;
        state.filled = filled + block;
    }
}

/// The iteration's state besides the basis.
struct State {
    /// θ of the locked vectors (basis columns 0..locked).
    locked_theta: Vec<f64>,
    /// Basis columns in use.
    filled: usize,
    /// First column of the block that is applied next.
    current: usize,
    /// First column that the recurrence couples to C times the current block (in exact
    /// arithmetic C V_j lies in the span of columns `coupled..` and the next block): the
    /// previous block, or right after a restart the first kept Ritz vector (the arrowhead).
    coupled: usize,
    /// T of the active columns (locked..filled), indexed from `locked`.
    projected: Mat<f64>,
    /// Largest key seen on T's diagonal (the scale for breakdown).
    scale: f64,
    applications: usize,
    restarts: usize,
}

/// Thick restart: lock the converged wanted pairs, keep the unconverged wanted ones and a few
/// more, bordered by the next block.
#[allow(clippy::too_many_arguments)]
fn restart(
    basis: &mut Mat<f64>,
    state: &mut State,
    pairs: &RitzPairs,
    converged: &[bool],
    next: Mat<f64>,
    r: MatRef<'_, f64>,
    wanted: usize,
    block: usize,
    capacity: usize,
) {
    let locked = state.locked_theta.len();
    let active = state.filled - locked;
    let needed = wanted - locked;
    let to_lock: Vec<usize> = (0..needed).filter(|i| converged[*i]).collect();
    let unconverged: Vec<usize> = (0..needed).filter(|i| !converged[*i]).collect();
    let new_locked = locked + to_lock.len();
    // Room after locking for kept vectors and new blocks: a third of what the unconverged
    // wanted ones leave goes to extra kept Ritz vectors, the rest to new blocks.
    let free = capacity - new_locked - block;
    let extras = (free.saturating_sub(unconverged.len()) / 3).min(active - needed);
    let kept: Vec<usize> = unconverged.iter().copied().chain(needed..needed + extras).collect();
    let selection: Vec<usize> = to_lock.iter().chain(&kept).copied().collect();
    let s = Mat::<f64>::from_fn(active, selection.len(), |row, column| pairs.vectors[(row, selection[column])]);
    rotate_in_place(basis.as_mut().subcols_mut(locked, active), s.as_ref());
    state.locked_theta.extend(to_lock.iter().map(|i| pairs.theta[*i]));
    let keep = kept.len();
    let current = new_locked + keep;
    basis.as_mut().subcols_mut(current, block).copy_from(&next);
    state.projected.fill(0.0);
    for (j, index) in kept.iter().enumerate() {
        state.projected[(j, j)] = pairs.theta[*index];
        // Coupling of the kept Ritz vector to the next block: R s_last.
        for row in 0..block {
            let mut value = 0.0;
            for k in 0..block {
                value += r[(row, k)] * pairs.vectors[(pairs.last_block + k, *index)];
            }
            state.projected[(keep + row, j)] = value;
            state.projected[(j, keep + row)] = value;
        }
    }
    state.coupled = new_locked;
    state.current = current;
    state.filled = current + block;
    state.restarts += 1;
}

/// V[:, ..k] ← V S for V (n × m) and S (m × k, k ≤ m), row chunk by row chunk (each chunk's
/// product formed in a small buffer before it overwrites the chunk), so that no n × k copy is
/// made. Every row's result depends on that row only (bitwise the same for any thread count).
fn rotate_in_place(basis: MatMut<'_, f64>, s: MatRef<'_, f64>) {
    use rayon::prelude::*;
    let k = s.ncols();
    let mut chunks: Vec<MatMut<'_, f64>> = Vec::new();
    let mut rest = basis;
    while rest.nrows() > ROW_CHUNK {
        let (head, tail) = rest.split_at_row_mut(ROW_CHUNK);
        chunks.push(head);
        rest = tail;
    }
    chunks.push(rest);
    chunks.into_par_iter().for_each(|chunk| {
        let mut product = Mat::<f64>::zeros(chunk.nrows(), k);
        faer::linalg::matmul::matmul(product.as_mut(), Accum::Add, chunk.rb(), s, 1.0, Par::Seq);
        let mut chunk = chunk;
        chunk.rb_mut().subcols_mut(0, k).copy_from(&product);
    });
}

/// The converged pairs: the locked ones and the selected active Ritz pairs, most wanted first.
/// Consumes the basis, the state and the Ritz pairs: the Ritz vectors are formed in the basis's
/// columns (no second n × k array) and sorted there; T and the Ritz pairs are freed before the
/// basis is cut down to them (a copy of the kept columns, so that the basis's memory is
/// returned), which keeps the peak to the basis plus the kept columns.
fn assemble(
    transform: &Transform<'_>,
    mut basis: Mat<f64>,
    state: State,
    pairs: RitzPairs,
    selection: &[usize],
    capacity: usize,
) -> Krylov {
    let locked = state.locked_theta.len();
    let active = state.filled - locked;
    let s = Mat::<f64>::from_fn(active, selection.len(), |row, column| pairs.vectors[(row, selection[column])]);
    rotate_in_place(basis.as_mut().subcols_mut(locked, active), s.as_ref());
    drop(s);
    let count = locked + selection.len();
    let State { locked_theta, projected, applications, restarts, .. } = state;
    drop(projected);
    let mut theta: Vec<f64> = locked_theta;
    theta.extend(selection.iter().map(|i| pairs.theta[*i]));
    drop(pairs);
    // Most wanted first (locked values are not ordered against the active ones). Ties keep
    // their order (stable sort), so the result is deterministic.
    let mut order: Vec<usize> = (0..theta.len()).collect();
    order.sort_by(|a, b| transform.key(theta[*b]).total_cmp(&transform.key(theta[*a])));
    permute_columns(basis.as_mut().subcols_mut(0, count), &order);
    // Keep only the Ritz vectors: a fresh allocation, so that the basis's memory is returned.
    let vectors = basis.as_ref().subcols(0, count).to_owned();
    drop(basis);
    Krylov { theta: order.iter().map(|i| theta[*i]).collect(), vectors, applications, restarts, capacity }
}

/// X[:, j] ← X[:, order[j]] for every j (`order` a permutation), in place, cycle by cycle with
/// one column of scratch.
fn permute_columns(mut x: MatMut<'_, f64>, order: &[usize]) {
    let mut done = vec![false; order.len()];
    let mut scratch = Mat::<f64>::zeros(x.nrows(), 1);
    for start in 0..order.len() {
        if done[start] {
            continue;
        }
        scratch.as_mut().col_mut(0).copy_from(x.rb().col(start));
        let mut target = start;
        loop {
            done[target] = true;
            let source = order[target];
            if source == start {
                x.rb_mut().col_mut(target).copy_from(scratch.as_ref().col(0));
                break;
            }
            copy_column(x.rb_mut(), source, target);
            target = source;
        }
    }
}

/// X[:, to] ← X[:, from] (from ≠ to).
fn copy_column(x: MatMut<'_, f64>, from: usize, to: usize) {
    if from < to {
        let (left, mut right) = x.split_at_col_mut(to);
        right.rb_mut().col_mut(0).copy_from(left.rb().col(from));
    } else {
        let (mut left, right) = x.split_at_col_mut(from);
        left.rb_mut().col_mut(to).copy_from(right.rb().col(0));
    }
}

/// W ← W − V (Vᵀ B W) for the basis V, returning Vᵀ B W. The last `local` columns of V (those
/// the recurrence couples to W = C V_j: the previous and the current block, or right after a
/// restart the kept Ritz vectors and the current block; they hold almost all of W) are removed
/// first; then one global classical Gram-Schmidt pass, repeated only if it shrank some column
/// below 1/√2 of its norm (the "twice is enough" criterion: Giraud, Langou, Rozložník, Comput.
/// Math. Appl. 50 (2005)). (With only the current block removed first, the previous block's
/// O(1) coupling made every global pass shrink W and run twice.)
fn project_out(transform: &Transform<'_>, basis: MatRef<'_, f64>, mut w: MatMut<'_, f64>, local: usize) -> Mat<f64> {
    let m = basis.ncols();
    let mut total = Mat::<f64>::zeros(m, w.ncols());
    if m == 0 {
        return total;
    }
    let local = local.min(m);
    if local > 0 {
        let recent = basis.subcols(m - local, local);
        let metric_w = transform.metric(w.rb());
        let coefficients = transpose_product(recent, metric_w.as_ref());
        add_product(w.rb_mut(), recent, coefficients.as_ref(), -1.0);
        total.as_mut().subrows_mut(m - local, local).copy_from(&coefficients);
    }
    let mut metric_w = transform.metric(w.rb());
    for _ in 0..2 {
        let before = column_norms(w.rb(), metric_w.as_ref());
        let coefficients = transpose_product(basis, metric_w.as_ref());
        add_product(w.rb_mut(), basis, coefficients.as_ref(), -1.0);
        total += &coefficients;
        metric_w = transform.metric(w.rb());
        let after = column_norms(w.rb(), metric_w.as_ref());
        let shrank = after.iter().zip(&before).any(|(a, b)| *a < std::f64::consts::FRAC_1_SQRT_2 * b);
        if !shrank {
            break;
        }
    }
    total
}

/// √(wᵀ B w) per column, from W and B W.
fn column_norms(w: MatRef<'_, f64>, metric_w: MatRef<'_, f64>) -> Vec<f64> {
    (0..w.ncols())
        .map(|column| (0..w.nrows()).map(|i| w[(i, column)] * metric_w[(i, column)]).sum::<f64>().max(0.0).sqrt())
        .collect()
}

/// B-orthonormal QR of `w` (already B-orthogonal to `basis`), column by column with two
/// classical Gram-Schmidt passes against the columns before (matrix-vector products; CGS2 is
/// as stable as two-pass MGS); dependent columns are replaced by random directions orthogonal
/// to `basis` and to the new columns, with a zero column in R.
fn orthonormalise(
    transform: &Transform<'_>,
    basis: MatRef<'_, f64>,
    mut w: Mat<f64>,
    scale: f64,
    random: &mut ChaCha8Rng,
) -> (Mat<f64>, Mat<f64>) {
    let b = w.ncols();
    let n = w.nrows();
    // B W, kept up to date with W (None: B = I, B W is W itself).
    let mut metric_w = match transform {
        Transform::Cholesky { .. } => None,
        Transform::MassInnerProduct { .. } => Some(transform.metric(w.as_ref())),
    };
    let mut r = Mat::<f64>::zeros(b, b);
    let mut coefficients = Mat::<f64>::zeros(b, 1);
    for column in 0..b {
        for _ in 0..2 {
            if column == 0 {
                break;
            }
            let mut coefficients = coefficients.as_mut().subrows_mut(0, column);
            remove_previous(w.as_mut(), metric_w.as_mut().map(|m| m.as_mut()), column, coefficients.rb_mut());
            for previous in 0..column {
                r[(previous, column)] += coefficients[(previous, 0)];
            }
        }
        let norm = column_dot(w.as_ref(), metric_w.as_ref().map(|m| m.as_ref()), column).max(0.0).sqrt();
        if norm > BREAKDOWN_RATIO * scale {
            r[(column, column)] = norm;
            scale_column(w.as_mut(), column, 1.0 / norm);
            if let Some(metric_w) = metric_w.as_mut() {
                scale_column(metric_w.as_mut(), column, 1.0 / norm);
            }
        } else {
            for previous in 0..column {
                r[(previous, column)] = 0.0;
            }
            let mut fresh = Mat::<f64>::from_fn(n, 1, |_, _| random.random_range(-1.0..1.0));
            if let Transform::MassInnerProduct { .. } = transform {
                transform.apply(fresh.as_mut());
            }
            project_out(transform, basis, fresh.as_mut(), 0);
            w.as_mut().subcols_mut(column, 1).copy_from(&fresh);
            for _ in 0..2 {
                if column == 0 {
                    break;
                }
                // Against the new columns only (fresh is not yet in B W).
                let previous_metric = metric_w.as_ref().map(|m| m.as_ref());
                let (done, rest) = w.as_mut().split_at_col_mut(column);
                let mut target = rest.subcols_mut(0, 1);
                let metric_done = previous_metric.map_or(done.rb(), |m| m.subcols(0, column));
                let mut c = Mat::<f64>::zeros(column, 1);
                faer::linalg::matmul::matmul(
                    c.as_mut(),
                    Accum::Replace,
                    metric_done.transpose(),
                    target.rb(),
                    1.0,
                    Par::Seq,
                );
                faer::linalg::matmul::matmul(target.rb_mut(), Accum::Add, done.rb(), c.as_ref(), -1.0, Par::Seq);
            }
            let metric_fresh = transform.metric(w.as_ref().subcols(column, 1));
            let fresh_norm = column_norms(w.as_ref().subcols(column, 1), metric_fresh.as_ref())[0];
            scale_column(w.as_mut(), column, 1.0 / fresh_norm);
            if let Some(metric_w) = metric_w.as_mut() {
                metric_w.as_mut().subcols_mut(column, 1).copy_from(&metric_fresh);
                scale_column(metric_w.as_mut(), column, 1.0 / fresh_norm);
            }
        }
    }
    (w, r)
}

/// One classical Gram-Schmidt pass of column `column` of W against the columns before it:
/// c = (B W)[:, ..column]ᵀ w, w ← w − W[:, ..column] c (and B w likewise), c returned in
/// `coefficients`.
fn remove_previous(
    mut w: MatMut<'_, f64>,
    metric_w: Option<MatMut<'_, f64>>,
    column: usize,
    mut coefficients: MatMut<'_, f64>,
) {
    use faer::linalg::matmul::matmul;
    let (done, rest) = w.rb_mut().split_at_col_mut(column);
    let mut target = rest.subcols_mut(0, 1);
    match metric_w {
        None => {
            matmul(coefficients.rb_mut(), Accum::Replace, done.rb().transpose(), target.rb(), 1.0, Par::Seq);
            matmul(target.rb_mut(), Accum::Add, done.rb(), coefficients.rb(), -1.0, Par::Seq);
        }
        Some(mut metric_w) => {
            let (metric_done, metric_rest) = metric_w.rb_mut().split_at_col_mut(column);
            matmul(coefficients.rb_mut(), Accum::Replace, metric_done.rb().transpose(), target.rb(), 1.0, Par::Seq);
            matmul(target.rb_mut(), Accum::Add, done.rb(), coefficients.rb(), -1.0, Par::Seq);
            matmul(metric_rest.subcols_mut(0, 1), Accum::Add, metric_done.rb(), coefficients.rb(), -1.0, Par::Seq);
        }
    }
}

/// wᵀ B w for column `column` of W (B W given, or None for B = I).
fn column_dot(w: MatRef<'_, f64>, metric_w: Option<MatRef<'_, f64>>, column: usize) -> f64 {
    let x = w.col(column);
    let y = metric_w.map_or(x, |m| m.col(column));
    let mut value = Mat::<f64>::zeros(1, 1);
    faer::linalg::matmul::matmul(value.as_mut(), Accum::Replace, x.transpose().as_mat(), y.as_mat(), 1.0, Par::Seq);
    value[(0, 0)]
}

/// Column `column` of X ← factor × it.
fn scale_column(mut x: MatMut<'_, f64>, column: usize, factor: f64) {
    for value in x.rb_mut().col_mut(column).iter_mut() {
        *value *= factor;
    }
}

/// Ritz values (by decreasing key) and vectors of the projected matrix, with residual norms.
struct RitzPairs {
    theta: Vec<f64>,
    vectors: Mat<f64>,
    residuals: Vec<f64>,
    /// Row of T where the last block starts.
    last_block: usize,
}

fn ritz_pairs(
    transform: &Transform<'_>,
    projected: MatRef<'_, f64>,
    last_r: MatRef<'_, f64>,
    last_block: usize,
) -> Result<RitzPairs, EigenError> {
    let m = projected.nrows();
    let (values, mut vectors) = symmetric_eigen_sequential(projected)?;
    let mut order: Vec<usize> = (0..m).rev().collect();
    order.sort_by(|a, b| transform.key(values[*b]).total_cmp(&transform.key(values[*a])));
    let theta: Vec<f64> = order.iter().map(|i| values[*i]).collect();
    // Most wanted first, in place (no second m × m array).
    permute_columns(vectors.as_mut(), &order);
    let b = last_r.ncols();
    let residuals = (0..m)
        .map(|column| {
            let mut sum = 0.0;
            for row in 0..last_r.nrows() {
                let mut value = 0.0;
                for k in 0..b {
                    value += last_r[(row, k)] * vectors[(last_block + k, column)];
                }
                sum += value * value;
            }
            sum.sqrt()
        })
        .collect();
    Ok(RitzPairs { theta, vectors, residuals, last_block })
}

/// Eigenvalues (ascending) and vectors of a dense symmetric matrix (lower triangle read), with
/// sequential kernels (bitwise the same for any thread count).
pub(crate) fn symmetric_eigen_sequential(matrix: MatRef<'_, f64>) -> Result<(Vec<f64>, Mat<f64>), EigenError> {
    use faer::linalg::evd::{ComputeEigenvectors, SelfAdjointEvdParams, self_adjoint_evd, self_adjoint_evd_scratch};
    let m = matrix.nrows();
    let mut values = faer::diag::Diag::<f64>::zeros(m);
    let mut vectors = Mat::<f64>::zeros(m, m);
    let params = Spec::<SelfAdjointEvdParams, f64>::default();
    let mut buffer = MemBuffer::try_new(self_adjoint_evd_scratch::<f64>(m, ComputeEigenvectors::Yes, Par::Seq, params))
        .map_err(|_| LinalgError::DenseEigen)?;
    self_adjoint_evd(matrix, values.as_mut(), Some(vectors.as_mut()), Par::Seq, MemStack::new(&mut buffer), params)
        .map_err(|_| LinalgError::DenseEigen)?;
    Ok(((0..m).map(|i| values[i]).collect(), vectors))
}
