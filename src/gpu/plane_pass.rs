//! The plane pass: a fullscreen triangle whose fragments evaluate the 2D noise (shaders/plane.wgsl)
//! into a [`NoiseTarget`]. One small unit: pipeline, uniforms, bind group, draw.

use super::kernel_uniform::KernelShapeUniform;
use super::shaders;
use super::specialized::{PerKernel, kernel_constant};
use super::target::{COLOUR_FORMAT, NoiseTarget, RAW_FORMAT};
use crate::noise::kernel::FilteredKernel;
use crate::noise::plane::PlaneSetup;
use crate::noise::{Colormap, Kernel, Params, PlaneNoise, View, stats};
use wgpu::util::DeviceExt;

/// shaders/noise.wgsl `PlaneNoise`, field for field.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PlaneNoiseUniform {
    pub shape: KernelShapeUniform,
    pub filtered: FilteredKernel,
    pub unfiltered: FilteredKernel,
    pub exp_neg_mean: f32,
    pub seed: u32,
    pub output: u32,
    pub _pad: u32,
}

impl PlaneNoiseUniform {
    pub fn new(n: &PlaneNoise, setup: &PlaneSetup) -> Self {
        Self {
            shape: KernelShapeUniform::from(&n.shape),
            filtered: setup.filtered,
            unfiltered: setup.unfiltered,
            exp_neg_mean: n.exp_neg_mean,
            seed: n.seed,
            output: n.output.id(),
            _pad: 0,
        }
    }
}

/// shaders/plane.wgsl `PlaneView`: the view's cells (noise::plane::ViewCells) and the display.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PlaneViewUniform {
    pub base: [i32; 2],
    pub frac: [f32; 2],
    pub step: [f32; 4],
    pub three_sigma: f32,
    pub colormap: u32,
    pub split: u32,
    pub _pad: u32,
}

/// What one draw shows: the noise, the view of the plane, and the display mapping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneFrame {
    pub noise: PlaneNoise,
    pub view: View,
    /// 3σ of the unfiltered noise: filtered noise fades toward the mean, as a supersampled
    /// image does.
    pub three_sigma: f32,
    pub colormap: Colormap,
    /// The left half unfiltered, the right half filtered.
    pub compare: bool,
}

impl PlaneFrame {
    /// The frame for validated `params`, mapped with the σ of the kernel as truncated.
    pub fn new(params: &Params, view: View, colormap: Colormap) -> Self {
        Self {
            noise: PlaneNoise::new(params),
            view,
            three_sigma: (3.0 * stats::variance_truncated(params).sqrt()) as f32,
            colormap,
            compare: false,
        }
    }
}

pub struct PlanePass {
    module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    /// A pipeline per kernel (`specialized`), made when first drawn.
    pipelines: PerKernel<wgpu::RenderPipeline>,
    noise_buffer: wgpu::Buffer,
    view_buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl PlanePass {
    pub fn new(device: &wgpu::Device) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("plane.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::plane_module().into()),
        });
        let uniform_entry = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("plane"),
            entries: &[uniform_entry(0), uniform_entry(1)],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("plane"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let uniform = |label, size| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let noise_buffer = uniform(
            "plane noise",
            std::mem::size_of::<PlaneNoiseUniform>() as u64,
        );
        let view_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("plane view"),
            contents: bytemuck::bytes_of(&PlaneViewUniform::zeroed_view()),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("plane"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: noise_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: view_buffer.as_entire_binding(),
                },
            ],
        });
        Self {
            module,
            pipeline_layout,
            pipelines: PerKernel::default(),
            noise_buffer,
            view_buffer,
            bind_group,
        }
    }

    /// The pipeline with `kernel` fixed, made the first time it is drawn.
    fn pipeline(&self, device: &wgpu::Device, kernel: Kernel) -> &wgpu::RenderPipeline {
        self.pipelines.get(kernel, || {
            let (module, layout) = (&self.module, &self.pipeline_layout);
            let constants = [kernel_constant(kernel)];
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("plane"),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        ..Default::default()
                    },
                    targets: &[Some(RAW_FORMAT.into()), Some(COLOUR_FORMAT.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        })
    }

    /// Uploads the frame's uniforms for a draw into `target`.
    fn upload(&self, queue: &wgpu::Queue, target: &NoiseTarget, frame: &PlaneFrame) {
        let setup = frame.noise.setup(&frame.view, target.width, frame.compare);
        queue.write_buffer(
            &self.noise_buffer,
            0,
            bytemuck::bytes_of(&PlaneNoiseUniform::new(&frame.noise, &setup)),
        );
        let view = PlaneViewUniform {
            base: setup.cells.base,
            frac: setup.cells.frac,
            step: setup.cells.step,
            three_sigma: frame.three_sigma,
            colormap: frame.colormap.id(),
            split: setup.split,
            _pad: 0,
        };
        queue.write_buffer(&self.view_buffer, 0, bytemuck::bytes_of(&view));
    }

    /// Records the draw of the rows `band` (first, count) of `target`, clearing it first when
    /// `clear`.
    fn draw_band(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        pipeline: &wgpu::RenderPipeline,
        target: &NoiseTarget,
        band: (u32, u32),
        clear: bool,
    ) {
        let load = if clear {
            wgpu::LoadOp::Clear(wgpu::Color::BLACK)
        } else {
            wgpu::LoadOp::Load
        };
        let attachment = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load,
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("plane"),
            color_attachments: &[
                attachment(&target.raw_view),
                attachment(&target.colour_view),
            ],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_scissor_rect(0, band.0, target.width, band.1);
        pass.draw(0..3, 0..1);
    }

    /// Draws and submits, one submission per band of at most `MAX_BAND_PIXELS` (`bands`).
    pub fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &NoiseTarget,
        frame: &PlaneFrame,
    ) {
        self.upload(queue, target, frame);
        let pipeline = self.pipeline(device, frame.noise.shape.kernel);
        for (k, band) in super::target::bands(target.width, target.height).enumerate() {
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("plane"),
            });
            self.draw_band(&mut encoder, pipeline, target, band, k == 0);
            queue.submit([encoder.finish()]);
        }
    }
}

impl PlaneViewUniform {
    fn zeroed_view() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}
