//! Bump mapping's gradient (issue 20): the noise's exact gradient, summed in the noise's own loop
//! from each kernel's analytic gradient, against central differences of the noise itself (every
//! kernel and truncation, filtered and not, one lobe and several); and the hard 5 % cut's step at
//! r, which shows in the gradient as a ring, against the smooth window, which has none.

use crate::common::differences::{Differences, steps_at_r};
use gabor_lab::noise::bump::plane_shading;
use gabor_lab::noise::kernel::{KernelShape, Sym2, support_radius};
use gabor_lab::noise::kernel_gradient::KernelGradient;
use gabor_lab::noise::params::Filtering;
use gabor_lab::noise::{Kernel, Params, PlaneNoise, Truncation, View, stats};

const THREE: &str = "1:0.0625:0.7853982:0.05:1;0.5:0.12:-0.9:0.05:2;0.25:0.03:2.2:0.08:0.5";

/// The noise's value and gradient at the plane point (x, y) as a view of scale `scale` (which
/// sets the footprint) shows it at its pixel (0, 0).
fn at(noise: &PlaneNoise, x: f64, y: f64, scale: f32) -> KernelGradient {
    let half = f64::from(scale) * 0.5;
    let view = View {
        origin: [x - half, y - half],
        scale,
    };
    let setup = noise.setup(&view, 1, false);
    let g = noise.pixel_gradient(&setup, 0, 0);
    assert_eq!(
        g.value,
        noise.pixel(&setup, 0, 0),
        "the gradient's loop is the value's"
    );
    g
}

/// Central differences of the noise against its analytic gradient at 300 points. The hard cut
/// steps at every impulse's r, and where a difference straddles such a step it is not a
/// derivative: for the hard cut a point is compared where the differences over h and h/4 agree
/// (to 5e-4 of the RMS: a step that errs by more lies within h, and their own disagreement,
/// from rounding the point to f32, stays under 3e-4), and otherwise counted as straddling. A
/// wrong gradient still fails: both differences agree with each other, not with it. The smooth
/// window has no step: every point is compared; except for the filtered cosine kernel, which
/// filtering widens past r (E = r² I + S / m₂) while the cells' loop still ends it at r, a small
/// step (0.25 % of K at r for S = 9 px²: a property of the noise, not of its gradient).
/// Returns (worst error / RMS over the compared points, the fraction that straddle a step).
fn compare_with_differences(params: &Params, scale: f32) -> (f64, f64) {
    let noise = PlaneNoise::new(params);
    let h = 1e-3 * f64::from(support_radius(params.a).min(1.0 / params.f0));
    let mut differences = Differences::default();
    for k in 0..300 {
        let (x, y) = (
            17.3 + 5.123 * f64::from(k),
            -40.0 + 3.71 * f64::from(k % 37),
        );
        let g = at(&noise, x, y, scale);
        let value = |dx: f64, dy: f64, part: usize| {
            f64::from(at(&noise, x + dx, y + dy, scale).value[part])
        };
        for (part, analytic) in [(0, g.re), (1, g.im)] {
            for (axis, (ex, ey)) in [(1.0, 0.0), (0.0, 1.0)].into_iter().enumerate() {
                let central = |h: f64| {
                    (value(ex * h, ey * h, part) - value(-ex * h, -ey * h, part)) / (2.0 * h)
                };
                let (wide, narrow) = (central(h), central(h / 4.0));
                differences.push(wide, (wide - narrow).abs(), f64::from(analytic[axis]));
            }
        }
    }
    differences.score(steps_at_r(params))
}

#[test]
fn the_noise_gradient_is_the_derivative_of_the_noise() {
    for lobes in [None, Some(THREE)] {
        for kernel in Kernel::ALL {
            for truncation in Truncation::ALL {
                for (filtering, scale) in [(Filtering::None, 1.0), (Filtering::Anisotropic, 3.0)] {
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
                    let (worst, straddling) = compare_with_differences(&params, scale);
                    let name = format!(
                        "{kernel:?} {truncation:?} {filtering:?} {} lobe(s)",
                        params.lobes.0.len().max(1)
                    );
                    eprintln!(
                        "{name}: worst {worst:.1e} of the rms, {:.1} % straddle a step",
                        100.0 * straddling
                    );
                    assert!(worst < 1e-3, "{name}: worst {worst:e} of the rms");
                    if truncation == Truncation::Hard {
                        // About λ · 2πr · 2h = 4Nh/r of the points lie within h of a circle
                        // (0.12 at the defaults, N = 64).
                        assert!(
                            straddling < 0.3,
                            "{name}: {straddling} of the points straddle"
                        );
                    }
                }
            }
        }
    }
}

