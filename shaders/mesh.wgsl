// The mesh, in 3D or laid out in UV space, with the surface patterns and overlays.
//
// Vertices come per corner (three per face, no index buffer), so the corner's barycentric
// coordinate follows from the vertex index and edges can be drawn in the fragment shader at a
// width in pixels, without a line pipeline. The target is Rgba8Unorm, which egui and PNG treat
// as sRGB-encoded: colours are computed in linear space and encoded at the end.

struct Uniforms {
    view_proj: mat4x4<f32>,
    // Colours, linear RGB (alpha unused).
    checker_a: vec4<f32>,
    checker_b: vec4<f32>,
    // x: pattern scale (cells per UV unit), y: line width in pixels, z: 1 for the UV view,
    // w: unused.
    params: vec4<f32>,
    // x: shading mode, y: overlay bits.
    modes: vec4<u32>,
    // The hovered edge as (face, corner opposite it) on each side; u32::MAX for none.
    highlight_edge: vec4<u32>,
    // Direction towards the light, in world space (the camera's, a headlight).
    light: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

// Shading modes.
const SHADE_CHECKER: u32 = 0u;
const SHADE_GRID: u32 = 1u;
const SHADE_CIRCLES: u32 = 2u;
const SHADE_COLOR: u32 = 3u; // per-face colour from the vertex (heatmap, charts)
const SHADE_PLAIN: u32 = 4u;

// Overlay bits (uniform) and edge kinds (per face, two bits per edge).
const SHOW_WIREFRAME: u32 = 1u;
const SHOW_SEAMS: u32 = 2u;
const SHOW_BOUNDARIES: u32 = 4u;
const SHOW_FLIPPED: u32 = 8u;
const SHOW_OVERLAPS: u32 = 16u;
const EDGE_SEAM: u32 = 1u;
const EDGE_BOUNDARY: u32 = 2u;
const FACE_FLIPPED: u32 = 64u;
const FACE_OVERLAPS: u32 = 128u;
const FACE_SELECTED: u32 = 256u;
const EDGE_SELECTED: u32 = 512u; // shifted by the edge's corner

struct VertexIn {
    @builtin(vertex_index) index: u32,
    @location(0) position: vec3<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) normal: vec3<f32>,
    @location(3) color: vec4<f32>,
    @location(4) face: u32,
    @location(5) flags: u32,
    @location(6) edge_colors: vec3<u32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) barycentric: vec3<f32>,
    @location(4) @interpolate(flat) face: u32,
    @location(5) @interpolate(flat) flags: u32,
    @location(6) @interpolate(flat) edge_colors: vec3<u32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    var position = v.position;
    if (u.params.z > 0.5) {
        position = vec3<f32>(v.uv, 0.0);
    }
    out.clip = u.view_proj * vec4<f32>(position, 1.0);
    out.uv = v.uv;
    out.normal = v.normal;
    out.color = v.color;
    let corner = v.index % 3u;
    out.barycentric = vec3<f32>(f32(corner == 0u), f32(corner == 1u), f32(corner == 2u));
    out.face = v.face;
    out.flags = v.flags;
    out.edge_colors = v.edge_colors;
    return out;
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3<f32>(0.0031308));
}

// 1 on a line of `width` pixels centred where `x` crosses an integer, 0 elsewhere.
fn line_mask(x: vec2<f32>, width: f32) -> f32 {
    let d = abs(fract(x - 0.5) - 0.5) / max(fwidth(x), vec2<f32>(1e-6));
    return f32(min(d.x, d.y) < 0.5 * width);
}

fn surface_pattern(uv: vec2<f32>, mode: u32) -> vec3<f32> {
    // A small offset keeps cell borders off the pixel centres of the default framing (where
    // rounding noise would make a border ragged).
    let p = uv * u.params.x + vec2<f32>(0.0013, 0.0017);
    if (mode == SHADE_CHECKER) {
        let cell = vec2<i32>(floor(p));
        let parity = (cell.x + cell.y) & 1;
        return select(u.checker_a.rgb, u.checker_b.rgb, parity == 1);
    }
    if (mode == SHADE_GRID) {
        return select(u.checker_a.rgb, u.checker_b.rgb, line_mask(p, 1.5) > 0.5);
    }
    // Circles: rings centred in each cell; a conformal map keeps them round.
    let q = fract(p) - 0.5;
    let r = length(q) * 4.0;
    let ring = abs(fract(r - 0.5) - 0.5) / max(fwidth(r), 1e-6);
    let inside = length(q) < 0.45;
    return select(u.checker_a.rgb, u.checker_b.rgb, inside && ring < 0.9);
}

// The colour, and the face's number plus one (0 is the background) for the marks drawn
// over the finished view (composite.wgsl).
struct FragmentOut {
    @location(0) color: vec4<f32>,
    @location(1) face: u32,
};

