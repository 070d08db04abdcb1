//! Thin wrappers over faer's sparse symmetric factorisations.
//!
//! [`SparseFactor`] factors a symmetric sparse matrix (lower triangle read) as P A Pᵀ = L Lᵀ or
//! L D Lᵀ with an AMD ordering and faer's supernodal kernels (forced, so there is one code path
//! for the partial solves). Every factorisation is followed by a probe solve
//! (normwise backward error ‖A x − b‖∞ / (‖A‖∞ ‖x‖∞ + ‖b‖∞) < 1e-10, see `shared/notes/faer-0.24.md`); if the probe fails with parallel
//! kernels, the factorisation is repeated sequentially, and an error is returned if it fails again.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::linalg::cholesky::llt::factor::{LltParams, LltRegularization};
use faer::reborrow::ReborrowMut;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::supernodal::{SupernodalLdltRef, SupernodalLltRef};
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMat, SparseColMatRef, Triplet};
use faer::{Conj, Mat, MatMut, MatRef, Par, Side, Spec};

/// Largest relative residual of the probe solve accepted after a factorisation.
pub const PROBE_TOLERANCE: f64 = 1e-10;

/// Failures of the sparse linear algebra.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LinalgError {
    /// Cholesky met a pivot that is not positive, at `index` (original numbering).
    #[error("matrix is not positive definite: non-positive pivot at equation {index}")]
    NonPositivePivot {
        /// Equation (original numbering).
        index: usize,
    },
    /// LDLᵀ met an exactly zero pivot at `index` (original numbering).
    #[error("matrix is singular: zero pivot at equation {index}")]
    ZeroPivot {
        /// Equation (original numbering).
        index: usize,
    },
    /// The probe solve after factorisation failed.
    #[error("factorisation probe failed: backward error {residual:e} (limit {PROBE_TOLERANCE:e})")]
    ProbeFailed {
        /// Backward error of the probe solve.
        residual: f64,
    },
    /// faer reported a structural failure (out of memory, index overflow).
    #[error("sparse factorisation failed: {0}")]
    Structure(String),
    /// A dense eigen-decomposition did not converge.
    #[error("dense eigen-decomposition did not converge")]
    DenseEigen,
}

/// Which factorisation a [`SparseFactor`] holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FactorKind {
    /// P A Pᵀ = L Lᵀ (A positive definite).
    Cholesky,
    /// P A Pᵀ = L D Lᵀ with unit L, no pivoting (A symmetric, possibly indefinite).
    Ldlt,
}

/// Counts of negative, zero and positive pivots of an L D Lᵀ factorisation: by Sylvester's law
/// of inertia, the counts of negative, zero and positive eigenvalues of A.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Inertia {
    /// Number of negative pivots.
    pub negative: usize,
    /// Number of zero pivots.
    pub zero: usize,
    /// Number of positive pivots.
    pub positive: usize,
}

/// A sparse symmetric factorisation with its fill-reducing permutation.
#[derive(Debug)]
pub struct SparseFactor {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    kind: FactorKind,
    /// `forward[i]` is the original index of permuted row i.
    forward: Vec<usize>,
}

impl SparseFactor {
    /// Cholesky factorisation of a symmetric positive definite matrix (lower triangle read).
    pub fn cholesky(matrix: SparseColMatRef<'_, usize, f64>) -> Result<SparseFactor, LinalgError> {
        Self::factor_with_probe(matrix, FactorKind::Cholesky)
    }

    /// L D Lᵀ factorisation without pivoting of a symmetric matrix (lower triangle read).
    pub fn ldlt(matrix: SparseColMatRef<'_, usize, f64>) -> Result<SparseFactor, LinalgError> {
        Self::factor_with_probe(matrix, FactorKind::Ldlt)
    }

    /// L D Lᵀ factorisation without the probe check (for locating singularities only).
    pub fn ldlt_unchecked(matrix: SparseColMatRef<'_, usize, f64>) -> Result<SparseFactor, LinalgError> {
        Self::factor(matrix, FactorKind::Ldlt, faer::get_global_parallelism())
    }

    /// As [`SparseFactor::cholesky`] or [`SparseFactor::ldlt`], with sequential kernels, so the
    /// factor is bitwise the same whatever the thread count (the eigen-solver's factors).
    pub fn sequential(matrix: SparseColMatRef<'_, usize, f64>, kind: FactorKind) -> Result<SparseFactor, LinalgError> {
        Self::factor_with_probe_in(matrix, kind, Par::Seq)
    }

    fn factor_with_probe(
        matrix: SparseColMatRef<'_, usize, f64>,
        kind: FactorKind,
    ) -> Result<SparseFactor, LinalgError> {
        Self::factor_with_probe_in(matrix, kind, faer::get_global_parallelism())
    }

    fn factor_with_probe_in(
        matrix: SparseColMatRef<'_, usize, f64>,
        kind: FactorKind,
        parallel: Par,
    ) -> Result<SparseFactor, LinalgError> {
        let factor = Self::factor(matrix, kind, parallel)?;
        let residual = factor.probe(matrix);
        if residual < PROBE_TOLERANCE {
            return Ok(factor);
        }
        if parallel != Par::Seq {
            let factor = Self::factor(matrix, kind, Par::Seq)?;
            let residual = factor.probe(matrix);
            if residual < PROBE_TOLERANCE {
                return Ok(factor);
            }
            return Err(LinalgError::ProbeFailed { residual });
        }
        Err(LinalgError::ProbeFailed { residual })
    }

