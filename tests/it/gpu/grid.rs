//! The GPU's grid walks (shaders/grid.wgsl `grid_query`, `grid_query_rows`) find the same
//! samples as the CPU's (Grid::query, Grid::query_rows), on the software adapter, through the
//! buffers the app uploads.

use crate::common::gpu::gpu;
use gabor_lab::gpu::sample_buffers::{SampleBuffers, grid_layout};
use gabor_lab::gpu::shaders;
use gabor_lab::noise::prng::fmix32;
use gabor_lab::sampling::attributes::with_attributes;
use gabor_lab::sampling::poisson::sample;
use gabor_lab::sampling::rng::SplitMix64;
use gabor_lab::sampling::{Grid, PoissonParams};
use wgpu::util::DeviceExt;

const VISIT_TEST_WGSL: &str = r#"
@group(0) @binding(0) var<storage, read> probes: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> results: array<vec4<u32>>;
var<private> acc: vec4<u32>;

fn cell_in_reach(centre: vec3<f32>, half: f32, p: vec3<f32>) -> bool {
    return true;
}

// The row walk's span: where the row's centre line crosses the ball of the probe's radius
// (the radius in the private `ball`).
var<private> ball: f32;
fn row_span(yz: vec2<f32>, p: vec3<f32>) -> vec2<f32> {
    let dy = yz.x - p.y;
    let dz = yz.y - p.z;
    let h = ball * ball - dy * dy - dz * dz;
    if h < 0.0 {
        return vec2(1.0, 0.0);
    }
    return p.x + vec2(-sqrt(h), sqrt(h));
}

fn sample_in_reach(position: vec3<f32>, p: vec3<f32>) -> bool {
    return true;
}

fn visit_sample(s: GridSample, p: vec3<f32>, d2: f32) -> bool {
    acc += vec4(1u, s.id, 0u, fmix32(s.id));
    acc.z ^= fmix32(s.id ^ 0x5bd1e995u);
    return true;
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= arrayLength(&probes) {
        return;
    }
    let probe = probes[id.x];
    acc = vec4(0u);
    let visited = grid_query(probe.xyz, probe.w, 100000u);
    // grid_query's count is the number of visit_sample calls.
    results[id.x] = select(acc, vec4(0xffffffffu), visited != acc.x);
}

@compute @workgroup_size(64)
fn main_rows(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= arrayLength(&probes) {
        return;
    }
    let probe = probes[id.x];
    acc = vec4(0u);
    ball = probe.w;
    let visited = grid_query_rows(probe.xyz, vec3(probe.w), 100000u);
    results[id.x] = select(acc, vec4(0xffffffffu), visited != acc.x);
}
"#;

/// (count, sum of ids, xor of hashes, sum of hashes) of the samples near each probe: by the
/// cell walk (`rows` false), or by the row walk over the rows' spans of the probe's ball.
fn cpu_signature(grid: &Grid, p: [f32; 3], radius: f32, rows: bool) -> [u32; 4] {
    let mut acc = [0u32; 4];
    let mut add = |s: &gabor_lab::sampling::GridSample| {
        acc[0] += 1;
        acc[1] = acc[1].wrapping_add(s.id);
        acc[2] ^= fmix32(s.id ^ 0x5bd1_e995);
        acc[3] = acc[3].wrapping_add(fmix32(s.id));
        true
    };
    if rows {
        let span = |yz: [f32; 2]| {
            let (dy, dz) = (yz[0] - p[1], yz[1] - p[2]);
            let h = radius * radius - dy * dy - dz * dz;
            (h >= 0.0).then(|| [p[0] - h.sqrt(), p[0] + h.sqrt()])
        };
        grid.query_rows(p, [radius; 3], u32::MAX, span, add);
    } else {
        grid.query(p, radius, |s| {
            add(s);
        });
    }
    acc
}

