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
use faer::sparse::SymbolicSparseColMat;
use faer::sparse::linalg::cholesky::{
    self, CholeskySymbolicParams, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::{Conj, MatMut, Par, Side};

use super::column_factor::ColumnFactor;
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
    /// With a caller's ordering, the matrix is permuted here once per pattern (its lower
    /// triangle, `P A Pᵀ`) and faer sees the identity ordering, so that a refactorization only
    /// gathers values instead of permuting the whole matrix again.
    permuted: Option<Permuted>,
    /// The numeric factorization's workspace, kept between refactorizations.
    scratch: MemBuffer,
}

struct Permuted {
    /// `forward[new] = old`.
    forward: Vec<u32>,
    matrix: SparseMatrix,
    /// `matrix`'s value `k` is the caller's matrix value `gather[k]`.
    gather: Vec<u32>,
}

impl Permuted {
    /// The lower triangle of `P A Pᵀ` (read from `A`'s lower triangle), columns sorted.
    fn new(matrix: &SparseMatrix, forward: Vec<u32>) -> Self {
        let n = forward.len();
        let mut inverse = vec![0u32; n];
        for (new, &old) in forward.iter().enumerate() {
            inverse[old as usize] = new as u32;
        }
        let symbolic = matrix.symbolic();
        // Each lower-triangle entry's (column, row) in the permuted matrix, and where its value
        // is: by a counting sort on the column, then a sort of each (short) column by row.
        let permuted_entry = |col: usize, k: usize| {
            let row = symbolic.row_idx()[k] as usize;
            (row >= col).then(|| {
                let (a, b) = (inverse[row], inverse[col]);
                (a.min(b), a.max(b))
            })
        };
        let mut col_ptr = vec![0u32; n + 1];
        for col in 0..n {
            for k in symbolic.col_range(col) {
                if let Some((c, _)) = permuted_entry(col, k) {
                    col_ptr[c as usize + 1] += 1;
                }
            }
        }
        for i in 0..n {
            col_ptr[i + 1] += col_ptr[i];
        }
        let mut next = col_ptr.clone();
        let mut entries: Vec<(u32, u32)> = vec![(0, 0); col_ptr[n] as usize];
        for col in 0..n {
            for k in symbolic.col_range(col) {
                if let Some((c, r)) = permuted_entry(col, k) {
                    entries[next[c as usize] as usize] = (r, k as u32);
                    next[c as usize] += 1;
                }
            }
        }
        for c in 0..n {
            entries[col_ptr[c] as usize..col_ptr[c + 1] as usize].sort_unstable();
        }
        let row_idx = entries.iter().map(|&(r, _)| r).collect();
        let gather: Vec<u32> = entries.iter().map(|&(_, k)| k).collect();
        let pattern = SymbolicSparseColMat::<u32>::new_checked(n, n, col_ptr, None, row_idx);
        let mut this = Self {
            forward,
            matrix: SparseMatrix::new(pattern, vec![0.0; gather.len()]),
            gather,
        };
        this.gather_values(matrix);
        this
    }

    /// The pattern of `matrix`'s upper triangle (its transpose).
    fn upper_pattern(&self) -> SymbolicSparseColMat<u32> {
        let lower = self.matrix.symbolic();
        let n = lower.nrows();
        let mut col_ptr = vec![0u32; n + 1];
        for &row in lower.row_idx() {
            col_ptr[row as usize + 1] += 1;
        }
        for i in 0..n {
            col_ptr[i + 1] += col_ptr[i];
        }
        let mut next = col_ptr.clone();
        let mut row_idx = vec![0u32; lower.row_idx().len()];
        // Columns in increasing order, so each transposed column's rows come out sorted.
        for col in 0..n {
            for &row in &lower.row_idx()[lower.col_range(col)] {
                row_idx[next[row as usize] as usize] = col as u32;
                next[row as usize] += 1;
            }
        }
        SymbolicSparseColMat::<u32>::new_checked(n, n, col_ptr, None, row_idx)
    }

    fn gather_values(&mut self, matrix: &SparseMatrix) {
        let source = matrix.val();
        for (value, &k) in self.matrix.val_mut().iter_mut().zip(&self.gather) {
            *value = source[k as usize];
        }
    }
}

