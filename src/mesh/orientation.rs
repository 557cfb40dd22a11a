//! Consistent winding: which faces to flip so that every edge shared by two faces is walked in
//! opposite directions by them, as on any orientable surface.
//!
//! Files from scans and hand edits often have a few faces wound the other way. Everything
//! downstream (boundary loops, cutting to a disk, flip counts) reads orientation from the
//! winding, and a wrongly wound face turns an interior edge into two boundary sides that meet
//! nowhere. A breadth-first walk over the faces from the lowest-numbered face of each
//! connected piece decides each face's flip from the neighbour it is reached from; a face
//! reached twice with contradicting verdicts proves the piece non-orientable (a Möbius band),
//! and its faces are left as they are. Only edges with exactly two faces carry the walk:
//! non-manifold edges are another problem (the validation report names them).

use std::collections::VecDeque;

use super::TriMesh;

/// The faces to flip, and the first face of each non-orientable piece.
#[derive(Debug, Default, PartialEq)]
pub struct Orientation {
    /// Faces to flip (sorted).
    pub flip: Vec<u32>,
    /// For each piece that cannot be oriented, a face where two walks disagreed.
    pub non_orientable_at: Vec<u32>,
}

pub fn orient_consistently(mesh: &TriMesh) -> Orientation {
    let faces = mesh.face_count();
    // Sides grouped by edge (a counting sort); a face has at most one neighbour per side.
    let sides = super::topology::sorted_sides(mesh, mesh.vertex_count());
    let walks_up = |&(_, _, f, corner): &(u32, u32, u32, u8)| {
        let tri = mesh.triangles[f as usize];
        tri[corner as usize] < tri[(corner as usize + 1) % 3]
    };
    // Per face, its neighbours across two-face edges: (neighbour, whether both faces walk the
    // edge the same way, i.e. disagree as they stand).
    let mut neighbours = vec![[(0u32, false); 3]; faces];
    let mut neighbour_count = vec![0u8; faces];
    for group in sides.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
        if let [first, second] = group {
            let (f, g) = (first.2, second.2);
            let same_way = walks_up(first) == walks_up(second);
            for (from, to) in [(f, g), (g, f)] {
                let count = &mut neighbour_count[from as usize];
                neighbours[from as usize][*count as usize] = (to, same_way);
                *count += 1;
            }
        }
    }
    let mut flipped: Vec<Option<bool>> = vec![None; faces];
    let mut result = Orientation::default();
    let mut queue = VecDeque::new();
    let mut piece_faces = Vec::new();
    for seed in 0..faces {
        if flipped[seed].is_some() {
            continue;
        }
        flipped[seed] = Some(false);
        queue.push_back(seed as u32);
        piece_faces.clear();
        let mut contradiction = None;
        while let Some(f) = queue.pop_front() {
            piece_faces.push(f);
            let f_flipped = flipped[f as usize].expect("visited");
            let count = neighbour_count[f as usize] as usize;
            for &(g, same_way) in &neighbours[f as usize][..count] {
                // Walking the edge the same way, one of the two must flip.
                let wanted = f_flipped ^ same_way;
                match flipped[g as usize] {
                    None => {
                        flipped[g as usize] = Some(wanted);
                        queue.push_back(g);
                    }
                    Some(actual) if actual != wanted => {
                        contradiction.get_or_insert(g.min(f));
                    }
                    Some(_) => {}
                }
            }
        }
        match contradiction {
            Some(face) => result.non_orientable_at.push(face),
            None => result.flip.extend(
                piece_faces
                    .iter()
                    .copied()
                    .filter(|&f| flipped[f as usize] == Some(true)),
            ),
        }
    }
    result.flip.sort_unstable();
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn strip(triangles: Vec<[u32; 3]>, vertices: usize) -> TriMesh {
        let positions = (0..vertices)
            .map(|i| DVec3::new(i as f64, (i % 2) as f64, 0.0))
            .collect();
        TriMesh::new(positions, triangles)
    }

    #[test]
    fn flips_the_faces_wound_against_the_first() {
        // A strip of four triangles; the second and fourth are wound the other way.
        let mesh = strip(vec![[0, 1, 2], [1, 2, 3], [2, 3, 4], [3, 4, 5]], 6);
        let mut consistent = mesh.clone();
        consistent.triangles = vec![[0, 1, 2], [2, 1, 3], [2, 3, 4], [4, 3, 5]];
        assert_eq!(orient_consistently(&consistent), Orientation::default());
        let orientation = orient_consistently(&mesh);
        assert_eq!(orientation.flip, vec![1, 3]);
        assert!(orientation.non_orientable_at.is_empty());
    }

    #[test]
    fn a_moebius_band_is_reported_not_flipped() {
        // Six triangles around a band whose ends are glued with a half twist.
        let triangles = vec![
            [0, 1, 2],
            [2, 1, 3],
            [2, 3, 4],
            [4, 3, 5],
            [4, 5, 1],
            [1, 5, 0],
        ];
        let orientation = orient_consistently(&strip(triangles, 6));
        assert!(orientation.flip.is_empty());
        assert_eq!(orientation.non_orientable_at.len(), 1);
    }
}
