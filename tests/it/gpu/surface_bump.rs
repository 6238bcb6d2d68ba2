//! Bump mapping on surfaces on the GPU against the CPU (issue 20): each method's gradient
//! (shaders/surface.wgsl's noise_gradient, summed beside the value) and the shading of the bumped
//! normal, point by point through a compute probe on both of the grid's back ends; and the
//! surface pass's shading output itself.

use crate::common::fragments::random_fragments;
use crate::common::gpu::gpu;
use crate::common::probe::ProbeRig;
use gabor_lab::gpu::camera::OrbitCamera;
use gabor_lab::gpu::sample_buffers::GridStorage;
use gabor_lab::gpu::surface_pass::{SurfaceFrame, SurfacePass, SurfaceUniform, bump_slope};
use gabor_lab::noise::bump::{surface_shading, view_light_to_world};
use gabor_lab::noise::params::{Filtering, Method, Output};
use gabor_lab::noise::surface::{
    Falloff, Fragment, OBJECT_SIZE, SurfaceNoise, SurfaceSamples, method_variance, sampler_params,
};
use gabor_lab::noise::{Kernel, Params, Truncation};
use gabor_lab::sampling::poisson::sample;

/// As tests/common's probe, with the gradient asked for: each result (re, im, visits, shading)
/// and (∇n, 0).
const PROBE_WGSL: &str = r#"
@group(2) @binding(1) var<storage, read_write> results: array<vec4<f32>>;

@compute @workgroup_size(64)
fn probe_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let k = id.x;
    if 2u * k >= arrayLength(&results) {
        return;
    }
    let f = fragment_at(k);
    want_gradient = true;
    let value = method_value(surface.method, f, false);
    let light = view_light_to_world(surface.eye.xyz, surface.light.xyz);
    let shading = surface_shading(f.normal, noise_gradient, surface.slope, light);
    results[2u * k] = vec4(value.sum, f32(value.visits), shading);
    results[2u * k + 1u] = vec4(noise_gradient, 0.0);
}
"#;

/// One fragment's GPU figures.
struct Probed {
    sum: [f32; 2],
    visits: u32,
    shading: f32,
    gradient: [f32; 3],
}

/// Each fragment's figures from the probe.
fn probed(rig: &ProbeRig, frame: &SurfaceFrame, fragments: &[Fragment]) -> Vec<Probed> {
    (rig.run_probe(frame, fragments).chunks_exact(2))
        .map(|c| Probed {
            sum: [c[0][0], c[0][1]],
            visits: c[0][2] as u32,
            shading: c[0][3],
            gradient: [c[1][0], c[1][1], c[1][2]],
        })
        .collect()
}

fn scene_samples(params: &Params) -> SurfaceSamples {
    let sampler = sampler_params(params, Falloff::Gaussian);
    let points = sample(sampler.clone()).unwrap();
    let radius = gabor_lab::noise::kernel::support_radius(params.a);
    SurfaceSamples::new(&sampler, &points, params.seed, radius).unwrap()
}

fn base() -> Params {
    Params {
        a: 0.06,
        f0: 0.08,
        impulses: 32.0,
        seed: 4,
        bump: 1.5,
        light: [-0.4, 0.5, 0.77],
        ..Params::default()
    }
}

/// The methods whose gradient has a WGSL twin (all: surface_setup_free.wgsl, surface_solid.wgsl,
/// surface_uv.wgsl, surface_lobes.wgsl).
const METHODS: [Method; 3] = Method::ALL;

