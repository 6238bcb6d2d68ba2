//! Filtering by the pixel footprint (the paper's section 3.3, filtering-facts.md) held to an
//! independent reference: the unfiltered noise supersampled 8 × 8 per screen pixel and convolved
//! with the same Gaussian footprint (σ = `filter_width` screen pixels), read at the pixel centres.
//! One filtered evaluation per pixel must sit within a few hundredths of σ of it, while point
//! sampling is far off (so the comparison cannot pass vacuously).

use gabor_lab::noise::params::Filtering;
use gabor_lab::noise::surface::{
    Falloff, SurfaceNoise, SurfaceSamples, ray_footprint, sampler_params_in_box, surface_variance,
};
use gabor_lab::noise::{Kernel, Params, PlaneNoise, Truncation, View, stats};
use gabor_lab::sampling::poisson::sample;

const SUPERSAMPLING: usize = 8;

/// Normalized Gaussian weights (σ in subpixels) over the subpixels within 3σ of each screen pixel
/// centre, as (first subpixel, weights); the centre of pixel i is at subpixel 8i + 3.5.
fn footprint_weights(sigma: f64) -> (isize, Vec<f64>) {
    let half = (3.0 * sigma).ceil() as isize;
    let centre = (SUPERSAMPLING as f64 - 1.0) / 2.0;
    let first = centre.floor() as isize - half;
    let weights: Vec<f64> = (0..(2 * half + 2))
        .map(|k| {
            let d = (first + k) as f64 - centre;
            (-0.5 * (d / sigma).powi(2)).exp()
        })
        .collect();
    let total: f64 = weights.iter().sum();
    (first, weights.iter().map(|w| w / total).collect())
}

/// A fine image (8w × 8h) blurred by the footprint and read at the w × h pixel centres; `None`
/// where the footprint leaves the fine image (the 2-pixel border).
fn blur_to_pixels(fine: &[f32], w: usize, h: usize, sigma_px: f64) -> Vec<Option<f64>> {
    let (fw, fh) = (w * SUPERSAMPLING, h * SUPERSAMPLING);
    let (first, weights) = footprint_weights(sigma_px * SUPERSAMPLING as f64);
    let mut out = vec![None; w * h];
    for j in 0..h {
        for i in 0..w {
            let (x0, y0) = (
                (i * SUPERSAMPLING) as isize + first,
                (j * SUPERSAMPLING) as isize + first,
            );
            let n = weights.len() as isize;
            if x0 < 0 || y0 < 0 || x0 + n > fw as isize || y0 + n > fh as isize {
                continue;
            }
            let mut sum = 0.0;
            for (b, wy) in weights.iter().enumerate() {
                let row = (y0 as usize + b) * fw;
                for (a, wx) in weights.iter().enumerate() {
                    sum += wx * wy * f64::from(fine[row + x0 as usize + a]);
                }
            }
            out[j * w + i] = Some(sum);
        }
    }
    out
}

/// RMS of `values - reference` over the pixels that have a reference, in units of σ.
fn rms(values: &[f32], reference: &[Option<f64>], sigma: f64) -> f64 {
    let (mut sum, mut count) = (0.0, 0usize);
    for (v, r) in values.iter().zip(reference) {
        if let Some(r) = r {
            sum += (f64::from(*v) - r).powi(2);
            count += 1;
        }
    }
    assert!(count > 0);
    (sum / count as f64).sqrt() / sigma
}

fn with_filtering(params: &Params, filtering: Filtering) -> Params {
    Params {
        filtering,
        ..params.clone()
    }
}

