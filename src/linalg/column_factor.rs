//! A Cholesky factor copied out of faer into plain compressed columns, for methods that
//! back-substitute the same factor many times (ARAP's hundred global steps, the spectral
//! conformal map's inverse iterations).
//!
//! Why: a mesh Laplacian's factor has thousands of supernodes of a few columns each, and
//! faer's supernodal solve spends most of its time on per-supernode dense-kernel overhead
//! rather than arithmetic (1.6 ms for two right-hand sides on camelhead's 11k-vertex
//! Laplacian). Column by column, with the right-hand sides interleaved so that each factor
//! entry is loaded once for all of them, the same solve does the same arithmetic with no
//! overhead. The copy costs one pass over the factor, once per factorization.

use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw;

/// `P A Pᵀ = L Lᵀ` with `L` stored as its diagonal (inverted) and its strictly lower part in
/// compressed columns.
pub struct ColumnFactor {
    /// `forward[new] = old`, or empty for the identity.
    forward: Vec<u32>,
    inverse_diagonal: Vec<f64>,
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    values: Vec<f64>,
}

impl ColumnFactor {
    /// Copies the numeric factor `values` of `symbolic` (supernodal or simplicial).
    pub(super) fn new(
        symbolic: &faer::sparse::linalg::cholesky::SymbolicCholesky<u32>,
        values: &[f64],
        forward: Option<&[u32]>,
    ) -> Self {
        let n = symbolic.nrows();
        let mut inverse_diagonal = vec![0.0; n];
        let mut col_ptr = vec![0u32; n + 1];
        let mut row_idx = Vec::with_capacity(values.len());
        let mut below = Vec::with_capacity(values.len());
        match symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(s) => {
                let (begin, end) = (s.supernode_begin(), s.supernode_end());
                for (k, (&first, &last)) in begin.iter().zip(end).enumerate() {
                    let (first, last) = (first as usize, last as usize);
                    let width = last - first;
                    let rows_start = s.col_ptr_for_row_idx()[k] as usize;
                    let pattern = &s.row_idx()[rows_start..][..s.nnz_per_super()[k] as usize];
                    let height = width + pattern.len();
                    let block = &values[s.col_ptr_for_val()[k] as usize..][..height * width];
                    for j in 0..width {
                        let column = &block[j * height..][..height];
                        inverse_diagonal[first + j] = 1.0 / column[j];
                        for (i, &value) in column.iter().enumerate().take(width).skip(j + 1) {
                            row_idx.push((first + i) as u32);
                            below.push(value);
                        }
                        for (&row, &value) in pattern.iter().zip(&column[width..]) {
                            row_idx.push(row);
                            below.push(value);
                        }
                        col_ptr[first + j + 1] = row_idx.len() as u32;
                    }
                }
            }
            SymbolicCholeskyRaw::Simplicial(s) => {
                let (ptr, rows) = (s.col_ptr(), s.row_idx());
                for c in 0..n {
                    for k in ptr[c] as usize..ptr[c + 1] as usize {
                        let r = rows[k] as usize;
                        if r == c {
                            inverse_diagonal[c] = 1.0 / values[k];
                        } else if r > c {
                            row_idx.push(r as u32);
                            below.push(values[k]);
                        }
                    }
                    col_ptr[c + 1] = row_idx.len() as u32;
                }
            }
        }
        Self {
            forward: forward.map(<[u32]>::to_vec).unwrap_or_default(),
            inverse_diagonal,
            col_ptr,
            row_idx,
            values: below,
        }
    }

    pub fn size(&self) -> usize {
        self.inverse_diagonal.len()
    }

    /// Non-zeros of `L`.
    pub fn nonzeros(&self) -> usize {
        self.size() + self.values.len()
    }

    /// `L_TT L_TTᵀ` for the trailing block `T` of the last `count` columns (in the factor's
    /// order), dense and row-major. When `T` was ordered last, it is the Schur complement of
    /// the rest of the matrix on `T`.
    pub fn trailing_gram(&self, count: usize) -> Vec<f64> {
        let first = self.size() - count;
        let mut block = vec![0.0; count * count]; // L_TT, row-major
        for c in first..self.size() {
            let j = c - first;
            block[j * count + j] = 1.0 / self.inverse_diagonal[c];
            let range = self.col_ptr[c] as usize..self.col_ptr[c + 1] as usize;
            for (&r, &l) in self.row_idx[range.clone()].iter().zip(&self.values[range]) {
                block[(r as usize - first) * count + j] = l;
            }
        }
        let mut gram = vec![0.0; count * count];
        for i in 0..count {
            for k in 0..=i {
                let (row_i, row_k) = (&block[i * count..][..=k], &block[k * count..][..=k]);
                let value: f64 = row_i.iter().zip(row_k).map(|(a, b)| a * b).sum();
                gram[i * count + k] = value;
                gram[k * count + i] = value;
            }
        }
        gram
    }

    /// Solves `A x = b` in place for `K` right-hand sides stored row by row (`rhs[i][k]`).
    pub fn solve_rows_in_place<const K: usize>(&self, rhs: &mut [[f64; K]]) {
        let n = self.size();
        assert_eq!(rhs.len(), n, "one row per unknown");
        let mut x: Vec<[f64; K]> = if self.forward.is_empty() {
            rhs.to_vec()
        } else {
            self.forward.iter().map(|&old| rhs[old as usize]).collect()
        };
        // L y = b, column by column. A zero column subtracts nothing and is skipped: a
        // right-hand side with few non-zeros (LSCM's pins, the boundary of `lscm_boundary`'s
        // second solve) reaches only their ancestors in the elimination tree.
        for c in 0..n {
            if x[c].iter().all(|&v| v == 0.0) {
                continue;
            }
            let scale = self.inverse_diagonal[c];
            let xc = x[c].map(|v| v * scale);
            x[c] = xc;
            let range = self.col_ptr[c] as usize..self.col_ptr[c + 1] as usize;
            for (&r, &l) in self.row_idx[range.clone()].iter().zip(&self.values[range]) {
                let xr = &mut x[r as usize];
                for k in 0..K {
                    xr[k] -= l * xc[k];
                }
            }
        }
        // Lᵀ x = y, columns in reverse.
        for c in (0..n).rev() {
            let range = self.col_ptr[c] as usize..self.col_ptr[c + 1] as usize;
            let mut xc = x[c];
            for (&r, &l) in self.row_idx[range.clone()].iter().zip(&self.values[range]) {
                let xr = x[r as usize];
                for k in 0..K {
                    xc[k] -= l * xr[k];
                }
            }
            let scale = self.inverse_diagonal[c];
            x[c] = xc.map(|v| v * scale);
        }
        if self.forward.is_empty() {
            rhs.copy_from_slice(&x);
        } else {
            for (new, &old) in self.forward.iter().enumerate() {
                rhs[old as usize] = x[new];
            }
        }
    }
}
