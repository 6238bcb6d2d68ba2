// The plane's impulses made once per frame (src/noise/plane_tiles.rs): each cell of a window is
// generated once, its impulses bucketed by a 4×4 grid of sub-cells, and a pixel reads only the
// sub-cells within reach. What the generating compute pass and the reading fragments share;
// composed after noise.wgsl (src/gpu/shaders.rs).

// src/noise/plane_tiles.rs SUBCELLS, OVERFLOW, REACH.
const SUBCELLS: u32 = 4u;
const OVERFLOW: u32 = 255u;
const REACH: f32 = 1.0001;

// src/gpu/impulse_tiles.rs TileUniform: the window (plane_tiles.rs TileWindow) and the noise's
// draws.
struct TileWindow {
    origin: vec2<i32>,
    size: vec2<u32>,
    capacity: u32,
    seed: u32,
    exp_neg_mean: f32,
    _pad: u32,
}

// The index of `cell` in the window, or -1 outside it (TileWindow::tile_index).
fn tile_index(w: TileWindow, cell: vec2<i32>) -> i32 {
    let x = bitcast<u32>(cell.x - w.origin.x);
    let y = bitcast<u32>(cell.y - w.origin.y);
    if x >= w.size.x || y >= w.size.y {
        return -1;
    }
    return i32(y * w.size.x + x);
}

// The bucket of an impulse at (x, y) in its cell's units: sub-cell row-major.
fn bucket_of(ux: f32, uy: f32) -> u32 {
    let sx = min(u32(ux * f32(SUBCELLS)), SUBCELLS - 1u);
    let sy = min(u32(uy * f32(SUBCELLS)), SUBCELLS - 1u);
    return sy * SUBCELLS + sx;
}

// The end of bucket b: a byte each, bucket b in word b/4 at byte b%4.
fn bucket_end(ends: vec4<u32>, b: u32) -> u32 {
    return (ends[b / 4u] >> ((b % 4u) * 8u)) & 0xffu;
}

// The slots [start, end) of bucket b (bucket_range).
fn bucket_range(ends: vec4<u32>, b: u32) -> vec2<u32> {
    var start = 0u;
    if b > 0u {
        start = bucket_end(ends, b - 1u);
    }
    return vec2(start, bucket_end(ends, b));
}

// Whether a cell's impulses are in its slot.
fn fits(ends: vec4<u32>) -> bool {
    return (ends.w >> 24u) != OVERFLOW;
}
