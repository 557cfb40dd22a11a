//! A UV layout: UVs per corner and the chart of each face.
//!
//! A chart is a set of faces connected through edges whose two sides have the same UVs at both
//! ends; a seam is an edge whose sides differ. Built from the unwrap pipeline's output, or
//! derived from any file's UVs by [`UvLayout::from_corner_uvs`].

use glam::DVec2;

use super::topology;
use super::{ChartId, CornerId, FaceId, Topology, TriMesh};

#[derive(Clone, Debug, PartialEq)]
pub struct UvLayout {
    /// UV of each corner, indexed by [`CornerId`] (see [`UvLayout::uv`], [`UvLayout::face_uvs`]).
    pub corner_uvs: Vec<DVec2>,
    /// Chart of each face, numbered from 0 in order of each chart's first face.
    pub face_chart: Vec<u32>,
    pub chart_count: usize,
}

impl UvLayout {
    /// The UV of `corner`.
    pub fn uv(&self, corner: CornerId) -> DVec2 {
        self.corner_uvs[corner.index()]
    }

    /// The UVs of `face`'s three corners.
    pub fn face_uvs(&self, face: FaceId) -> [DVec2; 3] {
        face.corners().map(|c| self.uv(c))
    }

    /// The UVs of `face`'s three corners, to write.
    pub fn face_uvs_mut(&mut self, face: FaceId) -> &mut [DVec2] {
        let first = face.corner(0).index();
        &mut self.corner_uvs[first..first + 3]
    }

    /// The chart `face` belongs to.
    pub fn chart_of(&self, face: FaceId) -> ChartId {
        ChartId(self.face_chart[face.index()])
    }

    /// One chart with the per-vertex `uvs` on every corner (a chart solved on its own).
    pub fn single_chart(mesh: &TriMesh, uvs: &[DVec2]) -> Self {
        Self {
            corner_uvs: mesh
                .triangles
                .iter()
                .flatten()
                .map(|&v| uvs[v as usize])
                .collect(),
            face_chart: vec![0; mesh.face_count()],
            chart_count: 1,
        }
    }

    /// The bounding box of all finite UVs (the unit square when there are none).
    pub fn uv_bounds(&self) -> (glam::Vec2, glam::Vec2) {
        let mut lo = glam::Vec2::splat(f32::INFINITY);
        let mut hi = glam::Vec2::splat(f32::NEG_INFINITY);
        for uv in &self.corner_uvs {
            if uv.is_finite() {
                lo = lo.min(uv.as_vec2());
                hi = hi.max(uv.as_vec2());
            }
        }
        if lo.x > hi.x {
            (glam::Vec2::ZERO, glam::Vec2::ONE)
        } else {
            (lo, hi)
        }
    }

    /// Derives charts from corner UVs: faces sharing a manifold edge whose both endpoints have
    /// bit-identical UVs on both sides belong to the same chart.
    pub fn from_corner_uvs(mesh: &TriMesh, topology: &Topology, corner_uvs: Vec<DVec2>) -> Self {
        assert_eq!(corner_uvs.len(), 3 * mesh.face_count(), "one UV per corner");
        let mut parent: Vec<u32> = (0..mesh.face_count() as u32).collect();
        let corner_of = |face: u32, vertex: u32| -> usize {
            mesh.corner_of(FaceId(face), vertex)
                .expect("an edge's faces hold its vertices")
                .index()
        };
        for edge in 0..topology.edges.len() as u32 {
            let faces = topology.edge_faces(edge);
            if faces.len() != 2 {
                continue;
            }
            let [a, b] = topology.edges[edge as usize];
            let same =
                |v: u32| corner_uvs[corner_of(faces[0], v)] == corner_uvs[corner_of(faces[1], v)];
            if same(a) && same(b) {
                topology::union(&mut parent, faces[0], faces[1]);
            }
        }
        let (face_chart, chart_count) = topology::relabel(&mut parent);
        Self {
            corner_uvs,
            face_chart,
            chart_count,
        }
    }

    /// Derives UV islands from corner UVs, for moving charts as wholes: faces that share a
    /// vertex with bit-identical UVs there belong to the same island, so no vertex welded in
    /// UV comes apart (two pieces touching at one corner stay one piece). Islands are
    /// numbered in order of their first faces.
    pub fn islands_of_corner_uvs(mesh: &TriMesh, corner_uvs: Vec<DVec2>) -> Self {
        assert_eq!(corner_uvs.len(), 3 * mesh.face_count(), "one UV per corner");
        // Corners sorted by vertex and UV: equal neighbours in the order are one UV vertex.
        let key = |c: usize| {
            let uv = corner_uvs[c];
            let vertex = mesh.triangles[c / 3][c % 3];
            (vertex, uv.x.to_bits(), uv.y.to_bits())
        };
        let mut corners: Vec<usize> = (0..corner_uvs.len()).collect();
        corners.sort_unstable_by_key(|&c| (key(c), c));
        let mut parent: Vec<u32> = (0..mesh.face_count() as u32).collect();
        for pair in corners.windows(2) {
            if key(pair[0]) == key(pair[1]) {
                topology::union(&mut parent, (pair[0] / 3) as u32, (pair[1] / 3) as u32);
            }
        }
        let (face_chart, chart_count) = topology::relabel(&mut parent);
        Self {
            corner_uvs,
            face_chart,
            chart_count,
        }
    }

    /// Edges whose two sides lie in different charts or have different UVs (the seams).
    pub fn seam_edges(&self, mesh: &TriMesh, topology: &Topology) -> Vec<u32> {
        (0..topology.edges.len() as u32)
            .filter(|&e| {
                let faces = topology.edge_faces(e);
                if faces.len() != 2 {
                    return false;
                }
                if self.face_chart[faces[0] as usize] != self.face_chart[faces[1] as usize] {
                    return true;
                }
                topology.edges[e as usize].iter().any(|&v| {
                    let uv = |f: u32| {
                        self.uv(mesh
                            .corner_of(FaceId(f), v)
                            .expect("an edge's faces hold its vertices"))
                    };
                    uv(faces[0]) != uv(faces[1])
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// Two triangles that share vertex 0 only.
    fn bowtie() -> TriMesh {
        TriMesh::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::NEG_X, DVec3::NEG_Y],
            vec![[0, 1, 2], [0, 3, 4]],
        )
    }

    #[test]
    fn islands_hold_together_at_a_shared_uv_vertex_and_part_where_uvs_differ() {
        let mesh = bowtie();
        let uvs = |second_corner: DVec2| {
            vec![
                DVec2::ZERO,
                DVec2::X,
                DVec2::Y,
                second_corner,
                DVec2::NEG_X,
                DVec2::NEG_Y,
            ]
        };
        let joined = UvLayout::islands_of_corner_uvs(&mesh, uvs(DVec2::ZERO));
        assert_eq!((joined.chart_count, joined.face_chart), (1, vec![0, 0]));
        let apart = UvLayout::islands_of_corner_uvs(&mesh, uvs(DVec2::new(5.0, 5.0)));
        assert_eq!((apart.chart_count, apart.face_chart), (2, vec![0, 1]));
        // Charts by edges part them even where the UV vertex is shared.
        let topology = Topology::build(&mesh);
        let by_edges = UvLayout::from_corner_uvs(&mesh, &topology, uvs(DVec2::ZERO));
        assert_eq!(by_edges.chart_count, 2);
    }
}
