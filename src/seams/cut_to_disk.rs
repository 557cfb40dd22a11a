//! Cutting any connected surface open into a disk, automatically and deterministically.
//!
//! - Several boundary loops: each hole is joined to the others by the shortest path from it to
//!   what is already joined (multi-source Dijkstra, its distances corrected as each path joins
//!   rather than run again), until one boundary loop remains.
//! - Closed genus 0: the shortest path between two extremities, found by two sweeps of
//!   farthest-point search (the lecture's "topological cutting"; Sheffer & Hart, "Seamster",
//!   2002). A cut along a simple path turns a sphere into a disk; the cut is a tree.
//! - Genus g: a tree–cotree cut graph (Eppstein 2003), with the greedy choice of Erickson &
//!   Whittlesey 2005: a shortest-path tree T from the root, then a maximum spanning tree of the
//!   dual over the edges not in T, weighted by the length of each edge's loop. The 2g edges left
//!   over close the shortest system of loops through the root; their union with the tree paths
//!   cuts the surface into a disk. With a boundary, the boundary plays the root.
//! - Finally, branches of the cut that end inside the surface are pruned: they do not change the
//!   topology and only lengthen the seams.
//!
//! Edge costs are the edge lengths, scaled down along creases, so that seams prefer sharp or
//! strongly curved edges, where a texture seam shows least.

use super::paths::EdgeGraph;
use crate::mesh::{Topology, TriMesh};

/// Costs of walking along each edge: its length, down to 30% of it across a 90° crease.
pub fn crease_costs(mesh: &TriMesh, topology: &Topology, graph: &EdgeGraph) -> Vec<f64> {
    (0..topology.edges.len() as u32)
        .map(|e| {
            let length = graph.lengths[e as usize];
            let faces = topology.edge_faces(e);
            if faces.len() != 2 {
                return length;
            }
            let n0 = mesh
                .triangle_area_vector(faces[0] as usize)
                .normalize_or_zero();
            let n1 = mesh
                .triangle_area_vector(faces[1] as usize)
                .normalize_or_zero();
            let dihedral = n0.dot(n1).clamp(-1.0, 1.0).acos();
            let sharpness = (dihedral / std::f64::consts::FRAC_PI_2).min(1.0);
            length * (1.0 - 0.7 * sharpness)
        })
        .collect()
}

