//! Shift-invert block Lanczos with full block reorthogonalisation.
//!
//! Operator: C = L⁻¹ P M Pᵀ L⁻ᵀ with P A Pᵀ = L Lᵀ, A = K − σ M (faer supernodal Cholesky,
//! AMD ordering), symmetric in the standard inner product, eigenvalues θ = 1 / (λ − σ).
//! Each step applies C to a block of b vectors (BLAS-3 triangular solves), orthogonalises the
//! result against the whole basis twice (classical Gram-Schmidt, CGS2, through faer's matmul),
//! and takes the next block from a modified Gram-Schmidt QR; a column that vanishes (an
//! invariant subspace was found) is replaced by a random direction orthogonal to the basis.
//! The projected matrix T = Vᵀ C V is kept whole; its eigenpairs (θ, s) give Ritz pairs whose
//! residual ‖C V s − θ V s‖ = ‖R s_last‖ (R the last QR factor, s_last the last block of s)
//! is the convergence test. The subspace grows without restart up to a cap
//! (max(3 (N + 1), N + 1 + 40 b), at most the model's order); see ARCHITECTURE.md.
//!
//! Reference: G.H. Golub, C.F. Van Loan, *Matrix Computations*, 4th ed., §10.3.6 (block Lanczos);
//! R.G. Grimes, J.G. Lewis, H.D. Simon, SIAM J. Matrix Anal. Appl. 15 (1994) 228–272 (shifted
//! block Lanczos for generalized symmetric problems).

use faer::linalg::matmul::matmul;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::sparse::SparseColMatRef;
use faer::{Accum, Mat, MatMut, MatRef, Side};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{EigenError, EigenOptions, MethodUsed, RawSolution, mass_normalise};
use crate::linalg::{LinalgError, SparseFactor, for_column_slices};

/// A column whose norm falls below this fraction of the operator's scale after
/// orthogonalisation is taken as linearly dependent.
const BREAKDOWN_RATIO: f64 = 1e-12;

struct Operator<'a> {
    factor: SparseFactor,
    mass: SparseColMatRef<'a, usize, f64>,
    applications: usize,
}

impl Operator<'_> {
    /// W = L⁻¹ P M Pᵀ L⁻ᵀ X, all in permuted numbering, in column slices per thread.
    fn apply(&mut self, x: MatRef<'_, f64>) -> Mat<f64> {
        let mut w = x.to_owned();
        let (factor, mass) = (&self.factor, self.mass);
        for_column_slices(w.as_mut(), |piece| apply_sequential(factor, mass, piece));
        self.applications += x.ncols();
        w
    }
}

/// The operator on a few columns, in place, with sequential kernels.
fn apply_sequential(factor: &SparseFactor, mass: SparseColMatRef<'_, usize, f64>, mut x: MatMut<'_, f64>) {
    let n = x.nrows();
    let forward = factor.forward_permutation();
    factor.lower_transpose_solve_permuted(x.rb_mut());
    let mut original = Mat::<f64>::zeros(n, x.ncols());
    for (position, row) in forward.iter().enumerate() {
        for k in 0..x.ncols() {
            original[(*row, k)] = x[(position, k)];
        }
    }
    let mut z = Mat::<f64>::zeros(n, x.ncols());
    faer::sparse::linalg::matmul::sparse_dense_matmul(
        z.as_mut(),
        Accum::Replace,
        mass,
        original.as_ref(),
        1.0,
        faer::Par::Seq,
    );
    for (position, row) in forward.iter().enumerate() {
        for k in 0..x.ncols() {
            x[(position, k)] = z[(*row, k)];
        }
    }
    factor.lower_solve_permuted(x);
}

/// W ← W − V (Vᵀ W) for the basis V, returning Vᵀ W. The last `local` columns of V (the
/// current and previous blocks, which hold almost all of W) are removed first; then one global
/// classical Gram-Schmidt pass, repeated only if it shrank some column below 1/√2 of its norm
/// (the "twice is enough" criterion: Giraud, Langou, Rozložník, Comput. Math. Appl. 50 (2005)).
fn project_out(basis: MatRef<'_, f64>, mut w: MatMut<'_, f64>, local: usize) -> Mat<f64> {
    let par = faer::get_global_parallelism();
    let m = basis.ncols();
    let mut total = Mat::<f64>::zeros(m, w.ncols());
    if m == 0 {
        return total;
    }
    let local = local.min(m);
    let recent = basis.subcols(m - local, local);
    let mut coefficients = Mat::<f64>::zeros(local, w.ncols());
    matmul(coefficients.as_mut(), Accum::Replace, recent.transpose(), w.rb(), 1.0, par);
    matmul(w.rb_mut(), Accum::Add, recent, coefficients.as_ref(), -1.0, par);
    total.as_mut().subrows_mut(m - local, local).copy_from(&coefficients);
    for _ in 0..2 {
        let before: Vec<f64> = (0..w.ncols()).map(|column| column_norm(w.rb(), column)).collect();
        let mut coefficients = Mat::<f64>::zeros(m, w.ncols());
        matmul(coefficients.as_mut(), Accum::Replace, basis.transpose(), w.rb(), 1.0, par);
        matmul(w.rb_mut(), Accum::Add, basis, coefficients.as_ref(), -1.0, par);
        total += &coefficients;
        let shrank =
            (0..w.ncols()).any(|column| column_norm(w.rb(), column) < std::f64::consts::FRAC_1_SQRT_2 * before[column]);
        if !shrank {
            break;
        }
    }
    total
}