/// The ring: just inside r the hard cut's kernel still has the Gaussian's slope (its value is
/// 5 % of the peak there), just outside it is 0, so the bump's normal jumps on a circle around
/// every impulse; the smooth window's value and slope both reach 0 at r.
#[test]
fn the_hard_cut_rings_in_the_bump_and_the_smooth_window_does_not() {
    for truncation in Truncation::ALL {
        let params = Params {
            kernel: Kernel::Gabor,
            truncation,
            filtering: Filtering::None,
            ..Params::default()
        };
        let shape = KernelShape::new(&params);
        let fk = shape.filter(Sym2::ZERO);
        let slope = |x: f32, y: f32| {
            let g = shape.kernel_gradient(&fk, x, y, x * x + y * y, 0.0);
            g.re[0].hypot(g.re[1])
        };
        let r = shape.radius;
        // The largest slope over the support, and the largest just inside r, over the circle.
        let peak = (0..2000)
            .map(|i| slope(r * i as f32 / 2000.0, 0.0).max(slope(0.0, r * i as f32 / 2000.0)))
            .fold(0.0, f32::max);
        let at_rim = (0..360)
            .map(|d| {
                let t = (d as f32).to_radians();
                let rho = r * (1.0 - 1e-4);
                slope(rho * t.cos(), rho * t.sin())
            })
            .fold(0.0, f32::max);
        let outside = slope(r * 1.0001, 0.0);
        // |g|, the envelope (the wave's phase aside).
        let size = |x: f32| {
            let v = shape.kernel_value(&fk, x, 0.0, x * x, 0.0);
            v[0].hypot(v[1])
        };
        let (rim_value, peak_value) = (size(r * (1.0 - 1e-4)), size(0.0));
        let jump = at_rim / peak;
        eprintln!(
            "{truncation:?}: at r the slope jumps by {jump:.4} of its peak (inside {at_rim:.3e}, outside {outside:e}, peak {peak:.3e}); the value by {:.4} of its peak",
            rim_value / peak_value
        );
        assert_eq!(outside, 0.0);
        // The hard cut's Gaussian at r is 5 % of its peak: its value and slope there are a
        // visible share of their peaks (0.05 and 0.074 at the defaults); the smooth window's
        // value and slope go to 0 at r.
        match truncation {
            Truncation::Hard => {
                assert!((rim_value / peak_value - 0.05).abs() < 1e-3, "{rim_value}");
                assert!(jump > 0.03, "the hard cut's jump: {jump}");
            }
            Truncation::Smooth => {
                assert!(rim_value / peak_value < 1e-6, "{rim_value}");
                assert!(jump < 1e-3, "the smooth window's jump: {jump}");
            }
        }
    }
}

/// The shading of a `size`² view of `noise` at `scale` noise pixels per screen pixel, bump 1.
fn shading_image(noise: &PlaneNoise, params: &Params, scale: f32, size: u32) -> Vec<f32> {
    let view = View {
        origin: [100.0, -50.0],
        scale,
    };
    let setup = noise.setup(&view, size, false);
    let slope = 1.0 / stats::variance_formula(params).sqrt() as f32;
    let mut image = Vec::new();
    for j in 0..size {
        for i in 0..size {
            let g = noise.pixel_gradient(&setup, i, j);
            image.push(plane_shading(g.re, slope, LIGHT));
        }
    }
    image
}

const LIGHT: [f32; 3] = [0.3, 0.5, 0.81];

fn mean_and_spread(values: &[f32]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
    let var = values
        .iter()
        .map(|&v| (f64::from(v) - mean).powi(2))
        .sum::<f64>()
        / n;
    (mean, var.sqrt())
}

fn rms_between(a: &[f32], b: &[f32]) -> f64 {
    let sum: f64 = a.iter().zip(b).map(|(x, y)| f64::from(x - y).powi(2)).sum();
    (sum / a.len() as f64).sqrt()
}

/// Zoomed out to 1/16 (a screen pixel covers 16 × 16 noise pixels, a wavelength of the default
/// F0), the shading of the filtered gradient, and of the point-sampled (unfiltered) one, against
/// the shading supersampled 8 × 8 per pixel. Shading a filtered gradient is not filtering the
/// shading: the filtered bump is flat there, while the supersampled shading's mean is darker
/// than flat (Lambert's term of tilted normals averages below the untilted one). The figures are
/// printed; what is asserted is what the filtering is for: the filtered bump does not alias (its
/// pixels barely vary), the point-sampled one does.
#[test]
fn zoomed_out_the_filtered_bump_flattens_instead_of_aliasing() {
    let (scale, size, sub) = (16.0, 32, 8);
    let filtered = Params {
        filtering: Filtering::Anisotropic,
        ..Params::default()
    };
    let point = Params {
        filtering: Filtering::None,
        ..Params::default()
    };
    let filtered_image = shading_image(&PlaneNoise::new(&filtered), &filtered, scale, size);
    let point_image = shading_image(&PlaneNoise::new(&point), &point, scale, size);
    let fine = shading_image(
        &PlaneNoise::new(&point),
        &point,
        scale / sub as f32,
        size * sub,
    );
    let supersampled: Vec<f32> = (0..size * size)
        .map(|k| {
            let (i, j) = (k % size, k / size);
            let mut sum = 0.0;
            for dj in 0..sub {
                for di in 0..sub {
                    sum += fine[((j * sub + dj) * size * sub + i * sub + di) as usize];
                }
            }
            sum / (sub * sub) as f32
        })
        .collect();
    let flat = plane_shading([0.0, 0.0], 1.0, LIGHT);
    let (f_mean, f_spread) = mean_and_spread(&filtered_image);
    let (p_mean, p_spread) = mean_and_spread(&point_image);
    let (s_mean, s_spread) = mean_and_spread(&supersampled);
    let (f_rms, p_rms) = (
        rms_between(&filtered_image, &supersampled),
        rms_between(&point_image, &supersampled),
    );
    eprintln!(
        "zoom 1/16, bump 1: against the 8 x 8 supersampled shading (mean {s_mean:.4}, spread {s_spread:.4}; flat {flat:.4}):\n  filtered bump: rms {f_rms:.4} (mean {f_mean:.4}, spread {f_spread:.4})\n  point-sampled bump: rms {p_rms:.4} (mean {p_mean:.4}, spread {p_spread:.4})"
    );
    assert!(
        p_spread > 0.05,
        "the point-sampled bump should alias: spread {p_spread}"
    );
    assert!(
        f_spread < 0.2 * p_spread,
        "the filtered bump should flatten: spread {f_spread} against {p_spread}"
    );
    assert!(
        (f_mean - f64::from(flat)).abs() < 0.05,
        "the filtered bump at 1/16 is nearly flat: mean {f_mean} against {flat}"
    );
}
