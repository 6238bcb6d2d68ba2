// Sparse Gabor convolution noise (Lagae et al. 2009; "Setup-free Procedural Surface Noise",
// section 2). Every function here has a CPU twin of the same name in src/noise/, and the GPU
// tests hold them to each other: the PRNG bit for bit, the noise to float rounding.

const PI: f32 = 3.14159265358979;
const LCG_MULTIPLIER: u32 = 3039177861u;
// src/noise/prng.rs MAX_IMPULSES_PER_CELL: bounds the work per pixel.
const MAX_IMPULSES_PER_CELL: u32 = 192u;
const KERNEL_GABOR: u32 = 0u;
const KERNEL_ISOTROPIC: u32 = 1u;
const KERNEL_COSINE: u32 = 2u;
const KERNEL_ANISOTROPIC: u32 = 3u;
const TRUNCATION_SMOOTH: u32 = 1u;
const FILTERING_NONE: u32 = 0u;
const FILTERING_ISOTROPIC: u32 = 1u;
const OUTPUT_PHASE: u32 = 1u;
const OUTPUT_INTENSITY: u32 = 2u;
const OUTPUT_PHASOR: u32 = 3u;
const OUTPUT_DISTORTION: u32 = 4u;
const OUTPUT_SHADING: u32 = 5u;
// src/noise/bump.rs AMBIENT: the light a face turned from the light still gets.
const AMBIENT: f32 = 0.25;
// The kernel every fragment of a pipeline evaluates, fixed when the pipeline is made
// (src/gpu/specialized.rs), so that no branch on the kernel is left in the impulse loops;
// ANY_KERNEL (the default): the uniform's `kernel`.
const ANY_KERNEL: u32 = 4294967295u;
override SPECIALIZED_KERNEL: u32 = ANY_KERNEL;

// Whether the kernel is `kind` (constant in a specialized pipeline).
fn kernel_is(k: KernelShape, kind: u32) -> bool {
    if SPECIALIZED_KERNEL != ANY_KERNEL {
        return SPECIALIZED_KERNEL == kind;
    }
    return k.kernel == kind;
}

// src/noise/kernel.rs FADED_FOOTPRINT and cosine_second_moment().
const FADED_FOOTPRINT: f32 = 1e6;
const COSINE_SECOND_MOMENT: f32 = 0.11640568;

// src/noise/kernel.rs KernelShape: the kernel before filtering.
struct KernelShape {
    magnitude: f32,
    pi_a2: f32,
    f0: f32,
    cos_omega0: f32,
    sin_omega0: f32,
    radius: f32,
    aspect: f32,
    filter_width: f32,
    kernel: u32,
    truncation: u32,
    filtering: u32,
    _pad: u32,
}

// src/noise/kernel.rs FilteredKernel, field for field: the kernel filtered by one footprint.
struct FilteredKernel {
    envelope: vec3<f32>,
    magnitude: f32,
    frequency_map: vec4<f32>,
    damping: vec3<f32>,
    amplitude: f32,
    frequency: vec2<f32>,
    f0: f32,
    contrast: f32,
}

// src/gpu/plane_pass.rs PlaneNoiseUniform: the plane noise and its two filtered kernels.
struct PlaneNoise {
    shape: KernelShape,
    filtered: FilteredKernel,
    unfiltered: FilteredKernel,
    exp_neg_mean: f32,
    seed: u32,
    output: u32,
    _pad: u32,
}

// The murmur3 finaliser.
fn fmix32(x: u32) -> u32 {
    var h = x;
    h ^= h >> 16u;
    h *= 0x85ebca6bu;
    h ^= h >> 13u;
    h *= 0xc2b2ae35u;
    h ^= h >> 16u;
    return h;
}

// A hash of the cell instead of the reference's Morton code, which overflows (pitfall 2).
fn cell_seed(i: i32, j: i32, seed: u32) -> u32 {
    let h = fmix32(seed ^ fmix32(bitcast<u32>(i) ^ fmix32(bitcast<u32>(j) ^ 0x9e3779b9u)));
    return select(h, 1u, h == 0u);
}

