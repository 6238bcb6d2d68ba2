//! The solid and texture-coordinate methods on the GPU against their CPU twins
//! (shaders/surface_solid.wgsl and surface_uv.wgsl, src/noise/surface/solid.rs and uv.rs), on
//! both of the grid's back ends (storage buffers; data textures, as on WebGL2): point by point
//! through a compute probe, then through the surface pass itself (its footprint from dpdx/dpdy
//! and its texture coordinates from the vertex buffer), and the `versus` view's halves.

use crate::common::gpu::gpu;
use gabor_lab::gpu::camera::OrbitCamera;
use gabor_lab::gpu::context::GpuContext;
use gabor_lab::gpu::sample_buffers::GridStorage;
use gabor_lab::gpu::surface_pass::{SurfaceFrame, SurfacePass};
use gabor_lab::noise::params::{Filtering, Method};
use gabor_lab::noise::surface::{
    Falloff, Fragment, OBJECT_SIZE, SurfaceNoise, SurfaceSamples, method_variance, ray_footprint,
    sampler_params,
};
use gabor_lab::noise::{Kernel, Params, Truncation};
use gabor_lab::sampling::poisson::sample;

use crate::common::fragments::{horizon_fragments, random_fragments};
use crate::common::probe::ProbeRig;

/// 3000 random fragments (tests/common/fragments.rs) and four at the horizon (footprints up to
/// infinite).
fn fragments(uv_scale: f32) -> Vec<Fragment> {
    let mut fragments = random_fragments(33, 3000, uv_scale);
    fragments.extend(horizon_fragments(uv_scale));
    fragments
}

struct Scene {
    ctx: &'static GpuContext,
    samples: SurfaceSamples,
    params: Params,
}

fn scene(seed: u32) -> Scene {
    let ctx = gpu();
    let params = Params {
        a: 0.06,
        f0: 0.08,
        impulses: 32.0,
        seed,
        ..Params::default()
    };
    let sampler = sampler_params(&params, Falloff::Gaussian);
    let points = sample(sampler.clone()).unwrap();
    let radius = gabor_lab::noise::kernel::support_radius(params.a);
    let samples = SurfaceSamples::new(&sampler, &points, params.seed, radius).unwrap();
    Scene {
        ctx,
        samples,
        params,
    }
}

fn frame(noise: SurfaceNoise, three_sigma: f32) -> SurfaceFrame {
    SurfaceFrame::new(noise, OrbitCamera::framing([1.0; 3]), three_sigma)
}

/// How the GPU's values at the fragments agree with the CPU twin's.
struct Agreement {
    /// The largest |gpu - cpu| of the real and imaginary parts.
    max_diff: f32,
    /// How many fragments differ by more than the tolerance.
    beyond: usize,
    /// The samples counted toward the cap, over all fragments.
    visits: u64,
    /// The largest difference of the distortion, relative to it.
    max_distortion: f32,
}

/// The probe's values for `noise` against its CPU twin at every fragment; the samples counted
/// must agree exactly and every value be finite.
fn against_twin(
    rig: &ProbeRig,
    scene: &Scene,
    noise: SurfaceNoise,
    three_sigma: f32,
    fragments: &[Fragment],
    tolerance: f32,
) -> Agreement {
    let gpu = rig.run(&frame(noise, three_sigma), fragments);
    let mut out = Agreement {
        max_diff: 0.0,
        beyond: 0,
        visits: 0,
        max_distortion: 0.0,
    };
    for (k, (f, g)) in fragments.iter().zip(&gpu).enumerate() {
        let cpu = noise.value(&scene.samples.grid, f, false);
        assert_eq!(
            g[2] as u32, cpu.visits,
            "{:?} fragment {k}: visits",
            noise.method
        );
        assert!(g[0].is_finite() && g[1].is_finite(), "fragment {k}: {g:?}");
        let diff = (g[0] - cpu.sum[0]).abs().max((g[1] - cpu.sum[1]).abs());
        out.max_diff = out.max_diff.max(diff);
        out.beyond += usize::from(diff > tolerance);
        out.visits += u64::from(cpu.visits);
        let relative = (g[3] - cpu.distortion).abs() / cpu.distortion.max(1e-3);
        out.max_distortion = out.max_distortion.max(relative);
    }
    out
}

