//! Several lobes (issue 19, part 1): a table of one lobe is today's noise bit for bit; the
//! variance of a mixture is the weighted sum of the lobes' at one shared density (measured by
//! Monte Carlo over rendered images, not by the code's own formula); the spectrum is the weighted
//! sum of the lobes' spectra; the GPU is the CPU's twin; the table goes through every door.

use crate::common::cli::{gabor_lab, max_abs_diff, read_f32, succeeds};
use crate::common::gpu::gpu;
use crate::common::temp_dir;
use gabor_lab::app::state::AppState;
use gabor_lab::gpu::PlanePass;
use gabor_lab::gpu::plane_pass::PlaneFrame;
use gabor_lab::noise::kernel::Sym2;
use gabor_lab::noise::params::Filtering;
use gabor_lab::noise::spectrum::{Periodogram, mean_and_variance};
use gabor_lab::noise::{Colormap, Kernel, Params, PlaneNoise, Truncation, View, stats};

/// `params` with the lobe table `table` (its first lobe becomes the sliders').
fn with_lobes(params: &Params, table: &str) -> Params {
    let mut p = params.clone();
    p.set("lobes", table).unwrap();
    p
}

const THREE: &str = "1:0.0625:0.7853982:0.05:1;0.5:0.12:-0.9:0.05:2;0.25:0.03:2.2:0.08:0.5";

#[test]
fn a_table_of_one_lobe_is_todays_noise_bit_for_bit() {
    for kernel in Kernel::ALL {
        let sliders = Params {
            kernel,
            a: 0.04,
            f0: 0.09,
            omega0: 1.1,
            aspect: 3.0,
            seed: 5,
            ..Params::default()
        };
        let table = with_lobes(&sliders, "0.3:0.09:1.1:0.04:3");
        assert_eq!(table.lobes.len(), 1);
        let view = View {
            origin: [-40.0, 17.5],
            scale: 2.0,
        };
        let a = PlaneNoise::new(&sliders).render(96, 64, &view, true);
        let b = PlaneNoise::new(&table).render(96, 64, &view, true);
        assert!(a == b, "{kernel:?}: a one-lobe table changed the noise");
        assert_eq!(
            stats::variance_truncated(&sliders),
            stats::variance_truncated(&table)
        );
    }
}

#[test]
fn the_variance_of_several_lobes_is_their_weighted_sum_at_one_density() {
    // Lobes of very different widths: the narrow-band lobe (a = 0.02) sets the cell, and the
    // shared density makes each lobe's σ² differ from its one-lobe σ² (which does not depend on a).
    for (kernel, table) in [
        (
            Kernel::Gabor,
            "1:0.0625:0.7853982:0.02:1;2:0.15:-0.9:0.06:1;1:0.02:2:0.1:1",
        ),
        (Kernel::Anisotropic, THREE),
    ] {
        let params = with_lobes(
            &Params {
                kernel,
                filtering: Filtering::None,
                ..Params::default()
            },
            table,
        );
        let formula = stats::variance_formula(&params);
        let truncated = stats::variance_truncated(&params);
        let one_lobe_average: f64 = {
            let weights: Vec<f64> = params.lobes.0.iter().map(|l| f64::from(l.weight)).collect();
            let total: f64 = weights.iter().sum();
            params
                .lobes
                .0
                .iter()
                .zip(&weights)
                .map(|(l, w)| {
                    let one = Params {
                        f0: l.f0,
                        omega0: l.omega0,
                        a: l.a,
                        aspect: l.aspect,
                        lobes: Default::default(),
                        ..params.clone()
                    };
                    w / total * stats::variance_truncated(&one)
                })
                .sum()
        };
        let mut measured = Vec::new();
        for seed in 1..=4 {
            let p = Params {
                seed,
                ..params.clone()
            };
            // Pixels 3 apart: a wide area for the number of evaluations.
            let view = View {
                origin: [0.0, 0.0],
                scale: 3.0,
            };
            let values = PlaneNoise::new(&p).render(512, 512, &view, false);
            let (mean, variance) = mean_and_variance(&values);
            assert!(mean.abs() < 0.1, "mean {mean}");
            measured.push(variance);
        }
        let average = measured.iter().sum::<f64>() / measured.len() as f64;
        eprintln!(
            "{kernel:?}: measured σ² {average:.4} (4 seeds {measured:.4?}), formula {formula:.4}, \
             truncated {truncated:.4}; the one-lobe σ²s averaged by weight would be \
             {one_lobe_average:.4}"
        );
        assert!(
            (average / truncated - 1.0).abs() < 0.05,
            "{kernel:?}: {average} vs {truncated}"
        );
        // The test can tell a wrong density: with these widths the naive average is far off.
        if kernel == Kernel::Gabor {
            assert!((one_lobe_average / truncated - 1.0).abs() > 0.1);
        }
    }
}

