//! The welded triangle mesh, its topology and its validation.
//!
//! A [`TriMesh`] is only geometry: positions and triangles. Everything that is derived from it
//! (edges, adjacency, boundary loops, components) lives in [`Topology`], built once per mesh,
//! and every defect the mesh may have is listed by [`ValidationReport`]; nothing is repaired
//! silently here.

pub mod bvh;
pub mod ids;
pub mod orientation;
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

    /// Twice the area of `face` and the square of its longest edge. Their ratio is twice its
    /// height over its longest edge: how thin it is, whatever its size (NaN for a face with a
    /// non-finite corner).
    pub fn twice_area_and_longest_squared(&self, face: usize) -> (f64, f64) {
        let [p0, p1, p2] = self.triangle_positions(face);
        let longest = (p1 - p0)
            .length_squared()
            .max((p2 - p1).length_squared())
            .max((p0 - p2).length_squared());
        ((p1 - p0).cross(p2 - p0).length(), longest)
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
    /// Drops the corner UVs or normals when any of them is not a finite number (NaN or
    /// infinite in the file), with a warning naming the first: they would otherwise be copied
    /// to the output, or measured as NaN.
    pub fn without_non_finite_attributes(mut self) -> Self {
        if let Some(corner) = self
            .corner_uvs
            .as_ref()
            .and_then(|uvs| uvs.iter().position(|uv| !uv.is_finite()))
        {
            self.corner_uvs = None;
            self.warnings.push(format!(
                "UVs dropped: corner {} of face {} has a UV that is not a finite number",
                corner % 3,
                corner / 3
            ));
        }
        if let Some(corner) = self
            .corner_normals
            .as_ref()
            .and_then(|normals| normals.iter().position(|n| !n.is_finite()))
        {
            self.corner_normals = None;
            self.warnings.push(format!(
                "normals dropped: corner {} of face {} has a normal that is not a finite number",
                corner % 3,
                corner / 3
            ));
        }
        self
    }

    /// Flips the faces wound against their neighbours (see [`orientation`]), with their corner
    /// attributes. Returns the surface and, when something was flipped or a piece cannot be
    /// oriented, a warning that says so.
    pub fn consistently_oriented(mut self) -> (Self, Option<String>) {
        let found = orientation::orient_consistently(&self.mesh);
        let mut notes = Vec::new();
        if !found.flip.is_empty() {
            let shown: Vec<String> = found.flip.iter().take(8).map(|f| f.to_string()).collect();
            let count = found.flip.len();
            let (faces, their) = if count == 1 {
                ("face", "its")
            } else {
                ("faces", "their")
            };
            let more = if count > 8 { ", …" } else { "" };
            notes.push(format!(
                "flipped {count} {faces} wound against {their} neighbours ({faces} {}{more}) so \
                 that the surface is consistently oriented",
                shown.join(", "),
            ));
            for &f in &found.flip {
                let f = f as usize;
                self.mesh.triangles[f].swap(1, 2);
                if let Some(uvs) = self.corner_uvs.as_mut() {
                    uvs.swap(3 * f + 1, 3 * f + 2);
                }
                if let Some(normals) = self.corner_normals.as_mut() {
                    normals.swap(3 * f + 1, 3 * f + 2);
                }
            }
        }
        if !found.non_orientable_at.is_empty() {
            let shown: Vec<String> = found
                .non_orientable_at
                .iter()
                .map(|f| f.to_string())
                .collect();
            notes.push(format!(
                "{} not orientable (a Möbius-like band through face {}): the winding is left \
                 as it is there, and flip counts there mean little",
                match found.non_orientable_at.len() {
                    1 => "a piece is".to_string(),
                    n => format!("{n} pieces are"),
                },
                shown.join(", face "),
            ));
        }
        let warning = (!notes.is_empty()).then(|| notes.join("; "));
        (self, warning)
    }

    /// Drops faces that repeat an earlier face's vertices: they would otherwise make every edge
    /// they touch non-manifold. Returns the surface and, when faces were dropped, a warning
    /// naming them.
    pub fn without_duplicate_faces(self) -> (Self, Option<String>) {
        // Only the duplicates: the rest of a validation costs a topology and a pass per vertex.
        let duplicates = validation::duplicate_faces(&self.mesh);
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
