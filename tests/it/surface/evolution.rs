//! The surface noise on a surface that moves and splits (`mesh=metaballs`), and the frame's
//! orientation fields (`orientation=curvature`): the noise follows the motion and nothing else,
//! no frame has seams, and the stripes follow the principal directions.

use crate::common::gpu::gpu;
use gabor_lab::gpu::camera::OrbitCamera;
use gabor_lab::gpu::surface_pass::{SurfaceFrame, SurfacePass};
use gabor_lab::mesh::metaballs;
use gabor_lab::mesh::{Mesh, shapes};
use gabor_lab::noise::kernel::support_radius;
use gabor_lab::noise::surface::{
    Falloff, Guide, OBJECT_SIZE, Orientation, SurfaceNoise, SurfaceSamples, guided_axis,
    mesh_guides, sampler_params, surface_variance,
};
use gabor_lab::noise::{Colormap, Params, Truncation};
use gabor_lab::sampling::poisson::sample;
use glam::Vec3;

struct Scene {
    samples: SurfaceSamples,
    params: Params,
    three_sigma: f32,
}

fn scene(params: Params) -> Scene {
    let sampler = sampler_params(&params, Falloff::Gaussian);
    let points = sample(sampler.clone()).unwrap();
    let samples =
        SurfaceSamples::new(&sampler, &points, params.seed, support_radius(params.a)).unwrap();
    let three_sigma =
        3.0 * surface_variance(&params, Falloff::Gaussian, samples.density).sqrt() as f32;
    Scene {
        samples,
        params,
        three_sigma,
    }
}

fn smooth_params() -> Params {
    Params {
        truncation: Truncation::Smooth,
        seed: 5,
        ..Params::default()
    }
}

/// The noise at p (unit normal n) under the line field `guide`.
fn noise_at(scene: &Scene, noise: &SurfaceNoise, p: Vec3, n: Vec3, guide: &Guide) -> f32 {
    noise
        .surface_noise_guided(
            &scene.samples.grid,
            p.to_array(),
            n.normalize().to_array(),
            guide,
            [[0.0; 3]; 2],
            false,
        )
        .sum[0]
}

/// Mean |Δ noise| between points half a unit apart across shared edges, and half a unit apart
/// inside the triangles, with (p, n, guide) interpolated as the rasterizer does (the icosphere measure of
/// tests/it/surface/setup_free.rs).
fn seam_ratio(scene: &Scene, noise: &SurfaceNoise, mesh: &Mesh, guides: Option<&[Guide]>) -> f64 {
    let eval = |t: usize, bary: [f32; 3]| {
        let idx = [0, 1, 2].map(|c| mesh.indices[3 * t + c] as usize);
        let lerp3 =
            |a: &[[f32; 3]]| (0..3).fold(Vec3::ZERO, |s, c| s + Vec3::from(a[idx[c]]) * bary[c]);
        let guide: Guide = guides.map_or([0.0; 6], |g| {
            std::array::from_fn(|i| (0..3).map(|c| g[idx[c]][i] * bary[c]).sum())
        });
        noise_at(
            scene,
            noise,
            lerp3(&mesh.positions),
            lerp3(&mesh.normals),
            &guide,
        )
    };
    let mut edges = std::collections::HashMap::new();
    for t in 0..mesh.indices.len() / 3 {
        for e in 0..3 {
            let (a, b) = (mesh.indices[3 * t + e], mesh.indices[3 * t + (e + 1) % 3]);
            edges
                .entry((a.min(b), a.max(b)))
                .or_insert_with(Vec::new)
                .push((t, e));
        }
    }
    let mut keys: Vec<_> = edges.keys().copied().collect();
    keys.sort();
    let (mut across, mut inside, mut count) = (0.0f64, 0.0f64, 0);
    for key in keys.iter().step_by(3).take(1500) {
        let sides = &edges[key];
        if sides.len() != 2 {
            continue;
        }
        // Only triangles deep enough for both points: a sliver would put the inside pair on one
        // point and make every edge look like a seam.
        let height = |(t, e): (usize, usize)| {
            let idx = [0, 1, 2].map(|c| mesh.indices[3 * t + c] as usize);
            let p = |k: usize| Vec3::from(mesh.positions[idx[k]]);
            (p((e + 2) % 3) - 0.5 * (p(e) + p((e + 1) % 3))).length()
        };
        if height(sides[0]) < 1.7 || height(sides[1]) < 1.7 {
            continue;
        }
        let point = |(t, e): (usize, usize), depth: f32| {
            let idx = [0, 1, 2].map(|c| mesh.indices[3 * t + c] as usize);
            let p = |k: usize| Vec3::from(mesh.positions[idx[k]]);
            let mid = 0.5 * (p(e) + p((e + 1) % 3));
            let w = depth / (p((e + 2) % 3) - mid).length();
            let mut bary = [0.0f32; 3];
            bary[e] = 0.5 * (1.0 - w);
            bary[(e + 1) % 3] = 0.5 * (1.0 - w);
            bary[(e + 2) % 3] = w;
            (t, bary)
        };
        let (t0, b0) = point(sides[0], 0.25);
        let (t1, b1) = point(sides[1], 0.25);
        let (t2, b2) = point(sides[0], 0.75);
        across += f64::from((eval(t0, b0) - eval(t1, b1)).abs());
        inside += f64::from((eval(t0, b0) - eval(t2, b2)).abs());
        count += 1;
    }
    assert!(count > 200, "{count} edges measured");
    across / inside
}

