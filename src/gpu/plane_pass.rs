//! The plane pass: a fullscreen triangle whose fragments evaluate the 2D noise (shaders/plane.wgsl)
//! into a [`NoiseTarget`]. One small unit: pipelines, uniforms, bind groups, draw. Where the device
//! has compute, the impulses of the cells the image needs are made once per frame first
//! (gpu/impulse_tiles.rs) and the fragments read them (shaders/plane_tiled.wgsl); elsewhere
//! (WebGL2), or for a window too big for its budget, each fragment makes its own.

use super::impulse_tiles::{ImpulseTilesPass, max_window_bytes, tiles_supported};
use super::kernel_uniform::KernelShapeUniform;
use super::shaders;
use super::specialized::{PerKernel, kernel_constant};
use super::target::{COLOUR_FORMAT, NoiseTarget, RAW_FORMAT};
use crate::noise::kernel::FilteredKernel;
use crate::noise::lobes::MAX_LOBES;
use crate::noise::plane::PlaneSetup;
use crate::noise::plane_tiles::{PlaneImpulses, TileWindow, slot_capacity};
use crate::noise::{Colormap, Kernel, Params, PlaneNoise, View, stats};
use std::sync::OnceLock;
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

/// shaders/lobes.wgsl `Lobe`: one lobe's kernel, filtered by the view and not, and its alias
/// column (noise/lobes.rs `AliasTable`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LobeUniform {
    pub shape: KernelShapeUniform,
    pub filtered: FilteredKernel,
    pub unfiltered: FilteredKernel,
    pub keep: f32,
    pub alias_lobe: u32,
    pub _pad: [u32; 2],
}

/// shaders/lobes.wgsl `LobeTable`: `count` 1 for the one-lobe path.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LobeTableUniform {
    pub count: u32,
    pub _pad: [u32; 3],
    pub lobes: [LobeUniform; MAX_LOBES],
}

impl LobeTableUniform {
    pub fn new(n: &PlaneNoise, setup: &PlaneSetup) -> Self {
        let l = &n.lobes;
        Self {
            count: l.count,
            _pad: [0; 3],
            lobes: std::array::from_fn(|i| LobeUniform {
                shape: KernelShapeUniform::from(&l.shapes[i]),
                filtered: setup.lobes_filtered[i],
                unfiltered: setup.lobes_unfiltered[i],
                keep: l.pick.keep[i],
                alias_lobe: l.pick.alias_lobe[i],
                _pad: [0; 2],
            }),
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
    /// noise::plane_light::PlaneLight: the bump's slope, the unit light and 1 / the flat light.
    pub slope: f32,
    pub light: [f32; 4],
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
    /// Where the pixels get their impulses.
    pub impulses: PlaneImpulses,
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
            impulses: PlaneImpulses::PerPixel,
        }
    }
}

/// How the pass compiles the noise; the same noise either way. The benchmarks draw with each to
/// measure what it saves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlaneOptions {
    /// One pipeline per kernel, the kernel fixed at compilation (gpu/specialized.rs), instead of
    /// one that branches on the uniform's kernel.
    pub specialized: bool,
}

impl Default for PlaneOptions {
    fn default() -> Self {
        Self { specialized: true }
    }
}

/// One entry point's pipelines: one per kernel (`specialized`), and the one that reads the kernel
/// from the uniform (`specialized` off), each made when first drawn.
#[derive(Default)]
struct Pipelines {
    per_kernel: PerKernel<wgpu::RenderPipeline>,
    any_kernel: OnceLock<wgpu::RenderPipeline>,
}

/// The unlit entry point and the lit one (a bump or the shading shown: the noise's gradient
/// summed beside it). Their own pipelines, so the unlit one carries no gradient code: a software
/// renderer's 1024² frame took 10 to 30 % longer with the lit path behind a uniform's branch.
const ENTRIES: [(&str, &str); 2] = [("fs_main", "fs_lit"), ("fs_tiled", "fs_tiled_lit")];