impl SparseCholesky {
    /// Symbolic analysis of `matrix`'s pattern, then numeric factorization. Only the lower
    /// triangle of `matrix` is read; it must be symmetric positive definite.
    pub fn new(matrix: &SparseMatrix, ordering: CholeskyOrdering) -> Result<Self, SolveError> {
        let permuted = match ordering {
            CholeskyOrdering::Amd => None,
            CholeskyOrdering::Custom(forward) => Some(Permuted::new(matrix, forward)),
        };
        let symbolic = match &permuted {
            None => cholesky::factorize_symbolic_cholesky(
                matrix.symbolic(),
                Side::Lower,
                SymmetricOrdering::Amd,
                CholeskySymbolicParams::default(),
            ),
            // faer reads an unpermuted pattern as the upper triangle.
            Some(permuted) => cholesky::factorize_symbolic_cholesky(
                permuted.upper_pattern().as_ref(),
                Side::Upper,
                SymmetricOrdering::Identity,
                CholeskySymbolicParams::default(),
            ),
        }
        .map_err(|e| SolveError::Internal(format!("{e:?}")))?;
        let scratch = MemBuffer::new(
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        );
        let mut this = Self {
            factor: vec![0.0; symbolic.len_val()],
            symbolic,
            pattern: pattern_of(matrix),
            permuted,
            scratch,
        };
        this.factorize(matrix)?;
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
        if let Some(permuted) = self.permuted.as_mut() {
            permuted.gather_values(matrix);
        }
        self.factorize(matrix)
    }

