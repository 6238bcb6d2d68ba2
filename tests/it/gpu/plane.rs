//! The GPU noise against the CPU reference on the software adapter (lavapipe in CI): every
//! kernel, truncation and filtering, max |difference| <= 1e-4 * 3σ, and no wgpu error; a view
//! panned to 10⁶ against an f64 evaluation; the outputs against the complex sum.

use crate::common::cli::max_abs_diff;
use crate::common::gpu::gpu;
use gabor_lab::gpu::PlanePass;
use gabor_lab::gpu::plane_pass::PlaneFrame;
use gabor_lab::noise::kernel::support_radius;
use gabor_lab::noise::params::{Filtering, Output};
use gabor_lab::noise::prng::{Lcg, cell_seed};
use gabor_lab::noise::{Colormap, Kernel, Params, Truncation, View};

#[test]
fn gpu_matches_cpu_for_every_kernel_and_truncation() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    for kernel in Kernel::ALL {
        for truncation in Truncation::ALL {
            let params = Params {
                kernel,
                truncation,
                seed: 11,
                ..Params::default()
            };
            let frame = PlaneFrame::new(&params, View::default(), Colormap::Gray);
            let gpu = ctx.render_plane(&pass, &frame, 256, 256).unwrap();
            let cpu = frame.noise.render(256, 256, &View::default(), false);
            let max_diff = gpu
                .raw
                .iter()
                .zip(&cpu)
                .map(|(g, c)| (g - c).abs())
                .fold(0.0f32, f32::max);
            let tolerance = 1e-4 * frame.three_sigma;
            eprintln!(
                "{kernel:?} {truncation:?}: max |gpu - cpu| = {max_diff:e} (tolerance {tolerance:e})"
            );
            assert!(
                max_diff <= tolerance,
                "{kernel:?} {truncation:?}: {max_diff} > {tolerance}"
            );
            assert!(
                cpu.iter().any(|v| v.abs() > 0.1 * frame.three_sigma),
                "the image is not flat"
            );
        }
    }
}

#[test]
fn gpu_matches_cpu_in_a_zoomed_and_panned_view() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    let params = Params {
        kernel: Kernel::Isotropic,
        a: 0.03,
        f0: 0.1,
        ..Params::default()
    };
    let view = View {
        origin: [-3000.25, 1234.5],
        scale: 0.25,
    };
    let frame = PlaneFrame::new(&params, view, Colormap::Viridis);
    let gpu = ctx.render_plane(&pass, &frame, 128, 96).unwrap();
    let cpu = frame.noise.render(128, 96, &view, false);
    let max_diff = gpu
        .raw
        .iter()
        .zip(&cpu)
        .map(|(g, c)| (g - c).abs())
        .fold(0.0f32, f32::max);
    assert!(max_diff <= 1e-3 * frame.three_sigma, "{max_diff}");
}

#[test]
fn colour_target_is_the_display_mapping() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    for colormap in Colormap::ALL {
        let frame = PlaneFrame::new(&Params::default(), View::default(), colormap);
        let image = ctx.render_plane(&pass, &frame, 64, 64).unwrap();
        for (k, &n) in image.raw.iter().enumerate() {
            let expected = colormap.map(gabor_lab::noise::colormap::display_value(
                n,
                frame.three_sigma,
            ));
            for (got, want) in image.rgba[4 * k..4 * k + 3].iter().zip(expected) {
                assert!(
                    (i32::from(*got) - i32::from(want)).abs() <= 2,
                    "{colormap:?} pixel {k}: {got} vs {want}"
                );
            }
            assert_eq!(image.rgba[4 * k + 3], 255);
        }
    }
}

