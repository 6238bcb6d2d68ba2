// Solid noise for comparison (Lagae & Drettakis 2011; src/noise/surface/solid.rs, the same names):
// 3D Gabor noise at the fragment's point from the same samples and weights, g(x) =
// K exp(-π a² |A x|²) cos(2π F0 ω·x), filtered by the pixel's 3D footprint S = s² J Jᵀ
// (C' = C + S, as in 2D).

// A symmetric 3 × 3 matrix: (xx, yy, zz) and (xy, xz, yz) (Sym3).
struct Sym3 {
    diag: vec3<f32>,
    off: vec3<f32>,
}

struct Sym3Inverse {
    det: f32,
    inverse: Sym3,
}

// The solid kernel filtered by one footprint (SolidKernel); frequency_map by rows.
struct SolidKernel {
    envelope: Sym3,
    map_x: vec3<f32>,
    map_y: vec3<f32>,
    map_z: vec3<f32>,
    damping: Sym3,
    amplitude: f32,
    frequency: vec3<f32>,
    magnitude: f32,
    f0: f32,
    contrast: f32,
}

// src/noise/surface/solid.rs MAX_SOLID_VISITS: the most samples a fragment visits.
const MAX_SOLID_VISITS: u32 = 16384u;

// src/noise/surface/solid.rs solid_cosine_second_moment().
const SOLID_COSINE_SECOND_MOMENT: f32 = 0.10482448;

// The fragment's solid kernel, for the grid query's callbacks.
var<private> frame_solid: SolidKernel;

fn sym3_scalar(s: f32) -> Sym3 {
    return Sym3(vec3(s), vec3(0.0));
}

fn sym3_times(m: Sym3, v: vec3<f32>) -> vec3<f32> {
    return vec3(m.diag.x * v.x + m.off.x * v.y + m.off.y * v.z,
                m.off.x * v.x + m.diag.y * v.y + m.off.z * v.z,
                m.off.y * v.x + m.off.z * v.y + m.diag.z * v.z);
}

fn sym3_quad(m: Sym3, v: vec3<f32>) -> f32 {
    return dot(v, sym3_times(m, v));
}

fn sym3_trace(m: Sym3) -> f32 {
    return m.diag.x + m.diag.y + m.diag.z;
}

// The determinant and inverse by cofactors (Sym3::det_inverse).
fn sym3_det_inverse(m: Sym3) -> Sym3Inverse {
    let c_xx = m.diag.y * m.diag.z - m.off.z * m.off.z;
    let c_xy = m.off.y * m.off.z - m.off.x * m.diag.z;
    let c_xz = m.off.x * m.off.z - m.off.y * m.diag.y;
    let det = m.diag.x * c_xx + m.off.x * c_xy + m.off.y * c_xz;
    let diag = vec3(c_xx / det, (m.diag.x * m.diag.z - m.off.y * m.off.y) / det,
                    (m.diag.x * m.diag.y - m.off.x * m.off.x) / det);
    let off = vec3(c_xy / det, c_xz / det, (m.off.x * m.off.y - m.diag.x * m.off.z) / det);
    return Sym3Inverse(det, Sym3(diag, off));
}

// μ' = M μ and K' = amplitude exp(-μᵀ D μ) (SolidKernel::oriented): (μ', K').
fn solid_oriented(k: SolidKernel, mu: vec3<f32>) -> vec4<f32> {
    let filtered = vec3(dot(k.map_x, mu), dot(k.map_y, mu), dot(k.map_z, mu));
    return vec4(filtered, k.amplitude * exp(-sym3_quad(k.damping, mu)));
}

// The envelope's covariance C (SurfaceNoise::solid_covariance).
fn solid_covariance(k: KernelShape) -> Sym3 {
    let c = 0.5 / k.pi_a2;
    if kernel_is(k, KERNEL_ANISOTROPIC) {
        let a2 = k.aspect * k.aspect;
        let s = c * a2;
        let t = c * (1.0 - a2);
        let v = surface.direction.xyz;
        return Sym3(vec3(s + t * v.x * v.x, s + t * v.y * v.y, s + t * v.z * v.z),
                    vec3(t * v.x * v.y, t * v.x * v.z, t * v.y * v.z));
    }
    return sym3_scalar(c);
}

// ∫g² up to a constant factor: K² √|C| (1 + exp(-4π² μᵀ C μ)).
fn solid_energy_factor(k: f32, mu: vec3<f32>, c: Sym3, det: f32) -> f32 {
    return k * k * sqrt(det) * (1.0 + exp(-4.0 * PI * PI * sym3_quad(c, mu)));
}

