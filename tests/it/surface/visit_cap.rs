//! The surface's per-fragment cap (`MAX_VISITS` samples that can contribute) is never hit
//! anywhere in the allowed parameter range: proved by a packing bound, and measured.
//!
//! The bound: the samples that can contribute at a point lie in the slab |d| < r and the support,
//! an ellipse of semi-axes r and r·aspect on the tangent plane: inside an elliptic cylinder. The
//! sampler keeps them r_s apart, so balls of radius ρ = r_s/2 around them are disjoint and lie in
//! that cylinder grown by ρ (semi-axes r + ρ, r·aspect + ρ, half-height r + ρ). No packing of
//! equal balls fills more than π/√18 of space (Kepler's bound, proved by Hales), so
//!   N ≤ (π/√18) · π (r + ρ)(r·aspect + ρ) · 2 (r + ρ) / ((4/3) π ρ³).

use gabor_lab::noise::kernel::support_radius;
use gabor_lab::noise::params::{Kernel, range_of};
use gabor_lab::noise::surface::{
    Falloff, MAX_VISITS, SurfaceNoise, SurfaceSamples, sampler_params, sampler_params_in_box,
};
use gabor_lab::noise::{Params, Truncation};
use gabor_lab::sampling::poisson::sample;

fn packing_bound(params: &Params, falloff: Falloff) -> f64 {
    let r = f64::from(support_radius(params.a));
    let aspect = f64::from(params.effective_aspect());
    let rho = sampler_params(params, falloff).radius / 2.0;
    let cylinder = std::f64::consts::PI * (r + rho) * (r * aspect + rho) * 2.0 * (r + rho);
    let kepler = std::f64::consts::PI / 18f64.sqrt();
    kepler * cylinder / (4.0 / 3.0 * std::f64::consts::PI * rho.powi(3))
}

/// Every corner of the allowed range that changes the count: impulses, a, the aspect (the
/// anisotropic kernel), the falloff (the truncation does not move samples or the support).
fn corners() -> Vec<(Params, Falloff)> {
    let (i_lo, i_hi) = range_of("impulses").unwrap();
    let (a_lo, a_hi) = range_of("a").unwrap();
    let (s_lo, s_hi) = range_of("aspect").unwrap();
    let mut out = Vec::new();
    for impulses in [i_lo, i_hi] {
        for a in [a_lo, 0.05, a_hi] {
            for (kernel, aspect) in [
                (Kernel::Gabor, 1.0),
                (Kernel::Anisotropic, s_lo),
                (Kernel::Anisotropic, s_hi),
            ] {
                for falloff in Falloff::ALL {
                    let params = Params {
                        impulses,
                        a,
                        kernel,
                        aspect,
                        ..Params::default()
                    };
                    out.push((params, falloff));
                }
            }
        }
    }
    out
}

#[test]
fn the_packing_bound_keeps_every_allowed_setting_under_the_cap() {
    let mut worst: f64 = 0.0;
    for (params, falloff) in corners() {
        let bound = packing_bound(&params, falloff);
        let refused = sampler_params(&params, falloff).validate().is_err();
        eprintln!(
            "impulses {} a {} {:?} aspect {} {falloff:?}: at most {bound:.0} samples can contribute{}",
            params.impulses,
            params.a,
            params.kernel,
            params.aspect,
            if refused {
                " (refused: over the sample budget)"
            } else {
                ""
            }
        );
        // Every setting the app samples is proved under the cap; the others are refused with a
        // message before any work.
        assert!(
            refused || bound <= f64::from(MAX_VISITS),
            "{bound} > {MAX_VISITS}"
        );
        if !refused {
            worst = worst.max(bound);
        }
    }
    eprintln!("the largest bound of a sampled setting: {worst:.0} (cap {MAX_VISITS})");
    // The bound does not depend on a (everything scales with r): the densest setting is sampled.
    assert!(worst > 0.5 * f64::from(MAX_VISITS), "{worst}");
}

