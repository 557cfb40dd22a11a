//! Edge loops and straight strokes: walking a mesh along its edges the way an artist's eye
//! follows a line, for Alt+click loop selection and for seam strokes that do not zigzag.
//!
//! At each vertex the walk goes on along the edge that continues the line best:
//! - on a feature line (an edge whose faces meet at a crease), the edge with the most similar
//!   crease that keeps the direction, so a loop runs along the crease;
//! - at a vertex with four edges (a quad mesh, or quads split into triangles where the
//!   diagonals are not counted), the edge opposite the one it came in by;
//! - otherwise the straightest edge, if it turns less than [`MAX_TURN_DEGREES`].
//!
//! A stroke from one vertex to another first walks that way, taking at each vertex the edge
//! that continues the line towards the target; only when such a walk does not arrive (it
//! turns away, or grows much longer than the shortest path) does the stroke fall back to the
//! shortest edge path. On a coarse mesh the shortest path between two vertices of a straight
//! line often zigzags across its triangles; the walk does not.

use glam::DVec3;

use super::paths::EdgeGraph;
use crate::mesh::{Topology, TriMesh};

/// A loop stops where it would turn by more than this.
pub const MAX_TURN_DEGREES: f64 = 40.0;
/// An edge whose faces' normals differ by more than this is a feature (crease) edge.
const FEATURE_DEGREES: f64 = 25.0;

/// Walks for loops: the mesh, its edges and each edge's crease angle.
pub struct LoopWalker<'a> {
    mesh: &'a TriMesh,
    topology: &'a Topology,
    graph: &'a EdgeGraph,
    /// Per edge, the angle between its faces' normals in degrees ([`crease_angles`]).
    crease: &'a [f64],
}

/// Per edge, the angle between its two faces' normals in degrees (0 on a boundary or a
/// non-manifold edge).
pub fn crease_angles(mesh: &TriMesh, topology: &Topology) -> Vec<f64> {
    let normal = |f: u32| {
        let [a, b, c] = mesh.triangles[f as usize].map(|v| mesh.positions[v as usize]);
        (b - a).cross(c - a).normalize_or_zero()
    };
    (0..topology.edges.len() as u32)
        .map(|e| match topology.edge_faces(e) {
            [f, g] => normal(*f)
                .dot(normal(*g))
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees(),
            _ => 0.0,
        })
        .collect()
}

impl<'a> LoopWalker<'a> {
    /// `crease`: [`crease_angles`] of the mesh.
    pub fn new(
        mesh: &'a TriMesh,
        topology: &'a Topology,
        graph: &'a EdgeGraph,
        crease: &'a [f64],
    ) -> Self {
        Self {
            mesh,
            topology,
            graph,
            crease,
        }
    }

    fn position(&self, v: u32) -> DVec3 {
        self.mesh.positions[v as usize]
    }

    fn direction(&self, from: u32, to: u32) -> DVec3 {
        (self.position(to) - self.position(from)).normalize_or_zero()
    }

    /// The edges at `v` that count for a loop: those that are not the diagonal of a quad split
    /// into two triangles (an edge whose two faces, joined, make a flat convex quad whose
    /// other edges are all shorter than it).
    fn loop_edges(&self, v: u32) -> Vec<(u32, u32)> {
        self.graph
            .neighbours(v)
            .iter()
            .copied()
            .filter(|&(_, e)| !self.is_quad_diagonal(e))
            .collect()
    }

    fn is_quad_diagonal(&self, e: u32) -> bool {
        let faces = self.topology.edge_faces(e);
        if faces.len() != 2 || self.crease[e as usize] > 1.0 {
            return false;
        }
        let length = self.graph.lengths[e as usize];
        faces.iter().all(|&f| {
            self.topology.face_edges[f as usize]
                .iter()
                .filter(|&&other| other != e)
                .all(|&other| self.graph.lengths[other as usize] < 0.9 * length)
        })
    }

    /// The edge that continues the line coming into `v` along `edge` (from vertex `from`).
    fn next_edge(&self, from: u32, v: u32, edge: u32) -> Option<(u32, u32)> {
        let incoming = self.direction(from, v);
        let candidates: Vec<(u32, u32)> = self
            .loop_edges(v)
            .into_iter()
            .filter(|&(_, e)| e != edge)
            .collect();
        let straightness = |&(w, _): &(u32, u32)| incoming.dot(self.direction(v, w));
        let min_cos = MAX_TURN_DEGREES.to_radians().cos();
        let crease = self.crease[edge as usize];
        if crease > FEATURE_DEGREES {
            // Along a crease: the most similar crease that keeps the direction.
            let along = candidates
                .iter()
                .filter(|c| self.crease[c.1 as usize] > FEATURE_DEGREES && straightness(c) > 0.3)
                .min_by(|a, b| {
                    let d = |c: &(u32, u32)| (self.crease[c.1 as usize] - crease).abs();
                    d(a).total_cmp(&d(b)).then(a.1.cmp(&b.1))
                });
            if along.is_some() {
                return along.copied();
            }
        }
        // The straightest candidate that turns less than `at_least` allows (ties: lower edge).
        let straightest = |at_least: f64| {
            candidates
                .iter()
                .copied()
                .filter(|c| straightness(c) > at_least)
                .max_by(|a, b| {
                    straightness(a)
                        .total_cmp(&straightness(b))
                        .then(b.1.cmp(&a.1))
                })
        };
        if candidates.len() == 3 {
            // Four loop edges: the one opposite the way in is the one not beside it (the
            // straightest, on any reasonable quad), accepted at a looser turn.
            return straightest(0.3);
        }
        straightest(min_cos)
    }

