//! The surface side of every triangle's map, computed once per mesh and kept.
//!
//! A triangle's map to UV is `J = [d1 d2] · Q⁻¹`, where `d1, d2` are its UV edges and `Q` holds
//! its surface edges in an orthonormal frame of its plane; its angle term compares the UV
//! corners' angles with the surface's. Neither `Q⁻¹`, the surface corners' edge products nor
//! the areas depend on the layout. A mesh is measured again after every solve (a pin dragged,
//! a method changed, a segmentation round), so these are kept for the last large mesh
//! measured: a measure after the first reads them in face order, where computing them gathers
//! three positions per triangle and takes two roots and three quotients.

use std::sync::{Arc, Mutex};

use glam::DVec3;

use crate::mesh::TriMesh;

/// Meshes with fewer faces are measured without keeping their frames: computing them is
/// cheaper than comparing a mesh with the kept one would save.
const KEPT_FROM_FACES: usize = 4096;

/// The surface side of one triangle's map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct SurfaceFrame {
    /// `Q⁻¹ = [[i00, i01], [0, i11]]` (the frame's first axis runs along the first edge).
    pub inverse: [f64; 3],
    /// `(p[k+1] − p[k]) · (p[k+2] − p[k])` at corners 0 and 1.
    pub corner_dots: [f64; 2],
    /// `|(p1 − p0) × (p2 − p0)|`: the surface corners' cross products all have this length.
    pub twice_area: f64,
    /// The triangle's area, the weight in summaries (`mesh.triangle_area`).
    pub area: f64,
}

impl SurfaceFrame {
    /// The frame of the triangle `surface`.
    pub fn of(surface: [DVec3; 3]) -> Self {
        let [p0, p1, p2] = surface;
        // In the frame (ê1 along a, ê2 = n̂ × ê1): q1 = (|a|, 0) and q2 = (a·b/|a|, |a × b|/|a|),
        // so det Q = |a × b| and Q⁻¹ = [[1/|a|, −a·b/(|a|·2A)], [0, |a|/2A]].
        let (a, b) = (p1 - p0, p2 - p0);
        let twice_area = a.cross(b).length();
        let length_a = a.length();
        let corner_dot =
            |k: usize| (surface[(k + 1) % 3] - surface[k]).dot(surface[(k + 2) % 3] - surface[k]);
        Self {
            inverse: [
                1.0 / length_a,
                -a.dot(b) / (length_a * twice_area),
                length_a / twice_area,
            ],
            corner_dots: [corner_dot(0), corner_dot(1)],
            twice_area,
            area: 0.5 * twice_area,
        }
    }
}

/// The frames of every face of one mesh, in face order.
pub(super) struct SurfaceFrames {
    pub frames: Vec<SurfaceFrame>,
}

impl SurfaceFrames {
    pub fn of(mesh: &TriMesh) -> Self {
        Self {
            frames: crate::parallel::map_ranges(mesh.face_count(), |range| {
                range
                    .map(|f| SurfaceFrame::of(mesh.triangle_positions(f)))
                    .collect()
            }),
        }
    }
}

/// The last large mesh measured, a copy to compare with, and its frames.
struct Kept {
    mesh: TriMesh,
    frames: Arc<SurfaceFrames>,
}

/// Where the frames of the last large mesh measured are kept.
struct FrameCache(Mutex<Option<Kept>>);

impl FrameCache {
    const fn new() -> Self {
        Self(Mutex::new(None))
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Option<Kept>> {
        self.0
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// The frames of `mesh`: the kept ones when `mesh` holds the same bits as the mesh they
    /// were computed for, else computed (and kept, for a large mesh).
    fn frames_of(&self, mesh: &TriMesh) -> Arc<SurfaceFrames> {
        if mesh.face_count() < KEPT_FROM_FACES {
            return Arc::new(SurfaceFrames::of(mesh));
        }
        if let Some(kept) = self.lock().as_ref().filter(|k| same_bits(&k.mesh, mesh)) {
            return kept.frames.clone();
        }
        let frames = Arc::new(SurfaceFrames::of(mesh));
        *self.lock() = Some(Kept {
            mesh: mesh.clone(),
            frames: frames.clone(),
        });
        frames
    }
}

static KEPT: FrameCache = FrameCache::new();

/// The frames of `mesh`, kept from its last measure when it is the last large mesh measured.
pub(super) fn frames_of(mesh: &TriMesh) -> Arc<SurfaceFrames> {
    KEPT.frames_of(mesh)
}

/// Forgets the kept frames, so that the next measure of any mesh computes them (benches
/// measure both).
pub fn forget_kept_frames() {
    *KEPT.lock() = None;
}

/// Whether two meshes hold the same bits (positions compared as bits: a NaN matches itself).
fn same_bits(a: &TriMesh, b: &TriMesh) -> bool {
    let bits = |p: &DVec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
    a.triangles == b.triangles
        && a.positions.len() == b.positions.len()
        && a.positions
            .iter()
            .zip(&b.positions)
            .all(|(p, q)| bits(p) == bits(q))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kept_frames_are_those_of_the_mesh_measured() {
        let cache = FrameCache::new();
        let (mut mesh, _) = crate::fixtures::armadillo_cut();
        let first = cache.frames_of(&mesh);
        assert_eq!(first.frames, SurfaceFrames::of(&mesh).frames);
        assert!(Arc::ptr_eq(&first, &cache.frames_of(&mesh)), "kept");
        // One coordinate moved by one bit: new frames, not the kept ones.
        let p = &mut mesh.positions[1234];
        p.x = f64::from_bits(p.x.to_bits() + 1);
        let moved = cache.frames_of(&mesh);
        assert!(!Arc::ptr_eq(&first, &moved));
        assert_eq!(moved.frames, SurfaceFrames::of(&mesh).frames);
    }
}