// σ'/σ, averaged over 13 directions for the isotropic kernel (SurfaceNoise::solid_contrast).
fn solid_contrast(shape: KernelShape, kernel: SolidKernel, filtered: Sym3, own: Sym3,
                  det_filtered: f32, det_own: f32) -> f32 {
    var directions = array<vec3<f32>, 13>(
        vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0), vec3(0.0, 0.0, 1.0),
        vec3(0.70710677, 0.70710677, 0.0), vec3(0.70710677, -0.70710677, 0.0),
        vec3(0.70710677, 0.0, 0.70710677), vec3(0.70710677, 0.0, -0.70710677),
        vec3(0.0, 0.70710677, 0.70710677), vec3(0.0, 0.70710677, -0.70710677),
        vec3(0.57735026, 0.57735026, 0.57735026), vec3(0.57735026, 0.57735026, -0.57735026),
        vec3(0.57735026, -0.57735026, 0.57735026), vec3(-0.57735026, 0.57735026, 0.57735026));
    var count = 1u;
    if kernel_is(shape, KERNEL_ISOTROPIC) {
        count = 13u;
    }
    var sum_filtered = 0.0;
    var sum_own = 0.0;
    for (var i = 0u; i < count; i++) {
        var w = surface.direction.xyz;
        if kernel_is(shape, KERNEL_ISOTROPIC) {
            w = directions[i];
        }
        let mu = shape.f0 * w;
        let o = solid_oriented(kernel, mu);
        sum_filtered += solid_energy_factor(o.w, o.xyz, filtered, det_filtered);
        sum_own += solid_energy_factor(shape.magnitude, mu, own, det_own);
    }
    return sqrt(sum_filtered / sum_own);
}

// The solid kernel filtered by the footprint of dp/dx, dp/dy (SurfaceNoise::solid_kernel).
fn solid_kernel(dpx: vec3<f32>, dpy: vec3<f32>, unfiltered: bool) -> SolidKernel {
    let k = surface.shape;
    var out: SolidKernel;
    var filtering = k.filtering;
    if unfiltered {
        filtering = FILTERING_NONE;
    }
    let s2 = k.filter_width * k.filter_width;
    var s = sym3_scalar(0.0);
    if filtering == FILTERING_ISOTROPIC {
        let gxx = dot(dpx, dpx);
        let gxy = dot(dpx, dpy);
        let gyy = dot(dpy, dpy);
        let half_diff = 0.5 * (gxx - gyy);
        let largest = 0.5 * (gxx + gyy) + sqrt(half_diff * half_diff + gxy * gxy);
        s = sym3_scalar(s2 * largest);
    } else if filtering != FILTERING_NONE {
        s = Sym3(s2 * vec3(dpx.x * dpx.x + dpy.x * dpy.x, dpx.y * dpx.y + dpy.y * dpy.y,
                           dpx.z * dpx.z + dpy.z * dpy.z),
                 s2 * vec3(dpx.x * dpx.y + dpy.x * dpy.y, dpx.x * dpx.z + dpy.x * dpy.z,
                           dpx.y * dpx.z + dpy.y * dpy.z));
    }
    let r2 = k.radius * k.radius;
    let own = solid_covariance(k);
    var own_spread = sym3_trace(own);
    if kernel_is(k, KERNEL_COSINE) {
        own_spread = 3.0 * SOLID_COSINE_SECOND_MOMENT * r2;
    }
    // Not finite (NaN fails every comparison, inf the bound) or huge: fully faded.
    if !(sym3_trace(s) <= FADED_FOOTPRINT * own_spread) {
        return out;
    }
    if kernel_is(k, KERNEL_COSINE) {
        let m = 1.0 / SOLID_COSINE_SECOND_MOMENT;
        let e = Sym3(vec3(r2) + m * s.diag, m * s.off);
        let di = sym3_det_inverse(e);
        let scale = r2 * k.radius / sqrt(di.det);
        out.envelope = di.inverse;
        out.amplitude = k.magnitude * scale;
        out.magnitude = k.magnitude * scale;
        out.contrast = sqrt(scale);
        return out;
    }
    let filtered = Sym3(own.diag + s.diag, own.off + s.off);
    let fi = sym3_det_inverse(filtered);
    let oi = sym3_det_inverse(own);
    // M = C'⁻¹ C, by rows (Sym3::product).
    let c0 = sym3_times(fi.inverse, vec3(own.diag.x, own.off.x, own.off.y));
    let c1 = sym3_times(fi.inverse, vec3(own.off.x, own.diag.y, own.off.z));
    let c2 = sym3_times(fi.inverse, vec3(own.off.y, own.off.z, own.diag.z));
    out.map_x = vec3(c0.x, c1.x, c2.x);
    out.map_y = vec3(c0.y, c1.y, c2.y);
    out.map_z = vec3(c0.z, c1.z, c2.z);
    // C C'⁻¹ C = C M (Sym3::product_sym), then D = 2π² (C - C C'⁻¹ C).
    let m0 = sym3_times(own, vec3(out.map_x.x, out.map_y.x, out.map_z.x));
    let m1 = sym3_times(own, vec3(out.map_x.y, out.map_y.y, out.map_z.y));
    let m2 = sym3_times(own, vec3(out.map_x.z, out.map_y.z, out.map_z.z));
    let two_pi2 = 2.0 * PI * PI;
    out.damping = Sym3(two_pi2 * (own.diag - vec3(m0.x, m1.y, m2.z)),
                       two_pi2 * (own.off - vec3(m1.x, m2.x, m2.y)));
    out.envelope = Sym3(0.5 * fi.inverse.diag, 0.5 * fi.inverse.off);
    out.amplitude = k.magnitude * sqrt(oi.det / fi.det);
    out.f0 = k.f0;
    let o = solid_oriented(out, k.f0 * surface.direction.xyz);
    out.frequency = o.xyz;
    out.magnitude = o.w;
    out.contrast = solid_contrast(k, out, filtered, own, fi.det, oi.det);
    return out;
}