// The reference LCG: x <- x * 3039177861 (mod 2^32); uniforms from the top 24 bits.
fn lcg_next_uniform(state: ptr<function, u32>) -> f32 {
    *state = *state * LCG_MULTIPLIER;
    return f32(*state >> 8u) * (1.0 / 16777216.0);
}

// Knuth's Poisson draw given exp(-mean), capped (pitfall 5).
fn lcg_next_poisson(state: ptr<function, u32>, exp_neg_mean: f32) -> u32 {
    var count = 0u;
    var product = lcg_next_uniform(state);
    while product > exp_neg_mean && count < MAX_IMPULSES_PER_CELL {
        count += 1u;
        product *= lcg_next_uniform(state);
    }
    return count;
}

// The truncation window at d2 < r²: 1 (the hard 5 % cut) or 1/2 + 1/2 cos(π d²/r²), C1 at r.
fn truncation_window(d2: f32, radius: f32, is_smooth: bool) -> f32 {
    if d2 >= radius * radius {
        return 0.0;
    }
    if is_smooth {
        return 0.5 + 0.5 * cos(PI * d2 / (radius * radius));
    }
    return 1.0;
}

// Eq. 1 at s² = yᵀE⁻¹y: 1/2 + 1/2 cos(π s) for s < 1.
fn cosine_kernel(s2: f32, magnitude: f32) -> f32 {
    if s2 >= 1.0 {
        return 0.0;
    }
    return magnitude * (0.5 + 0.5 * cos(PI * sqrt(s2)));
}

// y = A x, A = I + k w wᵀ, w across ω0, k = 1/aspect - 1 (KernelShape::to_kernel_frame).
fn to_kernel_frame(k: KernelShape, x: vec2<f32>) -> vec2<f32> {
    let w = vec2(-k.sin_omega0, k.cos_omega0);
    let across = (1.0 / k.aspect - 1.0) * dot(w, x);
    return x + across * w;
}

// A S A for a symmetric S = (xx, xy, yy) (Sym2::stretched).
fn stretched(s: vec3<f32>, w: vec2<f32>, k: f32) -> vec3<f32> {
    let mw = vec2(s.x * w.x + s.y * w.y, s.y * w.x + s.z * w.y);
    let wmw = dot(mw, w);
    let k2 = k * k * wmw;
    return vec3(s.x + k * 2.0 * mw.x * w.x + k2 * w.x * w.x,
                s.y + k * (mw.x * w.y + w.x * mw.y) + k2 * w.x * w.y,
                s.z + k * 2.0 * mw.y * w.y + k2 * w.y * w.y);
}

// μ' = M μ and K' = amplitude exp(-μᵀ D μ) (FilteredKernel::oriented).
fn oriented(fk: FilteredKernel, m: vec2<f32>) -> vec3<f32> {
    let fm = fk.frequency_map;
    let mu = vec2(fm.x * m.x + fm.y * m.y, fm.z * m.x + fm.w * m.y);
    let d = fk.damping;
    let damping = d.x * m.x * m.x + 2.0 * d.y * m.x * m.y + d.z * m.y * m.y;
    return vec3(mu, fk.amplitude * exp(-damping));
}

fn det2(s: vec3<f32>) -> f32 {
    return s.x * s.z - s.y * s.y;
}

// ∫g² up to a constant factor: K² √|C| (1 + exp(-4π² μᵀ C μ)).
fn kernel_energy_factor(k: f32, mu: vec2<f32>, cov: vec3<f32>) -> f32 {
    let q = cov.x * mu.x * mu.x + 2.0 * cov.y * mu.x * mu.y + cov.z * mu.y * mu.y;
    return k * k * sqrt(det2(cov)) * (1.0 + exp(-4.0 * PI * PI * q));
}

