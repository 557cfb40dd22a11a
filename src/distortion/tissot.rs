//! Tissot's indicatrix: what the map does to a small circle, drawn as an ellipse on sampled
//! triangles (Tissot 1859; the lecture's picture of the singular values).
//!
//! On a triangle the map surface → UV is affine with Jacobian `J = U Σ Vᵀ`, `Σ = diag(s1, s2)`
//! after the chart's area normalization (see [`super`]). Its image of a circle of radius `r`
//! on the surface is an ellipse in UV with semi-axes `s1·r·u1` and `s2·r·u2`: a circle where
//! the map is conformal (`s1 = s2`), of the circle's area where it is equiareal
//! (`s1·s2 = 1`). The 3D view shows the same thing from the other side: the preimage of a
//! circle of radius `r` drawn in the texture, an ellipse on the surface with semi-axes
//! `r/s1·v1` and `r/s2·v2`, which is how a round decal would land on the model.
//!
//! Samples are spread evenly over the surface, deterministically: a grid of cubes whose side
//! gives the requested number of samples for the surface's area, and in each occupied cube the
//! triangle whose centroid lies nearest its centre.

use glam::{DVec2, DVec3};

use crate::mesh::{FaceId, TriMesh, UvLayout};

/// One indicatrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Indicatrix {
    pub face: u32,
    /// The triangle's centroid, in UV as shown and on the surface.
    pub center_uv: DVec2,
    pub center_surface: DVec3,
    /// The triangle's unit normal.
    pub normal: DVec3,
    /// Singular values of the normalized map surface → UV, `s1 ≥ s2` (see [`super::TriangleMap`]).
    pub s1: f64,
    pub s2: f64,
    /// Semi-axes in UV (as shown) of the image of a surface circle of radius `radius`:
    /// lengths `s1·radius` and `s2·radius` in normalized units, scaled to the layout.
    pub uv_axes: [DVec2; 2],
    /// Semi-axes on the surface of the preimage of a UV circle of the same normalized
    /// radius: lengths `radius/s1` and `radius/s2`.
    pub surface_axes: [DVec3; 2],
}

/// Options of the sampling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TissotOptions {
    /// About this many indicatrices over the whole surface.
    pub samples: usize,
    /// The circle's radius as a share of the spacing between samples (0.5: neighbouring
    /// circles touch).
    pub size: f64,
}

impl Default for TissotOptions {
    fn default() -> Self {
        Self {
            samples: 300,
            size: 0.35,
        }
    }
}

/// The most samples asked for (beyond it the ellipses are too small to read).
pub const MAX_SAMPLES: usize = 5000;

/// The singular value decomposition of a 2 × 2 matrix given by its columns: `(s1, s2, u1, u2,
/// v1, v2)` with `J v_i = s_i u_i`, `s1 ≥ s2 ≥ 0`, unit vectors.
fn svd_2x2(columns: [DVec2; 2]) -> (f64, f64, [DVec2; 2], [DVec2; 2]) {
    let [c0, c1] = columns;
    // JᵀJ = [[a, b], [b, d]]: its eigenvectors are the right singular vectors.
    let (a, b, d) = (c0.dot(c0), c0.dot(c1), c1.dot(c1));
    let half_trace = 0.5 * (a + d);
    let root = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    let (l1, l2) = (half_trace + root, (half_trace - root).max(0.0));
    let v1 = if b.abs() > 1e-300 * (a + d) {
        DVec2::new(l1 - d, b).normalize()
    } else if a >= d {
        DVec2::X
    } else {
        DVec2::Y
    };
    let v2 = v1.perp();
    let image = |v: DVec2| c0 * v.x + c1 * v.y;
    let (s1, s2) = (l1.sqrt(), l2.sqrt());
    let u1 = image(v1).try_normalize().unwrap_or(DVec2::X);
    // u2 ⟂ u1, on the side that keeps the orientation of J (a flipped triangle mirrors).
    let u2 = image(v2).try_normalize().unwrap_or(u1.perp());
    (s1, s2, [u1, u2], [v1, v2])
}

/// The indicatrix of face `face` with circles of normalized radius `radius`; `chart_scale`
/// is the chart's normalization (3D length per UV length as shown). `None` for a triangle
/// degenerate on the surface or in UV.
pub fn indicatrix(
    mesh: &TriMesh,
    layout: &UvLayout,
    face: u32,
    chart_scale: f64,
    radius: f64,
) -> Option<Indicatrix> {
    let [p0, p1, p2] = mesh.triangles[face as usize].map(|v| mesh.positions[v as usize]);
    let [w0, w1, w2] = layout.face_uvs(FaceId(face));
    let (e1, e2) = (p1 - p0, p2 - p0);
    let normal = e1.cross(e2);
    let twice_area = normal.length();
    if twice_area <= 0.0 || !twice_area.is_finite() {
        return None;
    }
    // An orthonormal frame of the triangle's plane, and the corners in it.
    let x_axis = e1.normalize();
    let y_axis = (normal / twice_area).cross(x_axis);
    let (q1, q2) = (
        DVec2::new(e1.length(), 0.0),
        DVec2::new(e2.dot(x_axis), e2.dot(y_axis)),
    );
    // J [q1 q2] = [w1 − w0, w2 − w0], in normalized UV units.
    let det = q1.perp_dot(q2);
    let (d1, d2) = ((w1 - w0) * chart_scale, (w2 - w0) * chart_scale);
    // Columns of J: images of the frame's x and y axes.
    let jx = (d1 * q2.y - d2 * q1.y) / det;
    let jy = (d2 * q1.x - d1 * q2.x) / det;
    let (s1, s2, [u1, u2], [v1, v2]) = svd_2x2([jx, jy]);
    if !(s2 > 0.0 && s1.is_finite()) {
        return None;
    }
    let to_surface = |v: DVec2| x_axis * v.x + y_axis * v.y;
    Some(Indicatrix {
        face,
        center_uv: (w0 + w1 + w2) / 3.0,
        center_surface: (p0 + p1 + p2) / 3.0,
        normal: normal / twice_area,
        s1,
        s2,
        uv_axes: [
            u1 * (s1 * radius / chart_scale),
            u2 * (s2 * radius / chart_scale),
        ],
        surface_axes: [
            to_surface(v1) * (radius / s1),
            to_surface(v2) * (radius / s2),
        ],
    })
}

