//! A Cholesky factor kept in plain column blocks, for methods that back-substitute the same
//! factor many times (ARAP's hundred global steps, the spectral conformal map's inverse
//! iterations) and for LSCM's boundary Schur complement.
//!
//! Why: a mesh Laplacian's factor has thousands of supernodes of a few columns each, and
//! faer's supernodal solve spends most of its time on per-supernode dense-kernel overhead
//! rather than arithmetic (1.6 ms for two right-hand sides on camelhead's 11k-vertex
//! Laplacian). Column by column, with the right-hand sides interleaved so that each factor
//! entry is loaded once for all of them, the same solve does the same arithmetic with no
//! overhead.
//!
//! A supernodal factor's values are taken as faer wrote them (each supernode a dense block
//! of its columns over its rows), not copied: copying them into compressed columns was a
//! fifth of an LSCM first solve, most of it the page faults of writing megabytes of fresh
//! memory. Only the supernodes' small index arrays are copied. A simplicial factor (small
//! matrices) is copied into blocks of one column.

use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw;

/// Columns `first..first + width` of `L`, stored as faer stores a supernode: column `j` is
/// `height = width + rows_len` values from `values_start + j · height`, the first `width` on
/// the rows `first..first + width` (the diagonal at `j`, the ones above it unused), then the
/// rows `rows[rows_start..][..rows_len]`.
#[derive(Clone, Copy, Debug)]
struct Block {
    first: usize,
    width: usize,
    rows_start: usize,
    rows_len: usize,
    values_start: usize,
}

impl Block {
    fn height(&self) -> usize {
        self.width + self.rows_len
    }
}

/// `P A Pᵀ = L Lᵀ` with `L` stored in column blocks and its diagonal inverted beside them.
pub struct ColumnFactor {
    /// `forward[new] = old`, or empty for the identity.
    forward: Vec<u32>,
    inverse_diagonal: Vec<f64>,
    blocks: Vec<Block>,
    rows: Vec<u32>,
    values: Vec<f64>,
}

