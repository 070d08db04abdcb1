//! Dense path: the whole spectrum of C = L⁻¹ M L⁻ᵀ with A = K − σ M = L Lᵀ.

use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
use faer::sparse::SparseColMatRef;
use faer::{Mat, Par, Side};

use super::{EigenError, MethodUsed, RawSolution};
use crate::linalg::LinalgError;

/// θ below this fraction of the largest θ is taken as zero (a massless direction, λ = ∞).
pub const MASSLESS_THETA_RATIO: f64 = 1e-12;

/// Converts a sparse matrix to dense.
pub fn to_dense(matrix: SparseColMatRef<'_, usize, f64>) -> Mat<f64> {
    let mut dense = Mat::<f64>::zeros(matrix.nrows(), matrix.ncols());
    let col_ptr = matrix.col_ptr();
    let row_idx = matrix.row_idx();
    let values = matrix.val();
    for column in 0..matrix.ncols() {
        for entry in col_ptr[column]..col_ptr[column + 1] {
            dense[(row_idx[entry], column)] += values[entry];
        }
    }
    dense
}

/// The lowest `count` eigenpairs from the full dense decomposition. `shifted` = K − σ M.
pub(crate) fn solve(
    shifted: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    shift: f64,
    count: usize,
) -> Result<RawSolution, EigenError> {
    let n = shifted.nrows();
    let a = to_dense(shifted);
    let m = to_dense(mass);
    let llt = a.llt(Side::Lower).map_err(|error| match error {
        faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => {
            EigenError::ShiftNotBelowSpectrum { shift, equation: index }
        }
    })?;
    let l = llt.L();
    // X = L⁻¹ M, then C = L⁻¹ Xᵀ = L⁻¹ M L⁻ᵀ.
    let mut x = m.clone();
    solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
    let mut c = x.transpose().to_owned();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let decomposition = c.self_adjoint_eigen(Side::Lower).map_err(|_| LinalgError::DenseEigen)?;
    let theta = decomposition.S().column_vector();
    let vectors = decomposition.U();
    let theta_max = (0..n).map(|i| theta[i]).fold(0.0_f64, f64::max);
    // Ascending θ: the largest θ (lowest λ) are last.
    let finite: Vec<usize> = (0..n).rev().filter(|i| theta[*i] > MASSLESS_THETA_RATIO * theta_max).collect();
    if count > finite.len() {
        return Err(EigenError::TooManyModes { requested: count, available: finite.len() });
    }
    let eigenvalues: Vec<f64> = finite.iter().take(count).map(|i| shift + 1.0 / theta[*i]).collect();
    let next_eigenvalue = finite.get(count).map(|i| shift + 1.0 / theta[*i]);
    // φ = L⁻ᵀ y.
    let mut shapes = Mat::<f64>::from_fn(n, count, |row, mode| vectors[(row, finite[mode])]);
    solve_upper_triangular_in_place(l.transpose(), shapes.as_mut(), Par::Seq);
    Ok(RawSolution {
        eigenvalues,
        shapes,
        next_eigenvalue,
        method: MethodUsed::Dense,
        operator_applications: n,
        subspace_dimension: n,
        restarts: 0,
        slices: 1,
    })
}
