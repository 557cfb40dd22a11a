//! Least squares conformal maps with pinned vertices.
//!
//! Lévy, Petitjean, Ray, Maillot, "Least squares conformal maps for automatic texture atlas
//! generation", SIGGRAPH 2002; in the form of Desbrun, Meyer, Alliez 2002: the conformal energy
//! is the Dirichlet energy of (u, v) minus the signed UV area, `E_C = ½ xᵀ H x`, minimised with
//! at least two pinned vertices. The solution is unique, invariant to a similarity of the pins,
//! and independent of the mesh resolution.
//!
//! Inputs: a disk chart and pins (vertex, UV); with fewer than two pins, two boundary vertices
//! far apart are chosen and reported. Output: UVs of every vertex, pins exactly where given.
//!
//! [`LscmSolver`] keeps the factorization of the free block `H_ff`: moving pins (same pinned
//! vertices, new UVs) is a sparse product and a back-substitution, `H_ff x_f = −H_fp x_p`.

use std::time::Instant;

use glam::DVec2;

use super::lscm_boundary::BoundarySchur;
pub use super::lscm_boundary::forget_kept_analyses;
use super::{
    Diagnostics, ParamError, ParamResult, Pin, boundary_half_edges, disk_boundary, elapsed_ms,
};
use crate::linalg::operators::{conformal_energy_triplets, conformal_energy_triplets_weighted};
use crate::linalg::ordering::vertex_graph_amd;
use crate::linalg::{
    CholeskyOrdering, SparseCholesky, SparseMatrix, matrix_from_triplets,
    matrix_from_triplets_rect, multiply_add,
};
use crate::mesh::{ChartVertexId, Topology, TriMesh};

/// How the free unknowns are ordered for the factorization.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LscmOrdering {
    /// Through the boundary's Schur complement (`lscm_boundary`): one factorization of the
    /// Laplacian, boundary last, and a dense system on the boundary; for charts whose
    /// boundary is short for their size. The others factor the whole matrix in the vertex
    /// graph's AMD order, expanded to u and v run by run (`expanded_run_by_run`).
    #[default]
    BoundarySchur,
    /// AMD on the full 2n × 2n matrix. It finds for itself that interior u and v are not
    /// coupled, and orders the boundary's unknowns where they fill least.
    FullMatrix,
    /// AMD on the vertex graph, expanded blockwise: interior u's, interior v's, then the
    /// boundary's unknowns. The boundary block ends up dense: fine for a short boundary, but
    /// segmentation charts have long ones (one of 5,368 faces factored in 78 ms), and the
    /// solve stage of a 345k-face armadillo in charts took 24 s with it instead of 3.5 s.
    VertexGraph,
}

/// The factored free block `H_ff`.
enum Factorization {
    Whole(Box<SparseCholesky>),
    Boundary(BoundarySchur),
}

/// A factorized LSCM system for a fixed chart and a fixed set of pinned vertices.
pub struct LscmSolver {
    vertex_count: usize,
    pinned_vertices: Vec<u32>,
    /// For each vertex, its index among the free vertices, or `u32::MAX` when pinned.
    free_index: Vec<u32>,
    factor: Factorization,
    /// `H_fp`: free unknowns × pinned unknowns (2 per pin, u then v).
    coupling: SparseMatrix,
    /// The full energy matrix `H` as triplets, for the residual.
    energy: Vec<(u32, u32, f64)>,
    pub assembly_ms: f64,
    pub factorization_ms: f64,
}

impl LscmSolver {
    /// Assembles and factorizes the system with `pinned_vertices` fixed (their UVs are given to
    /// [`Self::solve`]). Needs at least two pins.
    pub fn new(
        mesh: &TriMesh,
        topology: &Topology,
        pinned_vertices: &[u32],
        ordering: LscmOrdering,
    ) -> Result<Self, ParamError> {
        Self::with_edge_weights(mesh, topology, pinned_vertices, ordering, None)
    }

