// The plane pass: one fullscreen triangle; each fragment evaluates the 2D noise at its pixel and
// writes the raw value (R32Float) and its colour-mapped view (sRGB). Composed after noise.wgsl
// colormap.wgsl and lobes.wgsl (src/gpu/shaders.rs).

// src/gpu/plane_pass.rs PlaneViewUniform (src/noise/plane.rs ViewCells and the display).
struct PlaneView {
    base: vec2<i32>,
    frac: vec2<f32>,
    step: vec4<f32>,
    three_sigma: f32,
    colormap: u32,
    // Pixels left of this column show the unfiltered kernel (compare).
    split: u32,
    _pad: u32,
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

// The pixel centre's cell coordinates: position.xy is (i + 0.5, j + 0.5), as PlaneNoise::pixel
// on the CPU.
fn view_frac(position: vec2<f32>) -> vec2<f32> {
    let x = position.x;
    let y = position.y;
    return view.frac + vec2(view.step.x * x + view.step.y * y, view.step.z * x + view.step.w * y);
}

// The kernel the column at x shows: unfiltered left of the compare split.
fn view_kernel(x: f32) -> FilteredKernel {
    if u32(x) < view.split {
        return noise.unfiltered;
    }
    return noise.filtered;
}

// The raw value and the colour of the complex sum.
fn shade(sum: vec2<f32>, fk: FilteredKernel) -> PlaneOutput {
    let n = output_value(sum, noise.output, fk.contrast);
    let t = display_output(n, noise.output, view.three_sigma);
    var out: PlaneOutput;
    out.raw = n;
    out.colour = vec4<f32>(colormap(t, view.colormap), 1.0);
    return out;
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> PlaneOutput {
    let fk = view_kernel(position.x);
    if lobe_table.count > 1u {
        let unfiltered = u32(position.x) < view.split;
        return shade(plane_noise_lobes(noise, view.base, view_frac(position.xy), unfiltered), fk);
    }
    return shade(plane_noise(noise, view.base, view_frac(position.xy), fk), fk);
}