// |A x|² (SurfaceNoise::solid_frame_distance2).
fn solid_frame_distance2(x: vec3<f32>) -> f32 {
    let k = surface.shape;
    let x2 = dot(x, x);
    if !kernel_is(k, KERNEL_ANISOTROPIC) {
        return x2;
    }
    let along = dot(x, surface.direction.xyz);
    let across2 = max(x2 - along * along, 0.0);
    return along * along + across2 / (k.aspect * k.aspect);
}

// A sample's direction for the isotropic kernel, uniform on the sphere (sample_direction).
fn sample_direction(s: GridSample) -> vec3<f32> {
    let h = fmix32(bitcast<u32>(s.orientation) ^ fmix32(bitcast<u32>(s.weight)));
    let z = f32(h >> 8u) * (2.0 / 16777216.0) - 1.0;
    let ring = sqrt(max(1.0 - z * z, 0.0));
    return vec3(ring * cos(s.orientation), ring * sin(s.orientation), z);
}

// The ellipsoid's (or ball's) bounding box (SolidSupport::extent).
fn solid_extent() -> vec3<f32> {
    let k = surface.shape;
    let r = k.radius;
    let wide = k.radius * k.aspect;
    let d = surface.direction.xyz;
    let along = d * d;
    return sqrt(max(r * r * along + wide * wide * (1.0 - along), vec3(0.0))) + 1e-3 * r;
}

// The x interval where the row's centre line comes within its half-diagonal of the support
// (SolidSupport::row_span); (1, 0) where it does not.
fn solid_row_span(yz: vec2<f32>, p: vec3<f32>) -> vec2<f32> {
    let k = surface.shape;
    let spread = grid.cell_size * 0.70710677 + 1e-3 * k.radius;
    let dy = yz.x - p.y;
    let dz = yz.y - p.z;
    let d = surface.direction.xyz;
    let big_p = k.radius + spread;
    let big_q = k.radius * k.aspect + spread;
    let ip = 1.0 / (big_p * big_p);
    let iq = 1.0 / (big_q * big_q);
    let a = d.x;
    let b = d.y * dy + d.z * dz;
    let e = dy * dy + dz * dz;
    let alpha = a * a * ip + (1.0 - a * a) * iq;
    let beta = a * b * ip - a * b * iq;
    let gamma = b * b * ip + (e - b * b) * iq - 1.0;
    let span = quadratic_span(alpha, beta, gamma, -3.0e38, 3.0e38);
    return p.x + span;
}

// Whether a cell can hold a sample within the solid reach (SurfaceNoise::solid_cell_in_reach).
fn solid_cell_in_reach(centre: vec3<f32>, half: f32, p: vec3<f32>) -> bool {
    let x = centre - p;
    let reach = surface.solid_reach + half * 1.7320508 + 1e-3 * surface.shape.radius;
    return dot(x, x) <= reach * reach;
}

// Whether a sample lies in the support, from its position alone (solid_contribution's test).
fn solid_sample_in_reach(position: vec3<f32>, p: vec3<f32>) -> bool {
    let r = surface.shape.radius;
    return solid_frame_distance2(p - position) < r * r;
}

// One sample's contribution at p (SurfaceNoise::solid_contribution): (re, im, 1) or 0; with
// want_gradient the 3D gradient of its real part in term_gradient (surface.wgsl).
fn solid_contribution(s: GridSample, p: vec3<f32>, kernel: SolidKernel) -> vec3<f32> {
    let term = solid_term(s, p, kernel, want_gradient);
    term_gradient = term.gradient;
    return term.value;
}

