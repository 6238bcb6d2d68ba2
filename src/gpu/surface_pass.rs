//! The surface pass: a mesh drawn with the orbit camera, each fragment evaluating the setup-free
//! surface noise (shaders/surface.wgsl) from the samples' storage buffers, into raw values
//! (R32Float, NaN where no surface is hit) and their lit colour-mapped view.

use super::camera::OrbitCamera;
use super::kernel_uniform::KernelShapeUniform;
use super::sample_buffers::{GridStorage, SampleBuffers, grid_layout_for};
use super::shaders;
use super::specialized::{PerKernel, kernel_constant};
pub use super::surface_mesh::SurfaceVertex;
use super::surface_mesh::{MeshBuffers, MeshUpload};
use super::target::{
    COLOUR_FORMAT, DEPTH_FORMAT, NoiseTarget, RAW_FORMAT, cleared_depth, depth_test, texture_2d,
};
use super::uniform::UniformBinding;
use crate::noise::lobes::MAX_LOBES;
use crate::noise::params::Method;
use crate::noise::surface::{Lookup, MAX_VISITS, SurfaceLobes, SurfaceNoise};
use crate::noise::{Colormap, Kernel};
use crate::sampling::Grid;

/// shaders/surface.wgsl `SurfaceUniform`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SurfaceUniform {
    pub view_proj: [[f32; 4]; 4],
    pub eye: [f32; 4],
    pub direction: [f32; 4],
    /// The direction's guide tensor (`direction_guide`): (xx, yy, zz) and (xy, xz, yz).
    pub direction_guide_diag: [f32; 4],
    pub direction_guide_off: [f32; 4],
    pub shape: KernelShapeUniform,
    pub three_sigma: f32,
    pub dot_radius: f32,
    pub reach: f32,
    pub falloff: u32,
    pub colormap: u32,
    pub max_visits: u32,
    pub show_samples: u32,
    pub output: u32,
    pub split: u32,
    pub orientation: u32,
    pub method: u32,
    pub versus: u32,
    pub versus_split: u32,
    pub versus_three_sigma: f32,
    pub uv_scale: f32,
    pub exp_neg_mean: f32,
    pub seed: u32,
    pub solid_reach: f32,
    /// The bump's bump / σ ([`bump_slope`]), and the versus half's by its own σ.
    pub slope: f32,
    pub versus_slope: f32,
    /// The light in the view's frame (`Params::light`; the shader turns it with the camera).
    pub light: [f32; 4],
}

/// bump / σ with σ = three_sigma / 3, the σ the view is normalized by; 0 where σ is not positive.
pub fn bump_slope(bump: f32, three_sigma: f32) -> f32 {
    if three_sigma > 0.0 {
        3.0 * bump / three_sigma
    } else {
        0.0
    }
}

impl SurfaceUniform {
    /// The uniform block for `frame` drawn into a `width` × `height` target.
    pub fn new(frame: &SurfaceFrame, width: u32, height: u32) -> Self {
        let n = &frame.noise;
        let (view_proj, _, _) = frame.camera.matrices(width as f32 / height as f32);
        let eye = frame.camera.eye();
        let g = crate::noise::surface::direction_guide(n.direction);
        let versus_three_sigma = frame.versus.map_or(frame.three_sigma, |v| v.1);
        Self {
            view_proj,
            eye: [eye.x, eye.y, eye.z, 0.0],
            direction: [n.direction[0], n.direction[1], n.direction[2], 0.0],
            direction_guide_diag: [g[0], g[1], g[2], 0.0],
            direction_guide_off: [g[3], g[4], g[5], 0.0],
            shape: KernelShapeUniform::from(&n.shape),
            three_sigma: frame.three_sigma,
            dot_radius: frame.show_samples.unwrap_or(0.0),
            reach: n.reach(),
            falloff: n.falloff.id(),
            colormap: frame.colormap.id(),
            max_visits: MAX_VISITS,
            show_samples: u32::from(frame.show_samples.is_some()),
            output: n.output.id(),
            split: if frame.compare { width / 2 } else { 0 },
            orientation: n.orientation.id(),
            method: n.method.id(),
            versus: frame.versus.map_or(n.method, |v| v.0).id(),
            versus_split: if frame.versus.is_some() { width / 2 } else { 0 },
            versus_three_sigma,
            uv_scale: n.uv_scale,
            exp_neg_mean: n.exp_neg_mean,
            seed: n.seed,
            solid_reach: n.solid_reach(),
            slope: bump_slope(n.bump, frame.three_sigma),
            versus_slope: bump_slope(n.bump, versus_three_sigma),
            light: [n.light[0], n.light[1], n.light[2], 0.0],
        }
    }
}