#[test]
fn no_frame_of_the_evolving_surface_has_seams() {
    let scene = scene(smooth_params());
    let base = SurfaceNoise::new(&scene.params, Falloff::Gaussian, [0.0, 1.0, 0.0]);
    // Apart, with a hole, merged, splitting, apart again.
    for time in [0.0, 1.0, 3.2, 4.7, 6.5] {
        let mesh = metaballs::polygonize_with(time, 64, OBJECT_SIZE, true).unwrap();
        let direction = seam_ratio(&scene, &base, &mesh, None);
        let curvature = base.with_orientation(Orientation::Curvature);
        let guides = mesh_guides(&mesh, Orientation::Curvature).unwrap();
        let along = seam_ratio(&scene, &curvature, &mesh, guides.as_deref());
        eprintln!(
            "t = {time}: {} triangles, seam ratio (across / inside) {direction:.3} (direction), {along:.3} (curvature)",
            mesh.triangle_count()
        );
        assert!(direction <= 1.1, "t = {time}: seams, {direction}");
        assert!(
            along <= 1.1,
            "t = {time}: seams along the curvature field, {along}"
        );
    }
}

#[test]
fn the_noise_changes_with_the_surface_speed_and_not_where_it_is_still() {
    // Each vertex at t is followed to the surface at t + 1/60 s (one Newton step along the
    // field's gradient); the noise there is compared with the noise at the vertex.
    let scene = scene(smooth_params());
    let noise = SurfaceNoise::new(&scene.params, Falloff::Gaussian, [0.0, 1.0, 0.0]);
    let (t0, dt) = (2.0, 1.0 / 60.0);
    let mesh = metaballs::polygonize(t0, 64, 2.0).unwrap();
    let (now, after) = (metaballs::blobs_at(t0), metaballs::blobs_at(t0 + dt));
    let scale = OBJECT_SIZE / 2.0;
    let mut rows: Vec<(f32, f32)> = Vec::new();
    for (p, n) in mesh.positions.iter().zip(&mesh.normals).step_by(5) {
        let p = Vec3::from(*p);
        // The level set moves by the field's change over its gradient (exactly 0 where no
        // moving blob reaches).
        let f = metaballs::field(&after, p) - metaballs::field(&now, p);
        let g = metaballs::gradient(&after, p);
        let moved = p - f * g / g.length_squared().max(1e-12);
        let speed = (moved - p).length() * scale / dt as f32;
        let n_after = -metaballs::gradient(&after, moved).normalize();
        let before = noise_at(&scene, &noise, p * scale, Vec3::from(*n), &[0.0; 6]);
        let later = noise_at(&scene, &noise, moved * scale, n_after, &[0.0; 6]);
        rows.push((speed, (later - before).abs() / scene.three_sigma));
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    let still: Vec<f32> = rows.iter().filter(|r| r.0 < 1e-3).map(|r| r.1).collect();
    let thirds: Vec<f32> = rows
        .chunks(rows.len().div_ceil(3))
        .map(|c| c.iter().map(|r| r.1).sum::<f32>() / c.len() as f32)
        .collect();
    let fast_speed = rows[rows.len() * 5 / 6].0;
    eprintln!(
        "{} vertices: {} still (max change {:.1e} · 3σ); mean change by speed third {thirds:.4?} · 3σ (speeds up to {fast_speed:.1} units/s)",
        rows.len(),
        still.len(),
        still.iter().cloned().fold(0.0, f32::max)
    );
    // The still blob's far side does not move, and its noise does not change at all.
    assert!(still.len() > 100, "{} still vertices", still.len());
    assert!(
        still.iter().all(|&c| c <= 1e-3),
        "the noise changed where the surface is still"
    );
    // Where it moves, the change grows with the speed and stays small frame to frame.
    assert!(thirds[0] < thirds[2] * 0.5, "{thirds:?}");
    assert!(
        thirds[2] < 0.2,
        "frame-to-frame change {thirds:?} · 3σ: the pattern would flicker"
    );
}

#[test]
fn the_still_blob_renders_the_same_noise_at_two_times() {
    // The GPU render at two times, from the side of the still blob the moving ring never
    // reaches: the central disc of its image is the same noise (the samples fill a box fixed in
    // object space; a per-frame rescale to the mesh's bounds would make it swim).
    let ctx = gpu();
    let scene = scene(smooth_params());
    let mut pass = SurfacePass::new(&ctx.device);
    pass.set_samples(&ctx.device, &ctx.queue, &scene.samples.grid)
        .unwrap();
    let still = metaballs::STILL;
    let centre = still.centre * OBJECT_SIZE / 2.0;
    let camera = OrbitCamera {
        target: centre.to_array(),
        // Looking along +x from the still blob's far side.
        yaw: -std::f32::consts::FRAC_PI_2,
        pitch: 0.0,
        distance: 140.0,
    };
    let frame = SurfaceFrame {
        noise: SurfaceNoise::new(&scene.params, Falloff::Gaussian, [0.0, 1.0, 0.0]),
        camera,
        three_sigma: scene.three_sigma,
        colormap: Colormap::Gray,
        show_samples: None,
        compare: false,
        versus: None,
    };
    let size = 160u32;
    let mut images = Vec::new();
    for time in [0.0, 3.3] {
        let mesh = metaballs::polygonize(time, 96, OBJECT_SIZE).unwrap();
        pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None).unwrap();
        images.push(ctx.render_surface(&pass, &frame, size, size).unwrap().raw);
    }
    ctx.check_errors().unwrap();
    // The blob's surface radius, seen from 140 units: the disc of half of it.
    let (mut compared, mut max) = (0, 0.0f32);
    let half = size as f32 / 2.0;
    for j in 0..size {
        for i in 0..size {
            let rho = ((i as f32 + 0.5 - half).powi(2) + (j as f32 + 0.5 - half).powi(2)).sqrt();
            if rho < 0.25 * half {
                let k = (j * size + i) as usize;
                let (a, b) = (images[0][k], images[1][k]);
                assert!(
                    a.is_finite() && b.is_finite(),
                    "pixel ({i}, {j}) shows no surface"
                );
                max = max.max((a - b).abs());
                compared += 1;
            }
        }
    }
    eprintln!(
        "still blob: {compared} pixels, max |Δ| between t = 0 and t = 3.3: {max:.2e} (3σ = {:.3})",
        scene.three_sigma
    );
    assert!(compared > 1000);
    assert!(max <= 1e-3 * scene.three_sigma, "{max}");
    let spread = images[0]
        .iter()
        .filter(|v| v.is_finite())
        .map(|v| v.abs())
        .fold(0.0, f32::max);
    assert!(
        spread > 0.3 * scene.three_sigma,
        "there is noise to compare"
    );
}

