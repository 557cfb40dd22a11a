//! Discrete operators on a triangle mesh: edge weights (uniform, cotan, mean value), the
//! Laplacians they define, and the LSCM conformal-energy matrix.
//!
//! References:
//! - Tutte, "How to draw a graph", 1963 (uniform weights).
//! - Pinkall & Polthier, "Computing discrete minimal surfaces and their conjugates", 1993;
//!   Eck et al., "Multiresolution analysis of arbitrary meshes", 1995 (cotan weights
//!   `cot φij + cot φji`).
//! - Floater, "Mean value coordinates", 2003 (mean-value weights).
//! - Lévy et al., "Least squares conformal maps", 2002; Desbrun et al., "Intrinsic
//!   parameterizations of surface meshes", 2002 (conformal energy = Dirichlet − area).

use glam::DVec3;

use crate::mesh::{Topology, TriMesh};

/// The weights `w_ij` of a Laplacian `Σ_j w_ij (u_i − u_j)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EdgeWeights {
    /// 1 per edge (Tutte's barycentric embedding).
    Uniform,
    /// `(cot α + cot β) / 2`, the opposite angles of the edge: the Dirichlet energy's weights.
    /// Negative for edges opposite obtuse angles summing over π.
    Cotan,
    /// Floater's `(tan(δ/2) + tan(γ/2)) / |x_i − x_j|`, δ and γ the angles at `i` beside the
    /// edge: always positive, not symmetric.
    MeanValue,
}

impl EdgeWeights {
    pub fn is_symmetric(self) -> bool {
        !matches!(self, EdgeWeights::MeanValue)
    }
}

/// Directed weights `(i, j, w_ij)`; an edge appears once per triangle side, duplicates are to be
/// summed (matrix assembly does).
pub fn edge_weights(mesh: &TriMesh, kind: EdgeWeights) -> Vec<(u32, u32, f64)> {
    let mut weights = Vec::with_capacity(6 * mesh.face_count());
    for tri in &mesh.triangles {
        let p = tri.map(|v| mesh.positions[v as usize]);
        for k in 0..3 {
            let (i, j, opposite) = ((k + 1) % 3, (k + 2) % 3, k);
            match kind {
                EdgeWeights::Uniform => {
                    // Each interior edge has two triangle sides; half from each gives 1.
                    weights.push((tri[i], tri[j], 0.5));
                    weights.push((tri[j], tri[i], 0.5));
                }
                EdgeWeights::Cotan => {
                    let w = 0.5 * cotangent(p[i] - p[opposite], p[j] - p[opposite]);
                    weights.push((tri[i], tri[j], w));
                    weights.push((tri[j], tri[i], w));
                }
                EdgeWeights::MeanValue => {
                    // The angle at corner `opposite` contributes to both edges leaving it.
                    let (a, b) = (p[i] - p[opposite], p[j] - p[opposite]);
                    let half_tan = tan_half_angle(a, b);
                    if half_tan > 0.0 {
                        weights.push((tri[opposite], tri[i], half_tan / a.length()));
                        weights.push((tri[opposite], tri[j], half_tan / b.length()));
                    }
                }
            }
        }
    }
    if kind == EdgeWeights::Uniform {
        // A boundary edge has one side only; give it weight 1 too.
        let mut sorted: Vec<(u32, u32)> = weights.iter().map(|&(i, j, _)| (i, j)).collect();
        sorted.sort_unstable();
        return sorted
            .chunk_by(|a, b| a == b)
            .map(|group| (group[0].0, group[0].1, 1.0))
            .collect();
    }
    weights
}

