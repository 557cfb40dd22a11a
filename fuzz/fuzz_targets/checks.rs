//! What every surface a reader accepts must hold.

use uvlab::mesh::{SurfaceWithAttributes, Topology};

pub fn check_surface(surface: &SurfaceWithAttributes) {
    let mesh = &surface.mesh;
    assert!(mesh.positions.iter().all(|p| p.is_finite()));
    assert!(
        mesh.triangles
            .iter()
            .flatten()
            .all(|&v| (v as usize) < mesh.vertex_count())
    );
    if let Some(uvs) = &surface.corner_uvs {
        assert_eq!(uvs.len(), 3 * mesh.face_count());
        assert!(uvs.iter().all(|uv| uv.is_finite()));
    }
    if let Some(normals) = &surface.corner_normals {
        assert!(normals.iter().all(|n| n.is_finite()));
    }
    let _ = Topology::build(mesh);
}
