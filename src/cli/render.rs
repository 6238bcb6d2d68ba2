//! `render`: the plane (on the GPU, or through the CPU reference) or a surface (on the GPU), to a
//! PNG and raw f32, with a JSON line of what was drawn.

use super::{CliError, usage};
use crate::app::state::AppState;
use crate::gpu::PlanePass;
use crate::gpu::context::GpuContext;
use crate::gpu::plane_pass::PlaneFrame;
use crate::noise::colormap::display_output;
use crate::noise::plane_tiles::PlaneImpulses;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// What to draw (default: the settings' `mode`, else plane).
    #[arg(long, value_enum)]
    mode: Option<RenderMode>,
    /// N or WxH pixels, each from 1 to 8192.
    #[arg(long, value_parser = parse_size, default_value = "512")]
    size: (u32, u32),
    /// A setting, as in the page's URL (`gabor-lab --help` lists them); repeatable, applied
    /// after --params, --mode and --camera.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// The colour-mapped image, as PNG.
    #[arg(long, value_name = "FILE.png")]
    out: Option<PathBuf>,
    /// The raw values (before the display mapping) as little-endian f32, row-major.
    #[arg(long, value_name = "FILE.f32")]
    raw: Option<PathBuf>,
    /// Where the plane is computed: the GPU pass the app uses, or the CPU reference.
    #[arg(long, value_enum, default_value = "gpu")]
    backend: Backend,
    /// The noise parameters as JSON (every key optional, every value checked).
    #[arg(long, value_name = "FILE.json")]
    params: Option<PathBuf>,
    /// The surface's mesh: a built-in name or a .glb / .gltf file (surface mode).
    #[arg(long, value_name = "NAME|PATH")]
    mesh: Option<String>,
    /// The surface's orbit camera.
    #[arg(long, value_name = "YAW,PITCH,DISTANCE")]
    camera: Option<String>,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
enum RenderMode {
    Plane,
    Surface,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq)]
enum Backend {
    Gpu,
    Cpu,
}

/// A render as asked for: the settings, the mesh, the size and the outputs.
struct RenderJob {
    state: AppState,
    /// A built-in mesh or a glTF path (surface mode).
    mesh: Option<String>,
    size: (u32, u32),
    out: Option<PathBuf>,
    raw: Option<PathBuf>,
    cpu: bool,
}

impl RenderJob {
    /// The settings in order (--params, --mode, --camera, then each --set), checked together.
    fn new(args: RenderArgs) -> Result<Self, CliError> {
        let mut state = AppState::default();
        if let Some(path) = &args.params {
            state.params = read_params(path)
                .map_err(|e| usage(format!("--params {}: {e}", path.display())))?;
        }
        if let Some(mode) = args.mode {
            let name = if mode == RenderMode::Plane {
                "plane"
            } else {
                "surface"
            };
            state.set("mode", name).map_err(|e| usage(e.to_string()))?;
        }
        if let Some(camera) = &args.camera {
            state
                .set("camera", camera)
                .map_err(|e| usage(format!("--camera {e}")))?;
        }
        for pair in &args.set {
            let (key, value) = pair
                .split_once('=')
                .ok_or_else(|| usage(format!("--set '{pair}': expected NAME=VALUE")))?;
            state
                .set(key, value)
                .map_err(|e| usage(format!("--set {e}")))?;
        }
        let job = Self {
            state,
            mesh: args.mesh,
            size: args.size,
            out: args.out,
            raw: args.raw,
            cpu: args.backend == Backend::Cpu,
        };
        if job.out.is_none() && job.raw.is_none() {
            return Err(usage("render needs --out FILE.png (and/or --raw FILE.f32)"));
        }
        let surface = job.state.mode == crate::app::state::Mode::Surface;
        if surface && job.cpu {
            return Err(usage(
                "--backend cpu renders the plane only; the surface renders on the GPU",
            ));
        }
        if job.state.mode == crate::app::state::Mode::Samples {
            return Err(usage(
                "render draws mode=plane or mode=surface; for the samples, use `gabor-lab sample`",
            ));
        }
        if !surface && job.mesh.is_some() {
            return Err(usage("--mesh needs --mode surface"));
        }
        if let Some(out) = &job.out {
            let png = out
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("png"));
            if !png {
                return Err(usage(format!(
                    "--out {}: the image is written as PNG; name it FILE.png",
                    out.display()
                )));
            }
            check_writable("--out", out)?;
        }
        if let Some(raw) = &job.raw {
            check_writable("--raw", raw)?;
        }
        Ok(job)
    }
}