/// shaders/surface_lobes.wgsl `SurfaceLobe`: a lobe's kernel, gain, variance share and alias
/// column (noise/surface/lobes.rs `SurfaceLobes`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SurfaceLobeUniform {
    pub shape: KernelShapeUniform,
    pub gain: f32,
    pub variance_share: f32,
    pub keep: f32,
    pub alias_lobe: u32,
}

/// shaders/surface_lobes.wgsl `SurfaceLobeTable`: `count` 1 for the one-lobe noise.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SurfaceLobeTableUniform {
    pub count: u32,
    pub slab: f32,
    pub circle: f32,
    pub exp_neg_mean: f32,
    pub lobes: [SurfaceLobeUniform; MAX_LOBES],
}

impl SurfaceLobeTableUniform {
    pub fn new(l: &SurfaceLobes) -> Self {
        let t = &l.table;
        Self {
            count: t.count,
            slab: l.slab,
            circle: l.circle,
            exp_neg_mean: l.exp_neg_mean,
            lobes: std::array::from_fn(|i| SurfaceLobeUniform {
                shape: KernelShapeUniform::from(&t.shapes[i]),
                gain: l.gain[i],
                variance_share: t.variance_share[i],
                keep: t.pick.keep[i],
                alias_lobe: t.pick.alias_lobe[i],
            }),
        }
    }
}

/// The group-0 buffers' sizes: the surface uniform (binding 0) and the lobe table (binding 1).
pub const UNIFORM_SIZES: [u64; 2] = [
    std::mem::size_of::<SurfaceUniform>() as u64,
    std::mem::size_of::<SurfaceLobeTableUniform>() as u64,
];

/// What one draw shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceFrame {
    pub noise: SurfaceNoise,
    pub camera: OrbitCamera,
    pub three_sigma: f32,
    pub colormap: Colormap,
    /// Marks the samples near the surface with dots of this radius (object units), if set.
    pub show_samples: Option<f32>,
    /// The left half unfiltered, the right half filtered.
    pub compare: bool,
    /// The left half by this method, normalized by this 3σ (None: all of it by `noise.method`).
    pub versus: Option<(Method, f32)>,
}

impl SurfaceFrame {
    /// `noise` seen by `camera`, normalized by `three_sigma`: grey, the whole view filtered and by
    /// one method, no samples marked.
    pub fn new(noise: SurfaceNoise, camera: OrbitCamera, three_sigma: f32) -> Self {
        Self {
            noise,
            camera,
            three_sigma,
            colormap: Colormap::Gray,
            show_samples: None,
            compare: false,
            versus: None,
        }
    }
}

/// The raw and colour targets plus depth.
pub struct SurfaceTarget {
    pub noise: NoiseTarget,
    depth_view: wgpu::TextureView,
}

impl SurfaceTarget {
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let noise = NoiseTarget::new(device, width, height);
        let depth = texture_2d(
            device,
            "surface depth",
            [noise.width, noise.height],
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        Self {
            depth_view: depth.create_view(&Default::default()),
            noise,
        }
    }
}

