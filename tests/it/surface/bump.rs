//! Bump mapping on surfaces (issue 20): the setup-free noise's exact gradient, one lobe and a
//! table of three, against central differences of the noise itself on a flat surface (a plane
//! with a fixed normal: its tangent frame does not change along it, so differences along t and b
//! are the true derivative), every kernel, truncation and filtering; and the surface's Lambert
//! shading and view-frame light.

use crate::common::differences::Differences;
use gabor_lab::noise::bump::{lambert, surface_shading, view_light_to_world};
use gabor_lab::noise::kernel::support_radius;
use gabor_lab::noise::params::{Filtering, Method};
use gabor_lab::noise::surface::{
    Falloff, Fragment, SurfaceNoise, SurfaceSamples, sampler_params_in_box,
};
use gabor_lab::noise::{Kernel, Params, Truncation};
use gabor_lab::sampling::poisson::sample;

const THREE: &str = "1:0.08:0.3:0.06:2.5;0.7:0.12:1.2:0.04:0.5;0.4:0.05:2.5:0.09:3";

fn base() -> Params {
    Params {
        a: 0.06,
        f0: 0.08,
        impulses: 32.0,
        aspect: 3.0,
        seed: 11,
        ..Params::default()
    }
}

/// Samples in a box around the origin wide enough for every support met by points within 12
/// of it (the widest: r = 24 at a = 0.04, times aspect 3).
fn samples(params: &Params) -> SurfaceSamples {
    let half = 110.0;
    let sampler = sampler_params_in_box(params, Falloff::Gaussian, [-half; 3], [half; 3]);
    let points = sample(sampler.clone()).unwrap();
    SurfaceSamples::new(&sampler, &points, params.seed, support_radius(params.a)).unwrap()
}

fn unit(v: [f32; 3]) -> [f32; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / l)
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Central differences of the noise's real part along t and b at 300 points of the plane
/// through the origin with normal (0.3, 0.4, 0.866), against the gradient's components there.
/// As tests/it/plane/bump.rs: where the kernel steps at r (the hard cut; the filtered cosine kernel,
/// widened past the r that still ends it) a point is compared where the differences over h, h/2
/// and h/4 agree to 5e-4 of the RMS, else counted as straddling a step (two: h and h/4 alone
/// were fooled once in 600 by two steps within h whose errors cancelled in their difference). Returns (the worst error
/// over the RMS, the fraction straddling, the largest |∇n·N| over the RMS).
fn compare_with_differences(
    noise: &SurfaceNoise,
    grid: &gabor_lab::sampling::Grid,
    unfiltered: bool,
    steps_at_r: bool,
) -> (f64, f64, f64) {
    let n = unit([0.3, 0.4, 0.866]);
    let (t, b) = noise.frame(n, &[0.0; 6]);
    let shape = &noise.shape;
    let h = 1e-3 * shape.radius.min(1.0 / shape.f0);
    // A footprint of a few units a pixel, held fixed along the plane.
    let dp = [
        [3.0 * t[0], 3.0 * t[1], 3.0 * t[2]],
        [0, 1, 2].map(|i| 1.5 * t[i] + 2.5 * b[i]),
    ];
    let fragment = |p: [f32; 3]| Fragment {
        dp,
        ..Fragment::at(p, n)
    };
    let mut differences = Differences::default();
    let mut normal_part = 0.0f64;
    for k in 0..300 {
        let (u, v) = (
            -11.0 + 0.0737 * k as f32,
            -10.0 + 20.0 * ((k as f32 * 0.618_034) % 1.0),
        );
        let p: [f32; 3] = std::array::from_fn(|i| u * t[i] + v * b[i]);
        let g = noise.gradient(grid, &fragment(p), unfiltered);
        assert_eq!(
            g.value,
            noise.value(grid, &fragment(p), unfiltered),
            "the gradient's loop is the value's"
        );
        normal_part = normal_part.max(f64::from(dot(g.gradient, n)).abs());
        let value = |e: [f32; 3], step: f32| {
            let q: [f32; 3] = std::array::from_fn(|i| p[i] + step * e[i]);
            f64::from(noise.value(grid, &fragment(q), unfiltered).sum[0])
        };
        for e in [t, b] {
            // The step actually taken, after rounding the points to f32.
            let central = |step: f32| (value(e, step) - value(e, -step)) / (2.0 * f64::from(step));
            let (wide, mid, narrow) = (central(h), central(h / 2.0), central(h / 4.0));
            let analytic = f64::from(dot(g.gradient, e));
            let disagree = (wide - mid).abs().max((mid - narrow).abs());
            differences.push(wide, disagree, analytic);
        }
    }
    let (worst, straddling) = differences.score(steps_at_r);
    (worst, straddling, normal_part / differences.rms())
}

