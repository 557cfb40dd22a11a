//! Each triangle laid flat in a frame of its own: the reference the non-linear methods measure
//! a map's Jacobian against.
//!
//! Corner 0 at the origin, corner 1 on +x, corner 2 above the x axis, so that a map which keeps
//! the surface's orientation has a positive Jacobian determinant. A start map laid out mirrored
//! (free-boundary methods may give either orientation) is met with mirrored frames: flipping
//! the frames is cheaper than flipping the map, and keeps the caller's UVs as given.

use glam::{DVec2, DVec3};

use crate::linalg::operators::cotangent;
use crate::mesh::TriMesh;

pub(crate) struct FlatTriangle {
    pub corners: [DVec2; 3],
    /// Area of the triangle (positive, also when the frame is mirrored).
    pub area: f64,
}

impl FlatTriangle {
    fn new(mesh: &TriMesh, face: usize, mirrored: bool) -> Self {
        let [a, b, c]: [DVec3; 3] = mesh.triangles[face].map(|v| mesh.positions[v as usize]);
        let (ab, ac) = (b - a, c - a);
        let length = ab.length();
        let x_axis = if length > 0.0 { ab / length } else { DVec3::X };
        let normal = ab.cross(ac);
        let y_axis = normal.cross(x_axis).normalize_or_zero();
        let sign = if mirrored { -1.0 } else { 1.0 };
        let corners = [
            DVec2::ZERO,
            DVec2::new(length, 0.0),
            DVec2::new(ac.dot(x_axis), sign * ac.dot(y_axis)),
        ];
        Self {
            corners,
            area: 0.5 * normal.length(),
        }
    }

    /// `cot[k]`: the cotangent of the angle opposite the edge from corner k to corner k + 1.
    pub fn cotangents(&self) -> [f64; 3] {
        let p = self.corners.map(|c| c.extend(0.0));
        [0, 1, 2].map(|k| {
            let opposite = p[(k + 2) % 3];
            cotangent(p[k] - opposite, p[(k + 1) % 3] - opposite)
        })
    }

    /// The gradient of each corner's hat function (1 at the corner, 0 at the others) in the
    /// flat frame; zero for a triangle without area.
    pub fn gradients(&self) -> [DVec2; 3] {
        let [x0, x1, x2] = self.corners;
        let double_area = (x1 - x0).perp_dot(x2 - x0);
        if double_area == 0.0 || !double_area.is_finite() {
            return [DVec2::ZERO; 3];
        }
        [0, 1, 2].map(|k| {
            let opposite_edge = self.corners[(k + 2) % 3] - self.corners[(k + 1) % 3];
            DVec2::new(-opposite_edge.y, opposite_edge.x) / double_area
        })
    }
}

/// Every face of `mesh` laid flat, mirrored when `mirrored`.
pub(crate) fn flatten_all(mesh: &TriMesh, mirrored: bool) -> Vec<FlatTriangle> {
    (0..mesh.face_count())
        .map(|f| FlatTriangle::new(mesh, f, mirrored))
        .collect()
}

/// Whether `uvs` lay the mesh out mirrored: its total signed UV area is negative.
pub(crate) fn is_mirrored(mesh: &TriMesh, uvs: &[DVec2]) -> bool {
    let signed_area: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| uvs[v as usize]);
            (b - a).perp_dot(c - a)
        })
        .sum();
    signed_area < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradients_reproduce_a_linear_function() {
        let mesh = TriMesh {
            positions: vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(2.0, 0.0, 1.0),
                DVec3::new(0.5, 1.5, 0.0),
            ],
            triangles: vec![[0, 1, 2]],
        };
        for mirrored in [false, true] {
            let flat = &flatten_all(&mesh, mirrored)[0];
            let gradients = flat.gradients();
            // f(x) = 3 x - 2 y + 1 at the flat corners has gradient (3, -2).
            let f = flat.corners.map(|c| 3.0 * c.x - 2.0 * c.y + 1.0);
            let g: DVec2 = (0..3).map(|k| f[k] * gradients[k]).sum();
            assert!((g - DVec2::new(3.0, -2.0)).length() < 1e-12, "{g}");
            assert!((flat.area - mesh.triangle_area(0)).abs() < 1e-12);
        }
    }
}
