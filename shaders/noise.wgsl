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
const TRUNCATION_SMOOTH: u32 = 1u;

// src/noise/plane.rs PlaneNoise, field for field.
struct PlaneNoise {
    magnitude: f32,
    pi_a2: f32,
    f0: f32,
    cos_omega0: f32,
    sin_omega0: f32,
    radius: f32,
    inv_radius: f32,
    exp_neg_mean: f32,
    kernel: u32,
    truncation: u32,
    seed: u32,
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

// Eq. 3 without truncation; the phase is reduced to [0, 1) cycles before the cosine.
fn gabor_kernel(dx: f32, dy: f32, magnitude: f32, pi_a2: f32, f0: f32, cos_w: f32, sin_w: f32) -> f32 {
    let d2 = dx * dx + dy * dy;
    let gaussian = magnitude * exp(-pi_a2 * d2);
    let cycles = f0 * (dx * cos_w + dy * sin_w);
    let phase = cycles - floor(cycles);
    return gaussian * cos(2.0 * PI * phase);
}

// Eq. 1 scaled to the support radius: 1/2 + 1/2 cos(pi |d| / r).
fn cosine_kernel(d2: f32, magnitude: f32, radius: f32) -> f32 {
    let s = sqrt(d2) / radius;
    return magnitude * (0.5 + 0.5 * cos(PI * s));
}

// The hard 5 % cut, or a Hann window reaching zero at r with zero slope.
fn truncation_window(d2: f32, radius: f32, is_smooth: bool) -> f32 {
    if d2 >= radius * radius {
        return 0.0;
    }
    if is_smooth {
        return 0.5 + 0.5 * cos(PI * sqrt(d2) / radius);
    }
    return 1.0;
}

// One impulse's kernel at (dx, dy), d2 = dx² + dy² < r² (KernelShape::kernel_value): eq. 3
// oriented by ω0 or by the impulse's own orientation, times the window; or eq. 1.
fn kernel_value(kernel: u32, is_smooth: bool, magnitude: f32, pi_a2: f32, f0: f32, cos_omega0: f32,
                sin_omega0: f32, radius: f32, dx: f32, dy: f32, d2: f32, orientation: f32) -> f32 {
    if kernel == KERNEL_COSINE {
        return cosine_kernel(d2, magnitude, radius);
    }
    var cos_w = cos_omega0;
    var sin_w = sin_omega0;
    if kernel == KERNEL_ISOTROPIC {
        cos_w = cos(orientation);
        sin_w = sin(orientation);
    }
    return gabor_kernel(dx, dy, magnitude, pi_a2, f0, cos_w, sin_w) * truncation_window(d2, radius, is_smooth);
}

// The impulses of one cell seen from a point at (px, py) in that cell's units.
// Draws per impulse, in order: x, y, weight, orientation.
fn cell_contribution(p: PlaneNoise, seed: u32, px: f32, py: f32) -> f32 {
    var state = seed;
    let count = lcg_next_poisson(&state, p.exp_neg_mean);
    let r2 = p.radius * p.radius;
    let is_smooth = p.truncation == TRUNCATION_SMOOTH;
    var sum = 0.0;
    for (var k = 0u; k < count; k++) {
        let ux = lcg_next_uniform(&state);
        let uy = lcg_next_uniform(&state);
        let weight = -1.0 + 2.0 * lcg_next_uniform(&state);
        let omega = lcg_next_uniform(&state) * (2.0 * PI);
        let dx = (px - ux) * p.radius;
        let dy = (py - uy) * p.radius;
        let d2 = dx * dx + dy * dy;
        if d2 < r2 {
            sum += weight * kernel_value(p.kernel, is_smooth, p.magnitude, p.pi_a2, p.f0, p.cos_omega0,
                                         p.sin_omega0, p.radius, dx, dy, d2, omega);
        }
    }
    return sum;
}

// Eq. 4 at (x, y) in pixels: the point's cell and its 8 neighbours, in cell units relative to
// the point's cell so offsets stay small (pitfall 4).
fn plane_noise(p: PlaneNoise, x: f32, y: f32) -> f32 {
    let cx = x * p.inv_radius;
    let cy = y * p.inv_radius;
    let ix = floor(cx);
    let iy = floor(cy);
    let fx = cx - ix;
    let fy = cy - iy;
    var sum = 0.0;
    for (var dj = -1; dj <= 1; dj++) {
        for (var di = -1; di <= 1; di++) {
            let seed = cell_seed(i32(ix) + di, i32(iy) + dj, p.seed);
            sum += cell_contribution(p, seed, fx - f32(di), fy - f32(dj));
        }
    }
    return sum;
}
