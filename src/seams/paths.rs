//! Shortest paths along mesh edges (Dijkstra, edge length as cost), deterministic: ties are
//! broken by vertex index.

use std::cmp::{Ordering, Reverse};
use std::collections::{BTreeMap, BinaryHeap, VecDeque};

use crate::mesh::{Topology, TriMesh};

/// Vertex → (neighbour, edge) lists of a mesh's edge graph, compressed.
pub struct EdgeGraph {
    offsets: Vec<u32>,
    links: Vec<(u32, u32)>,
    /// Length of each edge.
    pub lengths: Vec<f64>,
}

impl EdgeGraph {
    pub fn new(mesh: &TriMesh, topology: &Topology) -> Self {
        let n = mesh.vertex_count();
        let mut offsets = vec![0u32; n + 1];
        for &[a, b] in &topology.edges {
            offsets[a as usize + 1] += 1;
            offsets[b as usize + 1] += 1;
        }
        for v in 0..n {
            offsets[v + 1] += offsets[v];
        }
        let mut fill = offsets.clone();
        let mut links = vec![(0, 0); 2 * topology.edges.len()];
        for (e, &[a, b]) in topology.edges.iter().enumerate() {
            links[fill[a as usize] as usize] = (b, e as u32);
            fill[a as usize] += 1;
            links[fill[b as usize] as usize] = (a, e as u32);
            fill[b as usize] += 1;
        }
        let lengths = topology
            .edges
            .iter()
            .map(|&[a, b]| mesh.positions[a as usize].distance(mesh.positions[b as usize]))
            .collect();
        Self {
            offsets,
            links,
            lengths,
        }
    }

    pub fn neighbours(&self, v: u32) -> &[(u32, u32)] {
        &self.links[self.offsets[v as usize] as usize..self.offsets[v as usize + 1] as usize]
    }

    /// Distances from `sources` and, per vertex, the edge it was reached through (`u32::MAX`
    /// for sources and unreachable vertices). `cost(edge)` may make edges cheaper or dearer than
    /// their length; infinite cost blocks an edge.
    pub fn dijkstra(&self, sources: &[u32], cost: impl Fn(u32) -> f64) -> (Vec<f64>, Vec<u32>) {
        let n = self.offsets.len() - 1;
        let mut distance = vec![f64::INFINITY; n];
        let mut via = vec![u32::MAX; n];
        let mut heap = BinaryHeap::new();
        for &s in sources {
            distance[s as usize] = 0.0;
            heap.push(Reverse(Entry(0.0, s)));
        }
        self.settle(&mut heap, &mut distance, Some(&mut via), cost);
        (distance, via)
    }

    /// Dijkstra's loop: pops `heap` (lowest distance, then index) until it is empty, lowering
    /// `distance` (and recording in `via`, when given, the edge each vertex was reached
    /// through) wherever a popped vertex offers a shorter way.
    fn settle(
        &self,
        heap: &mut BinaryHeap<Reverse<Entry>>,
        distance: &mut [f64],
        mut via: Option<&mut [u32]>,
        cost: impl Fn(u32) -> f64,
    ) {
        while let Some(Reverse(Entry(d, v))) = heap.pop() {
            if d > distance[v as usize] {
                continue;
            }
            for &(w, e) in self.neighbours(v) {
                let next = d + cost(e);
                if next < distance[w as usize] {
                    distance[w as usize] = next;
                    if let Some(via) = via.as_deref_mut() {
                        via[w as usize] = e;
                    }
                    heap.push(Reverse(Entry(next, w)));
                }
            }
        }
    }

    /// Distances from no source yet: [`GrowingDistances::add_sources`] adds them.
    pub fn growing_distances(&self) -> GrowingDistances {
        let n = self.offsets.len() - 1;
        GrowingDistances {
            distance: vec![f64::INFINITY; n],
            is_source: vec![false; n],
            heap: BinaryHeap::new(),
        }
    }