/// Symmetric weights (uniform or cotan) per undirected edge of `topology`, summed over the
/// edge's faces: one value per edge id. Cheaper to assemble from than directed triplets.
pub fn symmetric_edge_weights(mesh: &TriMesh, topology: &Topology, kind: EdgeWeights) -> Vec<f64> {
    assert!(
        kind.is_symmetric(),
        "mean-value weights are directed: use edge_weights"
    );
    let mut weights = vec![0.0; topology.edges.len()];
    if kind == EdgeWeights::Uniform {
        weights.fill(1.0);
        return weights;
    }
    for (face, tri) in mesh.triangles.iter().enumerate() {
        let p = tri.map(|v| mesh.positions[v as usize]);
        for side in 0..3 {
            let edge = topology.face_edges[face][side];
            if edge == crate::mesh::NO_EDGE {
                continue;
            }
            let opposite = (side + 2) % 3;
            weights[edge as usize] +=
                0.5 * cotangent(p[side] - p[opposite], p[(side + 1) % 3] - p[opposite]);
        }
    }
    weights
}

/// Largest |cot| used: a zero-area triangle would give an infinite weight and poison the
/// whole solve; clamped, it behaves as a very stiff but finite spring.
const MAX_COTANGENT: f64 = 1e5;

/// cot of the angle between `a` and `b`, clamped to ±[`MAX_COTANGENT`] (0 for a zero vector).
pub fn cotangent(a: DVec3, b: DVec3) -> f64 {
    let sine = a.cross(b).length();
    let cosine = a.dot(b);
    if sine == 0.0 {
        return if cosine == 0.0 {
            0.0
        } else {
            MAX_COTANGENT.copysign(cosine)
        };
    }
    (cosine / sine).clamp(-MAX_COTANGENT, MAX_COTANGENT)
}

/// tan(θ/2) of the angle θ between `a` and `b`: sin θ / (1 + cos θ), stable for small θ;
/// 0 for a zero vector (a degenerate corner contributes nothing).
fn tan_half_angle(a: DVec3, b: DVec3) -> f64 {
    let (la, lb) = (a.length(), b.length());
    let denominator = la * lb + a.dot(b);
    if la == 0.0 || lb == 0.0 || denominator <= 0.0 {
        return 0.0;
    }
    a.cross(b).length() / denominator
}

/// Counts undirected edges whose summed cotan weight is negative (the lecture's "not always
/// legal": the harmonic map may flip triangles there).
pub fn negative_cotan_edges(mesh: &TriMesh, topology: &Topology) -> usize {
    symmetric_edge_weights(mesh, topology, EdgeWeights::Cotan)
        .iter()
        .filter(|&&w| w < 0.0)
        .count()
}

/// The conformal energy `E_C(u, v) = E_D(u) + E_D(v) − A(u, v)` as a quadratic form
/// `E_C = ½ xᵀ H x` over `x = (u_0, v_0, u_1, v_1, …)` (unknowns interleaved per vertex).
///
/// `E_D` uses the cotan Laplacian; the signed UV area `A` is `½ Σ (u_i v_j − u_j v_i)` over the
/// boundary half-edges `i → j`, so it couples `u` and `v` at boundary vertices only. Returns the
/// full symmetric triplets of `H` (duplicates to be summed).
pub fn conformal_energy_triplets(
    mesh: &TriMesh,
    topology: &Topology,
    boundary_half_edges: &[(u32, u32)],
) -> Vec<(u32, u32, f64)> {
    let weights = symmetric_edge_weights(mesh, topology, EdgeWeights::Cotan);
    conformal_energy_triplets_weighted(mesh, topology, boundary_half_edges, &weights)
}