/// `N` or `WxH`, each from 1 to 8192.
fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let parse = |t: &str| t.parse::<u32>().ok().filter(|n| (1..=8192).contains(n));
    let (w, h) = match text.split_once('x') {
        Some((w, h)) => (parse(w), parse(h)),
        None => (parse(text), parse(text)),
    };
    match (w, h) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(format!("'{text}': allowed N or WxH with N from 1 to 8192")),
    }
}

/// `render`: the plane or a surface.
pub fn run(args: RenderArgs) -> Result<(), CliError> {
    let job = RenderJob::new(args)?;
    if job.state.mode == crate::app::state::Mode::Surface {
        return render_surface(&job);
    }
    render_plane(&job)
}

/// The most bytes a `--params` file may have: a parameter set is a few hundred bytes.
pub const MAX_PARAMS_BYTES: u64 = 1 << 20;

/// Reads a `--params` file: a regular file of at most [`MAX_PARAMS_BYTES`] (so /dev/zero or a
/// pipe is refused at once), holding the JSON that [`parse_params`] accepts.
fn read_params(path: &std::path::Path) -> Result<crate::noise::Params, String> {
    let limit = format!("the limit of {MAX_PARAMS_BYTES} bytes for a parameter file");
    let bytes = crate::mesh::gltf_load::read_file(path, MAX_PARAMS_BYTES, &limit)
        .map_err(|reason| format!("cannot read it: {reason}"))?;
    parse_params(&bytes)
}

/// The noise parameters from a `--params` file's bytes: UTF-8 JSON, every key known, every value
/// in range (`Params::from_json`).
pub fn parse_params(bytes: &[u8]) -> Result<crate::noise::Params, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("it is not UTF-8 text ({e})"))?;
    crate::noise::Params::from_json(text).map_err(|e| e.to_string())
}

/// `render --mode plane`: the GPU pass, or the CPU reference, with the same display mapping.
fn render_plane(job: &RenderJob) -> Result<(), CliError> {
    let (width, height) = job.size;
    let frame = PlaneFrame {
        compare: job.state.compare,
        impulses: job.state.plane_impulses,
        ..PlaneFrame::new(&job.state.params, job.state.view(), job.state.colormap)
    };
    // Where the impulses came from, and why not from where the setting said.
    let mut impulses = (PlaneImpulses::PerPixel, None);
    let started = Instant::now();
    let (raw, rgba) = if job.cpu {
        if frame.impulses == PlaneImpulses::PerFrame {
            impulses.1 = Some("the CPU reference makes them per pixel".to_string());
        }
        let (raw, lambert) = frame
            .noise
            .render_lit(width, height, &frame.view, frame.compare);
        let rgba = raw
            .iter()
            .enumerate()
            .flat_map(|(k, &n)| {
                let [r, g, b] = match &lambert {
                    // Lit (a bump, or the shading shown), as shaders/plane.wgsl shade_lit.
                    Some(lambert) => frame.noise.light.colour(
                        frame.colormap,
                        frame.noise.output,
                        n,
                        lambert[k],
                        frame.three_sigma,
                    ),
                    None => {
                        frame
                            .colormap
                            .map(display_output(n, frame.noise.output, frame.three_sigma))
                    }
                };
                [r, g, b, 255]
            })
            .collect();
        (raw, rgba)
    } else {
        let ctx = GpuContext::new_headless().map_err(CliError::Failed)?;
        let pass = PlanePass::new(&ctx.device);
        match pass.tile_window(&ctx.device, &frame, width, height) {
            Ok(_) => impulses.0 = PlaneImpulses::PerFrame,
            Err(why) if frame.impulses == PlaneImpulses::PerFrame => impulses.1 = Some(why),
            Err(_) => {}
        }
        let image = ctx
            .render_plane(&pass, &frame, width, height)
            .map_err(CliError::Failed)?;
        (image.raw, image.rgba)
    };
    let seconds = started.elapsed().as_secs_f64();
    write_outputs(job, &raw, &rgba)?;
    let mut line = serde_json::json!({
        "width": width,
        "height": height,
        "backend": if job.cpu { "cpu" } else { "gpu" },
        "seconds": round4(seconds),
        "sigma": frame.three_sigma / 3.0,
        "plane_impulses": impulses.0.name(),
    });
    if let Some(why) = impulses.1 {
        line["plane_impulses_note"] = format!("made per pixel: {why}").into();
    }
    println!("{line}");
    Ok(())
}

