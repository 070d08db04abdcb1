//! Guyan (static) reduction: K and M condensed onto chosen master equations.
//!
//! With the equations split into masters m and slaves s, the slaves follow the masters
//! statically, u_s = −K_ss⁻¹ K_sm u_m, so u = T u_m with T = [I; −K_ss⁻¹ K_sm], and
//! K_r = Tᵀ K T = K_mm − K_ms K_ss⁻¹ K_sm, M_r = Tᵀ M T (Guyan 1965). The reduced model's
//! frequencies are Rayleigh-Ritz upper bounds of the full model's.

use faer::Mat;
use faer::sparse::{SparseColMat, SparseColMatRef, Triplet};

use crate::linalg::{LinalgError, SparseFactor};

/// A Guyan-reduced model (dense, masters in the order given).
#[derive(Clone, Debug)]
pub struct GuyanReduction {
    /// The master equations.
    pub masters: Vec<usize>,
    /// Reduced stiffness (masters × masters).
    pub stiffness: Mat<f64>,
    /// Reduced mass.
    pub mass: Mat<f64>,
    /// T (all equations × masters): the full displacements for unit master displacements.
    pub transformation: Mat<f64>,
}

/// Condenses `stiffness` and `mass` (full symmetric storage) onto `masters` (equation indices,
/// distinct). The slave part of K must be positive definite (every slave restrained through
/// the structure), else the factorisation's error is returned.
pub fn guyan_reduce(
    stiffness: SparseColMatRef<'_, usize, f64>,
    mass: SparseColMatRef<'_, usize, f64>,
    masters: &[usize],
) -> Result<GuyanReduction, LinalgError> {
    let n = stiffness.nrows();
    let mut master_index = vec![usize::MAX; n];
    for (k, equation) in masters.iter().enumerate() {
        if *equation >= n || master_index[*equation] != usize::MAX {
            return Err(LinalgError::Structure(format!("master equation {equation} is out of range or repeated")));
        }
        master_index[*equation] = k;
    }
    let slaves: Vec<usize> = (0..n).filter(|e| master_index[*e] == usize::MAX).collect();
    let mut slave_index = vec![usize::MAX; n];
    for (k, equation) in slaves.iter().enumerate() {
        slave_index[*equation] = k;
    }
    let (m, s) = (masters.len(), slaves.len());
    // K_ss (sparse) and K_sm (dense).
    let mut triplets = Vec::new();
    let mut k_sm = Mat::<f64>::zeros(s, m);
    for column in 0..n {
        let rows = stiffness.row_idx_of_col_raw(column);
        let values = stiffness.val_of_col(column);
        for (row, value) in rows.iter().zip(values) {
            match (slave_index[*row] != usize::MAX, slave_index[column] != usize::MAX) {
                (true, true) => triplets.push(Triplet::new(slave_index[*row], slave_index[column], *value)),
                (true, false) => k_sm[(slave_index[*row], master_index[column])] += value,
                _ => {}
            }
        }
    }
    let mut transformation = Mat::<f64>::zeros(n, m);
    if s > 0 {
        let k_ss = SparseColMat::try_new_from_triplets(s, s, &triplets)
            .map_err(|error| LinalgError::Structure(format!("{error:?}")))?;
        let factor = SparseFactor::cholesky(k_ss.as_ref())?;
        factor.solve_in_place(k_sm.as_mut());
        for (k, equation) in slaves.iter().enumerate() {
            for column in 0..m {
                transformation[(*equation, column)] = -k_sm[(k, column)];
            }
        }
    }
    for (k, equation) in masters.iter().enumerate() {
        transformation[(*equation, k)] = 1.0;
    }
    let project = |matrix: SparseColMatRef<'_, usize, f64>| -> Mat<f64> {
        // Tᵀ (A T), with A T by columns of the sparse matrix.
        let mut product = Mat::<f64>::zeros(n, m);
        for column in 0..n {
            let rows = matrix.row_idx_of_col_raw(column);
            let values = matrix.val_of_col(column);
            for k in 0..m {
                let t = transformation[(column, k)];
                if t != 0.0 {
                    for (row, value) in rows.iter().zip(values) {
                        product[(*row, k)] += value * t;
                    }
                }
            }
        }
        transformation.transpose() * &product
    };
    Ok(GuyanReduction { masters: masters.to_vec(), stiffness: project(stiffness), mass: project(mass), transformation })
}

/// A sparse matrix in full symmetric storage.
type SymmetricSparse = SparseColMat<usize, f64>;

impl GuyanReduction {
    /// The reduced stiffness and mass as (full) sparse matrices, symmetrised, for the sparse
    /// eigen-solver.
    pub fn sparse_matrices(&self) -> Result<(SymmetricSparse, SymmetricSparse), LinalgError> {
        let convert = |matrix: &Mat<f64>| {
            let m = matrix.nrows();
            let mut triplets = Vec::with_capacity(m * m);
            for column in 0..m {
                for row in 0..m {
                    let value = 0.5 * (matrix[(row, column)] + matrix[(column, row)]);
                    if value != 0.0 {
                        triplets.push(Triplet::new(row, column, value));
                    }
                }
            }
            SparseColMat::try_new_from_triplets(m, m, &triplets)
                .map_err(|error| LinalgError::Structure(format!("{error:?}")))
        };
        Ok((convert(&self.stiffness)?, convert(&self.mass)?))
    }
}
