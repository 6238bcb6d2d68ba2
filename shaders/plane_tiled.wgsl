// The plane pass reading its impulses from the window the compute pass made
// (impulse_tiles_generate.wgsl) instead of making them per pixel. Composed after noise.wgsl,
// colormap.wgsl, plane.wgsl and impulse_tiles.wgsl.

@group(1) @binding(0) var<uniform> window: TileWindow;
@group(1) @binding(1) var<storage, read> bucket_ends: array<vec4<u32>>;
@group(1) @binding(2) var<storage, read> impulses: array<vec4<f32>>;

// The cell's index where its impulses are in the window, else -1.
fn usable_tile(cell: vec2<i32>) -> i32 {
    let t = tile_index(window, cell);
    if t < 0 || !fits(bucket_ends[t]) {
        return -1;
    }
    return t;
}

// src/noise/plane_tiles.rs plane_noise_tiled: eq. 4 from the window's impulses, the sub-cells of
// the 3×3 cells within REACH of the point row by row, each row cut to the chord of the disk;
// cells the window lacks made here. With `gradient` also the real part's gradient in the kernel's
// frame (plane_noise_tiled_gradient).
fn plane_sum_tiled(p: PlaneNoise, cell: vec2<i32>, frac: vec2<f32>, fk: FilteredKernel, gradient: bool) -> vec4<f32> {
    let i = floor(frac);
    let f = frac - i;
    let c = cell + vec2<i32>(i);
    var sum = vec4(0.0);
    if fk.amplitude == 0.0 {
        return sum;
    }
    for (var dj = -1; dj <= 1; dj++) {
        for (var di = -1; di <= 1; di++) {
            let n = c + vec2(di, dj);
            if usable_tile(n) < 0 {
                let seed = cell_seed(n.x, n.y, p.seed);
                sum += cell_sum(p, fk, seed, f.x - f32(di), f.y - f32(dj), gradient);
            }
        }
    }
    let sub = f32(SUBCELLS);
    let last = 3 * i32(SUBCELLS) - 1;
    for (var gy = 0; gy <= last; gy++) {
        let y0 = f32(gy) / sub - 1.0;
        let dy = max(max(y0 - f.y, f.y - (y0 + 1.0 / sub)), 0.0);
        if dy >= REACH {
            continue;
        }
        let half = sqrt(REACH * REACH - dy * dy);
        let gx0 = max(i32(floor((f.x - half + 1.0) * sub)), 0);
        let gx1 = min(i32(floor((f.x + half + 1.0) * sub)), last);
        let dj = gy / i32(SUBCELLS) - 1;
        for (var gx = gx0; gx <= gx1; gx++) {
            let di = gx / i32(SUBCELLS) - 1;
            let t = usable_tile(c + vec2(di, dj));
            if t < 0 {
                continue;
            }
            let b = u32(gy % i32(SUBCELLS)) * SUBCELLS + u32(gx % i32(SUBCELLS));
            let range = bucket_range(bucket_ends[t], b);
            let slot = u32(t) * window.capacity;
            let px = f.x - f32(di);
            let py = f.y - f32(dj);
            for (var k = range.x; k < range.y; k++) {
                sum += impulse_term(p, fk, px, py, impulses[slot + k], gradient);
            }
        }
    }
    return sum;
}

fn plane_noise_tiled(p: PlaneNoise, cell: vec2<i32>, frac: vec2<f32>, fk: FilteredKernel) -> vec2<f32> {
    return plane_sum_tiled(p, cell, frac, fk, false).xy;
}

// (re, im, ∂re/∂x), x the plane's (plane_noise_gradient).
fn plane_noise_tiled_gradient(p: PlaneNoise, cell: vec2<i32>, frac: vec2<f32>, fk: FilteredKernel) -> vec4<f32> {
    let sum = plane_sum_tiled(p, cell, frac, fk, true);
    return vec4(sum.xy, to_kernel_frame(p.shape, sum.zw));
}

@fragment
fn fs_tiled(@builtin(position) position: vec4<f32>) -> PlaneOutput {
    let fk = view_kernel(position.x);
    return shade(plane_noise_tiled(noise, view.base, view_frac(position.xy), fk), fk);
}

// fs_tiled with the noise's gradient, lit (plane.wgsl fs_lit).
@fragment
fn fs_tiled_lit(@builtin(position) position: vec4<f32>) -> PlaneOutput {
    let fk = view_kernel(position.x);
    return shade_lit(plane_noise_tiled_gradient(noise, view.base, view_frac(position.xy), fk), fk);
}