#[test]
fn the_setup_free_gradient_is_the_derivative_of_the_noise_on_a_flat_surface() {
    for lobes in [None, Some(THREE)] {
        let mut params = base();
        if let Some(table) = lobes {
            params.set("lobes", table).unwrap();
        }
        let samples = samples(&params);
        for kernel in Kernel::ALL {
            for truncation in Truncation::ALL {
                for unfiltered in [true, false] {
                    let params = Params {
                        kernel,
                        truncation,
                        filtering: if kernel == Kernel::Anisotropic {
                            Filtering::Isotropic
                        } else {
                            Filtering::Anisotropic
                        },
                        method: Method::SetupFree,
                        ..params.clone()
                    };
                    let noise = SurfaceNoise::new(&params, Falloff::Gaussian, [0.2, 1.0, 0.3]);
                    assert_eq!(noise.lobes.is_mixture(), lobes.is_some());
                    let steps_at_r =
                        truncation == Truncation::Hard || (kernel == Kernel::Cosine && !unfiltered);
                    let (worst, straddling, normal) =
                        compare_with_differences(&noise, &samples.grid, unfiltered, steps_at_r);
                    let name = format!(
                        "{kernel:?} {truncation:?} {} {} lobe(s)",
                        if unfiltered { "unfiltered" } else { "filtered" },
                        params.lobes.0.len().max(1)
                    );
                    eprintln!(
                        "{name}: worst {worst:.1e} of the rms, {:.1} % straddle a step, |∇n·N| ≤ {normal:.1e} of the rms",
                        100.0 * straddling
                    );
                    assert!(worst < 1e-3, "{name}: worst {worst:e} of the rms");
                    // Tangent: t gx + b gy, up to rounding.
                    assert!(normal < 1e-5, "{name}: normal part {normal:e}");
                    // About 4Nh/r of the points lie within h of a rim (more for the anisotropic
                    // kernel's ellipse of aspect 3: 0.37 measured); most are compared.
                    assert!(straddling < 0.5, "{name}: {straddling} straddle");
                }
            }
        }
    }
}

#[test]
fn unbumped_surface_shading_is_lamberts_term_of_the_normal() {
    let light = unit([-0.4, 0.5, 0.77]);
    for k in 0..200 {
        let a = k as f32 * 0.731;
        let z = -1.0 + 2.0 * ((k as f32 * 0.618_034) % 1.0);
        let s = (1.0 - z * z).sqrt();
        let n = [s * a.cos(), s * a.sin(), z];
        let gradient = [0.3 * a.sin(), -0.2, 0.1 * z];
        let shaded = surface_shading(n, gradient, 0.0, light);
        let expected = dot(n, light).max(0.0);
        assert!(
            (shaded - expected).abs() < 1e-6,
            "{n:?}: {shaded} vs {expected}"
        );
        assert_eq!(shaded, lambert(n, light));
    }
    // Bumped: the height rising away from the light (∇n against it) turns N' toward it.
    // N' = (0.3, 0, 1) / 1.04403: N'·l̂ = (0.18 + 0.8) / 1.04403.
    let light = [0.6, 0.0, 0.8];
    let toward = surface_shading([0.0, 0.0, 1.0], [-0.1, 0.0, 0.0], 3.0, light);
    let away = surface_shading([0.0, 0.0, 1.0], [0.1, 0.0, 0.0], 3.0, light);
    eprintln!("flat 0.8, toward {toward}, away {away}");
    assert!((toward - 0.98 / 1.044_030_7).abs() < 1e-6, "{toward}");
    assert!(away < 0.8, "{away}");
    // A face turned from the light gets none of it.
    assert_eq!(surface_shading([0.0, 0.0, -1.0], [0.0; 3], 0.0, light), 0.0);
}

#[test]
fn the_view_frame_light_turns_with_the_camera() {
    // Looking down -z: the view's frame is the world's.
    let l = view_light_to_world([0.0, 0.0, 300.0], [-0.4, 0.5, 0.77]);
    let expected = unit([-0.4, 0.5, 0.77]);
    for i in 0..3 {
        assert!((l[i] - expected[i]).abs() < 1e-6, "{l:?}");
    }
    // From +x: right is -z, up is y, back is x.
    let l = view_light_to_world([200.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    assert!((l[2] + 1.0).abs() < 1e-6 && l[0].abs() < 1e-6, "{l:?}");
    let l = view_light_to_world([200.0, 0.0, 0.0], [0.0, 0.0, 2.0]);
    assert!((l[0] - 1.0).abs() < 1e-6, "{l:?}");
    // Orbiting with the camera: the light stays put on the screen, so its angle to the eye does.
    for k in 0..50 {
        let yaw = k as f32 * 0.4;
        let eye = [300.0 * yaw.sin(), 80.0, 300.0 * yaw.cos()];
        let l = view_light_to_world(eye, [-0.4, 0.5, 0.77]);
        let lit = dot(l, unit(eye));
        assert!((lit - expected[2]).abs() < 1e-5, "{lit}");
        assert!((dot(l, l) - 1.0).abs() < 1e-5);
    }
}