/// The dominant direction (as an angle on the basis (u, v)) of the gradient of `values`, a
/// square grid of side `n` with spacing 1: the structure tensor.
fn dominant_gradient_angle(values: &[f32], n: usize) -> f32 {
    let (mut xx, mut xy, mut yy) = (0.0f64, 0.0f64, 0.0f64);
    for j in 1..n - 1 {
        for i in 1..n - 1 {
            let gx = f64::from(values[j * n + i + 1] - values[j * n + i - 1]);
            let gy = f64::from(values[(j + 1) * n + i] - values[(j - 1) * n + i]);
            xx += gx * gx;
            xy += gx * gy;
            yy += gy * gy;
        }
    }
    (0.5 * (2.0 * xy).atan2(xx - yy)) as f32
}

#[test]
fn on_the_torus_the_stripes_follow_the_greatest_principal_curvature() {
    // A narrow-band Gabor kernel whose frequency runs along t (ω0 = 0): with
    // orientation=curvature the noise oscillates along the direction around the tube (curvature
    // 1/r against at most 1/(R - r) along the ring). At vertices of the torus, the noise on a
    // patch of the true surface is measured and its gradient's direction compared with the tube's.
    let params = Params {
        a: 0.03,
        f0: 0.1,
        omega0: 0.0,
        truncation: Truncation::Smooth,
        seed: 3,
        ..Params::default()
    };
    let scene = scene(params);
    let (major, minor) = (1.0f32, 0.4f32);
    let mesh = shapes::torus(major, minor, 128, 64).normalized(OBJECT_SIZE);
    let scale = OBJECT_SIZE / (2.0 * (major + minor));
    let guides = mesh_guides(&mesh, Orientation::Curvature).unwrap().unwrap();
    let noise = SurfaceNoise::new(&scene.params, Falloff::Gaussian, [0.0, 1.0, 0.0])
        .with_orientation(Orientation::Curvature);
    let (mut field_errors, mut stripe_errors) = (Vec::new(), Vec::new());
    // The torus about the y axis (shapes::torus): (θ around y, φ around the tube).
    let point = |theta: f32, phi: f32| {
        let ring = Vec3::new(theta.cos(), 0.0, theta.sin());
        let p = (ring * (major + minor * phi.cos()) + Vec3::Y * minor * phi.sin()) * scale;
        let n = ring * phi.cos() + Vec3::Y * phi.sin();
        (p, n)
    };
    for k in 0..24 {
        let (theta, phi) = (k as f32 * 0.61, k as f32 * 1.37);
        let (p0, n0) = point(theta, phi);
        // The nearest vertex's line field (the field is smooth: the patch uses it throughout).
        let nearest = (0..mesh.positions.len())
            .min_by(|&a, &b| {
                (Vec3::from(mesh.positions[a]) - p0)
                    .length_squared()
                    .total_cmp(&(Vec3::from(mesh.positions[b]) - p0).length_squared())
            })
            .unwrap();
        let guide = guides[nearest];
        let tube = Vec3::new(
            -phi.sin() * theta.cos(),
            phi.cos(),
            -phi.sin() * theta.sin(),
        );
        let (t, _) = noise.frame(n0.to_array(), &guide);
        let angle = |a: Vec3, b: Vec3| a.dot(b).abs().min(1.0).acos().to_degrees();
        field_errors.push(angle(Vec3::from(t), tube));
        // A patch of 41 × 41 points 0.75 units apart: u along the tube, v along the ring.
        let n = 41;
        let step = 0.75;
        let mut values = Vec::with_capacity(n * n);
        for j in 0..n {
            for i in 0..n {
                let du = (i as f32 - 20.0) * step / (minor * scale);
                let dv = (j as f32 - 20.0) * step / ((major + minor * phi.cos()) * scale);
                let (p, normal) = point(theta + dv, phi + du);
                values.push(noise_at(&scene, &noise, p, normal, &guide));
            }
        }
        // Angle 0 on the (u, v) basis is the tube's direction.
        let a = dominant_gradient_angle(&values, n).to_degrees().abs();
        stripe_errors.push(a.min(180.0 - a));
    }
    let median = |v: &mut Vec<f32>| {
        v.sort_by(f32::total_cmp);
        v[v.len() / 2]
    };
    let (field, stripes) = (median(&mut field_errors), median(&mut stripe_errors));
    eprintln!(
        "torus, orientation=curvature: median angle of the frame to the tube direction {field:.2}°, of the noise's gradient {stripes:.1}° (24 patches)"
    );
    assert!(field <= 2.0, "the estimated field: {field}°");
    assert!(stripes <= 10.0, "the stripes: {stripes}°");
}