/// Each chart's normalization: the square root of its 3D area over its UV area.
fn chart_scales(mesh: &TriMesh, layout: &UvLayout) -> Vec<f64> {
    let mut area_3d = vec![0.0; layout.chart_count];
    let mut area_uv = vec![0.0; layout.chart_count];
    for (f, t) in mesh.triangles.iter().enumerate() {
        let chart = layout.face_chart[f] as usize;
        let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
        area_3d[chart] += 0.5 * (b - a).cross(c - a).length();
        let [x, y, z] = layout.face_uvs(FaceId(f as u32));
        area_uv[chart] += 0.5 * (y - x).perp_dot(z - x).abs();
    }
    area_3d
        .iter()
        .zip(&area_uv)
        .map(|(a, u)| if *u > 0.0 { (a / u).sqrt() } else { 1.0 })
        .collect()
}

/// The faces to draw indicatrices on and the circles' radius: one face per occupied cube of a
/// grid sized for `options.samples` over the surface, nearest the cube's centre.
pub fn sample_faces(mesh: &TriMesh, options: TissotOptions) -> (Vec<u32>, f64) {
    let samples = options.samples.clamp(1, MAX_SAMPLES) as f64;
    let area: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| mesh.positions[v as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum();
    let spacing = (area / samples).sqrt();
    if !(spacing > 0.0 && spacing.is_finite()) {
        return (Vec::new(), 0.0);
    }
    let centroid = |f: usize| {
        let [a, b, c] = mesh.triangles[f].map(|v| mesh.positions[v as usize]);
        (a + b + c) / 3.0
    };
    // (cube, squared distance to its centre, face), sorted: the first of each cube wins.
    // Distances are non-negative, so their bits sort as they do: the sort compares integers.
    let mut cubes: Vec<([i64; 3], u64, u32)> = (0..mesh.face_count())
        .filter_map(|f| {
            let p = centroid(f) / spacing;
            let cell = p.floor();
            if !cell.is_finite() {
                return None;
            }
            let offset = p - (cell + DVec3::splat(0.5));
            let key = [cell.x as i64, cell.y as i64, cell.z as i64];
            Some((key, offset.length_squared().to_bits(), f as u32))
        })
        .collect();
    cubes.sort_unstable();
    cubes.dedup_by(|later, first| later.0 == first.0);
    let mut faces: Vec<u32> = cubes.into_iter().map(|(_, _, f)| f).collect();
    faces.sort_unstable();
    (faces, options.size * spacing)
}

/// The indicatrices of `layout` on evenly spread triangles.
pub fn indicatrices(mesh: &TriMesh, layout: &UvLayout, options: TissotOptions) -> Vec<Indicatrix> {
    let (faces, radius) = sample_faces(mesh, options);
    indicatrices_of(mesh, layout, &faces, radius)
}

/// The indicatrices of `faces` with circles of normalized radius `radius` (degenerate faces
/// left out).
pub fn indicatrices_of(
    mesh: &TriMesh,
    layout: &UvLayout,
    faces: &[u32],
    radius: f64,
) -> Vec<Indicatrix> {
    let scales = chart_scales(mesh, layout);
    faces
        .iter()
        .filter_map(|&f| {
            let scale = scales[layout.face_chart[f as usize] as usize];
            indicatrix(mesh, layout, f, scale, radius)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svd_of_a_rotation_and_a_stretch() {
        let angle = 0.7f64;
        let (c, s) = (angle.cos(), angle.sin());
        // J = R · diag(3, 0.5): columns R e_x · 3, R e_y · 0.5.
        let (s1, s2, [u1, u2], [v1, v2]) =
            svd_2x2([DVec2::new(c, s) * 3.0, DVec2::new(-s, c) * 0.5]);
        assert!((s1 - 3.0).abs() < 1e-12 && (s2 - 0.5).abs() < 1e-12);
        assert!((u1.dot(DVec2::new(c, s)).abs() - 1.0).abs() < 1e-12);
        assert!(u1.dot(u2).abs() < 1e-12 && v1.dot(v2).abs() < 1e-12);
        assert!((v1.x.abs() - 1.0).abs() < 1e-12);
    }
}
