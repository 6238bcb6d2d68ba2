// The plane pass: one fullscreen triangle; each fragment evaluates the 2D noise at its pixel and
// writes the raw value (R32Float) and its colour-mapped view (sRGB). Composed after noise.wgsl
// and colormap.wgsl (src/gpu/shaders.rs).

// src/gpu/plane_pass.rs PlaneViewUniform.
struct PlaneView {
    origin: vec2<f32>,
    scale: f32,
    three_sigma: f32,
    colormap: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> noise: PlaneNoise;
@group(0) @binding(1) var<uniform> view: PlaneView;

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

struct PlaneOutput {
    @location(0) raw: f32,
    @location(1) colour: vec4<f32>,
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> PlaneOutput {
    // position.xy is the pixel centre (i + 0.5, j + 0.5), as View::point on the CPU.
    let x = view.origin.x + position.x * view.scale;
    let y = view.origin.y + position.y * view.scale;
    let n = plane_noise(noise, x, y);
    let t = 0.5 + 0.5 * n / view.three_sigma;
    var out: PlaneOutput;
    out.raw = n;
    out.colour = vec4<f32>(srgb_to_linear(colormap(t, view.colormap)), 1.0);
    return out;
}
