// The setup-free surface noise (the paper's section 3; src/noise/surface/setup_free.rs, the same
// names): each fragment at object-space p with normal n visits the Poisson-disk samples near p
// through the grid, projects them onto the tangent plane of (p, n) and filters them with the
// kernels of section 2 in its tangent frame.

const FALLOFF_LINEAR: u32 = 1u;

// false: visit every sample instead of the grid's neighbours (the benchmark's baseline).
override USE_GRID: bool = true;

// false: visit every sample within the reach, reading its attributes (the benchmark's "before").
override SUPPORT_PRETEST: bool = true;

// false: the cell walk (grid_query, Lookup::Cells) instead of the row walk (grid_query_rows,
// Lookup::Rows), for the benchmarks' "before".
override ROW_LOOKUP: bool = true;

// The fragment's frame, its support's axes (along ω0 and across) and filtered kernel, for the
// grid query's callbacks.
var<private> frame_t: vec3<f32>;
var<private> frame_b: vec3<f32>;
var<private> frame_along: vec3<f32>;
var<private> frame_across: vec3<f32>;
var<private> frame_kernel: FilteredKernel;
// tangent_kernel's ∇ Re g in object space, with want_gradient (surface.wgsl).
var<private> tangent_slope: vec3<f32>;

fn falloff_weight(d: f32, falloff: u32, pi_a2: f32, radius: f32, is_smooth: bool) -> f32 {
    if falloff == FALLOFF_LINEAR {
        return 1.0 - abs(d) / radius;
    }
    return exp(-pi_a2 * d * d) * truncation_window(d * d, radius, is_smooth);
}

// The kernel k (filtered as fk) of a sample at offset x = x_k - p, with frame (n, t, b):
// (g, falloff, 1), g its value at p - x_k on the tangent plane in the kernel's frame, or 0
// outside the slab and the support (tangent_kernel; both lobe paths share it). With
// want_gradient it leaves ∇ Re g in object space in tangent_slope: the frame held fixed, moving
// p by δ on the plane moves q by -δ, so ∂y/∂δ = A [t b]ᵀ and ∇ Re g = t gx + b gy with
// (gx, gy) = A ∇_y Re g (TangentSum for SumGradient).
fn tangent_kernel(k: KernelShape, fk: FilteredKernel, x: vec3<f32>, n: vec3<f32>, t: vec3<f32>,
                  b: vec3<f32>, orientation: f32) -> vec4<f32> {
    let d = dot(x, n);
    if abs(d) >= k.radius {
        return vec4(0.0);
    }
    let q = x - d * n;
    // The kernel is evaluated at p - x_k, in tangent-plane coordinates, in its own frame.
    let y = to_kernel_frame(k, vec2(-dot(q, t), -dot(q, b)));
    let d2 = dot(y, y);
    if d2 >= k.radius * k.radius {
        return vec4(0.0);
    }
    let is_smooth = k.truncation == TRUNCATION_SMOOTH;
    let falloff = falloff_weight(d, surface.falloff, k.pi_a2, k.radius, is_smooth);
    if want_gradient {
        let g = kernel_gradient(k, fk, y, d2, orientation);
        let plane = to_kernel_frame(k, g.zw);
        tangent_slope = t * plane.x + b * plane.y;
        return vec4(g.xy, falloff, 1.0);
    }
    return vec4(kernel_value(k, fk, y, d2, orientation), falloff, 1.0);
}

// One sample's contribution at p (SurfaceNoise::sample_contribution), and whether it lies in
// the support (only those count toward the cap): (re, im, 1) or (0, 0, 0); with want_gradient
// its gradient in term_gradient where it counts.
fn sample_contribution(s: GridSample, p: vec3<f32>, n: vec3<f32>, t: vec3<f32>, b: vec3<f32>,
                       fk: FilteredKernel) -> vec3<f32> {
    let g = tangent_kernel(surface.shape, fk, s.position - p, n, t, b, s.orientation);
    let w = s.weight * g.z;
    term_gradient = w * tangent_slope;
    return vec3(w * g.xy, g.w);
}

