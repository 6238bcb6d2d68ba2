//! The Poisson-disk samples and their lookup grid on the GPU (shaders/grid.wgsl reads them):
//! in storage buffers, or in data textures where a device has none (WebGL2). Checked against
//! the device's limits: every device caps the size of one binding or texture.

use crate::sampling::{Grid, GridSample};
use wgpu::util::DeviceExt;

/// shaders/grid.wgsl `GridInfo`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GridUniform {
    pub origin: [f32; 3],
    pub cell_size: f32,
    pub dims: [u32; 3],
    pub sample_count: u32,
    /// Texels per row of the data textures (GridStorage::Textures).
    pub texture_width: u32,
    pub _pad: [u32; 3],
}

/// Where the samples live on the GPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridStorage {
    /// Storage buffers (shaders/grid_buffers.wgsl): WebGPU, Vulkan, Metal, DX12.
    Buffers,
    /// Data textures read with textureLoad (shaders/grid_textures.wgsl): WebGL2.
    Textures,
}

impl GridStorage {
    /// Buffers where the device binds enough of them, else textures.
    pub fn for_limits(limits: &wgpu::Limits) -> Self {
        if storage_supported(limits) {
            GridStorage::Buffers
        } else {
            GridStorage::Textures
        }
    }
}

pub struct SampleBuffers {
    pub layout: wgpu::BindGroupLayout,
    pub bind_group: wgpu::BindGroup,
    pub sample_count: u32,
}

/// The layout of shaders/grid.wgsl's group with buffers: the uniform and the three arrays.
pub fn grid_layout(device: &wgpu::Device, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayout {
    grid_layout_for(device, visibility, GridStorage::Buffers)
}

/// The layout of shaders/grid.wgsl's group: the uniform and the three arrays, as buffers or
/// textures.
pub fn grid_layout_for(
    device: &wgpu::Device,
    visibility: wgpu::ShaderStages,
    kind: GridStorage,
) -> wgpu::BindGroupLayout {
    let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty,
        count: None,
    };
    let storage = wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only: true },
        has_dynamic_offset: false,
        min_binding_size: None,
    };
    let uniform = wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset: false,
        min_binding_size: None,
    };
    let texture = |sample_type| wgpu::BindingType::Texture {
        sample_type,
        view_dimension: wgpu::TextureViewDimension::D2,
        multisampled: false,
    };
    let uint = texture(wgpu::TextureSampleType::Uint);
    let float = texture(wgpu::TextureSampleType::Float { filterable: false });
    let arrays = match kind {
        GridStorage::Buffers => [storage, storage, storage],
        GridStorage::Textures => [uint, float, uint],
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("grid"),
        entries: &[
            entry(0, uniform),
            entry(1, arrays[0]),
            entry(2, arrays[1]),
            entry(3, arrays[2]),
        ],
    })
}

/// Storage buffers the samples need in one shader stage (the cell starts, points, attributes).
const STORAGE_BUFFERS_NEEDED: u32 = 3;

/// Why storage buffers cannot be used on a device that has none (WebGL2: the surface pass then
/// keeps its samples in textures).
pub const NO_STORAGE_MESSAGE: &str =
    "this GPU path (WebGL2) has no storage buffers for the samples";

/// Whether the device can bind the samples at all (WebGL2 cannot).
pub fn storage_supported(limits: &wgpu::Limits) -> bool {
    limits.max_storage_buffers_per_shader_stage >= STORAGE_BUFFERS_NEEDED
}

/// The width of the data textures on a device: element k is texel (k % width, k / width).
pub fn texture_width(limits: &wgpu::Limits) -> u32 {
    limits.max_texture_dimension_2d.min(4096)
}

/// Whether `grid` fits this device in `storage`; the message says why not.
pub fn check_fits_as(
    limits: &wgpu::Limits,
    grid: &Grid,
    storage: GridStorage,
) -> Result<(), String> {
    if storage == GridStorage::Textures {
        let width = u64::from(texture_width(limits));
        let rows = |n: usize| (n.max(1) as u64).div_ceil(width);
        let max = u64::from(limits.max_texture_dimension_2d);
        for (what, n) in [
            ("samples", grid.samples.len()),
            ("grid cells", grid.cell_start.len()),
        ] {
            if rows(n) > max {
                return Err(format!(
                    "the {n} {what} need a {width} × {} data texture, more than this GPU's {max} × {max}; use a larger radius",
                    rows(n)
                ));
            }
        }
        return Ok(());
    }
    check_fits(limits, grid)
}

/// Whether `grid` fits this device in storage buffers; the message says why not.
pub fn check_fits(limits: &wgpu::Limits, grid: &Grid) -> Result<(), String> {
    if !storage_supported(limits) {
        return Err(NO_STORAGE_MESSAGE.into());
    }
    let samples = (grid.samples.len().max(1) * 16) as u64;
    let cells = (grid.cell_start.len() * 4) as u64;
    let max = limits.max_storage_buffer_binding_size;
    for (what, size) in [("samples", samples), ("grid cells", cells)] {
        if size > max {
            return Err(format!(
                "the {what} take {:.1} MB, more than this GPU's {:.1} MB per buffer; use a larger radius",
                size as f64 / 1e6,
                max as f64 / 1e6
            ));
        }
    }
    Ok(())
}

