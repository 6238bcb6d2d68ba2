//! The plane's bump on the GPU against its CPU twin (issue 20) on the software adapter: the
//! shading output (Lambert's term of the bumped normal) within 1e-4, and the gradient itself
//! within 1e-4 of its RMS, recovered from the shading under lights along ±x, ±y and z (Lambert's
//! term is max(0, N'·l̂), N' = (-s gx, s gy, 1) / L: the light along z gives 1/L, and the
//! difference of the two lights along x gives -s gx / L). Every kernel and truncation, filtered
//! (zoomed out) and not, one lobe and three, impulses made per pixel and per frame; the lit
//! colour against the CPU's.

use crate::common::gpu::gpu;
use gabor_lab::gpu::PlanePass;
use gabor_lab::gpu::context::GpuContext;
use gabor_lab::gpu::plane_pass::PlaneFrame;
use gabor_lab::noise::params::{Filtering, Output};
use gabor_lab::noise::plane_tiles::PlaneImpulses;
use gabor_lab::noise::{Colormap, Kernel, Params, Truncation, View};

const SIZE: u32 = 96;

/// The raw image on the GPU and on the CPU for `params` under `light`.
fn both(
    ctx: &GpuContext,
    pass: &PlanePass,
    params: &Params,
    view: View,
    impulses: PlaneImpulses,
    light: [f32; 3],
) -> (Vec<f32>, Vec<f32>) {
    let params = Params {
        light,
        ..params.clone()
    };
    let frame = PlaneFrame {
        impulses,
        ..PlaneFrame::new(&params, view, Colormap::Gray)
    };
    let gpu = ctx.render_plane(pass, &frame, SIZE, SIZE).unwrap();
    let cpu = frame.noise.render(SIZE, SIZE, &view, false);
    (gpu.raw, cpu)
}

/// Each pixel's gradient (gx, gy) from the shading under the five lights.
fn gradients(shading: &[Vec<f32>; 5], slope: f32) -> Vec<[f32; 2]> {
    let [z, px, nx, py, ny] = shading;
    (0..z.len())
        .map(|k| {
            let length = 1.0 / z[k];
            [
                -(px[k] - nx[k]) * length / slope,
                (py[k] - ny[k]) * length / slope,
            ]
        })
        .collect()
}

#[test]
fn the_bumps_shading_and_gradient_on_the_gpu_are_the_cpus() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    let lights = [
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
    ];
    let zoomed_out = View {
        origin: [-517.25, 3021.5],
        scale: 3.0,
    };
    let mut cases = Vec::new();
    for kernel in Kernel::ALL {
        for truncation in Truncation::ALL {
            for (filtering, view) in [
                (Filtering::None, View::default()),
                (Filtering::Anisotropic, zoomed_out),
            ] {
                cases.push((
                    kernel,
                    truncation,
                    filtering,
                    view,
                    "",
                    PlaneImpulses::PerPixel,
                ));
            }
        }
    }
    cases.push((
        Kernel::Anisotropic,
        Truncation::Smooth,
        Filtering::Anisotropic,
        View::default(),
        "",
        PlaneImpulses::PerFrame,
    ));
    cases.push((
        Kernel::Gabor,
        Truncation::Hard,
        Filtering::Anisotropic,
        zoomed_out,
        "",
        PlaneImpulses::PerFrame,
    ));
    cases.push((
        Kernel::Gabor,
        Truncation::Smooth,
        Filtering::Anisotropic,
        View::default(),
        "1:0.0625:0.785398:0.05;1:0.1:-0.5:0.08;0.5:0.03:2:0.04",
        PlaneImpulses::PerPixel,
    ));
    for (kernel, truncation, filtering, view, lobes, impulses) in cases {
        let mut params = Params {
            kernel,
            truncation,
            filtering,
            aspect: 2.5,
            seed: 5,
            bump: 2.0,
            output: Output::Shading,
            ..Params::default()
        };
        if !lobes.is_empty() {
            params.set("lobes", lobes).unwrap();
        }
        let mut shading: [Vec<f32>; 5] = Default::default();
        let mut cpu_shading: [Vec<f32>; 5] = Default::default();
        let mut straddling = std::collections::BTreeSet::new();
        for (k, light) in lights.iter().enumerate() {
            let (gpu, cpu) = both(ctx, &pass, &params, view, impulses, *light);
            // The hard cut steps at each impulse's circle r: a pixel within rounding of one
            // may see the step on the GPU and not on the CPU. Those are told apart and
            // counted; the smooth window has no step and keeps every pixel.
            for k in 0..gpu.len() {
                if truncation == Truncation::Hard && (gpu[k] - cpu[k]).abs() > 1e-4 {
                    straddling.insert(k);
                }
            }
            shading[k] = gpu;
            cpu_shading[k] = cpu;
        }
        let kept = |k: &usize| !straddling.contains(k);
        let worst_shading = (0..shading.len())
            .flat_map(|l| (0..shading[l].len()).filter(kept).map(move |k| (l, k)))
            .map(|(l, k)| (shading[l][k] - cpu_shading[l][k]).abs())
            .fold(0.0f32, f32::max);
        let slope = PlaneFrame::new(&params, view, Colormap::Gray)
            .noise
            .light
            .slope;
        let gpu = gradients(&shading, slope);
        let cpu = gradients(&cpu_shading, slope);
        let rms = (cpu.iter().map(|g| g[0] * g[0] + g[1] * g[1]).sum::<f32>()
            / (2 * cpu.len()) as f32)
            .sqrt();
        let worst = (0..gpu.len())
            .filter(kept)
            .map(|k| {
                (gpu[k][0] - cpu[k][0])
                    .abs()
                    .max((gpu[k][1] - cpu[k][1]).abs())
            })
            .fold(0.0, f32::max);
        let case = format!("{kernel:?} {truncation:?} {filtering:?} {impulses:?} lobes '{lobes}'");
        eprintln!(
            "{case}: shading worst {worst_shading:.1e}; gradient worst {:.1e} of its rms {rms:.2e}; \
             {} pixels on a hard cut's step",
            worst / rms,
            straddling.len()
        );
        assert!(
            straddling.len() <= gpu.len() / 1000,
            "{case}: {} pixels off",
            straddling.len()
        );
        assert!(worst_shading <= 1e-4, "{case}: shading {worst_shading}");
        assert!(
            rms > 0.0 && worst <= 1e-4 * rms,
            "{case}: {worst} > 1e-4 * {rms}"
        );
        // The shading is not flat: the bump shows.
        let z = &cpu_shading[0];
        let spread = z.iter().fold(0.0f32, |m, v| m.max(1.0 - v));
        assert!(spread > 0.01, "{case}: the bump is flat ({spread})");
    }
}