// The kernel filtered by the footprint S = (xx, xy, yy) in x (KernelShape::filter): exact for
// the Gaussian envelope, C' = C + S, μ' = C'⁻¹Cμ, K' = K √(|C|/|C'|) exp(-2π² μᵀ C C'⁻¹ S μ);
// the cosine kernel widened by S.
fn filter_kernel(k: KernelShape, footprint: vec3<f32>) -> FilteredKernel {
    var fk: FilteredKernel;
    var s = footprint;
    if k.filtering == FILTERING_NONE {
        s = vec3(0.0);
    } else if k.filtering == FILTERING_ISOTROPIC {
        let half_diff = 0.5 * (s.x - s.z);
        let largest = 0.5 * (s.x + s.z) + sqrt(half_diff * half_diff + s.y * s.y);
        s = vec3(largest, 0.0, largest);
    }
    s = stretched(s, vec2(-k.sin_omega0, k.cos_omega0), 1.0 / k.aspect - 1.0);
    let c = 0.5 / k.pi_a2;
    let r2 = k.radius * k.radius;
    var own_spread = 2.0 * c;
    if kernel_is(k, KERNEL_COSINE) {
        own_spread = 2.0 * COSINE_SECOND_MOMENT * r2;
    }
    // Not finite (NaN fails every comparison, inf the bound) or huge: fully faded.
    let trace = s.x + s.z;
    if !(trace <= FADED_FOOTPRINT * own_spread) || !(abs(s.y) <= trace) {
        return fk;
    }
    if kernel_is(k, KERNEL_COSINE) {
        let e = vec3(r2 + s.x / COSINE_SECOND_MOMENT, s.y / COSINE_SECOND_MOMENT,
                     r2 + s.z / COSINE_SECOND_MOMENT);
        let det = det2(e);
        let scale = r2 / sqrt(det);
        fk.envelope = vec3(e.z / det, -e.y / det, e.x / det);
        fk.magnitude = k.magnitude * scale;
        fk.amplitude = k.magnitude * scale;
        fk.contrast = sqrt(scale);
        return fk;
    }
    let cp = vec3(c + s.x, s.y, c + s.z);
    let det = det2(cp);
    let inv = vec3(cp.z / det, -cp.y / det, cp.x / det);
    let two_pi2 = 2.0 * PI * PI;
    fk.envelope = 0.5 * inv;
    fk.frequency_map = vec4(c * inv.x, c * inv.y, c * inv.y, c * inv.z);
    fk.damping = vec3(two_pi2 * (c - c * c * inv.x), two_pi2 * (-c * c * inv.y),
                      two_pi2 * (c - c * c * inv.z));
    fk.amplitude = k.magnitude * c / sqrt(det);
    fk.f0 = k.f0;
    let mu0 = k.f0 * vec2(k.cos_omega0, k.sin_omega0);
    let own = oriented(fk, mu0);
    fk.frequency = own.xy;
    fk.magnitude = own.z;
    // σ'/σ, over eight orientations for the isotropic kernel (KernelShape::contrast).
    var filtered = 0.0;
    var unfiltered = 0.0;
    var count = 1u;
    if kernel_is(k, KERNEL_ISOTROPIC) {
        count = 8u;
    }
    for (var i = 0u; i < count; i++) {
        var m = mu0;
        if kernel_is(k, KERNEL_ISOTROPIC) {
            let w = PI * f32(i) * 0.125;
            m = k.f0 * vec2(cos(w), sin(w));
        }
        let o = oriented(fk, m);
        filtered += kernel_energy_factor(o.z, o.xy, cp);
        unfiltered += kernel_energy_factor(k.magnitude, m, vec3(c, 0.0, c));
    }
    fk.contrast = sqrt(filtered / unfiltered);
    return fk;
}

// The impulse's filtered frequency and magnitude (μ', K'): the kernel's own, or for the
// isotropic kernel those of the impulse's orientation (KernelShape::impulse_wave).
fn impulse_wave(k: KernelShape, fk: FilteredKernel, orientation: f32) -> vec3<f32> {
    if kernel_is(k, KERNEL_ISOTROPIC) {
        return oriented(fk, fk.f0 * vec2(cos(orientation), sin(orientation)));
    }
    return vec3(fk.frequency, fk.magnitude);
}