    /// [`Self::new`] with the cotan edge weights given (from angles other than the surface's:
    /// the angle-based LSCM of ABF++), or computed from the surface when `None`.
    pub fn with_edge_weights(
        mesh: &TriMesh,
        topology: &Topology,
        pinned_vertices: &[u32],
        ordering: LscmOrdering,
        edge_weights: Option<&[f64]>,
    ) -> Result<Self, ParamError> {
        disk_boundary(mesh, topology)?;
        let start = Instant::now();
        let n = mesh.vertex_count();
        let mut pin_slot = vec![u32::MAX; n];
        for (slot, &v) in pinned_vertices.iter().enumerate() {
            if v as usize >= n {
                return Err(ParamError::PinOutOfRange {
                    vertex: v,
                    count: n,
                });
            }
            if pin_slot[v as usize] != u32::MAX {
                return Err(ParamError::DuplicatePin(v));
            }
            pin_slot[v as usize] = slot as u32;
        }
        let mut free_index = vec![u32::MAX; n];
        let mut free_count = 0u32;
        for v in 0..n {
            if pin_slot[v] == u32::MAX {
                free_index[v] = free_count;
                free_count += 1;
            }
        }
        let m = free_count as usize;
        let boundary = boundary_half_edges(topology);
        let h = match edge_weights {
            Some(weights) => conformal_energy_triplets_weighted(mesh, topology, &boundary, weights),
            None => conformal_energy_triplets(mesh, topology, &boundary),
        };
        let mut free_block = Vec::with_capacity(h.len() / 2 + m);
        let mut coupling = Vec::new();
        for &(row, col, value) in &h {
            let (rv, cv) = ((row / 2) as usize, (col / 2) as usize);
            let Some(r) = (free_index[rv] != u32::MAX).then(|| 2 * free_index[rv] + row % 2) else {
                continue;
            };
            if free_index[cv] != u32::MAX {
                let c = 2 * free_index[cv] + col % 2;
                if r >= c {
                    free_block.push((r, c, value));
                }
            } else {
                coupling.push((r, 2 * pin_slot[cv] + col % 2, value));
            }
        }
        let coupling = matrix_from_triplets_rect(2 * m, 2 * pinned_vertices.len(), &coupling);
        let assembly_ms = elapsed_ms(start);

        let factor_start = Instant::now();
        let schur = match ordering {
            LscmOrdering::BoundarySchur => BoundarySchur::new(&free_block, m)?,
            _ => None,
        };
        let factor = match schur {
            Some(schur) => Factorization::Boundary(schur),
            None => {
                let ordering = if ordering == LscmOrdering::FullMatrix {
                    CholeskyOrdering::Amd
                } else {
                    let boundary = boundary_vertices(topology, n);
                    let (perm, free_on_boundary) =
                        free_vertex_amd(mesh, &free_index, &boundary, m)?;
                    CholeskyOrdering::Custom(if ordering == LscmOrdering::VertexGraph {
                        expanded_blockwise(&perm, &free_on_boundary)
                    } else {
                        expanded_run_by_run(&perm, &free_on_boundary)
                    })
                };
                let free_matrix = matrix_from_triplets(2 * m, &free_block);
                Factorization::Whole(Box::new(SparseCholesky::new(&free_matrix, ordering)?))
            }
        };
        Ok(Self {
            vertex_count: n,
            pinned_vertices: pinned_vertices.to_vec(),
            free_index,
            factor,
            coupling,
            energy: h,
            assembly_ms,
            factorization_ms: elapsed_ms(factor_start),
        })
    }

    /// Non-zeros stored in the Cholesky factor (a measure of fill-in).
    pub fn factor_len(&self) -> usize {
        match &self.factor {
            Factorization::Whole(factor) => factor.factor_len(),
            Factorization::Boundary(schur) => schur.factor_len(),
        }
    }

    /// ‖∇E_C at the free unknowns‖ relative to the size of its terms: zero at the minimiser.
    pub fn residual(&self, uvs: &[DVec2]) -> f64 {
        let x: Vec<f64> = uvs.iter().flat_map(|uv| [uv.x, uv.y]).collect();
        let mut gradient = vec![0.0; x.len()];
        let mut scale = vec![0.0; x.len()];
        for &(r, c, v) in &self.energy {
            gradient[r as usize] += v * x[c as usize];
            scale[r as usize] += (v * x[c as usize]).abs();
        }
        let free_norm = |values: &[f64]| {
            let free = values
                .iter()
                .enumerate()
                .filter(|(dof, _)| self.free_index[dof / 2] != u32::MAX);
            free.map(|(_, x)| x * x).sum::<f64>().sqrt()
        };
        free_norm(&gradient) / free_norm(&scale).max(1e-300)
    }

    pub fn pinned_vertices(&self) -> &[u32] {
        &self.pinned_vertices
    }

