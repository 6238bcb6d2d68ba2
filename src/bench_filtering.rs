//! `gabor-lab bench filtering` (native only): what filtering and the anisotropic kernel cost,
//! as ratios of frame times measured side by side in one run on the same device (the plane at
//! 1024², the bunny at 1280×720, and the bunny at 320×180 for the aspect sweep), and what the
//! bump's gradient costs in both (bump 0 against bump 2). Prints figures;
//! it asserts nothing (speed is measured here, not tested).

use crate::gpu::camera::OrbitCamera;
use crate::gpu::context::GpuContext;
use crate::gpu::plane_pass::PlaneFrame;
use crate::gpu::surface_pass::{SurfaceFrame, SurfacePass, SurfaceTarget};
use crate::gpu::{NoiseTarget, PlanePass};
use crate::noise::params::{Filtering, Kernel, Output};
use crate::noise::surface::{
    Falloff, OBJECT_SIZE, SurfaceNoise, SurfaceSamples, sampler_params, surface_variance,
};
use crate::noise::{Colormap, Params, View};
use std::time::Instant;

/// Waits for the device's work (shared with `bench_evolution`).
pub(crate) fn wait(ctx: &GpuContext) -> Result<(), String> {
    ctx.device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        })
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// Milliseconds per frame of each `draw`, measured in turns (one frame of each per round, after
/// a warm-up frame each) so that a slow spell of the machine falls on all of them alike.
fn interleaved(ctx: &GpuContext, rounds: u32, draws: &[&dyn Fn()]) -> Result<Vec<f64>, String> {
    for draw in draws {
        draw();
        wait(ctx)?;
    }
    let mut totals = vec![0.0; draws.len()];
    for _ in 0..rounds {
        for (k, draw) in draws.iter().enumerate() {
            let started = Instant::now();
            draw();
            wait(ctx)?;
            totals[k] += started.elapsed().as_secs_f64() * 1e3;
        }
    }
    ctx.check_errors()?;
    Ok(totals.into_iter().map(|t| t / f64::from(rounds)).collect())
}

fn print_table(title: &str, names: &[String], ms: &[f64]) {
    println!("{title}");
    println!("| setting | ms per frame | vs first |");
    println!("| --- | --- | --- |");
    for (name, t) in names.iter().zip(ms) {
        println!("| {name} | {t:.0} | {:.2}x |", t / ms[0]);
    }
}

/// Milliseconds per frame of each plane frame, measured in turns.
fn plane_times(
    ctx: &GpuContext,
    pass: &PlanePass,
    target: &NoiseTarget,
    frames: &[PlaneFrame],
) -> Result<Vec<f64>, String> {
    let draws: Vec<Box<dyn Fn() + '_>> = frames
        .iter()
        .map(|f| Box::new(move || pass.render(&ctx.device, &ctx.queue, target, f)) as Box<dyn Fn()>)
        .collect();
    let refs: Vec<&dyn Fn()> = draws.iter().map(|d| d.as_ref()).collect();
    interleaved(ctx, 3, &refs)
}

fn plane(ctx: &GpuContext) -> Result<(), String> {
    let pass = PlanePass::new(&ctx.device);
    let target = NoiseTarget::new(&ctx.device, 1024, 1024);
    let view = View {
        origin: [0.0, 0.0],
        scale: 4.0,
    };
    let frame = |params: Params| PlaneFrame::new(&params, view, Colormap::Gray);
    let settings: Vec<(String, Params)> = vec![
        (
            "filtering=none".into(),
            Params {
                filtering: Filtering::None,
                ..Params::default()
            },
        ),
        (
            "filtering=isotropic".into(),
            Params {
                filtering: Filtering::Isotropic,
                ..Params::default()
            },
        ),
        ("filtering=anisotropic".into(), Params::default()),
        (
            "kernel=isotropic, filtering=anisotropic".into(),
            Params {
                kernel: Kernel::Isotropic,
                ..Params::default()
            },
        ),
    ];
    let frames: Vec<PlaneFrame> = settings.iter().map(|(_, p)| frame(p.clone())).collect();
    let ms = plane_times(ctx, &pass, &target, &frames)?;
    let names: Vec<String> = settings.into_iter().map(|(n, _)| n).collect();
    print_table(
        "== plane, 1024x1024, zoom 1/4, reference demo parameters",
        &names,
        &ms,
    );

    let mut names = vec!["kernel=gabor".to_string()];
    let mut params = vec![Params::default()];
    for aspect in [1.0, 4.0, 10.0] {
        names.push(format!("kernel=anisotropic, aspect={aspect}"));
        params.push(Params {
            kernel: Kernel::Anisotropic,
            aspect,
            ..Params::default()
        });
    }
    let frames: Vec<PlaneFrame> = params.into_iter().map(frame).collect();
    let ms = plane_times(ctx, &pass, &target, &frames)?;
    print_table(
        "== plane, 1024x1024, zoom 1/4: the anisotropic kernel (eq. 13), filtered",
        &names,
        &ms,
    );
    plane_bump(ctx, &pass, &target, view)
}