// One impulse's complex kernel at y (the kernel's frame), d2 = |y|² < r² (KernelShape::
// kernel_value): the filtered eq. 3 / eq. 13 kernel oriented by ω0 or by the impulse's own
// orientation, times the window; or the filtered eq. 1. The phase is reduced to [-1/2, 1/2]
// cycles, so cos and sin see [-π, π], where WGSL's are exact.
fn kernel_value(k: KernelShape, fk: FilteredKernel, y: vec2<f32>, d2: f32, orientation: f32) -> vec2<f32> {
    let p = fk.envelope;
    let q = p.x * y.x * y.x + 2.0 * p.y * y.x * y.y + p.z * y.y * y.y;
    if kernel_is(k, KERNEL_COSINE) {
        return vec2(cosine_kernel(q, fk.magnitude), 0.0);
    }
    let wave = impulse_wave(k, fk, orientation);
    let frequency = wave.xy;
    let magnitude = wave.z;
    let envelope = magnitude * exp(-q) * truncation_window(d2, k.radius, k.truncation == TRUNCATION_SMOOTH);
    let cycles = dot(frequency, y);
    let angle = 2.0 * PI * (cycles - round(cycles));
    return envelope * vec2(cos(angle), sin(angle));
}

// kernel_value and the gradient of its real part in y (KernelShape::kernel_gradient): (re, im,
// ∂re/∂y). For g = K' e^(-yᵀPy) w(d²) e^(i 2π μ'·y), ∇g = g (-2 P y + i 2π μ') plus the smooth
// window's slope -(π/r²) sin(π d²/r²) y (the hard cut is flat inside r); for the cosine kernel
// -K (π/2) (sin(π s)/s) P y, whose limit at s = 0 is -K (π²/2) P y.
fn kernel_gradient(k: KernelShape, fk: FilteredKernel, y: vec2<f32>, d2: f32, orientation: f32) -> vec4<f32> {
    let p = fk.envelope;
    let py = vec2(p.x * y.x + p.y * y.y, p.y * y.x + p.z * y.y);
    let q = p.x * y.x * y.x + 2.0 * p.y * y.x * y.y + p.z * y.y * y.y;
    if kernel_is(k, KERNEL_COSINE) {
        if q >= 1.0 {
            return vec4(0.0);
        }
        let s = sqrt(q);
        var sinc = PI;
        if s > 1e-6 {
            sinc = sin(PI * s) / s;
        }
        let slope = -fk.magnitude * 0.5 * PI * sinc;
        return vec4(cosine_kernel(q, fk.magnitude), 0.0, slope * py);
    }
    let wave = impulse_wave(k, fk, orientation);
    let frequency = wave.xy;
    let magnitude = wave.z;
    let is_smooth = k.truncation == TRUNCATION_SMOOTH;
    let gaussian = magnitude * exp(-q);
    let envelope = gaussian * truncation_window(d2, k.radius, is_smooth);
    let cycles = dot(frequency, y);
    let angle = 2.0 * PI * (cycles - round(cycles));
    let value = envelope * vec2(cos(angle), sin(angle));
    let r2 = k.radius * k.radius;
    var window_slope = 0.0;
    if is_smooth && d2 < r2 {
        window_slope = -gaussian * (PI / r2) * sin(PI * d2 / r2);
    }
    let grad_envelope = -2.0 * envelope * py + window_slope * y;
    return vec4(value, grad_envelope * cos(angle) - value.y * (2.0 * PI) * frequency);
}

// The value an output shows from the complex sum (output_value).
fn output_value(sum: vec2<f32>, output: u32, contrast: f32) -> f32 {
    if output == OUTPUT_PHASE {
        return atan2(sum.y, sum.x);
    }
    if output == OUTPUT_INTENSITY {
        return length(sum);
    }
    if output == OUTPUT_PHASOR {
        return contrast * sin(atan2(sum.y, sum.x));
    }
    // The plane is its own texture (a surface method puts its own value here).
    if output == OUTPUT_DISTORTION {
        return 1.0;
    }
    return sum.x;
}

