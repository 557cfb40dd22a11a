//! Fill-reducing orderings computed on a mesh's vertex graph rather than on the system matrix.
//!
//! Methods with two unknowns per vertex (u and v) have a system whose pattern is the vertex
//! graph with every vertex doubled. Running AMD on the vertex graph (half the size, a quarter of
//! the non-zeros) and expanding it is faster than AMD on the matrix, and lets each method choose
//! how u and v are laid out in the elimination order.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::SymbolicSparseColMat;
use faer::sparse::linalg::amd;

use super::SolveError;

/// AMD ordering (`order[new] = old`) of the graph whose vertices are the `m` unknowns
/// `index[v]` of the mesh vertices (`u32::MAX` for vertices that are not unknowns) and whose
/// edges are the triangles' edges between unknowns.
pub fn vertex_graph_amd(
    triangles: &[[u32; 3]],
    index: &[u32],
    m: usize,
) -> Result<Vec<u32>, SolveError> {
    let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(6 * triangles.len() + m);
    for tri in triangles {
        for k in 0..3 {
            let (a, b) = (index[tri[k] as usize], index[tri[(k + 1) % 3] as usize]);
            if a != u32::MAX && b != u32::MAX {
                pairs.push((a, b));
                pairs.push((b, a));
            }
        }
    }
    pairs.extend((0..m as u32).map(|i| (i, i)));
    pairs.sort_unstable_by_key(|&(r, c)| (c, r));
    pairs.dedup();
    let mut col_ptr = vec![0u32; m + 1];
    for &(_, col) in &pairs {
        col_ptr[col as usize + 1] += 1;
    }
    for i in 0..m {
        col_ptr[i + 1] += col_ptr[i];
    }
    let row_idx: Vec<u32> = pairs.iter().map(|&(r, _)| r).collect();
    let nnz = row_idx.len();
    let pattern = SymbolicSparseColMat::<u32>::new_checked(m, m, col_ptr, None, row_idx);
    let mut order = vec![0u32; m];
    let mut inverse = vec![0u32; m];
    let mut buffer = MemBuffer::new(amd::order_scratch::<u32>(m, nnz));
    amd::order(
        &mut order,
        &mut inverse,
        pattern.as_ref(),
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
