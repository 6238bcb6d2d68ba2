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
    magnitude: f32,
    pi_a2: f32,
    f0: f32,
    cos_omega0: f32,
    sin_omega0: f32,
    radius: f32,
    three_sigma: f32,
    // Samples within this of the fragment's tangent plane and projection are marked when shown.
    dot_radius: f32,
    kernel: u32,
    truncation: u32,
    falloff: u32,
    colormap: u32,
    max_visits: u32,
    show_samples: u32,
    _pad2: u32,
    _pad3: u32,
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

fn sample_contribution(s: GridSample, p: vec3<f32>, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>) -> f32 {
    let x = s.position - p;
    let d = dot(x, n);
    if abs(d) >= surface.radius {
        return 0.0;
    }
    let is_smooth = surface.truncation == TRUNCATION_SMOOTH;
    let falloff = falloff_weight(d, surface.falloff, surface.pi_a2, surface.radius, is_smooth);
    let q = x - d * n;
    // The kernel is evaluated at p - x_k, in tangent-plane coordinates.
    let du = -dot(q, t);
    let dv = -dot(q, b);
    let d2 = du * du + dv * dv;
    if d2 >= surface.radius * surface.radius {
        return 0.0;
    }
    let value = kernel_value(surface.kernel, is_smooth, surface.magnitude, surface.pi_a2, surface.f0,
                             surface.cos_omega0, surface.sin_omega0, surface.radius, du, dv, d2,
                             s.orientation);
    return s.weight * falloff * value;
}

// The fragment's frame and running sum, for visit_sample (grid_query's callback).
var<private> frame_n: vec3<f32>;
var<private> frame_t: vec3<f32>;
var<private> frame_b: vec3<f32>;
var<private> noise_sum: f32;
var<private> near_sample: bool;

fn visit_sample(s: GridSample, p: vec3<f32>, d2: f32) {
    noise_sum += sample_contribution(s, p, frame_n, frame_t, frame_b);
    if surface.show_samples != 0u {
        let x = s.position - p;
        let d = dot(x, frame_n);
        let q = x - d * frame_n;
        let r = surface.dot_radius;
        near_sample = near_sample || (abs(d) < 2.0 * r && dot(q, q) < r * r);
    }
}

struct SurfaceOutput {
    @location(0) raw: f32,
    @location(1) colour: vec4<f32>,
}

@fragment
fn fs_main(in: VertexOut) -> SurfaceOutput {
    frame_n = normalize(in.normal);
    frame_t = tangent_axis(frame_n, surface.direction.xyz);
    frame_b = cross(frame_n, frame_t);
    noise_sum = 0.0;
    near_sample = false;
    var visits: u32;
    if USE_GRID {
        visits = grid_query(in.position, surface.radius * 1.41421356, surface.max_visits);
    } else {
        visits = brute_query(in.position, surface.radius * 1.41421356, surface.max_visits);
    }
    let t = 0.5 + 0.5 * noise_sum / surface.three_sigma;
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
    out.raw = noise_sum;
    out.colour = vec4<f32>(colour, 1.0);
    return out;
}
