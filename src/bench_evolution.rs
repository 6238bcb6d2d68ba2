//! `gabor-lab bench evolution` (native only): what the evolving surface and the lookup cost.
//! Prints figures; asserts nothing (speed is measured here, not tested).
//! - the metaballs' polygonization per frame (field, marching cubes, normals and the curvature
//!   field) and its upload, at resolutions 64 and 128 (web/bench-wasm.mjs times the same call in
//!   WASM beside this one);
//! - the animated scene's frame on this device: polygonize, upload, draw at 1280×720;
//! - the first cell walk per fragment at the bunny's vertices (the CPU twin): samples in the cells
//!   it reads, within its reach, inside the support; and the frame time with the support tested
//!   before a sample's attributes are read, against without, side by side (`bench surface`
//!   compares that walk with the row walk that replaced it).

use crate::bench_filtering::wait;
use crate::gpu::camera::OrbitCamera;
use crate::gpu::context::GpuContext;
use crate::gpu::surface_pass::{LookupOptions, SurfaceFrame, SurfacePass, SurfaceTarget};
use crate::mesh::metaballs;
use crate::noise::surface::{
    Falloff, Lookup, OBJECT_SIZE, SurfaceNoise, SurfaceSamples, sampler_params, surface_variance,
};
use crate::noise::{Colormap, Params};
use std::time::Instant;

/// The median of `runs` timings of `f`, in milliseconds.
fn median_ms(runs: usize, mut f: impl FnMut() -> Result<(), String>) -> Result<f64, String> {
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs {
        let started = Instant::now();
        f()?;
        times.push(started.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    Ok(times[runs / 2])
}

/// The median time of 9 polygonizations of the metaballs at `resolution`, one 1/60 s apart,
/// in ms, and the triangles of the last (web/bench-wasm.mjs times the same in WASM).
pub fn polygonize_ms(resolution: u32) -> Result<(f64, usize), String> {
    let mut time = 0.0;
    let mut triangles = 0;
    let ms = median_ms(9, || {
        time += 1.0 / 60.0;
        let mesh = metaballs::polygonize(time, resolution, OBJECT_SIZE).map_err(|e| e.0)?;
        triangles = mesh.triangle_count();
        Ok(())
    })?;
    Ok((ms, triangles))
}

pub fn run() -> Result<(), String> {
    let ctx = GpuContext::new_headless()?;
    println!("gabor-lab bench evolution on {}", ctx.describe());
    let params = Params::default();
    let sampler = sampler_params(&params, Falloff::Gaussian);
    let points = crate::sampling::poisson::sample(sampler.clone()).map_err(|e| e.0)?;
    let radius = crate::noise::kernel::support_radius(params.a);
    let samples = SurfaceSamples::new(&sampler, &points, params.seed, radius)?;

    println!("| metaballs | triangles | polygonize ms (median of 9) | upload ms |");
    println!("| --- | --- | --- | --- |");
    let mut pass = SurfacePass::new(&ctx.device);
    pass.set_samples(&ctx.device, &ctx.queue, &samples.grid)?;
    for resolution in [64, 128] {
        let (polygonize, triangles) = polygonize_ms(resolution)?;
        let mesh =
            metaballs::polygonize_with(1.0, resolution, OBJECT_SIZE, true).map_err(|e| e.0)?;
        let upload = median_ms(9, || {
            pass.set_mesh(&ctx.device, &ctx.queue, &mesh, Some(&mesh.principal))?;
            wait(&ctx)
        })?;
        println!("| resolution {resolution} | {triangles} | {polygonize:.2} | {upload:.2} |");
    }

    let (width, height) = (1280, 720);
    let target = SurfaceTarget::new(&ctx.device, width, height);
    let frame = |noise: SurfaceNoise| SurfaceFrame {
        noise,
        camera: OrbitCamera::around_origin(crate::app::state::DEFAULT_CAMERA),
        three_sigma: (3.0 * surface_variance(&params, Falloff::Gaussian, samples.density).sqrt())
            as f32,
        colormap: Colormap::Gray,
        show_samples: None,
        compare: false,
        versus: None,
    };
    let noise = SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0]);
    let mut time = 0.0;
    let animated = median_ms(5, || {
        time += 1.0 / 60.0;
        let mesh = metaballs::polygonize(time, 64, OBJECT_SIZE).map_err(|e| e.0)?;
        pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None)?;
        pass.render(&ctx.device, &ctx.queue, &target, &frame(noise));
        wait(&ctx)
    })?;
    ctx.check_errors()?;
    println!(
        "animated metaballs (resolution 64, {width}x{height}): {animated:.0} ms per frame: polygonize + upload + draw"
    );

    let bunny = crate::mesh::builtin("bunny")
        .map_err(|e| e.0)?
        .normalized(OBJECT_SIZE);
    let step = bunny.positions.len().div_ceil(1000);
    let vertices: Vec<([f32; 3], [f32; 3])> = (0..bunny.positions.len())
        .step_by(step)
        .map(|i| (bunny.positions[i], bunny.normals[i]))
        .collect();
    // The support's test before a sample's attributes are read, on the first cell walk (cells of
    // r; `bench surface` compares it with the row walk that replaced it).
    let noise = noise.with_lookup(Lookup::Cells);
    let cells = SurfaceSamples::for_lookup(&sampler, &points, params.seed, radius, Lookup::Cells)?;
    let stats = noise.visit_statistics(&cells.grid, vertices.iter().copied());
    let in_cells = stats.mean_in_cells;
    println!(
        "the cell walk per fragment at {} bunny vertices ({} impulses per kernel): {in_cells:.0} samples in the cells it reads, {:.0} within its reach (visited before), {:.0} inside the support (visited now: {:.2}x of those before, 1.00x of those that contribute); most {}, cap {}",
        stats.points,
        params.impulses,
        stats.mean_in_reach,
        stats.mean_contributing,
        stats.mean_in_reach / stats.mean_contributing,
        stats.max_contributing,
        crate::noise::surface::MAX_VISITS
    );

    let walk = |support_pretest| {
        SurfacePass::with_options(
            &ctx.device,
            LookupOptions {
                lookup: Lookup::Cells,
                support_pretest,
                ..Default::default()
            },
        )
    };
    let (mut pass, mut before) = (walk(true), walk(false));
    for p in [&mut pass, &mut before] {
        p.set_mesh(&ctx.device, &ctx.queue, &bunny, None)?;
        p.set_samples(&ctx.device, &ctx.queue, &cells.grid)?;
    }
    let (mut now_ms, mut before_ms) = (0.0, 0.0);
    for p in [&pass, &before] {
        p.render(&ctx.device, &ctx.queue, &target, &frame(noise));
        wait(&ctx)?;
    }
    let rounds = 3;
    for _ in 0..rounds {
        for (p, total) in [(&pass, &mut now_ms), (&before, &mut before_ms)] {
            let started = Instant::now();
            p.render(&ctx.device, &ctx.queue, &target, &frame(noise));
            wait(&ctx)?;
            *total += started.elapsed().as_secs_f64() * 1e3 / f64::from(rounds);
        }
    }
    ctx.check_errors()?;
    println!(
        "bunny {width}x{height}: {now_ms:.0} ms per frame visiting the support, {before_ms:.0} ms visiting the whole reach ({:.2}x)",
        now_ms / before_ms
    );
    Ok(())
}