/// A 2D data texture holding `data` (elements of `T`, texel format `format`) row after row,
/// `width` texels a row, the last row padded with zeros.
fn data_texture<T: bytemuck::Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    data: &[T],
    width: u32,
    format: wgpu::TextureFormat,
) -> wgpu::TextureView {
    let rows = (data.len().max(1) as u32).div_ceil(width);
    let mut padded = data.to_vec();
    padded.resize((width * rows) as usize, bytemuck::Zeroable::zeroed());
    let texture = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width,
                height: rows,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        bytemuck::cast_slice(&padded),
    );
    texture.create_view(&Default::default())
}

impl SampleBuffers {
    /// Uploads `grid` to storage buffers, refusing what the device cannot hold.
    pub fn upload(
        device: &wgpu::Device,
        layout: wgpu::BindGroupLayout,
        grid: &Grid,
    ) -> Result<Self, String> {
        Self::upload_buffers(device, layout, grid)
    }

    /// Uploads `grid` as `storage` says (textures need the queue), refusing what the device
    /// cannot hold.
    pub fn upload_as(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: wgpu::BindGroupLayout,
        grid: &Grid,
        storage: GridStorage,
    ) -> Result<Self, String> {
        match storage {
            GridStorage::Buffers => Self::upload_buffers(device, layout, grid),
            GridStorage::Textures => Self::upload_textures(device, queue, layout, grid),
        }
    }

    fn upload_textures(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: wgpu::BindGroupLayout,
        grid: &Grid,
    ) -> Result<Self, String> {
        let limits = device.limits();
        check_fits_as(&limits, grid, GridStorage::Textures)?;
        let width = texture_width(&limits);
        let info = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("grid info"),
            contents: bytemuck::bytes_of(&grid_uniform(grid, width)),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let (points, attrs) = split_samples(grid);
        let cell_start = data_texture(
            device,
            queue,
            "grid cell_start",
            &grid.cell_start,
            width,
            wgpu::TextureFormat::R32Uint,
        );
        let points = data_texture(
            device,
            queue,
            "grid points",
            &points,
            width,
            wgpu::TextureFormat::Rgba32Float,
        );
        let attrs = data_texture(
            device,
            queue,
            "grid attrs",
            &attrs,
            width,
            wgpu::TextureFormat::Rg32Uint,
        );
        let bind_group = grid_bind_group(
            device,
            &layout,
            &info,
            [
                wgpu::BindingResource::TextureView(&cell_start),
                wgpu::BindingResource::TextureView(&points),
                wgpu::BindingResource::TextureView(&attrs),
            ],
        );
        Ok(Self {
            layout,
            bind_group,
            sample_count: grid.samples.len() as u32,
        })
    }

    fn upload_buffers(
        device: &wgpu::Device,
        layout: wgpu::BindGroupLayout,
        grid: &Grid,
    ) -> Result<Self, String> {
        check_fits(&device.limits(), grid)?;
        let uniform = grid_uniform(grid, 0);
        let make = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let info = make(
            "grid info",
            bytemuck::bytes_of(&uniform),
            wgpu::BufferUsages::UNIFORM,
        );
        let cell_start = make(
            "grid cell_start",
            bytemuck::cast_slice(&grid.cell_start),
            wgpu::BufferUsages::STORAGE,
        );
        let (points, attrs) = split_samples(grid);
        let points = make(
            "grid points",
            bytemuck::cast_slice(&points),
            wgpu::BufferUsages::STORAGE,
        );
        let attrs = make(
            "grid attrs",
            bytemuck::cast_slice(&attrs),
            wgpu::BufferUsages::STORAGE,
        );
        let bind_group = grid_bind_group(
            device,
            &layout,
            &info,
            [
                cell_start.as_entire_binding(),
                points.as_entire_binding(),
                attrs.as_entire_binding(),
            ],
        );
        Ok(Self {
            layout,
            bind_group,
            sample_count: grid.samples.len() as u32,
        })
    }
}

fn grid_uniform(grid: &Grid, texture_width: u32) -> GridUniform {
    GridUniform {
        origin: grid.origin,
        cell_size: grid.cell_size,
        dims: grid.dims,
        sample_count: grid.samples.len() as u32,
        texture_width,
        _pad: [0; 3],
    }
}

/// The samples split so the search reads 16 bytes a sample (shaders/grid.wgsl): points
/// (position, weight) and attributes (orientation bits, id). A binding may not be empty: an
/// empty sample set gives one zeroed sample, never visited.
fn split_samples(grid: &Grid) -> (Vec<[f32; 4]>, Vec<[u32; 2]>) {
    let padding = [bytemuck::Zeroable::zeroed()];
    let samples: &[GridSample] = if grid.samples.is_empty() {
        &padding
    } else {
        &grid.samples
    };
    (
        samples
            .iter()
            .map(|s| [s.position[0], s.position[1], s.position[2], s.weight])
            .collect(),
        samples
            .iter()
            .map(|s| [s.orientation.to_bits(), s.id])
            .collect(),
    )
}

/// The grid's bind group: its uniform at binding 0, the three arrays (buffers or textures) at
/// 1 to 3.
fn grid_bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    info: &wgpu::Buffer,
    arrays: [wgpu::BindingResource<'_>; 3],
) -> wgpu::BindGroup {
    let [a, b, c] = arrays;
    let entry = |binding, resource| wgpu::BindGroupEntry { binding, resource };
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("grid"),
        layout,
        entries: &[
            entry(0, info.as_entire_binding()),
            entry(1, a),
            entry(2, b),
            entry(3, c),
        ],
    })
}