#[test]
fn solid_and_texture_noise_on_the_gpu_match_their_cpu_twins_on_both_back_ends() {
    let scene = scene(4);
    let uv_scale = 300.0;
    let fragments = fragments(uv_scale);
    for storage in [GridStorage::Buffers, GridStorage::Textures] {
        let rig = ProbeRig::new(scene.ctx, storage, &scene.samples.grid);
        for method in [Method::Solid, Method::Uv] {
            for kernel in Kernel::ALL {
                for truncation in Truncation::ALL {
                    // Filtered by each fragment's footprint; the anisotropic kernel at aspect
                    // 2.5 with isotropic filtering, so every filtering path runs.
                    let params = Params {
                        kernel,
                        truncation,
                        aspect: 2.5,
                        method,
                        filtering: if kernel == Kernel::Anisotropic {
                            Filtering::Isotropic
                        } else {
                            Filtering::Anisotropic
                        },
                        ..scene.params.clone()
                    };
                    let noise = SurfaceNoise::new(&params, Falloff::Gaussian, [0.2, 1.0, 0.3])
                        .with_uv_scale(uv_scale);
                    let sigma =
                        method_variance(&params, method, Falloff::Gaussian, scene.samples.density)
                            .sqrt();
                    let three_sigma = 3.0 * sigma as f32;
                    let tolerance = 1e-4 * three_sigma;
                    let Agreement {
                        max_diff,
                        beyond,
                        max_distortion,
                        ..
                    } = against_twin(&rig, &scene, noise, three_sigma, &fragments, tolerance);
                    eprintln!(
                        "{storage:?} {method:?} {kernel:?} {truncation:?}: max |gpu - cpu| {:.2e} · 3σ, {beyond} of {} beyond 1e-4 · 3σ; distortion within {max_distortion:.1e} (relative)",
                        max_diff / three_sigma,
                        fragments.len()
                    );
                    // The hard 5 % cut can fall either side of a sample within float rounding of
                    // the radius: a handful of points in thousands. The continuous kernels match
                    // everywhere.
                    let continuous = truncation == Truncation::Smooth || kernel == Kernel::Cosine;
                    if continuous {
                        assert!(max_diff <= tolerance, "{max_diff} > {tolerance}");
                    } else {
                        assert!(beyond * 1000 <= fragments.len(), "{beyond} beyond");
                    }
                    // The texture's stretch divides by |J| of random footprints, some of them
                    // nearly singular: a ratio shown in colour, held to 1e-3 of itself.
                    assert!(max_distortion < 1e-3, "distortion {max_distortion}");
                }
            }
        }
    }
}

/// Renders `mesh` with `noise` on a camera 60° from the square's normal; returns the image and the
/// frame (J from dpdx/dpdy, the texture coordinates from the vertex buffer).
fn render(
    scene: &Scene,
    mesh: &gabor_lab::mesh::Mesh,
    frame: &SurfaceFrame,
    w: u32,
    h: u32,
) -> Vec<f32> {
    let mut pass = SurfacePass::new(&scene.ctx.device);
    pass.set_mesh(&scene.ctx.device, &scene.ctx.queue, mesh, None)
        .unwrap();
    pass.set_samples(&scene.ctx.device, &scene.ctx.queue, &scene.samples.grid)
        .unwrap();
    scene.ctx.render_surface(&pass, frame, w, h).unwrap().raw
}

#[test]
fn the_surface_pass_draws_each_method_as_its_twin_and_versus_puts_them_side_by_side() {
    let scene = scene(9);
    let params = Params {
        truncation: Truncation::Smooth,
        ..scene.params.clone()
    };
    // The square (its texture coordinates its corners) in object space: ±128, uv = p / 256 + ½.
    let mesh = gabor_lab::mesh::builtin("square")
        .unwrap()
        .normalized(OBJECT_SIZE);
    let uv_scale = mesh.texture_scale().unwrap();
    assert!((uv_scale - 256.0).abs() < 0.01, "{uv_scale}");
    let camera = OrbitCamera {
        target: [0.0; 3],
        yaw: 0.0,
        pitch: 1.05,
        distance: 300.0,
    };
    let (w, h) = (160usize, 120usize);
    let sigma_of = |m| {
        3.0 * method_variance(&params, m, Falloff::Gaussian, scene.samples.density).sqrt() as f32
    };
    let framed = |method: Method, versus: Option<Method>| SurfaceFrame {
        camera,
        versus: versus.map(|v| (v, sigma_of(v))),
        ..frame(
            SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0])
                .with_method(method)
                .with_uv_scale(uv_scale),
            sigma_of(method),
        )
    };
    let (view_proj, _, _) = camera.matrices(w as f32 / h as f32);
    let inverse = glam::Mat4::from_cols_array_2d(&view_proj).inverse();
    let eye = camera.eye();
    let far = |x: f32, y: f32| {
        let ndc = glam::Vec4::new(2.0 * x / w as f32 - 1.0, 1.0 - 2.0 * y / h as f32, 1.0, 1.0);
        let p = inverse * ndc;
        p.truncate() / p.w
    };
    let n = [0.0f32, 0.0, 1.0];
    let mut images = Vec::new();
    for method in Method::ALL {
        let frame = framed(method, None);
        let image = render(&scene, &mesh, &frame, w as u32, h as u32);
        let (mut sum2, mut count) = (0.0f64, 0usize);
        for j in 2..h - 2 {
            for i in 2..w - 2 {
                let inside =
                    (j - 2..=j + 2).all(|b| (i - 2..=i + 2).all(|a| image[b * w + a].is_finite()));
                if !inside {
                    continue;
                }
                let (x, y) = (i as f32 + 0.5, j as f32 + 0.5);
                let d = far(x, y) - eye;
                let dd = [far(x + 1.0, y) - far(x, y), far(x, y + 1.0) - far(x, y)];
                let p = (eye + (-eye.z / d.z) * d).to_array();
                let dp =
                    ray_footprint(eye.to_array(), d.to_array(), dd.map(|v| v.to_array()), p, n);
                let f = Fragment {
                    uv: [p[0] / 256.0 + 0.5, p[1] / 256.0 + 0.5],
                    duv: dp.map(|v| [v[0] / 256.0, v[1] / 256.0]),
                    dp,
                    ..Fragment::at(p, n)
                };
                let cpu = frame.noise.value(&scene.samples.grid, &f, false).sum[0];
                sum2 += f64::from(image[j * w + i] - cpu).powi(2);
                count += 1;
            }
        }
        let rms = (sum2 / count as f64).sqrt() as f32 / frame.three_sigma;
        eprintln!(
            "{}: the pass against its CPU twin over {count} pixels, RMS {rms:.2e} · 3σ",
            method.name()
        );
        assert!(count > w * h / 3, "{count}");
        // dpdx/dpdy are one-pixel differences half a pixel off the centre (gpu_surface.rs).
        assert!(rms <= 4e-3, "{method:?}: RMS {rms} · 3σ");
        images.push(image);
    }
    // versus: the left half as the left method draws it, the right half as the right one does.
    let both = render(
        &scene,
        &mesh,
        &framed(Method::SetupFree, Some(Method::Uv)),
        w as u32,
        h as u32,
    );
    let (uv, setup_free) = (
        &images[Method::Uv.id() as usize],
        &images[Method::SetupFree.id() as usize],
    );
    for k in 0..w * h {
        let expected = if k % w < w / 2 { uv[k] } else { setup_free[k] };
        assert_eq!(both[k].to_bits(), expected.to_bits(), "pixel {k}");
    }
}

