//! The GPU surface noise (shaders/surface.wgsl) against its CPU twin (src/noise/surface.rs) on the
//! software adapter, at thousands of surface points, for every kernel, truncation and falloff,
//! evaluated through the same functions and the same sample buffers the surface pass uses.

use crate::common::gpu::gpu;
use gabor_lab::gpu::camera::OrbitCamera;
use gabor_lab::gpu::sample_buffers::GridStorage;
use gabor_lab::gpu::surface_pass::SurfaceFrame;
use gabor_lab::noise::params::Filtering;
use gabor_lab::noise::surface::{
    Falloff, Fragment, Guide, Orientation, SurfaceNoise, SurfaceSamples, line_tensor,
    sampler_params, surface_variance,
};
use gabor_lab::noise::{Colormap, Kernel, Params, Truncation};
use gabor_lab::sampling::poisson::sample;
use gabor_lab::sampling::rng::SplitMix64;

use crate::common::probe::ProbeRig;

/// A point, its normal, its screen derivatives dp/dx, dp/dy, and a line field's tensor there.
type Probe = ([f32; 3], [f32; 3], [[f32; 3]; 2], Guide);

/// A random line w d dᵀ (w in [0, 1], a fifth of them 0: where a field fades).
fn random_guide(rng: &mut SplitMix64) -> Guide {
    let d = [(); 3].map(|()| rng.next_f64() as f32 * 2.0 - 1.0);
    let w = if rng.next_f64() < 0.2 {
        0.0
    } else {
        rng.next_f64() as f32
    };
    let l = d.iter().map(|x| x * x).sum::<f32>().sqrt().max(1e-3);
    line_tensor(d.map(|x| x / l), w)
}

