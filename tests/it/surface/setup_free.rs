//! The setup-free properties of the surface noise, on the GPU render (software adapter) and the
//! CPU twin: the noise at a point depends only on (p, n) and the samples, so different meshes
//! through the same points show the same noise there; smooth meshes show no seams.

use crate::common::gpu::gpu;
use gabor_lab::gpu::camera::OrbitCamera;
use gabor_lab::gpu::context::GpuContext;
use gabor_lab::gpu::surface_pass::{SurfaceFrame, SurfacePass};
use gabor_lab::mesh::{Mesh, shapes};
use gabor_lab::noise::kernel::support_radius;
use gabor_lab::noise::surface::{
    Falloff, SurfaceNoise, SurfaceSamples, sampler_params, surface_variance,
};
use gabor_lab::noise::{Colormap, Params, Truncation};
use gabor_lab::sampling::poisson::sample;

struct Scene {
    ctx: &'static GpuContext,
    samples: SurfaceSamples,
    params: Params,
}

fn scene() -> Scene {
    let ctx = gpu();
    let params = Params {
        truncation: Truncation::Smooth,
        seed: 9,
        ..Params::default()
    };
    let sampler = sampler_params(&params, Falloff::Gaussian);
    let points = sample(sampler.clone()).unwrap();
    let samples =
        SurfaceSamples::new(&sampler, &points, params.seed, support_radius(params.a)).unwrap();
    Scene {
        ctx,
        samples,
        params,
    }
}

fn scaled(mesh: Mesh, scale: f32, offset: [f32; 3]) -> Mesh {
    Mesh {
        positions: mesh
            .positions
            .iter()
            .map(|p| [0, 1, 2].map(|i| p[i] * scale + offset[i]))
            .collect(),
        ..mesh
    }
}

/// Renders `mesh` looking straight down -z at `target` from `distance`.
fn render(
    scene: &Scene,
    mesh: &Mesh,
    target: [f32; 3],
    distance: f32,
    size: u32,
) -> (Vec<f32>, f32) {
    let mut pass = SurfacePass::new(&scene.ctx.device);
    pass.set_mesh(&scene.ctx.device, &scene.ctx.queue, mesh, None)
        .unwrap();
    pass.set_samples(&scene.ctx.device, &scene.ctx.queue, &scene.samples.grid)
        .unwrap();
    let three_sigma = 3.0
        * surface_variance(&scene.params, Falloff::Gaussian, scene.samples.density).sqrt() as f32;
    let frame = SurfaceFrame {
        noise: SurfaceNoise::new(&scene.params, Falloff::Gaussian, [0.0, 1.0, 0.0]),
        camera: OrbitCamera {
            target,
            yaw: 0.0,
            pitch: 0.0,
            distance,
        },
        three_sigma,
        colormap: Colormap::Gray,
        show_samples: None,
        compare: false,
        versus: None,
    };
    (
        scene
            .ctx
            .render_surface(&pass, &frame, size, size)
            .unwrap()
            .raw,
        three_sigma,
    )
}

#[test]
fn a_square_in_2_and_in_20000_triangles_renders_the_same_noise() {
    let scene = scene();
    let coarse = scaled(shapes::square(1), 60.0, [0.0, 0.0, 20.0]);
    let fine = scaled(shapes::square(100), 60.0, [0.0, 0.0, 20.0]);
    assert_eq!(
        (coarse.indices.len() / 3, fine.indices.len() / 3),
        (2, 20_000)
    );
    let (a, three_sigma) = render(&scene, &coarse, [0.0, 0.0, 20.0], 120.0, 256);
    let (b, _) = render(&scene, &fine, [0.0, 0.0, 20.0], 120.0, 256);
    let both: Vec<(f32, f32)> = a
        .iter()
        .zip(&b)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, y)| (*x, *y))
        .collect();
    let max = both
        .iter()
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    eprintln!(
        "square: {} pixels on both, max |2 triangles - 20000| = {max:.2e} (3σ = {three_sigma:.3})",
        both.len()
    );
    assert!(both.len() > 20_000, "the square covers the view");
    assert!(max <= 1e-3 * three_sigma, "{max}");
    assert!(
        both.iter().any(|(x, _)| x.abs() > 0.3 * three_sigma),
        "there is noise to compare"
    );
}

