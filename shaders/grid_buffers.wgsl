// The samples' lookup grid in storage buffers (src/gpu/sample_buffers.rs GridStorage::Buffers),
// read through grid.wgsl's accessors.

@group(1) @binding(1) var<storage, read> cell_start: array<u32>;
@group(1) @binding(2) var<storage, read> grid_points: array<vec4<f32>>;
@group(1) @binding(3) var<storage, read> grid_attrs: array<vec2<u32>>;

fn grid_cell_start(cell: u32) -> u32 {
    return cell_start[cell];
}

fn grid_point(k: u32) -> vec4<f32> {
    return grid_points[k];
}

fn grid_attr(k: u32) -> vec2<u32> {
    return grid_attrs[k];
}