/// Points on a sphere of radius 100 (normal = direction) and on a tilted plane through it, with
/// screen derivatives of up to 6 units (footprints up to a fifth of the kernel's envelope).
fn probes() -> Vec<Probe> {
    let mut rng = SplitMix64::new(21);
    let mut out = Vec::new();
    while out.len() < 3000 {
        let d = [
            rng.next_f64() * 2.0 - 1.0,
            rng.next_f64() * 2.0 - 1.0,
            rng.next_f64() * 2.0 - 1.0,
        ];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if l > 0.1 && l <= 1.0 {
            let n = d.map(|x| (x / l) as f32);
            let dp = derivatives(&mut rng);
            let guide = random_guide(&mut rng);
            out.push((n.map(|x| 100.0 * x), n, dp, guide));
        }
    }
    let n = [0.0f32, 0.6, 0.8];
    for _ in 0..1000 {
        let (u, v) = (
            (rng.next_f64() * 200.0 - 100.0) as f32,
            (rng.next_f64() * 200.0 - 100.0) as f32,
        );
        let dp = derivatives(&mut rng);
        let guide = random_guide(&mut rng);
        out.push(([u, v * 0.8, -v * 0.6], n, dp, guide));
    }
    // At the horizon the footprint grows without bound: the kernel must fade to 0, with no NaN.
    for scale in [1e4, 1e12, 1e30, f32::INFINITY] {
        out.push((
            [10.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [[scale, 0.0, 0.0], [0.0, 1.0, 0.0]],
            [0.0; 6],
        ));
    }
    out
}

fn derivatives(rng: &mut SplitMix64) -> [[f32; 3]; 2] {
    let mut v = || (rng.next_f64() * 6.0 - 3.0) as f32;
    [[v(), v(), v()], [v(), v(), v()]]
}

#[test]
fn gpu_surface_noise_matches_the_cpu_twin() {
    let ctx = gpu();
    let probes = probes();
    let base = Params {
        a: 0.06,
        f0: 0.08,
        impulses: 32.0,
        seed: 4,
        ..Params::default()
    };
    let sampler = sampler_params(&base, Falloff::Gaussian);
    let points = sample(sampler.clone()).unwrap();
    let scene = SurfaceSamples::new(
        &sampler,
        &points,
        base.seed,
        gabor_lab::noise::kernel::support_radius(base.a),
    )
    .unwrap();
    let rig = ProbeRig::new(ctx, GridStorage::Buffers, &scene.grid);
    let fragments: Vec<Fragment> = (probes.iter())
        .map(|(p, n, dp, guide)| Fragment {
            guide: *guide,
            dp: *dp,
            ..Fragment::at(*p, *n)
        })
        .collect();
    eprintln!("{} samples, λ3 = {:.6}", points.len(), scene.density);

    // Every kernel, truncation and falloff with the frame following the direction; the frame
    // following the probes' line fields once.
    let mut cases: Vec<(Kernel, Truncation, Falloff, Orientation)> = Vec::new();
    for kernel in Kernel::ALL {
        for truncation in Truncation::ALL {
            for falloff in Falloff::ALL {
                cases.push((kernel, truncation, falloff, Orientation::Direction));
            }
        }
    }
    cases.push((
        Kernel::Gabor,
        Truncation::Smooth,
        Falloff::Gaussian,
        Orientation::Curvature,
    ));
    for (kernel, truncation, falloff, orientation) in cases {
        {
            {
                // Filtered by each probe's footprint; the anisotropic kernel at aspect 3 with
                // isotropic filtering, so every filtering path runs.
                let params = Params {
                    kernel,
                    truncation,
                    aspect: 3.0,
                    filtering: if kernel == Kernel::Anisotropic {
                        Filtering::Isotropic
                    } else {
                        Filtering::Anisotropic
                    },
                    ..base.clone()
                };
                let noise = SurfaceNoise::new(&params, falloff, [0.0, 1.0, 0.0])
                    .with_orientation(orientation);
                let three_sigma =
                    3.0 * surface_variance(&params, falloff, scene.density).sqrt() as f32;
                let frame = SurfaceFrame::new(noise, OrbitCamera::framing([1.0; 3]), three_sigma);
                let results = rig.run(&frame, &fragments);
                let gpu: Vec<f32> = results
                    .iter()
                    .flat_map(|r| [r[0], r[1], r[2], 0.0])
                    .collect();
                let tolerance = 1e-3 * three_sigma;
                let (mut max_diff, mut beyond, mut visits_total) = (0.0f32, 0, 0u64);
                for (k, (p, n, dp, guide)) in probes.iter().enumerate() {
                    let cpu = noise.surface_noise_guided(&scene.grid, *p, *n, guide, *dp, false);
                    let visits = cpu.visits;
                    assert_eq!(gpu[4 * k + 2] as u32, visits, "probe {k}: visits");
                    assert!(
                        gpu[4 * k].is_finite() && gpu[4 * k + 1].is_finite(),
                        "probe {k}: {} {}",
                        gpu[4 * k],
                        gpu[4 * k + 1]
                    );
                    let diff = (gpu[4 * k] - cpu.sum[0])
                        .abs()
                        .max((gpu[4 * k + 1] - cpu.sum[1]).abs());
                    max_diff = max_diff.max(diff);
                    beyond += usize::from(diff > tolerance);
                    visits_total += u64::from(visits);
                }
                eprintln!(
                    "{kernel:?} {truncation:?} {falloff:?} {orientation:?}: max |gpu - cpu| (re and im) {max_diff:.2e} (tolerance {tolerance:.2e}), {beyond} of {} beyond, {:.0} samples counted per point",
                    probes.len(),
                    visits_total as f64 / probes.len() as f64
                );
                // The hard cuts (the kernel's 5 % step, the Gaussian falloff's at |d| = r) can fall
                // either side of a sample that sits within float rounding of the radius; that
                // happens to a handful of points in thousands. Everything continuous must match.
                let continuous = truncation == Truncation::Smooth
                    || kernel == Kernel::Cosine && falloff == Falloff::Linear;
                if continuous {
                    assert!(
                        max_diff <= tolerance,
                        "{kernel:?} {truncation:?} {falloff:?}: {max_diff} > {tolerance}"
                    );
                } else {
                    assert!(
                        beyond * 1000 <= probes.len(),
                        "{kernel:?} {truncation:?} {falloff:?}: {beyond} points beyond"
                    );
                }
            }
        }
    }
}

/// The surface pass's own footprint (`dpdx`/`dpdy` of the interpolated position) against the
/// CPU twin's (ray differentials of the camera), on a square seen 72° from its normal.
///
/// The two J differ by design: WGSL's derivatives are differences between the two pixels of a
/// 2×2 quad's row or column, the derivative half a pixel away from the pixel centre, while the
/// ray differential is the exact derivative at the centre. Seen 72° from the normal J changes by
/// about 2 % per pixel along the tilt (pixel angle × tan 72°), which moves K' and μ' by about
/// 1 %: the pass is held to 4e-3 · 3σ in RMS and 3e-2 · 3σ at any pixel (measured 2.2e-3 and
/// 1.7e-2). The cause is checked too: with the quad's own differences on the CPU, the RMS falls
/// under 1e-3 · 3σ (measured 3.9e-4; the largest differences left are samples within float
/// rounding of the hard cuts, as in the probe test).
#[test]
fn surface_pass_footprint_matches_ray_differentials() {
    use gabor_lab::gpu::surface_pass::SurfacePass;
    use gabor_lab::noise::surface::{OBJECT_SIZE, ray_footprint};
    let ctx = gpu();
    let params = Params {
        seed: 9,
        ..Params::default()
    };
    let sampler = sampler_params(&params, Falloff::Gaussian);
    let points = sample(sampler.clone()).unwrap();
    let radius = gabor_lab::noise::kernel::support_radius(params.a);
    let scene = SurfaceSamples::new(&sampler, &points, params.seed, radius).unwrap();
    let mesh = gabor_lab::mesh::shapes::square(1).normalized(OBJECT_SIZE);
    let mut pass = SurfacePass::new(&ctx.device);
    pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None).unwrap();
    pass.set_samples(&ctx.device, &ctx.queue, &scene.grid)
        .unwrap();
    let noise = SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0]);
    let three_sigma =
        3.0 * surface_variance(&params, Falloff::Gaussian, scene.density).sqrt() as f32;
    let camera = OrbitCamera {
        target: [0.0; 3],
        yaw: 0.0,
        pitch: 1.25,
        distance: 260.0,
    };
    let frame = SurfaceFrame {
        noise,
        camera,
        three_sigma,
        colormap: Colormap::Gray,
        show_samples: None,
        compare: false,
        versus: None,
    };
    let (w, h) = (192usize, 128usize);
    let image = ctx
        .render_surface(&pass, &frame, w as u32, h as u32)
        .unwrap();

    let (view_proj, _, _) = camera.matrices(w as f32 / h as f32);
    let inverse = glam::Mat4::from_cols_array_2d(&view_proj).inverse();
    let eye = camera.eye();
    // The far-plane point under screen point (x, y): rays from the eye through it are affine in
    // (x, y), so their per-pixel derivatives are differences of far points one pixel apart.
    let far = |x: f32, y: f32| {
        let ndc = glam::Vec4::new(2.0 * x / w as f32 - 1.0, 1.0 - 2.0 * y / h as f32, 1.0, 1.0);
        let p = inverse * ndc;
        p.truncate() / p.w
    };
    let hit = |x: f32, y: f32| {
        let d = far(x, y) - eye;
        (eye + (-eye.z / d.z) * d).to_array()
    };
    // The differences a 2×2 quad takes: pixels (even, odd) in each row and column.
    let quad_difference = |i: usize, j: usize| {
        let (x0, y0) = ((i & !1) as f32 + 0.5, (j & !1) as f32 + 0.5);
        let (x, y) = (i as f32 + 0.5, j as f32 + 0.5);
        let sub = |a: [f32; 3], b: [f32; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        [
            sub(hit(x0 + 1.0, y), hit(x0, y)),
            sub(hit(x, y0 + 1.0), hit(x, y0)),
        ]
    };
    let n = [0.0f32, 0.0, 1.0];
    let (mut sum2, mut count, mut max_diff) = (0.0f64, 0usize, 0.0f32);
    let mut quad_sum2 = 0.0f64;
    for j in 2..h - 2 {
        for i in 2..w - 2 {
            // Only pixels whose 5×5 neighbourhood is all surface (2 px from the silhouette).
            let inside =
                (j - 2..=j + 2).all(|b| (i - 2..=i + 2).all(|a| image.raw[b * w + a].is_finite()));
            if !inside {
                continue;
            }
            let (x, y) = (i as f32 + 0.5, j as f32 + 0.5);
            let d = far(x, y) - eye;
            let dd = [far(x + 1.0, y) - far(x, y), far(x, y + 1.0) - far(x, y)];
            let t = -eye.z / d.z;
            let p = (eye + t * d).to_array();
            let dp = ray_footprint(eye.to_array(), d.to_array(), dd.map(|v| v.to_array()), p, n);
            let cpu = noise.surface_noise(&scene.grid, p, n, dp, false).sum[0];
            let diff = (image.raw[j * w + i] - cpu).abs();
            let quad = noise
                .surface_noise(&scene.grid, p, n, quad_difference(i, j), false)
                .sum[0];
            quad_sum2 += f64::from(image.raw[j * w + i] - quad).powi(2);
            max_diff = max_diff.max(diff);
            sum2 += f64::from(diff).powi(2);
            count += 1;
        }
    }
    let rms = (sum2 / count as f64).sqrt() as f32;
    let quad_rms = (quad_sum2 / count as f64).sqrt() as f32;
    eprintln!(
        "surface pass (dpdx/dpdy) vs CPU twin, square at 72°, {count} pixels: ray differentials RMS {:.2e} · 3σ, max {:.2e} · 3σ; the quad's differences RMS {:.2e} · 3σ",
        rms / three_sigma,
        max_diff / three_sigma,
        quad_rms / three_sigma
    );
    assert!(count > w * h / 3, "{count} pixels inside");
    assert!(rms <= 4e-3 * three_sigma, "RMS {rms}");
    assert!(max_diff <= 3e-2 * three_sigma, "max {max_diff}");
    assert!(quad_rms <= 1e-3 * three_sigma, "quad RMS {quad_rms}");
}