    fn factor(
        matrix: SparseColMatRef<'_, usize, f64>,
        kind: FactorKind,
        parallel: Par,
    ) -> Result<SparseFactor, LinalgError> {
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_cholesky(matrix.symbolic(), Side::Lower, SymmetricOrdering::Amd, params)
            .map_err(|error| LinalgError::Structure(format!("{error:?}")))?;
        let n = matrix.nrows();
        let forward: Vec<usize> = match symbolic.perm() {
            Some(perm) => perm.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        let mut values = vec![0.0; symbolic.len_val()];
        match kind {
            FactorKind::Cholesky => {
                let scratch =
                    symbolic.factorize_numeric_llt_scratch::<f64>(parallel, Spec::<LltParams, f64>::default());
                let mut buffer =
                    MemBuffer::try_new(scratch).map_err(|error| LinalgError::Structure(format!("{error:?}")))?;
                let result = symbolic.factorize_numeric_llt(
                    &mut values,
                    matrix,
                    Side::Lower,
                    LltRegularization::default(),
                    parallel,
                    MemStack::new(&mut buffer),
                    Spec::<LltParams, f64>::default(),
                );
                if let Err(faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index }) = result {
                    return Err(LinalgError::NonPositivePivot { index: forward.get(index).copied().unwrap_or(index) });
                }
            }
            FactorKind::Ldlt => {
                let scratch =
                    symbolic.factorize_numeric_ldlt_scratch::<f64>(parallel, Spec::<LdltParams, f64>::default());
                let mut buffer =
                    MemBuffer::try_new(scratch).map_err(|error| LinalgError::Structure(format!("{error:?}")))?;
                let result = symbolic.factorize_numeric_ldlt(
                    &mut values,
                    matrix,
                    Side::Lower,
                    LdltRegularization::default(),
                    parallel,
                    MemStack::new(&mut buffer),
                    Spec::<LdltParams, f64>::default(),
                );
                if let Err(faer::linalg::cholesky::ldlt::factor::LdltError::ZeroPivot { index }) = result {
                    return Err(LinalgError::ZeroPivot { index: forward.get(index).copied().unwrap_or(index) });
                }
            }
        }
        Ok(SparseFactor { symbolic, values, kind, forward })
    }

    /// Backward error of solving A x = b for a fixed b with entries in (0.75, 1.25).
    fn probe(&self, matrix: SparseColMatRef<'_, usize, f64>) -> f64 {
        let n = matrix.nrows();
        let b = Mat::<f64>::from_fn(n, 1, |i, _| 1.0 + 0.5 * ((i as f64) * 0.618_033_988_75).fract() - 0.25);
        let mut x = b.clone();
        self.solve_in_place(x.as_mut());
        let ax = symmetric_lower_product(matrix, x.as_ref());
        // Normwise backward error ‖A x − b‖∞ / (‖A‖∞ ‖x‖∞ + ‖b‖∞) (Higham, *Accuracy and
        // Stability of Numerical Algorithms*, 2nd ed., Thm 7.1): independent of conditioning.
        let mut row_sums = vec![0.0_f64; n];
        let col_ptr = matrix.col_ptr();
        let row_idx = matrix.row_idx();
        let values = matrix.val();
        for column in 0..n {
            for entry in col_ptr[column]..col_ptr[column + 1] {
                let row = row_idx[entry];
                if row >= column {
                    row_sums[row] += values[entry].abs();
                    if row != column {
                        row_sums[column] += values[entry].abs();
                    }
                }
            }
        }
        let matrix_norm = row_sums.iter().fold(0.0_f64, |a, b| a.max(*b));
        let mut residual_norm = 0.0_f64;
        let mut x_norm = 0.0_f64;
        let mut b_norm = 0.0_f64;
        for i in 0..n {
            residual_norm = residual_norm.max((ax[(i, 0)] - b[(i, 0)]).abs());
            x_norm = x_norm.max(x[(i, 0)].abs());
            b_norm = b_norm.max(b[(i, 0)].abs());
        }
        let residual = residual_norm / (matrix_norm * x_norm + b_norm);
        if residual.is_finite() { residual } else { f64::INFINITY }
    }

    /// Number of stored values of the factor.
    pub fn value_count(&self) -> usize {
        self.values.len()
    }

    /// Order of the matrix.
    pub fn dimension(&self) -> usize {
        self.forward.len()
    }

    /// The factorisation held.
    pub fn kind(&self) -> FactorKind {
        self.kind
    }

    /// `forward[i]` = original index of permuted row i.
    pub fn forward_permutation(&self) -> &[usize] {
        &self.forward
    }