#[test]
fn a_sphere_and_its_tangent_plane_share_the_noise_at_the_tangent_point() {
    let scene = scene();
    let sphere = scaled(shapes::icosphere(5), 100.0, [0.0; 3]);
    let plane = scaled(shapes::square(40), 60.0, [0.0, 0.0, 100.0]);
    let size = 256;
    let (s, three_sigma) = render(&scene, &sphere, [0.0, 0.0, 100.0], 150.0, size);
    let (p, _) = render(&scene, &plane, [0.0, 0.0, 100.0], 150.0, size);
    // Pixels at screen distance ρ (in pixels) from the centre; the view spans 2·150·tan(22.5°) =
    // 124 units over 256 px, so 2 px ≈ 1 unit: there the sphere is within 0.005 units and 0.01 rad
    // of the plane.
    let (mut near, mut far) = (Vec::new(), Vec::new());
    for j in 0..size {
        for i in 0..size {
            let k = (j * size + i) as usize;
            let rho = ((i as f32 + 0.5 - size as f32 / 2.0).powi(2)
                + (j as f32 + 0.5 - size as f32 / 2.0).powi(2))
            .sqrt();
            if s[k].is_finite() && p[k].is_finite() {
                let d = (s[k] - p[k]).abs();
                if rho < 2.0 {
                    near.push(d);
                } else if rho > 80.0 {
                    far.push(d);
                }
            }
        }
    }
    let near_max = near.iter().cloned().fold(0.0f32, f32::max);
    let far_mean = far.iter().sum::<f32>() / far.len() as f32;
    eprintln!(
        "sphere vs plane: max |Δ| {near_max:.2e} within 1 unit of the tangent point ({} px), mean |Δ| {far_mean:.3} far from it (3σ = {three_sigma:.3})",
        near.len()
    );
    assert!(near.len() >= 4);
    assert!(near_max <= 0.02 * three_sigma, "{near_max}");
    assert!(
        far_mean > 0.1 * three_sigma,
        "far from the tangent point the two differ, as they should: {far_mean}"
    );
}

/// Mean |Δ noise| between points 1 unit apart across each shared edge of `mesh`, and between
/// points 1 unit apart inside its triangles (CPU twin; (p, n) interpolated as the rasterizer does).
fn seam_statistics(scene: &Scene, mesh: &Mesh) -> (f64, f64) {
    let noise = SurfaceNoise::new(&scene.params, Falloff::Gaussian, [0.0, 1.0, 0.0]);
    let eval = |t: usize, bary: [f32; 3]| {
        let idx = [0, 1, 2].map(|c| mesh.indices[3 * t + c] as usize);
        let lerp =
            |a: &[[f32; 3]]| [0, 1, 2].map(|i| (0..3).map(|c| a[idx[c]][i] * bary[c]).sum::<f32>());
        let p = lerp(&mesh.positions);
        let n = lerp(&mesh.normals);
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        noise
            .surface_noise(
                &scene.samples.grid,
                p,
                n.map(|x| x / l),
                [[0.0; 3]; 2],
                false,
            )
            .sum[0]
    };
    // Edges by their end points' positions, so that faces with vertices of their own (the cube's
    // face normals) still meet at their shared edges.
    let key = |i: u32| mesh.positions[i as usize].map(|x| (x * 1000.0).round() as i64);
    let mut edges = std::collections::BTreeMap::new();
    for t in 0..mesh.indices.len() / 3 {
        for e in 0..3 {
            let (a, b) = (
                key(mesh.indices[3 * t + e]),
                key(mesh.indices[3 * t + (e + 1) % 3]),
            );
            edges
                .entry((a.min(b), a.max(b)))
                .or_insert_with(Vec::new)
                .push((t, e));
        }
    }
    let (mut across, mut inside, mut count) = (0.0f64, 0.0f64, 0);
    for sides in edges.values().filter(|s| s.len() == 2).take(400) {
        // For each side: the point 0.5 units into the triangle from the edge's midpoint.
        let point = |(t, e): (usize, usize), depth: f32| {
            let idx = [0, 1, 2].map(|c| mesh.indices[3 * t + c] as usize);
            let (pa, pb, pc) = (
                mesh.positions[idx[e]],
                mesh.positions[idx[(e + 1) % 3]],
                mesh.positions[idx[(e + 2) % 3]],
            );
            let mid = [0, 1, 2].map(|i| 0.5 * (pa[i] + pb[i]));
            let h = (0..3).map(|i| (pc[i] - mid[i]).powi(2)).sum::<f32>().sqrt();
            let w = (depth / h).min(0.45);
            let mut bary = [0.0f32; 3];
            bary[e] = 0.5 * (1.0 - w);
            bary[(e + 1) % 3] = 0.5 * (1.0 - w);
            bary[(e + 2) % 3] = w;
            (t, bary)
        };
        let (t0, b0) = point(sides[0], 0.5);
        let (t1, b1) = point(sides[1], 0.5);
        across += f64::from((eval(t0, b0) - eval(t1, b1)).abs());
        // Inside: from 0.5 to 1.5 units into the same triangle, 1 unit apart.
        let (t2, b2) = point(sides[0], 1.5);
        inside += f64::from((eval(t0, b0) - eval(t2, b2)).abs());
        count += 1;
    }
    (across / f64::from(count), inside / f64::from(count))
}

#[test]
fn no_seams_on_the_icosphere_and_seams_on_the_sharp_cube() {
    let scene = scene();
    let sphere = scaled(shapes::icosphere(3), 100.0, [0.0; 3]);
    let (across, inside) = seam_statistics(&scene, &sphere);
    eprintln!(
        "icosphere: mean |Δ| across edges {across:.4}, inside triangles {inside:.4}, ratio {:.3}",
        across / inside
    );
    assert!(
        across <= 1.25 * inside,
        "seams on the icosphere: {across} vs {inside}"
    );
    let cube = scaled(shapes::cube(), 100.0, [0.0; 3]);
    let (across, inside) = seam_statistics(&scene, &cube);
    eprintln!(
        "cube (face normals): mean |Δ| across edges {across:.4}, inside {inside:.4}, ratio {:.3}",
        across / inside
    );
    assert!(
        across > 2.0 * inside,
        "the sharp cube shows the discontinuity the paper names"
    );
}
