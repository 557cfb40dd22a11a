//! Sparse Cholesky factorization with the three levels of reuse that live editing needs:
//!
//! - a new sparsity pattern (seams, pin set, topology changed): [`SparseCholesky::new`] does the
//!   symbolic analysis (fill-reducing ordering, elimination tree, supernodes) and factorizes;
//! - new values in the same pattern (iterative methods reweighting): [`SparseCholesky::refactor`]
//!   factorizes numerically into the same buffers;
//! - only a new right-hand side (a pin dragged): [`SparseCholesky::solve_in_place`]
//!   back-substitutes.
//!
//! Runs sequentially (`Par::Seq`): results must be bit-identical from run to run, and the
//! machines this targets have two cores.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    self, CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::{Conj, MatMut, Par, Side};

use super::{SolveError, SparseMatrix};

/// Which fill-reducing ordering the symbolic analysis uses.
#[derive(Clone, Debug, Default)]
pub enum CholeskyOrdering {
    /// Approximate minimum degree on the matrix itself.
    #[default]
    Amd,
    /// A permutation computed by the caller (`forward[new] = old`), e.g. an ordering of the
    /// vertex graph expanded to the two unknowns per vertex.
    Custom(Vec<u32>),
}

pub struct SparseCholesky {
    symbolic: SymbolicCholesky<u32>,
    factor: Vec<f64>,
    /// Pattern of the matrix the analysis was made for, to check refactorizations.
    pattern: (Vec<u32>, Vec<u32>),
}

impl SparseCholesky {
    /// Symbolic analysis of `matrix`'s pattern, then numeric factorization. Only the lower
    /// triangle of `matrix` is read; it must be symmetric positive definite.
    pub fn new(matrix: &SparseMatrix, ordering: CholeskyOrdering) -> Result<Self, SolveError> {
        let inverse: Vec<u32>;
        let forward: Vec<u32>;
        let ordering = match &ordering {
            CholeskyOrdering::Amd => SymmetricOrdering::Amd,
            CholeskyOrdering::Custom(perm) => {
                forward = perm.clone();
                let mut inv = vec![0u32; perm.len()];
                for (new, &old) in perm.iter().enumerate() {
                    inv[old as usize] = new as u32;
                }
                inverse = inv;
                SymmetricOrdering::Custom(faer::perm::PermRef::new_checked(
                    &forward,
                    &inverse,
                    perm.len(),
                ))
            }
        };
        let symbolic = cholesky::factorize_symbolic_cholesky(
            matrix.symbolic(),
            Side::Lower,
            ordering,
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| SolveError::Internal(format!("{e:?}")))?;
        let mut this = Self {
            factor: vec![0.0; symbolic.len_val()],
            symbolic,
            pattern: pattern_of(matrix),
        };
        this.refactor(matrix)?;
        Ok(this)
    }

    /// Numeric factorization of new values with the pattern analysed in [`Self::new`].
    pub fn refactor(&mut self, matrix: &SparseMatrix) -> Result<(), SolveError> {
        let same_pattern = matrix.symbolic().col_ptr() == self.pattern.0.as_slice()
            && matrix.symbolic().row_idx() == self.pattern.1.as_slice();
        if !same_pattern {
            return Err(SolveError::Internal(
                "refactor was given a matrix with another sparsity pattern".to_string(),
            ));
        }
        let scratch = self
            .symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default());
        let mut buffer = MemBuffer::new(scratch);
        self.symbolic
            .factorize_numeric_llt::<f64>(
                &mut self.factor,
                matrix.as_ref(),
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .map_err(|_| SolveError::NotPositiveDefinite)?;
        Ok(())
    }

    pub fn size(&self) -> usize {
        self.symbolic.nrows()
    }

    /// Number of non-zeros stored in the factor (a measure of fill-in).
    pub fn factor_len(&self) -> usize {
        self.factor.len()
    }

    /// Solves `A X = B` in place for the columns of `rhs` (column-major, `size` rows each).
    pub fn solve_in_place(&self, rhs: &mut [f64]) {
        let n = self.size();
        if n == 0 {
            return;
        }
        let columns = rhs.len() / n;
        let scratch = self
            .symbolic
            .solve_in_place_scratch::<f64>(columns, Par::Seq);
        let mut buffer = MemBuffer::new(scratch);
        let rhs = MatMut::from_column_major_slice_mut(rhs, n, columns);
        LltRef::new(&self.symbolic, &self.factor).solve_in_place_with_conj(
            Conj::No,
            rhs,
            Par::Seq,
            MemStack::new(&mut buffer),
        );
    }
}

fn pattern_of(matrix: &SparseMatrix) -> (Vec<u32>, Vec<u32>) {
    (
        matrix.symbolic().col_ptr().to_vec(),
        matrix.symbolic().row_idx().to_vec(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::matrix_from_triplets;

    /// The 1D Laplacian with a Dirichlet end: tridiagonal, SPD.
    fn path_laplacian(n: usize, scale: f64) -> SparseMatrix {
        let mut t = Vec::new();
        for i in 0..n as u32 {
            t.push((i, i, 2.0 * scale));
            if i > 0 {
                t.push((i, i - 1, -scale));
            }
        }
        matrix_from_triplets(n, &t)
    }

    #[test]
    fn solves_refactors_and_back_substitutes() {
        let a = path_laplacian(50, 1.0);
        let mut solver = SparseCholesky::new(&a, CholeskyOrdering::Amd).unwrap();
        let mut x = vec![1.0; 50];
        solver.solve_in_place(&mut x);
        // Check A x = 1 using the full symmetric product.
        for i in 0..50 {
            let left = if i > 0 { x[i - 1] } else { 0.0 };
            let right = if i < 49 { x[i + 1] } else { 0.0 };
            assert!((2.0 * x[i] - left - right - 1.0).abs() < 1e-9);
        }
        solver.refactor(&path_laplacian(50, 2.0)).unwrap();
        let mut y = vec![1.0; 50];
        solver.solve_in_place(&mut y);
        for i in 0..50 {
            assert!((y[i] - x[i] / 2.0).abs() < 1e-9);
        }
        let reversed: Vec<u32> = (0..50).rev().collect();
        let custom = SparseCholesky::new(&a, CholeskyOrdering::Custom(reversed)).unwrap();
        let mut z = vec![1.0; 50];
        custom.solve_in_place(&mut z);
        for i in 0..50 {
            assert!((z[i] - x[i]).abs() < 1e-9);
        }
    }

    #[test]
    fn indefinite_matrix_is_an_error_not_a_panic() {
        let a = matrix_from_triplets(2, &[(0, 0, 1.0), (1, 0, 2.0), (1, 1, 1.0)]);
        assert!(matches!(
            SparseCholesky::new(&a, CholeskyOrdering::Amd),
            Err(SolveError::NotPositiveDefinite)
        ));
    }
}