    fn supernodal(&self) -> Option<&faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky<usize>> {
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(supernodal) => Some(supernodal),
            SymbolicCholeskyRaw::Simplicial(_) => None,
        }
    }

    fn scratch(&self, columns: usize) -> MemBuffer {
        MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(columns, faer::get_global_parallelism()))
    }

    /// Solves A X = B in place (original numbering).
    pub fn solve_in_place(&self, rhs: MatMut<'_, f64>) {
        self.solve_in_place_with(rhs, faer::get_global_parallelism());
    }

    /// Solves A X = B in place (original numbering) with the given parallelism.
    pub fn solve_in_place_with(&self, rhs: MatMut<'_, f64>, par: Par) {
        let mut buffer = self.scratch(rhs.ncols());
        let stack = MemStack::new(&mut buffer);
        match self.kind {
            FactorKind::Cholesky => faer::sparse::linalg::cholesky::LltRef::new(&self.symbolic, &self.values)
                .solve_in_place_with_conj(Conj::No, rhs, par, stack),
            FactorKind::Ldlt => faer::sparse::linalg::cholesky::LdltRef::new(&self.symbolic, &self.values)
                .solve_in_place_with_conj(Conj::No, rhs, par, stack),
        }
    }

    /// Solves L Y = X in place, X in permuted numbering (Cholesky only; does nothing for LDLᵀ).
    pub fn lower_solve_permuted(&self, rhs: MatMut<'_, f64>) {
        if let (FactorKind::Cholesky, Some(supernodal)) = (self.kind, self.supernodal()) {
            let mut buffer = self.scratch(rhs.ncols());
            SupernodalLltRef::new(supernodal, &self.values).l_solve_with_conj(
                Conj::No,
                rhs,
                Par::Seq,
                MemStack::new(&mut buffer),
            );
        }
    }

    /// Solves Lᵀ Y = X in place, X in permuted numbering (Cholesky only; does nothing for LDLᵀ).
    pub fn lower_transpose_solve_permuted(&self, rhs: MatMut<'_, f64>) {
        if let (FactorKind::Cholesky, Some(supernodal)) = (self.kind, self.supernodal()) {
            let mut buffer = self.scratch(rhs.ncols());
            SupernodalLltRef::new(supernodal, &self.values).l_transpose_solve_with_conj(
                Conj::No,
                rhs,
                Par::Seq,
                MemStack::new(&mut buffer),
            );
        }
    }

    /// Solves L Y = X in place for W right-hand sides held row by row (`rows[i]` is row i of X,
    /// permuted numbering; Cholesky only, does nothing for L D Lᵀ).
    ///
    /// Every operation acts on one right-hand side at a time (vector lanes, fused
    /// multiply-adds, no sum across lanes), so each column of the result is bitwise the same
    /// whatever W and whatever the other columns: a block can be cut into pieces of any width
    /// without changing a bit.
    ///
    /// # Panics
    /// If `rows` does not have one row per equation.
    pub fn lower_solve_rows<const W: usize>(&self, rows: &mut [[f64; W]]) {
        assert_eq!(rows.len(), self.dimension(), "one row per equation");
        if let (FactorKind::Cholesky, Some(supernodal)) = (self.kind, self.supernodal()) {
            faer::traits::pulp::Arch::new().dispatch(RowSolve {
                supernodal,
                values: &self.values,
                rows,
                transpose: false,
            });
        }
    }

    /// Solves Lᵀ Y = X in place for W right-hand sides held row by row (as
    /// [`SparseFactor::lower_solve_rows`]).
    ///
    /// # Panics
    /// If `rows` does not have one row per equation.
    pub fn lower_transpose_solve_rows<const W: usize>(&self, rows: &mut [[f64; W]]) {
        assert_eq!(rows.len(), self.dimension(), "one row per equation");
        if let (FactorKind::Cholesky, Some(supernodal)) = (self.kind, self.supernodal()) {
            faer::traits::pulp::Arch::new().dispatch(RowSolve {
                supernodal,
                values: &self.values,
                rows,
                transpose: true,
            });
        }
    }

    /// The pivots D of an L D Lᵀ factorisation, in permuted order (empty for Cholesky).
    pub fn pivots(&self) -> Vec<f64> {
        let Some(supernodal) = self.supernodal() else {
            return Vec::new();
        };
        if self.kind != FactorKind::Ldlt {
            return Vec::new();
        }
        let factor = SupernodalLdltRef::new(supernodal, &self.values);
        let mut pivots = vec![0.0; self.dimension()];
        for s in 0..supernodal.n_supernodes() {
            let node = factor.supernode(s);
            let start = node.start();
            let block = node.val();
            for j in 0..block.ncols() {
                pivots[start + j] = block[(j, j)];
            }
        }
        pivots
    }

    /// Sylvester inertia of the factored matrix (L D Lᵀ only; `None` for Cholesky).
    pub fn inertia(&self) -> Option<Inertia> {
        if self.kind != FactorKind::Ldlt {
            return None;
        }
        let mut inertia = Inertia { negative: 0, zero: 0, positive: 0 };
        for pivot in self.pivots() {
            if pivot < 0.0 {
                inertia.negative += 1;
            } else if pivot == 0.0 {
                inertia.zero += 1;
            } else {
                inertia.positive += 1;
            }
        }
        Some(inertia)
    }
}

/// The supernodal triangular solves of [`SparseFactor::lower_solve_rows`] and
/// [`SparseFactor::lower_transpose_solve_rows`] on rows of W lanes.
///
/// Supernode s holds columns `start..start + c` of L as a dense column-major block of c + p
/// rows (the c × c lower-triangular diagonal block, then the p rows of its pattern). The
/// forward solve divides by the diagonal and eliminates within the block, then subtracts
/// from each pattern row the dot product of its c entries with the block's solved rows; the
/// transposed solve runs the supernodes backwards, first subtracting the pattern rows' dot
/// products, then the transposed diagonal block. Faer's solves (the same algorithm through
/// its dense kernels) cost about as much per call on 4 columns as on 8: on a 36k-equation
/// grillage with 2,300 supernodes the per-supernode dispatch dominated.
struct RowSolve<'a, const W: usize> {
    supernodal: &'a faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky<usize>,
    values: &'a [f64],
    rows: &'a mut [[f64; W]],
    transpose: bool,
}