fn column_norm(matrix: MatRef<'_, f64>, column: usize) -> f64 {
    (0..matrix.nrows()).map(|i| matrix[(i, column)].powi(2)).sum::<f64>().sqrt()
}

/// QR of `w` (already orthogonal to `basis`) by two-pass modified Gram-Schmidt; dependent
/// columns are replaced by random directions orthogonal to `basis` and to the new columns, with
/// a zero column in R.
fn orthonormalise(
    basis: MatRef<'_, f64>,
    mut w: Mat<f64>,
    scale: f64,
    random: &mut ChaCha8Rng,
) -> (Mat<f64>, Mat<f64>) {
    let b = w.ncols();
    let n = w.nrows();
    let mut r = Mat::<f64>::zeros(b, b);
    for column in 0..b {
        for _ in 0..2 {
            for previous in 0..column {
                let coefficient: f64 = (0..n).map(|i| w[(i, previous)] * w[(i, column)]).sum();
                for i in 0..n {
                    let value = w[(i, previous)];
                    w[(i, column)] -= coefficient * value;
                }
                r[(previous, column)] += coefficient;
            }
        }
        let norm = column_norm(w.as_ref(), column);
        if norm > BREAKDOWN_RATIO * scale {
            r[(column, column)] = norm;
            for i in 0..n {
                w[(i, column)] /= norm;
            }
        } else {
            for previous in 0..column {
                r[(previous, column)] = 0.0;
            }
            let mut fresh = Mat::<f64>::from_fn(n, 1, |_, _| random.random_range(-1.0..1.0));
            project_out(basis, fresh.as_mut(), 0);
            for _ in 0..2 {
                for previous in 0..column {
                    let coefficient: f64 = (0..n).map(|i| w[(i, previous)] * fresh[(i, 0)]).sum();
                    for i in 0..n {
                        fresh[(i, 0)] -= coefficient * w[(i, previous)];
                    }
                }
            }
            let fresh_norm = column_norm(fresh.as_ref(), 0);
            for i in 0..n {
                w[(i, column)] = fresh[(i, 0)] / fresh_norm;
            }
        }
    }
    (w, r)
}

/// Ritz values (descending θ) and vectors of the projected matrix, with residual norms.
struct RitzPairs {
    theta: Vec<f64>,
    vectors: Mat<f64>,
    residuals: Vec<f64>,
}

fn ritz_pairs(
    projected: MatRef<'_, f64>,
    last_r: MatRef<'_, f64>,
    block_start: usize,
) -> Result<RitzPairs, EigenError> {
    let m = projected.nrows();
    let decomposition = projected.self_adjoint_eigen(Side::Lower).map_err(|_| LinalgError::DenseEigen)?;
    let values = decomposition.S().column_vector();
    let vectors_ascending = decomposition.U();
    let theta: Vec<f64> = (0..m).rev().map(|i| values[i]).collect();
    let vectors = Mat::<f64>::from_fn(m, m, |row, column| vectors_ascending[(row, m - 1 - column)]);
    let b = last_r.ncols();
    let residuals = (0..m)
        .map(|column| {
            let mut sum = 0.0;
            for row in 0..last_r.nrows() {
                let mut value = 0.0;
                for k in 0..b {
                    value += last_r[(row, k)] * vectors[(block_start + k, column)];
                }
                sum += value * value;
            }
            sum.sqrt()
        })
        .collect();
    Ok(RitzPairs { theta, vectors, residuals })
}