    /// Numeric factorization of `matrix`, or of its permuted copy when there is one.
    fn factorize(&mut self, matrix: &SparseMatrix) -> Result<(), SolveError> {
        let matrix = self.permuted.as_ref().map_or(matrix, |p| &p.matrix);
        // Values taken by `take_column_factor` are made anew.
        self.factor.resize(self.symbolic.len_val(), 0.0);
        self.symbolic
            .factorize_numeric_llt::<f64>(
                &mut self.factor,
                matrix.as_ref(),
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut self.scratch),
                Default::default(),
            )
            .map_err(|_| SolveError::NotPositiveDefinite)?;
        Ok(())
    }

    pub fn size(&self) -> usize {
        self.symbolic.nrows()
    }

    /// The factor, for many back-substitutions of it, with its values taken rather than
    /// copied: this solver has none left until [`Self::refactor`] makes new ones.
    pub fn take_column_factor(&mut self) -> ColumnFactor {
        let values = std::mem::take(&mut self.factor);
        ColumnFactor::new(&self.symbolic, values, self.forward())
    }

    /// `forward[new] = old` of the elimination order, or `None` for the identity.
    fn forward(&self) -> Option<&[u32]> {
        match (&self.permuted, self.symbolic.perm()) {
            (Some(permuted), _) => Some(permuted.forward.as_slice()),
            (None, Some(perm)) => Some(perm.arrays().0),
            (None, None) => None,
        }
    }

    /// Number of non-zeros stored in the factor (a measure of fill-in).
    pub fn factor_len(&self) -> usize {
        self.factor.len()
    }

    /// How many supernodes the factor has (fewer, larger ones use dense kernels better), or
    /// `None` when faer chose the simplicial factorization.
    pub fn supernodes(&self) -> Option<usize> {
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(supernodal) => Some(supernodal.n_supernodes()),
            SymbolicCholeskyRaw::Simplicial(_) => None,
        }
    }

    /// Solves `A X = B` in place for the columns of `rhs` (column-major, `size` rows each).
    pub fn solve_in_place(&self, rhs: &mut [f64]) {
        let n = self.size();
        if n == 0 {
            return;
        }
        assert_eq!(
            self.factor.len(),
            self.symbolic.len_val(),
            "the values were taken by take_column_factor: refactor first"
        );
        let columns = rhs.len() / n;
        let scratch = self
            .symbolic
            .solve_in_place_scratch::<f64>(columns, Par::Seq);
        let mut buffer = MemBuffer::new(scratch);
        let mut solve = |rhs: &mut [f64]| {
            let rhs = MatMut::from_column_major_slice_mut(rhs, n, columns);
            LltRef::new(&self.symbolic, &self.factor).solve_in_place_with_conj(
                Conj::No,
                rhs,
                Par::Seq,
                MemStack::new(&mut buffer),
            );
        };
        match &self.permuted {
            None => solve(rhs),
            Some(permuted) => {
                // P A Pᵀ (P x) = P b.
                let mut local = vec![0.0; rhs.len()];
                for column in 0..columns {
                    let (from, to) = (&rhs[column * n..], &mut local[column * n..]);
                    for (new, &old) in permuted.forward.iter().enumerate() {
                        to[new] = from[old as usize];
                    }
                }
                solve(&mut local);
                for column in 0..columns {
                    let (from, to) = (&local[column * n..], &mut rhs[column * n..]);
                    for (new, &old) in permuted.forward.iter().enumerate() {
                        to[old as usize] = from[new];
                    }
                }
            }
        }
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

    /// A grid Laplacian large enough for the supernodal factorization, with a custom ordering
    /// (AMD's with neighbours swapped at random, so it is another permutation with little more
    /// fill): the permuted copy, its refactorization and the permuted solve agree with AMD, and
    /// so do both copied factors.
    #[test]
    fn custom_ordering_agrees_with_amd_on_a_grid() {
        let side = 150u32;
        let n = (side * side) as usize;
        let grid = |scale: f64| {
            let mut t = Vec::new();
            for y in 0..side {
                for x in 0..side {
                    let i = y * side + x;
                    t.push((i, i, scale * (4.0 + 0.01 * (i % 7) as f64)));
                    if x > 0 {
                        t.push((i, i - 1, -scale));
                    }
                    if y > 0 {
                        t.push((i, i - side, -scale));
                    }
                }
            }
            matrix_from_triplets(n, &t)
        };
        let mut amd = SparseCholesky::new(&grid(1.0), CholeskyOrdering::Amd).unwrap();
        let mut shuffled = amd.symbolic.perm().unwrap().arrays().0.to_vec();
        let mut state = 3u64;
        for i in (0..n - 1).step_by(2) {
            if crate::fixtures::noise(&mut state) > 0.0 {
                shuffled.swap(i, i + 1);
            }
        }
        let mut custom =
            SparseCholesky::new(&grid(1.0), CholeskyOrdering::Custom(shuffled)).unwrap();
        let rhs: Vec<f64> = (0..2 * n).map(|i| (i % 13) as f64 - 6.0).collect();
        let (mut x, mut y) = (rhs.clone(), rhs.clone());
        amd.solve_in_place(&mut x);
        custom.solve_in_place(&mut y);
        for (a, b) in x.iter().zip(&y) {
            assert!((a - b).abs() < 1e-9, "{a} against {b}");
        }
        custom.refactor(&grid(4.0)).unwrap();
        let mut z = rhs.clone();
        custom.solve_in_place(&mut z);
        for (a, b) in x.iter().zip(&z) {
            assert!((a / 4.0 - b).abs() < 1e-9, "{a} / 4 against {b}");
        }
        // The copied factor, with AMD's and with the custom ordering, the two columns
        // interleaved row by row; this grid is large enough to be factorized by supernodes.
        use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw;
        for solver in [&amd, &custom] {
            assert!(matches!(
                solver.symbolic.raw(),
                SymbolicCholeskyRaw::Supernodal(_)
            ));
        }
        let factors = [
            (amd.take_column_factor(), 1.0),
            (custom.take_column_factor(), 4.0),
        ];
        for (factor, scale) in factors {
            let mut rows: Vec<[f64; 2]> = (0..n).map(|i| [rhs[i], rhs[n + i]]).collect();
            factor.solve_rows_in_place(&mut rows);
            for i in 0..n {
                for k in 0..2 {
                    let expected = x[k * n + i] / scale;
                    assert!((rows[i][k] - expected).abs() < 1e-9, "{i}, {k}");
                }
            }
        }
        // A small matrix, factorized simplicially.
        let small = path_laplacian(50, 1.0);
        let mut direct = SparseCholesky::new(&small, CholeskyOrdering::Amd).unwrap();
        assert!(matches!(
            direct.symbolic.raw(),
            SymbolicCholeskyRaw::Simplicial(_)
        ));
        let mut expected = vec![1.0; 50];
        direct.solve_in_place(&mut expected);
        let mut rows = vec![[1.0]; 50];
        direct.take_column_factor().solve_rows_in_place(&mut rows);
        for (row, e) in rows.iter().zip(&expected) {
            assert!((row[0] - e).abs() < 1e-9);
        }
    }

    /// A factor's values taken by its column factor are made anew by the next
    /// refactorization, and the column factors before and after solve as faer's own solve.
    #[test]
    fn taken_values_are_made_anew_when_refactored() {
        let side = 150u32; // large enough to be factorized by supernodes
        let n = (side * side) as usize;
        let grid = |scale: f64| {
            let mut t = Vec::new();
            for i in 0..side * side {
                t.push((i, i, scale * 4.5));
                if i % side > 0 {
                    t.push((i, i - 1, -scale));
                }
                if i >= side {
                    t.push((i, i - side, -scale));
                }
            }
            matrix_from_triplets(n, &t)
        };
        let mut solver = SparseCholesky::new(&grid(1.0), CholeskyOrdering::Amd).unwrap();
        assert!(matches!(
            solver.symbolic.raw(),
            faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Supernodal(_)
        ));
        let mut expected: Vec<f64> = (0..n).map(|i| (i % 5) as f64).collect();
        solver.solve_in_place(&mut expected);
        let taken = solver.take_column_factor();
        solver.refactor(&grid(2.0)).unwrap();
        let again = solver.take_column_factor();
        for (factor, scale) in [(taken, 1.0), (again, 2.0)] {
            let mut rows: Vec<[f64; 1]> = (0..n).map(|i| [(i % 5) as f64]).collect();
            factor.solve_rows_in_place(&mut rows);
            for (row, e) in rows.iter().zip(&expected) {
                assert!(
                    (row[0] * scale - e).abs() < 1e-9,
                    "{} against {e}",
                    row[0] * scale
                );
            }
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