impl<const W: usize> faer::traits::pulp::WithSimd for RowSolve<'_, W> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: faer::traits::pulp::Simd>(self, simd: S) {
        let RowSolve { supernodal, values, rows, transpose } = self;
        let (begin, end) = (supernodal.supernode_begin(), supernodal.supernode_end());
        let (value_start, pattern_start) = (supernodal.col_ptr_for_val(), supernodal.col_ptr_for_row_idx());
        let row_idx = supernodal.row_idx();
        let supernodes = supernodal.n_supernodes();
        // (Plain loops and #[inline(always)] helpers only: a closure would be compiled outside
        // the vector-instruction context and call every intrinsic out of line.)
        for step in 0..supernodes {
            let s = if transpose { supernodes - 1 - step } else { step };
            let (start, end) = (begin[s], end[s]);
            let c = end - start;
            let block = &values[value_start[s]..value_start[s + 1]];
            let ld = block.len() / c.max(1);
            let pattern = &row_idx[pattern_start[s]..pattern_start[s] + (ld - c)];
            // Pattern rows lie below the supernode's columns.
            let (head, below) = rows.split_at_mut(end);
            let top = &mut head[start..];
            if transpose {
                transpose_solve_supernode(simd, block, ld, pattern, top, below, end);
            } else {
                solve_supernode(simd, block, ld, pattern, top, below, end);
            }
        }
    }
}

/// One supernode of the forward solve L Y = X (see [`RowSolve`]): `top` holds the rows of its
/// c columns, `below` the rows from `offset` on (where its pattern lies).
#[inline(always)]
fn solve_supernode<S: faer::traits::pulp::Simd, const W: usize>(
    simd: S,
    block: &[f64],
    ld: usize,
    pattern: &[usize],
    top: &mut [[f64; W]],
    below: &mut [[f64; W]],
    offset: usize,
) {
    let c = top.len();
    for j in 0..c {
        let column = &block[j * ld..(j + 1) * ld];
        divide_lanes(simd, &mut top[j], column[j]);
        let (solved, rest) = top.split_at_mut(j + 1);
        let pivot = &solved[j];
        for (row, value) in rest.iter_mut().zip(&column[j + 1..c]) {
            subtract_product_lanes(simd, row, *value, pivot);
        }
    }
    for (r, target) in pattern.iter().enumerate() {
        // Σ_j L[r, j] y_j in ACCUMULATORS interleaved partial sums (independent chains of
        // fused multiply-adds), added in a fixed order.
        let mut sums = [[0.0; W]; ACCUMULATORS];
        let mut chunks = top.chunks_exact(ACCUMULATORS);
        let mut j = 0;
        for rows in &mut chunks {
            for (k, (sum, solved)) in sums.iter_mut().zip(rows).enumerate() {
                add_product_lanes(simd, sum, block[(j + k) * ld + c + r], solved);
            }
            j += ACCUMULATORS;
        }
        for (k, solved) in chunks.remainder().iter().enumerate() {
            add_product_lanes(simd, &mut sums[k], block[(j + k) * ld + c + r], solved);
        }
        let sum = combine_lanes(simd, &sums);
        subtract_lanes(simd, &mut below[*target - offset], &sum);
    }
}

/// One supernode of the transposed solve Lᵀ Y = X (see [`solve_supernode`]).
#[inline(always)]
fn transpose_solve_supernode<S: faer::traits::pulp::Simd, const W: usize>(
    simd: S,
    block: &[f64],
    ld: usize,
    pattern: &[usize],
    top: &mut [[f64; W]],
    below: &[[f64; W]],
    offset: usize,
) {
    let c = top.len();
    for (j, row) in top.iter_mut().enumerate() {
        let column = &block[j * ld + c..(j + 1) * ld];
        // Σ_r L[r, j] y_r over the pattern in interleaved partial sums (see solve_supernode).
        let mut sums = [[0.0; W]; ACCUMULATORS];
        let mut values = column.chunks_exact(ACCUMULATORS);
        let mut sources = pattern.chunks_exact(ACCUMULATORS);
        for (value_chunk, source_chunk) in (&mut values).zip(&mut sources) {
            for (sum, (value, source)) in sums.iter_mut().zip(value_chunk.iter().zip(source_chunk)) {
                add_product_lanes(simd, sum, *value, &below[*source - offset]);
            }
        }
        for (sum, (value, source)) in sums.iter_mut().zip(values.remainder().iter().zip(sources.remainder())) {
            add_product_lanes(simd, sum, *value, &below[*source - offset]);
        }
        let sum = combine_lanes(simd, &sums);
        subtract_lanes(simd, row, &sum);
    }
    for j in (0..c).rev() {
        let column = &block[j * ld..j * ld + c];
        let (row, later) = top[j..].split_first_mut().expect("j < c");
        let mut sums = [[0.0; W]; ACCUMULATORS];
        let mut solved_chunks = later.chunks_exact(ACCUMULATORS);
        let mut value_chunks = column[j + 1..].chunks_exact(ACCUMULATORS);
        for (solved_chunk, value_chunk) in (&mut solved_chunks).zip(&mut value_chunks) {
            for (sum, (solved, value)) in sums.iter_mut().zip(solved_chunk.iter().zip(value_chunk)) {
                add_product_lanes(simd, sum, *value, solved);
            }
        }
        for (sum, (solved, value)) in
            sums.iter_mut().zip(solved_chunks.remainder().iter().zip(value_chunks.remainder()))
        {
            add_product_lanes(simd, sum, *value, solved);
        }
        let sum = combine_lanes(simd, &sums);
        subtract_lanes(simd, row, &sum);
        divide_lanes(simd, row, column[j]);
    }
}

