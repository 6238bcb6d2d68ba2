//! Why setup-free (CPU twins): on a longitude/latitude sphere the texture-coordinate noise is
//! squeezed toward the poles and jumps across the seam, the solid noise loses its stripes where
//! the surface's normal is their direction, while the setup-free noise keeps F0 everywhere and
//! has no seam. Local frequencies are measured from the noise itself (the radius where the
//! ring-averaged periodogram of a 256 × 256 patch peaks), not from the code's formulas; the
//! `distortion` output (the analytic ratio) is held to them too. Also: the solid noise's variance
//! against its formula, and random against Poisson-disk samples (the paper's Figure 5).

use gabor_lab::noise::params::Method;
use gabor_lab::noise::spectrum::{Periodogram, mean_and_variance};
use gabor_lab::noise::surface::{
    Falloff, Fragment, SurfaceNoise, SurfaceSamples, sampler_params_in_box_for, solid_variance,
    surface_variance,
};
use gabor_lab::noise::{Kernel, Params};
use gabor_lab::sampling::Strategy;
use gabor_lab::sampling::poisson::sample;
use std::f32::consts::{PI, TAU};

/// Narrow lobes (a = 0.025: a spread of 1.8 bins around F0 = 16 bins of a 256-unit patch), the
/// stripes at 45° in the texture.
fn lobe_params() -> Params {
    Params {
        a: 0.025,
        f0: 0.0625,
        kernel: Kernel::Gabor,
        seed: 3,
        ..Params::default()
    }
}

/// Samples covering `points` with a margin of 1.2 kernel radii, by `strategy`.
fn samples_around(params: &Params, points: &[[f32; 3]], strategy: Strategy) -> SurfaceSamples {
    let r = f64::from(gabor_lab::noise::kernel::support_radius(params.a)) * 1.2;
    let mut lo = [f64::MAX; 3];
    let mut hi = [f64::MIN; 3];
    for p in points {
        for i in 0..3 {
            lo[i] = lo[i].min(f64::from(p[i]) - r);
            hi[i] = hi[i].max(f64::from(p[i]) + r);
        }
    }
    let sampler = sampler_params_in_box_for(params, Falloff::Gaussian, strategy, lo, hi);
    let points = sample(sampler.clone()).unwrap();
    SurfaceSamples::new(&sampler, &points, params.seed, r as f32).unwrap()
}

fn normalize(v: [f32; 3]) -> [f32; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / l)
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The sphere of radius `radius` around the origin with its longitude/latitude map: u the
/// longitude over 2π (the seam on the -x side), v the colatitude over 2π (square texels at the
/// equator), as `mesh::uv_layout::latitude_longitude` lays out the icosphere.
struct LatLongSphere {
    radius: f32,
}

impl LatLongSphere {
    fn uv(&self, p: [f32; 3]) -> [f32; 2] {
        [
            0.5 + p[2].atan2(p[0]) / TAU,
            (p[1] / self.radius).clamp(-1.0, 1.0).acos() / TAU,
        ]
    }

    /// The fragment at the point above `p`: its normal, a one-unit footprint along the tangent
    /// basis (e1, e2), and the texture coordinates with their derivatives along it (by central
    /// differences of the map itself).
    fn fragment(&self, p: [f32; 3], e1: [f32; 3], e2: [f32; 3]) -> Fragment {
        let n = normalize(p);
        let q = n.map(|x| x * self.radius);
        let uv = self.uv(q);
        let along = |e: [f32; 3]| {
            let h = 0.05;
            let plus = self.uv(
                normalize([q[0] + h * e[0], q[1] + h * e[1], q[2] + h * e[2]])
                    .map(|x| x * self.radius),
            );
            let minus = self.uv(
                normalize([q[0] - h * e[0], q[1] - h * e[1], q[2] - h * e[2]])
                    .map(|x| x * self.radius),
            );
            [
                (plus[0] - minus[0]) / (2.0 * h),
                (plus[1] - minus[1]) / (2.0 * h),
            ]
        };
        Fragment {
            uv,
            dp: [e1, e2],
            duv: [along(e1), along(e2)],
            ..Fragment::at(q, n)
        }
    }

