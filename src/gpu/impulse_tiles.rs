//! The compute pass that makes the plane's impulses once per frame (shaders/
//! impulse_tiles_generate.wgsl, the twin of noise::plane_tiles::generate_tile): the window's
//! buffers (grown when a window needs more, kept while it fits), the uniform, and the bind group
//! the plane pass's tiled fragments read them through. A window already made for the same noise
//! is not made again.

use super::shaders;
use crate::noise::PlaneNoise;
use crate::noise::plane_tiles::{
    BUCKETS, IMPULSE_BYTES, MAX_TILE_BYTES, MAX_TILE_CELLS, TileWindow,
};
use std::sync::Mutex;

/// Invocations per workgroup of `generate_tiles`.
const WORKGROUP: u32 = 64;
// A window's cells fit one dimension of dispatch.
const _: () = assert!(MAX_TILE_CELLS / WORKGROUP as u64 <= 65_535);

/// shaders/impulse_tiles.wgsl `TileWindow`: the window and the noise's draws.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct TileUniform {
    pub origin: [i32; 2],
    pub size: [u32; 2],
    pub capacity: u32,
    pub seed: u32,
    pub exp_neg_mean: f32,
    pub _pad: u32,
}

impl TileUniform {
    pub fn new(window: &TileWindow, noise: &PlaneNoise) -> Self {
        Self {
            origin: window.origin,
            size: window.size,
            capacity: window.capacity,
            seed: noise.seed,
            exp_neg_mean: noise.exp_neg_mean,
            _pad: 0,
        }
    }
}

/// Whether a device can make and read windows: compute, and two storage buffers per stage
/// (WebGL2 has neither; its plane pass makes the impulses per pixel).
pub fn tiles_supported(limits: &wgpu::Limits) -> bool {
    limits.max_storage_buffers_per_shader_stage >= 2
        && limits.max_compute_workgroups_per_dimension > 0
        && limits.max_compute_invocations_per_workgroup >= WORKGROUP
}

/// The most bytes of impulses a window may take on a device.
pub fn max_window_bytes(limits: &wgpu::Limits) -> u64 {
    MAX_TILE_BYTES
        .min(limits.max_storage_buffer_binding_size)
        .min(limits.max_buffer_size)
}

/// The buffers of the largest window made so far and their two bind groups.
struct WindowBuffers {
    cells: u64,
    impulses: u64,
    bucket_ends: wgpu::Buffer,
    impulse_buffer: wgpu::Buffer,
    generate: wgpu::BindGroup,
    read: wgpu::BindGroup,
}

pub struct ImpulseTilesPass {
    pipeline: wgpu::ComputePipeline,
    generate_layout: wgpu::BindGroupLayout,
    /// Group 1 of shaders/plane_tiled.wgsl.
    pub read_layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    buffers: Mutex<Option<WindowBuffers>>,
    /// The window the buffers hold now.
    made: Mutex<Option<TileUniform>>,
}

fn layout(
    device: &wgpu::Device,
    stage: wgpu::ShaderStages,
    read_only: bool,
) -> wgpu::BindGroupLayout {
    let storage = |binding| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: stage,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let uniform = wgpu::BindGroupLayoutEntry {
        binding: 0,
        visibility: stage,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("impulse tiles"),
        entries: &[uniform, storage(1), storage(2)],
    })
}

impl ImpulseTilesPass {
    pub fn new(device: &wgpu::Device) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("impulse_tiles_generate.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::impulse_tiles_generate_module().into()),
        });
        let generate_layout = layout(device, wgpu::ShaderStages::COMPUTE, false);
        let read_layout = layout(device, wgpu::ShaderStages::FRAGMENT, true);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("impulse tiles"),
            bind_group_layouts: &[Some(&generate_layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("impulse tiles"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some("generate_tiles"),
            compilation_options: Default::default(),
            cache: None,
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("impulse tiles"),
            size: std::mem::size_of::<TileUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self {
            pipeline,
            generate_layout,
            read_layout,
            uniform,
            buffers: Mutex::new(None),
            made: Mutex::new(None),
        }
    }

    /// Buffers for `window`, grown (to the next power of two) when it needs more.
    fn ensure_buffers(&self, device: &wgpu::Device, window: &TileWindow) {
        let cells = window.cell_count() as u64;
        let impulses = cells * u64::from(window.capacity);
        let mut buffers = self.buffers.lock().unwrap_or_else(|e| e.into_inner());
        if buffers
            .as_ref()
            .is_some_and(|b| b.cells >= cells && b.impulses >= impulses)
        {
            return;
        }
        let cells = cells.next_power_of_two().max(1024);
        let impulses = impulses
            .next_power_of_two()
            .max(16 * 1024)
            .min(max_window_bytes(&device.limits()) / IMPULSE_BYTES);
        let storage = |label, size| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            })
        };
        let bucket_ends = storage(
            "impulse tiles: bucket ends",
            cells * (BUCKETS as u64 / 4) * 4,
        );
        let impulse_buffer = storage("impulse tiles: impulses", impulses * IMPULSE_BYTES);
        let group = |layout| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("impulse tiles"),
                layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: self.uniform.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: bucket_ends.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: impulse_buffer.as_entire_binding(),
                    },
                ],
            })
        };
        let generate = group(&self.generate_layout);
        let read = group(&self.read_layout);
        *buffers = Some(WindowBuffers {
            cells,
            impulses,
            bucket_ends,
            impulse_buffer,
            generate,
            read,
        });
        *self.made.lock().unwrap_or_else(|e| e.into_inner()) = None;
    }

    /// Records the making of `window`'s impulses for `noise` into `encoder`, unless the buffers
    /// hold them already; returns the bind group the tiled fragments read them through. The
    /// window must fit [`max_window_bytes`] (TileWindow::for_image checks it).
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        window: &TileWindow,
        noise: &PlaneNoise,
    ) -> wgpu::BindGroup {
        self.ensure_buffers(device, window);
        let uniform = TileUniform::new(window, noise);
        let buffers = self.buffers.lock().unwrap_or_else(|e| e.into_inner());
        let buffers = buffers.as_ref().expect("made above");
        let mut made = self.made.lock().unwrap_or_else(|e| e.into_inner());
        if *made != Some(uniform) {
            queue.write_buffer(&self.uniform, 0, bytemuck::bytes_of(&uniform));
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("impulse tiles"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &buffers.generate, &[]);
            let groups = (window.cell_count() as u32).div_ceil(WORKGROUP);
            pass.dispatch_workgroups(groups, 1, 1);
            *made = Some(uniform);
        }
        buffers.read.clone()
    }

    /// The buffers (bucket ends, impulses), for the tests that read them back.
    pub fn buffers(&self) -> Option<(wgpu::Buffer, wgpu::Buffer)> {
        let buffers = self.buffers.lock().unwrap_or_else(|e| e.into_inner());
        buffers
            .as_ref()
            .map(|b| (b.bucket_ends.clone(), b.impulse_buffer.clone()))
    }
}
