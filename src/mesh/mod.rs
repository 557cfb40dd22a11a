//! The welded triangle mesh, its topology and its validation.
//!
//! A [`TriMesh`] is only geometry: positions and triangles. Everything that is derived from it
//! (edges, adjacency, boundary loops, components) lives in [`Topology`], built once per mesh,
//! and every defect the mesh may have is listed by [`ValidationReport`]; nothing is repaired
//! silently here.

pub mod bvh;
pub mod ids;
mod topology;
mod uv_layout;
mod validation;

/// Union-find over `u32` ids, shared by the modules that group faces.
pub(crate) mod union_find {
    pub(crate) use super::topology::{find, relabel, union};
}

pub use ids::{ChartId, ChartVertexId, CornerId, CutVertexId, FaceId, VertexId};
pub use topology::{ComponentInfo, EdgeId, NO_EDGE, Topology};
pub use uv_layout::UvLayout;
pub use validation::ValidationReport;

use glam::{DVec2, DVec3};

/// A welded triangle mesh: each vertex is stored once, triangles index into `positions`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions, in the order of the source file.
    pub positions: Vec<DVec3>,
    /// Triangles as vertex indices; their order (counter-clockwise seen from outside) is the
    /// surface orientation.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    pub fn new(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Self {
        Self {
            positions,
            triangles,
        }
    }

    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    pub fn face_count(&self) -> usize {
        self.triangles.len()
    }

    /// The corner of `face` that holds `vertex`, if it does.
    pub fn corner_of(&self, face: FaceId, vertex: u32) -> Option<CornerId> {
        let slot = self.triangles[face.index()]
            .iter()
            .position(|&v| v == vertex)?;
        Some(face.corner(slot))
    }

    /// The three corner positions of a triangle.
    pub fn triangle_positions(&self, face: usize) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[face];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Twice the area vector of a triangle (its unnormalised normal).
    pub fn triangle_area_vector(&self, face: usize) -> DVec3 {
        let [p0, p1, p2] = self.triangle_positions(face);
        (p1 - p0).cross(p2 - p0)
    }

    pub fn triangle_area(&self, face: usize) -> f64 {
        0.5 * self.triangle_area_vector(face).length()
    }

    pub fn total_area(&self) -> f64 {
        (0..self.face_count()).map(|f| self.triangle_area(f)).sum()
    }

    /// Axis-aligned bounding box, or `None` for a mesh without vertices.
    pub fn bounding_box(&self) -> Option<(DVec3, DVec3)> {
        let first = *self.positions.first()?;
        Some(
            self.positions
                .iter()
                .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p))),
        )
    }
}

/// A mesh as a file brings it: the welded geometry plus what the file said per corner.
///
/// Corner attributes are indexed by [`CornerId`] (`3 · face + slot`), in the order of
/// [`TriMesh::triangles`].
#[derive(Clone, Debug, Default)]
pub struct SurfaceWithAttributes {
    pub mesh: TriMesh,
    /// UVs per corner, in uvlab's convention (v up, as OBJ stores them), if every face had them.
    pub corner_uvs: Option<Vec<DVec2>>,
    /// Normals per corner, if every face had them (carried through to OBJ export).
    pub corner_normals: Option<Vec<DVec3>>,
    /// Things the loader noticed but could continue past (e.g. UVs dropped because only some
    /// faces had them).
    pub warnings: Vec<String>,
}

impl SurfaceWithAttributes {
    /// Drops faces that repeat an earlier face's vertices: they would otherwise make every edge
    /// they touch non-manifold. Returns the surface and, when faces were dropped, a warning
    /// naming them.
    pub fn without_duplicate_faces(self) -> (Self, Option<String>) {
        let topology = Topology::build(&self.mesh);
        let duplicates = ValidationReport::check(&self.mesh, &topology).duplicate_faces;
        if duplicates.is_empty() {
            return (self, None);
        }
        let shown: Vec<String> = duplicates.iter().take(8).map(|f| f.to_string()).collect();
        let warning = format!(
            "dropped {} duplicate faces (faces {}{}); {} faces remain",
            duplicates.len(),
            shown.join(", "),
            if duplicates.len() > 8 { ", …" } else { "" },
            self.mesh.face_count() - duplicates.len()
        );
        let mut keep = vec![true; self.mesh.face_count()];
        for &f in &duplicates {
            keep[f as usize] = false;
        }
        fn kept<T: Copy>(values: &[T], keep: &[bool]) -> Vec<T> {
            values
                .chunks(3)
                .zip(keep)
                .filter(|(_, k)| **k)
                .flat_map(|(c, _)| c.iter().copied())
                .collect()
        }
        let triangles = self
            .mesh
            .triangles
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(t, _)| *t)
            .collect();
        let surface = Self {
            mesh: TriMesh::new(self.mesh.positions.clone(), triangles),
            corner_uvs: self.corner_uvs.as_deref().map(|uvs| kept(uvs, &keep)),
            corner_normals: self.corner_normals.as_deref().map(|n| kept(n, &keep)),
            warnings: self.warnings,
        };
        (surface, Some(warning))
    }
}