/// The averaged periodogram of the four 512² tiles of a 1024² point-sampled image.
fn averaged_periodogram(params: &Params) -> Periodogram {
    let values = PlaneNoise::new(params).render(1024, 1024, &View::default(), false);
    let mut sum: Option<Periodogram> = None;
    for (tx, ty) in [(0, 0), (512, 0), (0, 512), (512, 512)] {
        let tile: Vec<f32> = (0..512 * 512)
            .map(|k| values[(ty + k / 512) * 1024 + tx + k % 512])
            .collect();
        let p = Periodogram::of_image(&tile, 512, 512).unwrap();
        match &mut sum {
            None => sum = Some(p),
            Some(s) => s.power.iter_mut().zip(&p.power).for_each(|(a, b)| *a += b),
        }
    }
    let mut p = sum.unwrap();
    p.power.iter_mut().for_each(|v| *v /= 4.0);
    p
}

#[test]
fn the_spectrum_of_several_lobes_is_their_weighted_sum() {
    // Three lobes of one bandwidth (a = 0.03: σ_f = a / √(2π) = 0.012 cycles per pixel), far
    // enough apart that the disks of 2σ_f around each centre and its mirror hold one lobe each.
    let params = with_lobes(
        &Params {
            filtering: Filtering::None,
            ..Params::default()
        },
        "1:0.0625:0.7853982:0.03:1;0.5:0.15:-0.6:0.03:1;0.25:0.1:2.4:0.03:1",
    );
    let p = averaged_periodogram(&params);
    let radius = 2.0 * 0.03 / (2.0 * std::f64::consts::PI).sqrt();
    let mut measured = Vec::new();
    for lobe in &params.lobes.0 {
        let (fx, fy) = (
            f64::from(lobe.f0 * lobe.omega0.cos()),
            f64::from(lobe.f0 * lobe.omega0.sin()),
        );
        // The power in the lobe's two disks, measured and analytic, over the same bins.
        let (mut m, mut a) = (0.0, 0.0);
        for y in 0..p.size {
            for x in 0..p.size {
                let (gx, gy) = p.frequency(x, y);
                let near =
                    |cx: f64, cy: f64| ((gx - cx).powi(2) + (gy - cy).powi(2)).sqrt() <= radius;
                if near(fx, fy) || near(-fx, -fy) {
                    m += p.power[y * p.size + x];
                    a += stats::power_spectrum(&params, gx, gy, Sym2::ZERO).unwrap();
                }
            }
        }
        eprintln!(
            "lobe at ({fx:.4}, {fy:.4}), weight {}: power measured {m:.0}, analytic {a:.0}, ratio {:.3}",
            lobe.weight,
            m / a
        );
        assert!((m / a - 1.0).abs() < 0.15, "{m} vs {a}");
        measured.push(m);
    }
    // The lobes' powers follow their weights 1 : 0.5 : 0.25 (one bandwidth: one shape).
    for (k, want) in [(1, 0.5), (2, 0.25)] {
        let ratio = measured[k] / measured[0];
        eprintln!("lobe {} over lobe 1: {ratio:.3} (weights: {want})", k + 1);
        assert!(
            (ratio / want - 1.0).abs() < 0.2,
            "lobe {}: {ratio} vs {want}",
            k + 1
        );
    }
}

