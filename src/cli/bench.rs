//! `bench`: figures printed, nothing asserted (speed is measured here, not tested): the 2D noise
//! on the CPU and the GPU, and `surface`, `filtering`, `evolution`, `polygonize`.

use super::{CliError, usage};
use crate::gpu::context::GpuContext;
use crate::sampling::PoissonParams;
use clap::{Args, Subcommand};
use std::time::Instant;

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    which: Option<Which>,
    /// The 2D noise's frame, N × N pixels (1 to 8192).
    #[arg(long, value_parser = one_to_8192, default_value = "1024")]
    size: u32,
    /// Frames timed on the GPU (1 to 8192).
    #[arg(long, value_parser = one_to_8192, default_value = "10")]
    frames: u32,
}

#[derive(Subcommand, Debug)]
enum Which {
    /// The surface pass: the bunny at 1280×720 for 10 k to 1 M samples, and each method.
    Surface,
    /// Filtering and the anisotropic kernel: frame-time ratios, side by side.
    Filtering,
    /// The evolving surface and the lookup per fragment.
    Evolution,
    /// The metaballs' polygonization per frame.
    Polygonize,
    /// Noise by example: a 512² photograph's Welch spectrum and its fit, per stage.
    Fit,
}

fn one_to_8192(text: &str) -> Result<u32, String> {
    text.parse::<u32>()
        .ok()
        .filter(|n| (1..=8192).contains(n))
        .ok_or_else(|| "allowed 1 to 8192".to_string())
}

pub fn run(args: BenchArgs) -> Result<(), CliError> {
    match args.which {
        Some(Which::Surface) => return bench_surface(),
        Some(Which::Filtering) => return crate::bench_filtering::run().map_err(CliError::Failed),
        Some(Which::Evolution) => return crate::bench_evolution::run().map_err(CliError::Failed),
        Some(Which::Fit) => return bench_fit(),
        Some(Which::Polygonize) => {
            for resolution in [64, 128] {
                let (ms, triangles) =
                    crate::bench_evolution::polygonize_ms(resolution).map_err(CliError::Failed)?;
                let line = serde_json::json!({
                    "resolution": resolution,
                    "triangles": triangles,
                    "ms": (ms * 1e3).round() / 1e3,
                });
                println!("{line}");
            }
            return Ok(());
        }
        None => {}
    }
    super::bench_plane::run(args.size, args.frames)
}