/// The GPU's gradient (relative to the CPU's RMS over the fragments) and shading (absolute)
/// against the CPU's, for every method with a WGSL gradient, kernel and truncation, one lobe and
/// three, on both back ends.
#[test]
fn the_gradient_and_the_shading_on_the_gpu_match_the_cpu_on_both_back_ends() {
    let ctx = gpu();
    let params = base();
    let samples = scene_samples(&params);
    let uv_scale = 300.0;
    let fragments = random_fragments(71, 1500, uv_scale);
    let camera = OrbitCamera::framing([1.0; 3]);
    let eye = camera.eye().to_array();
    let table = "1:0.08:0.3:0.06:2.5;0.7:0.12:1.2:0.04:0.5;0.4:0.05:2.5:0.09:3";
    for storage in [GridStorage::Buffers, GridStorage::Textures] {
        let probe = ProbeRig::with_probe(ctx, storage, &samples.grid, PROBE_WGSL, 2);
        for lobes in [None, Some(table)] {
            for method in METHODS {
                for kernel in Kernel::ALL {
                    for truncation in Truncation::ALL {
                        if storage == GridStorage::Textures && truncation == Truncation::Hard {
                            continue; // The data textures' path once per kernel is enough.
                        }
                        let mut params = Params {
                            kernel,
                            truncation,
                            aspect: 2.5,
                            method,
                            filtering: if kernel == Kernel::Anisotropic {
                                Filtering::Isotropic
                            } else {
                                Filtering::Anisotropic
                            },
                            ..params.clone()
                        };
                        if let Some(table) = lobes {
                            params.set("lobes", table).unwrap();
                        }
                        let noise = SurfaceNoise::new(&params, Falloff::Gaussian, [0.2, 1.0, 0.3])
                            .with_uv_scale(uv_scale);
                        let sigma =
                            method_variance(&params, method, Falloff::Gaussian, samples.density)
                                .sqrt() as f32;
                        let frame = SurfaceFrame::new(noise, camera, 3.0 * sigma);
                        let slope = bump_slope(noise.bump, frame.three_sigma);
                        let light = view_light_to_world(eye, noise.light);
                        let gpu = probed(&probe, &frame, &fragments);
                        let cpu: Vec<_> = (fragments.iter())
                            .map(|f| noise.gradient(&samples.grid, f, false))
                            .collect();
                        let rms = (cpu.iter())
                            .map(|c| c.gradient.iter().map(|x| f64::from(x * x)).sum::<f64>())
                            .sum::<f64>();
                        let rms = (rms / (3 * cpu.len()) as f64).sqrt() as f32;
                        assert!(rms > 0.0);
                        let (mut worst_gradient, mut worst_shading) = (0.0f32, 0.0f32);
                        let (mut beyond, mut worst_value, mut lit) = (0, 0.0f32, 0.0f64);
                        for (k, (f, (g, c))) in
                            fragments.iter().zip(gpu.iter().zip(&cpu)).enumerate()
                        {
                            assert_eq!(g.visits, c.value.visits, "fragment {k}: visits");
                            let shading = surface_shading(f.normal, c.gradient, slope, light);
                            // Relative to the RMS, or to the gradient itself where it is larger:
                            // the texture method's solve (JpᵀJp) c = Juvᵀ ∇n amplifies its
                            // rounding with the gradient where dp/dx and dp/dy nearly align.
                            let size = c.gradient.iter().map(|x| x * x).sum::<f32>().sqrt();
                            let dg = (0..3)
                                .map(|i| (g.gradient[i] - c.gradient[i]).abs())
                                .fold(0.0, f32::max)
                                / rms.max(size);
                            let ds = (g.shading - shading).abs();
                            let dv = (g.sum[0] - c.value.sum[0])
                                .abs()
                                .max((g.sum[1] - c.value.sum[1]).abs());
                            worst_value = worst_value.max(dv / sigma);
                            beyond += usize::from(dg > 1e-4 || ds > 1e-4);
                            worst_gradient = worst_gradient.max(dg);
                            worst_shading = worst_shading.max(ds);
                            lit += f64::from(shading);
                        }
                        let name = format!(
                            "{storage:?} {method:?} {kernel:?} {truncation:?} {} lobe(s)",
                            params.lobes.0.len().max(1)
                        );
                        eprintln!(
                            "{name}: |gpu - cpu| gradient ≤ {worst_gradient:.1e} of max(its rms, |∇n|), shading ≤ {worst_shading:.1e}, value ≤ {worst_value:.1e} σ; {beyond} of {} beyond 1e-4; mean shading {:.3}",
                            fragments.len(),
                            lit / fragments.len() as f64
                        );
                        // The hard cuts (the 5 % step; the Gaussian falloff's at |d| = r) can
                        // fall either side of a sample within float rounding of the radius.
                        if truncation == Truncation::Smooth {
                            assert!(worst_gradient <= 1e-4, "{name}: gradient {worst_gradient}");
                            assert!(worst_shading <= 1e-4, "{name}: shading {worst_shading}");
                        } else {
                            assert!(beyond * 500 <= fragments.len(), "{name}: {beyond} beyond");
                        }
                    }
                }
            }
        }
    }
}

