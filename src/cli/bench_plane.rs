//! `bench` (the 2D noise): the CPU reference's evaluations per second; the impulses a pixel makes,
//! reads and uses (the CPU twins over a grid of pixels); and the GPU frame by each path of the
//! plane pass, one frame of each per round so the machine's load falls on all alike: per pixel
//! with the kernel read from the uniform (the first release), per pixel with the kernel fixed,
//! and from the impulses a compute pass made once (`PlaneOptions`).

use super::CliError;
use crate::app::state::AppState;
use crate::gpu::context::GpuContext;
use crate::gpu::plane_pass::{PlaneFrame, PlaneOptions, PlanePass};
use crate::noise::plane_tiles::{ImpulseTiles, ImpulsesAround, PlaneImpulses, TileWindow};
use std::time::Instant;

/// The paths timed, with their names in the table.
const PATHS: [(&str, bool, PlaneImpulses); 3] = [
    (
        "per pixel, the kernel read from the uniform (the first release)",
        false,
        PlaneImpulses::PerPixel,
    ),
    (
        "per pixel, the kernel fixed in the pipeline (the default)",
        true,
        PlaneImpulses::PerPixel,
    ),
    (
        "per frame: a compute pass makes them once, the kernel fixed",
        true,
        PlaneImpulses::PerFrame,
    ),
];

pub fn run(size: u32, frames: u32) -> Result<(), CliError> {
    let state = AppState::default();
    let frame = PlaneFrame::new(&state.params, state.view(), state.colormap);
    println!(
        "gabor-lab bench: reference parameters (K=1, a=0.05, F0=0.0625, w0=pi/4, 64 impulses per kernel)"
    );

    // CPU reference: noise evaluations (pixels) per second on all cores.
    let cpu_size = size.min(512);
    let started = Instant::now();
    let values = frame.noise.render(cpu_size, cpu_size, &frame.view, false);
    let cpu_seconds = started.elapsed().as_secs_f64();
    let evaluations = f64::from(cpu_size) * f64::from(cpu_size);
    println!(
        "cpu reference: {cpu_size}x{cpu_size} in {cpu_seconds:.3} s = {:.3} M evaluations/s on {} threads (checksum {:.3})",
        evaluations / cpu_seconds / 1e6,
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        values.iter().map(|v| f64::from(*v)).sum::<f64>()
    );

    let ctx = GpuContext::new_headless().map_err(CliError::Failed)?;
    let passes: Vec<(PlanePass, PlaneFrame)> = PATHS
        .iter()
        .map(|&(_, specialized, impulses)| {
            let options = PlaneOptions { specialized };
            let pass = PlanePass::with_options(&ctx.device, options);
            (pass, PlaneFrame { impulses, ..frame })
        })
        .collect();
    let (tiled, tiled_frame) = &passes[2];
    let window = tiled
        .tile_window(&ctx.device, tiled_frame, size, size)
        .map_err(CliError::Failed)?;
    print_impulses_per_pixel(&frame, size, window);

    let target = crate::gpu::NoiseTarget::new(&ctx.device, size, size);
    let wait = |ctx: &GpuContext| {
        ctx.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| CliError::Failed(e.to_string()))
    };
    let mut seconds = vec![0.0; passes.len()];
    for round in 0..=frames {
        for ((pass, frame), total) in passes.iter().zip(&mut seconds) {
            let started = Instant::now();
            pass.render(&ctx.device, &ctx.queue, &target, frame);
            wait(&ctx)?;
            // Round 0 warms up (pipeline compilation, the window's buffers).
            if round > 0 {
                *total += started.elapsed().as_secs_f64();
            }
        }
    }
    ctx.check_errors().map_err(CliError::Failed)?;
    println!(
        "gpu: {size}x{size}, {frames} frames of each path in turns, on {}",
        ctx.describe()
    );
    println!("| path | ms per frame | against the first |");
    println!("| --- | --- | --- |");
    for ((name, _, _), total) in PATHS.iter().zip(&seconds) {
        println!(
            "| {name} | {:.1} | {:.2} |",
            total / f64::from(frames) * 1e3,
            total / seconds[0]
        );
    }
    Ok(())
}

/// The impulses a pixel makes without tiles, reads from them and uses, over a 64 × 64 grid of
/// the frame's pixels (the CPU twins; the GPU's are the same impulses).
fn print_impulses_per_pixel(frame: &PlaneFrame, size: u32, window: TileWindow) {
    let noise = &frame.noise;
    let setup = noise.setup(&frame.view, size, false);
    let tiles = ImpulseTiles::generate(noise, window);
    let (mut around, mut read, mut pixels) = (ImpulsesAround::default(), 0u64, 0u64);
    let step = size.div_ceil(64).max(1);
    for j in (0..size).step_by(step as usize) {
        for i in (0..size).step_by(step as usize) {
            let c = &setup.cells;
            let (x, y) = (i as f32 + 0.5, j as f32 + 0.5);
            let frac = [
                c.frac[0] + (c.step[0] * x + c.step[1] * y),
                c.frac[1] + (c.step[2] * x + c.step[3] * y),
            ];
            let counts = noise.impulses_around(c.base, frac);
            around.generated += counts.generated;
            around.contributing += counts.contributing;
            read += u64::from(
                noise
                    .plane_noise_tiled(&tiles, c.base, frac, &setup.filtered)
                    .read,
            );
            pixels += 1;
        }
    }
    let per = |n: u64| n as f64 / pixels as f64;
    let contributing = per(u64::from(around.contributing));
    println!(
        "impulses per pixel: made per pixel without tiles {:.1}, read from the tiles {:.1} ({:.2}x those contributing), contributing {contributing:.1}; the window: {}x{} cells of {} slots ({:.2} MB), made once per frame",
        per(u64::from(around.generated)),
        per(read),
        per(read) / contributing,
        window.size[0],
        window.size[1],
        window.capacity,
        window.cell_count() as f64 * f64::from(window.capacity) * 16.0 / 1e6
    );
}
