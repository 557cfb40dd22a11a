//! The border between the two halves of a split chart moved to the cheapest cut near it: a
//! minimum cut in the band of faces around the first border, each edge costing what cutting
//! it costs (its length, weighed by visibility when seams should hide; `seams::visibility`).
//!
//! A split in two (`segment::split_in_two`) puts the border where the two halves' fronts
//! meet, wherever that is on the surface. Here the faces farther than a few rings from that
//! border keep their half, and the faces of the band between are given to one half or the
//! other so that the border's total cost is least: a maximum flow from one half's faces to
//! the other's (Edmonds–Karp, shortest augmenting paths, deterministic since faces are taken
//! in order), and the faces the residual graph still reaches from the first half are that
//! half. The first border is one of the cuts considered, so the new one never costs more. A
//! result whose half falls apart into pieces is not used.

use std::collections::VecDeque;

use crate::mesh::{NO_EDGE, Topology};

/// Rings of faces on each side of the first border that may change half.
const BAND_RINGS: usize = 4;

/// Moves the border between the halves `half` (0 or 1, one a face of `faces`, which is
/// sorted) to the cheapest cut within the band around it; returns whether it moved.
pub fn settle_border(
    topology: &Topology,
    faces: &[u32],
    half: &mut [u32],
    seam_cost: &[f64],
) -> bool {
    let neighbours = neighbours_within(topology, faces);
    // The band: faces within BAND_RINGS rings of a face on the border.
    let mut ring = vec![usize::MAX; faces.len()];
    let mut queue = VecDeque::new();
    for i in 0..faces.len() {
        if neighbours[i].iter().any(|&(j, _)| half[j] != half[i]) {
            ring[i] = 0;
            queue.push_back(i);
        }
    }
    if queue.is_empty() {
        return false;
    }
    while let Some(i) = queue.pop_front() {
        if ring[i] == BAND_RINGS {
            continue;
        }
        for &(j, _) in &neighbours[i] {
            if ring[j] == usize::MAX {
                ring[j] = ring[i] + 1;
                queue.push_back(j);
            }
        }
    }
    let in_band = |i: usize| ring[i] != usize::MAX;
    // A half wholly inside the band has no faces to anchor it: leave the split as it is.
    for side in 0..2 {
        if !(0..faces.len()).any(|i| half[i] == side && !in_band(i)) {
            return false;
        }
    }

    // The flow network: band faces, then the source (half 0's faces beyond the band) and
    // the sink (half 1's). Arcs come in pairs (a, a ^ 1), each with the edge's cost as
    // capacity both ways.
    let band: Vec<usize> = (0..faces.len()).filter(|&i| in_band(i)).collect();
    let mut node = vec![usize::MAX; faces.len()];
    for (n, &i) in band.iter().enumerate() {
        node[i] = n;
    }
    let (source, sink) = (band.len(), band.len() + 1);
    let node_of = |i: usize| {
        if in_band(i) {
            node[i]
        } else if half[i] == 0 {
            source
        } else {
            sink
        }
    };
    let mut network = Network::new(band.len() + 2);
    for &i in &band {
        for &(j, e) in &neighbours[i] {
            // Each edge between two band faces once; every edge to a face beyond the band.
            if in_band(j) && j < i {
                continue;
            }
            network.add_edge(node_of(i), node_of(j), seam_cost[e]);
        }
    }
    let reached = network.min_cut_side(source, sink);
    let mut settled: Vec<u32> = half.to_vec();
    for &i in &band {
        settled[i] = if reached[node[i]] { 0 } else { 1 };
    }
    if settled == half || !(0..2).all(|side| connected(&neighbours, &settled, side)) {
        return false;
    }
    half.copy_from_slice(&settled);
    true
}

/// Each face's neighbours across manifold edges inside `faces` (sorted), as places in
/// `faces`, with the edge between them.
fn neighbours_within(topology: &Topology, faces: &[u32]) -> Vec<Vec<(usize, usize)>> {
    faces
        .iter()
        .map(|&f| {
            topology.face_edges[f as usize]
                .iter()
                .filter(|&&e| e != NO_EDGE && topology.edge_faces(e).len() == 2)
                .filter_map(|&e| {
                    let pair = topology.edge_faces(e);
                    let g = if pair[0] == f { pair[1] } else { pair[0] };
                    faces.binary_search(&g).ok().map(|j| (j, e as usize))
                })
                .collect()
        })
        .collect()
}

/// Whether the faces of `side` are one piece through shared edges.
fn connected(neighbours: &[Vec<(usize, usize)>], half: &[u32], side: u32) -> bool {
    let Some(start) = half.iter().position(|&h| h == side) else {
        return false;
    };
    let mut seen = vec![false; half.len()];
    seen[start] = true;
    let mut stack = vec![start];
    let mut count = 1;
    while let Some(i) = stack.pop() {
        for &(j, _) in &neighbours[i] {
            if half[j] == side && !seen[j] {
                seen[j] = true;
                count += 1;
                stack.push(j);
            }
        }
    }
    count == half.iter().filter(|&&h| h == side).count()
}

/// A flow network with undirected capacities.
struct Network {
    /// Per node, its arcs.
    arcs_of: Vec<Vec<usize>>,
    head: Vec<usize>,
    residual: Vec<f64>,
}

impl Network {
    fn new(nodes: usize) -> Self {
        Self {
            arcs_of: vec![Vec::new(); nodes],
            head: Vec::new(),
            residual: Vec::new(),
        }
    }

