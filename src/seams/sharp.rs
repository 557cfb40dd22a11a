//! Seams from sharp edges: interior edges whose dihedral angle (the angle between the two face
//! normals) exceeds a threshold. Hard-surface models are usually cut there.

use crate::mesh::{Topology, TriMesh};

/// Edge ids whose faces' normals differ by more than `angle_degrees`.
pub fn sharp_edges(mesh: &TriMesh, topology: &Topology, angle_degrees: f64) -> Vec<u32> {
    let threshold = angle_degrees.to_radians().cos();
    (0..topology.edges.len() as u32)
        .filter(|&e| {
            let faces = topology.edge_faces(e);
            if faces.len() != 2 {
                return false;
            }
            let n0 = mesh
                .triangle_area_vector(faces[0] as usize)
                .normalize_or_zero();
            let n1 = mesh
                .triangle_area_vector(faces[1] as usize)
                .normalize_or_zero();
            n0.dot(n1) < threshold
        })
        .collect()
}
