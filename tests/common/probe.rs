//! A compute probe composed after the surface pass's own module that evaluates `method_value`
//! (shaders/surface.wgsl) at given fragments, through the same sample buffers (or data textures)
//! the pass reads, so each method's WGSL can be held to its CPU twin point by point.

use gabor_lab::gpu::context::GpuContext;
use gabor_lab::gpu::sample_buffers::{GridStorage, SampleBuffers, grid_layout_for};
use gabor_lab::gpu::shaders;
use gabor_lab::gpu::surface_pass::{SurfaceFrame, SurfaceLobeTableUniform, SurfaceUniform};
use gabor_lab::noise::surface::Fragment;
use gabor_lab::sampling::Grid;
use wgpu::util::DeviceExt;

/// Each fragment is 8 vec4: p, n, dp/dx, dp/dy, the guide's diagonal and off-diagonal, (uv,
/// duv/dx), (duv/dy, 0, 0) (`fragment_at`); each result (re, im, visits, distortion).
pub const FRAGMENT_AT_WGSL: &str = r#"
@group(2) @binding(0) var<storage, read> probes: array<vec4<f32>>;

fn fragment_at(k: u32) -> Fragment {
    let at = 8u * k;
    let uv = probes[at + 6u];
    return Fragment(probes[at].xyz, probes[at + 1u].xyz, probes[at + 4u].xyz,
                    probes[at + 5u].xyz, probes[at + 2u].xyz, probes[at + 3u].xyz, uv.xy, uv.zw,
                    probes[at + 7u].xy);
}
"#;

const PROBE_WGSL: &str = r#"
@group(2) @binding(1) var<storage, read_write> results: array<vec4<f32>>;

@compute @workgroup_size(64)
fn probe_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let k = id.x;
    if k >= arrayLength(&results) {
        return;
    }
    let f = fragment_at(k);
    let value = method_value(surface.method, f, false);
    results[k] = vec4(value.sum, f32(value.visits), value.distortion);
}
"#;

/// The probe's pipeline and the samples it reads.
pub struct ProbeRig<'a> {
    ctx: &'a GpuContext,
    /// For one lobe, and for a table of several (`SURFACE_LOBES`), as the surface pass.
    pipelines: [wgpu::ComputePipeline; 2],
    uniform_layout: wgpu::BindGroupLayout,
    io_layout: wgpu::BindGroupLayout,
    samples: SampleBuffers,
    /// vec4 results per fragment.
    results_per_fragment: usize,
}

impl<'a> ProbeRig<'a> {
    pub fn new(ctx: &'a GpuContext, storage: GridStorage, grid: &Grid) -> Self {
        Self::with_probe(ctx, storage, grid, PROBE_WGSL, 1)
    }

    /// A rig whose `probe_main` (in `probe`, after `fragment_at`) writes
    /// `results_per_fragment` vec4 for each fragment.
    pub fn with_probe(
        ctx: &'a GpuContext,
        storage: GridStorage,
        grid: &Grid,
        probe: &str,
        results_per_fragment: usize,
    ) -> Self {
        let device = &ctx.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("surface probe"),
            source: wgpu::ShaderSource::Wgsl(
                [
                    &shaders::surface_module_for(storage),
                    FRAGMENT_AT_WGSL,
                    probe,
                ]
                .join("\n")
                .into(),
            ),
        });
        let buffer_entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: None,
            entries: &[
                buffer_entry(0, wgpu::BufferBindingType::Uniform),
                buffer_entry(1, wgpu::BufferBindingType::Uniform),
            ],
        });
        let storage_type = |read_only| wgpu::BufferBindingType::Storage { read_only };
        let io_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: None,
            entries: &[
                buffer_entry(0, storage_type(true)),
                buffer_entry(1, storage_type(false)),
            ],
        });
        let samples_layout = grid_layout_for(device, wgpu::ShaderStages::COMPUTE, storage);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: None,
            bind_group_layouts: &[
                Some(&uniform_layout),
                Some(&samples_layout),
                Some(&io_layout),
            ],
            immediate_size: 0,
        });
        let pipelines = [false, true].map(|lobes| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("surface probe"),
                layout: Some(&layout),
                module: &module,
                entry_point: Some("probe_main"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &[("SURFACE_LOBES", f64::from(lobes))],
                    ..Default::default()
                },
                cache: None,
            })
        });
        let samples =
            SampleBuffers::upload_as(device, &ctx.queue, samples_layout, grid, storage).unwrap();
        Self {
            ctx,
            pipelines,
            uniform_layout,
            io_layout,
            samples,
            results_per_fragment,
        }
    }

    /// (re, im, visits, distortion) at each fragment, by `frame`'s method.
    pub fn run(&self, frame: &SurfaceFrame, fragments: &[Fragment]) -> Vec<[f32; 4]> {
        self.run_probe(frame, fragments)
    }

    /// What `probe_main` wrote: `results_per_fragment` vec4 for each fragment, in order.
    pub fn run_probe(&self, frame: &SurfaceFrame, fragments: &[Fragment]) -> Vec<[f32; 4]> {
        let device = &self.ctx.device;
        let flat: Vec<[f32; 4]> = fragments
            .iter()
            .flat_map(|f| {
                let g = f.guide;
                let v3 = |v: [f32; 3]| [v[0], v[1], v[2], 0.0];
                [
                    v3(f.position),
                    v3(f.normal),
                    v3(f.dp[0]),
                    v3(f.dp[1]),
                    v3([g[0], g[1], g[2]]),
                    v3([g[3], g[4], g[5]]),
                    [f.uv[0], f.uv[1], f.duv[0][0], f.duv[0][1]],
                    [f.duv[1][0], f.duv[1][1], 0.0, 0.0],
                ]
            })
            .collect();
        let init = |contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: None,
                contents,
                usage,
            })
        };
        let probes = init(bytemuck::cast_slice(&flat), wgpu::BufferUsages::STORAGE);
        let uniform = init(
            bytemuck::bytes_of(&SurfaceUniform::new(frame, 1, 1)),
            wgpu::BufferUsages::UNIFORM,
        );
        let lobes = &frame.noise.lobes;
        let lobe_table = init(
            bytemuck::bytes_of(&SurfaceLobeTableUniform::new(lobes)),
            wgpu::BufferUsages::UNIFORM,
        );
        let size = (fragments.len() * 16 * self.results_per_fragment) as u64;
        let buffer = |usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        let results = buffer(wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC);
        let read = buffer(wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
        let group = |layout, entries: &[wgpu::BindGroupEntry]| {
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout,
                entries,
            })
        };
        let uniform_group = group(
            &self.uniform_layout,
            &[entry(0, &uniform), entry(1, &lobe_table)],
        );
        let io = group(&self.io_layout, &[entry(0, &probes), entry(1, &results)]);
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.pipelines[usize::from(lobes.is_mixture())]);
            pass.set_bind_group(0, &uniform_group, &[]);
            pass.set_bind_group(1, &self.samples.bind_group, &[]);
            pass.set_bind_group(2, &io, &[]);
            pass.dispatch_workgroups((fragments.len() as u32).div_ceil(64), 1, 1);
        }
        encoder.copy_buffer_to_buffer(&results, 0, &read, 0, size);
        self.ctx.queue.submit([encoder.finish()]);
        let bytes = gabor_lab::gpu::readback::read_mapped(device, &read).unwrap();
        let values = gabor_lab::gpu::readback::to_f32(&bytes);
        self.ctx.check_errors().unwrap();
        values
            .chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect()
    }
}

fn entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}