/// The surface pass's shading output on the square (normal +z): with bump 0, max(0, N·l̂) of the
/// signed normal and the light turned with the camera, everywhere, seen from the front and from
/// behind (where the light, from the viewer's side, is behind the face: 0, not |N·l̂|); with a
/// bump, values spread about it.
#[test]
fn the_pass_shows_the_shading_of_the_signed_normal_and_the_bump() {
    let ctx = gpu();
    let params = Params {
        output: Output::Shading,
        truncation: Truncation::Smooth,
        ..base()
    };
    let samples = scene_samples(&params);
    let mesh = gabor_lab::mesh::builtin("square")
        .unwrap()
        .normalized(OBJECT_SIZE);
    let sigma = method_variance(
        &params,
        Method::SetupFree,
        Falloff::Gaussian,
        samples.density,
    )
    .sqrt() as f32;
    let mut pass = SurfacePass::new(&ctx.device);
    pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None).unwrap();
    pass.set_samples(&ctx.device, &ctx.queue, &samples.grid)
        .unwrap();
    let (w, h) = (96, 72);
    let at = |yaw: f32| OrbitCamera {
        target: [0.0; 3],
        yaw,
        pitch: 0.5,
        distance: 300.0,
    };
    for (yaw, bump) in [(0.4, 0.0), (0.4 + std::f32::consts::PI, 0.0), (0.4, 1.5)] {
        let camera = at(yaw);
        let light = view_light_to_world(camera.eye().to_array(), params.light);
        let flat = light[2].max(0.0);
        let noise = SurfaceNoise::new(
            &Params {
                bump,
                ..params.clone()
            },
            Falloff::Gaussian,
            [0.0, 1.0, 0.0],
        );
        let frame = SurfaceFrame::new(noise, camera, 3.0 * sigma);
        let raw = ctx.render_surface(&pass, &frame, w, h).unwrap().raw;
        let values: Vec<f32> = raw.into_iter().filter(|v| v.is_finite()).collect();
        assert!(values.len() > (w * h / 4) as usize, "{}", values.len());
        let worst = values.iter().map(|v| (v - flat).abs()).fold(0.0, f32::max);
        let mean = values.iter().sum::<f32>() / values.len() as f32;
        eprintln!(
            "yaw {yaw:.2}, bump {bump}: {} pixels, |shading - max(0, N·l̂)| ≤ {worst:.2e} (N·l̂ = {:.4}), mean {mean:.4}",
            values.len(),
            light[2]
        );
        if bump == 0.0 {
            assert!(worst < 1e-5, "bump 0: {worst}");
        } else {
            assert!(worst > 0.1, "the bump should tilt the normal: {worst}");
        }
    }
}

