//! The command line (native only): `render` an image to PNG and raw f32, `bench` the CPU and GPU.
//! A bad flag or value exits with status 2 and a message naming what is allowed.

use crate::app::state::AppState;
use crate::gpu::PlanePass;
use crate::gpu::context::GpuContext;
use crate::gpu::plane_pass::PlaneFrame;
use crate::noise::colormap::display_output;
use crate::sampling::PoissonParams;
use std::time::Instant;

pub const USAGE: &str = "\
usage:
  gabor-lab [window] [--set NAME=VALUE]... [--open FILE.glb]
                                 open the desktop app (with those settings, that model)
  gabor-lab render --mode plane --size N [--set NAME=VALUE]... --out FILE.png
                   [--raw FILE.f32] [--backend gpu|cpu] [--params FILE.json]
  gabor-lab render --mode surface --mesh NAME|PATH [--set NAME=VALUE]...
                   [--camera YAW,PITCH,DISTANCE] --size WxH --out FILE.png [--raw FILE.f32]
  gabor-lab sample --radius R [--candidates K] [--strategy annulus|sphere|random] [--box X,Y,Z]
                   [--seed S] [--out FILE.f32] [--max-samples N]
  gabor-lab bench [--size N] [--frames N]
  gabor-lab bench surface
  gabor-lab bench filtering
  gabor-lab bench evolution
  gabor-lab bench polygonize
names for --set: kernel (gabor|isotropic|cosine|anisotropic), magnitude, a, f0, omega0,
                 impulses, seed, truncation (hard|smooth), aspect (0.1-10),
                 filtering (none|isotropic|anisotropic), filter_width (0.1-4),
                 output (noise|phase|intensity|phasor|distortion), compare (true|false),
                 colormap (gray|viridis|coolwarm), zoom, pan_x, pan_y,
                 method (setup-free|solid|uv), versus (none|setup-free|solid|uv),
                 uv_scale (auto|0.01-1000000), strategy (annulus|sphere|random),
                 falloff (gaussian|linear), direction (X,Y,Z)
meshes: icosphere, torus, cube, square, bunny, metaballs (at --set time=T, resolution=N), or a
.glb / .gltf file (method=uv needs texture coordinates: the first four, or a file's TEXCOORD_0)";

/// How a command failed: bad usage (exit 2) or a failure while running (exit 1).
#[derive(Debug)]
pub enum CliError {
    Usage(String),
    Failed(String),
}

impl CliError {
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) => 2,
            CliError::Failed(_) => 1,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Usage(m) => write!(f, "{m}\n\n{USAGE}"),
            CliError::Failed(m) => write!(f, "{m}"),
        }
    }
}

fn usage(message: impl Into<String>) -> CliError {
    CliError::Usage(message.into())
}