// Whether a grid cell (centre, half its side) can hold a sample inside the slab |d| < r and the
// support's circumscribed circle (SurfaceNoise::setup_free_cell_in_reach): the box's extent
// along n is half (|nx| + |ny| + |nz|), its bounding sphere's radius half √3; a margin keeps it
// conservative under rounding.
fn setup_free_cell_in_reach(centre: vec3<f32>, half: f32, p: vec3<f32>) -> bool {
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
fn setup_free_sample_in_reach(position: vec3<f32>, p: vec3<f32>) -> bool {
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

// The half-extents of the region's bounding box (SlabSupport::extent).
fn setup_free_extent() -> vec3<f32> {
    let k = surface.shape;
    let r = k.radius;
    let wide = k.radius * k.aspect;
    let u = r * frame_along;
    let v = wide * frame_across;
    return r * abs(frame_n) + sqrt(u * u + v * v) + 1e-3 * r;
}

// The interval of s where |nx s + offset| ≤ h: a row's span of a slab of half-width h
// (slab_span); unbounded (±3e38) where the row runs along the slab inside it, (1, 0) outside.
fn slab_span(nx: f32, offset: f32, h: f32) -> vec2<f32> {
    if abs(nx) > 1e-6 {
        let a = (-h - offset) / nx;
        let b = (h - offset) / nx;
        return vec2(min(a, b), max(a, b));
    }
    if abs(offset) > h {
        return vec2(1.0, 0.0);
    }
    return vec2(-3.0e38, 3.0e38);
}

// The interval of s where α s² + 2β s + γ ≤ 0, cut to [lo, hi] (quadratic_span); (1, 0) where
// empty.
fn quadratic_span(alpha: f32, beta: f32, gamma: f32, lo_in: f32, hi_in: f32) -> vec2<f32> {
    var lo = lo_in;
    var hi = hi_in;
    if alpha > 1e-12 {
        let disc = beta * beta - alpha * gamma;
        if disc < 0.0 {
            return vec2(1.0, 0.0);
        }
        let root = sqrt(disc);
        lo = max(lo, (-beta - root) / alpha);
        hi = min(hi, (-beta + root) / alpha);
    } else if gamma > 0.0 {
        return vec2(1.0, 0.0);
    }
    return vec2(lo, hi);
}

// The x interval where the row's centre line (·, yz) comes within the row's half-diagonal of
// the slab and support (SlabSupport::row_span, the same arithmetic); (1, 0) where it does not.
fn setup_free_row_span(yz: vec2<f32>, p: vec3<f32>) -> vec2<f32> {
    let k = surface.shape;
    let spread = grid.cell_size * 0.70710677 + 1e-3 * k.radius;
    let n = frame_n;
    let dy = yz.x - p.y;
    let dz = yz.y - p.z;
    let h = k.radius + spread;
    let offset = n.y * dy + n.z * dz;
    let slab = slab_span(n.x, offset, h);
    if slab.x > slab.y {
        return vec2(1.0, 0.0);
    }
    let lo = slab.x;
    let hi = slab.y;
    let big_a = k.radius + spread;
    let big_b = k.radius * k.aspect + spread;
    let ia = 1.0 / (big_a * big_a);
    let ib = 1.0 / (big_b * big_b);
    let au = frame_along.x;
    let bu = frame_along.y * dy + frame_along.z * dz;
    let av = frame_across.x;
    let bv = frame_across.y * dy + frame_across.z * dz;
    let alpha = au * au * ia + av * av * ib;
    let beta = au * bu * ia + av * bv * ib;
    let gamma = bu * bu * ia + bv * bv * ib - 1.0;
    let span = quadratic_span(alpha, beta, gamma, lo, hi);
    return p.x + span;
}

// The kernel filtered at this fragment (SurfaceNoise::filtered_kernel).
fn setup_free_kernel(dpx: vec3<f32>, dpy: vec3<f32>, unfiltered: bool) -> FilteredKernel {
    var k = surface.shape;
    if unfiltered {
        k.filtering = FILTERING_NONE;
    }
    return filter_kernel(k, tangent_footprint(dpx, dpy, frame_t, frame_b, k.filter_width));
}

// The setup-free noise at a fragment (SurfaceNoise::setup_free_value).
fn setup_free_value(f: Fragment, unfiltered: bool) -> MethodValue {
    frame_t = fragment_axis(frame_n, f.guide_diag, f.guide_off);
    frame_b = cross(frame_n, frame_t);
    let c = surface.shape.cos_omega0;
    let s = surface.shape.sin_omega0;
    frame_along = c * frame_t + s * frame_b;
    frame_across = c * frame_b - s * frame_t;
    frame_kernel = setup_free_kernel(f.dpx, f.dpy, unfiltered);
    noise_sum = vec2(0.0);
    var visits: u32;
    if ROW_LOOKUP {
        visits = grid_query_rows(f.position, setup_free_extent(), surface.max_visits);
    } else if USE_GRID {
        visits = grid_query(f.position, surface.reach, surface.max_visits);
    } else {
        visits = brute_query(f.position, surface.reach, surface.max_visits);
    }
    return MethodValue(noise_sum, visits, frame_kernel.contrast, 1.0);
}