/// What the bump's gradient costs (issue 20): the same noise with bump 0 and bump 2, its
/// impulses made per pixel and per frame.
fn plane_bump(
    ctx: &GpuContext,
    pass: &PlanePass,
    target: &NoiseTarget,
    view: View,
) -> Result<(), String> {
    use crate::noise::plane_tiles::PlaneImpulses;
    let mut names = Vec::new();
    let mut frames = Vec::new();
    for impulses in [PlaneImpulses::PerPixel, PlaneImpulses::PerFrame] {
        for (bump, output) in [
            (0.0, Output::Noise),
            (2.0, Output::Noise),
            (2.0, Output::Shading),
        ] {
            names.push(format!(
                "plane_impulses={}, bump={bump}, output={}",
                impulses.name(),
                output.name()
            ));
            let params = Params {
                bump,
                output,
                ..Params::default()
            };
            frames.push(PlaneFrame {
                impulses,
                ..PlaneFrame::new(&params, view, Colormap::Gray)
            });
        }
    }
    let ms = plane_times(ctx, pass, target, &frames)?;
    print_table(
        "== plane, 1024x1024, zoom 1/4, filtered: the bump's exact gradient (bump 0 against 2)",
        &names,
        &ms,
    );
    Ok(())
}

/// The bunny with its own samples for `params`, ready to draw.
fn surface_scene(
    ctx: &GpuContext,
    params: &Params,
) -> Result<(SurfacePass, SurfaceFrame, usize), String> {
    let mesh = crate::mesh::builtin("bunny")
        .map_err(|e| e.to_string())?
        .normalized(OBJECT_SIZE);
    let sampler = sampler_params(params, Falloff::Gaussian);
    let points = crate::sampling::poisson::sample(sampler.clone()).map_err(|e| e.0)?;
    let radius = crate::noise::kernel::support_radius(params.a);
    let samples = SurfaceSamples::new(&sampler, &points, params.seed, radius)?;
    let mut pass = SurfacePass::new(&ctx.device);
    pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None)?;
    pass.set_samples(&ctx.device, &ctx.queue, &samples.grid)?;
    let sigma = surface_variance(params, Falloff::Gaussian, samples.density).sqrt();
    let frame = SurfaceFrame {
        noise: SurfaceNoise::new(params, Falloff::Gaussian, [0.0, 1.0, 0.0]),
        camera: OrbitCamera::around_origin(crate::app::state::DEFAULT_CAMERA),
        three_sigma: (3.0 * sigma) as f32,
        colormap: Colormap::Gray,
        show_samples: None,
        compare: false,
        versus: None,
    };
    Ok((pass, frame, points.len()))
}

fn surface(
    ctx: &GpuContext,
    title: &str,
    size: (u32, u32),
    settings: Vec<(String, Params)>,
) -> Result<(), String> {
    let target = SurfaceTarget::new(&ctx.device, size.0, size.1);
    let mut scenes = Vec::new();
    let mut names = Vec::new();
    for (name, params) in settings {
        let (pass, frame, count) = surface_scene(ctx, &params)?;
        names.push(format!(
            "{name} ({count} samples, reach {:.1})",
            frame.noise.reach()
        ));
        scenes.push((pass, frame));
    }
    let draws: Vec<Box<dyn Fn()>> = scenes
        .iter()
        .map(|(pass, frame)| {
            let target = &target;
            Box::new(move || pass.render(&ctx.device, &ctx.queue, target, frame)) as Box<dyn Fn()>
        })
        .collect();
    let refs: Vec<&dyn Fn()> = draws.iter().map(|d| d.as_ref()).collect();
    let ms = interleaved(ctx, 2, &refs)?;
    print_table(title, &names, &ms);
    Ok(())
}

pub fn run() -> Result<(), String> {
    let ctx = GpuContext::new_headless()?;
    println!("gabor-lab bench filtering on {}", ctx.describe());
    plane(&ctx)?;
    let with = |filtering| Params {
        filtering,
        ..Params::default()
    };
    surface(
        &ctx,
        "== surface, the bunny at 1280x720, 64 impulses per kernel",
        (1280, 720),
        vec![
            ("filtering=none".into(), with(Filtering::None)),
            ("filtering=anisotropic".into(), with(Filtering::Anisotropic)),
        ],
    )?;
    let mut settings = vec![("kernel=gabor".to_string(), Params::default())];
    for aspect in [1.0, 4.0, 10.0] {
        settings.push((
            format!("kernel=anisotropic, aspect={aspect}"),
            Params {
                kernel: Kernel::Anisotropic,
                aspect,
                ..Params::default()
            },
        ));
    }
    surface(
        &ctx,
        "== surface, the bunny at 320x180: the anisotropic kernel (the query reaches r·√(aspect²+1))",
        (320, 180),
        settings,
    )?;
    let bumped = |bump, output| Params {
        bump,
        output,
        ..Params::default()
    };
    surface(
        &ctx,
        "== surface, the bunny at 1280x720, filtered: the bump's exact gradient (bump 0 against 2)",
        (1280, 720),
        vec![
            ("bump=0".into(), bumped(0.0, Output::Noise)),
            ("bump=2".into(), bumped(2.0, Output::Noise)),
            (
                "bump=2, output=shading".into(),
                bumped(2.0, Output::Shading),
            ),
        ],
    )
}