/// The textures' path (for devices without storage buffers: WebGL2) draws what the buffers' path
/// draws: run natively on lavapipe, where both exist, for the same mesh, samples and camera.
#[test]
fn surface_pass_with_textures_matches_the_buffers_path() {
    use gabor_lab::gpu::sample_buffers::GridStorage;
    use gabor_lab::gpu::surface_pass::SurfacePass;
    use gabor_lab::noise::surface::OBJECT_SIZE;
    let ctx = gpu();
    let params = Params {
        seed: 3,
        kernel: Kernel::Isotropic,
        ..Params::default()
    };
    let sampler = sampler_params(&params, Falloff::Gaussian);
    let points = sample(sampler.clone()).unwrap();
    let radius = gabor_lab::noise::kernel::support_radius(params.a);
    let scene = SurfaceSamples::new(&sampler, &points, params.seed, radius).unwrap();
    let mesh = gabor_lab::mesh::builtin("bunny")
        .unwrap()
        .normalized(OBJECT_SIZE);
    let frame = SurfaceFrame {
        noise: SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0]),
        camera: OrbitCamera::around_origin(gabor_lab::app::state::DEFAULT_CAMERA),
        three_sigma: 3.0
            * surface_variance(&params, Falloff::Gaussian, scene.density).sqrt() as f32,
        colormap: Colormap::Viridis,
        show_samples: None,
        compare: true,
        versus: None,
    };
    let render = |storage| {
        let mut pass = SurfacePass::with_storage(&ctx.device, storage);
        pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None).unwrap();
        pass.set_samples(&ctx.device, &ctx.queue, &scene.grid)
            .unwrap();
        ctx.render_surface(&pass, &frame, 200, 150).unwrap()
    };
    let (buffers, textures) = (render(GridStorage::Buffers), render(GridStorage::Textures));
    let mut covered = 0;
    for (k, (b, t)) in buffers.raw.iter().zip(&textures.raw).enumerate() {
        assert_eq!(b.is_nan(), t.is_nan(), "pixel {k}");
        if b.is_finite() {
            covered += 1;
            assert!(
                (b - t).abs() <= 1e-5 * frame.three_sigma,
                "pixel {k}: {b} vs {t}"
            );
        }
    }
    assert_eq!(buffers.rgba, textures.rgba);
    eprintln!("textures vs buffers: {covered} covered pixels agree");
    assert!(covered > 2000, "{covered}");
}

