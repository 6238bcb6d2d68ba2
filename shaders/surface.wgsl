// The surface pass: noise on a mesh by one of three methods (src/noise/surface/mod.rs): the
// paper's setup-free noise (surface_setup_free.wgsl), solid noise (surface_solid.wgsl), or the
// plane's noise through texture coordinates (surface_uv.wgsl); the left half of the view may show
// another method than the right (`versus`). Composed after noise.wgsl, colormap.wgsl, grid.wgsl
// and the grid's storage, surface_frame.wgsl, the three methods and their lobes
// (surface_lobes.wgsl).

const METHOD_SETUP_FREE: u32 = 0u;
const METHOD_SOLID: u32 = 1u;
const METHOD_UV: u32 = 2u;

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
    method: u32,
    // Fragments left of versus_split show the method `versus`, normalized by its own 3σ.
    versus: u32,
    versus_split: u32,
    versus_three_sigma: f32,
    // method uv: noise pixels per texture unit, and the plane's impulse grid.
    uv_scale: f32,
    exp_neg_mean: f32,
    seed: u32,
    // method solid: the ball its support fits in (SurfaceNoise::solid_reach).
    solid_reach: f32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> surface: SurfaceUniform;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // The mesh's line field as a tensor (Guide: xx, yy, zz and xy, xz, yz), interpolated.
    @location(2) guide_diag: vec3<f32>,
    @location(3) guide_off: vec3<f32>,
    @location(4) uv: vec2<f32>,
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>,
           @location(2) guide_diag: vec3<f32>, @location(3) guide_off: vec3<f32>,
           @location(4) uv: vec2<f32>) -> VertexOut {
    var out: VertexOut;
    out.clip = surface.view_proj * vec4<f32>(position, 1.0);
    out.position = position;
    out.normal = normal;
    out.guide_diag = guide_diag;
    out.guide_off = guide_off;
    out.uv = uv;
    return out;
}

// What a method needs of one fragment (src/noise/surface/mod.rs Fragment).
struct Fragment {
    position: vec3<f32>,
    // Unit length.
    normal: vec3<f32>,
    guide_diag: vec3<f32>,
    guide_off: vec3<f32>,
    dpx: vec3<f32>,
    dpy: vec3<f32>,
    uv: vec2<f32>,
    duvx: vec2<f32>,
    duvy: vec2<f32>,
}

// What a method gives it (SurfaceValue).
struct MethodValue {
    sum: vec2<f32>,
    visits: u32,
    contrast: f32,
    distortion: f32,
}

// The fragment's normal, the method that queries the grid, the running sum and whether a sample
// lies near, for grid_query's callbacks (WGSL has no closures).
var<private> frame_n: vec3<f32>;
var<private> active_method: u32;
var<private> noise_sum: vec2<f32>;
var<private> near_sample: bool;

// The noise by `method` at a fragment (SurfaceNoise::value).
fn method_value(method: u32, f: Fragment, unfiltered: bool) -> MethodValue {
    frame_n = f.normal;
    active_method = method;
    if draws_lobes() && method == METHOD_SETUP_FREE {
        return setup_free_lobes_value(f, unfiltered);
    }
    if draws_lobes() && method == METHOD_UV {
        return uv_lobes_value(f, unfiltered);
    }
    if method == METHOD_SOLID {
        return solid_value(f, unfiltered);
    }
    if method == METHOD_UV {
        return uv_value(f, unfiltered);
    }
    return setup_free_value(f, unfiltered);
}

// grid.wgsl's callbacks, for the method querying.
fn row_span(yz: vec2<f32>, p: vec3<f32>) -> vec2<f32> {
    if SURFACE_LOBES && active_method == METHOD_SETUP_FREE_LOBES {
        return setup_free_lobes_row_span(yz, p);
    }
    if active_method == METHOD_SOLID {
        return solid_row_span(yz, p);
    }
    return setup_free_row_span(yz, p);
}

