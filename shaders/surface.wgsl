// The surface pass: setup-free surface noise (the paper's section 3). Each fragment at object-space
// p with normal n visits the Poisson-disk samples near p through the grid, projects them onto the
// tangent plane of (p, n) and filters them with the kernels of section 2. Composed after
// noise.wgsl, colormap.wgsl and grid.wgsl. src/noise/surface.rs has the same functions.

const FALLOFF_LINEAR: u32 = 1u;

// src/gpu/surface_pass.rs SurfaceUniform.
struct SurfaceUniform {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    direction: vec4<f32>,
    shape: KernelShape,
    three_sigma: f32,
    // Samples within this of the fragment's tangent plane and projection are marked when shown.
    dot_radius: f32,
    // The grid query's radius: the support's bounding sphere (SurfaceNoise::reach).
    reach: f32,
    falloff: u32,
    colormap: u32,
    max_visits: u32,
    show_samples: u32,
    output: u32,
    // Fragments left of this column show the unfiltered kernel (compare).
    split: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> surface: SurfaceUniform;

// false: visit every sample instead of the grid's neighbours (the benchmark's baseline).
override USE_GRID: bool = true;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> VertexOut {
    var out: VertexOut;
    out.clip = surface.view_proj * vec4<f32>(position, 1.0);
    out.position = position;
    out.normal = normal;
    return out;
}

// The tangent axis t at n: `direction` projected onto the tangent plane (tangent_frame).
fn tangent_axis(n: vec3<f32>, direction: vec3<f32>) -> vec3<f32> {
    var g = direction;
    if abs(dot(g, n)) > 0.999 {
        g = select(vec3(0.0, 1.0, 0.0), vec3(1.0, 0.0, 0.0), abs(n.x) < 0.9);
    }
    let k = dot(g, n);
    return normalize(g - k * n);
}

fn falloff_weight(d: f32, falloff: u32, pi_a2: f32, radius: f32, is_smooth: bool) -> f32 {
    if falloff == FALLOFF_LINEAR {
        return 1.0 - abs(d) / radius;
    }
    return exp(-pi_a2 * d * d) * truncation_window(d * d, radius, is_smooth);
}

// One sample's contribution at p (SurfaceNoise::sample_contribution), and whether it lies in
// the support (only those count toward the cap): (re, im, 1) or (0, 0, 0).
fn sample_contribution(s: GridSample, p: vec3<f32>, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>,
                       fk: FilteredKernel) -> vec3<f32> {
    let k = surface.shape;
    let x = s.position - p;
    let d = dot(x, n);
    if abs(d) >= k.radius {
        return vec3(0.0);
    }
    let q = x - d * n;
    // The kernel is evaluated at p - x_k, in tangent-plane coordinates, in its own frame.
    let y = to_kernel_frame(k, vec2(-dot(q, t), -dot(q, b)));
    let d2 = dot(y, y);
    if d2 >= k.radius * k.radius {
        return vec3(0.0);
    }
    let is_smooth = k.truncation == TRUNCATION_SMOOTH;
    let falloff = falloff_weight(d, surface.falloff, k.pi_a2, k.radius, is_smooth);
    let g = kernel_value(k, fk, y, d2, s.orientation);
    return vec3(s.weight * falloff * g, 1.0);
}

// The footprint s² J Jᵀ on the tangent plane, J's columns dp/dx and dp/dy projected on (t, b)
// (tangent_jacobian, Sym2::footprint).
fn tangent_footprint(dpx: vec3<f32>, dpy: vec3<f32>, t: vec3<f32>, b: vec3<f32>, s: f32) -> vec3<f32> {
    let j00 = dot(dpx, t);
    let j01 = dot(dpy, t);
    let j10 = dot(dpx, b);
    let j11 = dot(dpy, b);
    let s2 = s * s;
    return s2 * vec3(j00 * j00 + j01 * j01, j00 * j10 + j01 * j11, j10 * j10 + j11 * j11);
}

// The fragment's frame, filtered kernel and running sum, for visit_sample (grid_query's
// callback).
var<private> frame_n: vec3<f32>;
var<private> frame_t: vec3<f32>;
var<private> frame_b: vec3<f32>;
var<private> frame_kernel: FilteredKernel;
var<private> noise_sum: vec2<f32>;
var<private> near_sample: bool;

fn visit_sample(s: GridSample, p: vec3<f32>, d2: f32) -> bool {
    let c = sample_contribution(s, p, frame_n, frame_t, frame_b, frame_kernel);
    noise_sum += c.xy;
    if surface.show_samples != 0u {
        let x = s.position - p;
        let d = dot(x, frame_n);
        let q = x - d * frame_n;
        let r = surface.dot_radius;
        near_sample = near_sample || (abs(d) < 2.0 * r && dot(q, q) < r * r);
    }
    return c.z != 0.0;
}

// The kernel filtered at this fragment: unfiltered left of the compare split.
fn fragment_kernel(pixel_x: f32, dpx: vec3<f32>, dpy: vec3<f32>) -> FilteredKernel {
    var k = surface.shape;
    if u32(pixel_x) < surface.split {
        k.filtering = FILTERING_NONE;
    }
    return filter_kernel(k, tangent_footprint(dpx, dpy, frame_t, frame_b, k.filter_width));
}

struct SurfaceOutput {
    @location(0) raw: f32,
    @location(1) colour: vec4<f32>,
}

@fragment
fn fs_main(in: VertexOut) -> SurfaceOutput {
    // The screen derivatives first, in uniform control flow.
    let dpx = dpdx(in.position);
    let dpy = dpdy(in.position);
    frame_n = normalize(in.normal);
    frame_t = tangent_axis(frame_n, surface.direction.xyz);
    frame_b = cross(frame_n, frame_t);
    frame_kernel = fragment_kernel(in.clip.x, dpx, dpy);
    noise_sum = vec2(0.0);
    near_sample = false;
    var visits: u32;
    if USE_GRID {
        visits = grid_query(in.position, surface.reach, surface.max_visits);
    } else {
        visits = brute_query(in.position, surface.reach, surface.max_visits);
    }
    let n = output_value(noise_sum, surface.output, frame_kernel.contrast);
    let t = display_output(n, surface.output, surface.three_sigma);
    // Simple lighting from the camera, so the shape reads; magenta where the visit cap cut the sum.
    let light = 0.35 + 0.65 * abs(dot(frame_n, normalize(surface.eye.xyz - in.position)));
    var colour = srgb_to_linear(colormap(t, surface.colormap)) * light;
    if visits >= surface.max_visits {
        colour = vec3(1.0, 0.0, 1.0);
    }
    if near_sample {
        colour = mix(colour, vec3(1.0, 0.25, 0.1), 0.85);
    }
    var out: SurfaceOutput;
    out.raw = n;
    out.colour = vec4<f32>(colour, 1.0);
    return out;
}