    /// UVs of every vertex for pins at `pin_uvs` (same order as the pinned vertices given to
    /// [`Self::new`]): one sparse product and one back-substitution.
    pub fn solve(&self, pin_uvs: &[DVec2]) -> Vec<DVec2> {
        assert_eq!(
            pin_uvs.len(),
            self.pinned_vertices.len(),
            "one UV per pinned vertex"
        );
        let pinned: Vec<f64> = pin_uvs.iter().flat_map(|uv| [uv.x, uv.y]).collect();
        let mut rhs = vec![0.0; 2 * (self.vertex_count - self.pinned_vertices.len())];
        multiply_add(&self.coupling, &pinned, &mut rhs);
        rhs.iter_mut().for_each(|x| *x = -*x);
        match &self.factor {
            Factorization::Whole(factor) => factor.solve_in_place(&mut rhs),
            Factorization::Boundary(schur) => schur.solve_in_place(&mut rhs),
        }
        let mut uvs = vec![DVec2::ZERO; self.vertex_count];
        for v in 0..self.vertex_count {
            let f = self.free_index[v];
            if f != u32::MAX {
                uvs[v] = DVec2::new(rhs[2 * f as usize], rhs[2 * f as usize + 1]);
            }
        }
        for (&v, &uv) in self.pinned_vertices.iter().zip(pin_uvs) {
            uvs[v as usize] = uv;
        }
        uvs
    }
}

fn boundary_vertices(topology: &Topology, n: usize) -> Vec<bool> {
    let mut on_boundary = vec![false; n];
    for &v in topology.boundary_loops.iter().flatten() {
        on_boundary[v as usize] = true;
    }
    on_boundary
}

/// AMD's order of the graph of free vertices, and which free vertices are on the boundary.
fn free_vertex_amd(
    mesh: &TriMesh,
    free_index: &[u32],
    on_boundary: &[bool],
    m: usize,
) -> Result<(Vec<u32>, Vec<bool>), ParamError> {
    let perm = vertex_graph_amd(&mesh.triangles, free_index, m)?;
    let mut free_on_boundary = vec![false; m];
    for (v, &f) in free_index.iter().enumerate() {
        if f != u32::MAX {
            free_on_boundary[f as usize] = on_boundary[v];
        }
    }
    Ok((perm, free_on_boundary))
}

/// AMD's order of the free vertices ([`free_vertex_amd`]: half the unknowns and a quarter of
/// the non-zeros of AMD on the matrix), expanded to the unknowns run by run: each run of interior vertices in AMD's
/// order gives its u's, then its v's, and each boundary vertex its u and v side by side. The
/// interior u's and v's are not coupled, so this fills as AMD's order of the vertices does, and
/// the runs keep supernodes whole (u_i and v_i side by side have disjoint patterns, which split
/// every supernode: 2.4× slower than AMD on the matrix for a 160k-vertex chart).
fn expanded_run_by_run(perm: &[u32], free_on_boundary: &[bool]) -> Vec<u32> {
    let mut order = Vec::with_capacity(2 * perm.len());
    for run in
        perm.chunk_by(|&a, &b| !free_on_boundary[a as usize] && !free_on_boundary[b as usize])
    {
        if free_on_boundary[run[0] as usize] {
            order.extend(run.iter().flat_map(|&f| [2 * f, 2 * f + 1]));
        } else {
            order.extend(run.iter().map(|&f| 2 * f));
            order.extend(run.iter().map(|&f| 2 * f + 1));
        }
    }
    order
}

/// AMD's order of the free vertices ([`free_vertex_amd`]), expanded to the unknowns blockwise: the u of interior
/// vertices, then their v, then the u and v of boundary vertices (where the area term couples
/// them). Interleaving u and v per vertex instead measured 6× slower: interior u_i and v_i have
/// disjoint patterns, so no supernode can hold both.
fn expanded_blockwise(perm: &[u32], free_on_boundary: &[bool]) -> Vec<u32> {
    let interior = || {
        perm.iter()
            .copied()
            .filter(|&v| !free_on_boundary[v as usize])
    };
    let mut order: Vec<u32> = interior().map(|v| 2 * v).collect();
    order.extend(interior().map(|v| 2 * v + 1));
    order.extend(
        perm.iter()
            .filter(|&&v| free_on_boundary[v as usize])
            .flat_map(|&v| [2 * v, 2 * v + 1]),
    );
    order
}

