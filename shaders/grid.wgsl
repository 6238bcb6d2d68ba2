// The lookup grid of the Poisson-disk samples on the GPU (src/sampling/grid.rs builds it):
// `cell_start` holds cells + 1 offsets into the samples, which are ordered by cell and stored as
// two arrays: `grid_points` (position, weight: 16 bytes, all the search reads) and `grid_attrs`
// (orientation bits, id: read only for the samples within reach).
// The including module defines `fn visit_sample(s: GridSample, p: vec3<f32>, d2: f32) -> bool`,
// called for each sample near p, which says whether the sample counts toward the cap (WGSL has
// no closures).

// src/sampling/grid.rs GridSample.
struct GridSample {
    position: vec3<f32>,
    weight: f32,
    orientation: f32,
    id: u32,
    _pad0: u32,
    _pad1: u32,
}

// src/gpu/sample_buffers.rs GridUniform.
struct GridInfo {
    origin: vec3<f32>,
    cell_size: f32,
    dims: vec3<u32>,
    sample_count: u32,
}

@group(1) @binding(0) var<uniform> grid: GridInfo;
@group(1) @binding(1) var<storage, read> cell_start: array<u32>;
@group(1) @binding(2) var<storage, read> grid_points: array<vec4<f32>>;
@group(1) @binding(3) var<storage, read> grid_attrs: array<vec2<u32>>;

// The whole sample at storage index k.
fn grid_sample(k: u32, point: vec4<f32>) -> GridSample {
    let attr = grid_attrs[k];
    return GridSample(point.xyz, point.w, bitcast<f32>(attr.x), attr.y, 0u, 0u);
}

// The cell holding p, clamped to the grid (Grid::cell_of).
fn grid_cell_of(p: vec3<f32>) -> vec3<u32> {
    let c = floor((p - grid.origin) / grid.cell_size);
    return vec3<u32>(clamp(c, vec3(0.0), vec3<f32>(grid.dims - vec3(1u))));
}

// Visits the samples within `radius` of p until `max_visits` of them have counted (so the work
// per fragment is bounded); returns how many counted (Grid::query_capped).
fn grid_query(p: vec3<f32>, radius: f32, max_visits: u32) -> u32 {
    let lo = grid_cell_of(p - vec3(radius));
    let hi = grid_cell_of(p + vec3(radius));
    let r2 = radius * radius;
    var visits = 0u;
    for (var z = lo.z; z <= hi.z; z++) {
        for (var y = lo.y; y <= hi.y; y++) {
            for (var x = lo.x; x <= hi.x; x++) {
                let cell = (z * grid.dims.y + y) * grid.dims.x + x;
                for (var k = cell_start[cell]; k < cell_start[cell + 1u]; k++) {
                    let point = grid_points[k];
                    let d = point.xyz - p;
                    let d2 = dot(d, d);
                    if d2 <= r2 && visit_sample(grid_sample(k, point), p, d2) {
                        visits += 1u;
                        if visits == max_visits {
                            return visits;
                        }
                    }
                }
            }
        }
    }
    return visits;
}

// Every sample, without the grid: the benchmark's baseline for grid_query (the same filter and
// cap, in storage order).
fn brute_query(p: vec3<f32>, radius: f32, max_visits: u32) -> u32 {
    let r2 = radius * radius;
    var visits = 0u;
    for (var k = 0u; k < grid.sample_count; k++) {
        let point = grid_points[k];
        let d = point.xyz - p;
        let d2 = dot(d, d);
        if d2 <= r2 && visit_sample(grid_sample(k, point), p, d2) {
            visits += 1u;
            if visits == max_visits {
                return visits;
            }
        }
    }
    return visits;
}
