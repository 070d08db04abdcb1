//! The kernels under the eigen-solver's operator: the multi-column sparse product (against
//! faer's, bit for bit) and the row-major supernodal triangular solves (against faer's, and
//! bitwise independent of the number of columns).
#![allow(clippy::unwrap_used)]

use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Mat, MatRef, Par};
use hashi_core::linalg::{columns_from_rows, rows_of, sparse_product_into, symmetric_product};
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

/// A 2-D five-point Laplacian on a `side` × `side` grid plus `shift` on the diagonal
/// (symmetric positive definite, full storage): a factor with many supernodes of several sizes.
fn laplacian(side: usize, shift: f64) -> SparseColMat<usize, f64> {
    let index = |i: usize, j: usize| i * side + j;
    let mut triplets = Vec::new();
    for i in 0..side {
        for j in 0..side {
            triplets.push(Triplet::new(index(i, j), index(i, j), 4.0 + shift));
            if i + 1 < side {
                triplets.push(Triplet::new(index(i, j), index(i + 1, j), -1.0));
                triplets.push(Triplet::new(index(i + 1, j), index(i, j), -1.0));
            }
            if j + 1 < side {
                triplets.push(Triplet::new(index(i, j), index(i, j + 1), -1.0));
                triplets.push(Triplet::new(index(i, j + 1), index(i, j), -1.0));
            }
        }
    }
    SparseColMat::try_new_from_triplets(side * side, side * side, &triplets).unwrap()
}

/// Goal: the row-major supernodal solves L Y = X and Lᵀ Y = X (one vector lane per right-hand
/// side) agree with faer's supernodal solves, and every column's result is bitwise the same
/// whatever the number of columns solved with it (what makes the eigen-solver's operator
/// independent of how a block is cut among threads).
/// Parameters: 2-D Laplacian on a 40 × 40 grid (1,600 equations) + 0.01 on the diagonal,
/// AMD, supernodal Cholesky; 8 right-hand sides with entries in (−1, 1); widths 8, 3 and 1.
/// Tolerance: 1e-12 relative to the largest entry against faer (the two sum in different
/// orders, with and without fused multiply-adds; κ(L) ≈ 30 here); none between widths.
#[test]
fn row_major_triangular_solves_match_faer_and_do_not_depend_on_the_width() {
    let matrix = laplacian(40, 0.01);
    let factor = hashi_core::linalg::SparseFactor::cholesky(matrix.as_ref()).unwrap();
    let n = matrix.nrows();
    let mut random = ChaCha8Rng::seed_from_u64(3);
    let x = Mat::<f64>::from_fn(n, 8, |_, _| random.random_range(-1.0..1.0));
    for transpose in [false, true] {
        let mut expected = x.clone();
        if transpose {
            factor.lower_transpose_solve_permuted(expected.as_mut());
        } else {
            factor.lower_solve_permuted(expected.as_mut());
        }
        let solve = |columns: MatRef<'_, f64>| -> Mat<f64> {
            fn run<const W: usize>(
                factor: &hashi_core::linalg::SparseFactor,
                columns: MatRef<'_, f64>,
                transpose: bool,
            ) -> Mat<f64> {
                let mut rows = rows_of::<W>(columns);
                if transpose {
                    factor.lower_transpose_solve_rows(&mut rows);
                } else {
                    factor.lower_solve_rows(&mut rows);
                }
                let mut result = Mat::<f64>::zeros(columns.nrows(), W);
                columns_from_rows(&rows, result.as_mut());
                result
            }
            match columns.ncols() {
                8 => run::<8>(&factor, columns, transpose),
                3 => run::<3>(&factor, columns, transpose),
                _ => run::<1>(&factor, columns, transpose),
            }
        };
        let all = solve(x.as_ref());
        let scale =
            (0..8).flat_map(|j| (0..n).map(move |i| (i, j))).fold(0.0_f64, |m, (i, j)| m.max(expected[(i, j)].abs()));
        for j in 0..8 {
            for i in 0..n {
                assert!((all[(i, j)] - expected[(i, j)]).abs() <= 1e-12 * scale, "transpose {transpose}, ({i}, {j})");
            }
        }
        let three = solve(x.as_ref().subcols(2, 3));
        let one = solve(x.as_ref().subcols(7, 1));
        for i in 0..n {
            for k in 0..3 {
                assert_eq!(three[(i, k)].to_bits(), all[(i, 2 + k)].to_bits(), "transpose {transpose}, width 3");
            }
            assert_eq!(one[(i, 0)].to_bits(), all[(i, 7)].to_bits(), "transpose {transpose}, width 1");
        }
    }
}
