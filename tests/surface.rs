//! The surface noise against what it should be: on a flat square it is the 2D noise (spectrum
//! peak at F0 along ω0 in the tangent frame) with the variance derived in src/noise/surface.rs.

use gabor_lab::noise::spectrum::{Periodogram, mean_and_variance};
use gabor_lab::noise::surface::{
    Falloff, SurfaceNoise, SurfaceSamples, sampler_params_in_box, surface_variance,
};
use gabor_lab::noise::{Kernel, Params};
use gabor_lab::sampling::poisson::sample;

/// The noise on the plane z = 0 (normal +z) at `n` × `n` points `spacing` apart, from samples in a
/// wide slab around the plane (only samples within r of it count).
fn plane_image(params: &Params, falloff: Falloff, n: usize, spacing: f32) -> (Vec<f32>, f64) {
    let r = f64::from(gabor_lab::noise::kernel::support_radius(params.a));
    let extent = n as f64 * f64::from(spacing);
    let sampler = sampler_params_in_box(
        params,
        falloff,
        [-r, -r, -1.2 * r],
        [extent + r, extent + r, 1.2 * r],
    );
    let points = sample(sampler.clone()).unwrap();
    let scene = SurfaceSamples::new(&sampler, &points, params.seed, r as f32).unwrap();
    let noise = SurfaceNoise::new(params, falloff, [0.0, 1.0, 0.0]);
    let values: Vec<f32> = (0..n * n)
        .map(|k| {
            let p = [(k % n) as f32 * spacing, (k / n) as f32 * spacing, 0.0];
            // dp = 0: a point footprint (these tests hold the unfiltered noise to its formulas).
            noise
                .surface_noise(&scene.grid, p, [0.0, 0.0, 1.0], [[0.0; 3]; 2], false)
                .sum[0]
        })
        .collect();
    (values, surface_variance(params, falloff, scene.density))
}

#[test]
fn flat_square_has_the_variance_of_the_formula() {
    for falloff in Falloff::ALL {
        let params = Params {
            seed: 2,
            ..Params::default()
        };
        // 600² points 2 units apart: about 7000 independent patches of area 1/(2a²), so the
        // measured variance is good to about 2 %.
        let (values, formula) = plane_image(&params, falloff, 600, 2.0);
        let (mean, variance) = mean_and_variance(&values);
        eprintln!(
            "{falloff:?}: variance {variance:.4}, formula {formula:.4}, ratio {:.4}, mean {mean:.4}",
            variance / formula
        );
        assert!(
            (variance / formula - 1.0).abs() < 0.05,
            "{falloff:?}: {variance} vs {formula}"
        );
    }
}

#[test]
fn flat_square_spectrum_peaks_at_f0_along_omega0() {
    // On z = 0 with the frame direction +y: t = +y and b = n × t = -x, so ω0 in the tangent plane
    // points along (x, y) = (-sin ω0, cos ω0).
    for omega0 in [0.4f32, 2.0] {
        let params = Params {
            a: 0.025,
            f0: 0.0625,
            omega0,
            kernel: Kernel::Gabor,
            ..Params::default()
        };
        let (values, _) = plane_image(&params, Falloff::Gaussian, 512, 1.0);
        let p = Periodogram::of_image(&values, 512, 512).unwrap();
        let dir = (-f64::from(omega0.sin()), f64::from(omega0.cos()));
        let (cx, cy) = p.centroid_in_half_plane(dir);
        let error =
            ((cx - 0.0625 * dir.0).powi(2) + (cy - 0.0625 * dir.1).powi(2)).sqrt() / p.bin();
        eprintln!(
            "ω0 = {omega0}: centroid ({cx:.4}, {cy:.4}), expected ({:.4}, {:.4}): {error:.2} bins",
            0.0625 * dir.0,
            0.0625 * dir.1
        );
        assert!(error <= 1.5, "{error} bins off");
    }
}