/// A model file goes to the GPU a slice per frame (`MeshUpload`, a zero budget: one slice per
/// step): as many steps as slices, the part written growing to 1, and the same pixels as the
/// mesh written whole, line field included.
#[test]
fn a_mesh_uploaded_a_slice_at_a_time_draws_what_one_written_whole_does() {
    use gabor_lab::gpu::surface_mesh::{MeshUpload, SLICE_INDICES, SLICE_VERTICES};
    use gabor_lab::gpu::surface_pass::SurfacePass;
    use gabor_lab::noise::surface::OBJECT_SIZE;
    let ctx = gpu();
    let params = Params {
        seed: 4,
        ..Params::default()
    };
    let sampler = sampler_params(&params, Falloff::Gaussian);
    let points = sample(sampler.clone()).unwrap();
    let radius = gabor_lab::noise::kernel::support_radius(params.a);
    let scene = SurfaceSamples::new(&sampler, &points, params.seed, radius).unwrap();
    // 163 842 vertices and 983 040 indices: three vertex slices and four index slices.
    let mesh = gabor_lab::mesh::shapes::icosphere(7).normalized(OBJECT_SIZE);
    // A line field that turns around the sphere (the lines of latitude).
    let guides: Vec<Guide> = (mesh.positions.iter())
        .map(|p| {
            let d = [-p[2], 0.0, p[0]];
            let l = (d[0] * d[0] + d[2] * d[2]).sqrt().max(1e-6);
            line_tensor([d[0] / l, 0.0, d[2] / l], 1.0)
        })
        .collect();
    let mut whole = SurfacePass::new(&ctx.device);
    whole
        .set_mesh(&ctx.device, &ctx.queue, &mesh, Some(&guides))
        .unwrap();
    let mut sliced = SurfacePass::new(&ctx.device);
    let mut upload = MeshUpload::begin(&ctx.device, &mesh).unwrap();
    let mut steps = 0;
    let mut last = 0.0;
    while !upload.step(&ctx.queue, &mesh, Some(&guides), std::time::Duration::ZERO) {
        steps += 1;
        let part = upload.fraction(&mesh);
        assert!(part > last && part < 1.0, "{part} after {last}");
        last = part;
    }
    steps += 1;
    assert_eq!(upload.fraction(&mesh), 1.0);
    let slices =
        mesh.positions.len().div_ceil(SLICE_VERTICES) + mesh.indices.len().div_ceil(SLICE_INDICES);
    assert_eq!((steps, slices), (7, 7));
    sliced.show_uploaded(upload);
    // The same upload at the app's budget per frame: how long its frames take (a figure).
    let budget = gabor_lab::jobs::mesh::UPLOAD_BUDGET;
    let mut again = MeshUpload::begin(&ctx.device, &mesh).unwrap();
    let (mut frames, mut longest) = (0, 0.0f64);
    loop {
        let started = std::time::Instant::now();
        let done = again.step(&ctx.queue, &mesh, Some(&guides), budget);
        longest = longest.max(started.elapsed().as_secs_f64() * 1e3);
        frames += 1;
        if done {
            break;
        }
    }
    println!(
        "{} vertices, {} indices at a {budget:?} budget: {frames} frames, the longest {longest:.2} ms",
        mesh.positions.len(),
        mesh.indices.len()
    );
    let frame = SurfaceFrame {
        noise: SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0])
            .with_orientation(Orientation::Curvature),
        camera: OrbitCamera {
            target: [0.0; 3],
            yaw: 0.4,
            pitch: 0.3,
            distance: 250.0,
        },
        three_sigma: 3.0
            * surface_variance(&params, Falloff::Gaussian, scene.density).sqrt() as f32,
        colormap: Colormap::Gray,
        show_samples: None,
        compare: false,
        versus: None,
    };
    let mut images = Vec::new();
    for pass in [&mut whole, &mut sliced] {
        pass.set_samples(&ctx.device, &ctx.queue, &scene.grid)
            .unwrap();
        images.push(ctx.render_surface(pass, &frame, 160, 120).unwrap().raw);
    }
    let covered = images[0].iter().filter(|v| v.is_finite()).count();
    assert!(
        covered > images[0].len() / 4,
        "the sphere covers {covered} pixels"
    );
    let differing = (images[0].iter().zip(&images[1]))
        .filter(|(a, b)| a.to_bits() != b.to_bits())
        .count();
    assert_eq!(differing, 0);
}