/// Partial sums per dot product in the row-major solves: independent chains of fused
/// multiply-adds instead of one chain that waits on each result (measured on the 36,475-equation
/// grillage, one thread, three interleaved pairs of runs: the operator 4-10 % faster, so this
/// latency is only a small part of what the solves wait on).
const ACCUMULATORS: usize = 4;

/// (s₀ + s₁) + (s₂ + s₃), lane by lane.
#[inline(always)]
fn combine_lanes<S: faer::traits::pulp::Simd, const W: usize>(simd: S, sums: &[[f64; W]; ACCUMULATORS]) -> [f64; W] {
    let mut low = sums[0];
    add_lanes(simd, &mut low, &sums[1]);
    let mut high = sums[2];
    add_lanes(simd, &mut high, &sums[3]);
    add_lanes(simd, &mut low, &high);
    low
}

/// y ← y + x, lane by lane.
#[inline(always)]
fn add_lanes<S: faer::traits::pulp::Simd, const W: usize>(simd: S, y: &mut [f64; W], x: &[f64; W]) {
    let (head, tail) = S::as_mut_simd_f64s(y);
    let (x_head, x_tail) = S::as_simd_f64s(x);
    for (y, x) in head.iter_mut().zip(x_head) {
        *y = simd.add_f64s(*y, *x);
    }
    for (y, x) in tail.iter_mut().zip(x_tail) {
        *y += *x;
    }
}

/// y ← y / d, lane by lane.
#[inline(always)]
fn divide_lanes<S: faer::traits::pulp::Simd, const W: usize>(simd: S, y: &mut [f64; W], d: f64) {
    let (head, tail) = S::as_mut_simd_f64s(y);
    let splat = simd.splat_f64s(d);
    for y in head {
        *y = simd.div_f64s(*y, splat);
    }
    for y in tail {
        *y /= d;
    }
}

/// y ← y − x, lane by lane.
#[inline(always)]
fn subtract_lanes<S: faer::traits::pulp::Simd, const W: usize>(simd: S, y: &mut [f64; W], x: &[f64; W]) {
    let (head, tail) = S::as_mut_simd_f64s(y);
    let (x_head, x_tail) = S::as_simd_f64s(x);
    for (y, x) in head.iter_mut().zip(x_head) {
        *y = simd.sub_f64s(*y, *x);
    }
    for (y, x) in tail.iter_mut().zip(x_tail) {
        *y -= *x;
    }
}

/// y ← a x + y, lane by lane, fused (one rounding, in vector lanes and scalar tail alike).
#[inline(always)]
fn add_product_lanes<S: faer::traits::pulp::Simd, const W: usize>(simd: S, y: &mut [f64; W], a: f64, x: &[f64; W]) {
    let (head, tail) = S::as_mut_simd_f64s(y);
    let (x_head, x_tail) = S::as_simd_f64s(x);
    let splat = simd.splat_f64s(a);
    for (y, x) in head.iter_mut().zip(x_head) {
        *y = simd.mul_add_f64s(splat, *x, *y);
    }
    for (y, x) in tail.iter_mut().zip(x_tail) {
        *y = a.mul_add(*x, *y);
    }
}

/// y ← y − a x, lane by lane, fused.
#[inline(always)]
fn subtract_product_lanes<S: faer::traits::pulp::Simd, const W: usize>(
    simd: S,
    y: &mut [f64; W],
    a: f64,
    x: &[f64; W],
) {
    let (head, tail) = S::as_mut_simd_f64s(y);
    let (x_head, x_tail) = S::as_simd_f64s(x);
    let splat = simd.splat_f64s(a);
    for (y, x) in head.iter_mut().zip(x_head) {
        *y = simd.negate_mul_add_f64s(splat, *x, *y);
    }
    for (y, x) in tail.iter_mut().zip(x_tail) {
        *y = (-a).mul_add(*x, *y);
    }
}

/// Rows per chunk of the thread-count-independent dense kernels below.
pub const ROW_CHUNK: usize = 2048;

fn row_ranges(rows: usize) -> Vec<(usize, usize)> {
    (0..rows.div_ceil(ROW_CHUNK)).map(|chunk| (chunk * ROW_CHUNK, ROW_CHUNK.min(rows - chunk * ROW_CHUNK))).collect()
}

/// Aᵀ B for tall A and B (same rows), bitwise the same for any thread count: the rows are cut
/// into fixed chunks of [`ROW_CHUNK`], each chunk's product is formed with sequential kernels
/// (in parallel), and the partial products are summed in chunk order.
pub fn transpose_product(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    use rayon::prelude::*;
    let partials: Vec<Mat<f64>> = row_ranges(a.nrows())
        .into_par_iter()
        .map(|(start, rows)| {
            // Formed as (Bᵀ A)ᵀ: B is the thin operand (a block of vectors), and with it on the
            // left the kernel packs only the thin block, not the tall basis (measured: packing
            // the basis took 14 % of a 36k-equation eigen-analysis).
            let mut partial = Mat::<f64>::zeros(b.ncols(), a.ncols());
            faer::linalg::matmul::matmul(
                partial.as_mut(),
                faer::Accum::Replace,
                b.subrows(start, rows).transpose(),
                a.subrows(start, rows),
                1.0,
                Par::Seq,
            );
            partial.transpose().to_owned()
        })
        .collect();
    let mut total = Mat::<f64>::zeros(a.ncols(), b.ncols());
    for partial in &partials {
        total += partial;
    }
    total
}