/// Refuses an output path that cannot be written, before any work: a folder, a missing or
/// read-only folder, a file that cannot be opened for writing. A file the check had to create is
/// removed again, so a refusal leaves nothing behind.
pub(super) fn check_writable(flag: &str, path: &std::path::Path) -> Result<(), CliError> {
    let refuse = |why: String| Err(usage(format!("{flag} {}: {why}", path.display())));
    if path.is_dir() {
        return refuse("it is a folder".into());
    }
    let existed = path.exists();
    match std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(path)
    {
        Ok(_) if !existed => {
            let _ = std::fs::remove_file(path);
            Ok(())
        }
        Ok(_) => Ok(()),
        Err(e) => refuse(format!("cannot be written ({e})")),
    }
}

/// Writes the PNG and the raw f32 values a render asked for.
fn write_outputs(job: &RenderJob, raw: &[f32], rgba: &[u8]) -> Result<(), CliError> {
    let (width, height) = job.size;
    let failed = |path: &PathBuf, e: &dyn std::fmt::Display| {
        CliError::Failed(format!("writing {}: {e}", path.display()))
    };
    if let Some(path) = &job.out {
        image::save_buffer(path, rgba, width, height, image::ColorType::Rgba8)
            .map_err(|e| failed(path, &e))?;
    }
    if let Some(path) = &job.raw {
        let bytes: Vec<u8> = raw.iter().flat_map(|v| v.to_le_bytes()).collect();
        std::fs::write(path, bytes).map_err(|e| failed(path, &e))?;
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
    if state.params.lobes.is_mixture() && state.shows_solid() {
        // Said, not done silently: the solid noise draws the table's first lobe, for now.
        eprintln!(
            "gabor-lab: note: the solid noise draws lobe 1 of the {} lobes (the sliders' f0, \
             omega0, a, aspect); the setup-free and texture-coordinate noise draw them all",
            state.params.lobes.len()
        );
    }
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
    // The noise a surface draws: `surface_scale` magnifies it (Params::on_surface).
    let params = state.params.on_surface();
    let sampler = sampler_params_for(&params, falloff, state.sampler.strategy);
    // The surface's radius follows from impulses and a, and render has no budget flag: the
    // advice names what the user can change.
    let points = crate::sampling::poisson::sample(sampler.clone()).map_err(|e| {
        usage(e.0.replace(
            "use a larger radius or raise the budget",
            "lower impulses, raise a or raise surface_scale (the surface's radius follows from \
             them; render keeps the default budget)",
        ))
    })?;
    let radius = crate::noise::kernel::support_radius(params.a);
    let samples =
        SurfaceSamples::new(&sampler, &points, params.seed, radius).map_err(CliError::Failed)?;
    let sampling_seconds = started.elapsed().as_secs_f64();
    let ctx = GpuContext::new_headless().map_err(CliError::Failed)?;
    let mut pass = SurfacePass::new(&ctx.device);
    pass.set_mesh(&ctx.device, &ctx.queue, &mesh, guides.as_deref())
        .map_err(CliError::Failed)?;
    pass.set_samples(&ctx.device, &ctx.queue, &samples.grid)
        .map_err(CliError::Failed)?;
    let sigma_of = |method| method_variance(&params, method, falloff, samples.density).sqrt();
    let sigma = sigma_of(params.method);
    let frame = SurfaceFrame {
        noise: SurfaceNoise::new(&params, falloff, state.surface.direction)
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
pub(super) fn round4(seconds: f64) -> f64 {
    (seconds * 1e4).round() / 1e4
}