// The next impulse of a cell's stream: x, y in the cell's units, weight in [-1, 1), orientation
// ω in [-π, π), drawn in that order.
fn next_impulse(state: ptr<function, u32>) -> vec4<f32> {
    let ux = lcg_next_uniform(state);
    let uy = lcg_next_uniform(state);
    let weight = -1.0 + 2.0 * lcg_next_uniform(state);
    let omega = lcg_next_uniform(state) * (2.0 * PI) - PI;
    return vec4(ux, uy, weight, omega);
}

// One impulse (x, y, weight, ω) seen from (px, py) in its cell's units: w g(x - x_i) within the
// support r, else 0; with `gradient`, (w g, w ∂re g/∂y) (PlaneNoise::impulse_term).
fn impulse_term(p: PlaneNoise, fk: FilteredKernel, px: f32, py: f32, impulse: vec4<f32>, gradient: bool) -> vec4<f32> {
    let r = p.shape.radius;
    let dx = (px - impulse.x) * r;
    let dy = (py - impulse.y) * r;
    let d2 = dx * dx + dy * dy;
    if d2 < r * r {
        if gradient {
            return impulse.z * kernel_gradient(p.shape, fk, vec2(dx, dy), d2, impulse.w);
        }
        return vec4(impulse.z * kernel_value(p.shape, fk, vec2(dx, dy), d2, impulse.w), 0.0, 0.0);
    }
    return vec4(0.0);
}

fn impulse_contribution(p: PlaneNoise, fk: FilteredKernel, px: f32, py: f32, impulse: vec4<f32>) -> vec2<f32> {
    return impulse_term(p, fk, px, py, impulse, false).xy;
}

// The impulses of one cell seen from a point at (px, py) in that cell's units (PlaneNoise::
// cell_sum): the complex sum, and with `gradient` its real part's gradient in the kernel's frame.
fn cell_sum(p: PlaneNoise, fk: FilteredKernel, seed: u32, px: f32, py: f32, gradient: bool) -> vec4<f32> {
    var state = seed;
    let count = lcg_next_poisson(&state, p.exp_neg_mean);
    var sum = vec4(0.0);
    for (var k = 0u; k < count; k++) {
        sum += impulse_term(p, fk, px, py, next_impulse(&state), gradient);
    }
    return sum;
}

fn cell_contribution(p: PlaneNoise, fk: FilteredKernel, seed: u32, px: f32, py: f32) -> vec2<f32> {
    return cell_sum(p, fk, seed, px, py, false).xy;
}

// Eq. 4 at cell coordinates cell + frac of the kernel's frame: the point's cell and its 8
// neighbours, in units relative to the point's cell so offsets stay small (pitfall 4). With
// `gradient` also the real part's gradient in the kernel's frame.
fn plane_sum(p: PlaneNoise, cell: vec2<i32>, frac: vec2<f32>, fk: FilteredKernel, gradient: bool) -> vec4<f32> {
    let i = floor(frac);
    let f = frac - i;
    let c = cell + vec2<i32>(i);
    var sum = vec4(0.0);
    if fk.amplitude == 0.0 {
        return sum;
    }
    for (var dj = -1; dj <= 1; dj++) {
        for (var di = -1; di <= 1; di++) {
            let seed = cell_seed(c.x + di, c.y + dj, p.seed);
            sum += cell_sum(p, fk, seed, f.x - f32(di), f.y - f32(dj), gradient);
        }
    }
    return sum;
}

fn plane_noise(p: PlaneNoise, cell: vec2<i32>, frac: vec2<f32>, fk: FilteredKernel) -> vec2<f32> {
    return plane_sum(p, cell, frac, fk, false).xy;
}

// plane_noise and the gradient of its real part in the plane's x, noise pixels (PlaneNoise::
// plane_noise_gradient): (re, im, ∂re/∂x). ∇ₓ = A ∇_y, A symmetric (to_kernel_frame).
fn plane_noise_gradient(p: PlaneNoise, cell: vec2<i32>, frac: vec2<f32>, fk: FilteredKernel) -> vec4<f32> {
    let sum = plane_sum(p, cell, frac, fk, true);
    return vec4(sum.xy, to_kernel_frame(p.shape, sum.zw));
}
