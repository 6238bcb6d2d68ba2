//! The plane's impulses made once per frame on the GPU (gpu/impulse_tiles.rs, shaders/
//! impulse_tiles_generate.wgsl and plane_tiled.wgsl) against their CPU twins
//! (noise/plane_tiles.rs): the compute pass's buffers bit for bit, the tiled frame against the
//! per-pixel frame and the CPU reference (1e-4 · 3σ), and the per-pixel path where a window is
//! past its budget. No wgpu error anywhere (render_plane checks).

use crate::common::cli::max_abs_diff;
use crate::common::gpu::gpu;
use gabor_lab::gpu::PlanePass;
use gabor_lab::gpu::context::GpuContext;
use gabor_lab::gpu::plane_pass::PlaneFrame;
use gabor_lab::noise::params::Filtering;
use gabor_lab::noise::plane_tiles::{ImpulseTiles, PlaneImpulses, bucket_range, fits};
use gabor_lab::noise::{Colormap, Kernel, Params, Truncation, View};

/// The first `bytes` of a storage buffer, copied out and mapped.
fn read_buffer(ctx: &GpuContext, buffer: &wgpu::Buffer, bytes: u64) -> Vec<u8> {
    let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("test read-back"),
        size: bytes,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, bytes);
    ctx.queue.submit([encoder.finish()]);
    gabor_lab::gpu::readback::read_mapped(&ctx.device, &staging).unwrap()
}

#[test]
fn the_compute_pass_makes_the_cpu_twins_impulses_bit_for_bit() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    let view = View {
        origin: [-300.25, 77.5],
        scale: 1.25,
    };
    let params = Params {
        seed: 9,
        ..Params::default()
    };
    let frame = PlaneFrame {
        impulses: PlaneImpulses::PerFrame,
        ..PlaneFrame::new(&params, view, Colormap::Gray)
    };
    let (width, height) = (200, 120);
    let window = pass
        .tile_window(&ctx.device, &frame, width, height)
        .unwrap();
    ctx.render_plane(&pass, &frame, width, height).unwrap();
    let (ends_buffer, impulse_buffer) = pass.impulse_tiles().unwrap().buffers().unwrap();
    let cells = window.cell_count();
    let capacity = window.capacity as usize;
    let ends: Vec<u32> =
        bytemuck::pod_collect_to_vec(&read_buffer(ctx, &ends_buffer, cells as u64 * 16));
    let impulses: Vec<[u32; 4]> = bytemuck::pod_collect_to_vec(&read_buffer(
        ctx,
        &impulse_buffer,
        (cells * capacity * 16) as u64,
    ));
    let cpu = ImpulseTiles::generate(&frame.noise, window);
    let mut compared = 0;
    for t in 0..cells {
        let gpu_ends = [
            ends[4 * t],
            ends[4 * t + 1],
            ends[4 * t + 2],
            ends[4 * t + 3],
        ];
        assert_eq!(gpu_ends, cpu.bucket_ends[t], "cell {t}");
        if !fits(&gpu_ends) {
            continue;
        }
        let (_, end) = bucket_range(&gpu_ends, 15);
        for k in 0..end as usize {
            let want = cpu.impulses[t * capacity + k].map(f32::to_bits);
            assert_eq!(impulses[t * capacity + k], want, "cell {t} slot {k}");
            compared += 1;
        }
    }
    eprintln!("{cells} cells, {compared} impulses identical");
    assert!(compared > 10 * cells, "{compared}");
}

#[test]
fn per_frame_impulses_give_the_per_pixel_frame_for_every_kernel() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    let view = View {
        origin: [5000.5, -123.75],
        scale: 2.0,
    };
    for kernel in Kernel::ALL {
        for (truncation, filtering) in [
            (Truncation::Hard, Filtering::Isotropic),
            (Truncation::Smooth, Filtering::Anisotropic),
        ] {
            let params = Params {
                kernel,
                truncation,
                filtering,
                aspect: 2.5,
                omega0: -0.4,
                seed: 3,
                ..Params::default()
            };
            let per_pixel = PlaneFrame::new(&params, view, Colormap::Gray);
            let per_frame = PlaneFrame {
                impulses: PlaneImpulses::PerFrame,
                ..per_pixel
            };
            assert!(pass.tile_window(&ctx.device, &per_frame, 128, 96).is_ok());
            let a = ctx.render_plane(&pass, &per_pixel, 128, 96).unwrap();
            let b = ctx.render_plane(&pass, &per_frame, 128, 96).unwrap();
            let cpu = per_pixel.noise.render(128, 96, &view, false);
            let (gpu_diff, cpu_diff) = (max_abs_diff(&a.raw, &b.raw), max_abs_diff(&b.raw, &cpu));
            let tolerance = 1e-4 * per_pixel.three_sigma;
            eprintln!(
                "{kernel:?} {truncation:?} {filtering:?}: |per frame - per pixel| {gpu_diff:e}, |per frame - cpu| {cpu_diff:e} (tolerance {tolerance:e})"
            );
            assert!(gpu_diff <= tolerance && cpu_diff <= tolerance);
            assert!(cpu.iter().any(|v| v.abs() > 0.1 * per_pixel.three_sigma));
        }
    }
}

#[test]
fn a_window_past_its_budget_falls_back_to_per_pixel_and_says_why() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    // r = 4.9 px zoomed out 64 times: 256 px show 3300 cells a side.
    let params = Params {
        a: 0.2,
        ..Params::default()
    };
    let view = View {
        origin: [0.0, 0.0],
        scale: 64.0,
    };
    let frame = PlaneFrame {
        impulses: PlaneImpulses::PerFrame,
        ..PlaneFrame::new(&params, view, Colormap::Gray)
    };
    let why = pass.tile_window(&ctx.device, &frame, 256, 256).unwrap_err();
    assert!(why.contains("more than a window holds"), "{why}");
    let gpu = ctx.render_plane(&pass, &frame, 256, 256).unwrap();
    let cpu = frame.noise.render(256, 256, &view, false);
    assert!(max_abs_diff(&gpu.raw, &cpu) <= 1e-4 * frame.three_sigma);
    // Per pixel asked for: no window, and it says so.
    let per_pixel = PlaneFrame {
        impulses: PlaneImpulses::PerPixel,
        ..frame
    };
    assert!(pass.tile_window(&ctx.device, &per_pixel, 64, 64).is_err());
}