/// Y ← Y + α A C for tall Y and A (same rows) and a small C, in fixed row chunks of
/// [`ROW_CHUNK`] with sequential kernels (bitwise the same for any thread count).
///
/// Each chunk's product is formed transposed, P = α Cᵀ A_chunkᵀ (b × rows, b = C's columns),
/// and then added: with the thin Cᵀ on the left the kernel streams the tall A once, where
/// Y += A C with the tall operand on the left ran a third slower (measured: 9.4 against
/// 14.5 ms for 36,475 × 300 times 300 × 8 on one core of this machine).
pub fn add_product(y: MatMut<'_, f64>, a: MatRef<'_, f64>, c: MatRef<'_, f64>, alpha: f64) {
    use rayon::prelude::*;
    let c_transposed = c.transpose().to_owned();
    let mut pieces: Vec<(usize, MatMut<'_, f64>)> = Vec::new();
    let mut rest = y;
    let mut start = 0;
    while rest.nrows() > ROW_CHUNK {
        let (head, tail) = rest.split_at_row_mut(ROW_CHUNK);
        pieces.push((start, head));
        start += ROW_CHUNK;
        rest = tail;
    }
    pieces.push((start, rest));
    pieces.into_par_iter().for_each(|(start, mut piece)| {
        let rows = piece.nrows();
        let mut product = Mat::<f64>::zeros(c.ncols(), rows);
        faer::linalg::matmul::matmul(
            product.as_mut(),
            faer::Accum::Replace,
            c_transposed.as_ref(),
            a.subrows(start, rows).transpose(),
            alpha,
            Par::Seq,
        );
        for j in 0..piece.ncols() {
            let row = product.as_ref().row(j);
            for (i, value) in piece.rb_mut().col_mut(j).iter_mut().enumerate() {
                *value += row[i];
            }
        }
    });
}

/// Runs `kernel` on column pieces of `x` of a fixed `width` (the last may be narrower), in
/// parallel. Unlike [`for_column_slices`], the pieces do not depend on the thread count, so a
/// kernel that is deterministic per piece gives bitwise the same result on any machine.
pub fn for_column_pieces(x: MatMut<'_, f64>, width: usize, kernel: impl Fn(MatMut<'_, f64>) + Sync + Send) {
    use rayon::prelude::*;
    let width = width.max(1);
    let mut pieces: Vec<MatMut<'_, f64>> = Vec::with_capacity(x.ncols().div_ceil(width));
    let mut rest = x;
    while rest.ncols() > width {
        let (head, tail) = rest.split_at_col_mut(width);
        pieces.push(head);
        rest = tail;
    }
    pieces.push(rest);
    if pieces.len() == 1 {
        pieces.into_iter().for_each(kernel);
    } else {
        pieces.into_par_iter().for_each(kernel);
    }
}

/// Runs `kernel` on column slices of `x`, one slice per rayon thread. Sparse triangular solves
/// and sparse products on a few columns are too fine-grained for faer's internal parallelism
/// (measured 5× slower than sequential on one block of 8 columns), so Hashi parallelises them
/// over columns instead, each slice with sequential kernels.
pub fn for_column_slices(x: MatMut<'_, f64>, kernel: impl Fn(MatMut<'_, f64>) + Sync + Send) {
    use rayon::prelude::*;
    let threads = rayon::current_num_threads().clamp(1, x.ncols().max(1));
    let chunk = x.ncols().div_ceil(threads).max(1);
    let mut pieces: Vec<MatMut<'_, f64>> = Vec::with_capacity(threads);
    let mut rest = x;
    while rest.ncols() > chunk {
        let (head, tail) = rest.split_at_col_mut(chunk);
        pieces.push(head);
        rest = tail;
    }
    pieces.push(rest);
    pieces.into_par_iter().for_each(kernel);
}