    /// The n × n fragments of a patch around the unit direction `centre`, `spacing` apart.
    fn patch(&self, centre: [f32; 3], n: usize, spacing: f32) -> Vec<Fragment> {
        let c = normalize(centre);
        let helper = if c[1].abs() < 0.9 {
            [0.0, 1.0, 0.0]
        } else {
            [1.0, 0.0, 0.0]
        };
        let e1 = normalize(cross(helper, c));
        let e2 = cross(c, e1);
        grid_of(n, spacing, |a, b| {
            let p = [0, 1, 2].map(|i| self.radius * c[i] + a * e1[i] + b * e2[i]);
            self.fragment(p, e1, e2)
        })
    }
}

/// The local frequency of an n × n image of spacing `spacing`: the power-weighted mean radius
/// (cycles per unit) of its periodogram (Hann-windowed, mean removed). Every bin of the lobes
/// counts, so it is steadier than the peak of one realization's ring; a lobe of spread σ_f at F0
/// reads F0 (1 + σ_f² / 2F0²), 0.6 % high here; a low-pass blob reads its Rayleigh mean.
fn local_frequency(values: &[f32], n: usize, spacing: f32) -> f64 {
    let p = Periodogram::of_image(values, n, n).unwrap();
    let (mut weighted, mut total) = (0.0, 0.0);
    for (k, power) in p.power.iter().enumerate() {
        let (fx, fy) = p.frequency(k % p.size, k / p.size);
        weighted += (fx * fx + fy * fy).sqrt() * power;
        total += power;
    }
    weighted / total / f64::from(spacing)
}

/// The noise of `noise` (point-sampled) at `fragments`, and the distortion at the middle one.
fn evaluate(
    noise: &SurfaceNoise,
    samples: &SurfaceSamples,
    fragments: &[Fragment],
) -> (Vec<f32>, f32) {
    let values: Vec<f32> = fragments
        .iter()
        .map(|f| noise.value(&samples.grid, f, true).sum[0])
        .collect();
    let middle = &fragments[fragments.len() / 2 + (fragments.len() as f64).sqrt() as usize / 2];
    (values, noise.value(&samples.grid, middle, true).distortion)
}