/// Chooses two boundary vertices far apart in 3D (two sweeps of farthest-point search),
/// keeping a user pin if one was given. The new pin is placed at the 3D distance along +u, so
/// the chart comes out at its natural scale.
pub fn automatic_pins(mesh: &TriMesh, boundary: &[u32], given: &[Pin]) -> Vec<Pin> {
    let farthest_from = |from: u32| -> u32 {
        let p = mesh.positions[from as usize];
        *boundary
            .iter()
            .max_by(|&&a, &&b| {
                let da = mesh.positions[a as usize].distance_squared(p);
                let db = mesh.positions[b as usize].distance_squared(p);
                da.total_cmp(&db).then(b.cmp(&a)) // ties: the smaller index
            })
            .expect("a disk has a boundary")
    };
    let distance = |a: u32, b: u32| mesh.positions[a as usize].distance(mesh.positions[b as usize]);
    match given {
        [] => {
            let a = farthest_from(boundary[0]);
            let b = farthest_from(a);
            vec![
                Pin {
                    vertex: ChartVertexId(a),
                    uv: DVec2::ZERO,
                },
                Pin {
                    vertex: ChartVertexId(b),
                    uv: DVec2::new(distance(a, b), 0.0),
                },
            ]
        }
        [first] => {
            let b = farthest_from(first.vertex.0);
            vec![
                *first,
                Pin {
                    vertex: ChartVertexId(b),
                    uv: first.uv + DVec2::new(distance(first.vertex.0, b), 0.0),
                },
            ]
        }
        _ => given.to_vec(),
    }
}

/// LSCM on one disk chart. With fewer than two `pins`, pins are chosen by [`automatic_pins`]
/// and reported in the diagnostics.
pub fn lscm(mesh: &TriMesh, topology: &Topology, pins: &[Pin]) -> Result<ParamResult, ParamError> {
    lscm_with_edge_weights(mesh, topology, pins, None)
}

/// [`lscm`] with the cotan edge weights given (see [`LscmSolver::with_edge_weights`]).
pub(crate) fn lscm_with_edge_weights(
    mesh: &TriMesh,
    topology: &Topology,
    pins: &[Pin],
    edge_weights: Option<&[f64]>,
) -> Result<ParamResult, ParamError> {
    let boundary = disk_boundary(mesh, topology)?;
    let automatic = pins.len() < 2;
    let pins = automatic_pins(mesh, boundary, pins);
    // All pins at one point pin the chart's scale to zero: LSCM would collapse it there.
    if pins.len() >= 2 && pins.iter().all(|p| p.uv == pins[0].uv) {
        return Err(ParamError::CoincidentPins(pins.len()));
    }
    let mut notes = Vec::new();
    if automatic {
        notes.push(format!(
            "pins chosen automatically on vertices {} and {}",
            pins[0].vertex, pins[1].vertex
        ));
    }
    if let Some(uvs) = one_triangle(mesh, &pins) {
        return Ok(ParamResult {
            uvs,
            diagnostics: Diagnostics {
                pins,
                automatic_pins: automatic,
                notes,
                ..Default::default()
            },
        });
    }
    let vertices: Vec<u32> = pins.iter().map(|p| p.vertex.0).collect();
    let solver = LscmSolver::with_edge_weights(
        mesh,
        topology,
        &vertices,
        LscmOrdering::default(),
        edge_weights,
    )?;
    let solve_start = Instant::now();
    let pin_uvs: Vec<DVec2> = pins.iter().map(|p| p.uv).collect();
    let uvs = solver.solve(&pin_uvs);
    let solve_ms = elapsed_ms(solve_start);
    let residual = solver.residual(&uvs);
    Ok(ParamResult {
        uvs,
        diagnostics: Diagnostics {
            assembly_ms: solver.assembly_ms,
            factorization_ms: solver.factorization_ms,
            solve_ms,
            residual,
            pins,
            automatic_pins: automatic,
            notes,
            ..Default::default()
        },
    })
}

