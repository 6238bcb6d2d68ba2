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
    // direction_guide (xx, yy, zz) and (xy, xz, yz).
    direction_guide_diag: vec4<f32>,
    direction_guide_off: vec4<f32>,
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
    orientation: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> surface: SurfaceUniform;

// false: visit every sample instead of the grid's neighbours (the benchmark's baseline).
override USE_GRID: bool = true;

const ORIENTATION_DIRECTION: u32 = 0u;
// Under a mesh's line field the direction keeps this weight (surface::DIRECTION_FALLBACK).
const DIRECTION_FALLBACK: f32 = 0.001;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // The mesh's line field as a tensor (Guide: xx, yy, zz and xy, xz, yz), interpolated.
    @location(2) guide_diag: vec3<f32>,
    @location(3) guide_off: vec3<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>,
           @location(2) guide_diag: vec3<f32>, @location(3) guide_off: vec3<f32>) -> VertexOut {
    var out: VertexOut;
    out.clip = surface.view_proj * vec4<f32>(position, 1.0);
    out.position = position;
    out.normal = normal;
    out.guide_diag = guide_diag;
    out.guide_off = guide_off;
    return out;
}

fn guide_times(diag: vec3<f32>, off: vec3<f32>, v: vec3<f32>) -> vec3<f32> {
    return vec3(diag.x * v.x + off.x * v.y + off.y * v.z,
                off.x * v.x + diag.y * v.y + off.z * v.z,
                off.y * v.x + off.z * v.y + diag.z * v.z);
}

// The frame's first axis at n: the larger eigenvector of the guide on the tangent plane, signed
// to agree with the direction (guided_axis).
fn guided_axis(n: vec3<f32>, diag: vec3<f32>, off: vec3<f32>, d: vec3<f32>) -> vec3<f32> {
    let a = select(vec3(0.0, 1.0, 0.0), vec3(1.0, 0.0, 0.0), abs(n.x) < 0.9);
    let e1 = normalize(a - dot(a, n) * n);
    let e2 = cross(n, e1);
    let g1 = guide_times(diag, off, e1);
    let g2 = guide_times(diag, off, e2);
    let theta = 0.5 * atan2(2.0 * dot(e1, g2), dot(e1, g1) - dot(e2, g2));
    let t = cos(theta) * e1 + sin(theta) * e2;
    return select(t, -t, dot(t, d) < 0.0);
}

// The tangent axis t at n from the mesh's interpolated line field, or from the direction
// (SurfaceNoise::frame with frame_guide).
fn fragment_axis(n: vec3<f32>, guide_diag: vec3<f32>, guide_off: vec3<f32>) -> vec3<f32> {
    var diag = surface.direction_guide_diag.xyz;
    var off = surface.direction_guide_off.xyz;
    if surface.orientation != ORIENTATION_DIRECTION {
        diag = guide_diag + DIRECTION_FALLBACK * diag;
        off = guide_off + DIRECTION_FALLBACK * off;
    }
    return guided_axis(n, diag, off, surface.direction.xyz);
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

// false: visit every sample within the reach, reading its attributes (the benchmark's "before").
override SUPPORT_PRETEST: bool = true;

// Whether a grid cell (centre, half its side) can hold a sample inside the slab |d| < r and the
// support's circumscribed circle (SurfaceNoise::cell_in_reach): the box's extent along n is
// half (|nx| + |ny| + |nz|), its bounding sphere's radius half √3; a margin keeps it
// conservative under rounding.
fn cell_in_reach(centre: vec3<f32>, half: f32, p: vec3<f32>) -> bool {
    if !SUPPORT_PRETEST {
        return true;
    }
    let k = surface.shape;
    let margin = 1e-3 * k.radius;
    let x = centre - p;
    let d = dot(x, frame_n);
    let n = abs(frame_n);
    if abs(d) > k.radius + half * (n.x + n.y + n.z) + margin {
        return false;
    }
    let q = x - d * frame_n;
    let reach = k.radius * max(1.0, k.aspect) + half * 1.7320508 + margin;
    return dot(q, q) <= reach * reach;
}

// Whether a sample can contribute at p, from its position alone: inside the falloff's slab and
// the kernel's support (sample_contribution's first tests, the same arithmetic). Only those are
// visited, so the lookup reads attributes and counts toward the cap for them alone.
fn sample_in_reach(position: vec3<f32>, p: vec3<f32>) -> bool {
    if !SUPPORT_PRETEST {
        return true;
    }
    let k = surface.shape;
    let x = position - p;
    let d = dot(x, frame_n);
    if abs(d) >= k.radius {
        return false;
    }
    let q = x - d * frame_n;
    let y = to_kernel_frame(k, vec2(-dot(q, frame_t), -dot(q, frame_b)));
    return dot(y, y) < k.radius * k.radius;
}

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
    frame_t = fragment_axis(frame_n, in.guide_diag, in.guide_off);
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