#[test]
fn no_fragment_hits_the_cap_at_the_corners_of_the_range() {
    // Measured with the CPU twin (the GPU's twin: tests/it/gpu/surface.rs holds their counts equal)
    // at points on a sphere of radius 3r inside a box of the same density, every corner that the
    // count depends on (a only scales the scene), both truncations.
    let mut most = 0;
    for (params, falloff) in corners().into_iter().filter(|(p, _)| p.a == 0.05) {
        let r = f64::from(support_radius(params.a));
        let reach = f64::from(SurfaceNoise::new(&params, falloff, [0.0, 1.0, 0.0]).reach());
        // The probe sphere and everything within the lookup's reach of it.
        let half = 3.0 * r + reach + r;
        let sampler = sampler_params_in_box(&params, falloff, [-half; 3], [half; 3]);
        let points = sample(sampler.clone()).unwrap();
        let samples = SurfaceSamples::new(&sampler, &points, 1, r as f32).unwrap();
        for truncation in Truncation::ALL {
            let noise = SurfaceNoise::new(
                &Params {
                    truncation,
                    ..params.clone()
                },
                falloff,
                [0.0, 1.0, 0.0],
            );
            let probes = (0..400).map(|k| {
                // A Fibonacci sphere of radius 3r.
                let z = 1.0 - 2.0 * (k as f64 + 0.5) / 400.0;
                let phi = k as f64 * 2.399_963;
                let s = (1.0 - z * z).sqrt();
                let n = [s * phi.cos(), s * phi.sin(), z];
                (n.map(|x| (3.0 * r * x) as f32), n.map(|x| x as f32))
            });
            let stats = noise.visit_statistics(&samples.grid, probes);
            eprintln!(
                "impulses {} {:?} aspect {} {falloff:?} {truncation:?}: {} samples; most {} of {} contribute, mean {:.0}",
                params.impulses,
                params.kernel,
                params.aspect,
                points.len(),
                stats.max_contributing,
                MAX_VISITS,
                stats.mean_contributing
            );
            assert_eq!(stats.cap_hits, 0);
            most = most.max(stats.max_contributing);
        }
    }
    eprintln!("the most samples that contribute at any probe: {most} (cap {MAX_VISITS})");
    assert!(most > 100, "the densest corner was measured: {most}");
}

/// The solid noise's cap (`MAX_SOLID_VISITS`): its support is a ball of r, or for the 3D eq. 13
/// kernel an ellipsoid of semi-axes r along the direction and r·aspect across it; the samples in
/// it are r_s apart, so as above N ≤ (π/√18) (r + ρ)(r·aspect + ρ)² / ρ³.
fn solid_packing_bound(params: &Params, falloff: Falloff) -> f64 {
    let r = f64::from(support_radius(params.a));
    let aspect = f64::from(params.effective_aspect());
    let rho = sampler_params(params, falloff).radius / 2.0;
    let kepler = std::f64::consts::PI / 18f64.sqrt();
    kepler * (r + rho) * (r * aspect + rho).powi(2) / rho.powi(3)
}

#[test]
fn the_solid_noise_stays_under_its_own_cap() {
    use gabor_lab::noise::params::Method;
    use gabor_lab::noise::surface::{Fragment, MAX_SOLID_VISITS};
    let mut worst: f64 = 0.0;
    for (params, falloff) in corners() {
        let refused = sampler_params(&params, falloff).validate().is_err();
        let bound = solid_packing_bound(&params, falloff);
        assert!(
            refused || bound <= f64::from(MAX_SOLID_VISITS),
            "{params:?} {falloff:?}: {bound} > {MAX_SOLID_VISITS}"
        );
        if !refused {
            worst = worst.max(bound);
        }
    }
    eprintln!("solid: the largest bound of a sampled setting {worst:.0} (cap {MAX_SOLID_VISITS})");
    // Measured at the densest corner: 256 impulses, the anisotropic kernel at aspect 10.
    let params = Params {
        impulses: 256.0,
        kernel: Kernel::Anisotropic,
        aspect: 10.0,
        method: Method::Solid,
        ..Params::default()
    };
    let noise = SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0]);
    let r = f64::from(support_radius(params.a));
    let half = 4.0 * r + f64::from(noise.solid_reach());
    let sampler = sampler_params_in_box(&params, Falloff::Gaussian, [-half; 3], [half; 3]);
    let points = sample(sampler.clone()).unwrap();
    let samples = SurfaceSamples::new(&sampler, &points, 1, r as f32).unwrap();
    let (mut most, mut total) = (0, 0u64);
    for k in 0..200 {
        let z = 1.0 - 2.0 * (k as f64 + 0.5) / 200.0;
        let phi = k as f64 * 2.399_963;
        let s = (1.0 - z * z).sqrt();
        let n = [s * phi.cos(), s * phi.sin(), z].map(|x| x as f32);
        let f = Fragment::at(n.map(|x| (3.0 * r) as f32 * x), n);
        let visits = noise.value(&samples.grid, &f, true).visits;
        most = most.max(visits);
        total += u64::from(visits);
    }
    eprintln!(
        "solid at 256 impulses, aspect 10: mean {:.0}, most {most} samples in the support (bound {worst:.0}, cap {MAX_SOLID_VISITS})",
        total as f64 / 200.0
    );
    assert!(most < MAX_SOLID_VISITS && most > 1000, "{most}");
}