    /// The path `from → to` as edges, read back through `via` from a [`Self::dijkstra`] run
    /// started at `from`.
    pub fn path_edges(&self, topology: &Topology, via: &[u32], to: u32) -> Vec<u32> {
        let mut edges = Vec::new();
        let mut v = to;
        while via[v as usize] != u32::MAX {
            let e = via[v as usize];
            edges.push(e);
            let [a, b] = topology.edges[e as usize];
            v = if a == v { b } else { a };
        }
        edges.reverse();
        edges
    }
}

/// Shortest distances from a set of sources that grows, as [`EdgeGraph::dijkstra`] gives them
/// from the set as it stands: each [`Self::add_sources`] corrects only the distances its new
/// sources shorten. Joining a surface's k holes one at a time (each the nearest to those joined)
/// then costs about one run over the surface instead of k. The way back from a vertex is
/// read from the distances ([`Self::path_to`]) as a fresh run would have recorded it, so that
/// ties (a subdivided mesh is full of equal lengths) are broken as by a fresh run.
pub struct GrowingDistances {
    pub distance: Vec<f64>,
    is_source: Vec<bool>,
    heap: BinaryHeap<Reverse<Entry>>,
}

impl GrowingDistances {
    /// Makes `sources` sources too, and updates every distance they shorten; `cost` as in
    /// [`EdgeGraph::dijkstra`], the same on every call.
    pub fn add_sources(&mut self, graph: &EdgeGraph, sources: &[u32], cost: impl Fn(u32) -> f64) {
        for &s in sources {
            if !self.is_source[s as usize] {
                self.is_source[s as usize] = true;
                self.distance[s as usize] = 0.0;
                self.heap.push(Reverse(Entry(0.0, s)));
            }
        }
        graph.settle(&mut self.heap, &mut self.distance, None, cost);
    }

    /// The path from a source to `to` (reached), as edges, that [`EdgeGraph::dijkstra`] from
    /// the same sources records: at each vertex the edge from the neighbour a fresh run takes
    /// it from, the first popped (lowest distance, then index) of those whose distance plus
    /// the edge's cost is the vertex's, through the first such edge; where only edges of no
    /// cost lead on (a plateau of one distance), the fewest of them to where it steps down.
    pub fn path_to(
        &self,
        graph: &EdgeGraph,
        topology: &Topology,
        cost: impl Fn(u32) -> f64,
        to: u32,
    ) -> Vec<u32> {
        let mut edges = Vec::new();
        let mut v = to;
        while !self.is_source[v as usize] && self.distance[v as usize].is_finite() {
            let here = self.distance[v as usize];
            let from = graph
                .neighbours(v)
                .iter()
                .filter(|&&(w, e)| self.distance[w as usize] + cost(e) == here)
                .min_by(|&&(w, e), &&(x, f)| {
                    let (dw, dx) = (self.distance[w as usize], self.distance[x as usize]);
                    dw.total_cmp(&dx).then(w.cmp(&x)).then(e.cmp(&f))
                });
            let Some(&(w, e)) = from else { break };
            if self.distance[w as usize] == here {
                // Only edges that leave the distance as it is lead on from `v` (of no cost:
                // two vertices at one point). Stepping along them one at a time could go back
                // and forth for ever: the way out of their plateau is searched instead.
                let Some(way_out) = self.way_off_plateau(graph, &cost, v) else {
                    break;
                };
                for &(w, e) in &way_out {
                    edges.push(e);
                    debug_assert!(topology.edges[e as usize].contains(&w));
                }
                v = way_out.last().map_or(v, |&(w, _)| w);
                continue;
            }
            edges.push(e);
            debug_assert!(topology.edges[e as usize].contains(&w));
            v = w;
        }
        edges.reverse();
        edges
    }

