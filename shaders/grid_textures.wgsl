// The samples' lookup grid in data textures, for devices without storage buffers (WebGL2):
// element k of each array is texel (k % texture_width, k / texture_width)
// (src/gpu/sample_buffers.rs GridStorage::Textures), read through grid.wgsl's accessors.

@group(1) @binding(1) var cell_start_texture: texture_2d<u32>;
@group(1) @binding(2) var grid_points_texture: texture_2d<f32>;
@group(1) @binding(3) var grid_attrs_texture: texture_2d<u32>;

fn grid_texel(k: u32) -> vec2<i32> {
    return vec2<i32>(i32(k % grid.texture_width), i32(k / grid.texture_width));
}

fn grid_cell_start(cell: u32) -> u32 {
    return textureLoad(cell_start_texture, grid_texel(cell), 0).x;
}

fn grid_point(k: u32) -> vec4<f32> {
    return textureLoad(grid_points_texture, grid_texel(k), 0);
}

fn grid_attr(k: u32) -> vec2<u32> {
    return textureLoad(grid_attrs_texture, grid_texel(k), 0).xy;
}