/// Flags as (name, value) pairs; every flag takes a value.
fn parse_flags(args: &[String], allowed: &[&str]) -> Result<Vec<(String, String)>, CliError> {
    let mut flags = Vec::new();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let name = flag
            .strip_prefix("--")
            .filter(|n| allowed.contains(n))
            .ok_or_else(|| {
                usage(format!(
                    "unknown argument '{flag}'; allowed: {}",
                    allowed
                        .iter()
                        .map(|a| format!("--{a}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?;
        let value = it
            .next()
            .ok_or_else(|| usage(format!("--{name} needs a value")))?;
        flags.push((name.to_string(), value.clone()));
    }
    Ok(flags)
}

fn parse_size(text: &str) -> Result<(u32, u32), CliError> {
    let parse = |t: &str| t.parse::<u32>().ok().filter(|n| (1..=8192).contains(n));
    let (w, h) = match text.split_once('x') {
        Some((w, h)) => (parse(w), parse(h)),
        None => (parse(text), parse(text)),
    };
    match (w, h) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(usage(format!(
            "--size '{text}': allowed N or WxH with N from 1 to 8192"
        ))),
    }
}

/// Runs the command line; returns the process exit code.
pub fn run(args: &[String]) -> i32 {
    let result = match args.first().map(String::as_str) {
        Some("render") => render(&args[1..]),
        Some("sample") => sample(&args[1..]),
        Some("bench") => bench(&args[1..]),
        Some("help" | "--help" | "-h") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(usage(format!(
            "unknown command '{other}'; allowed: render, bench"
        ))),
        None => Err(usage("no command")),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("gabor-lab: {e}");
            e.exit_code()
        }
    }
}

struct RenderJob {
    state: AppState,
    /// A built-in mesh or a glTF path (surface mode).
    mesh: Option<String>,
    size: (u32, u32),
    out: Option<String>,
    raw: Option<String>,
    cpu: bool,
}

fn parse_render(args: &[String]) -> Result<RenderJob, CliError> {
    let flags = parse_flags(
        args,
        &[
            "mode", "size", "set", "out", "raw", "backend", "params", "mesh", "camera",
        ],
    )?;
    let mut job = RenderJob {
        state: AppState::default(),
        mesh: None,
        size: (512, 512),
        out: None,
        raw: None,
        cpu: false,
    };
    // --params first, so --set overrides it wherever it stands.
    for (_, path) in flags.iter().filter(|(n, _)| n == "params") {
        job.state.params = read_params(path).map_err(|e| usage(format!("--params {path}: {e}")))?;
    }
    for (name, value) in &flags {
        match name.as_str() {
            "mode" if value == "plane" || value == "surface" => job
                .state
                .set("mode", value)
                .map_err(|e| usage(e.to_string()))?,
            "mode" => return Err(usage(format!("--mode '{value}': allowed: plane, surface"))),
            "mesh" => job.mesh = Some(value.clone()),
            "camera" => job
                .state
                .set("camera", value)
                .map_err(|e| usage(format!("--camera {e}")))?,
            "size" => job.size = parse_size(value)?,
            "set" => {
                let (key, v) = value
                    .split_once('=')
                    .ok_or_else(|| usage(format!("--set '{value}': expected NAME=VALUE")))?;
                job.state
                    .set(key, v)
                    .map_err(|e| usage(format!("--set {e}")))?;
            }
            "out" => job.out = Some(value.clone()),
            "raw" => job.raw = Some(value.clone()),
            "backend" => match value.as_str() {
                "gpu" => job.cpu = false,
                "cpu" => job.cpu = true,
                _ => return Err(usage(format!("--backend '{value}': allowed: gpu, cpu"))),
            },
            _ => {}
        }
    }
    if job.out.is_none() && job.raw.is_none() {
        return Err(usage("render needs --out FILE.png (and/or --raw FILE.f32)"));
    }
    let surface = job.state.mode == crate::app::state::Mode::Surface;
    if surface && job.cpu {
        return Err(usage(
            "--backend cpu renders the plane only; the surface renders on the GPU",
        ));
    }
    if !surface && job.mesh.is_some() {
        return Err(usage("--mesh needs --mode surface"));
    }
    Ok(job)
}

/// The most bytes a `--params` file may have: a parameter set is a few hundred bytes.
pub const MAX_PARAMS_BYTES: u64 = 1 << 20;

/// Reads a `--params` file: a regular file of at most [`MAX_PARAMS_BYTES`] (so /dev/zero or a
/// pipe is refused at once), holding the JSON that [`parse_params`] accepts.
fn read_params(path: &str) -> Result<crate::noise::Params, String> {
    let limit = format!("the limit of {MAX_PARAMS_BYTES} bytes for a parameter file");
    let bytes =
        crate::mesh::gltf_load::read_file(std::path::Path::new(path), MAX_PARAMS_BYTES, &limit)
            .map_err(|reason| format!("cannot read it: {reason}"))?;
    parse_params(&bytes)
}

/// The noise parameters from a `--params` file's bytes: UTF-8 JSON, every key known, every value
/// in range (`Params::from_json`).
pub fn parse_params(bytes: &[u8]) -> Result<crate::noise::Params, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("it is not UTF-8 text ({e})"))?;
    crate::noise::Params::from_json(text).map_err(|e| e.to_string())
}

fn render(args: &[String]) -> Result<(), CliError> {
    let job = parse_render(args)?;
    if job.state.mode == crate::app::state::Mode::Surface {
        return render_surface(&job);
    }
    let (width, height) = job.size;
    let frame = PlaneFrame {
        compare: job.state.compare,
        ..PlaneFrame::new(&job.state.params, job.state.view(), job.state.colormap)
    };
    let started = Instant::now();
    let (raw, rgba) = if job.cpu {
        let raw = frame
            .noise
            .render(width, height, &frame.view, frame.compare);
        let rgba = raw
            .iter()
            .flat_map(|&n| {
                let [r, g, b] =
                    frame
                        .colormap
                        .map(display_output(n, frame.noise.output, frame.three_sigma));
                [r, g, b, 255]
            })
            .collect();
        (raw, rgba)
    } else {
        let ctx = GpuContext::new_headless().map_err(CliError::Failed)?;
        let pass = PlanePass::new(&ctx.device);
        let image = ctx
            .render_plane(&pass, &frame, width, height)
            .map_err(CliError::Failed)?;
        (image.raw, image.rgba)
    };
    let seconds = started.elapsed().as_secs_f64();
    if let Some(path) = &job.out {
        image::save_buffer(path, &rgba, width, height, image::ColorType::Rgba8)
            .map_err(|e| CliError::Failed(format!("writing {path}: {e}")))?;
    }
    if let Some(path) = &job.raw {
        let bytes: Vec<u8> = raw.iter().flat_map(|v| v.to_le_bytes()).collect();
        std::fs::write(path, bytes)
            .map_err(|e| CliError::Failed(format!("writing {path}: {e}")))?;
    }
    let backend = if job.cpu { "cpu" } else { "gpu" };
    println!(
        "{{\"width\":{width},\"height\":{height},\"backend\":\"{backend}\",\"seconds\":{seconds:.4},\"sigma\":{:.6}}}",
        frame.three_sigma / 3.0
    );
    Ok(())
}

/// Writes the PNG and the raw f32 values a render asked for.
fn write_outputs(job: &RenderJob, raw: &[f32], rgba: &[u8]) -> Result<(), CliError> {
    let (width, height) = job.size;
    if let Some(path) = &job.out {
        image::save_buffer(path, rgba, width, height, image::ColorType::Rgba8)
            .map_err(|e| CliError::Failed(format!("writing {path}: {e}")))?;
    }
    if let Some(path) = &job.raw {
        let bytes: Vec<u8> = raw.iter().flat_map(|v| v.to_le_bytes()).collect();
        std::fs::write(path, bytes)
            .map_err(|e| CliError::Failed(format!("writing {path}: {e}")))?;
    }
    Ok(())
}

/// `render --mode surface`: the mesh (scaled to the object size), its samples (`strategy`), the
/// surface pass by `method` (and `versus` on the left half), read back.
fn render_surface(job: &RenderJob) -> Result<(), CliError> {
    use crate::gpu::camera::OrbitCamera;
    use crate::gpu::surface_pass::{SurfaceFrame, SurfacePass};
    use crate::noise::params::Method;
    use crate::noise::surface::{
        OBJECT_SIZE, SurfaceNoise, SurfaceSamples, method_variance, resolved_uv_scale,
        sampler_params_for,
    };
    let state = &job.state;
    let name = job
        .mesh
        .clone()
        .unwrap_or_else(|| state.surface.mesh.clone());
    let bad_mesh = |e: String| usage(format!("--mesh {name}: {e}"));
    let mesh = if crate::mesh::evolves(&name) {
        let evolution = crate::mesh::Evolution {
            time: state.surface.time,
            resolution: state.surface.resolution,
            curvature: state.surface.orientation == crate::noise::surface::Orientation::Curvature,
        };
        crate::mesh::builtin_in_object_space(&name, OBJECT_SIZE, evolution)
            .map_err(|e| bad_mesh(e.0))?
    } else {
        let mesh = crate::mesh::load(&name).map_err(|e| bad_mesh(e.0))?;
        mesh.validate().map_err(|e| bad_mesh(e.0))?;
        mesh.normalized(OBJECT_SIZE)
    };
    let texture_scale = mesh.texture_scale();
    let methods = [Some(state.params.method), state.versus];
    if texture_scale.is_none() && methods.contains(&Some(Method::Uv)) {
        return Err(bad_mesh(
            "it has no texture coordinates (a glTF TEXCOORD_0), so method=uv (or versus=uv) \
             cannot be drawn on it; use setup-free or solid"
                .to_string(),
        ));
    }
    let orientation = state.surface.orientation;
    let guides = crate::noise::surface::mesh_guides(&mesh, orientation)
        .map_err(|e| bad_mesh(format!("orientation={}: {e}", orientation.name())))?;
    let started = Instant::now();
    let falloff = state.surface.falloff;
    let sampler = sampler_params_for(&state.params, falloff, state.sampler.strategy);
    let points = crate::sampling::poisson::sample(sampler.clone()).map_err(|e| usage(e.0))?;
    let radius = crate::noise::kernel::support_radius(state.params.a);
    let samples = SurfaceSamples::new(&sampler, &points, state.params.seed, radius)
        .map_err(CliError::Failed)?;
    let sampling_seconds = started.elapsed().as_secs_f64();
    let ctx = GpuContext::new_headless().map_err(CliError::Failed)?;
    let mut pass = SurfacePass::new(&ctx.device);
    pass.set_mesh(&ctx.device, &ctx.queue, &mesh, guides.as_deref())
        .map_err(CliError::Failed)?;
    pass.set_samples(&ctx.device, &ctx.queue, &samples.grid)
        .map_err(CliError::Failed)?;
    let sigma_of = |method| method_variance(&state.params, method, falloff, samples.density).sqrt();
    let sigma = sigma_of(state.params.method);
    let frame = SurfaceFrame {
        noise: SurfaceNoise::new(&state.params, falloff, state.surface.direction)
            .with_orientation(orientation)
            .with_uv_scale(resolved_uv_scale(&state.params, texture_scale)),
        camera: OrbitCamera::around_origin(state.surface.camera),
        three_sigma: (3.0 * sigma) as f32,
        colormap: state.colormap,
        show_samples: state
            .surface
            .show_samples
            .then(|| sampler.radius as f32 / 3.0),
        compare: state.compare,
        versus: state.versus.map(|v| (v, (3.0 * sigma_of(v)) as f32)),
    };
    let (width, height) = job.size;
    let started = Instant::now();
    let image = ctx
        .render_surface(&pass, &frame, width, height)
        .map_err(CliError::Failed)?;
    let seconds = started.elapsed().as_secs_f64();
    write_outputs(job, &image.raw, &image.rgba)?;
    let covered = image.raw.iter().filter(|v| v.is_finite()).count();
    let line = serde_json::json!({
        "width": width,
        "height": height,
        "mesh": name,
        "triangles": mesh.triangle_count(),
        "method": state.params.method.name(),
        "versus": state.versus.map(Method::name),
        "uv_scale": texture_scale.map(|_| frame.noise.uv_scale),
        "strategy": state.sampler.strategy.name(),
        "samples": points.len(),
        "sampling_seconds": round4(sampling_seconds),
        "seconds": round4(seconds),
        "sigma": sigma,
        "versus_sigma": state.versus.map(sigma_of),
        "covered_pixels": covered,
    });
    println!("{line}");
    Ok(())
}

/// Seconds to 0.1 ms, as the JSON lines print them.
fn round4(seconds: f64) -> f64 {
    (seconds * 1e4).round() / 1e4
}

fn bench(args: &[String]) -> Result<(), CliError> {
    if args.first().map(String::as_str) == Some("surface") {
        return bench_surface();
    }
    if args.first().map(String::as_str) == Some("filtering") {
        return crate::bench_filtering::run().map_err(CliError::Failed);
    }
    if args.first().map(String::as_str) == Some("evolution") {
        return crate::bench_evolution::run().map_err(CliError::Failed);
    }
    if args.first().map(String::as_str) == Some("polygonize") {
        for resolution in [64, 128] {
            let (ms, triangles) =
                crate::bench_evolution::polygonize_ms(resolution).map_err(CliError::Failed)?;
            println!("{{\"resolution\":{resolution},\"triangles\":{triangles},\"ms\":{ms:.3}}}");
        }
        return Ok(());
    }
    let flags = parse_flags(args, &["size", "frames"])?;
    let mut size = 1024;
    let mut frames = 10;
    for (name, value) in &flags {
        let n = value.parse::<u32>().ok().filter(|n| (1..=8192).contains(n));
        let n = n.ok_or_else(|| usage(format!("--{name} '{value}': allowed 1 to 8192")))?;
        if name == "size" { size = n } else { frames = n }
    }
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
    let pass = PlanePass::new(&ctx.device);
    let target = crate::gpu::NoiseTarget::new(&ctx.device, size, size);
    let wait = |ctx: &GpuContext| {
        ctx.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| CliError::Failed(e.to_string()))
    };
    pass.render(&ctx.device, &ctx.queue, &target, &frame); // warm-up: pipeline compilation
    wait(&ctx)?;
    let started = Instant::now();
    for _ in 0..frames {
        pass.render(&ctx.device, &ctx.queue, &target, &frame);
        wait(&ctx)?;
    }
    let gpu_seconds = started.elapsed().as_secs_f64() / f64::from(frames);
    ctx.check_errors().map_err(CliError::Failed)?;
    println!(
        "gpu: {size}x{size} frame in {:.1} ms ({:.3} M evaluations/s) on {}",
        gpu_seconds * 1e3,
        f64::from(size) * f64::from(size) / gpu_seconds / 1e6,
        ctx.describe()
    );
    Ok(())
}

