//! Fixed-boundary parametrization: the boundary is pinned to a convex shape and every interior
//! vertex is placed at the weighted average of its neighbours, `Σ_j w_ij (u_i − u_j) = 0`.
//!
//! - Tutte, "How to draw a graph", 1963: uniform weights; with a convex boundary the map is a
//!   bijection (no flipped triangle).
//! - Floater, "Mean value coordinates", CAGD 2003: positive mean-value weights, also bijective,
//!   closer to conformal; not symmetric, so solved with LU.
//! - Eck et al. 1995 / Pinkall & Polthier 1993: harmonic map with cotan weights, the minimum of
//!   the Dirichlet energy; weights may be negative, and then triangles may flip.
//!
//! Inputs: a disk chart (`mesh`, `topology`) and UVs for all of its boundary vertices.
//! Output: UVs for every vertex, boundary ones as given.

use std::time::Instant;

use glam::DVec2;

use super::boundary::{BoundaryShape, BoundarySpacing, map_boundary};
use super::{Diagnostics, ParamError, ParamResult, disk_boundary, elapsed_ms, relative_residual};
use crate::linalg::operators::{
    EdgeWeights, edge_weights, negative_cotan_edges, symmetric_edge_weights,
};
use crate::linalg::{CholeskyOrdering, SparseCholesky, SparseLu, matrix_from_triplets};
use crate::mesh::{Topology, TriMesh};

/// Tutte's embedding: uniform weights, boundary on `shape`.
pub fn tutte(
    mesh: &TriMesh,
    topology: &Topology,
    shape: BoundaryShape,
    spacing: BoundarySpacing,
) -> Result<ParamResult, ParamError> {
    with_mapped_boundary(mesh, topology, EdgeWeights::Uniform, shape, spacing)
}

/// Floater's mean-value parametrization, boundary on `shape`.
pub fn mean_value(
    mesh: &TriMesh,
    topology: &Topology,
    shape: BoundaryShape,
    spacing: BoundarySpacing,
) -> Result<ParamResult, ParamError> {
    with_mapped_boundary(mesh, topology, EdgeWeights::MeanValue, shape, spacing)
}

/// The harmonic (cotan-weight) map, boundary on `shape`.
pub fn harmonic(
    mesh: &TriMesh,
    topology: &Topology,
    shape: BoundaryShape,
    spacing: BoundarySpacing,
) -> Result<ParamResult, ParamError> {
    with_mapped_boundary(mesh, topology, EdgeWeights::Cotan, shape, spacing)
}

fn with_mapped_boundary(
    mesh: &TriMesh,
    topology: &Topology,
    weights: EdgeWeights,
    shape: BoundaryShape,
    spacing: BoundarySpacing,
) -> Result<ParamResult, ParamError> {
    let boundary = disk_boundary(mesh, topology)?;
    let positions: Vec<_> = boundary
        .iter()
        .map(|&v| mesh.positions[v as usize])
        .collect();
    let uvs = map_boundary(&positions, shape, spacing);
    let fixed: Vec<(u32, DVec2)> = boundary.iter().copied().zip(uvs).collect();
    fixed_boundary(mesh, topology, weights, &fixed)
}

/// Solves for the interior given UVs for the boundary vertices (`fixed`: vertex, UV).
///
/// Any set of fixed vertices works as long as every free vertex is connected to one; a planar
/// chart whose boundary is fixed at its own positions is reproduced exactly by the cotan and
/// mean-value weights (linear precision).
pub fn fixed_boundary(
    mesh: &TriMesh,
    topology: &Topology,
    weights: EdgeWeights,
    fixed: &[(u32, DVec2)],
) -> Result<ParamResult, ParamError> {
    disk_boundary(mesh, topology)?;
    let start = Instant::now();
    let n = mesh.vertex_count();
    let mut uvs = vec![DVec2::ZERO; n];
    let mut free_index = vec![u32::MAX; n];
    let mut is_fixed = vec![false; n];
    for &(v, uv) in fixed {
        if v as usize >= n {
            return Err(ParamError::PinOutOfRange {
                vertex: v,
                count: n,
            });
        }
        is_fixed[v as usize] = true;
        uvs[v as usize] = uv;
    }
    let mut free_vertices = Vec::new();
    for v in 0..n {
        if !is_fixed[v] {
            free_index[v] = free_vertices.len() as u32;
            free_vertices.push(v as u32);
        }
    }
    let m = free_vertices.len();

    // Rows of free vertices: A u = b for both coordinates (b stored column-major, u then v).
    let mut full = Vec::new();
    let mut rhs = vec![0.0; 2 * m];
    let directed: Vec<(u32, u32, f64)> = if weights.is_symmetric() {
        let per_edge = symmetric_edge_weights(mesh, topology, weights);
        topology
            .edges
            .iter()
            .zip(per_edge)
            .flat_map(|(&[i, j], w)| [(i, j, w), (j, i, w)])
            .collect()
    } else {
        edge_weights(mesh, weights)
    };
    for (i, j, w) in directed {
        let row = free_index[i as usize];
        if row == u32::MAX {
            continue;
        }
        full.push((row, row, w));
        match free_index[j as usize] {
            u32::MAX => {
                let uv = uvs[j as usize];
                rhs[row as usize] += w * uv.x;
                rhs[m + row as usize] += w * uv.y;
            }
            col => full.push((row, col, -w)),
        }
    }
    let mut diagnostics = Diagnostics {
        negative_cotan_weights: if weights == EdgeWeights::Cotan {
            negative_cotan_edges(mesh, topology)
        } else {
            0
        },
        ..Default::default()
    };
    let mut solution = rhs.clone();
    if m > 0 {
        if weights.is_symmetric() {
            let lower: Vec<_> = full.iter().copied().filter(|&(r, c, _)| r >= c).collect();
            let matrix = matrix_from_triplets(m, &lower);
            diagnostics.assembly_ms = elapsed_ms(start);
            let factor_start = Instant::now();
            let solver = SparseCholesky::new(&matrix, CholeskyOrdering::Amd)?;
            diagnostics.factorization_ms = elapsed_ms(factor_start);
            let solve_start = Instant::now();
            solver.solve_in_place(&mut solution);
            diagnostics.solve_ms = elapsed_ms(solve_start);
        } else {
            let matrix = matrix_from_triplets(m, &full);
            diagnostics.assembly_ms = elapsed_ms(start);
            let factor_start = Instant::now();
            let solver = SparseLu::new(&matrix)?;
            diagnostics.factorization_ms = elapsed_ms(factor_start);
            let solve_start = Instant::now();
            solver.solve_in_place(&mut solution);
            diagnostics.solve_ms = elapsed_ms(solve_start);
        }
        let residual_u = relative_residual(&full, &solution[..m], &rhs[..m]);
        let residual_v = relative_residual(&full, &solution[m..], &rhs[m..]);
        diagnostics.residual = residual_u.max(residual_v);
    }
    for (k, &v) in free_vertices.iter().enumerate() {
        uvs[v as usize] = DVec2::new(solution[k], solution[m + k]);
    }
    if diagnostics.negative_cotan_weights > 0 {
        diagnostics.notes.push(format!(
            "{} edges have negative cotan weights (obtuse opposite angles); the harmonic map \
             may flip triangles there",
            diagnostics.negative_cotan_weights
        ));
    }
    Ok(ParamResult { uvs, diagnostics })
}
