// The plane noise with several lobes (src/noise/plane_lobes.rs, same names): cells of R, the
// widest lobe's support, in the plane's frame; each impulse draws its lobe from Walker's alias
// table after its position, weight and orientation, and is evaluated in that lobe's kernel
// frame against that lobe's support. Composed after noise.wgsl (src/gpu/shaders.rs).

// src/noise/lobes.rs MAX_LOBES.
const MAX_LOBES: u32 = 16u;

// src/gpu/plane_pass.rs LobeUniform: a lobe's kernel, filtered by the view and not, and its
// alias column.
struct Lobe {
    shape: KernelShape,
    filtered: FilteredKernel,
    unfiltered: FilteredKernel,
    keep: f32,
    alias_lobe: u32,
    _pad0: u32,
    _pad1: u32,
}

// src/gpu/plane_pass.rs LobeTableUniform: `count` < 2 is the one-lobe path (plane_noise).
struct LobeTable {
    count: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
    lobes: array<Lobe, MAX_LOBES>,
}

@group(0) @binding(2) var<uniform> lobe_table: LobeTable;

// The lobe for a uniform u in [0, 1) (AliasTable::pick): column ⌊u n⌋ keeps its lobe where the
// rest of u n is below its `keep`, else takes its alias.
fn pick_lobe(u: f32) -> u32 {
    let t = u * f32(lobe_table.count);
    let column = min(u32(t), lobe_table.count - 1u);
    if t - f32(column) < lobe_table.lobes[column].keep {
        return column;
    }
    return lobe_table.lobes[column].alias_lobe;
}

// One cell's impulses with several lobes (PlaneNoise::cell_contribution_lobes); with
// `gradient` also the real part's gradient in the plane's x, each lobe's from its own frame.
fn cell_sum_lobes(p: PlaneNoise, seed: u32, px: f32, py: f32, unfiltered: bool, gradient: bool) -> vec4<f32> {
    var state = seed;
    let count = lcg_next_poisson(&state, p.exp_neg_mean);
    let cell = p.shape.radius;
    var sum = vec4(0.0);
    for (var k = 0u; k < count; k++) {
        let impulse = next_impulse(&state);
        let lobe = lobe_table.lobes[pick_lobe(lcg_next_uniform(&state))];
        var fk = lobe.filtered;
        if unfiltered {
            fk = lobe.unfiltered;
        }
        if fk.amplitude == 0.0 {
            continue;
        }
        let y = to_kernel_frame(lobe.shape, vec2((px - impulse.x) * cell, (py - impulse.y) * cell));
        let d2 = y.x * y.x + y.y * y.y;
        if d2 < lobe.shape.radius * lobe.shape.radius {
            if gradient {
                let g = impulse.z * kernel_gradient(lobe.shape, fk, y, d2, impulse.w);
                sum += vec4(g.xy, to_kernel_frame(lobe.shape, g.zw));
            } else {
                sum += vec4(impulse.z * kernel_value(lobe.shape, fk, y, d2, impulse.w), 0.0, 0.0);
            }
        }
    }
    return sum;
}

// Eq. 4 with several lobes at cell coordinates cell + frac (PlaneNoise::plane_noise_lobes), and
// with `gradient` the real part's gradient in the plane's x (plane_noise_lobes_gradient).
fn plane_sum_lobes(p: PlaneNoise, cell: vec2<i32>, frac: vec2<f32>, unfiltered: bool, gradient: bool) -> vec4<f32> {
    let i = floor(frac);
    let f = frac - i;
    let c = cell + vec2<i32>(i);
    var sum = vec4(0.0);
    for (var dj = -1; dj <= 1; dj++) {
        for (var di = -1; di <= 1; di++) {
            let seed = cell_seed(c.x + di, c.y + dj, p.seed);
            sum += cell_sum_lobes(p, seed, f.x - f32(di), f.y - f32(dj), unfiltered, gradient);
        }
    }
    return sum;
}

fn plane_noise_lobes(p: PlaneNoise, cell: vec2<i32>, frac: vec2<f32>, unfiltered: bool) -> vec2<f32> {
    return plane_sum_lobes(p, cell, frac, unfiltered, false).xy;
}

fn plane_noise_lobes_gradient(p: PlaneNoise, cell: vec2<i32>, frac: vec2<f32>, unfiltered: bool) -> vec4<f32> {
    return plane_sum_lobes(p, cell, frac, unfiltered, true);
}
