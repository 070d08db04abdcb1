//! The dense-sparse kernels under the eigen-solver: the multi-column sparse product against
//! faer's, bit for bit.
#![allow(clippy::unwrap_used)]

use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Mat, Par};
use hashi_core::linalg::{sparse_product_into, symmetric_product};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random sparse matrix (about `per_column` entries per column, values in (−1, 1)).
fn random_sparse(rows: usize, columns: usize, per_column: usize, seed: u64) -> SparseColMat<usize, f64> {
    let mut random = ChaCha8Rng::seed_from_u64(seed);
    let mut triplets = Vec::new();
    for column in 0..columns {
        for _ in 0..per_column {
            triplets.push(Triplet::new(random.random_range(0..rows), column, random.random_range(-1.0..1.0)));
        }
    }
    SparseColMat::try_new_from_triplets(rows, columns, &triplets).unwrap()
}

/// Invariant: `sparse_product_into` (one pass over A per 16 columns, vector instructions)
/// forms every entry with the same operations in the same order as faer's
/// `sparse_dense_matmul` (one pass per column), so the two agree bit for bit, for every width
/// (16, 8, 4 and the one-column remainder paths), for X given as a strided (transposed) view,
/// and through `symmetric_product` on several threads.
/// Parameters: A 301 × 257 with ~9 entries per column; X 257 × w, w = 1..=37, entries in
/// (−1e3, 1e3) with some exact zeros and signed zeros.
/// Tolerance: none; the bits are compared.
#[test]
fn sparse_product_matches_faer_bit_for_bit_for_every_width() {
    let a = random_sparse(301, 257, 9, 7);
    let mut random = ChaCha8Rng::seed_from_u64(11);
    for width in 1..=37 {
        let x = Mat::<f64>::from_fn(257, width, |i, j| match (i + 3 * j) % 17 {
            0 => 0.0,
            1 => -0.0,
            _ => random.random_range(-1e3..1e3),
        });
        let mut expected = Mat::<f64>::zeros(301, width);
        faer::sparse::linalg::matmul::sparse_dense_matmul(
            expected.as_mut(),
            Accum::Replace,
            a.as_ref(),
            x.as_ref(),
            1.0,
            Par::Seq,
        );
        let mut contiguous = Mat::<f64>::from_fn(301, width, |_, _| f64::NAN);
        sparse_product_into(contiguous.as_mut(), a.as_ref(), x.as_ref());
        // X as the transpose of a row-major copy: columns with a row stride other than 1.
        let x_rows = x.transpose().to_owned();
        let mut strided = Mat::<f64>::zeros(width, 301);
        sparse_product_into(strided.as_mut().transpose_mut(), a.as_ref(), x_rows.as_ref().transpose());
        for j in 0..width {
            for i in 0..301 {
                let bits = expected[(i, j)].to_bits();
                assert_eq!(contiguous[(i, j)].to_bits(), bits, "width {width}, entry ({i}, {j})");
                assert_eq!(strided[(j, i)].to_bits(), bits, "strided, width {width}, entry ({i}, {j})");
            }
        }
    }
    // symmetric_product splits the columns among threads; the bits must not change.
    let square = random_sparse(257, 257, 9, 13);
    let x = Mat::<f64>::from_fn(257, 45, |i, j| ((i * 31 + j * 17) % 23) as f64 - 11.5);
    let mut expected = Mat::<f64>::zeros(257, 45);
    faer::sparse::linalg::matmul::sparse_dense_matmul(
        expected.as_mut(),
        Accum::Replace,
        square.as_ref(),
        x.as_ref(),
        1.0,
        Par::Seq,
    );
    for threads in [1, 3] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let product = pool.install(|| symmetric_product(square.as_ref(), x.as_ref()));
        for j in 0..45 {
            for i in 0..257 {
                assert_eq!(product[(i, j)].to_bits(), expected[(i, j)].to_bits(), "{threads} threads, ({i}, {j})");
            }
        }
    }
}
