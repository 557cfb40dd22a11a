//! Fill-reducing orderings computed on a mesh's vertex graph rather than on the system matrix.
//!
//! Methods with two unknowns per vertex (u and v) have a system whose pattern is the vertex
//! graph with every vertex doubled. Running AMD on the vertex graph (half the size, a quarter of
//! the non-zeros) and expanding it is faster than AMD on the matrix, and lets each method choose
//! how u and v are laid out in the elimination order.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::amd;
use faer::sparse::{SymbolicSparseColMat, SymbolicSparseColMatRef};

use super::SolveError;

/// AMD ordering (`order[new] = old`) of the graph whose vertices are the `m` unknowns
/// `index[v]` of the mesh vertices (`u32::MAX` for vertices that are not unknowns) and whose
/// edges are the triangles' edges between unknowns.
pub fn vertex_graph_amd(
    triangles: &[[u32; 3]],
    index: &[u32],
    m: usize,
) -> Result<Vec<u32>, SolveError> {
    // The lower triangle of the graph's pattern (with the diagonal), by a counting sort on
    // the column, then a sort of each (short) column: AMD reads the pattern of A + Aᵀ.
    let edge = |tri: &[u32; 3], k: usize| {
        let (a, b) = (index[tri[k] as usize], index[tri[(k + 1) % 3] as usize]);
        (a != u32::MAX && b != u32::MAX).then(|| (a.max(b), a.min(b)))
    };
    let mut col_ptr = vec![0u32; m + 1];
    for c in 0..m {
        col_ptr[c + 1] = 1;
    }
    for tri in triangles {
        for k in 0..3 {
            if let Some((_, col)) = edge(tri, k) {
                col_ptr[col as usize + 1] += 1;
            }
        }
    }
    for c in 0..m {
        col_ptr[c + 1] += col_ptr[c];
    }
    let mut fill: Vec<u32> = col_ptr[..m].to_vec();
    let mut rows = vec![0u32; col_ptr[m] as usize];
    for c in 0..m {
        rows[fill[c] as usize] = c as u32;
        fill[c] += 1;
    }
    for tri in triangles {
        for k in 0..3 {
            if let Some((row, col)) = edge(tri, k) {
                rows[fill[col as usize] as usize] = row;
                fill[col as usize] += 1;
            }
        }
    }
    // Each column sorted and its repeats (an edge of two triangles) dropped, in place.
    let mut compact_ptr = vec![0u32; m + 1];
    let mut kept = 0;
    for c in 0..m {
        let column = &mut rows[col_ptr[c] as usize..col_ptr[c + 1] as usize];
        column.sort_unstable();
        let mut previous = u32::MAX;
        for i in col_ptr[c] as usize..col_ptr[c + 1] as usize {
            let row = rows[i];
            if row != previous {
                rows[kept] = row;
                kept += 1;
                previous = row;
            }
        }
        compact_ptr[c + 1] = kept as u32;
    }
    rows.truncate(kept);
    let pattern = SymbolicSparseColMat::<u32>::new_checked(m, m, compact_ptr, None, rows);
    amd_of_pattern(pattern.as_ref())
}

/// AMD ordering (`order[new] = old`) for the pattern of `A + Aᵀ`, where `a` has sorted rows
/// in each column and no repeats (a lower triangle is enough).
pub fn amd_of_pattern(a: SymbolicSparseColMatRef<'_, u32>) -> Result<Vec<u32>, SolveError> {
    let m = a.nrows();
    let nnz = a.row_idx().len();
    let mut order = vec![0u32; m];
    let mut inverse = vec![0u32; m];
    let mut buffer = MemBuffer::new(amd::order_scratch::<u32>(m, nnz));
    amd::order(
        &mut order,
        &mut inverse,
        a,
        amd::Control::default(),
        MemStack::new(&mut buffer),
    )
    .map_err(|e| SolveError::Internal(format!("{e:?}")))?;
    Ok(order)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_every_unknown_once_and_skips_the_others() {
        // A strip of four triangles over six vertices; vertex 2 is not an unknown.
        let triangles = [[0, 1, 3], [1, 4, 3], [1, 2, 4], [2, 5, 4]];
        let index = [0, 1, u32::MAX, 2, 3, 4];
        let mut order = vertex_graph_amd(&triangles, &index, 5).unwrap();
        order.sort_unstable();
        assert_eq!(order, vec![0, 1, 2, 3, 4]);
    }
}
