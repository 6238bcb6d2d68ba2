//! Bump mapping's gradient for the solid and texture-coordinate methods (issue 20): the analytic
//! gradient on the surface (`SurfaceNoise::gradient`) against central differences of the noise
//! itself on flat fragments, every kernel and truncation, filtered and not; the texture method
//! with one lobe and several. As tests/it/plane/bump.rs does for the plane.

use crate::common::differences::{Differences, steps_at_r};
use gabor_lab::noise::kernel::support_radius;
use gabor_lab::noise::params::{Filtering, Method};
use gabor_lab::noise::surface::{
    Falloff, Fragment, SurfaceGradient, SurfaceNoise, SurfaceSamples, sampler_params_in_box,
};
use gabor_lab::noise::{Kernel, Params, Truncation};
use gabor_lab::sampling::Grid;
use gabor_lab::sampling::poisson::sample;

const THREE: &str = "1:0.0625:0.7853982:0.05:1;0.5:0.12:-0.9:0.05:2;0.25:0.03:2.2:0.08:0.5";

/// The solid kernels' direction (oblique to every plane used here).
const DIRECTION: [f32; 3] = [0.2, 1.0, 0.3];

/// One evaluation on a flat patch at in-plane coordinates (a, b): the noise's real part, the
/// analytic gradient along the patch's two axes (G·e1, G·e2), and the point the fragment really
/// is at in (a, b), after its inputs were rounded to f32.
struct Eval {
    value: f64,
    along: [f64; 2],
    place: [f64; 2],
}

/// Central differences of `at` against its analytic gradient at 300 points of a 60 × 60 patch,
/// as tests/it/plane/bump.rs compares the plane's: h = 1e-3 min(r, 1/F0); a difference is corrected by
/// the analytic gradient for where rounding put its two points (G·(Δplace - 2h e), a part in 1e4
/// of it at most); for a noise that steps at r (the hard cut, the filtered cosine kernel) a point
/// is compared where the differences over h and h/4 agree to 5e-4 of the RMS, and otherwise
/// counted as straddling a step. Returns (worst error / RMS, the fraction that straddle).
fn compare_with_differences(params: &Params, at: impl Fn(f64, f64) -> Eval) -> (f64, f64) {
    let h = 1e-3 * f64::from(support_radius(params.a).min(1.0 / params.f0));
    let mut differences = Differences::default();
    for k in 0..300 {
        let (a, b) = (
            -30.0 + 60.0 * (0.5 + 0.618_034 * f64::from(k)).fract(),
            -30.0 + 60.0 * (0.5 + 0.754_878 * f64::from(k)).fract(),
        );
        let g = at(a, b);
        for axis in 0..2 {
            let e = [
                f64::from(u8::from(axis == 0)),
                f64::from(u8::from(axis == 1)),
            ];
            let central = |h: f64| {
                let plus = at(a + e[0] * h, b + e[1] * h);
                let minus = at(a - e[0] * h, b - e[1] * h);
                let off = [0, 1].map(|i| plus.place[i] - minus.place[i] - 2.0 * h * e[i]);
                let correction = g.along[0] * off[0] + g.along[1] * off[1];
                (plus.value - minus.value - correction) / (2.0 * h)
            };
            let (wide, narrow) = (central(h), central(h / 4.0));
            differences.push(wide, (wide - narrow).abs(), g.along[axis]);
        }
    }
    differences.score(steps_at_r(params))
}