/// Y = A X for a symmetric A stored as a full matrix (both triangles).
///
/// The columns of X are split among the rayon threads and each slice is formed by
/// [`sparse_product_into`]; every entry of Y is summed in the same order whatever the split, so
/// the result is bitwise the same for any thread count.
pub fn symmetric_product(matrix: SparseColMatRef<'_, usize, f64>, x: MatRef<'_, f64>) -> Mat<f64> {
    let mut y = Mat::<f64>::zeros(matrix.nrows(), x.ncols());
    let columns = x.ncols();
    let threads = rayon::current_num_threads().clamp(1, columns.max(1));
    let chunk = columns.div_ceil(threads).max(1);
    let mut pieces: Vec<(usize, MatMut<'_, f64>)> = Vec::with_capacity(threads);
    let mut rest = y.as_mut();
    let mut start = 0;
    while rest.ncols() > chunk {
        let (head, tail) = rest.split_at_col_mut(chunk);
        pieces.push((start, head));
        start += chunk;
        rest = tail;
    }
    pieces.push((start, rest));
    use rayon::prelude::*;
    pieces.into_par_iter().for_each(|(start, piece)| {
        let width = piece.ncols();
        sparse_product_into(piece, matrix, x.subcols(start, width));
    });
    y
}

/// Columns of X that one pass over the sparse matrix serves in [`sparse_product_into`].
const PRODUCT_WIDTH: usize = 16;

/// Y = A X for a sparse A (every stored entry is used) and a dense X, with sequential kernels.
///
/// Each entry is the sum, in the storage order of A (columns ascending, then the entries of
/// each column as stored), of the products a_ik x_kj, starting from zero, without fused
/// multiply-adds: the same operations as faer's `sparse_dense_matmul`, so the result is
/// bitwise the same as it. Unlike that kernel, which reads A once per column of X, this one
/// reads A once per [`PRODUCT_WIDTH`] columns (X and Y are held row by row meanwhile, see
/// [`sparse_product_rows`]).
///
/// # Panics
/// If the shapes do not agree (Y: rows of A × columns of X; X: columns of A rows).
pub fn sparse_product_into(mut y: MatMut<'_, f64>, a: SparseColMatRef<'_, usize, f64>, x: MatRef<'_, f64>) {
    assert!(y.nrows() == a.nrows() && x.nrows() == a.ncols() && y.ncols() == x.ncols(), "shapes of Y = A X");
    let mut start = 0;
    while start < x.ncols() {
        let width = PRODUCT_WIDTH.min(x.ncols() - start);
        let (y, x) = (y.rb_mut().subcols_mut(start, width), x.subcols(start, width));
        match width {
            PRODUCT_WIDTH => product_by_rows::<PRODUCT_WIDTH>(y, a, x),
            8 => product_by_rows::<8>(y, a, x),
            4 => product_by_rows::<4>(y, a, x),
            _ => {
                let mut y = y;
                for column in 0..width {
                    product_by_rows::<1>(y.rb_mut().subcols_mut(column, 1), a, x.subcols(column, 1));
                }
            }
        }
        start += width;
    }
}

fn product_by_rows<const W: usize>(y: MatMut<'_, f64>, a: SparseColMatRef<'_, usize, f64>, x: MatRef<'_, f64>) {
    let x_rows = rows_of::<W>(x);
    let mut y_rows = vec![[0.0; W]; a.nrows()];
    sparse_product_rows(a, &x_rows, &mut y_rows);
    columns_from_rows(&y_rows, y);
}

/// The rows of X (exactly W columns) as arrays: `rows[i][j]` = x_ij.
///
/// # Panics
/// If X does not have W columns.
pub fn rows_of<const W: usize>(x: MatRef<'_, f64>) -> Vec<[f64; W]> {
    assert_eq!(x.ncols(), W, "X has W columns");
    let mut rows = vec![[0.0; W]; x.nrows()];
    let columns: Vec<&[f64]> =
        (0..W).filter_map(|j| x.col(j).try_as_col_major().map(|column| column.as_slice())).collect();
    if columns.len() == W {
        for (k, row) in rows.iter_mut().enumerate() {
            for j in 0..W {
                row[j] = columns[j][k];
            }
        }
    } else {
        for (k, row) in rows.iter_mut().enumerate() {
            for j in 0..W {
                row[j] = x[(k, j)];
            }
        }
    }
    rows
}

/// Y ← the matrix whose rows are `rows` (Y: as many rows, W columns).
///
/// # Panics
/// If the shapes do not agree.
pub fn columns_from_rows<const W: usize>(rows: &[[f64; W]], mut y: MatMut<'_, f64>) {
    assert!(y.nrows() == rows.len() && y.ncols() == W, "Y has the rows' shape");
    let mut columns: Vec<&mut [f64]> = y
        .rb_mut()
        .col_iter_mut()
        .filter_map(|column| column.try_as_col_major_mut().map(|c| c.as_slice_mut()))
        .collect();
    if columns.len() == W {
        for (i, row) in rows.iter().enumerate() {
            for j in 0..W {
                columns[j][i] = row[j];
            }
        }
    } else {
        drop(columns);
        for (i, row) in rows.iter().enumerate() {
            for j in 0..W {
                y[(i, j)] = row[j];
            }
        }
    }
}

/// Y = A X for X and Y held row by row (W columns; `x[k][j]` = x_kj), with the operations of
/// [`sparse_product_into`]: each entry summed in the storage order of A from zero, separate
/// multiply and add, every column independent of the others (bitwise the same whatever W).
///
/// # Panics
/// If the shapes do not agree (`y`: rows of A; `x`: columns of A).
pub fn sparse_product_rows<const W: usize>(a: SparseColMatRef<'_, usize, f64>, x: &[[f64; W]], y: &mut [[f64; W]]) {
    assert!(y.len() == a.nrows() && x.len() == a.ncols(), "shapes of Y = A X");
    y.fill([0.0; W]);
    faer::traits::pulp::Arch::new().dispatch(RowProduct::<W> { a, x_rows: x, y_rows: y });
}

/// The inner loop of [`sparse_product_rows`] for the machine's vector instructions (chosen at run
/// time by pulp, through faer). Each entry is a separate multiply and add, as in scalar code,
/// so the bits do not depend on the instructions chosen.
struct RowProduct<'a, const W: usize> {
    a: SparseColMatRef<'a, usize, f64>,
    x_rows: &'a [[f64; W]],
    y_rows: &'a mut [[f64; W]],
}

impl<const W: usize> faer::traits::pulp::WithSimd for RowProduct<'_, W> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: faer::traits::pulp::Simd>(self, simd: S) {
        let RowProduct { a, x_rows, y_rows } = self;
        let (col_ptr, row_idx, values, counts) = (a.col_ptr(), a.row_idx(), a.val(), a.col_nnz());
        for (k, x_k) in x_rows.iter().enumerate() {
            let range = match counts {
                Some(counts) => col_ptr[k]..col_ptr[k] + counts[k],
                None => col_ptr[k]..col_ptr[k + 1],
            };
            let (x_head, x_tail) = S::as_simd_f64s(x_k);
            for (row, value) in row_idx[range.clone()].iter().zip(&values[range]) {
                let splat = simd.splat_f64s(*value);
                let (y_head, y_tail) = S::as_mut_simd_f64s(&mut y_rows[*row]);
                for (y, x) in y_head.iter_mut().zip(x_head) {
                    *y = simd.add_f64s(*y, simd.mul_f64s(splat, *x));
                }
                for (y, x) in y_tail.iter_mut().zip(x_tail) {
                    *y += *value * *x;
                }
            }
        }
    }
}