/// [`conformal_energy_triplets`] with the Dirichlet part's edge weights given (½ Σ cot of the
/// angles opposite each edge): the conformal energy depends on the triangles' angles only, so
/// angles from elsewhere (ABF++) give the angle-based LSCM.
pub fn conformal_energy_triplets_weighted(
    mesh: &TriMesh,
    topology: &Topology,
    boundary_half_edges: &[(u32, u32)],
    weights: &[f64],
) -> Vec<(u32, u32, f64)> {
    let mut diagonal = vec![0.0; 2 * mesh.vertex_count()];
    let mut triplets =
        Vec::with_capacity(4 * weights.len() + diagonal.len() + 4 * boundary_half_edges.len());
    for (&[i, j], &w) in topology.edges.iter().zip(weights) {
        for axis in 0..2 {
            let (a, b) = (2 * i + axis, 2 * j + axis);
            triplets.push((a, b, -w));
            triplets.push((b, a, -w));
            diagonal[a as usize] += w;
            diagonal[b as usize] += w;
        }
    }
    triplets.extend(
        diagonal
            .iter()
            .enumerate()
            .map(|(d, &w)| (d as u32, d as u32, w)),
    );
    for &(i, j) in boundary_half_edges {
        let (ui, vi, uj, vj) = (2 * i, 2 * i + 1, 2 * j, 2 * j + 1);
        // −A: −½(u_i v_j − u_j v_i) = ½ xᵀ(−K)x with K symmetric, ½ on (u_i, v_j).
        triplets.push((ui, vj, -0.5));
        triplets.push((vj, ui, -0.5));
        triplets.push((uj, vi, 0.5));
        triplets.push((vi, uj, 0.5));
    }
    triplets
}

#[cfg(test)]
mod tests {
    use super::*;

    fn right_triangle() -> TriMesh {
        TriMesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]])
    }

    #[test]
    fn cotan_weights_of_a_right_triangle() {
        let w = edge_weights(&right_triangle(), EdgeWeights::Cotan);
        // Edge 1-2 is opposite the right angle: cot 90° = 0. Edges 0-1 and 0-2 are opposite 45°.
        let get = |a, b| {
            w.iter()
                .filter(|e| e.0 == a && e.1 == b)
                .map(|e| e.2)
                .sum::<f64>()
        };
        assert!(get(1, 2).abs() < 1e-15);
        assert!((get(0, 1) - 0.5).abs() < 1e-15);
        assert!((get(0, 2) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn uniform_weights_are_one_per_directed_edge() {
        let w = edge_weights(&right_triangle(), EdgeWeights::Uniform);
        assert_eq!(w.len(), 6);
        assert!(w.iter().all(|e| e.2 == 1.0));
    }

    #[test]
    fn mean_value_weights_of_an_equilateral_corner() {
        let mesh = TriMesh::new(
            vec![
                DVec3::ZERO,
                DVec3::X,
                DVec3::new(0.5, 3f64.sqrt() / 2.0, 0.0),
            ],
            vec![[0, 1, 2]],
        );
        let w = edge_weights(&mesh, EdgeWeights::MeanValue);
        let expected = (30f64.to_radians()).tan();
        assert!(w.iter().all(|e| (e.2 - expected).abs() < 1e-12));
    }

    #[test]
    fn conformal_energy_vanishes_on_the_identity_map() {
        // For a planar mesh, (u, v) = (x, y) is conformal: E_C = 0, i.e. xᵀ H x = 0.
        let mesh = TriMesh::new(
            vec![
                DVec3::ZERO,
                DVec3::X,
                DVec3::new(1.0, 1.0, 0.0),
                DVec3::Y,
                DVec3::new(0.4, 0.5, 0.0),
            ],
            vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]],
        );
        let boundary = [(0, 1), (1, 2), (2, 3), (3, 0)];
        let h = conformal_energy_triplets(&mesh, &Topology::build(&mesh), &boundary);
        let x: Vec<f64> = mesh.positions.iter().flat_map(|p| [p.x, p.y]).collect();
        let energy: f64 = h
            .iter()
            .map(|&(r, c, v)| x[r as usize] * v * x[c as usize])
            .sum();
        assert!(energy.abs() < 1e-12, "{energy}");
        // A reflection is anti-conformal: E_C = 2 · area (area 1).
        let y: Vec<f64> = mesh.positions.iter().flat_map(|p| [p.x, -p.y]).collect();
        let energy: f64 = h
            .iter()
            .map(|&(r, c, v)| y[r as usize] * v * y[c as usize])
            .sum();
        assert!((0.5 * energy - 2.0).abs() < 1e-12, "{energy}");
    }
}