    fn add_edge(&mut self, a: usize, b: usize, capacity: f64) {
        if a == b {
            return;
        }
        let capacity = if capacity.is_finite() {
            capacity.max(0.0)
        } else {
            0.0
        };
        for (from, to) in [(a, b), (b, a)] {
            self.arcs_of[from].push(self.head.len());
            self.head.push(to);
            self.residual.push(capacity);
        }
    }

    /// Saturates a maximum flow from `source` to `sink`; returns which nodes the residual
    /// graph still reaches from `source` (the source's side of a minimum cut).
    fn min_cut_side(&mut self, source: usize, sink: usize) -> Vec<bool> {
        let total: f64 = self.residual.iter().sum();
        // Residuals below this count as zero, so that rounding cannot leave paths forever.
        let tiny = 1e-12 * total.max(1e-300);
        loop {
            // Shortest augmenting path by breadth-first search, arcs in insertion order.
            let mut arrived_by = vec![usize::MAX; self.arcs_of.len()];
            let mut reached = vec![false; self.arcs_of.len()];
            reached[source] = true;
            let mut queue = VecDeque::from([source]);
            while let Some(n) = queue.pop_front() {
                if n == sink {
                    break;
                }
                for &a in &self.arcs_of[n] {
                    let to = self.head[a];
                    if !reached[to] && self.residual[a] > tiny {
                        reached[to] = true;
                        arrived_by[to] = a;
                        queue.push_back(to);
                    }
                }
            }
            if !reached[sink] {
                return reached;
            }
            let mut bottleneck = f64::INFINITY;
            let mut n = sink;
            while n != source {
                let a = arrived_by[n];
                bottleneck = bottleneck.min(self.residual[a]);
                n = self.head[a ^ 1];
            }
            let mut n = sink;
            while n != source {
                let a = arrived_by[n];
                self.residual[a] -= bottleneck;
                self.residual[a ^ 1] += bottleneck;
                n = self.head[a ^ 1];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::TriMesh;

    fn border_cost(topology: &Topology, faces: &[u32], half: &[u32], cost: &[f64]) -> f64 {
        (0..topology.edges.len())
            .filter(|&e| {
                let pair = topology.edge_faces(e as u32);
                pair.len() == 2 && {
                    let (i, j) = (
                        faces.binary_search(&pair[0]).unwrap(),
                        faces.binary_search(&pair[1]).unwrap(),
                    );
                    half[i] != half[j]
                }
            })
            .map(|e| cost[e])
            .sum()
    }

    fn lengths(mesh: &TriMesh, topology: &Topology) -> Vec<f64> {
        crate::seams::visibility::edge_seam_costs(mesh, topology, 0.0)
    }

    #[test]
    fn a_zigzag_border_settles_on_the_straight_line_near_it() {
        let mesh = crate::fixtures::flat_square(24);
        let topology = Topology::build(&mesh);
        let faces: Vec<u32> = (0..mesh.face_count() as u32).collect();
        // Left and right of a wavy line around x = 0.5.
        let mut half = halves(&mesh, &faces, |m| m.x > 0.5 + 0.05 * (m.y * 25.0).sin());
        let cost = lengths(&mesh, &topology);
        let before = border_cost(&topology, &faces, &half, &cost);
        assert!(settle_border(&topology, &faces, &mut half, &cost));
        let after = border_cost(&topology, &faces, &half, &cost);
        // The straight border is 1 long; the wavy one about twice that.
        assert!(before > 1.5, "{before}");
        assert!(
            (after - 1.0).abs() < 1e-9,
            "settled on a border {after} long"
        );
        assert!(connected_halves(&topology, &faces, &half));
    }

    #[test]
    fn a_costly_stretch_is_avoided_when_a_cheap_one_is_near() {
        // On a flat square split at x = 0.5, edges near x = 0.5 cost ten times those near
        // x = 0.58: the border moves over to the cheap line.
        let mesh = crate::fixtures::flat_square(24);
        let topology = Topology::build(&mesh);
        let faces: Vec<u32> = (0..mesh.face_count() as u32).collect();
        let mut half = halves(&mesh, &faces, |m| m.x > 0.5);
        let length = lengths(&mesh, &topology);
        let cost: Vec<f64> = topology
            .edges
            .iter()
            .zip(&length)
            .map(|(&[a, b], &l)| {
                let x = 0.5 * (mesh.positions[a as usize].x + mesh.positions[b as usize].x);
                l * if (x - 0.5).abs() < 0.03 { 10.0 } else { 1.0 }
            })
            .collect();
        let before = border_cost(&topology, &faces, &half, &cost);
        assert!(settle_border(&topology, &faces, &mut half, &cost));
        let after = border_cost(&topology, &faces, &half, &cost);
        assert!(after < 0.2 * before, "{before} → {after}");
        assert!(connected_halves(&topology, &faces, &half));
    }

    fn connected_halves(topology: &Topology, faces: &[u32], half: &[u32]) -> bool {
        let neighbours = neighbours_within(topology, faces);
        (0..2).all(|side| connected(&neighbours, half, side))
    }

    /// Half 1 where `right(centroid)` holds, half 0 elsewhere.
    fn halves(mesh: &TriMesh, faces: &[u32], right: impl Fn(glam::DVec3) -> bool) -> Vec<u32> {
        faces
            .iter()
            .map(|&f| {
                let [a, b, c] = mesh.triangle_positions(f as usize);
                right((a + b + c) / 3.0) as u32
            })
            .collect()
    }
}