/// The lowest `count` eigenpairs of (K, M) with `shifted` = K − σ M.
pub(crate) fn solve(
    shifted: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    options: &EigenOptions,
    count: usize,
) -> Result<RawSolution, EigenError> {
    let n = shifted.nrows();
    let shift = options.shift;
    let factor = SparseFactor::cholesky(shifted).map_err(|error| match error {
        LinalgError::NonPositivePivot { index } => EigenError::ShiftNotBelowSpectrum { shift, equation: index },
        other => EigenError::Linalg(other),
    })?;
    let mut operator = Operator { factor, mass, applications: 0 };
    let wanted = (count + 1).min(n);
    let block = options.block_size.min(n).max(1);
    let cap = (3 * wanted).max(wanted + 40 * block).min(n);
    if count > n {
        return Err(EigenError::TooManyModes { requested: count, available: n });
    }
    let mut random = ChaCha8Rng::seed_from_u64(options.seed);

    let mut basis = Mat::<f64>::zeros(n, cap);
    let mut projected = Mat::<f64>::zeros(cap, cap);
    let start_block = Mat::<f64>::from_fn(n, block, |_, _| random.random_range(-1.0..1.0));
    let (first, _) = orthonormalise(basis.as_ref().subcols(0, 0), start_block, 1.0, &mut random);
    basis.as_mut().subcols_mut(0, block).copy_from(&first);
    let mut filled = block;
    let mut scale: f64 = 0.0;
    let mut blocks_since_check = 0;
    let check_interval = (wanted / (5 * block)).max(1);

    loop {
        let block_start = filled - block;
        let mut w = operator.apply(basis.as_ref().subcols(block_start, block));
        let coefficients = project_out(basis.as_ref().subcols(0, filled), w.as_mut(), 2 * block);
        for row in 0..filled {
            for k in 0..block {
                let value = coefficients[(row, k)];
                projected[(row, block_start + k)] = value;
                projected[(block_start + k, row)] = value;
            }
        }
        for k in 0..block {
            scale = scale.max(projected[(block_start + k, block_start + k)].abs());
        }
        let room = cap - filled;
        let (next, r) = orthonormalise(basis.as_ref().subcols(0, filled), w, scale, &mut random);
        let last_block = room < block;
        blocks_since_check += 1;
        if filled >= wanted && (blocks_since_check >= check_interval || last_block) {
            blocks_since_check = 0;
            let pairs = ritz_pairs(projected.as_ref().submatrix(0, 0, filled, filled), r.as_ref(), block_start)?;
            let converged: Vec<bool> = (0..wanted.min(filled))
                .map(|i| pairs.residuals[i] <= options.tolerance * pairs.theta[i].abs())
                .collect();
            let all_wanted = converged.len() == wanted && converged.iter().all(|c| *c);
            let all_requested = converged.len() >= count && converged[..count].iter().all(|c| *c);
            if all_wanted || (last_block && all_requested) {
                let next_eigenvalue =
                    if wanted > count && converged[count] { Some(shift + 1.0 / pairs.theta[count]) } else { None };
                return Ok(finish(
                    &operator,
                    basis.as_ref().subcols(0, filled),
                    &pairs,
                    count,
                    shift,
                    next_eigenvalue,
                    mass,
                ));
            }
            if last_block {
                return Err(EigenError::NotConverged {
                    requested: count,
                    converged: converged.iter().take(count).filter(|c| **c).count(),
                    subspace: filled,
                });
            }
        } else if last_block {
            return Err(EigenError::NotConverged { requested: count, converged: 0, subspace: filled });
        }
        for row in 0..block {
            for k in 0..block {
                projected[(filled + row, block_start + k)] = r[(row, k)];
                projected[(block_start + k, filled + row)] = r[(row, k)];
            }
        }
        basis.as_mut().subcols_mut(filled, block).copy_from(&next);
        filled += block;
    }
}

fn finish(
    operator: &Operator<'_>,
    basis: MatRef<'_, f64>,
    pairs: &RitzPairs,
    count: usize,
    shift: f64,
    next_eigenvalue: Option<f64>,
    mass: SparseColMatRef<'_, usize, f64>,
) -> RawSolution {
    let n = basis.nrows();
    let m = basis.ncols();
    let selected = pairs.vectors.as_ref().submatrix(0, 0, m, count);
    let mut ritz = Mat::<f64>::zeros(n, count);
    matmul(ritz.as_mut(), Accum::Replace, basis, selected, 1.0, faer::get_global_parallelism());
    for_column_slices(ritz.as_mut(), |piece| operator.factor.lower_transpose_solve_permuted(piece));
    let forward = operator.factor.forward_permutation();
    let mut shapes = Mat::<f64>::zeros(n, count);
    for (position, row) in forward.iter().enumerate() {
        for mode in 0..count {
            shapes[(*row, mode)] = ritz[(position, mode)];
        }
    }
    mass_normalise(&mut shapes, mass);
    RawSolution {
        eigenvalues: pairs.theta[..count].iter().map(|theta| shift + 1.0 / theta).collect(),
        shapes,
        next_eigenvalue,
        method: MethodUsed::Lanczos,
        operator_applications: operator.applications,
        subspace_dimension: m,
    }
}
