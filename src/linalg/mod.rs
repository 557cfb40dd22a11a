//! Sparse operators on triangle meshes and their factorizations.
//!
//! Operators are assembled as triplets and compressed with faer; factorizations use faer's
//! supernodal Cholesky (AMD ordering) or sparse LU for the one non-symmetric operator (mean-value
//! weights). nalgebra-sparse's own Cholesky does no fill-reducing ordering and is far slower on
//! mesh Laplacians, so it is not used for solving.

pub mod cholesky;
pub mod column_factor;
pub mod lu;
pub mod operators;
pub mod ordering;

pub use cholesky::{CholeskyOrdering, SparseCholesky};
pub use column_factor::ColumnFactor;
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
///
/// A counting sort by column, then a sort of each (short) column by row: several times faster
/// than a general sort of all triplets, which matters because live editing reassembles often.
pub fn matrix_from_triplets_rect(
    nrows: usize,
    ncols: usize,
    triplets: &[(u32, u32, f64)],
) -> SparseMatrix {
    let mut col_start = vec![0u32; ncols + 1];
    for &(row, col, _) in triplets {
        assert!(
            (row as usize) < nrows && (col as usize) < ncols,
            "triplet outside the matrix"
        );
        col_start[col as usize + 1] += 1;
    }
    for c in 0..ncols {
        col_start[c + 1] += col_start[c];
    }
    let mut fill = col_start.clone();
    let mut entries = vec![(0u32, 0.0f64); triplets.len()];
    for &(row, col, value) in triplets {
        entries[fill[col as usize] as usize] = (row, value);
        fill[col as usize] += 1;
    }
    let mut col_ptr = Vec::with_capacity(ncols + 1);
    let mut row_idx = Vec::with_capacity(triplets.len());
    let mut values = Vec::with_capacity(triplets.len());
    col_ptr.push(0u32);
    for c in 0..ncols {
        let column = &mut entries[col_start[c] as usize..col_start[c + 1] as usize];
        column.sort_unstable_by_key(|e| e.0);
        for &(row, value) in column.iter() {
            if row_idx.len() > *col_ptr.last().unwrap() as usize && *row_idx.last().unwrap() == row
            {
                *values.last_mut().unwrap() += value;
            } else {
                row_idx.push(row);
                values.push(value);
            }
        }
        col_ptr.push(row_idx.len() as u32);
    }
    let symbolic =
        faer::sparse::SymbolicSparseColMat::new_checked(nrows, ncols, col_ptr, None, row_idx);
    SparseMatrix::new(symbolic, values)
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
