//! Tissot's indicatrices ([`crate::distortion::tissot`]) as triangles for the renderer: per
//! indicatrix a filled ellipse in the colour of its triangle's measure, a dark outline and its
//! two semi-axes as dark bars (σ1 along the long one). One set lies in the UV plane (the image
//! of a surface circle), the other on the surface (the preimage of a texture circle), lifted a
//! little along the normal so that the surface does not hide it.
//!
//! An axis is drawn at most [`MAX_AXIS`] times the circle's radius: a triangle stretched a
//! hundredfold would otherwise cover the view; the ellipse keeps its shape up to that length.

use glam::{DVec2, DVec3};

use super::scene::Vertex;
use crate::distortion::tissot::Indicatrix;

/// Segments of an ellipse's outline.
const SEGMENTS: usize = 24;
/// The longest axis drawn, in circle radii.
pub const MAX_AXIS: f64 = 2.5;
/// Outline and axes.
const INK: [f32; 3] = [0.015, 0.015, 0.02];

/// The vertices of the UV-view and of the surface-view indicatrices, each a triangle list;
/// `color` gives the fill of a face's indicatrix, `radius` is the circle's (normalized)
/// radius, `uv_radius` the same circle's radius in UV as shown.
pub fn tissot_vertices(
    indicatrices: &[Indicatrix],
    color: impl Fn(u32) -> [f32; 3],
    radius: f64,
) -> [Vec<Vertex>; 2] {
    let mut uv = Vec::with_capacity(indicatrices.len() * (SEGMENTS * 3 + 12));
    let mut surface = Vec::with_capacity(uv.capacity());
    for t in indicatrices {
        let fill = color(t.face);
        // In UV: the plane z = 0, positions unused (the UV view places vertices by their UV).
        let [a, b] = t
            .uv_axes
            .map(|axis| clamp_length(axis, MAX_AXIS * radius_uv(t, radius)));
        let uv_point = |p: DVec2| (DVec3::ZERO, p);
        ellipse(&mut uv, t.center_uv, a, b, fill, DVec3::Z, uv_point);
        // On the surface: the tangent plane, lifted by a tenth of the radius.
        let [a, b] = t
            .surface_axes
            .map(|axis| clamp_length3(axis, MAX_AXIS * radius));
        let lifted = t.center_surface + t.normal * (0.1 * radius);
        let frame_x = a.try_normalize().unwrap_or(DVec3::X);
        let frame_y = t.normal.cross(frame_x);
        let to_2d = |v: DVec3| DVec2::new(v.dot(frame_x), v.dot(frame_y));
        let surface_point = |p: DVec2| (lifted + frame_x * p.x + frame_y * p.y, DVec2::ZERO);
        ellipse(
            &mut surface,
            DVec2::ZERO,
            to_2d(a),
            to_2d(b),
            fill,
            t.normal,
            surface_point,
        );
    }
    [uv, surface]
}

/// The indicatrices of `outcome`'s layout as both vertex sets, filled by `measure` on the
/// heatmap's scale for `range` (what the app and `uvlab render` both draw).
pub fn for_outcome(
    mesh: &crate::mesh::TriMesh,
    outcome: &crate::unwrap::pipeline::Outcome,
    measure: crate::distortion::Measure,
    range: super::heat_scale::HeatRange,
    options: crate::distortion::tissot::TissotOptions,
) -> [Vec<Vertex>; 2] {
    let values = super::scene::face_values(&outcome.maps, measure);
    let areas: Vec<f64> = outcome.maps.iter().map(|m| m.area).collect();
    let scale = super::heat_scale::HeatScale::new(measure, &values, &areas, range);
    let (faces, radius) = crate::distortion::tissot::sample_faces(mesh, options);
    let indicatrices =
        crate::distortion::tissot::indicatrices_of(mesh, &outcome.layout, &faces, radius);
    tissot_vertices(&indicatrices, |f| scale.color(values[f as usize]), radius)
}

/// The UV radius of the circle drawn for `t`: its normalized radius in UV as shown.
fn radius_uv(t: &Indicatrix, radius: f64) -> f64 {
    // |uv_axes[0]| = s1 · radius / chart_scale, so radius / chart_scale = |uv_axes[0]| / s1.
    let shown = t.uv_axes[0].length() / t.s1.max(1e-300);
    if shown.is_finite() { shown } else { radius }
}

fn clamp_length(v: DVec2, max: f64) -> DVec2 {
    let length = v.length();
    if length > max { v * (max / length) } else { v }
}

fn clamp_length3(v: DVec3, max: f64) -> DVec3 {
    let length = v.length();
    if length > max { v * (max / length) } else { v }
}

/// Appends an ellipse with semi-axes `a` and `b` about `center` (2D coordinates that `place`
/// turns into a vertex's position and UV): fill with its outline, axes.
fn ellipse(
    out: &mut Vec<Vertex>,
    center: DVec2,
    a: DVec2,
    b: DVec2,
    fill: [f32; 3],
    normal: DVec3,
    place: impl Fn(DVec2) -> (DVec3, DVec2),
) {
    // Alpha is 1 on the rim and 0 inside: the mesh shader inks the rim from it (a line of
    // constant width in pixels), so an ellipse is one triangle a segment.
    let mut push = |p: DVec2, color: [f32; 3], rim: f32| {
        let (position, uv) = place(p);
        out.push(Vertex {
            position: position.as_vec3().to_array(),
            uv: uv.as_vec2().to_array(),
            normal: normal.as_vec3().to_array(),
            color: [color[0], color[1], color[2], rim],
            face: u32::MAX,
            flags: 0,
            edge_colors: [0; 3],
        });
    };
    let at = |k: usize, scale: f64| {
        let angle = std::f64::consts::TAU * k as f64 / SEGMENTS as f64;
        center + (a * angle.cos() + b * angle.sin()) * scale
    };
    for k in 0..SEGMENTS {
        push(center, fill, 0.0);
        push(at(k, 1.0), fill, 1.0);
        push(at(k + 1, 1.0), fill, 1.0);
    }
    // The semi-axes as bars through the centre, a twentieth of the short axis wide.
    let width = 0.05 * a.length().min(b.length());
    for (axis, across) in [(a, b), (b, a)] {
        let side = across.try_normalize().unwrap_or(DVec2::Y) * width;
        let corners = [
            center - axis - side,
            center + axis - side,
            center + axis + side,
            center - axis + side,
        ];
        for k in [0, 1, 2, 0, 2, 3] {
            push(corners[k], INK, 0.0);
        }
    }
}