/// The pass's shading of a bump (its footprint from dpdx/dpdy, its gradient summed in the
/// fragment), each method, against the CPU's at the pixels' rays on the square seen at 60°.
#[test]
fn the_pass_shades_each_methods_bump_as_the_cpu_does() {
    let ctx = gpu();
    let params = Params {
        output: Output::Shading,
        truncation: Truncation::Smooth,
        // From below on the screen: toward the square's normal, seen from above it.
        light: [0.3, -0.4, 0.8],
        ..base()
    };
    let samples = scene_samples(&params);
    // The square in object space: ±128, uv = p / 256 + ½.
    let mesh = gabor_lab::mesh::builtin("square")
        .unwrap()
        .normalized(OBJECT_SIZE);
    let uv_scale = mesh.texture_scale().unwrap();
    let camera = OrbitCamera {
        target: [0.0; 3],
        yaw: 0.0,
        pitch: 1.05,
        distance: 300.0,
    };
    let (w, h) = (120usize, 90usize);
    let (view_proj, _, _) = camera.matrices(w as f32 / h as f32);
    let inverse = glam::Mat4::from_cols_array_2d(&view_proj).inverse();
    let eye = camera.eye();
    let far = |x: f32, y: f32| {
        let ndc = glam::Vec4::new(2.0 * x / w as f32 - 1.0, 1.0 - 2.0 * y / h as f32, 1.0, 1.0);
        let p = inverse * ndc;
        p.truncate() / p.w
    };
    let n = [0.0f32, 0.0, 1.0];
    let mut pass = SurfacePass::new(&ctx.device);
    pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None).unwrap();
    pass.set_samples(&ctx.device, &ctx.queue, &samples.grid)
        .unwrap();
    for method in Method::ALL {
        let sigma =
            method_variance(&params, method, Falloff::Gaussian, samples.density).sqrt() as f32;
        let noise = SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0])
            .with_method(method)
            .with_uv_scale(uv_scale);
        let frame = SurfaceFrame::new(noise, camera, 3.0 * sigma);
        let slope = bump_slope(noise.bump, frame.three_sigma);
        let light = view_light_to_world(eye.to_array(), noise.light);
        let raw = ctx
            .render_surface(&pass, &frame, w as u32, h as u32)
            .unwrap()
            .raw;
        let (mut sum2, mut spread2, mut count) = (0.0f64, 0.0f64, 0usize);
        for j in 2..h - 2 {
            for i in 2..w - 2 {
                let inside =
                    (j - 2..=j + 2).all(|b| (i - 2..=i + 2).all(|a| raw[b * w + a].is_finite()));
                if !inside {
                    continue;
                }
                let (x, y) = (i as f32 + 0.5, j as f32 + 0.5);
                let d = far(x, y) - eye;
                let dd = [far(x + 1.0, y) - far(x, y), far(x, y + 1.0) - far(x, y)];
                let p = (eye + (-eye.z / d.z) * d).to_array();
                let dp = gabor_lab::noise::surface::ray_footprint(
                    eye.to_array(),
                    d.to_array(),
                    dd.map(|v| v.to_array()),
                    p,
                    n,
                );
                let f = Fragment {
                    uv: [p[0] / 256.0 + 0.5, p[1] / 256.0 + 0.5],
                    duv: dp.map(|v| [v[0] / 256.0, v[1] / 256.0]),
                    dp,
                    ..Fragment::at(p, n)
                };
                let g = noise.gradient(&samples.grid, &f, false);
                let cpu = surface_shading(n, g.gradient, slope, light);
                sum2 += f64::from(raw[j * w + i] - cpu).powi(2);
                spread2 += f64::from(cpu - light[2]).powi(2);
                count += 1;
            }
        }
        let rms = (sum2 / count as f64).sqrt();
        let spread = (spread2 / count as f64).sqrt();
        eprintln!(
            "{}: the pass's shading against the CPU's over {count} pixels, RMS {rms:.2e} (the bump moves it by {spread:.3} RMS from the flat {:.3})",
            method.name(),
            light[2]
        );
        assert!(count > w * h / 3, "{count}");
        assert!(spread > 0.05, "{method:?}: the bump barely shows: {spread}");
        // dpdx/dpdy are one-pixel differences half a pixel off the centre (gpu_surface.rs): the
        // filtered gradient, like the value, differs by a little (1.5e-3 to 2.7e-3 measured).
        assert!(
            rms <= 5e-3,
            "{method:?}: RMS {rms} against the bump's {spread}"
        );
    }
}

/// The uniform's slopes are bump / σ for each half, and the light is the parameter's.
#[test]
fn the_uniform_carries_each_halfs_slope_and_the_light() {
    let params = Params {
        bump: 2.0,
        light: [0.1, 0.2, 0.9],
        ..base()
    };
    let noise = SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0]);
    let frame = SurfaceFrame {
        versus: Some((Method::Uv, 12.0)),
        ..SurfaceFrame::new(noise, OrbitCamera::framing([1.0; 3]), 6.0)
    };
    let u = SurfaceUniform::new(&frame, 64, 64);
    assert_eq!((u.slope, u.versus_slope), (1.0, 0.5));
    assert_eq!(u.light, [0.1, 0.2, 0.9, 0.0]);
    let flat = SurfaceUniform::new(
        &SurfaceFrame::new(
            SurfaceNoise::new(
                &Params {
                    bump: 0.0,
                    ..base()
                },
                Falloff::Gaussian,
                [0.0, 1.0, 0.0],
            ),
            OrbitCamera::framing([1.0; 3]),
            6.0,
        ),
        64,
        64,
    );
    assert_eq!((flat.slope, flat.versus_slope), (0.0, 0.0));
}
