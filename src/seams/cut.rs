//! Cutting a mesh along seam edges.
//!
//! Around every vertex, its faces are grouped into wedges: faces joined through edges at the
//! vertex that are neither seams nor non-manifold. Each wedge gets its own copy of the vertex,
//! so a vertex on a seam gets one copy per side (as per-corner UVs need) and a bow-tie vertex is
//! split into its fans. The first wedge (the one with the smallest face) keeps the vertex's own
//! number; further copies are numbered after the original vertices, vertex by vertex:
//! deterministic, and an uncut mesh keeps its numbering.

use crate::mesh::{NO_EDGE, Topology, TriMesh};

/// The cut mesh and, for each of its vertices, the vertex of the original mesh it copies.
#[derive(Clone, Debug)]
pub struct CutMesh {
    pub mesh: TriMesh,
    pub original_vertex: Vec<u32>,
}

/// Cuts `mesh` along the edges with `is_seam[edge]` true (edge ids of `topology`). Non-manifold
/// edges are always cut. Faces keep their order.
pub fn cut_along_seams(mesh: &TriMesh, topology: &Topology, is_seam: &[bool]) -> CutMesh {
    assert_eq!(is_seam.len(), topology.edges.len(), "one flag per edge");
    let joins = |edge: u32| {
        edge != NO_EDGE && !is_seam[edge as usize] && topology.edge_faces(edge).len() == 2
    };
    let mut triangles = mesh.triangles.clone();
    let mut original_vertex: Vec<u32> = (0..mesh.vertex_count() as u32).collect();
    let mut parent: Vec<u32> = Vec::new();
    for v in 0..mesh.vertex_count() as u32 {
        let faces = topology.vertex_faces(v);
        if faces.len() < 2 {
            continue;
        }
        parent.clear();
        parent.extend(0..faces.len() as u32);
        for (i, &f) in faces.iter().enumerate() {
            let tri = mesh.triangles[f as usize];
            for side in 0..3 {
                let edge = topology.face_edges[f as usize][side];
                if (tri[side] != v && tri[(side + 1) % 3] != v) || !joins(edge) {
                    continue;
                }
                for &g in topology.edge_faces(edge) {
                    if let Ok(j) = faces.binary_search(&g) {
                        crate::mesh::union_find::union(&mut parent, i as u32, j as u32);
                    }
                }
            }
        }
        let (wedge, count) = crate::mesh::union_find::relabel(&mut parent);
        if count == 1 {
            continue;
        }
        let first_extra = original_vertex.len() as u32;
        original_vertex.extend(std::iter::repeat_n(v, count - 1));
        for (i, &f) in faces.iter().enumerate() {
            let copy = if wedge[i] == 0 {
                v
            } else {
                first_extra + wedge[i] - 1
            };
            for corner in triangles[f as usize].iter_mut() {
                if *corner == v {
                    *corner = copy;
                }
            }
        }
    }
    let positions = original_vertex
        .iter()
        .map(|&v| mesh.positions[v as usize])
        .collect();
    CutMesh {
        mesh: TriMesh::new(positions, triangles),
        original_vertex,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// An n × n grid in the plane.
    fn grid(n: usize) -> TriMesh {
        let mut positions = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                positions.push(DVec3::new(i as f64, j as f64, 0.0));
            }
        }
        let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
        let mut triangles = Vec::new();
        for j in 0..n {
            for i in 0..n {
                triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        TriMesh::new(positions, triangles)
    }

    #[test]
    fn no_seams_keeps_the_mesh() {
        let mesh = grid(3);
        let topology = Topology::build(&mesh);
        let cut = cut_along_seams(&mesh, &topology, &vec![false; topology.edges.len()]);
        assert_eq!(cut.mesh, mesh);
    }

    #[test]
    fn a_seam_across_the_grid_makes_two_pieces() {
        let mesh = grid(4);
        let topology = Topology::build(&mesh);
        // The vertical line x = 2 from bottom to top.
        let mut is_seam = vec![false; topology.edges.len()];
        for j in 0..4u32 {
            is_seam[topology.find_edge(j * 5 + 2, (j + 1) * 5 + 2).unwrap() as usize] = true;
        }
        let cut = cut_along_seams(&mesh, &topology, &is_seam);
        let cut_topology = Topology::build(&cut.mesh);
        assert_eq!(cut_topology.components.len(), 2);
        assert!(cut_topology.components.iter().all(|c| c.is_disk()));
        assert_eq!(cut.mesh.vertex_count(), 25 + 5);
    }

    #[test]
    fn a_slit_inside_keeps_one_piece_with_a_longer_boundary() {
        let mesh = grid(4);
        let topology = Topology::build(&mesh);
        // Two interior edges in a row, (1,2)-(2,2)-(3,2): the middle vertex splits, the ends
        // stay (they have one wedge each).
        let mut is_seam = vec![false; topology.edges.len()];
        is_seam[topology.find_edge(11, 12).unwrap() as usize] = true;
        is_seam[topology.find_edge(12, 13).unwrap() as usize] = true;
        let cut = cut_along_seams(&mesh, &topology, &is_seam);
        assert_eq!(cut.mesh.vertex_count(), 26);
        let cut_topology = Topology::build(&cut.mesh);
        assert_eq!(cut_topology.components.len(), 1);
        assert_eq!(cut_topology.boundary_loops.len(), 2); // outer square and the slit
    }
}