    /// From `start`, the fewest steps (vertex reached, edge) along edges that leave the
    /// distance as it is, to the first vertex found (breadth first, neighbours in order) that
    /// is a source or has a step down; `None` when the plateau has neither.
    fn way_off_plateau(
        &self,
        graph: &EdgeGraph,
        cost: &impl Fn(u32) -> f64,
        start: u32,
    ) -> Option<Vec<(u32, u32)>> {
        let here = self.distance[start as usize];
        let mut reached_from: BTreeMap<u32, (u32, u32)> = BTreeMap::new();
        let mut queue = VecDeque::from([start]);
        while let Some(x) = queue.pop_front() {
            let steps_down = graph.neighbours(x).iter().any(|&(y, e)| {
                self.distance[y as usize] < here && self.distance[y as usize] + cost(e) == here
            });
            if x != start && (self.is_source[x as usize] || steps_down) {
                let mut way = Vec::new();
                let mut at = x;
                while at != start {
                    let (previous, e) = reached_from[&at];
                    way.push((at, e));
                    at = previous;
                }
                way.reverse();
                return Some(way);
            }
            for &(y, e) in graph.neighbours(x) {
                let level = self.distance[y as usize] == here && here + cost(e) == here;
                if level && y != start && !reached_from.contains_key(&y) {
                    reached_from.insert(y, (x, e));
                    queue.push_back(y);
                }
            }
        }
        None
    }
}

/// A heap entry ordered by distance, then vertex index.
#[derive(PartialEq)]
struct Entry(f64, u32);

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0).then(self.1.cmp(&other.1))
    }
}