/// LSCM's map of a chart of one triangle with two pins, in closed form: the similarity that
/// takes the triangle laid flat to the pins, whose conformal energy is zero, LSCM's least.
/// The solve gives the same in exact arithmetic, but not in floating point for a sliver:
/// its cotangent weights grow as one over its height, and a triangle a billionth as high as
/// long came out with its third corner off by far more than its height (symmetric Dirichlet
/// 5·10¹⁵). `None` for anything else.
fn one_triangle(mesh: &TriMesh, pins: &[Pin]) -> Option<Vec<DVec2>> {
    let ([first, second], [triangle]) = (pins, mesh.triangles.as_slice()) else {
        return None;
    };
    if mesh.vertex_count() != 3 {
        return None;
    }
    let flat = &crate::param::flat_triangles::flatten_all(mesh, false)[0];
    let corner = |v: u32| triangle.iter().position(|&w| w == v);
    let (a, b) = (corner(first.vertex.0)?, corner(second.vertex.0)?);
    let (from, to) = (flat.corners[b] - flat.corners[a], second.uv - first.uv);
    if from == DVec2::ZERO {
        return None;
    }
    // As complex numbers: uv = first.uv + (to / from) · (corner − corner a).
    let ratio = DVec2::new(from.dot(to), from.perp_dot(to)) / from.length_squared();
    let mut uvs = vec![DVec2::ZERO; 3];
    for (k, &v) in triangle.iter().enumerate() {
        uvs[v as usize] = first.uv + ratio.rotate(flat.corners[k] - flat.corners[a]);
    }
    Some(uvs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures;
    use glam::DVec3;

    /// One triangle, as the solve maps it and in closed form; and a sliver a billionth as
    /// high as long, which only the closed form maps as the similarity it must be.
    #[test]
    fn one_triangle_is_mapped_by_the_similarity_its_pins_ask_for() {
        // Its third corner `height` away from the line through the first two.
        let triangle = |height: f64| {
            let long = DVec3::new(1.0, 0.2, 0.3);
            let across = DVec3::new(0.2, -1.0, 0.0).normalize();
            TriMesh {
                positions: vec![DVec3::ZERO, long, 0.4 * long + height * across],
                triangles: vec![[0, 1, 2]],
            }
        };
        let pins = [
            Pin {
                vertex: ChartVertexId(2),
                uv: DVec2::new(0.5, 0.5),
            },
            Pin {
                vertex: ChartVertexId(0),
                uv: DVec2::new(-1.0, 2.0),
            },
        ];
        let mesh = triangle(1.0);
        let closed = one_triangle(&mesh, &pins).unwrap();
        let solver = LscmSolver::with_edge_weights(
            &mesh,
            &Topology::build(&mesh),
            &[2, 0],
            LscmOrdering::default(),
            None,
        )
        .unwrap();
        let solved = solver.solve(&[pins[0].uv, pins[1].uv]);
        for (c, s) in closed.iter().zip(&solved) {
            assert!(c.distance(*s) < 1e-12, "{c} against {s}");
        }
        let sliver = triangle(1e-9);
        let result = lscm(&sliver, &Topology::build(&sliver), &[]).unwrap();
        let layout = crate::mesh::UvLayout::single_chart(&sliver, &result.uvs);
        let map = &crate::distortion::triangle_maps(&sliver, &layout)[0];
        let value = crate::distortion::Measure::SymmetricDirichlet
            .evaluate(map, crate::distortion::MeasureOptions::default());
        assert!((value - 1.0).abs() < 1e-6, "symmetric Dirichlet {value}");
        assert!(!map.flipped);
    }

    /// A chart whose boundary is too long for the Schur complement (400 vertices) is factored
    /// whole, in the vertex graph's AMD order expanded run by run: about the fill of AMD on
    /// the whole matrix, about as few supernodes (u and v side by side everywhere would give
    /// 1.56× as many), and the same map.
    #[test]
    fn a_long_boundary_factors_whole_about_as_amd_on_the_matrix_does() {
        let mesh = fixtures::cylinder_patch(100);
        let topology = Topology::build(&mesh);
        let pins = [0, 100];
        let pin_uvs = [DVec2::ZERO, DVec2::X];
        let solve = |ordering| {
            let solver = LscmSolver::new(&mesh, &topology, &pins, ordering).unwrap();
            let Factorization::Whole(factor) = &solver.factor else {
                panic!("{ordering:?} did not factor the whole matrix");
            };
            let supernodes = factor.supernodes().expect("a supernodal factor");
            (solver.solve(&pin_uvs), solver.factor_len(), supernodes)
        };
        let (amd, amd_len, amd_supernodes) = solve(LscmOrdering::FullMatrix);
        let (ours, our_len, our_supernodes) = solve(LscmOrdering::BoundarySchur);
        assert!(
            our_len * 100 <= amd_len * 115,
            "fill {our_len} against AMD's {amd_len}"
        );
        assert!(
            our_supernodes * 100 <= amd_supernodes * 110,
            "{our_supernodes} supernodes against AMD's {amd_supernodes}"
        );
        let worst = ours
            .iter()
            .zip(&amd)
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0, f64::max);
        assert!(worst < 1e-8, "{worst}");
    }
}