#[test]
fn the_gpu_draws_several_lobes_as_the_cpu_does() {
    let ctx = gpu();
    let pass = PlanePass::new(&ctx.device);
    for kernel in Kernel::ALL {
        for (truncation, view, compare) in [
            (Truncation::Hard, View::default(), false),
            (
                Truncation::Smooth,
                View {
                    origin: [1234.5, -99.0],
                    scale: 6.0,
                },
                true,
            ),
        ] {
            let params = with_lobes(
                &Params {
                    kernel,
                    truncation,
                    seed: 21,
                    ..Params::default()
                },
                THREE,
            );
            let mut frame = PlaneFrame::new(&params, view, Colormap::Gray);
            frame.compare = compare;
            let gpu = ctx.render_plane(&pass, &frame, 160, 96).unwrap();
            let cpu = frame.noise.render(160, 96, &view, compare);
            let max = max_abs_diff(&gpu.raw, &cpu);
            let tolerance = 1e-4 * frame.three_sigma;
            eprintln!("{kernel:?} {truncation:?}: max |gpu - cpu| = {max:e} ({tolerance:e})");
            assert!(max <= tolerance, "{kernel:?}: {max} > {tolerance}");
            assert!(cpu.iter().any(|v| v.abs() > 0.1 * frame.three_sigma));
        }
    }
}

#[test]
fn the_table_goes_through_every_door_and_reads_back_exactly() {
    let mut state = AppState::default();
    state.set("lobes", THREE).unwrap();
    assert_eq!(state.params.lobes.to_string(), THREE);
    // The first lobe is the sliders'.
    assert_eq!(
        (state.params.f0, state.params.a, state.params.omega0),
        (0.0625, 0.05, std::f32::consts::FRAC_PI_4)
    );
    // get / set, JSON, and the URL.
    let value = state.get("lobes").unwrap();
    assert_eq!(value, serde_json::json!(THREE));
    let json = serde_json::to_string(&state.params).unwrap();
    assert_eq!(Params::from_json(&json).unwrap(), state.params);
    let query = state.link_view().to_query();
    let mut read = AppState::default();
    read.apply_query(&query);
    assert_eq!(read.params, state.params, "{query}");
    // A slider moves the first lobe with it.
    state.set("f0", "0.1").unwrap();
    assert_eq!(state.params.lobes.0[0].f0, 0.1);
    // A JSON file whose first lobe disagrees with its sliders is refused, saying why.
    let e = Params::from_json(r#"{"f0": 0.2, "lobes": "1:0.1:0:0.05;1:0.1:1:0.05"}"#).unwrap_err();
    assert!(e.message.contains("first lobe"), "{e}");
    // Crowded cells are refused before anything changes.
    let before = state.clone();
    let e = state
        .set("lobes", "0.0001:0.1:0:0.005;1:0.1:1:1")
        .unwrap_err();
    assert!(e.message.contains("more than 96"), "{e}");
    assert_eq!(state, before);
    let e = state
        .set("lobes", &vec!["1:0.1:0:0.05"; 17].join(";"))
        .unwrap_err();
    assert!(e.message.contains("allowed: 1 to 16"), "{e}");
}

#[test]
fn the_command_line_renders_a_table_and_refuses_a_bad_one() {
    let raw = temp_dir("lobes").join("lobes.f32");
    let render = ["render", "--mode", "plane", "--backend", "cpu", "--size"];
    succeeds(
        gabor_lab()
            .args(render)
            .args(["40x24", "--set", &format!("lobes={THREE}"), "--raw"])
            .arg(&raw),
    );
    let params = with_lobes(&Params::default(), THREE);
    let want = PlaneNoise::new(&params).render(40, 24, &View::default(), false);
    let max = max_abs_diff(&read_f32(&raw), &want);
    assert!(max < 1e-5, "{max}");
    let out = gabor_lab()
        .args(render)
        .args(["8", "--set", "lobes=1:0.1:0:0.05;1:0.9:0:0.05"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("lobe 2: f0 0.9 is out of range; allowed: 0 to 0.5"),
        "{stderr}"
    );
    // The setup-free noise draws every lobe, with no note; the solid noise draws lobe 1 for
    // now, and says so.
    let surface = |method: &str| {
        let out = succeeds(
            gabor_lab()
                .args([
                    "render",
                    "--mode",
                    "surface",
                    "--mesh",
                    "icosphere",
                    "--size",
                    "48x32",
                ])
                .args(["--set", &format!("lobes={THREE}")])
                .args(["--set", &format!("method={method}"), "--out"])
                .arg(temp_dir("lobes").join(format!("surface-{method}.png"))),
        );
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let stderr = surface("setup-free");
    assert!(!stderr.contains("draws lobe 1"), "{stderr}");
    let stderr = surface("solid");
    assert!(
        stderr.contains("the solid noise draws lobe 1 of the 3 lobes"),
        "{stderr}"
    );
}