#[test]
fn a_table_of_lobes_on_the_gpu_matches_the_cpu_twin_on_both_back_ends() {
    // Three lobes of different bandwidths, frequencies and (for the anisotropic kernel) aspects:
    // the setup-free noise's samples each drawing a lobe in the round cylinder of the widest,
    // and the texture method's plane lobes, both filtered per lobe by each fragment's footprint.
    let scene = scene(5);
    let uv_scale = 300.0;
    let fragments = fragments(uv_scale);
    let table = "1:0.08:0.3:0.06:2.5;0.7:0.12:1.2:0.04:0.5;0.4:0.05:2.5:0.09:3";
    for storage in [GridStorage::Buffers, GridStorage::Textures] {
        let rig = ProbeRig::new(scene.ctx, storage, &scene.samples.grid);
        for method in [Method::SetupFree, Method::Uv] {
            for kernel in Kernel::ALL {
                for truncation in Truncation::ALL {
                    if storage == GridStorage::Textures && truncation == Truncation::Hard {
                        continue; // The data textures' path once per kernel is enough.
                    }
                    let mut params = Params {
                        kernel,
                        truncation,
                        method,
                        filtering: if kernel == Kernel::Anisotropic {
                            Filtering::Isotropic
                        } else {
                            Filtering::Anisotropic
                        },
                        ..scene.params.clone()
                    };
                    params.set("lobes", table).unwrap();
                    let noise = SurfaceNoise::new(&params, Falloff::Gaussian, [0.2, 1.0, 0.3])
                        .with_uv_scale(uv_scale);
                    assert!(noise.lobes.is_mixture());
                    let sigma =
                        method_variance(&params, method, Falloff::Gaussian, scene.samples.density)
                            .sqrt();
                    let three_sigma = 3.0 * sigma as f32;
                    let tolerance = 1e-4 * three_sigma;
                    let Agreement {
                        max_diff,
                        beyond,
                        visits,
                        ..
                    } = against_twin(&rig, &scene, noise, three_sigma, &fragments, tolerance);
                    eprintln!(
                        "lobes {storage:?} {method:?} {kernel:?} {truncation:?}: max |gpu - cpu| {:.2e} · 3σ, {beyond} of {} beyond 1e-4 · 3σ, {:.0} samples counted per fragment",
                        max_diff / three_sigma,
                        fragments.len(),
                        visits as f64 / fragments.len() as f64
                    );
                    if method == Method::SetupFree {
                        assert!(visits > 0, "the setup-free lobes counted no sample");
                    }
                    // The hard cuts (the 5 % step; the Gaussian falloff's at |d| = r_i) can fall
                    // either side of a sample within float rounding of the radius.
                    let continuous = truncation == Truncation::Smooth
                        || kernel == Kernel::Cosine && method == Method::Uv;
                    if continuous {
                        assert!(max_diff <= tolerance, "{max_diff} > {tolerance}");
                    } else {
                        assert!(beyond * 1000 <= fragments.len(), "{beyond} beyond");
                    }
                }
            }
        }
    }
}
