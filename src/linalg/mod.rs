//! Sparse operators on triangle meshes and their factorizations.
//!
//! Operators are assembled as triplets and compressed with faer; factorizations use faer's
//! supernodal Cholesky (AMD ordering) or sparse LU for the one non-symmetric operator (mean-value
//! weights). nalgebra-sparse's own Cholesky does no fill-reducing ordering and is far slower on
//! mesh Laplacians, so it is not used for solving.

pub mod cholesky;
pub mod lu;
pub mod operators;

pub use cholesky::{CholeskyOrdering, SparseCholesky};
pub use lu::SparseLu;

/// A sparse matrix in compressed-column form, as faer stores it.
pub type SparseMatrix = faer::sparse::SparseColMat<u32, f64>;

/// Why a solve failed.
#[derive(Debug, thiserror::Error)]
pub enum SolveError {
    #[error("the system matrix is not positive definite (is a chart degenerate or not connected?)")]
    NotPositiveDefinite,
    #[error("the system matrix is singular (is a chart degenerate or not connected?)")]
    Singular,
    #[error("the solver ran out of memory or was given an inconsistent matrix: {0}")]
    Internal(String),
}

/// Assembles a square matrix from (row, column, value) triplets, summing duplicates.
pub fn matrix_from_triplets(size: usize, triplets: &[(u32, u32, f64)]) -> SparseMatrix {
    matrix_from_triplets_rect(size, size, triplets)
}

/// Assembles an `nrows × ncols` matrix from triplets, summing duplicates.
pub fn matrix_from_triplets_rect(
    nrows: usize,
    ncols: usize,
    triplets: &[(u32, u32, f64)],
) -> SparseMatrix {
    let entries: Vec<faer::sparse::Triplet<u32, u32, f64>> = triplets
        .iter()
        .map(|&(row, col, val)| faer::sparse::Triplet::new(row, col, val))
        .collect();
    SparseMatrix::try_new_from_triplets(nrows, ncols, &entries)
        .expect("triplet indices are within the matrix by construction")
}

/// `y += A x` for a compressed-column matrix.
pub fn multiply_add(matrix: &SparseMatrix, x: &[f64], y: &mut [f64]) {
    let symbolic = matrix.symbolic();
    let values = matrix.val();
    for col in 0..matrix.ncols() {
        let xc = x[col];
        if xc == 0.0 {
            continue;
        }
        let range = symbolic.col_range(col);
        for (row, value) in symbolic.row_idx()[range.clone()].iter().zip(&values[range]) {
            y[*row as usize] += value * xc;
        }
    }
}
