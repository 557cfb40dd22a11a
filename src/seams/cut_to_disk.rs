//! Cutting a surface open into a disk.
//!
//! Closed genus 0: the shortest edge path between two extremities, found by two sweeps of
//! farthest-point search (the diameter heuristic). Cutting along a simple path turns the sphere
//! into a disk whose boundary runs along the path twice. This is the "topological cutting" of
//! the lecture (see also Sheffer & Hart, "Seamster", 2002).

use super::paths::{EdgeGraph, farthest_vertex, shortest_path};
use crate::mesh::Topology;

/// Seam edges that open a closed genus-0 component into a disk: a path between two far-apart
/// vertices. `start` is any vertex of the component.
pub fn extremity_path(topology: &Topology, graph: &EdgeGraph, start: u32) -> Vec<u32> {
    let (a, _) = farthest_vertex(graph, start);
    let (b, _) = farthest_vertex(graph, a);
    shortest_path(graph, topology, a, b).unwrap_or_default()
}
