//! Chart borders shortened by moving "ears": a face with two sides on a neighbouring chart
//! and its third inside its own chart goes over to the neighbour, which replaces the two
//! sides in the seam by the third (shorter, by the triangle inequality).
//!
//! Growing charts face by face leaves zigzag borders along the mesh's edges; each such move
//! straightens one tooth of the zigzag. A move is made only where both charts stay disks: the
//! corner between the two sides belongs to no other face of the face's chart (so the chart
//! loses that corner whole) and to no face of a third chart or of the mesh's boundary (so the
//! neighbour closes around it). Every move shortens the seams, so the passes end; faces are
//! visited in order, so the result is the same on every run.

use crate::mesh::{NO_EDGE, Topology, TriMesh};

/// Passes over the faces at most; each finds the teeth the last one uncovered.
const MAX_PASSES: usize = 16;

/// Moves ear faces between the charts of `labels` (one label a face) until none is left or
/// the passes run out, only between two labels `movable` accepts; returns the number of faces
/// moved.
pub fn smooth_borders(
    mesh: &TriMesh,
    topology: &Topology,
    labels: &mut [u32],
    movable: impl Fn(u32) -> bool,
) -> usize {
    let mut moved = 0;
    for _ in 0..MAX_PASSES {
        let mut moved_now = 0;
        for f in 0..mesh.face_count() {
            if !movable(labels[f]) {
                continue;
            }
            if let Some(target) = ear_target(mesh, topology, labels, f).filter(|&t| movable(t)) {
                labels[f] = target;
                moved_now += 1;
            }
        }
        moved += moved_now;
        if moved_now == 0 {
            break;
        }
    }
    moved
}

/// The chart face `f` moves to, if it is an ear of its chart's border.
fn ear_target(mesh: &TriMesh, topology: &Topology, labels: &[u32], f: usize) -> Option<u32> {
    let own = labels[f];
    // The face across each side (None on the mesh's boundary or a non-manifold edge).
    let across: [Option<u32>; 3] = topology.face_edges[f].map(|e| {
        if e == NO_EDGE {
            return None;
        }
        let faces = topology.edge_faces(e);
        (faces.len() == 2).then(|| {
            if faces[0] as usize == f {
                faces[1]
            } else {
                faces[0]
            }
        })
    });
    let label = |g: Option<u32>| g.map(|g| labels[g as usize]);
    for inner in 0..3 {
        let (a, b) = (across[(inner + 1) % 3], across[(inner + 2) % 3]);
        if label(across[inner]) != Some(own) {
            continue;
        }
        let target = label(a)?;
        if target == own || label(b) != Some(target) {
            continue;
        }
        // Side k runs from corner k to corner k + 1, so sides `inner + 1` and `inner + 2`
        // share corner `inner + 2`.
        let corner = mesh.triangles[f][(inner + 2) % 3];
        let closes = topology
            .vertex_faces(corner)
            .iter()
            .all(|&g| g as usize == f || labels[g as usize] == target);
        if closes && !corner_on_mesh_boundary(topology, corner) {
            return Some(target);
        }
    }
    None
}

/// Whether vertex `v` lies on the mesh's boundary (or on a non-manifold edge).
fn corner_on_mesh_boundary(topology: &Topology, v: u32) -> bool {
    topology.vertex_faces(v).iter().any(|&g| {
        topology.face_edges[g as usize].iter().any(|&e| {
            e != NO_EDGE
                && topology.edges[e as usize].contains(&v)
                && topology.edge_faces(e).len() != 2
        })
    })
}
