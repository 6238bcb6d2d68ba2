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
    // The bump's bump / σ (noise/bump.rs), and the versus half's with its own σ; 0: flat.
    slope: f32,
    versus_slope: f32,
    // The light in the view's frame (x right, y up the screen, z toward the viewer).
    light: vec4<f32>,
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
// Whether the sums carry the gradient of the noise's real part (a bump, or the shading shown):
// each contribution then leaves its term's in term_gradient, summed into noise_gradient (object
// space, tangent to the surface; SurfaceNoise::gradient).
var<private> want_gradient: bool;
// Whether the pass's pipeline draws a bump or the shading (src/gpu/surface_pass.rs): fixed in
// the pipeline, so that the unlit one carries none of the gradient's code (a software renderer
// runs both sides of a branch it cannot prove uniform).
override SURFACE_LIT: bool = false;
var<private> term_gradient: vec3<f32>;
var<private> noise_gradient: vec3<f32>;

// The noise by `method` at a fragment (SurfaceNoise::value).
// With want_gradient, also its gradient in noise_gradient (SurfaceNoise::gradient).
fn method_value(method: u32, f: Fragment, unfiltered: bool) -> MethodValue {
    frame_n = f.normal;
    active_method = method;
    noise_gradient = vec3(0.0);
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
    if want_gradient && c.z != 0.0 {
        noise_gradient += term_gradient;
    }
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

// The view-frame light in object space for a camera at `eye` looking at the origin: l = lx
// right + ly up + lz back, unit (bump::view_light_to_world).
fn view_light_to_world(eye: vec3<f32>, light: vec3<f32>) -> vec3<f32> {
    let back = normalize(eye);
    let right = normalize(cross(vec3(0.0, 1.0, 0.0), back));
    let up = cross(back, right);
    return normalize(light.x * right + light.y * up + light.z * back);
}

// Lambert's term of N' = normalize(N - slope ∇n), N the signed unit normal, the light unit and in
// object space (bump::surface_shading).
fn surface_shading(normal: vec3<f32>, gradient: vec3<f32>, slope: f32, light: vec3<f32>) -> f32 {
    let tilted = normal - slope * gradient;
    let length = sqrt(dot(tilted, tilted));
    if length > 0.0 {
        return max(dot(tilted, light) / length, 0.0);
    }
    return 0.0;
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
    var slope = surface.slope;
    if u32(in.clip.x) < surface.versus_split {
        method = surface.versus;
        three_sigma = surface.versus_three_sigma;
        slope = surface.versus_slope;
    }
    near_sample = false;
    // Bump 0 and another output: a pipeline without the gradient's code (SURFACE_LIT).
    want_gradient = SURFACE_LIT;
    let value = method_value(method, f, u32(in.clip.x) < surface.split);
    var n = output_value(value.sum, surface.output, value.contrast);
    if surface.output == OUTPUT_DISTORTION {
        n = value.distortion;
    }
    // Lambert's term of the bumped, signed normal (not turned to the eye: a back face gets the
    // ambient light only), the colour-mapped output its albedo; the shading output shows the
    // term itself in grey. Magenta where the visit cap cut the sum.
    let light = view_light_to_world(surface.eye.xyz, surface.light.xyz);
    let lambert = surface_shading(f.normal, noise_gradient, slope, light);
    var colour: vec3<f32>;
    if surface.output == OUTPUT_SHADING {
        n = lambert;
        colour = srgb_to_linear(vec3(lambert));
    } else {
        let t = display_output(n, surface.output, three_sigma);
        colour = srgb_to_linear(colormap(t, surface.colormap)) * (AMBIENT + (1.0 - AMBIENT) * lambert);
    }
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
