//! The Poisson-disk samples and their lookup grid in GPU storage buffers (shaders/grid.wgsl
//! reads them). Checked against the device's limits: WebGL2 has no storage buffers at all, and
//! every device caps the size of one binding.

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
}

pub struct SampleBuffers {
    pub layout: wgpu::BindGroupLayout,
    pub bind_group: wgpu::BindGroup,
    pub sample_count: u32,
}

/// The layout of shaders/grid.wgsl's group: the uniform and the two storage arrays.
pub fn grid_layout(device: &wgpu::Device, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayout {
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
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("grid"),
        entries: &[
            entry(0, uniform),
            entry(1, storage),
            entry(2, storage),
            entry(3, storage),
        ],
    })
}

/// Storage buffers the samples need in one shader stage (the cell starts, points, attributes).
const STORAGE_BUFFERS_NEEDED: u32 = 3;

/// What the surface mode says where there are no storage buffers.
pub const NO_STORAGE_MESSAGE: &str =
    "The surface mode needs WebGPU: this GPU path (WebGL2) has no storage buffers for the samples.";

/// Whether the device can bind the samples at all (WebGL2 cannot).
pub fn storage_supported(limits: &wgpu::Limits) -> bool {
    limits.max_storage_buffers_per_shader_stage >= STORAGE_BUFFERS_NEEDED
}

/// Whether `grid` fits this device; the message says why not.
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

impl SampleBuffers {
    /// Uploads `grid`, refusing what the device cannot hold.
    pub fn upload(
        device: &wgpu::Device,
        layout: wgpu::BindGroupLayout,
        grid: &Grid,
    ) -> Result<Self, String> {
        check_fits(&device.limits(), grid)?;
        let uniform = GridUniform {
            origin: grid.origin,
            cell_size: grid.cell_size,
            dims: grid.dims,
            sample_count: grid.samples.len() as u32,
        };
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
        // Split so the search reads 16 bytes a sample (shaders/grid.wgsl). A binding may not be
        // empty: an empty sample set uploads one zeroed sample, never visited.
        let padding = [bytemuck::Zeroable::zeroed()];
        let samples: &[GridSample] = if grid.samples.is_empty() {
            &padding
        } else {
            &grid.samples
        };
        let points: Vec<[f32; 4]> = samples
            .iter()
            .map(|s| [s.position[0], s.position[1], s.position[2], s.weight])
            .collect();
        let attrs: Vec<[u32; 2]> = samples
            .iter()
            .map(|s| [s.orientation.to_bits(), s.id])
            .collect();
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
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("grid"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: info.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: cell_start.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: points.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: attrs.as_entire_binding(),
                },
            ],
        });
        Ok(Self {
            layout,
            bind_group,
            sample_count: grid.samples.len() as u32,
        })
    }
}