/// Y = A X for a symmetric A of which only the lower triangle is read.
fn symmetric_lower_product(matrix: SparseColMatRef<'_, usize, f64>, x: MatRef<'_, f64>) -> Mat<f64> {
    let mut y = Mat::<f64>::zeros(matrix.nrows(), x.ncols());
    let col_ptr = matrix.col_ptr();
    let row_idx = matrix.row_idx();
    let values = matrix.val();
    for column in 0..matrix.ncols() {
        for entry in col_ptr[column]..col_ptr[column + 1] {
            let row = row_idx[entry];
            if row < column {
                continue;
            }
            let value = values[entry];
            for k in 0..x.ncols() {
                y[(row, k)] += value * x[(column, k)];
                if row != column {
                    y[(column, k)] += value * x[(row, k)];
                }
            }
        }
    }
    y
}

/// a K + b M for two symmetric sparse matrices of the same order (pattern: the union; an entry
/// in both is a k + b m, one in only one of them its scaled value).
///
/// Columns whose rows are stored strictly ascending in both matrices (the assembled K and M)
/// are merged in one pass; otherwise the sum goes through triplets (sorting, duplicates summed
/// in the order K then M), with the same values.
pub fn linear_combination(
    a: f64,
    first: SparseColMatRef<'_, usize, f64>,
    b: f64,
    second: SparseColMatRef<'_, usize, f64>,
) -> Result<SparseColMat<usize, f64>, LinalgError> {
    if first.nrows() != second.nrows() || first.ncols() != second.ncols() {
        return Err(LinalgError::Structure(format!(
            "a K + b M of a {} x {} and a {} x {} matrix",
            first.nrows(),
            first.ncols(),
            second.nrows(),
            second.ncols()
        )));
    }
    if sorted_columns(first) && sorted_columns(second) {
        return Ok(merged_combination(a, first, b, second));
    }
    let mut triplets = Vec::with_capacity(first.compute_nnz() + second.compute_nnz());
    for (scale, matrix) in [(a, first), (b, second)] {
        let col_ptr = matrix.col_ptr();
        let row_idx = matrix.row_idx();
        let values = matrix.val();
        for column in 0..matrix.ncols() {
            for entry in col_ptr[column]..col_ptr[column + 1] {
                triplets.push(Triplet::new(row_idx[entry], column, scale * values[entry]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(first.nrows(), first.ncols(), &triplets)
        .map_err(|error| LinalgError::Structure(format!("{error:?}")))
}

/// Whether every column of A stores its rows strictly ascending (and A has no column counts).
fn sorted_columns(a: SparseColMatRef<'_, usize, f64>) -> bool {
    a.col_nnz().is_none()
        && (0..a.ncols()).all(|column| a.row_idx_of_col_raw(column).windows(2).all(|pair| pair[0] < pair[1]))
}

/// a K + b M of two matrices with strictly ascending rows in every column, column by column.
fn merged_combination(
    a: f64,
    first: SparseColMatRef<'_, usize, f64>,
    b: f64,
    second: SparseColMatRef<'_, usize, f64>,
) -> SparseColMat<usize, f64> {
    let n = first.ncols();
    let mut col_ptr = Vec::with_capacity(n + 1);
    let capacity = first.compute_nnz() + second.compute_nnz();
    let mut row_idx = Vec::with_capacity(capacity);
    let mut values = Vec::with_capacity(capacity);
    col_ptr.push(0);
    for column in 0..n {
        let (rows_k, values_k) = (first.row_idx_of_col_raw(column), first.val_of_col(column));
        let (rows_m, values_m) = (second.row_idx_of_col_raw(column), second.val_of_col(column));
        let (mut i, mut j) = (0, 0);
        while i < rows_k.len() || j < rows_m.len() {
            let row_k = rows_k.get(i).copied().unwrap_or(usize::MAX);
            let row_m = rows_m.get(j).copied().unwrap_or(usize::MAX);
            if row_k == row_m {
                row_idx.push(row_k);
                values.push(a * values_k[i] + b * values_m[j]);
                i += 1;
                j += 1;
            } else if row_k < row_m {
                row_idx.push(row_k);
                values.push(a * values_k[i]);
                i += 1;
            } else {
                row_idx.push(row_m);
                values.push(b * values_m[j]);
                j += 1;
            }
        }
        col_ptr.push(row_idx.len());
    }
    let symbolic = faer::sparse::SymbolicSparseColMat::new_unsorted_checked(first.nrows(), n, col_ptr, None, row_idx);
    SparseColMat::new(symbolic, values)
}

/// Lower-triangle entries of a symmetric sparse matrix's diagonal.
pub fn diagonal(matrix: SparseColMatRef<'_, usize, f64>) -> Vec<f64> {
    let mut diagonal = vec![0.0; matrix.nrows()];
    let col_ptr = matrix.col_ptr();
    let row_idx = matrix.row_idx();
    let values = matrix.val();
    for column in 0..matrix.ncols() {
        for entry in col_ptr[column]..col_ptr[column + 1] {
            if row_idx[entry] == column {
                diagonal[column] += values[entry];
            }
        }
    }
    diagonal
}