#[test]
fn plane_filtered_at_one_sample_matches_the_supersampled_image() {
    let settings = [
        ("reference demo", Params::default()),
        (
            "anisotropic kernel, aspect 3",
            Params {
                kernel: Kernel::Anisotropic,
                aspect: 3.0,
                omega0: 0.4,
                f0: 0.08,
                seed: 3,
                ..Params::default()
            },
        ),
        (
            "isotropic kernel, smooth truncation, a = 0.03, F0 = 0.08",
            Params {
                kernel: Kernel::Isotropic,
                truncation: Truncation::Smooth,
                a: 0.03,
                f0: 0.08,
                seed: 8,
                ..Params::default()
            },
        ),
    ];
    let (w, h) = (64usize, 64usize);
    for (name, params) in settings {
        let sigma = stats::variance_truncated(&params).sqrt();
        for zoom_out in [4.0f32, 8.0, 16.0] {
            let view = View {
                origin: [37.5, -12.25],
                scale: zoom_out,
            };
            let fine_view = View {
                scale: zoom_out / SUPERSAMPLING as f32,
                ..view
            };
            let point = PlaneNoise::new(&with_filtering(&params, Filtering::None));
            let fine = point.render(
                (w * SUPERSAMPLING) as u32,
                (h * SUPERSAMPLING) as u32,
                &fine_view,
                false,
            );
            let reference = blur_to_pixels(&fine, w, h, f64::from(params.filter_width));
            let sampled = point.render(w as u32, h as u32, &view, false);
            let filtered = PlaneNoise::new(&with_filtering(&params, Filtering::Anisotropic))
                .render(w as u32, h as u32, &view, false);
            let (e_point, e_filtered) = (
                rms(&sampled, &reference, sigma),
                rms(&filtered, &reference, sigma),
            );
            eprintln!(
                "{name}, zoom 1/{zoom_out}: RMS to the 8×8 supersampled image: point sampling {e_point:.3}σ, filtered {e_filtered:.3}σ"
            );
            assert!(e_filtered <= 0.05, "{name} 1/{zoom_out}: {e_filtered}σ");
            assert!(e_point >= 0.2, "{name} 1/{zoom_out}: point {e_point}σ");
        }
    }
}

/// A pinhole camera looking at the origin of the plane z = 0 from `tilt` radians off its normal.
struct Camera {
    eye: [f32; 3],
    forward: [f32; 3],
    right: [f32; 3],
    up: [f32; 3],
    /// tan(half the vertical field of view).
    tan_half: f32,
    width: usize,
    height: usize,
}

impl Camera {
    fn new(tilt: f32, distance: f32, fov_deg: f32, width: usize, height: usize) -> Self {
        let eye = [0.0, -distance * tilt.sin(), distance * tilt.cos()];
        let forward = [0.0, tilt.sin(), -tilt.cos()];
        Self {
            eye,
            forward,
            right: [1.0, 0.0, 0.0],
            up: [0.0, tilt.cos(), tilt.sin()],
            tan_half: (fov_deg.to_radians() / 2.0).tan(),
            width,
            height,
        }
    }

    /// The (unnormalized) ray through screen point (x, y) in pixels, and its derivatives per
    /// pixel in x and y.
    fn ray(&self, x: f32, y: f32) -> ([f32; 3], [[f32; 3]; 2]) {
        let aspect = self.width as f32 / self.height as f32;
        let u = (2.0 * x / self.width as f32 - 1.0) * self.tan_half * aspect;
        let v = (1.0 - 2.0 * y / self.height as f32) * self.tan_half;
        let d = [0, 1, 2].map(|i| self.forward[i] + u * self.right[i] + v * self.up[i]);
        let du = 2.0 * self.tan_half * aspect / self.width as f32;
        let dv = -2.0 * self.tan_half / self.height as f32;
        (d, [self.right.map(|c| c * du), self.up.map(|c| c * dv)])
    }

    /// Where the ray through (x, y) meets z = 0.
    fn hit(&self, x: f32, y: f32) -> [f32; 3] {
        let (d, _) = self.ray(x, y);
        let t = -self.eye[2] / d[2];
        [0, 1, 2].map(|i| self.eye[i] + t * d[i])
    }
}