#[test]
fn filtered_and_anisotropic_kernels_match_the_cpu_zoomed_out() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    let view = View {
        origin: [123.25, -40.5],
        scale: 8.0,
    };
    for kernel in Kernel::ALL {
        for filtering in Filtering::ALL {
            for truncation in Truncation::ALL {
                let params = Params {
                    kernel,
                    filtering,
                    truncation,
                    aspect: 4.0,
                    omega0: 0.7,
                    seed: 5,
                    ..Params::default()
                };
                let frame = PlaneFrame::new(&params, view, Colormap::Gray);
                let gpu = ctx.render_plane(&pass, &frame, 96, 64).unwrap();
                let cpu = frame.noise.render(96, 64, &view, false);
                let max_diff = max_abs_diff(&gpu.raw, &cpu);
                let tolerance = 1e-4 * frame.three_sigma;
                eprintln!(
                    "zoom 1/8, {kernel:?} {filtering:?} {truncation:?}: max |gpu - cpu| = {max_diff:e} (tolerance {tolerance:e})"
                );
                assert!(
                    max_diff <= tolerance,
                    "{kernel:?} {filtering:?} {truncation:?}: {max_diff}"
                );
                assert!(cpu.iter().any(|v| v.abs() > 1e-3 * frame.three_sigma));
            }
        }
    }
}

#[test]
fn compare_shows_the_left_half_unfiltered() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    let view = View {
        origin: [0.0, 0.0],
        scale: 4.0,
    };
    let frame = PlaneFrame {
        compare: true,
        ..PlaneFrame::new(&Params::default(), view, Colormap::Gray)
    };
    let gpu = ctx.render_plane(&pass, &frame, 64, 32).unwrap();
    let split = frame.noise.render(64, 32, &view, true);
    let filtered = frame.noise.render(64, 32, &view, false);
    let unfiltered = gabor_lab::noise::PlaneNoise::new(&Params {
        filtering: Filtering::None,
        ..Params::default()
    })
    .render(64, 32, &view, false);
    assert!(max_abs_diff(&gpu.raw, &split) <= 1e-4 * frame.three_sigma);
    for j in 0..32 {
        for i in 0..64 {
            let k = j * 64 + i;
            let want = if i < 32 { unfiltered[k] } else { filtered[k] };
            assert_eq!(split[k], want, "pixel ({i}, {j})");
        }
    }
    // At zoom 1/4 filtering changes the image: the halves really differ.
    assert!(max_abs_diff(&unfiltered[..32], &filtered[..32]) > 0.1 * frame.three_sigma);
}

/// Eq. 4 for the unfiltered Gabor kernel with the hard cut, all in f64 from the same impulses.
fn noise_f64(params: &Params, x: f64, y: f64) -> f64 {
    let r = f64::from(support_radius(params.a));
    let exp_neg_mean = (-f64::from(params.impulses) / std::f64::consts::PI).exp() as f32;
    let (ix, iy) = ((x / r).floor() as i32, (y / r).floor() as i32);
    let (c, s) = (
        f64::from(params.omega0).cos(),
        f64::from(params.omega0).sin(),
    );
    let pi = std::f64::consts::PI;
    let (a, f0) = (f64::from(params.a), f64::from(params.f0));
    let mut sum = 0.0;
    for dj in -1..=1 {
        for di in -1..=1 {
            let mut rng = Lcg::new(cell_seed(ix + di, iy + dj, params.seed));
            for _ in 0..rng.next_poisson(exp_neg_mean) {
                let ux = f64::from(rng.next_uniform());
                let uy = f64::from(rng.next_uniform());
                let w = f64::from(rng.next_range(-1.0, 1.0));
                let _orientation = rng.next_uniform();
                let dx = x - (f64::from(ix + di) + ux) * r;
                let dy = y - (f64::from(iy + dj) + uy) * r;
                let d2 = dx * dx + dy * dy;
                if d2 < r * r {
                    sum += w
                        * f64::from(params.magnitude)
                        * (-pi * a * a * d2).exp()
                        * (2.0 * pi * f0 * (dx * c + dy * s)).cos();
                }
            }
        }
    }
    sum
}