/// `sample`: Bridson in the box [0, X] × [0, Y] × [0, Z]; x, y, z as little-endian f32 triples.
fn sample(args: &[String]) -> Result<(), CliError> {
    use crate::sampling::poisson::{PoissonParams, PoissonSampler, Strategy, packing_fraction};
    let flags = parse_flags(
        args,
        &[
            "radius",
            "candidates",
            "strategy",
            "box",
            "seed",
            "out",
            "max-samples",
        ],
    )?;
    let mut params = PoissonParams::<3>::new(f64::NAN);
    let mut candidates = None;
    let mut out = None;
    for (name, value) in &flags {
        let bad = |allowed: &str| usage(format!("--{name} '{value}': allowed {allowed}"));
        match name.as_str() {
            "radius" => params.radius = value.parse().map_err(|_| bad("a number above 0"))?,
            "candidates" => {
                candidates = Some(
                    value
                        .parse()
                        .map_err(|_| bad("a whole number from 1 to 1000"))?,
                )
            }
            "strategy" => {
                params.strategy =
                    Strategy::from_name(value).ok_or_else(|| bad("annulus, sphere, random"))?
            }
            "box" => {
                let parts: Vec<f64> = value
                    .split(',')
                    .map(|x| x.trim().parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| bad("X,Y,Z"))?;
                params.max = <[f64; 3]>::try_from(parts).map_err(|_| bad("X,Y,Z"))?;
            }
            "seed" => params.seed = value.parse().map_err(|_| bad("a whole number from 0"))?,
            "out" => out = Some(value.clone()),
            "max-samples" => {
                let ceiling = crate::sampling::poisson::MAX_SAMPLES_CEILING;
                params.max_samples = value
                    .parse()
                    .ok()
                    .filter(|n| (1..=ceiling).contains(n))
                    .ok_or_else(|| {
                        bad(&format!(
                            "a whole number from 1 to {ceiling} (each sample takes about 100 \
                             bytes of memory)"
                        ))
                    })?
            }
            _ => {}
        }
    }
    if flags.iter().all(|(n, _)| n != "radius") {
        return Err(usage("sample needs --radius R"));
    }
    params.candidates = candidates.unwrap_or(params.strategy.default_candidates());
    let sampler = PoissonSampler::new(params.clone()).map_err(|e| usage(e.0))?;
    let started = Instant::now();
    let points = sampler.run();
    let seconds = started.elapsed().as_secs_f64();
    if let Some(path) = &out {
        let bytes: Vec<u8> = points
            .iter()
            .flat_map(|p| p.iter().flat_map(|&x| (x as f32).to_le_bytes()))
            .collect();
        std::fs::write(path, bytes)
            .map_err(|e| CliError::Failed(format!("writing {path}: {e}")))?;
    }
    println!(
        "{{\"points\":{},\"seconds\":{seconds:.4},\"strategy\":\"{}\",\"candidates\":{},\"radius\":{},\"packing_fraction\":{:.4}}}",
        points.len(),
        params.strategy.name(),
        params.candidates,
        params.radius,
        packing_fraction(&params, points.len())
    );
    Ok(())
}