#[test]
fn the_lit_colour_is_the_cpus_and_bump_0_is_the_unlit_image() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    let params = Params {
        seed: 3,
        ..Params::default()
    };
    let colour = |params: &Params| {
        let frame = PlaneFrame::new(params, View::default(), Colormap::Viridis);
        let gpu = ctx.render_plane(&pass, &frame, SIZE, SIZE).unwrap();
        let (raw, lambert) = frame.noise.render_lit(SIZE, SIZE, &View::default(), false);
        let cpu: Vec<u8> = raw
            .iter()
            .enumerate()
            .flat_map(|(k, n)| {
                let l = lambert
                    .as_ref()
                    .map_or(frame.noise.light.light[2], |l| l[k]);
                let [r, g, b] = frame.noise.light.colour(
                    Colormap::Viridis,
                    params.output,
                    *n,
                    l,
                    frame.three_sigma,
                );
                [r, g, b, 255]
            })
            .collect();
        (gpu.rgba, cpu)
    };
    let (flat_gpu, flat_cpu) = colour(&params);
    // Bump 0: the colour map's colours as before there was a light.
    let frame = PlaneFrame::new(&params, View::default(), Colormap::Viridis);
    let unlit: Vec<u8> = frame
        .noise
        .render(SIZE, SIZE, &View::default(), false)
        .iter()
        .flat_map(|n| {
            let t =
                gabor_lab::noise::colormap::display_output(*n, Output::Noise, frame.three_sigma);
            let [r, g, b] = Colormap::Viridis.map(t);
            [r, g, b, 255]
        })
        .collect();
    let worst = |a: &[u8], b: &[u8]| a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
    assert!(
        worst(&flat_gpu, &unlit) <= 1,
        "bump 0: {} from the unlit colours",
        worst(&flat_gpu, &unlit)
    );
    assert!(
        worst(&flat_gpu, &flat_cpu) <= 1,
        "bump 0: {}",
        worst(&flat_gpu, &flat_cpu)
    );
    let bumped = Params {
        bump: 3.0,
        ..params.clone()
    };
    let (gpu, cpu) = colour(&bumped);
    let w = worst(&gpu, &cpu);
    let changed = gpu
        .iter()
        .zip(&flat_gpu)
        .filter(|(a, b)| a.abs_diff(**b) > 8)
        .count();
    eprintln!(
        "bump 3: worst colour difference {w}/255; {changed} of {} channels moved by more than 8 from bump 0",
        gpu.len()
    );
    assert!(w <= 1, "bump 3: {w}");
    assert!(
        changed > gpu.len() / 20,
        "the bump does not show: {changed}"
    );
}