impl ColumnFactor {
    /// From the numeric factor `values` of `symbolic` (supernodal: taken as is; simplicial:
    /// copied).
    pub(super) fn new(
        symbolic: &faer::sparse::linalg::cholesky::SymbolicCholesky<u32>,
        values: Vec<f64>,
        forward: Option<&[u32]>,
    ) -> Self {
        let n = symbolic.nrows();
        let (blocks, rows, values) = match symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(s) => {
                let (begin, end) = (s.supernode_begin(), s.supernode_end());
                let blocks = (0..begin.len())
                    .map(|k| Block {
                        first: begin[k] as usize,
                        width: (end[k] - begin[k]) as usize,
                        rows_start: s.col_ptr_for_row_idx()[k] as usize,
                        rows_len: s.nnz_per_super()[k] as usize,
                        values_start: s.col_ptr_for_val()[k] as usize,
                    })
                    .collect();
                (blocks, s.row_idx().to_vec(), values)
            }
            SymbolicCholeskyRaw::Simplicial(s) => {
                let (ptr, row_idx) = (s.col_ptr(), s.row_idx());
                let mut blocks = Vec::with_capacity(n);
                let mut rows = Vec::with_capacity(row_idx.len());
                let mut copied = Vec::with_capacity(values.len());
                for c in 0..n {
                    let range = ptr[c] as usize..ptr[c + 1] as usize;
                    let diagonal = range.clone().find(|&k| row_idx[k] as usize == c);
                    let block = Block {
                        first: c,
                        width: 1,
                        rows_start: rows.len(),
                        rows_len: 0,
                        values_start: copied.len(),
                    };
                    copied.push(diagonal.map_or(0.0, |k| values[k]));
                    for k in range {
                        if row_idx[k] as usize > c {
                            rows.push(row_idx[k]);
                            copied.push(values[k]);
                        }
                    }
                    blocks.push(Block {
                        rows_len: rows.len() - block.rows_start,
                        ..block
                    });
                }
                (blocks, rows, copied)
            }
        };
        let mut inverse_diagonal = vec![0.0; n];
        for block in &blocks {
            for j in 0..block.width {
                inverse_diagonal[block.first + j] =
                    1.0 / values[block.values_start + j * block.height() + j];
            }
        }
        Self {
            forward: forward.map(<[u32]>::to_vec).unwrap_or_default(),
            inverse_diagonal,
            blocks,
            rows,
            values,
        }
    }

    pub fn size(&self) -> usize {
        self.inverse_diagonal.len()
    }

    /// Non-zeros of `L`.
    pub fn nonzeros(&self) -> usize {
        self.blocks
            .iter()
            .map(|b| b.width * (b.width + 1) / 2 + b.width * b.rows_len)
            .sum()
    }

    /// Column `j` of `block`: its entries below the diagonal, as (row, value), the block's own
    /// rows first.
    fn below_diagonal(&self, block: &Block, j: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let column = &self.values[block.values_start + j * block.height()..][..block.height()];
        let first = block.first;
        let own = (j + 1..block.width).map(move |i| (first + i, column[i]));
        let rows = &self.rows[block.rows_start..][..block.rows_len];
        let others = rows
            .iter()
            .zip(&column[block.width..])
            .map(|(&r, &l)| (r as usize, l));
        own.chain(others)
    }

    /// `L_TT L_TTᵀ` for the trailing block `T` of the last `count` columns (in the factor's
    /// order), dense and row-major. When `T` was ordered last, it is the Schur complement of
    /// the rest of the matrix on `T`.
    pub fn trailing_gram(&self, count: usize) -> Vec<f64> {
        let first = self.size() - count;
        let mut block = vec![0.0; count * count]; // L_TT, row-major
        for b in self.blocks.iter().filter(|b| b.first + b.width > first) {
            for j in (0..b.width).filter(|&j| b.first + j >= first) {
                let c = b.first + j - first;
                block[c * count + c] = 1.0 / self.inverse_diagonal[b.first + j];
                for (r, l) in self.below_diagonal(b, j) {
                    block[(r - first) * count + c] = l;
                }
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
        for block in &self.blocks {
            let height = block.height();
            let rows = &self.rows[block.rows_start..][..block.rows_len];
            for j in 0..block.width {
                let c = block.first + j;
                if x[c].iter().all(|&v| v == 0.0) {
                    continue;
                }
                let scale = self.inverse_diagonal[c];
                let xc = x[c].map(|v| v * scale);
                x[c] = xc;
                let column = &self.values[block.values_start + j * height..][..height];
                for (i, &l) in column.iter().enumerate().take(block.width).skip(j + 1) {
                    let xr = &mut x[block.first + i];
                    for k in 0..K {
                        xr[k] -= l * xc[k];
                    }
                }
                for (&r, &l) in rows.iter().zip(&column[block.width..]) {
                    let xr = &mut x[r as usize];
                    for k in 0..K {
                        xr[k] -= l * xc[k];
                    }
                }
            }
        }
        // Lᵀ x = y, columns in reverse.
        for block in self.blocks.iter().rev() {
            let height = block.height();
            let rows = &self.rows[block.rows_start..][..block.rows_len];
            for j in (0..block.width).rev() {
                let c = block.first + j;
                let column = &self.values[block.values_start + j * height..][..height];
                let mut xc = x[c];
                for (i, &l) in column.iter().enumerate().take(block.width).skip(j + 1) {
                    let xr = x[block.first + i];
                    for k in 0..K {
                        xc[k] -= l * xr[k];
                    }
                }
                for (&r, &l) in rows.iter().zip(&column[block.width..]) {
                    let xr = x[r as usize];
                    for k in 0..K {
                        xc[k] -= l * xr[k];
                    }
                }
                let scale = self.inverse_diagonal[c];
                x[c] = xc.map(|v| v * scale);
            }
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
