// The lookup grid of the Poisson-disk samples on the GPU (src/sampling/grid.rs builds it):
// `cell_start` holds cells + 1 offsets into the samples, which are ordered by cell and stored as
// two arrays: the points (position, weight: 16 bytes, all the search reads) and the attributes
// (orientation bits, id: read only for the samples within reach). Where they live is the
// including module's choice: storage buffers (grid_buffers.wgsl) or, where a device has none
// (WebGL2), data textures (grid_textures.wgsl); both define grid_cell_start, grid_point and
// grid_attr.
// The including module defines `fn row_span(yz: vec2<f32>, p: vec3<f32>) -> vec2<f32>`, the x
// interval of a row it may want (grid_query_rows), `fn cell_in_reach(centre: vec3<f32>, half:
// f32, p: vec3<f32>) -> bool`, whether a cell may hold a sample it wants (grid_query; the others
// are skipped unread),
// `fn sample_in_reach(position: vec3<f32>, p: vec3<f32>) -> bool`,
// asked for each sample within the radius from its position alone (the surface tests its
// support there, so the others' attributes are never read), and
// `fn visit_sample(s: GridSample, p: vec3<f32>, d2: f32) -> bool`, called for each sample in
// reach, which says whether the sample counts toward the cap (WGSL has no closures).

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
    // Texels per row of the data textures (grid_textures.wgsl; unused with buffers).
    texture_width: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(1) @binding(0) var<uniform> grid: GridInfo;

// The whole sample at storage index k.
fn grid_sample(k: u32, point: vec4<f32>) -> GridSample {
    let attr = grid_attr(k);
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
                let centre = grid.origin + (vec3<f32>(vec3(x, y, z)) + 0.5) * grid.cell_size;
                if !cell_in_reach(centre, 0.5 * grid.cell_size, p) {
                    continue;
                }
                let cell = (z * grid.dims.y + y) * grid.dims.x + x;
                for (var k = grid_cell_start(cell); k < grid_cell_start(cell + 1u); k++) {
                    let point = grid_point(k);
                    let d = point.xyz - p;
                    let d2 = dot(d, d);
                    if d2 <= r2 && sample_in_reach(point.xyz, p) && visit_sample(grid_sample(k, point), p, d2) {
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

// The cell's x index of a point's x, clamped to the grid.
fn grid_cell_x(x: f32) -> u32 {
    let c = floor((x - grid.origin.x) / grid.cell_size);
    return u32(clamp(c, 0.0, f32(grid.dims.x - 1u)));
}

// Visits the samples of the region row by row (Grid::query_rows): for each row of cells along x
// whose (y, z) cell lies within `extent` of p (z, then y), `row_span(yz, p)` (the including
// module's) gives the x interval the region may hold along the row's centre line (x0 > x1:
// none); the cells covering it hold one contiguous run of samples (cells are ordered x fastest),
// each offered to sample_in_reach and visit_sample until `max_visits` have counted.
fn grid_query_rows(p: vec3<f32>, extent: vec3<f32>, max_visits: u32) -> u32 {
    let lo = grid_cell_of(p - extent);
    let hi = grid_cell_of(p + extent);
    let x_end = grid.origin.x + f32(grid.dims.x) * grid.cell_size;
    var visits = 0u;
    for (var z = lo.z; z <= hi.z; z++) {
        for (var y = lo.y; y <= hi.y; y++) {
            let yz = grid.origin.yz + (vec2<f32>(f32(y), f32(z)) + 0.5) * grid.cell_size;
            let span = row_span(yz, p);
            if span.x > span.y || span.y < grid.origin.x || span.x > x_end {
                continue;
            }
            let row = (z * grid.dims.y + y) * grid.dims.x;
            let first = grid_cell_start(row + grid_cell_x(span.x));
            let last = grid_cell_start(row + grid_cell_x(span.y) + 1u);
            for (var k = first; k < last; k++) {
                let point = grid_point(k);
                if sample_in_reach(point.xyz, p) && visit_sample(grid_sample(k, point), p, 0.0) {
                    visits += 1u;
                    if visits == max_visits {
                        return visits;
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
        let point = grid_point(k);
        let d = point.xyz - p;
        let d2 = dot(d, d);
        if d2 <= r2 && sample_in_reach(point.xyz, p) && visit_sample(grid_sample(k, point), p, d2) {
            visits += 1u;
            if visits == max_visits {
                return visits;
            }
        }
    }
    return visits;
}
