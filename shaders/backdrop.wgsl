// The UV view's background: a grid in UV space and the unit square, drawn as one full-screen
// triangle before the charts. UV coordinates come from the inverse of the view transform.

struct Backdrop {
    // Clip space to UV space.
    clip_to_uv: mat4x4<f32>,
    // x: grid spacing in UV units; y: pixels per UV unit.
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> b: Backdrop;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOut {
    let x = f32((index << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(index & 2u) * 2.0 - 1.0;
    var out: VertexOut;
    out.clip = vec4<f32>(x, y, 1.0, 1.0);
    out.ndc = vec2<f32>(x, y);
    return out;
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3<f32>(0.0031308));
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let uv = (b.clip_to_uv * vec4<f32>(in.ndc, 0.0, 1.0)).xy;
    let pixel = 1.0 / b.params.y;
    var color = vec3<f32>(0.010, 0.010, 0.012);
    let inside = all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0));
    if (inside) {
        color = vec3<f32>(0.028, 0.028, 0.034);
    }
    // Grid lines one pixel wide.
    let g = uv / b.params.x;
    let d = abs(fract(g - 0.5) - 0.5) * b.params.x / pixel;
    if (min(d.x, d.y) < 0.5) {
        color = color + vec3<f32>(0.025);
    }
    // The unit square's outline, two pixels wide.
    let edge = min(abs(uv), abs(uv - vec2<f32>(1.0))) / pixel;
    let within = (uv >= vec2<f32>(-2.0 * pixel)) & (uv <= vec2<f32>(1.0 + 2.0 * pixel));
    if ((edge.x < 1.0 && within.y) || (edge.y < 1.0 && within.x)) {
        color = vec3<f32>(0.35, 0.35, 0.4);
    }
    return vec4<f32>(linear_to_srgb(color), 1.0);
}