// A sample's term: its contribution (re, im, 1) or 0, and with `gradient` the gradient in p of
// its real part (0 without).
struct SolidTerm {
    value: vec3<f32>,
    gradient: vec3<f32>,
}

// One sample's term at p (SurfaceNoise::solid_term; the gradient as solid_gradient.rs has it:
// the envelope's -2 e P x and the smooth window's slope times cos φ, less Im g 2π μ'; the
// cosine kernel's -K (π/2) (sin(π s)/s) E⁻¹ x).
fn solid_term(s: GridSample, p: vec3<f32>, kernel: SolidKernel, gradient: bool) -> SolidTerm {
    var out = SolidTerm(vec3(0.0), vec3(0.0));
    let k = surface.shape;
    let x = p - s.position;
    let d2 = solid_frame_distance2(x);
    if d2 >= k.radius * k.radius {
        return out;
    }
    let q = sym3_quad(kernel.envelope, x);
    if kernel_is(k, KERNEL_COSINE) {
        out.value = vec3(s.weight * cosine_kernel(q, kernel.magnitude), 0.0, 1.0);
        if gradient && q < 1.0 {
            let r = sqrt(q);
            var sinc = PI;
            if r > 1e-6 {
                sinc = sin(PI * r) / r;
            }
            let slope = -kernel.magnitude * 0.5 * PI * sinc;
            out.gradient = s.weight * slope * sym3_times(kernel.envelope, x);
        }
        return out;
    }
    var frequency = kernel.frequency;
    var magnitude = kernel.magnitude;
    if kernel_is(k, KERNEL_ISOTROPIC) {
        let o = solid_oriented(kernel, k.f0 * sample_direction(s));
        frequency = o.xyz;
        magnitude = o.w;
    }
    let is_smooth = k.truncation == TRUNCATION_SMOOTH;
    let gaussian = magnitude * exp(-q);
    let envelope = gaussian * truncation_window(d2, k.radius, is_smooth);
    let cycles = dot(frequency, x);
    let angle = 2.0 * PI * (cycles - round(cycles));
    let w = s.weight * envelope;
    let c = cos(angle);
    out.value = vec3(w * c, w * sin(angle), 1.0);
    if gradient {
        let r2 = k.radius * k.radius;
        var window_slope = 0.0;
        if is_smooth {
            window_slope = -gaussian * (0.5 * PI / r2) * sin(PI * d2 / r2);
        }
        let grad_envelope = -2.0 * envelope * sym3_times(kernel.envelope, x)
            + window_slope * solid_frame_distance2_gradient(x);
        out.gradient = s.weight * grad_envelope * c - out.value.y * (2.0 * PI) * frequency;
    }
    return out;
}

// ∇|A x|² (SurfaceNoise::solid_frame_distance2_gradient): 2x, or 2 (ω·x) ω + 2 (x - (ω·x) ω) /
// aspect² for the anisotropic kernel.
fn solid_frame_distance2_gradient(x: vec3<f32>) -> vec3<f32> {
    let k = surface.shape;
    if !kernel_is(k, KERNEL_ANISOTROPIC) {
        return 2.0 * x;
    }
    let d = surface.direction.xyz;
    let along = dot(x, d);
    return 2.0 * along * d + (2.0 / (k.aspect * k.aspect)) * (x - along * d);
}

// The local frequency over F0 on a surface of normal n (SurfaceNoise::solid_distortion).
fn solid_distortion(n: vec3<f32>) -> f32 {
    let k = surface.shape;
    if kernel_is(k, KERNEL_ISOTROPIC) {
        return 0.8164966;
    }
    if kernel_is(k, KERNEL_COSINE) {
        return 1.0;
    }
    let along = dot(surface.direction.xyz, n);
    return sqrt(max(1.0 - along * along, 0.0));
}

// The solid noise at a fragment (SurfaceNoise::solid_value); with want_gradient its gradient on
// the surface in noise_gradient (SurfaceNoise::solid_gradient): the sum of the samples' 3D
// gradients without its part along the normal.
fn solid_value(f: Fragment, unfiltered: bool) -> MethodValue {
    frame_solid = solid_kernel(f.dpx, f.dpy, unfiltered);
    noise_sum = vec2(0.0);
    var visits: u32;
    if ROW_LOOKUP {
        visits = grid_query_rows(f.position, solid_extent(), MAX_SOLID_VISITS);
    } else {
        visits = grid_query(f.position, surface.solid_reach, MAX_SOLID_VISITS);
    }
    noise_gradient -= dot(noise_gradient, frame_n) * frame_n;
    return MethodValue(noise_sum, visits, frame_solid.contrast, solid_distortion(frame_n));
}
