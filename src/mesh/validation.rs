//! Validation of a triangle mesh: every defect is found and listed with the offending indices;
//! nothing is repaired here (the seams module splits non-manifold input before cutting).

use super::topology::{self, NO_EDGE};
use super::{Topology, TriMesh};

/// A triangle counts as degenerate when its area is below this fraction of its longest edge
/// squared (a needle or a cap thinner than ~1e-10 of its size has no usable Jacobian).
const DEGENERATE_RELATIVE_AREA: f64 = 1e-12;

/// What is wrong with a mesh. Each list holds the offending indices in increasing order.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct ValidationReport {
    /// Edges (ids into [`Topology::edges`]) with more than two faces.
    pub non_manifold_edges: Vec<u32>,
    /// Vertices whose faces form more than one fan (bow-ties), not counting vertices on
    /// non-manifold edges.
    pub non_manifold_vertices: Vec<u32>,
    /// Faces with (nearly) zero area; faces that repeat a vertex are listed separately.
    pub degenerate_faces: Vec<u32>,
    /// Faces that use one vertex twice or three times.
    pub faces_repeating_a_vertex: Vec<u32>,
    /// Vertices that no face uses.
    pub unreferenced_vertices: Vec<u32>,
    /// Vertices with a NaN or infinite coordinate.
    pub non_finite_vertices: Vec<u32>,
    /// Interior edges whose two faces traverse them in the same direction.
    pub inconsistently_oriented_edges: Vec<u32>,
    /// Faces that use the same three vertices as an earlier face (in any order).
    pub duplicate_faces: Vec<u32>,
}

impl ValidationReport {
    pub fn check(mesh: &TriMesh, topology: &Topology) -> Self {
        Self {
            non_manifold_edges: (0..topology.edges.len() as u32)
                .filter(|&e| topology.edge_faces(e).len() > 2)
                .collect(),
            non_manifold_vertices: non_manifold_vertices(mesh, topology),
            degenerate_faces: degenerate_faces(mesh),
            faces_repeating_a_vertex: (0..mesh.face_count() as u32)
                .filter(|&f| {
                    let [a, b, c] = mesh.triangles[f as usize];
                    a == b || b == c || a == c
                })
                .collect(),
            unreferenced_vertices: (0..mesh.vertex_count() as u32)
                .filter(|&v| topology.vertex_faces(v).is_empty())
                .collect(),
            non_finite_vertices: (0..mesh.vertex_count() as u32)
                .filter(|&v| !mesh.positions[v as usize].is_finite())
                .collect(),
            inconsistently_oriented_edges: inconsistently_oriented_edges(mesh, topology),
            duplicate_faces: duplicate_faces(mesh),
        }
    }

    /// True when nothing at all was found.
    pub fn is_clean(&self) -> bool {
        *self == Self::default()
    }

    /// One line per kind of defect found: count, what it means, and the first few indices.
    pub fn findings(&self) -> Vec<String> {
        const SHOWN: usize = 8;
        let kinds: [(&str, &Vec<u32>, &str); 8] = [
            ("non-manifold edges", &self.non_manifold_edges, "edge"),
            (
                "non-manifold vertices (bow-ties)",
                &self.non_manifold_vertices,
                "vertex",
            ),
            (
                "degenerate (zero-area) faces",
                &self.degenerate_faces,
                "face",
            ),
            (
                "faces repeating a vertex",
                &self.faces_repeating_a_vertex,
                "face",
            ),
            (
                "unreferenced vertices",
                &self.unreferenced_vertices,
                "vertex",
            ),
            (
                "vertices with NaN or infinite coordinates",
                &self.non_finite_vertices,
                "vertex",
            ),
            (
                "inconsistently oriented edges",
                &self.inconsistently_oriented_edges,
                "edge",
            ),
            ("duplicate faces", &self.duplicate_faces, "face"),
        ];
        kinds
            .iter()
            .filter(|(_, list, _)| !list.is_empty())
            .map(|(what, list, element)| {
                let shown: Vec<String> = list.iter().take(SHOWN).map(|i| i.to_string()).collect();
                let more = if list.len() > SHOWN { ", …" } else { "" };
                format!(
                    "{} {what}: {element} {}{more}",
                    list.len(),
                    shown.join(", ")
                )
            })
            .collect()
    }
}

fn non_manifold_vertices(mesh: &TriMesh, topology: &Topology) -> Vec<u32> {
    let mut result = Vec::new();
    let mut parent = Vec::new();
    for v in 0..mesh.vertex_count() as u32 {
        let faces = topology.vertex_faces(v);
        if faces.len() < 2 {
            continue;
        }
        // Faces around `v` are joined when they share an edge at `v`; more than one group is a
        // pinch. Non-manifold edges at `v` are reported as edges, not again as a vertex.
        parent.clear();
        parent.extend(0..faces.len() as u32);
        let mut touches_non_manifold_edge = false;
        for (i, &f) in faces.iter().enumerate() {
            for (corner, &edge) in topology.face_edges[f as usize].iter().enumerate() {
                let tri = mesh.triangles[f as usize];
                if edge == NO_EDGE || (tri[corner] != v && tri[(corner + 1) % 3] != v) {
                    continue;
                }
                let neighbours = topology.edge_faces(edge);
                touches_non_manifold_edge |= neighbours.len() > 2;
                for &g in neighbours {
                    if let Ok(j) = faces.binary_search(&g) {
                        topology::union(&mut parent, i as u32, j as u32);
                    }
                }
            }
        }
        if touches_non_manifold_edge {
            continue;
        }
        let root = topology::find(&mut parent, 0);
        if (1..faces.len() as u32).any(|i| topology::find(&mut parent, i) != root) {
            result.push(v);
        }
    }
    result
}