/// `bench surface`: frame time of the bunny at 1280×720 for about 10 k, 100 k and 1 M samples in
/// the box at a fixed number of samples per kernel support (a scaled with the cube root of the
/// count), and the brute-force loop over all samples at 10 k beside the grid.
fn bench_surface() -> Result<(), CliError> {
    use crate::gpu::camera::OrbitCamera;
    use crate::gpu::surface_pass::{SurfaceFrame, SurfacePass, SurfaceTarget};
    use crate::noise::surface::{
        Falloff, OBJECT_SIZE, SurfaceNoise, SurfaceSamples, sampler_params, surface_variance,
    };
    let (width, height) = (1280, 720);
    let mesh = crate::mesh::builtin("bunny")
        .map_err(|e| CliError::Failed(e.to_string()))?
        .normalized(OBJECT_SIZE);
    let ctx = GpuContext::new_headless().map_err(CliError::Failed)?;
    println!(
        "gabor-lab bench surface: bunny, {width}x{height}, 64 impulses per kernel, on {}",
        ctx.describe()
    );
    println!("| samples | a | visited per fragment (mean) | lookup | ms per frame |");
    println!("| --- | --- | --- | --- | --- |");
    // At a = 0.05 the box holds about 70 k samples; the count goes about as a³ (the box's
    // margin, one kernel radius, shrinks as a grows): these give about 10 k, 100 k and 1 M.
    for (a, brute) in [
        (0.0232f32, false),
        (0.0232, true),
        (0.0571, false),
        (0.1325, false),
    ] {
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
        let samples =
            SurfaceSamples::new(&sampler, &points, 0, radius).map_err(CliError::Failed)?;
        let mut pass = SurfacePass::with_lookup(&ctx.device, !brute);
        pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None)
            .map_err(CliError::Failed)?;
        pass.set_samples(&ctx.device, &ctx.queue, &samples.grid)
            .map_err(CliError::Failed)?;
        let frame = SurfaceFrame {
            noise: SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0]),
            camera: OrbitCamera::around_origin(crate::app::state::DEFAULT_CAMERA),
            three_sigma: (3.0
                * surface_variance(&params, Falloff::Gaussian, samples.density).sqrt())
                as f32,
            colormap: crate::noise::Colormap::Gray,
            show_samples: None,
            compare: false,
            versus: None,
        };
        let target = SurfaceTarget::new(&ctx.device, width, height);
        let wait = || {
            ctx.device
                .poll(wgpu::PollType::Wait {
                    submission_index: None,
                    timeout: None,
                })
                .map_err(|e| CliError::Failed(e.to_string()))
        };
        pass.render(&ctx.device, &ctx.queue, &target, &frame);
        wait()?;
        let frames = if brute { 1 } else { 3 };
        let started = Instant::now();
        for _ in 0..frames {
            pass.render(&ctx.device, &ctx.queue, &target, &frame);
            wait()?;
        }
        let ms = started.elapsed().as_secs_f64() * 1e3 / f64::from(frames);
        ctx.check_errors().map_err(CliError::Failed)?;
        let visited = samples.density * 4.0 / 3.0
            * std::f64::consts::PI
            * (f64::from(radius) * std::f64::consts::SQRT_2).powi(3);
        println!(
            "| {} | {a} | {visited:.0} | {} | {ms:.0} |",
            points.len(),
            if brute { "brute force" } else { "grid" }
        );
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
