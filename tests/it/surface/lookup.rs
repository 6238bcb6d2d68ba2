//! The row walk (`Lookup::Rows`, cells of r/4) reads what it uses: at most twice the samples that
//! contribute over the range of settings (the cell walk it replaced read 5.6 to 56 times), and
//! draws the same noise as the cell walk (`Lookup::Cells`, cells of r), on the GPU too.

use crate::common::gpu::gpu;
use gabor_lab::gpu::camera::OrbitCamera;
use gabor_lab::gpu::surface_pass::{LookupOptions, SurfaceFrame, SurfacePass};
use gabor_lab::noise::kernel::support_radius;
use gabor_lab::noise::params::Method;
use gabor_lab::noise::surface::{
    Falloff, Lookup, OBJECT_SIZE, SurfaceNoise, SurfaceSamples, method_variance, sampler_params,
};
use gabor_lab::noise::{Kernel, Params};
use gabor_lab::sampling::poisson::sample;

/// Samples read and samples that contribute per fragment at the bunny's vertices.
fn reads(params: &Params, falloff: Falloff, lookup: Lookup) -> (f64, f64) {
    let sampler = sampler_params(params, falloff);
    let points = sample(sampler.clone()).unwrap();
    let r = support_radius(params.a);
    let samples = SurfaceSamples::for_lookup(&sampler, &points, 1, r, lookup).unwrap();
    let mesh = gabor_lab::mesh::builtin("bunny")
        .unwrap()
        .normalized(OBJECT_SIZE);
    let step = mesh.positions.len().div_ceil(300);
    let vertices = (0..mesh.positions.len())
        .step_by(step)
        .map(|i| (mesh.positions[i], mesh.normals[i]));
    let noise = SurfaceNoise::new(params, falloff, [0.0, 1.0, 0.0]).with_lookup(lookup);
    let stats = noise.visit_statistics(&samples.grid, vertices);
    (stats.mean_in_cells, stats.mean_contributing)
}

#[test]
fn the_row_walk_reads_at_most_twice_what_contributes() {
    let mut worst: f64 = 0.0;
    for impulses in [8.0, 64.0, 256.0] {
        for (kernel, aspect) in [
            (Kernel::Gabor, 1.0),
            (Kernel::Cosine, 1.0),
            (Kernel::Anisotropic, 1.5),
            (Kernel::Anisotropic, 4.0),
            (Kernel::Anisotropic, 10.0),
        ] {
            for falloff in Falloff::ALL {
                let params = Params {
                    impulses,
                    kernel,
                    aspect,
                    ..Params::default()
                };
                let (read, used) = reads(&params, falloff, Lookup::Rows);
                let ratio = read / used;
                eprintln!(
                    "{kernel:?} aspect {aspect} impulses {impulses} {falloff:?}: reads {read:.0} for {used:.0} ({ratio:.2}x)"
                );
                assert!(ratio <= 2.0, "{ratio}");
                worst = worst.max(ratio);
            }
        }
    }
    eprintln!("the row walk reads at most {worst:.2}x the samples that contribute");
    // Narrower supports than the cells (aspect below 1) read more, still far less than before.
    for aspect in [0.5, 0.1] {
        let params = Params {
            kernel: Kernel::Anisotropic,
            aspect,
            ..Params::default()
        };
        let (rows, used) = reads(&params, Falloff::Gaussian, Lookup::Rows);
        let (cells, _) = reads(&params, Falloff::Gaussian, Lookup::Cells);
        eprintln!(
            "aspect {aspect}: the row walk reads {:.2}x what contributes, the cell walk {:.2}x",
            rows / used,
            cells / used
        );
        assert!(rows < 0.5 * cells, "{rows} vs {cells}");
    }
}

#[test]
fn the_row_walk_draws_what_the_cell_walk_drew() {
    let ctx = gpu();
    let mesh = gabor_lab::mesh::builtin("bunny")
        .unwrap()
        .normalized(OBJECT_SIZE);
    for (method, kernel) in [
        (Method::SetupFree, Kernel::Gabor),
        (Method::SetupFree, Kernel::Anisotropic),
        (Method::Solid, Kernel::Isotropic),
    ] {
        let params = Params {
            kernel,
            aspect: 3.0,
            seed: 6,
            method,
            ..Params::default()
        };
        let sampler = sampler_params(&params, Falloff::Gaussian);
        let points = sample(sampler.clone()).unwrap();
        let r = support_radius(params.a);
        let mut images = Vec::new();
        let mut three_sigma = 0.0;
        for lookup in [Lookup::Cells, Lookup::Rows] {
            let samples =
                SurfaceSamples::for_lookup(&sampler, &points, params.seed, r, lookup).unwrap();
            let options = LookupOptions {
                lookup,
                ..Default::default()
            };
            let mut pass = SurfacePass::with_options(&ctx.device, options);
            pass.set_mesh(&ctx.device, &ctx.queue, &mesh, None).unwrap();
            pass.set_samples(&ctx.device, &ctx.queue, &samples.grid)
                .unwrap();
            let sigma = method_variance(&params, method, Falloff::Gaussian, samples.density).sqrt();
            three_sigma = 3.0 * sigma as f32;
            let frame = SurfaceFrame::new(
                SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0]).with_lookup(lookup),
                OrbitCamera::around_origin(gabor_lab::app::state::DEFAULT_CAMERA),
                three_sigma,
            );
            images.push(ctx.render_surface(&pass, &frame, 240, 160).unwrap().raw);
        }
        let (mut covered, mut max) = (0, 0.0f32);
        for (a, b) in images[0].iter().zip(&images[1]) {
            assert_eq!(a.is_finite(), b.is_finite());
            if a.is_finite() {
                covered += 1;
                max = max.max((a - b).abs());
            }
        }
        eprintln!(
            "{method:?} {kernel:?}: rows against cells over {covered} pixels: max {:.2e} · 3σ",
            max / three_sigma
        );
        assert!(covered > 5000, "{covered}");
        assert!(max <= 1e-4 * three_sigma, "{max}");
    }
}