/// The gradient at `f`, its value held to `value()`'s bit for bit.
fn gradient(noise: &SurfaceNoise, grid: &Grid, f: &Fragment, unfiltered: bool) -> SurfaceGradient {
    let g = noise.gradient(grid, f, unfiltered);
    assert_eq!(
        g.value,
        noise.value(grid, f, unfiltered),
        "{:?}: the gradient's loop is the value's",
        noise.method
    );
    g
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f64 {
    (0..3).map(|i| f64::from(a[i]) * f64::from(b[i])).sum()
}

/// Every kernel × truncation × filtering (none: the `unfiltered` flag; the footprint by the
/// anisotropic and the isotropic filter), the anisotropic kernel at aspect 3, with `lobes`.
fn settings(lobes: Option<&str>) -> Vec<(Params, bool)> {
    let mut out = Vec::new();
    for kernel in Kernel::ALL {
        for truncation in Truncation::ALL {
            for (filtering, unfiltered) in [
                (Filtering::None, true),
                (Filtering::Anisotropic, false),
                (Filtering::Isotropic, false),
            ] {
                let mut params = Params {
                    kernel,
                    truncation,
                    filtering,
                    aspect: 3.0,
                    ..Params::default()
                };
                if let Some(table) = lobes {
                    params.set("lobes", table).unwrap();
                }
                out.push((params, unfiltered));
            }
        }
    }
    out
}

/// Checks one setting's figures, printed first: the worst error, and for the hard cut that the
/// straddling points, told apart, are no more than `straddle_bound` of them.
fn check(name: &str, params: &Params, (worst, straddling): (f64, f64), straddle_bound: f64) {
    eprintln!(
        "{name}: worst {worst:.1e} of the rms, {:.1} % straddle a step",
        100.0 * straddling
    );
    assert!(worst < 1e-3, "{name}: worst {worst:e} of the rms");
    if params.truncation == Truncation::Hard {
        assert!(straddling < straddle_bound, "{name}: {straddling} straddle");
    }
}

/// Samples around the patch of the solid test (z = Z, |x|, |y| ≤ 30), with a margin of the
/// support's reach.
fn samples_for(params: &Params) -> SurfaceSamples {
    let r = f64::from(support_radius(params.a));
    let margin = 1.2 * r * f64::from(params.aspect).max(1.0);
    let (lo, hi) = ([-30.0 - margin; 3], [30.0 + margin; 3]);
    let sampler = sampler_params_in_box(params, Falloff::Gaussian, lo, hi);
    let points = sample(sampler.clone()).unwrap();
    SurfaceSamples::new(&sampler, &points, params.seed, r as f32).unwrap()
}

const Z: f32 = 0.37;

/// The solid noise on the plane z = Z (its axes x and y, so a step along one leaves the other
/// and z exact): the 3D kernels' analytic gradient projected on the plane.
#[test]
fn the_solid_gradient_is_the_derivative_of_the_noise_on_a_plane() {
    for (params, unfiltered) in settings(None) {
        let samples = samples_for(&params);
        let noise =
            SurfaceNoise::new(&params, Falloff::Gaussian, DIRECTION).with_method(Method::Solid);
        let n = [0.0, 0.0, 1.0];
        // A footprint of 3 units by 2, turned in the plane.
        let dp = [[2.6, 1.5, 0.0], [-1.0, 1.73, 0.0]];
        let at = |a: f64, b: f64| {
            let p = [a as f32, b as f32, Z];
            let f = Fragment {
                dp,
                ..Fragment::at(p, n)
            };
            let g = gradient(&noise, &samples.grid, &f, unfiltered);
            assert!(dot(g.gradient, n).abs() < 1e-6 * dot(g.gradient, g.gradient).sqrt() + 1e-30);
            Eval {
                value: f64::from(g.value.sum[0]),
                along: [f64::from(g.gradient[0]), f64::from(g.gradient[1])],
                place: [f64::from(p[0]), f64::from(p[1])],
            }
        };
        let name = format!(
            "solid {:?} {:?} {:?}",
            params.kernel, params.truncation, params.filtering
        );
        // About λ3 · (the support's surface) · 2h of the points lie within h of a kernel's rim,
        // per axis: 1.32 N samples in a ball of r, 0.2 at N = 64 (0.3 for the ellipsoid of
        // aspect 3, whose surface per sample is larger).
        check(&name, &params, compare_with_differences(&params, at), 0.5);
    }
}

/// A flat mesh's fragment: the plane through O with orthonormal axes E1, E2, texture coordinates
/// the affine map uv = UV0 + L (a, b) of the point O + a E1 + b E2, and screen derivatives of the
/// point `dp` in the plane with those of uv the same map of them.
const O: [f32; 3] = [3.0, -2.0, 5.0];
const UV0: [f64; 2] = [4.25, -3.5];
const L: [[f64; 2]; 2] = [[0.9, 0.35], [-0.2, 1.1]];

fn axes() -> ([f32; 3], [f32; 3]) {
    let n = [0.3f32, -0.5, 0.81];
    let l = n.iter().map(|x| x * x).sum::<f32>().sqrt();
    let n = n.map(|x| x / l);
    let e1 = {
        let t = [n[2], 0.0, -n[0]];
        let l = (t[0] * t[0] + t[2] * t[2]).sqrt();
        t.map(|x| x / l)
    };
    let e2 = [
        n[1] * e1[2] - n[2] * e1[1],
        n[2] * e1[0] - n[0] * e1[2],
        n[0] * e1[1] - n[1] * e1[0],
    ];
    (e1, e2)
}

/// The fragment at (a, b) and where its rounded texture coordinates put it in (a, b).
fn mesh_fragment(a: f64, b: f64, footprint: [[f64; 2]; 2]) -> (Fragment, [f64; 2]) {
    let (e1, e2) = axes();
    let point = |a: f64, b: f64| {
        std::array::from_fn(|i| {
            (f64::from(O[i]) + a * f64::from(e1[i]) + b * f64::from(e2[i])) as f32
        })
    };
    let map = |v: [f64; 2]| {
        [
            L[0][0] * v[0] + L[0][1] * v[1],
            L[1][0] * v[0] + L[1][1] * v[1],
        ]
    };
    let uv = map([a, b]);
    let uv = [(UV0[0] + uv[0]) as f32, (UV0[1] + uv[1]) as f32];
    // (a, b) = L⁻¹ (uv - UV0) of the uv the fragment has.
    let det = L[0][0] * L[1][1] - L[0][1] * L[1][0];
    let (du, dv) = (f64::from(uv[0]) - UV0[0], f64::from(uv[1]) - UV0[1]);
    let place = [
        (L[1][1] * du - L[0][1] * dv) / det,
        (L[0][0] * dv - L[1][0] * du) / det,
    ];
    let n = [
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    ];
    let dp = footprint.map(|d| {
        let q = point(d[0], d[1]);
        let o = point(0.0, 0.0);
        std::array::from_fn(|i| q[i] - o[i])
    });
    let duv = footprint.map(|d| map(d).map(|x| x as f32));
    let f = Fragment {
        uv,
        dp,
        duv,
        ..Fragment::at(point(a, b), n)
    };
    (f, place)
}

/// The texture-coordinate noise on a flat mesh (uv_scale 2: noise pixels twice the texture's
/// units), one lobe and three: the plane's gradient through the chain rule G = Jp c,
/// (JpᵀJp) c = Juvᵀ uv_scale ∇_X n.
#[test]
fn the_texture_gradient_is_the_derivative_of_the_noise_on_a_flat_mesh() {
    let (e1, e2) = axes();
    let grid = Grid::build(&[], [0.0; 3], [1.0; 3], 1.0).unwrap();
    for lobes in [None, Some(THREE)] {
        for (params, unfiltered) in settings(lobes) {
            let noise = SurfaceNoise::new(&params, Falloff::Gaussian, DIRECTION)
                .with_method(Method::Uv)
                .with_uv_scale(2.0);
            // A footprint of about 1.5 texture units a pixel, 3 noise pixels.
            let footprint = [[1.3, 0.75], [-0.5, 0.87]];
            let at = |a: f64, b: f64| {
                let (f, place) = mesh_fragment(a, b, footprint);
                let g = gradient(&noise, &grid, &f, unfiltered);
                Eval {
                    value: f64::from(g.value.sum[0]),
                    along: [dot(g.gradient, e1), dot(g.gradient, e2)],
                    place,
                }
            };
            let name = format!(
                "uv {:?} {:?} {:?} {} lobe(s)",
                params.kernel,
                params.truncation,
                params.filtering,
                params.lobes.0.len().max(1)
            );
            // About 4 N h' / r of the points lie within h' of a kernel's rim, h' the step in
            // noise pixels, uv_scale |L| h ≈ 2h here: 0.24 at N = 64.
            check(&name, &params, compare_with_differences(&params, at), 0.3);
        }
    }
}

/// Where the point's screen derivatives say nothing of the surface (a point footprint, or
/// dp/dx ∥ dp/dy: a triangle seen edge-on) the chain rule has no solution: the gradient is 0,
/// and the value stays the value.
#[test]
fn a_degenerate_footprint_gives_the_texture_noise_no_gradient() {
    let grid = Grid::build(&[], [0.0; 3], [1.0; 3], 1.0).unwrap();
    let noise = SurfaceNoise::new(&Params::default(), Falloff::Gaussian, DIRECTION)
        .with_method(Method::Uv)
        .with_uv_scale(2.0);
    let (f, _) = mesh_fragment(3.0, -4.0, [[1.3, 0.75], [-0.5, 0.87]]);
    let regular = gradient(&noise, &grid, &f, false);
    let size = dot(regular.gradient, regular.gradient).sqrt();
    eprintln!("regular footprint: |G| = {size:.3e}");
    assert!(size > 0.0);
    for dp in [[[0.0; 3]; 2], [f.dp[0], f.dp[0].map(|x| 2.0 * x)]] {
        let g = gradient(&noise, &grid, &Fragment { dp, ..f }, false);
        assert_eq!(g.gradient, [0.0; 3], "{dp:?}");
        assert_eq!(g.value.sum, regular.value.sum);
    }
}

/// Footprints toward the horizon (up to infinite, as tests/it/gpu/surface_methods.rs's) fade the
/// filtered kernels; the gradient fades with them and stays finite, for both methods.
#[test]
fn footprints_to_the_horizon_leave_the_gradient_finite() {
    let params = Params {
        filtering: Filtering::Anisotropic,
        ..Params::default()
    };
    let samples = samples_for(&params);
    for method in [Method::Solid, Method::Uv] {
        let noise = SurfaceNoise::new(&params, Falloff::Gaussian, DIRECTION)
            .with_method(method)
            .with_uv_scale(2.0);
        let mut sizes = Vec::new();
        for scale in [1.0, 1e4, 1e12, 1e30, f32::INFINITY] {
            let f = Fragment {
                dp: [[scale, 0.0, 0.0], [0.0, 1.0, 0.0]],
                duv: [[scale, 0.0], [0.0, 1.0]],
                uv: [3.3, -1.6],
                ..Fragment::at([10.0, 3.0, Z], [0.0, 0.0, 1.0])
            };
            let g = gradient(&noise, &samples.grid, &f, false);
            assert!(
                g.gradient.iter().all(|x| x.is_finite()),
                "{method:?} {scale}: {g:?}"
            );
            sizes.push(dot(g.gradient, g.gradient).sqrt());
        }
        let shown: Vec<String> = sizes.iter().map(|s| format!("{s:.2e}")).collect();
        eprintln!(
            "{method:?}: |G| at footprints 1, 1e4, 1e12, 1e30, inf: {}",
            shown.join(", ")
        );
        assert!(sizes[0] > 0.0 && sizes[1..].iter().all(|&s| s < 1e-3 * sizes[0]));
    }
}