#[test]
fn gpu_grid_visit_matches_the_cpu_query() {
    let ctx = gpu();
    let points = sample(PoissonParams {
        max: [1.0, 0.6, 0.4],
        ..PoissonParams::<3>::new(0.03)
    })
    .unwrap();
    let samples = with_attributes(&points, 5);
    let grid = Grid::build(&samples, [0.0; 3], [1.0, 0.6, 0.4], 0.08).unwrap();

    let mut rng = SplitMix64::new(11);
    let probes: Vec<[f32; 4]> = (0..2000)
        .map(|_| {
            [
                (rng.next_f64() * 1.2 - 0.1) as f32,
                (rng.next_f64() * 0.8 - 0.1) as f32,
                (rng.next_f64() * 0.6 - 0.1) as f32,
                (0.01 + rng.next_f64() * 0.12) as f32,
            ]
        })
        .collect();

    let source = [
        shaders::NOISE_WGSL,
        shaders::GRID_WGSL,
        shaders::GRID_BUFFERS_WGSL,
        VISIT_TEST_WGSL,
    ]
    .join("\n");
    shaders::validate(&source).unwrap();
    let module = ctx
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("grid visit test"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
    let buffers = SampleBuffers::upload(
        &ctx.device,
        grid_layout(&ctx.device, wgpu::ShaderStages::COMPUTE),
        &grid,
    )
    .unwrap();
    let probe_buffer = ctx
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("probes"),
            contents: bytemuck::cast_slice(&probes),
            usage: wgpu::BufferUsages::STORAGE,
        });
    let result_buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("results"),
        size: (probes.len() * 16) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let read_buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("read"),
        size: (probes.len() * 16) as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let storage = |read_only| wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only },
        has_dynamic_offset: false,
        min_binding_size: None,
    };
    let io_layout = ctx
        .device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("io"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: storage(true),
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: storage(false),
                    count: None,
                },
            ],
        });
    let io = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("io"),
        layout: &io_layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: probe_buffer.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: result_buffer.as_entire_binding(),
            },
        ],
    });
    let layout = ctx
        .device
        .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: None,
            bind_group_layouts: &[Some(&io_layout), Some(&buffers.layout)],
            immediate_size: 0,
        });
    let run = |entry: &str| -> Vec<u32> {
        let pipeline = ctx
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("grid visit test"),
                layout: Some(&layout),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            });
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &io, &[]);
            pass.set_bind_group(1, &buffers.bind_group, &[]);
            pass.dispatch_workgroups((probes.len() as u32).div_ceil(64), 1, 1);
        }
        encoder.copy_buffer_to_buffer(
            &result_buffer,
            0,
            &read_buffer,
            0,
            (probes.len() * 16) as u64,
        );
        ctx.queue.submit([encoder.finish()]);
        let bytes = gabor_lab::gpu::readback::read_mapped(&ctx.device, &read_buffer).unwrap();
        ctx.check_errors().unwrap();
        let gpu: Vec<u32> = bytes
            .chunks_exact(4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();

        gpu
    };
    for (entry, rows) in [("main", false), ("main_rows", true)] {
        let gpu = run(entry);
        let mut total = 0;
        for (k, probe) in probes.iter().enumerate() {
            let cpu = cpu_signature(&grid, [probe[0], probe[1], probe[2]], probe[3], rows);
            assert_eq!(
                &gpu[4 * k..4 * k + 4],
                &cpu,
                "{entry}: probe {k} at {probe:?}"
            );
            total += cpu[0];
        }
        eprintln!(
            "{entry}: {} samples; {} probes found {total} neighbours, GPU and CPU alike",
            samples.len(),
            probes.len()
        );
        assert!(
            total > 10 * probes.len() as u32,
            "the probes found too few samples to mean anything"
        );
    }
}

#[test]
fn sample_sets_that_do_not_fit_are_refused() {
    let grid = Grid::build(&[], [0.0; 3], [1.0; 3], 0.5).unwrap();
    let webgl2 = wgpu::Limits::downlevel_webgl2_defaults();
    let e = gabor_lab::gpu::sample_buffers::check_fits(&webgl2, &grid).unwrap_err();
    assert!(e.contains("WebGL2"), "{e}");
    let points = sample(PoissonParams::<3>::new(0.05)).unwrap();
    let grid = Grid::build(&with_attributes(&points, 0), [0.0; 3], [1.0; 3], 0.1).unwrap();
    let small = wgpu::Limits {
        max_storage_buffer_binding_size: 1024,
        ..wgpu::Limits::downlevel_defaults()
    };
    let e = gabor_lab::gpu::sample_buffers::check_fits(&small, &grid).unwrap_err();
    assert!(e.contains("MB"), "{e}");
    gabor_lab::gpu::sample_buffers::check_fits(&wgpu::Limits::downlevel_defaults(), &grid).unwrap();
}