/// The vertex farthest (along edges) from `from`, with its distance.
pub fn farthest_vertex(graph: &EdgeGraph, from: u32) -> (u32, f64) {
    let (distance, _) = graph.dijkstra(&[from], |e| graph.lengths[e as usize]);
    distance
        .iter()
        .enumerate()
        .filter(|(_, d)| d.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
        .map(|(v, &d)| (v as u32, d))
        .unwrap_or((from, 0.0))
}

/// The shortest edge path between two vertices, as edge ids, or `None` if they are not
/// connected.
pub fn shortest_path(
    graph: &EdgeGraph,
    topology: &Topology,
    from: u32,
    to: u32,
) -> Option<Vec<u32>> {
    let (distance, via) = graph.dijkstra(&[from], |e| graph.lengths[e as usize]);
    distance[to as usize]
        .is_finite()
        .then(|| graph.path_edges(topology, &via, to))
}

/// The shortest edge path `from → to` by a search that stops when it reaches `to` and only
/// touches the vertices it settles (a hash-free sparse map of visited vertices), for brush
/// strokes, where the two ends are a few edges apart on a large mesh. Same path as
/// [`shortest_path`], ties included.
pub fn shortest_path_nearby(
    graph: &EdgeGraph,
    topology: &Topology,
    from: u32,
    to: u32,
) -> Option<Vec<u32>> {
    use std::collections::BTreeMap;
    if from == to {
        return Some(Vec::new());
    }
    // (distance, edge reached through) per visited vertex.
    let mut visited: BTreeMap<u32, (f64, u32)> = BTreeMap::new();
    let mut heap = BinaryHeap::new();
    visited.insert(from, (0.0, u32::MAX));
    heap.push(Reverse(Entry(0.0, from)));
    while let Some(Reverse(Entry(d, v))) = heap.pop() {
        if d > visited[&v].0 {
            continue;
        }
        if v == to {
            let mut edges = Vec::new();
            let mut at = to;
            while let Some(&(_, e)) = visited.get(&at).filter(|x| x.1 != u32::MAX) {
                edges.push(e);
                let [a, b] = topology.edges[e as usize];
                at = if a == at { b } else { a };
            }
            edges.reverse();
            return Some(edges);
        }
        for &(w, e) in graph.neighbours(v) {
            let next = d + graph.lengths[e as usize];
            if visited.get(&w).is_none_or(|x| next < x.0) {
                visited.insert(w, (next, e));
                heap.push(Reverse(Entry(next, w)));
            }
        }
    }
    None
}

#[cfg(test)]
mod nearby_tests {
    use super::*;

    #[test]
    fn nearby_search_finds_the_same_path() {
        // A 6 × 6 grid of squares, split into triangles.
        let n = 6;
        let mut positions = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                positions.push(glam::DVec3::new(i as f64, j as f64, 0.0));
            }
        }
        let v = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        let mut triangles = Vec::new();
        for j in 0..n {
            for i in 0..n {
                triangles.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
                triangles.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
            }
        }
        let mesh = TriMesh::new(positions, triangles);
        let topology = Topology::build(&mesh);
        let graph = EdgeGraph::new(&mesh, &topology);
        for (a, b) in [(v(0, 0), v(5, 3)), (v(2, 6), v(6, 0)), (v(3, 3), v(3, 3))] {
            assert_eq!(
                shortest_path_nearby(&graph, &topology, a, b),
                shortest_path(&graph, &topology, a, b)
            );
        }
    }

    /// Sources added in five steps give, after each, the distances a fresh run from all the
    /// sources so far gives (to the bit), and the same way back from every vertex, on a
    /// perturbed grid and on a regular one (whose equal lengths tie).
    #[test]
    fn growing_distances_are_those_of_a_fresh_run() {
        for (mesh, uneven) in [
            (crate::fixtures::perturbed_planar(14, 5, 0.3), true),
            (crate::fixtures::flat_square(14), false),
        ] {
            let topology = Topology::build(&mesh);
            let graph = EdgeGraph::new(&mesh, &topology);
            // A cost that blocks some edges, as boundary edges are blocked when joining holes;
            // on the regular grid, the lengths themselves, whose sums tie.
            let cost = |e: u32| {
                if e.is_multiple_of(11) {
                    f64::INFINITY
                } else if uneven {
                    graph.lengths[e as usize] * (1.0 + (e % 3) as f64)
                } else {
                    graph.lengths[e as usize]
                }
            };
            let mut growing = graph.growing_distances();
            let mut sources: Vec<u32> = Vec::new();
            for step in [
                vec![0],
                vec![200, 17],
                vec![99],
                vec![150, 151, 152],
                vec![60],
            ] {
                sources.extend(&step);
                growing.add_sources(&graph, &step, cost);
                let (fresh, via) = graph.dijkstra(&sources, cost);
                let bits = |d: &[f64]| d.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&growing.distance), bits(&fresh), "after {step:?}");
                for v in 0..fresh.len() as u32 {
                    assert_eq!(
                        growing.path_to(&graph, &topology, cost, v),
                        graph.path_edges(&topology, &via, v),
                        "the way back from {v} after {step:?}"
                    );
                }
            }
        }
    }

    /// Edges of no cost (vertices at one point) make plateaus of equal distance. The way back
    /// from every vertex must still end at a source, with the vertex's distance as its cost:
    /// stepping along the plateau's edges one at a time used to go back and forth for ever.
    #[test]
    fn the_way_back_crosses_edges_of_no_cost() {
        let mesh = crate::fixtures::flat_square(9);
        let topology = Topology::build(&mesh);
        let graph = EdgeGraph::new(&mesh, &topology);
        let costs: [&dyn Fn(u32) -> f64; 3] = [
            &|_| 0.0,
            &|e| {
                if e % 3 == 0 {
                    0.0
                } else {
                    graph.lengths[e as usize]
                }
            },
            &|e| {
                if e % 5 < 3 {
                    0.0
                } else {
                    graph.lengths[e as usize]
                }
            },
        ];
        for cost in costs {
            let mut growing = graph.growing_distances();
            growing.add_sources(&graph, &[40], cost);
            for to in 0..mesh.vertex_count() as u32 {
                let path = growing.path_to(&graph, &topology, cost, to);
                let mut at = to;
                let mut spent = 0.0;
                for &e in path.iter().rev() {
                    let [a, b] = topology.edges[e as usize];
                    assert!(a == at || b == at, "the path is a walk");
                    at = if a == at { b } else { a };
                    spent += cost(e);
                }
                assert_eq!(at, 40, "the way back from {to} ends at the source");
                let distance = growing.distance[to as usize];
                assert!(
                    (spent - distance).abs() <= 1e-12 * distance.max(1.0),
                    "{spent} {distance}"
                );
            }
        }
    }
}
