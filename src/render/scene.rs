//! What the renderer draws, as plain buffers: one vertex per face corner, with the face's
//! colour, flags and edge kinds, built from a mesh and its UV layout.

use glam::DVec3;

use super::colormap;
pub use super::heat_scale::{HeatRange, HeatScale};
use crate::distortion::{Measure, MeasureOptions, TriangleMap};
use crate::mesh::{NO_EDGE, Topology, TriMesh, UvLayout};

/// One corner of one face; faces are three consecutive vertices.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub uv: [f32; 2],
    /// The face's normal (flat shading).
    pub normal: [f32; 3],
    /// The face's colour in linear RGB, used by the colour shading (heatmap, charts).
    pub color: [f32; 4],
    pub face: u32,
    /// Two bits per corner `k` for the edge opposite it ([`EDGE_SEAM`], [`EDGE_BOUNDARY`]),
    /// then [`FACE_FLIPPED`], [`FACE_OVERLAPS`], [`FACE_SELECTED`] and one bit per edge from
    /// [`EDGE_SELECTED`], then one bit per corner from [`VERTEX_SELECTED`]. (A histogram brush is
    /// drawn over the finished view instead: `render::marks`.)
    pub flags: u32,
    /// Per corner `k`, the colour of the seam opposite it in the UV view (RGBA8, linear).
    pub edge_colors: [u32; 3],
}

pub const EDGE_SEAM: u32 = 1;
pub const EDGE_BOUNDARY: u32 = 2;
pub const FACE_FLIPPED: u32 = 64;
pub const FACE_OVERLAPS: u32 = 128;
/// The face's island is selected (set by the editor on the built vertices).
pub const FACE_SELECTED: u32 = 256;

/// Edge `k` of a face (the side opposite corner `k`) is selected: bit `EDGE_SELECTED << k`.
pub const EDGE_SELECTED: u32 = 512;

/// Corner `k` of a face is a selected vertex: bit `VERTEX_SELECTED << k`.
pub const VERTEX_SELECTED: u32 = 4096;

/// Marks the corners whose vertex `selected` (per vertex of `mesh`) flags as selected.
pub fn mark_vertices(vertices: &mut [Vertex], mesh: &TriMesh, selected: &[bool]) {
    let all_bits = VERTEX_SELECTED * 7;
    for (face, triangle) in vertices.chunks_mut(3).zip(&mesh.triangles) {
        let mut flags = face[0].flags & !all_bits;
        for (corner, &v) in triangle.iter().enumerate() {
            if selected.get(v as usize).copied().unwrap_or(false) {
                flags |= VERTEX_SELECTED << corner;
            }
        }
        for v in face {
            v.flags = flags;
        }
    }
}

/// Marks the edges `selected` (per edge of `topology`) as selected on every face that has
/// them, and the edges `marked` (per edge) as seams: seams marked but not yet unwrapped.
pub fn mark_edges(
    vertices: &mut [Vertex],
    topology: &Topology,
    selected: &[bool],
    marked: &[bool],
) {
    let all_bits = EDGE_SELECTED * 7;
    for (f, face) in vertices.chunks_mut(3).enumerate() {
        let mut flags = face[0].flags & !all_bits;
        for corner in 0..3 {
            let edge = topology.face_edges[f][(corner + 1) % 3];
            if edge == NO_EDGE {
                continue;
            }
            if selected.get(edge as usize).copied().unwrap_or(false) {
                flags |= EDGE_SELECTED << corner;
            }
            let kind = (flags >> (2 * corner)) & 3;
            if kind != EDGE_SEAM && marked.get(edge as usize).copied().unwrap_or(false) {
                flags = (flags & !(3 << (2 * corner))) | (EDGE_SEAM << (2 * corner));
            }
        }
        for v in face {
            v.flags = flags;
        }
    }
}

/// Sets `flag` on the three vertices of each face that `on` marks, and clears it on the rest.
pub fn set_face_flag(vertices: &mut [Vertex], on: &[bool], flag: u32) {
    for (f, face) in vertices.chunks_mut(3).enumerate() {
        let set = on.get(f).copied().unwrap_or(false);
        for v in face {
            v.flags = if set { v.flags | flag } else { v.flags & !flag };
        }
    }
}

/// Per-face state the overlays show.
#[derive(Clone, Debug, Default)]
pub struct FaceMarks {
    pub flipped: Vec<bool>,
    pub overlapping: Vec<bool>,
}

impl FaceMarks {
    /// Flips from the triangle maps, overlaps from the pairs.
    pub fn new(face_count: usize, maps: &[TriangleMap], overlapping_pairs: &[(u32, u32)]) -> Self {
        let mut overlapping = vec![false; face_count];
        for &(a, b) in overlapping_pairs {
            overlapping[a as usize] = true;
            overlapping[b as usize] = true;
        }
        Self {
            flipped: maps.iter().map(|m| m.flipped).collect(),
            overlapping,
        }
    }
}

