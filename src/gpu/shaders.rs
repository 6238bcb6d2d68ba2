//! The WGSL sources as the passes compose them: the shared noise functions in one file, each
//! pass's entry points in another, concatenated into one module.

use super::sample_buffers::GridStorage;

pub const NOISE_WGSL: &str = include_str!("../../shaders/noise.wgsl");
pub const COLORMAP_WGSL: &str = include_str!("../../shaders/colormap.wgsl");
pub const PLANE_WGSL: &str = include_str!("../../shaders/plane.wgsl");
pub const LOBES_WGSL: &str = include_str!("../../shaders/lobes.wgsl");
pub const IMPULSE_TILES_WGSL: &str = include_str!("../../shaders/impulse_tiles.wgsl");
pub const IMPULSE_TILES_GENERATE_WGSL: &str =
    include_str!("../../shaders/impulse_tiles_generate.wgsl");
pub const PLANE_TILED_WGSL: &str = include_str!("../../shaders/plane_tiled.wgsl");
pub const GRID_WGSL: &str = include_str!("../../shaders/grid.wgsl");
pub const GRID_BUFFERS_WGSL: &str = include_str!("../../shaders/grid_buffers.wgsl");
pub const GRID_TEXTURES_WGSL: &str = include_str!("../../shaders/grid_textures.wgsl");
pub const SAMPLES_WGSL: &str = include_str!("../../shaders/samples.wgsl");
pub const SURFACE_WGSL: &str = include_str!("../../shaders/surface.wgsl");
pub const SURFACE_FRAME_WGSL: &str = include_str!("../../shaders/surface_frame.wgsl");
pub const SURFACE_SETUP_FREE_WGSL: &str = include_str!("../../shaders/surface_setup_free.wgsl");
pub const SURFACE_SOLID_WGSL: &str = include_str!("../../shaders/surface_solid.wgsl");
pub const SURFACE_UV_WGSL: &str = include_str!("../../shaders/surface_uv.wgsl");
pub const SURFACE_LOBES_WGSL: &str = include_str!("../../shaders/surface_lobes.wgsl");

/// The plane pass's module: noise functions, colour maps, then the pass.
pub fn plane_module() -> String {
    [NOISE_WGSL, COLORMAP_WGSL, LOBES_WGSL, PLANE_WGSL].join("\n")
}

/// The plane pass's module reading the impulses from a window (storage buffers): the plane
/// module, the window's helpers, then the tiled fragment entry point.
pub fn plane_tiled_module() -> String {
    [
        NOISE_WGSL,
        COLORMAP_WGSL,
        LOBES_WGSL,
        PLANE_WGSL,
        IMPULSE_TILES_WGSL,
        PLANE_TILED_WGSL,
    ]
    .join("\n")
}

/// The compute module that makes a window's impulses.
pub fn impulse_tiles_generate_module() -> String {
    [NOISE_WGSL, IMPULSE_TILES_WGSL, IMPULSE_TILES_GENERATE_WGSL].join("\n")
}

/// The samples view's module (no noise functions).
pub fn samples_module() -> String {
    SAMPLES_WGSL.to_string()
}

/// The surface pass's module with the samples in storage buffers.
pub fn surface_module() -> String {
    surface_module_for(GridStorage::Buffers)
}

/// The surface pass's module: noise functions, colour maps, the grid and where its samples live,
/// the tangent frame, the three methods, their lobes, then the pass.
pub fn surface_module_for(storage: GridStorage) -> String {
    [
        NOISE_WGSL,
        COLORMAP_WGSL,
        GRID_WGSL,
        grid_storage_wgsl(storage),
        SURFACE_FRAME_WGSL,
        SURFACE_SETUP_FREE_WGSL,
        SURFACE_SOLID_WGSL,
        SURFACE_UV_WGSL,
        SURFACE_LOBES_WGSL,
        SURFACE_WGSL,
    ]
    .join("\n")
}

/// The grid's bindings and accessors for `storage`.
pub fn grid_storage_wgsl(storage: GridStorage) -> &'static str {
    match storage {
        GridStorage::Buffers => GRID_BUFFERS_WGSL,
        GridStorage::Textures => GRID_TEXTURES_WGSL,
    }
}

/// Every module the app builds, by name (the tests validate each through naga).
pub fn all_modules() -> Vec<(&'static str, String)> {
    vec![
        ("plane", plane_module()),
        ("plane (tiled)", plane_tiled_module()),
        ("impulse tiles", impulse_tiles_generate_module()),
        ("samples", samples_module()),
        ("surface", surface_module()),
        (
            "surface (textures)",
            surface_module_for(GridStorage::Textures),
        ),
    ]
}

/// Parses and validates a WGSL module with naga, as wgpu does before making a pipeline.
pub fn validate(source: &str) -> Result<naga::Module, String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    Ok(module)
}
