// The compute pass that makes a window's impulses (src/gpu/impulse_tiles.rs): one cell per
// invocation, drawn as plane.rs draws them and written to the cell's slot sorted by bucket.
// Composed after noise.wgsl and impulse_tiles.wgsl.

@group(0) @binding(0) var<uniform> window: TileWindow;
@group(0) @binding(1) var<storage, read_write> bucket_ends: array<vec4<u32>>;
@group(0) @binding(2) var<storage, read_write> impulses: array<vec4<f32>>;

// src/noise/plane_tiles.rs generate_tile: the impulses drawn twice, once to count the buckets
// and once to place them.
@compute @workgroup_size(64)
fn generate_tiles(@builtin(global_invocation_id) id: vec3<u32>) {
    let t = id.x;
    if t >= window.size.x * window.size.y {
        return;
    }
    let cell = window.origin + vec2<i32>(vec2(t % window.size.x, t / window.size.x));
    var state = cell_seed(cell.x, cell.y, window.seed);
    let count = lcg_next_poisson(&state, window.exp_neg_mean);
    if count > window.capacity {
        bucket_ends[t] = vec4(0u, 0u, 0u, OVERFLOW << 24u);
        return;
    }
    let first = state;
    var counts: array<u32, 16>;
    for (var k = 0u; k < count; k++) {
        let impulse = next_impulse(&state);
        counts[bucket_of(impulse.x, impulse.y)] += 1u;
    }
    var next: array<u32, 16>;
    var ends: array<u32, 4>;
    var end = 0u;
    for (var b = 0u; b < SUBCELLS * SUBCELLS; b++) {
        next[b] = end;
        end += counts[b];
        ends[b / 4u] |= end << ((b % 4u) * 8u);
    }
    state = first;
    let slot = t * window.capacity;
    for (var k = 0u; k < count; k++) {
        let impulse = next_impulse(&state);
        let b = bucket_of(impulse.x, impulse.y);
        impulses[slot + next[b]] = impulse;
        next[b] += 1u;
    }
    bucket_ends[t] = vec4(ends[0], ends[1], ends[2], ends[3]);
}