/// `bench surface`: the bunny at 1280×720 for about 10 k, 100 k and 1 M samples in the box at a
/// fixed number of samples per kernel support (a scaled with the cube root of the count): the
/// samples each fragment reads and those that contribute (the CPU twin at the bunny's vertices),
/// and the frame time, by the first cell walk (`Lookup::Cells`, cells of r) and by the row walk
/// (`Lookup::Rows`, cells of r/4), one frame of each per round; the brute-force loop over every
/// sample at 10 k beside them; then each method.
fn bench_surface() -> Result<(), CliError> {
    use crate::gpu::camera::OrbitCamera;
    use crate::gpu::surface_pass::{LookupOptions, SurfaceFrame, SurfacePass, SurfaceTarget};
    use crate::noise::surface::{
        Falloff, Lookup, OBJECT_SIZE, SurfaceNoise, SurfaceSamples, sampler_params,
        surface_variance,
    };
    let (width, height) = (1280, 720);
    let mesh = crate::mesh::builtin("bunny")
        .map_err(|e| CliError::Failed(e.to_string()))?
        .normalized(OBJECT_SIZE);
    let ctx = GpuContext::new_headless().map_err(CliError::Failed)?;
    let target = SurfaceTarget::new(&ctx.device, width, height);
    println!(
        "gabor-lab bench surface: bunny, {width}x{height}, 64 impulses per kernel, on {}",
        ctx.describe()
    );
    println!(
        "| samples | a | lookup | samples read per fragment | contributing | ms per frame | against the cell walk |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    let step = mesh.positions.len().div_ceil(400);
    let vertices: Vec<([f32; 3], [f32; 3])> = (0..mesh.positions.len())
        .step_by(step)
        .map(|i| (mesh.positions[i], mesh.normals[i]))
        .collect();
    // At a = 0.05 the box holds about 70 k samples; the count goes about as a³ (the box's
    // margin, one kernel radius, shrinks as a grows): these give about 10 k, 100 k and 1 M.
    for a in [0.0232f32, 0.0571, 0.1325] {
        let params = crate::noise::Params {
            a,
            ..Default::default()
        };
        let sampler = sampler_params(&params, Falloff::Gaussian);
        let points = crate::sampling::poisson::sample(PoissonParams {
            max_samples: 8_000_000,
            ..sampler.clone()
        })
        .map_err(|e| CliError::Failed(e.0))?;
        let radius = crate::noise::kernel::support_radius(a);
        let mut walks = vec![(Lookup::Cells, true), (Lookup::Rows, true)];
        if a < 0.03 {
            walks.push((Lookup::Cells, false));
        }
        let mut passes = Vec::new();
        for &(lookup, use_grid) in &walks {
            let samples = SurfaceSamples::for_lookup(&sampler, &points, 0, radius, lookup)
                .map_err(CliError::Failed)?;
            let options = LookupOptions {
                lookup,
                use_grid,
                ..Default::default()
            };
            let mut pass = SurfacePass::with_options(&ctx.device, options);
            pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None)
                .map_err(CliError::Failed)?;
            pass.set_samples(&ctx.device, &ctx.queue, &samples.grid)
                .map_err(CliError::Failed)?;
            let noise =
                SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0]).with_lookup(lookup);
            let stats = noise.visit_statistics(&samples.grid, vertices.iter().copied());
            let three_sigma =
                3.0 * surface_variance(&params, Falloff::Gaussian, samples.density).sqrt();
            let camera = OrbitCamera::around_origin(crate::app::state::DEFAULT_CAMERA);
            let frame = SurfaceFrame::new(noise, camera, three_sigma as f32);
            passes.push((pass, frame, stats));
        }
        // Warm-up, then rounds in turns (the brute force, 10x slower, once).
        let mut totals = vec![0.0f64; passes.len()];
        let rounds = 3;
        for round in 0..=rounds {
            for (k, (pass, frame, _)) in passes.iter().enumerate() {
                if round > 1 && !walks[k].1 {
                    continue;
                }
                let started = Instant::now();
                pass.render(&ctx.device, &ctx.queue, &target, frame);
                crate::bench_filtering::wait(&ctx).map_err(CliError::Failed)?;
                if round > 0 {
                    let count = if walks[k].1 { rounds } else { 1 };
                    totals[k] += started.elapsed().as_secs_f64() * 1e3 / f64::from(count);
                }
            }
        }
        ctx.check_errors().map_err(CliError::Failed)?;
        for (k, (_, _, stats)) in passes.iter().enumerate() {
            let name = match walks[k] {
                (_, false) => "brute force (every sample)",
                (Lookup::Cells, _) => "cells of r (before)",
                (Lookup::Rows, _) => "rows of cells r/4 (now)",
            };
            let read = if walks[k].1 {
                format!("{:.0}", stats.mean_in_cells)
            } else {
                points.len().to_string()
            };
            println!(
                "| {} | {a} | {name} | {read} | {:.0} | {:.0} | {:.2} |",
                points.len(),
                stats.mean_contributing,
                totals[k],
                totals[k] / totals[0]
            );
        }
    }
    bench_methods(&ctx)
}

