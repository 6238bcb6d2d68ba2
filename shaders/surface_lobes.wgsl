// A table of several lobes on a surface (src/noise/surface/lobes.rs, the same names; its doc
// derives the gain and the variance): the setup-free noise with each sample drawing its lobe,
// in the round cylinder that holds every lobe's support, and the plane's lobes through the
// texture coordinates. Only the pipelines made for a table (SURFACE_LOBES) run it; a table of
// one lobe draws with the one-lobe functions, untouched.

override SURFACE_LOBES: bool = false;

// src/noise/lobes.rs MAX_LOBES.
const SURFACE_MAX_LOBES: u32 = 16u;

// active_method while the setup-free lobes query the grid (surface.wgsl's callbacks).
const METHOD_SETUP_FREE_LOBES: u32 = 3u;

// src/gpu/surface_pass.rs SurfaceLobeUniform: a lobe's kernel, its gain c_i, its share of the
// variance (for the contrast) and its alias column.
struct SurfaceLobe {
    shape: KernelShape,
    gain: f32,
    variance_share: f32,
    keep: f32,
    alias_lobe: u32,
}

// src/gpu/surface_pass.rs SurfaceLobeTableUniform (SurfaceLobes).
struct SurfaceLobeTable {
    count: u32,
    slab: f32,
    circle: f32,
    exp_neg_mean: f32,
    lobes: array<SurfaceLobe, SURFACE_MAX_LOBES>,
}

@group(0) @binding(1) var<uniform> surface_lobes: SurfaceLobeTable;

// Each lobe's kernel filtered at this fragment (filter_lobes).
var<private> lobe_kernels: array<FilteredKernel, SURFACE_MAX_LOBES>;

// Whether this pipeline draws a table of lobes.
fn draws_lobes() -> bool {
    return SURFACE_LOBES && surface_lobes.count > 1u;
}

// Fills lobe_kernels for `footprint` (unfiltered: every kernel unfiltered) and returns the
// mixture's contrast √(Σ share_i c_i² / Σ share_i) (PlaneLobes::filter, the same order).
fn filter_lobes(footprint: vec3<f32>, unfiltered: bool) -> f32 {
    var kept = 0.0;
    var total = 0.0;
    for (var i = 0u; i < surface_lobes.count; i++) {
        var k = surface_lobes.lobes[i].shape;
        if unfiltered {
            k.filtering = FILTERING_NONE;
        }
        lobe_kernels[i] = filter_kernel(k, footprint);
        let c = lobe_kernels[i].contrast;
        let share = surface_lobes.lobes[i].variance_share;
        kept += share * c * c;
        total += share;
    }
    if unfiltered {
        return 1.0;
    }
    if total > 0.0 {
        return sqrt(kept / total);
    }
    return 0.0;
}

// The uniform a sample draws its lobe with, from its weight's and orientation's bits
// (sample_lobe_uniform).
fn sample_lobe_uniform(weight: f32, orientation: f32) -> f32 {
    let h = fmix32(bitcast<u32>(weight) ^ fmix32(bitcast<u32>(orientation) ^ 0x3c6ef372u));
    return f32(h >> 8u) * (1.0 / 16777216.0);
}

// The lobe for a uniform u in [0, 1) (AliasTable::pick).
fn pick_surface_lobe(u: f32) -> u32 {
    let t = u * f32(surface_lobes.count);
    let column = min(u32(t), surface_lobes.count - 1u);
    if t - f32(column) < surface_lobes.lobes[column].keep {
        return column;
    }
    return surface_lobes.lobes[column].alias_lobe;
}

fn setup_free_lobes_margin() -> f32 {
    return 1e-3 * surface_lobes.circle;
}

// The sample's lobe's contribution at p, and whether it lies in that lobe's slab and support
// (LobeCylinder::contribution): (re, im, 1) or (0, 0, 0); with want_gradient its gradient in
// term_gradient where it counts.
fn setup_free_lobes_contribution(s: GridSample, p: vec3<f32>) -> vec3<f32> {
    let i = pick_surface_lobe(sample_lobe_uniform(s.weight, s.orientation));
    let g = tangent_kernel(surface_lobes.lobes[i].shape, lobe_kernels[i], s.position - p, frame_n,
                           frame_t, frame_b, s.orientation);
    let w = surface_lobes.lobes[i].gain * s.weight * g.z;
    term_gradient = w * tangent_slope;
    return vec3(w * g.xy, g.w);
}

// Whether a cell (centre, half its side) can hold a sample of the cylinder
// (LobeCylinder::cell_in_reach).
fn setup_free_lobes_cell_in_reach(centre: vec3<f32>, half: f32, p: vec3<f32>) -> bool {
    let x = centre - p;
    let d = dot(x, frame_n);
    let n = abs(frame_n);
    if abs(d) > surface_lobes.slab + half * (n.x + n.y + n.z) + setup_free_lobes_margin() {
        return false;
    }
    let q = x - d * frame_n;
    let reach = surface_lobes.circle + half * 1.7320508 + setup_free_lobes_margin();
    return dot(q, q) <= reach * reach;
}

// Whether a sample can lie in some lobe's slab and support, from its position alone.
fn setup_free_lobes_sample_in_reach(position: vec3<f32>, p: vec3<f32>) -> bool {
    if !SUPPORT_PRETEST {
        return true;
    }
    let x = position - p;
    let d = dot(x, frame_n);
    if abs(d) >= surface_lobes.slab {
        return false;
    }
    let q = x - d * frame_n;
    return dot(q, q) < surface_lobes.circle * surface_lobes.circle;
}