#[test]
fn a_view_panned_to_a_million_is_as_exact_as_one_at_zero() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    let params = Params {
        filtering: Filtering::None,
        seed: 2,
        ..Params::default()
    };
    for origin in [[0.0, 0.0], [1e6 + 0.375, -1e6 + 0.125]] {
        let view = View {
            origin,
            scale: 0.75,
        };
        let frame = PlaneFrame::new(&params, view, Colormap::Gray);
        let gpu = ctx.render_plane(&pass, &frame, 64, 48).unwrap();
        let mut max_diff = 0.0f64;
        for j in 0..48 {
            for i in 0..64 {
                let x = origin[0] + (i as f64 + 0.5) * 0.75;
                let y = origin[1] + (j as f64 + 0.5) * 0.75;
                let diff = (f64::from(gpu.raw[j * 64 + i]) - noise_f64(&params, x, y)).abs();
                max_diff = max_diff.max(diff);
            }
        }
        let tolerance = 1e-4 * f64::from(frame.three_sigma);
        eprintln!("pan {origin:?}: max |gpu - f64| = {max_diff:e} (tolerance {tolerance:e})");
        assert!(max_diff <= tolerance, "pan {origin:?}: {max_diff}");
        assert!(gpu.raw.iter().any(|v| v.abs() > 0.3 * frame.three_sigma));
    }
}

#[test]
fn phase_and_intensity_are_those_of_the_complex_sum() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    let view = View {
        origin: [10.0, 20.0],
        scale: 2.0,
    };
    for kernel in [Kernel::Gabor, Kernel::Isotropic, Kernel::Anisotropic] {
        let params = |output| Params {
            kernel,
            output,
            aspect: 2.5,
            ..Params::default()
        };
        let render = |output| {
            let frame = PlaneFrame::new(&params(output), view, Colormap::Gray);
            (ctx.render_plane(&pass, &frame, 48, 48).unwrap().raw, frame)
        };
        let (real, frame) = render(Output::Noise);
        let (phase, _) = render(Output::Phase);
        let (intensity, _) = render(Output::Intensity);
        let (phasor, _) = render(Output::Phasor);
        let setup = frame.noise.setup(&view, 48, false);
        let complex = frame.noise.render_complex(48, 48, &setup);
        let tolerance = 1e-4 * frame.three_sigma;
        for k in 0..48 * 48 {
            let (m, a) = (intensity[k], phase[k]);
            assert!(
                (m * a.cos() - real[k]).abs() <= tolerance,
                "{kernel:?} {k}: re"
            );
            assert!(
                (m * a.sin() - complex[k][1]).abs() <= tolerance,
                "{kernel:?} {k}: im"
            );
            assert!((complex[k][0] - real[k]).abs() <= tolerance);
            let expected = setup.filtered.contrast * a.sin();
            assert!(
                (phasor[k] - expected).abs() <= 1e-4,
                "{kernel:?} {k}: phasor"
            );
        }
        assert!(intensity.iter().any(|m| *m > 0.5 * frame.three_sigma / 3.0));
    }
}

#[test]
fn a_render_split_into_bands_is_the_whole_image() {
    // 1600 × 1400 is three submissions of at most MAX_BAND_PIXELS: the image must be the CPU's
    // everywhere, across the bands' seams included.
    use gabor_lab::gpu::target::{MAX_BAND_PIXELS, bands};
    let (w, h) = (1600u32, 1400u32);
    assert_eq!(bands(w, h).count(), 3);
    assert!(u64::from(w) * u64::from(h) > 2 * u64::from(MAX_BAND_PIXELS));
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    let params = Params {
        seed: 3,
        ..Params::default()
    };
    let frame = PlaneFrame::new(&params, View::default(), Colormap::Gray);
    let gpu = ctx.render_plane(&pass, &frame, w, h).unwrap();
    let cpu = frame.noise.render(w, h, &View::default(), false);
    let max = max_abs_diff(&gpu.raw, &cpu);
    eprintln!(
        "{w}x{h} in {} bands: max |gpu - cpu| = {max:e}",
        bands(w, h).count()
    );
    assert!(max <= 1e-4 * frame.three_sigma, "{max}");
}