/// Seam edges (sorted ids) that cut the connected component containing `faces` into a disk.
/// Returns an empty list for a component that is a disk already.
pub fn cut_to_disk(
    mesh: &TriMesh,
    topology: &Topology,
    graph: &EdgeGraph,
    costs: &[f64],
    component: u32,
) -> Vec<u32> {
    let info = &topology.components[component as usize];
    if info.is_disk() {
        return Vec::new();
    }
    let in_component = |f: u32| topology.face_component[f as usize] == component;
    let edge_in_component = |e: u32| in_component(topology.edge_faces(e)[0]);
    let mut is_cut = vec![false; topology.edges.len()];

    // 1. Join the holes.
    let loops: Vec<&Vec<u32>> = topology
        .boundary_loops
        .iter()
        .zip(&topology.boundary_loop_component)
        .filter(|(_, c)| **c == component)
        .map(|(l, _)| l)
        .collect();
    if loops.len() > 1 {
        // Start from the longest loop (the outer boundary, usually).
        let perimeter = |l: &Vec<u32>| -> f64 {
            (0..l.len())
                .map(|k| {
                    mesh.positions[l[k] as usize]
                        .distance(mesh.positions[l[(k + 1) % l.len()] as usize])
                })
                .sum()
        };
        let outer = (0..loops.len())
            .max_by(|&a, &b| {
                perimeter(loops[a])
                    .total_cmp(&perimeter(loops[b]))
                    .then(b.cmp(&a))
            })
            .unwrap();
        let mut pending: Vec<usize> = (0..loops.len()).filter(|&l| l != outer).collect();
        // Walking along boundary edges is not allowed: a path must cross the surface.
        let cost = |e: u32| {
            if topology.is_boundary_edge(e) {
                f64::INFINITY
            } else {
                costs[e as usize]
            }
        };
        // Distances from what is joined so far, corrected as each path and loop joins.
        let mut from_joined = graph.growing_distances();
        from_joined.add_sources(graph, loops[outer], cost);
        while !pending.is_empty() {
            let distance = &from_joined.distance;
            // The nearest vertex of a pending loop.
            let target = pending
                .iter()
                .flat_map(|&l| loops[l].iter().copied())
                .filter(|&v| distance[v as usize].is_finite())
                .min_by(|&a, &b| {
                    distance[a as usize]
                        .total_cmp(&distance[b as usize])
                        .then(a.cmp(&b))
                });
            let Some(target) = target else { break };
            let path = from_joined.path_to(graph, topology, cost, target);
            let mut joined = Vec::with_capacity(2 * path.len());
            for &e in &path {
                is_cut[e as usize] = true;
                joined.extend(topology.edges[e as usize]);
            }
            // The pending loop through the target (a vertex can lie on several loops, where a
            // surface pinches): each round joins one, so the loop ends.
            let reached = pending
                .iter()
                .copied()
                .find(|&l| loops[l].contains(&target))
                .expect("the target lies on a pending loop");
            joined.extend(loops[reached].iter().copied());
            from_joined.add_sources(graph, &joined, cost);
            pending.retain(|&l| l != reached);
        }
    }

    // 2. Remove the handles.
    let genus = info.genus.unwrap_or(0);
    if genus > 0 || loops.is_empty() {
        let mut roots: Vec<u32> = loops.iter().flat_map(|l| l.iter().copied()).collect();
        for (e, &cut) in is_cut.iter().enumerate() {
            if cut {
                roots.extend(topology.edges[e]);
            }
        }
        roots.sort_unstable();
        roots.dedup();
        if loops.is_empty() {
            // A closed surface: root at one end of its extremity path.
            let start = mesh.triangles[(0..mesh.face_count() as u32)
                .find(|&f| in_component(f))
                .unwrap() as usize][0];
            let (distance, _) = graph.dijkstra(&[start], |e| costs[e as usize]);
            let far = farthest(&distance);
            roots = vec![far];
            if genus == 0 {
                let (distance, via) = graph.dijkstra(&[far], |e| costs[e as usize]);
                let end = farthest(&distance);
                let mut path = graph.path_edges(topology, &via, end);
                // A cut along one edge splits no vertex, so it opens nothing (a tetrahedron's
                // extremities are one edge apart): go on to the cheapest other neighbour.
                if path.len() == 1 {
                    let next = graph
                        .neighbours(end)
                        .iter()
                        .filter(|&&(_, e)| e != path[0])
                        .min_by(|a, b| costs[a.1 as usize].total_cmp(&costs[b.1 as usize]));
                    path.extend(next.map(|&(_, e)| e));
                }
                for e in path {
                    is_cut[e as usize] = true;
                }
            }
        }
        if genus > 0 {
            for e in handle_loops(mesh, topology, graph, costs, &roots, &is_cut, component) {
                is_cut[e as usize] = true;
            }
            prune_dangling(topology, &mut is_cut, mesh.vertex_count());
        }
    }
    (0..topology.edges.len() as u32)
        .filter(|&e| is_cut[e as usize] && edge_in_component(e))
        .collect()
}