pub struct SurfacePass {
    module: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    options: LookupOptions,
    /// A pipeline per kernel (`specialized`), made when first drawn; [lobes][lit]: [0] for one
    /// lobe, [1] for a table of several (`SURFACE_LOBES`), so a table's code never slows the
    /// one-lobe draw, and likewise unlit or lit (`SURFACE_LIT`: a bump, or the shading shown).
    pipelines: [[PerKernel<wgpu::RenderPipeline>; 2]; 2],
    uniform: UniformBinding,
    grid_layout: wgpu::BindGroupLayout,
    storage: GridStorage,
    mesh: Option<MeshBuffers>,
    samples: Option<SampleBuffers>,
}

/// How the pass's fragments find their samples: the row walk (the default), or for the
/// benchmarks' baselines the first cell walk, with or without the support's test before a
/// sample's attributes are read, or every sample (no grid).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LookupOptions {
    pub lookup: Lookup,
    pub use_grid: bool,
    pub support_pretest: bool,
}

impl Default for LookupOptions {
    fn default() -> Self {
        Self {
            lookup: Lookup::Rows,
            use_grid: true,
            support_pretest: true,
        }
    }
}

impl SurfacePass {
    pub fn new(device: &wgpu::Device) -> Self {
        Self::with_options(device, LookupOptions::default())
    }

    /// The pass with another lookup (the benchmarks' baselines). The samples go to storage
    /// buffers where the device has them, else to textures.
    pub fn with_options(device: &wgpu::Device, options: LookupOptions) -> Self {
        let storage = GridStorage::for_limits(&device.limits());
        Self::build(device, options, storage)
    }

    /// The pass with its samples in `storage` (the tests run the textures' path natively too).
    pub fn with_storage(device: &wgpu::Device, storage: GridStorage) -> Self {
        Self::build(device, LookupOptions::default(), storage)
    }