#[test]
fn on_the_bunny_the_curvature_field_gives_no_seams() {
    // A line field interpolated as tensors has no sign to flip, so no seam; where it turns fast
    // (near its singular points, on a coarse scan) the noise must still vary no faster across
    // edges than inside triangles.
    let mesh = gabor_lab::mesh::builtin("bunny")
        .unwrap()
        .normalized(OBJECT_SIZE);
    let scene = scene(smooth_params());
    let noise = SurfaceNoise::new(&scene.params, Falloff::Gaussian, [0.0, 1.0, 0.0]);
    let started = std::time::Instant::now();
    let guides = mesh_guides(&mesh, Orientation::Curvature).unwrap().unwrap();
    println!(
        "bunny: the curvature field of {} vertices estimated in {:.1} ms",
        mesh.positions.len(),
        started.elapsed().as_secs_f64() * 1e3
    );
    let direction = seam_ratio(&scene, &noise, &mesh, None);
    let curvature = seam_ratio(
        &scene,
        &noise.with_orientation(Orientation::Curvature),
        &mesh,
        Some(&guides),
    );
    // How far the frame's axis turns along an edge whose ends are sure of their line.
    let axis = |i: usize| {
        let g = guides[i];
        (
            Vec3::from(guided_axis(mesh.normals[i], &g, [0.0, 1.0, 0.0])),
            g[0] + g[1] + g[2],
        )
    };
    let mut angles = Vec::new();
    for t in mesh.indices.chunks_exact(3) {
        for k in 0..3 {
            let ((da, wa), (db, wb)) = (axis(t[k] as usize), axis(t[(k + 1) % 3] as usize));
            if wa > 0.3 && wb > 0.3 {
                angles.push(da.dot(db).abs().min(1.0).acos().to_degrees());
            }
        }
    }
    angles.sort_by(f32::total_cmp);
    eprintln!(
        "bunny: seam ratio {direction:.3} (direction), {curvature:.3} (curvature); the axis turns by a median {:.1}° per edge (90th percentile {:.1}°) over {} sure edge ends",
        angles[angles.len() / 2],
        angles[angles.len() * 9 / 10],
        angles.len()
    );
    assert!(
        direction <= 1.1 && curvature <= 1.1,
        "{direction} {curvature}"
    );
    assert!(angles.len() > 5000);
}

