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
    // Whether a face's neighbourhood (the faces at its corners, all that `ear_target` reads)
    // changed since the face was last looked at: one that did not would give the same answer
    // again, so a pass skips it, and the moves are those of looking at every face every pass.
    let mut changed_around = vec![true; mesh.face_count()];
    for _ in 0..MAX_PASSES {
        let mut moved_now = 0;
        for f in 0..mesh.face_count() {
            if !std::mem::take(&mut changed_around[f]) || !movable(labels[f]) {
                continue;
            }
            if let Some(target) = ear_target(mesh, topology, labels, f).filter(|&t| movable(t)) {
                labels[f] = target;
                moved_now += 1;
                for &corner in &mesh.triangles[f] {
                    for &g in topology.vertex_faces(corner) {
                        changed_around[g as usize] = true;
                    }
                }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::flat_square;

    /// Labels of the faces on either side of `above`, by face centroid.
    fn split(mesh: &TriMesh, above: impl Fn(f64, f64) -> bool) -> Vec<u32> {
        (0..mesh.face_count())
            .map(|f| {
                let [a, b, c] = mesh.triangle_positions(f);
                let m = (a + b + c) / 3.0;
                above(m.x, m.y) as u32
            })
            .collect()
    }

    /// Length of the edges between two labels.
    fn border_length(mesh: &TriMesh, topology: &Topology, labels: &[u32]) -> f64 {
        (0..topology.edges.len() as u32)
            .filter(|&e| {
                let faces = topology.edge_faces(e);
                faces.len() == 2 && labels[faces[0] as usize] != labels[faces[1] as usize]
            })
            .map(|e| {
                let [a, b] = topology.edges[e as usize];
                (mesh.positions[a as usize] - mesh.positions[b as usize]).length()
            })
            .sum()
    }

    fn each_label_is_a_disk(mesh: &TriMesh, labels: &[u32]) {
        for label in 0..2 {
            let faces: Vec<u32> = (0..mesh.face_count() as u32)
                .filter(|&f| labels[f as usize] == label)
                .collect();
            let chart = crate::unwrap::Chart::extract(mesh, faces);
            let components = &chart.topology.components;
            assert_eq!(components.len(), 1, "label {label} in one piece");
            assert!(components[0].is_disk(), "label {label}: {components:?}");
        }
    }

    #[test]
    fn a_staircase_border_gets_shorter_and_both_charts_stay_disks() {
        let mesh = flat_square(12);
        let topology = Topology::build(&mesh);
        let mut labels = split(&mesh, |x, y| y > 0.3 + 0.4 * x);
        let before = border_length(&mesh, &topology, &labels);
        let moved = smooth_borders(&mesh, &topology, &mut labels, |_| true);
        let after = border_length(&mesh, &topology, &labels);
        assert!(moved > 0, "the staircase has teeth");
        assert!(after < before - 1e-9, "{after} < {before}");
        each_label_is_a_disk(&mesh, &labels);
        // Nothing is left to move, and the same input gives the same labels.
        let mut again = labels.clone();
        assert_eq!(smooth_borders(&mesh, &topology, &mut again, |_| true), 0);
        let mut fresh = split(&mesh, |x, y| y > 0.3 + 0.4 * x);
        smooth_borders(&mesh, &topology, &mut fresh, |_| true);
        assert_eq!(fresh, labels);
    }

    #[test]
    fn a_straight_border_and_a_frozen_chart_are_left_alone() {
        let mesh = flat_square(12);
        let topology = Topology::build(&mesh);
        let mut straight = split(&mesh, |_, y| y > 0.5);
        let before = straight.clone();
        assert_eq!(smooth_borders(&mesh, &topology, &mut straight, |_| true), 0);
        assert_eq!(straight, before);
        // Only label 1 may change: no face moves between 0 and 1.
        let mut staircase = split(&mesh, |x, y| y > 0.3 + 0.4 * x);
        let before = staircase.clone();
        assert_eq!(
            smooth_borders(&mesh, &topology, &mut staircase, |l| l == 1),
            0
        );
        assert_eq!(staircase, before);
    }

    /// Every face looked at in every pass, as before faces were skipped: the reference.
    fn smooth_looking_at_every_face(mesh: &TriMesh, topology: &Topology, labels: &mut [u32]) {
        for _ in 0..MAX_PASSES {
            let mut moved_now = 0;
            for f in 0..mesh.face_count() {
                if let Some(target) = ear_target(mesh, topology, labels, f) {
                    labels[f] = target;
                    moved_now += 1;
                }
            }
            if moved_now == 0 {
                break;
            }
        }
    }

    /// Spot's charts as grown (zigzag borders between 200-odd charts, moves that uncover
    /// more): skipping the faces whose corners saw no move gives the reference's labels.
    /// Marking only the moved face itself would not (tried: other labels).
    #[test]
    fn skipping_faces_whose_surroundings_did_not_change_moves_the_same_faces() {
        let mesh = crate::fixtures::shared_mesh("spot.obj");
        let topology = Topology::build(&mesh);
        let all: Vec<u32> = (0..mesh.face_count() as u32).collect();
        let grown = crate::seams::segment::grow_charts(&mesh, &topology, &all, 20.0, 0);
        let mut reference = grown.clone();
        smooth_looking_at_every_face(&mesh, &topology, &mut reference);
        let mut labels = grown.clone();
        let moved = smooth_borders(&mesh, &topology, &mut labels, |_| true);
        assert!(moved > 100, "{moved} faces moved");
        assert_eq!(labels, reference);
    }
}