/// `bench surface`, second table: the frame cost of each method on the icosphere (it has texture
/// coordinates), the reference parameters, in the same run.
fn bench_methods(ctx: &GpuContext) -> Result<(), CliError> {
    use crate::gpu::camera::OrbitCamera;
    use crate::gpu::surface_pass::{SurfaceFrame, SurfacePass, SurfaceTarget};
    use crate::noise::params::Method;
    use crate::noise::surface::{
        Falloff, OBJECT_SIZE, SurfaceNoise, SurfaceSamples, method_variance, sampler_params,
    };
    let (width, height) = (1280, 720);
    let mesh = crate::mesh::builtin("icosphere")
        .map_err(|e| CliError::Failed(e.to_string()))?
        .normalized(OBJECT_SIZE);
    let params = crate::noise::Params::default();
    let sampler = sampler_params(&params, Falloff::Gaussian);
    let points = crate::sampling::poisson::sample(sampler.clone()).map_err(|e| usage(e.0))?;
    let radius = crate::noise::kernel::support_radius(params.a);
    let samples = SurfaceSamples::new(&sampler, &points, 0, radius).map_err(CliError::Failed)?;
    let mut pass = SurfacePass::new(&ctx.device);
    pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None)
        .map_err(CliError::Failed)?;
    pass.set_samples(&ctx.device, &ctx.queue, &samples.grid)
        .map_err(CliError::Failed)?;
    let target = SurfaceTarget::new(&ctx.device, width, height);
    println!();
    println!(
        "methods: icosphere ({} triangles), {width}x{height}, reference parameters, {} samples",
        mesh.triangle_count(),
        points.len()
    );
    println!("| method | ms per frame | ratio to setup-free |");
    println!("| --- | --- | --- |");
    let frames: Vec<SurfaceFrame> = Method::ALL
        .into_iter()
        .map(|method| {
            let sigma = method_variance(&params, method, Falloff::Gaussian, samples.density).sqrt();
            SurfaceFrame::new(
                SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0])
                    .with_method(method)
                    .with_uv_scale(mesh.texture_scale().unwrap_or(1.0)),
                OrbitCamera::around_origin(crate::app::state::DEFAULT_CAMERA),
                (3.0 * sigma) as f32,
            )
        })
        .collect();
    // Measured in turns (one frame of each per round), so a busy machine slows all alike.
    let wait = || crate::bench_filtering::wait(ctx).map_err(CliError::Failed);
    let mut totals = vec![0.0f64; frames.len()];
    for round in 0..4 {
        for (frame, total) in frames.iter().zip(&mut totals) {
            let started = Instant::now();
            pass.render(&ctx.device, &ctx.queue, &target, frame);
            wait()?;
            // The first round compiles and warms up.
            if round > 0 {
                *total += started.elapsed().as_secs_f64() * 1e3 / 3.0;
            }
        }
    }
    ctx.check_errors().map_err(CliError::Failed)?;
    for (method, ms) in Method::ALL.into_iter().zip(&totals) {
        println!("| {} | {ms:.0} | {:.2} |", method.name(), ms / totals[0]);
    }
    Ok(())
}

/// The photographs `bench fit` fits: the CC0 exemplars of tests/data/exemplars (512² grey;
/// SOURCES.md there), built into the binary so that it benchmarks the same images wherever it runs.
const BENCH_EXEMPLARS: [(&str, &[u8]); 3] = [
    (
        "grass.png",
        include_bytes!("../../tests/data/exemplars/grass.png"),
    ),
    (
        "gravel.png",
        include_bytes!("../../tests/data/exemplars/gravel.png"),
    ),
    (
        "brick.png",
        include_bytes!("../../tests/data/exemplars/brick.png"),
    ),
];

/// The fit of each exemplar of [`BENCH_EXEMPLARS`]: the decoding, the Welch spectrum and the fit
/// timed, the best of 3, one JSON line each.
fn bench_fit() -> Result<(), CliError> {
    use crate::example::{Exemplar, WelchSpectrum, fit_exemplar};
    use std::time::Instant;
    for (name, bytes) in BENCH_EXEMPLARS {
        let mut best = [f64::MAX; 3];
        let mut lobes = 0;
        for _ in 0..3 {
            let t = Instant::now();
            let e = Exemplar::decode(bytes).map_err(|e| CliError::Failed(e.to_string()))?;
            let decoded = t.elapsed().as_secs_f64();
            let s = WelchSpectrum::of_image(&e.values, e.width as usize, e.height as usize)
                .ok_or_else(|| CliError::Failed(format!("{name}: flat")))?;
            let welch = t.elapsed().as_secs_f64() - decoded;
            let fit = fit_exemplar(&s, &crate::noise::Params::default());
            let fitted = t.elapsed().as_secs_f64() - decoded - welch;
            lobes = fit.params.lobes.len();
            for (b, v) in best.iter_mut().zip([decoded, welch, fitted]) {
                *b = b.min(v);
            }
        }
        let ms = |s: f64| (s * 1e4).round() / 10.0;
        let line = serde_json::json!({
            "example": name,
            "decode_ms": ms(best[0]),
            "welch_ms": ms(best[1]),
            "fit_ms": ms(best[2]),
            "total_ms": ms(best.iter().sum()),
            "lobes": lobes,
        });
        println!("{line}");
    }
    Ok(())
}
