// A finished view with the marks that change often drawn over it: the faces outside a
// histogram brush dimmed, and the hovered face lit. One full-screen triangle reads the view's
// colour and face numbers (drawn once by mesh.wgsl), so a brush or a hover costs one pass
// over the pixels instead of drawing the mesh again. An overlay (Tissot's indicatrices) is
// drawn into the view before (render::marks), with no face numbers: its pixels stay as they are.

struct Composite {
    // x: 1 when a brush is on, y: the highlighted face + 1 (0 for none).
    marks: vec4<u32>,
};

@group(0) @binding(0) var<uniform> c: Composite;
@group(0) @binding(1) var base_color: texture_2d<f32>;
@group(0) @binding(2) var base_faces: texture_2d<u32>;
// One bit per face: in the brush.
@group(0) @binding(3) var<storage, read> brushed: array<u32>;

struct Out {
    @location(0) color: vec4<f32>,
    @location(1) face: u32,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let x = f32((index << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(index & 2u) * 2.0 - 1.0;
    return vec4<f32>(x, y, 0.0, 1.0);
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> Out {
    let pixel = vec2<i32>(position.xy);
    var out: Out;
    out.color = textureLoad(base_color, pixel, 0);
    out.face = 0u;
    if (c.marks.x == 0u && c.marks.y == 0u) {
        return out;
    }
    // Face numbers are stored plus one: 0 is the background.
    let id = textureLoad(base_faces, pixel, 0).x;
    // The background, and with no brush every face but the hovered one, stay as they are.
    if (id == 0u || (c.marks.x == 0u && id != c.marks.y)) {
        return out;
    }
    let face = id - 1u;
    var color = srgb_to_linear(out.color.rgb);
    if (c.marks.x != 0u && ((brushed[face / 32u] >> (face % 32u)) & 1u) == 0u) {
        // Outside the brush: dimmed, so the brushed faces stand out in both views.
        color = color * 0.18;
    }
    if (id == c.marks.y) {
        color = mix(color, vec3<f32>(1.0, 0.95, 0.1), 0.6);
    }
    out.color = vec4<f32>(linear_to_srgb(color), 1.0);
    return out;
}
