//! The one place where UV axis conventions are converted.
//!
//! uvlab stores UVs as OBJ does: `v` grows upwards, (0, 0) is the bottom-left of the texture.
//! glTF puts (0, 0) at the top-left, `v` growing downwards.

use glam::DVec2;

/// glTF `TEXCOORD_0` → uvlab.
pub fn from_gltf(uv: DVec2) -> DVec2 {
    DVec2::new(uv.x, 1.0 - uv.y)
}

/// uvlab → glTF `TEXCOORD_0`.
pub fn to_gltf(uv: DVec2) -> DVec2 {
    DVec2::new(uv.x, 1.0 - uv.y)
}