fn degenerate_faces(mesh: &TriMesh) -> Vec<u32> {
    (0..mesh.face_count() as u32)
        .filter(|&f| {
            let [a, b, c] = mesh.triangles[f as usize];
            if a == b || b == c || a == c {
                return false;
            }
            let (twice_area, longest) = mesh.twice_area_and_longest_squared(f as usize);
            // NaN compares false, so a non-finite triangle is reported as non-finite only.
            twice_area <= 2.0 * DEGENERATE_RELATIVE_AREA * longest
        })
        .collect()
}

fn inconsistently_oriented_edges(mesh: &TriMesh, topology: &Topology) -> Vec<u32> {
    let direction = |face: u32, edge: u32| -> Option<bool> {
        let tri = mesh.triangles[face as usize];
        let corner = topology.face_edges[face as usize]
            .iter()
            .position(|&e| e == edge)?;
        Some(tri[corner] < tri[(corner + 1) % 3])
    };
    (0..topology.edges.len() as u32)
        .filter(|&e| {
            let faces = topology.edge_faces(e);
            faces.len() == 2 && direction(faces[0], e) == direction(faces[1], e)
        })
        .collect()
}

/// Faces with the same three vertices as an earlier face (in any order), sorted.
pub(crate) fn duplicate_faces(mesh: &TriMesh) -> Vec<u32> {
    let mut keyed: Vec<([u32; 3], u32)> = mesh
        .triangles
        .iter()
        .enumerate()
        .map(|(f, tri)| {
            let mut key = *tri;
            key.sort_unstable();
            (key, f as u32)
        })
        .collect();
    keyed.sort_unstable();
    let mut result: Vec<u32> = keyed
        .windows(2)
        .filter(|w| w[0].0 == w[1].0)
        .map(|w| w[1].1)
        .collect();
    result.sort_unstable();
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn check(mesh: &TriMesh) -> ValidationReport {
        ValidationReport::check(mesh, &Topology::build(mesh))
    }

    #[test]
    fn clean_quad_has_no_findings() {
        let mesh = TriMesh::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
            vec![[0, 1, 2], [0, 2, 3]],
        );
        assert!(check(&mesh).is_clean(), "{:?}", check(&mesh));
    }

    #[test]
    fn three_faces_on_one_edge_are_non_manifold() {
        let mesh = TriMesh::new(
            vec![
                DVec3::ZERO,
                DVec3::X,
                DVec3::Y,
                DVec3::Z,
                DVec3::new(0.0, -1.0, 0.0),
            ],
            vec![[0, 1, 2], [1, 0, 3], [1, 0, 4]],
        );
        let report = check(&mesh);
        assert_eq!(report.non_manifold_edges, vec![0]); // edge (0, 1) sorts first
        assert!(report.non_manifold_vertices.is_empty());
    }

    #[test]
    fn bow_tie_vertex_is_found() {
        let mesh = TriMesh::new(
            vec![
                DVec3::ZERO,
                DVec3::X,
                DVec3::new(1.0, 1.0, 0.0),
                DVec3::new(-1.0, 0.0, 0.0),
                DVec3::new(-1.0, -1.0, 0.0),
            ],
            vec![[0, 1, 2], [0, 3, 4]],
        );
        assert_eq!(check(&mesh).non_manifold_vertices, vec![0]);
    }

    #[test]
    fn every_kind_of_defect_is_listed() {
        let mesh = TriMesh::new(
            vec![
                DVec3::ZERO,
                DVec3::X,
                DVec3::Y,
                DVec3::new(2.0, 0.0, 0.0), // collinear with 0 and 1
                DVec3::new(5.0, 5.0, 5.0), // unreferenced
                DVec3::new(f64::NAN, 0.0, 0.0),
            ],
            vec![[0, 1, 2], [2, 1, 0], [0, 1, 3], [0, 0, 2], [1, 5, 2]],
        );
        let report = check(&mesh);
        assert_eq!(report.duplicate_faces, vec![1]);
        assert_eq!(report.degenerate_faces, vec![2]);
        assert_eq!(report.faces_repeating_a_vertex, vec![3]);
        assert_eq!(report.unreferenced_vertices, vec![4]);
        assert_eq!(report.non_finite_vertices, vec![5]);
        assert!(!report.findings().is_empty());
    }

    #[test]
    fn flipped_neighbour_is_inconsistent() {
        let mesh = TriMesh::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y],
            vec![[0, 1, 2], [0, 3, 2]],
        );
        assert_eq!(check(&mesh).inconsistently_oriented_edges.len(), 1);
    }
}