// The half-extents of the cylinder's bounding box (LobeCylinder::extent).
fn setup_free_lobes_extent() -> vec3<f32> {
    let n = frame_n;
    return surface_lobes.slab * abs(n) + surface_lobes.circle * sqrt(max(vec3(1.0) - n * n, vec3(0.0)))
        + vec3(setup_free_lobes_margin());
}

// The x interval where the row's centre line comes within the row's half-diagonal of the
// cylinder (LobeCylinder::row_span, the same arithmetic); (1, 0) where it does not.
fn setup_free_lobes_row_span(yz: vec2<f32>, p: vec3<f32>) -> vec2<f32> {
    let spread = grid.cell_size * 0.70710677 + setup_free_lobes_margin();
    let n = frame_n;
    let dy = yz.x - p.y;
    let dz = yz.y - p.z;
    let h = surface_lobes.slab + spread;
    let offset = n.y * dy + n.z * dz;
    let slab = slab_span(n.x, offset, h);
    if slab.x > slab.y {
        return vec2(1.0, 0.0);
    }
    let lo = slab.x;
    let hi = slab.y;
    let big = surface_lobes.circle + spread;
    let alpha = 1.0 - n.x * n.x;
    let beta = -n.x * offset;
    let gamma = dy * dy + dz * dz - offset * offset - big * big;
    let span = quadratic_span(alpha, beta, gamma, lo, hi);
    return p.x + span;
}

// The setup-free noise with several lobes at a fragment (SurfaceNoise::setup_free_lobes_value).
fn setup_free_lobes_value(f: Fragment, unfiltered: bool) -> MethodValue {
    active_method = METHOD_SETUP_FREE_LOBES;
    frame_t = fragment_axis(frame_n, f.guide_diag, f.guide_off);
    frame_b = cross(frame_n, frame_t);
    let footprint = tangent_footprint(f.dpx, f.dpy, frame_t, frame_b, surface.shape.filter_width);
    let contrast = filter_lobes(footprint, unfiltered);
    noise_sum = vec2(0.0);
    var visits: u32;
    if ROW_LOOKUP {
        visits = grid_query_rows(f.position, setup_free_lobes_extent(), surface.max_visits);
    } else {
        let l = surface_lobes;
        let reach = sqrt(l.slab * l.slab + l.circle * l.circle);
        if USE_GRID {
            visits = grid_query(f.position, reach, surface.max_visits);
        } else {
            visits = brute_query(f.position, reach, surface.max_visits);
        }
    }
    return MethodValue(noise_sum, visits, contrast, 1.0);
}

// One cell's impulses with the table's lobes, filtered as lobe_kernels (the plane's
// cell_contribution_lobes, PlaneNoise::cell_contribution_lobes): (re, im, 0, 0), or with
// `gradient` (re, im, ∂re/∂x) in the plane's x, each lobe's from its own frame
// (PlaneNoise::plane_noise_lobes_gradient).
fn uv_lobes_cell(seed: u32, px: f32, py: f32, gradient: bool) -> vec4<f32> {
    var state = seed;
    let count = lcg_next_poisson(&state, surface_lobes.exp_neg_mean);
    let cell = surface_lobes.circle;
    var sum = vec4(0.0);
    for (var j = 0u; j < count; j++) {
        let impulse = next_impulse(&state);
        let i = pick_surface_lobe(lcg_next_uniform(&state));
        if lobe_kernels[i].amplitude == 0.0 {
            continue;
        }
        let k = surface_lobes.lobes[i].shape;
        let y = to_kernel_frame(k, vec2((px - impulse.x) * cell, (py - impulse.y) * cell));
        let d2 = y.x * y.x + y.y * y.y;
        if d2 >= k.radius * k.radius {
            continue;
        }
        if gradient {
            let g = impulse.z * kernel_gradient(k, lobe_kernels[i], y, d2, impulse.w);
            sum += vec4(g.xy, to_kernel_frame(k, g.zw));
        } else {
            sum += vec4(impulse.z * kernel_value(k, lobe_kernels[i], y, d2, impulse.w), 0.0, 0.0);
        }
    }
    return sum;
}

// The texture-coordinate noise with several lobes (SurfaceNoise::uv_lobes_value): the plane's
// lobes on cells of R in the plane's own frame, at uv_scale × uv; with want_gradient its
// gradient on the surface in noise_gradient (SurfaceNoise::uv_lobes_gradient).
fn uv_lobes_value(f: Fragment, unfiltered: bool) -> MethodValue {
    let scale = surface.uv_scale;
    let x = vec2(scale * f.uv.x, scale * f.uv.y);
    let tx = vec2(scale * f.duvx.x, scale * f.duvx.y);
    let ty = vec2(scale * f.duvy.x, scale * f.duvy.y);
    let footprint = jacobian_footprint(vec4(tx.x, ty.x, tx.y, ty.y), surface.shape.filter_width);
    let contrast = filter_lobes(footprint, unfiltered);
    let at = vec2(x.x / surface_lobes.circle, x.y / surface_lobes.circle);
    let base = floor(at);
    let c = vec2<i32>(base);
    let frac = at - base;
    var sum = vec4(0.0);
    for (var dj = -1; dj <= 1; dj++) {
        for (var di = -1; di <= 1; di++) {
            let seed = cell_seed(c.x + di, c.y + dj, surface.seed);
            sum += uv_lobes_cell(seed, frac.x - f32(di), frac.y - f32(dj), want_gradient);
        }
    }
    if want_gradient {
        noise_gradient = texture_gradient(tx, ty, f.dpx, f.dpy, sum.zw);
    }
    let t = fragment_axis(frame_n, f.guide_diag, f.guide_off);
    let b = cross(frame_n, t);
    let stretch = texture_stretch(surface.shape, tx, ty, tangent_jacobian(f.dpx, f.dpy, t, b));
    return MethodValue(sum.xy, 0u, contrast, stretch);
}