/// Builds the vertices of `mesh` with the UVs of `layout` (faces and corners of `mesh`).
/// Seams are the edges whose two sides differ in `layout`; `face_colors` gives one linear RGB
/// colour per face.
pub fn build_vertices(
    mesh: &TriMesh,
    topology: &Topology,
    layout: &UvLayout,
    face_colors: &[[f32; 3]],
    marks: &FaceMarks,
) -> Vec<Vertex> {
    let mut is_seam = vec![false; topology.edges.len()];
    for e in layout.seam_edges(mesh, topology) {
        is_seam[e as usize] = true;
    }
    let mut vertices = Vec::with_capacity(3 * mesh.face_count());
    for (f, tri) in mesh.triangles.iter().enumerate() {
        let p: [DVec3; 3] = tri.map(|v| mesh.positions[v as usize]);
        let normal = (p[1] - p[0])
            .cross(p[2] - p[0])
            .normalize_or_zero()
            .as_vec3();
        let mut flags = 0;
        let mut edge_colors = [0u32; 3];
        for corner in 0..3 {
            // Side i runs from corner i to corner i + 1: it is opposite corner i + 2.
            let side = (corner + 1) % 3;
            let edge = topology.face_edges[f][side];
            let kind = if edge == NO_EDGE {
                0
            } else if is_seam[edge as usize] {
                EDGE_SEAM
            } else if topology.edge_faces(edge).len() == 1 {
                EDGE_BOUNDARY
            } else {
                0
            };
            flags |= kind << (2 * corner);
            if kind == EDGE_SEAM {
                edge_colors[corner] = seam_color(edge);
            }
        }
        if marks.flipped.get(f).copied().unwrap_or(false) {
            flags |= FACE_FLIPPED;
        }
        if marks.overlapping.get(f).copied().unwrap_or(false) {
            flags |= FACE_OVERLAPS;
        }
        let [r, g, b] = face_colors.get(f).copied().unwrap_or([0.7; 3]);
        for (corner, point) in p.iter().enumerate() {
            let uv = layout.uv(crate::mesh::FaceId::from_index(f).corner(corner));
            vertices.push(Vertex {
                position: point.as_vec3().to_array(),
                uv: uv.as_vec2().to_array(),
                normal: normal.to_array(),
                color: [r, g, b, 1.0],
                face: f as u32,
                flags,
                edge_colors,
            });
        }
    }
    vertices
}

/// A seam edge's colour in the UV view: bright, and different from its neighbours' (the edge
/// id scrambled by a multiplicative hash), so that the two sides of each edge can be matched.
fn seam_color(edge: u32) -> u32 {
    let scrambled = edge.wrapping_mul(2_654_435_761) >> 8;
    let [r, g, b] = colormap::chart_color(scrambled).map(|c| (c.powf(0.7) * 255.0).round() as u32);
    r | (g << 8) | (b << 16) | (255 << 24)
}

/// The two sides of `edge` as the renderer's edge highlight wants them: (face, corner opposite
/// the edge) for each face, `u32::MAX` where there is none.
pub fn edge_sides(topology: &Topology, edge: u32) -> [u32; 4] {
    let mut sides = [u32::MAX; 4];
    for (k, &f) in topology.edge_faces(edge).iter().take(2).enumerate() {
        let side = topology.face_edges[f as usize]
            .iter()
            .position(|&e| e == edge)
            .expect("the face has the edge");
        // Side i (corner i to i + 1) is opposite corner i + 2.
        sides[2 * k] = f;
        sides[2 * k + 1] = ((side + 2) % 3) as u32;
    }
    sides
}

/// The per-face colours of `shading` (empty where the shader computes them from the UVs) and,
/// for the heatmap, its scale for the legend. The app, `uvlab render` and the benches colour
/// faces through this one function.
pub fn face_colors(
    maps: &[TriangleMap],
    layout: &UvLayout,
    shading: super::Shading,
    measure: Measure,
    range: HeatRange,
) -> (Vec<[f32; 3]>, Option<HeatScale>) {
    match shading {
        super::Shading::Heatmap => {
            let values = face_values(maps, measure);
            let weights: Vec<f64> = maps.iter().map(|m| m.area).collect();
            let scale = HeatScale::new(measure, &values, &weights, range);
            let colors = values.iter().map(|&v| scale.color(v)).collect();
            (colors, Some(scale))
        }
        super::Shading::Charts => (chart_colors(layout), None),
        _ => (Vec::new(), None),
    }
}

/// Per-face values of `measure` (NaN for degenerate triangles).
pub fn face_values(maps: &[TriangleMap], measure: Measure) -> Vec<f64> {
    maps.iter()
        .map(|m| {
            if m.degenerate {
                f64::NAN
            } else {
                measure.evaluate(m, MeasureOptions::default())
            }
        })
        .collect()
}

/// Per-face chart colours.
pub fn chart_colors(layout: &UvLayout) -> Vec<[f32; 3]> {
    layout
        .face_chart
        .iter()
        .map(|&c| colormap::chart_color(c))
        .collect()
}