    /// The edge loop through `edge`: walked from both of its ends until it closes, reaches a
    /// boundary or a vertex it passed, or would turn too far. Sorted edge ids.
    pub fn edge_loop(&self, edge: u32) -> Vec<u32> {
        let [a, b] = self.topology.edges[edge as usize];
        let mut edges = vec![edge];
        let mut visited = vec![a, b];
        for (from, start) in [(a, b), (b, a)] {
            let (mut from, mut v, mut e) = (from, start, edge);
            while let Some((w, next)) = self.next_edge(from, v, e) {
                if edges.contains(&next) {
                    break;
                }
                edges.push(next);
                if visited.contains(&w) {
                    break;
                }
                visited.push(w);
                (from, v, e) = (v, w, next);
            }
        }
        edges.sort_unstable();
        edges.dedup();
        edges
    }

    /// The edges of a straight stroke from vertex `from` to vertex `to`: a walk that keeps to
    /// the line (along creases and loops first), or `None` when no such walk arrives within
    /// `1.5×` the length of `shortest` (the shortest path's length).
    pub fn straight_path(&self, from: u32, to: u32, shortest: f64) -> Option<Vec<u32>> {
        let target = self.position(to);
        let mut path = Vec::new();
        let (mut v, mut length) = (from, 0.0);
        let mut came: Option<(u32, u32)> = None;
        while v != to {
            let toward = (target - self.position(v)).normalize_or_zero();
            let here = self.position(v).distance(target);
            let score = |&(w, e): &(u32, u32)| {
                let d = self.direction(v, w).dot(toward);
                // Continuing a crease or a loop counts as much as pointing at the target.
                let continues = came.and_then(|(p, pe)| self.next_edge(p, v, pe)) == Some((w, e));
                d + if continues { 0.15 } else { 0.0 }
            };
            let best = self
                .graph
                .neighbours(v)
                .iter()
                .copied()
                .filter(|&(w, _)| self.position(w).distance(target) < here)
                .max_by(|a, b| score(a).total_cmp(&score(b)).then(b.1.cmp(&a.1)))?;
            if score(&best) < 0.7 {
                return None;
            }
            length += self.graph.lengths[best.1 as usize];
            if length > 1.5 * shortest + 1e-12 {
                return None;
            }
            path.push(best.1);
            came = Some((v, best.1));
            v = best.0;
        }
        Some(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An `n × n` grid of unit quads, split into triangles by alternating diagonals.
    fn grid(n: u32) -> TriMesh {
        let size = n as f64;
        crate::fixtures::grid(n as usize, |s, t| DVec3::new(size * s, size * t, 0.0))
    }

    #[test]
    fn a_loop_on_split_quads_runs_straight_across_and_skips_the_diagonals() {
        let mesh = grid(6);
        let topology = Topology::build(&mesh);
        let graph = EdgeGraph::new(&mesh, &topology);
        let crease = crease_angles(&mesh, &topology);
        let walker = LoopWalker::new(&mesh, &topology, &graph, &crease);
        let id = |x: u32, y: u32| y * 7 + x;
        let edge = topology.find_edge(id(2, 3), id(3, 3)).unwrap();
        let got = walker.edge_loop(edge);
        let mut row: Vec<u32> = (0..6)
            .map(|x| topology.find_edge(id(x, 3), id(x + 1, 3)).unwrap())
            .collect();
        row.sort_unstable();
        assert_eq!(got, row);
    }

    #[test]
    fn a_stroke_along_a_row_follows_it_where_the_shortest_path_may_zigzag() {
        let mesh = grid(6);
        let topology = Topology::build(&mesh);
        let graph = EdgeGraph::new(&mesh, &topology);
        let crease = crease_angles(&mesh, &topology);
        let walker = LoopWalker::new(&mesh, &topology, &graph, &crease);
        let id = |x: u32, y: u32| y * 7 + x;
        let path = walker.straight_path(id(0, 2), id(5, 2), 5.0).unwrap();
        assert_eq!(path.len(), 5);
        for e in path {
            let [a, b] = topology.edges[e as usize];
            assert_eq!((a / 7, b / 7), (2, 2), "edge {a}-{b} leaves the row");
        }
        // A walk much longer than the shortest path is refused.
        assert!(walker.straight_path(id(0, 2), id(5, 2), 3.0).is_none());
    }
}