fn farthest(distance: &[f64]) -> u32 {
    distance
        .iter()
        .enumerate()
        .filter(|(_, d)| d.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
        .map_or(0, |(v, _)| v as u32)
}

/// Tree–cotree: the edges of the 2g loops (each leftover edge plus its two tree paths).
fn handle_loops(
    mesh: &TriMesh,
    topology: &Topology,
    graph: &EdgeGraph,
    costs: &[f64],
    roots: &[u32],
    already_cut: &[bool],
    component: u32,
) -> Vec<u32> {
    // Existing cuts and the boundary are part of the root: walking them is free.
    let free = |e: u32| already_cut[e as usize] || topology.is_boundary_edge(e);
    let (distance, via) = graph.dijkstra(roots, |e| if free(e) { 0.0 } else { costs[e as usize] });
    let mut in_tree = vec![false; topology.edges.len()];
    for &e in &via {
        if e != u32::MAX {
            in_tree[e as usize] = true;
        }
    }
    for e in 0..topology.edges.len() as u32 {
        if free(e) {
            in_tree[e as usize] = true;
        }
    }
    // Dual maximum spanning tree (Kruskal, heaviest loops first) over non-tree manifold edges.
    let mut candidates: Vec<(f64, u32)> = (0..topology.edges.len() as u32)
        .filter(|&e| {
            !in_tree[e as usize]
                && topology.edge_faces(e).len() == 2
                && topology.face_component[topology.edge_faces(e)[0] as usize] == component
        })
        .map(|e| {
            let [a, b] = topology.edges[e as usize];
            (
                distance[a as usize] + distance[b as usize] + costs[e as usize],
                e,
            )
        })
        .collect();
    candidates.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut parent: Vec<u32> = (0..mesh.face_count() as u32).collect();
    let mut leftover = Vec::new();
    for &(_, e) in &candidates {
        let faces = topology.edge_faces(e);
        let (ra, rb) = (
            crate::mesh::union_find::find(&mut parent, faces[0]),
            crate::mesh::union_find::find(&mut parent, faces[1]),
        );
        if ra == rb {
            leftover.push(e);
        } else {
            crate::mesh::union_find::union(&mut parent, ra, rb);
        }
    }
    let mut cut = Vec::new();
    for e in leftover {
        cut.push(e);
        for v in topology.edges[e as usize] {
            cut.extend(graph.path_edges(topology, &via, v));
        }
    }
    cut.retain(|&e| !free(e));
    cut.sort_unstable();
    cut.dedup();
    cut
}

/// Removes cut edges that end at a vertex touched by no other cut edge and not on the boundary.
fn prune_dangling(topology: &Topology, is_cut: &mut [bool], vertex_count: usize) {
    let mut degree = vec![0u32; vertex_count];
    let mut on_boundary = vec![false; vertex_count];
    for &v in topology.boundary_loops.iter().flatten() {
        on_boundary[v as usize] = true;
    }
    for (e, &cut) in is_cut.iter().enumerate() {
        if cut {
            for v in topology.edges[e] {
                degree[v as usize] += 1;
            }
        }
    }
    loop {
        let mut changed = false;
        for e in 0..is_cut.len() {
            if !is_cut[e] {
                continue;
            }
            let [a, b] = topology.edges[e];
            let dangling = |v: u32| degree[v as usize] == 1 && !on_boundary[v as usize];
            if dangling(a) || dangling(b) {
                is_cut[e] = false;
                degree[a as usize] -= 1;
                degree[b as usize] -= 1;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}

/// The extremity path alone, for a closed genus-0 surface (used by the benches).
pub fn extremity_path(topology: &Topology, graph: &EdgeGraph, start: u32) -> Vec<u32> {
    let (a, _) = super::paths::farthest_vertex(graph, start);
    let (b, _) = super::paths::farthest_vertex(graph, a);
    super::paths::shortest_path(graph, topology, a, b).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seams::cut::cut_along_seams;

    /// The extremities of a tetrahedron are one edge apart; a cut along one edge opens
    /// nothing, so the cut goes on along a second edge.
    #[test]
    fn a_tetrahedron_is_cut_into_a_disk() {
        let mesh = crate::fixtures::tetrahedron();
        let topology = Topology::build(&mesh);
        let graph = EdgeGraph::new(&mesh, &topology);
        let costs = crease_costs(&mesh, &topology, &graph);
        let cut = cut_to_disk(&mesh, &topology, &graph, &costs, 0);
        assert_eq!(cut.len(), 2);
        let mut is_cut = vec![false; topology.edges.len()];
        cut.iter().for_each(|&e| is_cut[e as usize] = true);
        let opened = cut_along_seams(&mesh, &topology, &is_cut);
        let opened_topology = Topology::build(&opened.mesh);
        assert_eq!(opened_topology.components.len(), 1);
        assert!(opened_topology.components[0].is_disk());
    }
}
