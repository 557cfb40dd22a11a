//! Sparse LU for the non-symmetric systems (Floater's mean-value weights).

use faer::linalg::solvers::Solve as _;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};

use super::{SolveError, SparseMatrix};

pub struct SparseLu {
    lu: Lu<u32, f64>,
    size: usize,
}

impl SparseLu {
    pub fn new(matrix: &SparseMatrix) -> Result<Self, SolveError> {
        let symbolic = SymbolicLu::try_new(matrix.symbolic())
            .map_err(|e| SolveError::Internal(format!("{e:?}")))?;
        let lu = Lu::try_new_with_symbolic(symbolic, matrix.as_ref())
            .map_err(|_| SolveError::Singular)?;
        Ok(Self {
            lu,
            size: matrix.nrows(),
        })
    }

    /// Solves `A X = B` in place for the columns of `rhs` (column-major).
    pub fn solve_in_place(&self, rhs: &mut [f64]) {
        if self.size == 0 {
            return;
        }
        let columns = rhs.len() / self.size;
        let rhs = faer::MatMut::from_column_major_slice_mut(rhs, self.size, columns);
        self.lu.solve_in_place(rhs);
    }
}
