//! The GPU noise against the CPU reference on the software adapter (lavapipe in CI): every
//! kernel and truncation, max |difference| <= 1e-4 * 3σ over a 256² image, and no wgpu error.

use gabor_lab::gpu::PlanePass;
use gabor_lab::gpu::context::GpuContext;
use gabor_lab::gpu::plane_pass::PlaneFrame;
use gabor_lab::noise::{Colormap, Kernel, Params, Truncation, View};

fn context() -> GpuContext {
    let ctx = GpuContext::new_headless()
        .expect("a GPU adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    eprintln!("adapter: {}", ctx.describe());
    ctx
}

#[test]
fn gpu_matches_cpu_for_every_kernel_and_truncation() {
    let ctx = context();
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
            let cpu = frame.noise.render(256, 256, &View::default());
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
    let ctx = context();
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
    let cpu = frame.noise.render(128, 96, &view);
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
    let ctx = context();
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