#[test]
fn surface_at_a_grazing_angle_filtered_matches_the_supersampled_image() {
    let params = Params {
        seed: 6,
        ..Params::default()
    };
    let (w, h) = (48usize, 40usize);
    let camera = Camera::new(75f32.to_radians(), 300.0, 16.0, w, h);
    // The samples in a slab around z = 0 that covers every point the view sees.
    let r = f64::from(gabor_lab::noise::kernel::support_radius(params.a));
    let corners = [
        (0.0, 0.0),
        (w as f32, 0.0),
        (0.0, h as f32),
        (w as f32, h as f32),
    ]
    .map(|(x, y)| camera.hit(x, y));
    let lo = [0, 1].map(|i| {
        corners
            .iter()
            .map(|c| f64::from(c[i]))
            .fold(f64::MAX, f64::min)
    });
    let hi = [0, 1].map(|i| {
        corners
            .iter()
            .map(|c| f64::from(c[i]))
            .fold(f64::MIN, f64::max)
    });
    let falloff = Falloff::Gaussian;
    let sampler = sampler_params_in_box(
        &params,
        falloff,
        [lo[0] - 2.0 * r, lo[1] - 2.0 * r, -1.2 * r],
        [hi[0] + 2.0 * r, hi[1] + 2.0 * r, 1.2 * r],
    );
    let points = sample(sampler.clone()).unwrap();
    let scene = SurfaceSamples::new(&sampler, &points, params.seed, r as f32).unwrap();
    let sigma = surface_variance(&params, falloff, scene.density).sqrt();
    let n = [0.0f32, 0.0, 1.0];

    // Each (sub)pixel: the ray's hit, and its footprint by ray differentials.
    let render = |filtering: Filtering, factor: usize| -> Vec<f32> {
        let noise = SurfaceNoise::new(
            &with_filtering(&params, filtering),
            falloff,
            [0.0, 1.0, 0.0],
        );
        let (fw, fh) = (w * factor, h * factor);
        let mut values = vec![0.0f32; fw * fh];
        let rows = fh.div_ceil(2);
        std::thread::scope(|s| {
            for (c, chunk) in values.chunks_mut(rows * fw).enumerate() {
                let noise = &noise;
                let scene = &scene;
                let camera = &camera;
                s.spawn(move || {
                    for (k, v) in chunk.iter_mut().enumerate() {
                        let (i, j) = (k % fw, c * rows + k / fw);
                        let x = (i as f32 + 0.5) / factor as f32;
                        let y = (j as f32 + 0.5) / factor as f32;
                        let p = camera.hit(x, y);
                        let (d, dd) = camera.ray(x, y);
                        let dp = ray_footprint(camera.eye, d, dd, p, n);
                        *v = noise.surface_noise(&scene.grid, p, n, dp, false).sum[0];
                    }
                });
            }
        });
        values
    };
    let fine = render(Filtering::None, SUPERSAMPLING);
    let reference = blur_to_pixels(&fine, w, h, f64::from(params.filter_width));
    let e_point = rms(&render(Filtering::None, 1), &reference, sigma);
    let e_isotropic = rms(&render(Filtering::Isotropic, 1), &reference, sigma);
    let e_anisotropic = rms(&render(Filtering::Anisotropic, 1), &reference, sigma);
    eprintln!(
        "square seen 67-83° from its normal: RMS to the 8×8 supersampled image: point sampling {e_point:.3}σ, isotropic filtering {e_isotropic:.3}σ, anisotropic {e_anisotropic:.3}σ"
    );
    assert!(e_anisotropic <= 0.10, "{e_anisotropic}σ");
    assert!(
        e_isotropic > e_anisotropic,
        "{e_isotropic} vs {e_anisotropic}"
    );
    assert!(e_point >= 0.2, "point sampling {e_point}σ");
}

#[test]
fn filtered_variance_matches_its_closed_form() {
    // At zoom 1/4 the filtered noise keeps σ'/σ of its deviation; measured on four images.
    let params = Params {
        truncation: Truncation::Hard,
        ..Params::default()
    };
    let view = |seed: u32| View {
        origin: [f64::from(seed) * 1e4, 0.0],
        scale: 4.0,
    };
    let noise = PlaneNoise::new(&params);
    let mut measured = 0.0;
    for seed in 0..4 {
        let values = noise.render(256, 256, &view(seed), false);
        measured += gabor_lab::noise::spectrum::mean_and_variance(&values).1 / 4.0;
    }
    let closed = stats::filtered_sigma(&params, noise.footprint(&view(0)));
    // The closed form is for the untruncated kernel; the 5 % cut removes 0.25 % of its energy.
    let ratio = measured.sqrt() / closed;
    eprintln!(
        "zoom 1/4: σ measured {:.4}, closed form {closed:.4} (unfiltered {:.4}), ratio {ratio:.3}",
        measured.sqrt(),
        stats::variance_formula(&params).sqrt()
    );
    assert!((ratio - 1.0).abs() < 0.05, "{ratio}");
}
