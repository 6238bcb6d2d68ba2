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
    // The bump (noise/bump.rs): bump / σ per noise pixel; 0 and no shading output: unlit.
    slope: f32,
    // The unit light in the view's frame, and 1 over the flat plane's light (PlaneLight).
    light: vec4<f32>,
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

// Lambert's term of the bumped normal, N' = normalize(N - slope ∇n) with N = (0, 0, 1) in the
// view's frame, ∇n in the plane's (i right, j down the screen: ∂/∂y up is -∂/∂j)
// (bump::plane_shading).
fn plane_shading(gradient: vec2<f32>) -> f32 {
    let normal = normalize(vec3(-view.slope * gradient.x, view.slope * gradient.y, 1.0));
    return max(dot(normal, view.light.xyz), 0.0);
}

// The value with its gradient (re, im, ∂re/∂x) lit (PlaneLight::shade): the shading itself in
// grey, or the colour-mapped output as the albedo under Lambert plus ambient, over the flat
// plane's light so that the unbumped plane keeps its colours.
fn shade_lit(sum: vec4<f32>, fk: FilteredKernel) -> PlaneOutput {
    let lambert = plane_shading(sum.zw);
    if noise.output == OUTPUT_SHADING {
        var out: PlaneOutput;
        out.raw = lambert;
        out.colour = vec4<f32>(vec3(clamp(lambert, 0.0, 1.0)), 1.0);
        return out;
    }
    var out = shade(sum.xy, fk);
    let light = (AMBIENT + (1.0 - AMBIENT) * lambert) * view.light.w;
    out.colour = vec4<f32>(linear_to_srgb(srgb_to_linear(out.colour.rgb) * light), 1.0);
    return out;
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> PlaneOutput {
    let fk = view_kernel(position.x);
    let frac = view_frac(position.xy);
    if lobe_table.count > 1u {
        let unfiltered = u32(position.x) < view.split;
        return shade(plane_noise_lobes(noise, view.base, frac, unfiltered), fk);
    }
    return shade(plane_noise(noise, view.base, frac, fk), fk);
}

// fs_main with the noise's gradient, lit: the pipeline drawn where there is a bump or the
// shading is shown (noise/plane_light.rs PlaneLight::wants_gradient, src/gpu/plane_pass.rs ENTRIES).
@fragment
fn fs_lit(@builtin(position) position: vec4<f32>) -> PlaneOutput {
    let fk = view_kernel(position.x);
    let frac = view_frac(position.xy);
    if lobe_table.count > 1u {
        let unfiltered = u32(position.x) < view.split;
        return shade_lit(plane_noise_lobes_gradient(noise, view.base, frac, unfiltered), fk);
    }
    return shade_lit(plane_noise_gradient(noise, view.base, frac, fk), fk);
}