#[test]
fn orientation_tangent_follows_a_gltf_tangent_attribute_and_says_when_there_is_none() {
    // A square with TANGENT 30° from x, in a .gltf with its buffer embedded.
    let (c, s) = (30f32.to_radians().cos(), 30f32.to_radians().sin());
    let positions: [[f32; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
    ];
    let mut bytes: Vec<u8> = Vec::new();
    for p in positions {
        bytes.extend(p.iter().flat_map(|x| x.to_le_bytes()));
    }
    for _ in 0..4 {
        bytes.extend([0.0f32, 0.0, 1.0].iter().flat_map(|x| x.to_le_bytes()));
    }
    for _ in 0..4 {
        bytes.extend([c, s, 0.0, 1.0].iter().flat_map(|x| x.to_le_bytes()));
    }
    bytes.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
    use base64::Engine as _;
    let data = base64::engine::general_purpose::STANDARD.encode(&bytes);
    let gltf = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"TANGENT":2}},"indices":3}}]}}],
        "buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{data}"}}],
        "bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":48}},
                       {{"buffer":0,"byteOffset":96,"byteLength":64}},{{"buffer":0,"byteOffset":160,"byteLength":12}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
                     {{"bufferView":1,"componentType":5126,"count":4,"type":"VEC3"}},
                     {{"bufferView":2,"componentType":5126,"count":4,"type":"VEC4"}},
                     {{"bufferView":3,"componentType":5123,"count":6,"type":"SCALAR"}}]}}"#,
        bytes.len()
    );
    let mesh = gabor_lab::mesh::gltf_load::load_gltf(gltf.as_bytes(), None)
        .unwrap()
        .normalized(OBJECT_SIZE);
    assert_eq!(mesh.tangents.len(), 4);
    let guides = mesh_guides(&mesh, Orientation::Tangent).unwrap().unwrap();
    let noise = SurfaceNoise::new(&Params::default(), Falloff::Gaussian, [0.0, 1.0, 0.0])
        .with_orientation(Orientation::Tangent);
    let (t, _) = noise.frame(mesh.normals[0], &guides[0]);
    let angle = Vec3::from(t)
        .dot(Vec3::new(c, s, 0.0))
        .abs()
        .min(1.0)
        .acos()
        .to_degrees();
    eprintln!("the frame's axis is {angle:.3}° from the file's tangent");
    assert!(angle < 0.1, "{angle}°");
    // A mesh without tangents: the frame follows the direction, and the user is told.
    let bunny = gabor_lab::mesh::builtin("bunny").unwrap();
    let message = mesh_guides(&bunny, Orientation::Tangent).unwrap_err();
    assert!(
        message.contains("no tangents") && message.contains("direction"),
        "{message}"
    );
}