#[test]
fn on_a_latitude_longitude_sphere_only_the_texture_noise_is_squeezed_at_the_pole() {
    let sphere = LatLongSphere { radius: 2000.0 };
    let params = lobe_params();
    let f0 = f64::from(params.f0);
    // The texture's scale that makes the equator 1:1 (the map's u and v both span 2πR per unit).
    let uv_scale = TAU * sphere.radius;
    // The direction along x: the setup-free frame's own singular points (where the direction is
    // normal to the surface, as any tangent field on a sphere must have: the hairy ball) are then
    // at ±x, neither at the map's poles nor at the equator point measured here.
    let base =
        SurfaceNoise::new(&params, Falloff::Gaussian, [1.0, 0.0, 0.0]).with_uv_scale(uv_scale);
    let colatitude = 12f32.to_radians();
    let places = [
        ("pole", [0.0, 1.0, 0.0]),
        ("equator", [0.0, 0.0, 1.0]),
        (
            "12° from the pole",
            [0.0, colatitude.cos(), colatitude.sin()],
        ),
    ];
    let n = 256;
    for (name, centre) in places {
        let fragments = sphere.patch(centre, n, 1.0);
        let points: Vec<[f32; 3]> = fragments.iter().map(|f| f.position).collect();
        let samples = samples_around(&params, &points, Strategy::Sphere);
        for method in [Method::SetupFree, Method::Uv] {
            let noise = base.with_method(method);
            let (values, distortion) = evaluate(&noise, &samples, &fragments);
            let ratio = local_frequency(&values, n, 1.0) / f0;
            eprintln!(
                "{name}: {} local frequency {ratio:.3} F0 (distortion output {distortion:.3})",
                method.name()
            );
            match (method, name) {
                (Method::Uv, "pole") => {
                    // The map collapses there: point-sampled, no single frequency (its
                    // distortion output is capped); its own filter, at one unit per pixel,
                    // fades it instead.
                    assert_eq!(distortion, gabor_lab::noise::surface::DISTORTION_MAX);
                    let filtered: Vec<f32> = (fragments.iter())
                        .map(|f| noise.value(&samples.grid, f, false).sum[0])
                        .collect();
                    let rms = mean_and_variance(&filtered).1.sqrt();
                    let sigma = gabor_lab::noise::stats::variance_truncated(&params).sqrt();
                    eprintln!(
                        "pole: uv filtered at one unit per pixel keeps {:.3} σ",
                        rms / sigma
                    );
                    assert!(rms < 0.5 * sigma, "{rms} vs σ {sigma}");
                }
                (Method::Uv, "12° from the pole") => {
                    // Squeezed along the parallels by 1/sin(12°) = 4.8: the stripes at 45° come
                    // to √((4.8² + 1) / 2) = 3.5 F0 at the patch's centre (2.7 to 5 across it).
                    assert!(ratio >= 2.0, "{name} uv: {ratio}");
                    assert!(
                        (f64::from(distortion) / ratio - 1.0).abs() < 0.2,
                        "{distortion} vs {ratio}"
                    );
                }
                _ => {
                    assert!((ratio - 1.0).abs() < 0.1, "{name} {method:?}: {ratio}");
                    assert!(
                        (f64::from(distortion) - ratio).abs() < 0.1,
                        "{distortion} vs {ratio}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_texture_noise_jumps_across_the_seam_and_the_others_do_not() {
    let sphere = LatLongSphere { radius: 500.0 };
    let params = lobe_params();
    // Pairs 0.5 units apart across the seam (longitude ±π) and elsewhere (longitude 3π/4), at 300
    // colatitudes from 30° to 150°.
    let pairs = |longitude: f32| -> Vec<(Fragment, Fragment)> {
        (0..300)
            .map(|i| {
                let colatitude = (30.0 + 120.0 * i as f32 / 299.0).to_radians();
                let ring = sphere.radius * colatitude.sin();
                let half_step = 0.25 / ring;
                let at = |phi: f32| {
                    let p = [
                        ring * phi.cos(),
                        sphere.radius * colatitude.cos(),
                        ring * phi.sin(),
                    ];
                    let e1 = [-phi.sin(), 0.0, phi.cos()];
                    let e2 = cross(normalize(p), e1);
                    sphere.fragment(p, e1, e2)
                };
                (at(longitude - half_step), at(longitude + half_step))
            })
            .collect()
    };
    let across = pairs(PI);
    let elsewhere = pairs(0.75 * PI);
    let points: Vec<[f32; 3]> = (across.iter().chain(&elsewhere))
        .flat_map(|(a, b)| [a.position, b.position])
        .collect();
    let samples = samples_around(&params, &points, Strategy::Sphere);
    // The seam itself: u runs to 1 on one side and starts from 0 on the other.
    assert!(
        across[150].0.uv[0] > 0.99 && across[150].1.uv[0] < 0.01,
        "{:?}",
        across[150]
    );
    let noise = SurfaceNoise::new(&params, Falloff::Gaussian, [0.0, 1.0, 0.0])
        .with_uv_scale(TAU * sphere.radius);
    for method in Method::ALL {
        let noise = noise.with_method(method);
        let mean_jump = |pairs: &[(Fragment, Fragment)]| {
            pairs
                .iter()
                .map(|(a, b)| {
                    let (x, y) = (
                        noise.value(&samples.grid, a, true),
                        noise.value(&samples.grid, b, true),
                    );
                    f64::from((x.sum[0] - y.sum[0]).abs())
                })
                .sum::<f64>()
                / pairs.len() as f64
        };
        let (at_seam, away) = (mean_jump(&across), mean_jump(&elsewhere));
        let ratio = at_seam / away;
        eprintln!(
            "{}: mean |Δn| across the seam {at_seam:.4}, elsewhere {away:.4}, ratio {ratio:.2}",
            method.name()
        );
        if method == Method::Uv {
            assert!(ratio >= 3.0, "the texture noise's seam: {ratio}");
        } else {
            assert!(ratio <= 1.5, "{method:?} has a seam: {ratio}");
        }
    }
}

/// An n × n grid of points `spacing` apart on the plane through the origin spanned by (e1, e2),
/// with its normal.
fn plane_fragments(e1: [f32; 3], e2: [f32; 3], n: usize, spacing: f32) -> Vec<Fragment> {
    let normal = normalize(cross(e1, e2));
    grid_of(n, spacing, |a, b| {
        Fragment::at([0, 1, 2].map(|i| a * e1[i] + b * e2[i]), normal)
    })
}

/// `at(a, b)` over an n × n grid centred on 0, `spacing` apart, row-major.
fn grid_of(n: usize, spacing: f32, at: impl Fn(f32, f32) -> Fragment) -> Vec<Fragment> {
    let half = n as f32 / 2.0;
    (0..n * n)
        .map(|k| {
            let a = ((k % n) as f32 - half) * spacing;
            let b = ((k / n) as f32 - half) * spacing;
            at(a, b)
        })
        .collect()
}

const X: [f32; 3] = [1.0, 0.0, 0.0];
const Y: [f32; 3] = [0.0, 1.0, 0.0];
const Z: [f32; 3] = [0.0, 0.0, 1.0];

#[test]
fn solid_noise_keeps_its_stripes_only_where_the_surface_contains_their_direction() {
    let params = lobe_params();
    let f0 = f64::from(params.f0);
    let noise = SurfaceNoise::new(&params, Falloff::Gaussian, Y).with_method(Method::Solid);
    let n = 256;
    for (name, e1, e2, contains) in [
        ("the plane z = 0 (contains the direction)", X, Y, true),
        ("the plane y = 0 (normal to it)", Z, X, false),
    ] {
        let fragments = plane_fragments(e1, e2, n, 1.0);
        let points: Vec<[f32; 3]> = fragments.iter().map(|f| f.position).collect();
        let samples = samples_around(&params, &points, Strategy::Sphere);
        let (values, distortion) = evaluate(&noise, &samples, &fragments);
        let ratio = local_frequency(&values, n, 1.0) / f0;
        eprintln!(
            "solid on {name}: local frequency {ratio:.3} F0 (distortion output {distortion:.3})"
        );
        if contains {
            assert!((ratio - 1.0).abs() < 0.1, "{ratio}");
            assert!((distortion - 1.0).abs() < 1e-6, "{distortion}");
        } else {
            assert!(ratio < 0.3, "{ratio}");
            assert!(distortion.abs() < 1e-6, "{distortion}");
        }
    }
}

#[test]
fn solid_noise_has_the_variance_of_its_formula_on_squares_of_three_orientations() {
    let params = Params {
        seed: 5,
        ..Params::default()
    };
    for kernel in [Kernel::Gabor, Kernel::Isotropic] {
        let params = Params {
            kernel,
            ..params.clone()
        };
        let noise = SurfaceNoise::new(&params, Falloff::Gaussian, Y).with_method(Method::Solid);
        for (name, e1, e2) in [("normal z", X, Y), ("normal x", Y, Z), ("normal y", Z, X)] {
            // 600² points 2 units apart: about 7000 independent patches.
            let fragments = plane_fragments(e1, e2, 600, 2.0);
            let points: Vec<[f32; 3]> = fragments.iter().map(|f| f.position).collect();
            let samples = samples_around(&params, &points, Strategy::Sphere);
            let (values, _) = evaluate(&noise, &samples, &fragments);
            let (_, variance) = mean_and_variance(&values);
            let formula = solid_variance(&params, samples.density);
            eprintln!(
                "solid {kernel:?}, {name}: variance {variance:.4}, formula {formula:.4}, ratio {:.4}",
                variance / formula
            );
            assert!(
                (variance / formula - 1.0).abs() < 0.05,
                "{kernel:?} {name}: {variance} vs {formula}"
            );
        }
    }
}

/// Block variances' coefficient of variation: how much the local contrast varies across an
/// n × n image, in blocks of `block` × `block`.
fn contrast_variation(values: &[f32], n: usize, block: usize) -> f64 {
    let blocks = n / block;
    let variances: Vec<f64> = (0..blocks * blocks)
        .map(|b| {
            let (bx, by) = (b % blocks, b / blocks);
            let cells: Vec<f32> = (0..block * block)
                .map(|k| values[(by * block + k / block) * n + bx * block + k % block])
                .collect();
            mean_and_variance(&cells).1
        })
        .collect();
    let mean = variances.iter().sum::<f64>() / variances.len() as f64;
    let spread = variances.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / variances.len() as f64;
    spread.sqrt() / mean
}

/// The variance the noise has at each fragment given where the samples are (the weights left
/// random): E[w²] Σ_k (f(d_k) g_k)², the local contrast the point process sets; returns the
/// coefficient of variation of it over `fragments`.
fn expected_contrast_variation(
    noise: &SurfaceNoise,
    samples: &SurfaceSamples,
    fragments: &[Fragment],
) -> f64 {
    let local: Vec<f64> = fragments
        .iter()
        .map(|f| {
            let (t, b) = noise.frame(f.normal, &f.guide);
            let kernel = noise.filtered_kernel(f.dp, t, b, true);
            let mut sum = 0.0f64;
            samples.grid.query(f.position, noise.reach(), |s| {
                let unit = gabor_lab::sampling::GridSample { weight: 1.0, ..*s };
                if let Some(g) =
                    noise.sample_contribution(&unit, f.position, f.normal, t, b, &kernel)
                {
                    sum += f64::from(g[0]).powi(2) / 3.0;
                }
            });
            sum
        })
        .collect();
    let mean = local.iter().sum::<f64>() / local.len() as f64;
    let spread = local.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / local.len() as f64;
    spread.sqrt() / mean
}

#[test]
fn random_samples_give_the_same_variance_and_a_less_even_contrast() {
    let params = Params {
        seed: 8,
        ..Params::default()
    };
    let noise = SurfaceNoise::new(&params, Falloff::Gaussian, Y);
    let n = 600;
    let fragments = plane_fragments(X, Y, n, 2.0);
    let points: Vec<[f32; 3]> = fragments.iter().map(|f| f.position).collect();
    let mut variation = Vec::new();
    for strategy in [Strategy::Sphere, Strategy::Random] {
        let samples = samples_around(&params, &points, strategy);
        let (values, _) = evaluate(&noise, &samples, &fragments);
        let (_, variance) = mean_and_variance(&values);
        let formula = surface_variance(&params, Falloff::Gaussian, samples.density);
        // Blocks of 20 × 20 points: 40 units, two kernel radii a side.
        let cv = contrast_variation(&values, n, 20);
        let expected = expected_contrast_variation(&noise, &samples, &fragments[..40_000]);
        eprintln!(
            "{} samples: {} of them, variance {variance:.4} (formula {formula:.4}, ratio {:.4}); the local variance the samples set varies by {expected:.4} (std / mean over 40 000 points), the measured block variances by {cv:.3}",
            strategy.name(),
            samples.grid.samples.len(),
            variance / formula
        );
        assert!(
            (variance / formula - 1.0).abs() < 0.05,
            "{strategy:?}: {variance} vs {formula}"
        );
        variation.push((expected, cv));
    }
    let (poisson, random) = (variation[0], variation[1]);
    eprintln!(
        "random / Poisson-disk: local variance variation {:.2}x, block variance variation {:.3}x",
        random.0 / poisson.0,
        random.1 / poisson.1
    );
    // A Poisson process puts a count of mean N and deviation √N in each support; Poisson-disk
    // samples spread more evenly (measured 1.84x).
    assert!(random.0 > 1.5 * poisson.0, "{variation:?}");
}