fn cell_in_reach(centre: vec3<f32>, half: f32, p: vec3<f32>) -> bool {
    if SURFACE_LOBES && active_method == METHOD_SETUP_FREE_LOBES {
        return setup_free_lobes_cell_in_reach(centre, half, p);
    }
    if active_method == METHOD_SOLID {
        return solid_cell_in_reach(centre, half, p);
    }
    return setup_free_cell_in_reach(centre, half, p);
}

fn sample_in_reach(position: vec3<f32>, p: vec3<f32>) -> bool {
    if SURFACE_LOBES && active_method == METHOD_SETUP_FREE_LOBES {
        return setup_free_lobes_sample_in_reach(position, p);
    }
    if active_method == METHOD_SOLID {
        return solid_sample_in_reach(position, p);
    }
    return setup_free_sample_in_reach(position, p);
}

fn visit_sample(s: GridSample, p: vec3<f32>, d2: f32) -> bool {
    var c: vec3<f32>;
    if SURFACE_LOBES && active_method == METHOD_SETUP_FREE_LOBES {
        c = setup_free_lobes_contribution(s, p);
    } else if active_method == METHOD_SOLID {
        c = solid_contribution(s, p, frame_solid);
    } else {
        c = sample_contribution(s, p, frame_n, frame_t, frame_b, frame_kernel);
    }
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

struct SurfaceOutput {
    @location(0) raw: f32,
    @location(1) colour: vec4<f32>,
}

// The key light's direction: from the camera's direction to the object (its centre at the
// origin), turned up and to the left on the screen.
fn key_light() -> vec3<f32> {
    let back = normalize(surface.eye.xyz);
    let right = normalize(cross(vec3(0.0, 1.0, 0.0), back));
    let up = cross(back, right);
    return normalize(back + 0.8 * up - 0.6 * right);
}

@fragment
fn fs_main(in: VertexOut) -> SurfaceOutput {
    // The screen derivatives first, in uniform control flow.
    let dpx = dpdx(in.position);
    let dpy = dpdy(in.position);
    let duvx = dpdx(in.uv);
    let duvy = dpdy(in.uv);
    let f = Fragment(in.position, normalize(in.normal), in.guide_diag, in.guide_off, dpx, dpy,
                     in.uv, duvx, duvy);
    var method = surface.method;
    var three_sigma = surface.three_sigma;
    if u32(in.clip.x) < surface.versus_split {
        method = surface.versus;
        three_sigma = surface.versus_three_sigma;
    }
    near_sample = false;
    let value = method_value(method, f, u32(in.clip.x) < surface.split);
    var n = output_value(value.sum, surface.output, value.contrast);
    if surface.output == OUTPUT_DISTORTION {
        n = value.distortion;
    }
    let t = display_output(n, surface.output, three_sigma);
    // A key light above and to the left of the camera plus a little light from the eye, so the
    // shape reads by its shading as well as its outline; two-sided (the normal turned to the
    // eye). Magenta where the visit cap cut the sum.
    let to_eye = normalize(surface.eye.xyz - in.position);
    let facing = f.normal * select(-1.0, 1.0, dot(f.normal, to_eye) >= 0.0);
    let light = 0.22 + 0.6 * max(dot(facing, key_light()), 0.0) + 0.25 * dot(facing, to_eye);
    var colour = srgb_to_linear(colormap(t, surface.colormap)) * light;
    let cap = select(surface.max_visits, MAX_SOLID_VISITS, method == METHOD_SOLID);
    if value.visits >= cap {
        colour = vec3(1.0, 0.0, 1.0);
    }
    if near_sample {
        colour = mix(colour, vec3(1.0, 0.25, 0.1), 0.85);
    }
    var out: SurfaceOutput;
    out.raw = n;
    out.colour = vec4<f32>(linear_to_srgb(colour), 1.0);
    return out;
}