/// The tiled path: the compute pass, the tiled module and its pipelines (unlit, lit).
struct TiledPath {
    tiles: ImpulseTilesPass,
    module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    pipelines: [Pipelines; 2],
}

pub struct PlanePass {
    options: PlaneOptions,
    module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    /// The per-pixel path's pipelines, unlit and lit.
    pipelines: [Pipelines; 2],
    /// Whether the device has compute and storage buffers (WebGL2 has neither).
    tiles_supported: bool,
    /// Made when a frame first asks for its impulses per frame.
    tiled: OnceLock<TiledPath>,
    /// Group 0: the noise, view and lobe table uniforms.
    layout: wgpu::BindGroupLayout,
    noise_buffer: wgpu::Buffer,
    view_buffer: wgpu::Buffer,
    lobes_buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// A render pipeline of the plane's targets with `constants` for its fragment `entry_point`.
fn make_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    entry_point: &str,
    constants: &[(&str, f64)],
) -> wgpu::RenderPipeline {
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
            entry_point: Some(entry_point),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants,
                ..Default::default()
            },
            targets: &[Some(RAW_FORMAT.into()), Some(COLOUR_FORMAT.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl PlanePass {
    /// The pass with every saving the device allows.
    pub fn new(device: &wgpu::Device) -> Self {
        Self::with_options(device, PlaneOptions::default())
    }

    /// The pass compiled as `options` say.
    pub fn with_options(device: &wgpu::Device, options: PlaneOptions) -> Self {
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
            entries: &[uniform_entry(0), uniform_entry(1), uniform_entry(2)],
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
        let lobes_buffer = uniform(
            "plane lobes",
            std::mem::size_of::<LobeTableUniform>() as u64,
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
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: lobes_buffer.as_entire_binding(),
                },
            ],
        });
        Self {
            options,
            module,
            pipeline_layout,
            pipelines: Default::default(),
            tiles_supported: tiles_supported(&device.limits()),
            tiled: OnceLock::new(),
            layout,
            noise_buffer,
            view_buffer,
            lobes_buffer,
            bind_group,
        }
    }

    /// The tiled path, made the first time a frame takes it.
    fn tiled_path(&self, device: &wgpu::Device) -> &TiledPath {
        self.tiled.get_or_init(|| {
            let tiles = ImpulseTilesPass::new(device);
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("plane (tiled)"),
                bind_group_layouts: &[Some(&self.layout), Some(&tiles.read_layout)],
                immediate_size: 0,
            });
            TiledPath {
                module: device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some("plane_tiled.wgsl"),
                    source: wgpu::ShaderSource::Wgsl(shaders::plane_tiled_module().into()),
                }),
                tiles,
                pipeline_layout,
                pipelines: Default::default(),
            }
        })
    }

    /// The pipeline for `kernel` (fixed in it where `specialized`), per pixel or `tiled`, unlit
    /// or `lit`, made the first time it is drawn.
    fn pipeline(
        &self,
        device: &wgpu::Device,
        kernel: Kernel,
        tiled: bool,
        lit: bool,
    ) -> &wgpu::RenderPipeline {
        let (module, layout, pipelines) = match tiled {
            true => {
                let t = self.tiled_path(device);
                (&t.module, &t.pipeline_layout, &t.pipelines)
            }
            false => (&self.module, &self.pipeline_layout, &self.pipelines),
        };
        let pipelines = &pipelines[usize::from(lit)];
        let entries = ENTRIES[usize::from(tiled)];
        let entry = if lit { entries.1 } else { entries.0 };
        if self.options.specialized {
            pipelines.per_kernel.get(kernel, || {
                make_pipeline(device, module, layout, entry, &[kernel_constant(kernel)])
            })
        } else {
            (pipelines.any_kernel).get_or_init(|| make_pipeline(device, module, layout, entry, &[]))
        }
    }

    /// The window of cells a compute pass makes for `frame` in a `width` × `height` target, or
    /// why the pixels make their own impulses in this draw.
    pub fn tile_window(
        &self,
        device: &wgpu::Device,
        frame: &PlaneFrame,
        width: u32,
        height: u32,
    ) -> Result<TileWindow, String> {
        if frame.impulses == PlaneImpulses::PerPixel {
            return Err("per-pixel chosen".into());
        }
        if !self.tiles_supported {
            return Err("this GPU path has no compute shaders (WebGL2)".into());
        }
        if frame.noise.lobes.count > 1 {
            return Err("several lobes: each pixel makes its own impulses".into());
        }
        let cells = frame.noise.view_cells(&frame.view);
        let capacity = slot_capacity(frame.noise.exp_neg_mean);
        TileWindow::for_image(
            &cells,
            width,
            height,
            capacity,
            max_window_bytes(&device.limits()),
        )
    }

    /// The compute pass of the tiled path, for the tests that read its buffers.
    pub fn impulse_tiles(&self) -> Option<&ImpulseTilesPass> {
        self.tiled.get().map(|t| &t.tiles)
    }

    /// Uploads the frame's uniforms for a draw into `target`.
    fn upload(&self, queue: &wgpu::Queue, target: &NoiseTarget, frame: &PlaneFrame) {
        let setup = frame.noise.setup(&frame.view, target.width, frame.compare);
        queue.write_buffer(
            &self.noise_buffer,
            0,
            bytemuck::bytes_of(&PlaneNoiseUniform::new(&frame.noise, &setup)),
        );
        queue.write_buffer(
            &self.lobes_buffer,
            0,
            bytemuck::bytes_of(&LobeTableUniform::new(&frame.noise, &setup)),
        );
        let view = PlaneViewUniform {
            base: setup.cells.base,
            frac: setup.cells.frac,
            step: setup.cells.step,
            three_sigma: frame.three_sigma,
            colormap: frame.colormap.id(),
            split: setup.split,
            slope: frame.noise.light.slope,
            light: {
                let l = &frame.noise.light;
                [l.light[0], l.light[1], l.light[2], l.flat]
            },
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
        tiles: Option<&wgpu::BindGroup>,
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
        if let Some(tiles) = tiles {
            pass.set_bind_group(1, tiles, &[]);
        }
        pass.set_scissor_rect(0, band.0, target.width, band.1);
        pass.draw(0..3, 0..1);
    }

    /// Draws and submits, one submission per band of at most `MAX_BAND_PIXELS`, fewer where the
    /// cells hold more impulses than the reference demo's (`bands_for_impulses`: a table of
    /// lobes visits the widest lobe's cells); the window's impulses made first, in the first
    /// submission, where the tiled path takes the frame.
    pub fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &NoiseTarget,
        frame: &PlaneFrame,
    ) {
        self.upload(queue, target, frame);
        let window = self
            .tile_window(device, frame, target.width, target.height)
            .ok();
        let kernel = frame.noise.shape.kernel;
        let lit = frame.noise.light.wants_gradient(frame.noise.output);
        let pipeline = self.pipeline(device, kernel, window.is_some(), lit);
        let mut tiles = None;
        let impulses_per_cell = -frame.noise.exp_neg_mean.ln();
        let bands =
            super::target::bands_for_impulses(target.width, target.height, impulses_per_cell);
        for (k, band) in bands.enumerate() {
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("plane"),
            });
            if let (Some(window), 0) = (&window, k) {
                let made = &self.tiled_path(device).tiles;
                tiles = Some(made.prepare(device, queue, &mut encoder, window, &frame.noise));
            }
            self.draw_band(&mut encoder, pipeline, target, band, k == 0, tiles.as_ref());
            queue.submit([encoder.finish()]);
        }
    }
}

impl PlaneViewUniform {
    fn zeroed_view() -> Self {
        bytemuck::Zeroable::zeroed()
    }
}
