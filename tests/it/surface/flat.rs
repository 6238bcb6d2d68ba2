//! The surface noise against what it should be: on a flat square it is the 2D noise (spectrum
//! peak at F0 along ω0 in the tangent frame) with the variance derived in src/noise/surface.rs,
//! and with a table of lobes the plane's mixture spectrum with the variance derived in
//! src/noise/surface/lobes.rs.

use gabor_lab::noise::kernel::Sym2;
use gabor_lab::noise::params::Method;
use gabor_lab::noise::spectrum::{Periodogram, mean_and_variance};
use gabor_lab::noise::stats;
use gabor_lab::noise::surface::{
    Falloff, SurfaceNoise, SurfaceSamples, method_variance, sampler_params_in_box,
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
    let formula = method_variance(params, Method::SetupFree, falloff, scene.density);
    (values, formula)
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

fn with_lobes(params: Params, table: &str) -> Params {
    let mut p = params;
    p.set("lobes", table).unwrap();
    p
}

#[test]
fn a_table_of_lobes_on_a_flat_square_has_the_variance_of_the_formula() {
    // Two lobes of different bandwidths, so each lobe's falloff slab differs and the gain
    // c_i = √(E_1 / E_i) is needed for σ² = λ3 E[w²] E_1 Σ p_i ∫∫ g_i².
    for falloff in Falloff::ALL {
        let params = with_lobes(
            Params {
                seed: 3,
                ..Params::default()
            },
            "1:0.0625:0.4:0.05;1.5:0.12:2:0.08",
        );
        let (values, formula) = plane_image(&params, falloff, 600, 2.0);
        let (mean, variance) = mean_and_variance(&values);
        eprintln!(
            "two lobes, {falloff:?}: variance {variance:.4}, formula {formula:.4}, ratio {:.4}, mean {mean:.4}",
            variance / formula
        );
        assert!(
            (variance / formula - 1.0).abs() < 0.05,
            "{falloff:?}: {variance} vs {formula}"
        );
    }
}

#[test]
fn a_table_of_lobes_on_a_flat_square_has_the_planes_mixture_spectrum() {
    // Lobe 1 at a = 0.03 and lobe 2 at a = 0.05, of equal weight. Each lobe's power in the disks
    // of 2σ_f (σ_f = a / √(2π)) around its centre and mirror is measured on the surface's image
    // (averaged over 6 sample sets: one image's lobe powers scatter by 20 %, each lobe having
    // half the samples) and computed from the plane's analytic mixture spectrum over the same
    // bins: their ratios agree. Without the gain (a wider slab for the narrower-band lobe 1)
    // lobe 2 over lobe 1 would come out a_1 / a_2 = 0.6 times the plane's.
    let table = "1:0.0625:0.4:0.03;1:0.15:2:0.05";
    let mut sum: Option<Periodogram> = None;
    let mut params = Params::default();
    for seed in 0..6 {
        params = with_lobes(
            Params {
                kernel: Kernel::Gabor,
                seed,
                ..Params::default()
            },
            table,
        );
        let (values, _) = plane_image(&params, Falloff::Gaussian, 512, 1.0);
        let p = Periodogram::of_image(&values, 512, 512).unwrap();
        match &mut sum {
            None => sum = Some(p),
            Some(s) => s.power.iter_mut().zip(&p.power).for_each(|(a, b)| *a += b),
        }
    }
    let p = sum.unwrap();
    // The tangent frame on z = 0 with direction +y: ω in the tangent plane is (-sin ω, cos ω).
    let mut shares = Vec::new();
    for lobe in &params.lobes.0 {
        let (w, f0, a) = (
            f64::from(lobe.omega0),
            f64::from(lobe.f0),
            f64::from(lobe.a),
        );
        let (fx, fy) = (-f0 * w.sin(), f0 * w.cos());
        let radius = 2.0 * a / (2.0 * std::f64::consts::PI).sqrt();
        let (mut measured, mut analytic) = (0.0, 0.0);
        for y in 0..p.size {
            for x in 0..p.size {
                let (gx, gy) = p.frequency(x, y);
                let near = |cx: f64, cy: f64| (gx - cx).hypot(gy - cy) <= radius;
                if near(fx, fy) || near(-fx, -fy) {
                    measured += p.power[y * p.size + x];
                    // The same bin in the tangent frame: (g·t, g·b) with t = +y, b = -x.
                    let (u, v) = (gy, -gx);
                    analytic += stats::power_spectrum(&params, u, v, Sym2::ZERO).unwrap();
                }
            }
        }
        eprintln!(
            "lobe at f0 {f0}, ω0 {w}, a {a}: power measured {measured:.0}, the plane's analytic {analytic:.0}"
        );
        shares.push((measured, analytic));
    }
    let measured = shares[1].0 / shares[0].0;
    let analytic = shares[1].1 / shares[0].1;
    eprintln!("lobe 2 over lobe 1: measured {measured:.3}, the plane's {analytic:.3}");
    assert!(
        (measured / analytic - 1.0).abs() < 0.2,
        "{measured} vs {analytic}"
    );
}