    fn build(device: &wgpu::Device, options: LookupOptions, storage: GridStorage) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("surface.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::surface_module_for(storage).into()),
        });
        let uniform = UniformBinding::with_sizes(
            device,
            "surface",
            wgpu::ShaderStages::VERTEX_FRAGMENT,
            &UNIFORM_SIZES,
        );
        let grid_layout = grid_layout_for(device, wgpu::ShaderStages::FRAGMENT, storage);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("surface"),
            bind_group_layouts: &[Some(&uniform.layout), Some(&grid_layout)],
            immediate_size: 0,
        });
        Self {
            module,
            pipeline_layout,
            options,
            pipelines: Default::default(),
            uniform,
            grid_layout,
            storage,
            mesh: None,
            samples: None,
        }
    }

    /// The pipeline with `kernel` fixed (`specialized`), for a table of lobes or not, lit or
    /// not, made the first time it is drawn.
    fn pipeline(
        &self,
        device: &wgpu::Device,
        kernel: Kernel,
        lobes: bool,
        lit: bool,
    ) -> &wgpu::RenderPipeline {
        self.pipelines[usize::from(lobes)][usize::from(lit)].get(kernel, || {
            let (module, options) = (&self.module, &self.options);
            let vertex_layout = wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<SurfaceVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x3, 4 => Float32x2],
            };
            let constants = [
                kernel_constant(kernel),
                ("ROW_LOOKUP", f64::from(options.lookup == Lookup::Rows)),
                ("USE_GRID", f64::from(options.use_grid)),
                ("SUPPORT_PRETEST", f64::from(options.support_pretest)),
                ("SURFACE_LOBES", f64::from(lobes)),
                ("SURFACE_LIT", f64::from(lit)),
            ];
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("surface"),
                layout: Some(&self.pipeline_layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(vertex_layout)],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: Some(depth_test()),
                multisample: Default::default(),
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

    /// Replaces the mesh, with its line field (`guides`, one per vertex; None: the frame follows
    /// the direction), all in one go. Reuses the buffers when the new mesh fits them (the
    /// evolving surface changes every frame). Refuses, keeping the previous mesh, what the device
    /// cannot hold.
    pub fn set_mesh(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        mesh: &crate::mesh::Mesh,
        guides: Option<&[crate::noise::surface::Guide]>,
    ) -> Result<(), String> {
        MeshBuffers::write_all(&mut self.mesh, device, queue, mesh, guides)
    }

    /// Shows a mesh uploaded a slice at a time (`MeshUpload`), once all of it is written.
    pub fn show_uploaded(&mut self, upload: MeshUpload) {
        self.mesh = Some(upload.finish());
    }

    /// Replaces the samples (on a sample set change only); refuses what the device cannot hold.
    pub fn set_samples(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        grid: &Grid,
    ) -> Result<(), String> {
        self.samples = Some(SampleBuffers::upload_as(
            device,
            queue,
            self.grid_layout.clone(),
            grid,
            self.storage,
        )?);
        Ok(())
    }

    pub fn is_ready(&self) -> bool {
        self.mesh.is_some() && self.samples.is_some()
    }

    /// Draws and submits, one submission per band of at most `MAX_BAND_PIXELS` (`bands`): a
    /// big target's surface is many bounded pieces of GPU work, not one long draw.
    pub fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &SurfaceTarget,
        frame: &SurfaceFrame,
    ) {
        let uniform = SurfaceUniform::new(frame, target.noise.width, target.noise.height);
        self.uniform.write(queue, &uniform);
        let lobes = &frame.noise.lobes;
        self.uniform
            .write_at(queue, 1, &SurfaceLobeTableUniform::new(lobes));
        let (width, height) = (target.noise.width, target.noise.height);
        let noise = &frame.noise;
        let lit = noise.bump > 0.0 || noise.output == crate::noise::params::Output::Shading;
        let pipeline = self.pipeline(device, noise.shape.kernel, lobes.is_mixture(), lit);
        for (k, band) in super::target::bands(width, height).enumerate() {
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("surface"),
            });
            self.draw_band(&mut encoder, pipeline, target, band, k == 0);
            queue.submit([encoder.finish()]);
        }
    }

    /// Records the rows `band` (first, count), clearing the targets first when `clear`.
    fn draw_band(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        pipeline: &wgpu::RenderPipeline,
        target: &SurfaceTarget,
        band: (u32, u32),
        clear: bool,
    ) {
        // No surface: the raw sentinel (NaN once read back; WebGPU refuses a NaN clear value),
        // and a blue-grey background that neither black nor white noise melts into.
        let nan = wgpu::Color {
            r: f64::from(super::readback::NO_SURFACE),
            g: 0.0,
            b: 0.0,
            a: 0.0,
        };
        // sRGB-encoded (COLOUR_FORMAT): #303848.
        let background = wgpu::Color {
            r: 0.19,
            g: 0.22,
            b: 0.28,
            a: 1.0,
        };
        let attachment = |view, colour| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: if clear {
                        wgpu::LoadOp::Clear(colour)
                    } else {
                        wgpu::LoadOp::Load
                    },
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("surface"),
            color_attachments: &[
                attachment(&target.noise.raw_view, nan),
                attachment(&target.noise.colour_view, background),
            ],
            // Each band clears the depth it uses (a clear covers the whole attachment).
            depth_stencil_attachment: Some(cleared_depth(&target.depth_view)),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if let (Some(mesh), Some(samples)) = (&self.mesh, &self.samples) {
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.uniform.bind_group, &[]);
            pass.set_bind_group(1, &samples.bind_group, &[]);
            pass.set_vertex_buffer(0, mesh.vertex.slice(..));
            pass.set_index_buffer(mesh.index.slice(..), wgpu::IndexFormat::Uint32);
            pass.set_scissor_rect(0, band.0, target.noise.width, band.1);
            pass.draw_indexed(0..mesh.count, 0, 0..1);
        }
    }
}