@fragment
fn fs_main(in: VertexOut) -> FragmentOut {
    let mode = u.modes.x;
    let overlays = u.modes.y;
    var color: vec3<f32>;
    if (mode == SHADE_COLOR) {
        color = in.color.rgb;
    } else if (mode == SHADE_PLAIN) {
        color = vec3<f32>(0.72, 0.72, 0.74);
    } else {
        color = surface_pattern(in.uv, mode);
    }
    if ((overlays & SHOW_FLIPPED) != 0u && (in.flags & FACE_FLIPPED) != 0u) {
        color = vec3<f32>(0.9, 0.02, 0.02);
    } else if ((overlays & SHOW_OVERLAPS) != 0u && (in.flags & FACE_OVERLAPS) != 0u) {
        // Hatched magenta, so an overlap reads differently from a flip.
        let stripe = fract((in.clip.x + in.clip.y) / 8.0) < 0.5;
        color = select(color, vec3<f32>(0.85, 0.0, 0.75), stripe);
    }
    if ((in.flags & FACE_SELECTED) != 0u) {
        // A selected island: an orange tint, as Blender's selected faces.
        color = mix(color, vec3<f32>(1.0, 0.38, 0.02), 0.45);
    }
    if (u.params.z < 0.5) {
        // Headlight with a floor, so faces seen edge-on stay readable; both sides lit.
        let n = normalize(in.normal);
        let lambert = abs(dot(n, u.light.xyz));
        color = color * (0.35 + 0.65 * lambert);
    }
    // Edges: distance to each edge in pixels, from the barycentric coordinates.
    let pixels = in.barycentric / max(fwidth(in.barycentric), vec3<f32>(1e-6));
    let width = u.params.y;
    for (var k = 0u; k < 3u; k = k + 1u) {
        let kind = (in.flags >> (2u * k)) & 3u;
        let hovered = (in.face == u.highlight_edge.x && k == u.highlight_edge.y)
            || (in.face == u.highlight_edge.z && k == u.highlight_edge.w);
        let selected = ((in.flags >> (9u + k)) & 1u) != 0u;
        if (hovered && pixels[k] < 2.5 * width) {
            color = vec3<f32>(1.0, 1.0, 0.2);
        } else if (selected && pixels[k] < 2.2 * width) {
            // A selected edge: orange as Blender's, a selected seam red with an orange rim.
            let core = kind == EDGE_SEAM && pixels[k] < 1.1 * width;
            color = select(vec3<f32>(1.0, 0.6, 0.05), vec3<f32>(0.9, 0.05, 0.05), core);
        } else if (kind == EDGE_SEAM && (overlays & SHOW_SEAMS) != 0u && pixels[k] < 1.6 * width) {
            // In 3D one clear colour; in UV each seam edge has its own, shared by its two
            // sides, so the artist sees which edges meet.
            if (u.params.z > 0.5) {
                color = unpack4x8unorm(in.edge_colors[k]).rgb;
            } else {
                color = vec3<f32>(1.0, 0.36, 0.0);
            }
        } else if (kind == EDGE_BOUNDARY && (overlays & SHOW_BOUNDARIES) != 0u && pixels[k] < 1.6 * width) {
            color = vec3<f32>(0.0, 0.55, 1.0);
        } else if ((overlays & SHOW_WIREFRAME) != 0u && pixels[k] < 0.5 * width) {
            color = mix(color, vec3<f32>(0.02, 0.02, 0.02), 0.6);
        }
    }
    // Selected vertices: a round dot of a few pixels about each, drawn by the faces around it
    // (each its corner's part), orange with a dark rim as Blender's. The offset from corner k
    // in pixels solves b_i = g_i · d, b_j = g_j · d with the screen gradients of the other two
    // barycentric coordinates (both 0 at the corner).
    let bx = dpdx(in.barycentric);
    let by = dpdy(in.barycentric);
    for (var k = 0u; k < 3u; k = k + 1u) {
        if (((in.flags >> (12u + k)) & 1u) != 0u) {
            let i = (k + 1u) % 3u;
            let j = (k + 2u) % 3u;
            let gi = vec2<f32>(bx[i], by[i]);
            let gj = vec2<f32>(bx[j], by[j]);
            let det = gi.x * gj.y - gi.y * gj.x;
            let bi = in.barycentric[i];
            let bj = in.barycentric[j];
            let d = vec2<f32>(gj.y * bi - gi.y * bj, gi.x * bj - gj.x * bi) / select(det, 1e-12, abs(det) < 1e-12);
            let from_corner = length(d);
            if (from_corner < 1.5 * width + 1.0) {
                color = vec3<f32>(1.0, 0.6, 0.05);
            } else if (from_corner < 1.5 * width + 2.0) {
                color = vec3<f32>(0.05, 0.03, 0.0);
            }
        }
    }
    var out: FragmentOut;
    out.color = vec4<f32>(linear_to_srgb(clamp(color, vec3<f32>(0.0), vec3<f32>(1.0))), 1.0);
    out.face = in.face + 1u;
    return out;
}

// An overlay (Tissot's indicatrices): triangles in their own colours, lit as the surface in
// 3D, with an ink rim where the vertex alpha reaches 1 (a line of constant width in pixels).
// Far cheaper per pixel than fs_main, and an overlay covers many pixels.
@fragment
fn fs_overlay(in: VertexOut) -> FragmentOut {
    var color = in.color.rgb;
    if (1.0 - in.color.a < 1.5 * fwidth(in.color.a)) {
        color = vec3<f32>(0.015, 0.015, 0.02);
    }
    if (u.params.z < 0.5) {
        let lambert = abs(dot(normalize(in.normal), u.light.xyz));
        color = color * (0.35 + 0.65 * lambert);
    }
    var out: FragmentOut;
    out.color = vec4<f32>(linear_to_srgb(clamp(color, vec3<f32>(0.0), vec3<f32>(1.0))), 1.0);
    out.face = 0u;
    return out;
}
