//! The CPU reference against the analytic formulas of Lagae et al. 2009 (facts file): variance,
//! spectrum position and shape, determinism.

use gabor_lab::noise::kernel::Sym2;
use gabor_lab::noise::params::Filtering;
use gabor_lab::noise::spectrum::{Periodogram, mean_and_variance};
use gabor_lab::noise::{Kernel, Params, PlaneNoise, View, stats};

/// The noise point-sampled: these tests hold the unfiltered noise to the unfiltered formulas.
fn point_sampled(params: &Params) -> PlaneNoise {
    PlaneNoise::new(&Params {
        filtering: Filtering::None,
        ..params.clone()
    })
}

/// The averaged periodogram of the four 512² tiles of a 1024² image (Bartlett's estimate: the
/// average of independent periodograms keeps the expected spectrum and quarters the variance).
fn averaged_periodogram(params: &Params) -> Periodogram {
    let values = point_sampled(params).render(1024, 1024, &View::default(), false);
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
    sum.unwrap()
}

#[test]
fn variance_of_the_reference_demo_matches_the_formula() {
    let formula = stats::variance_formula(&Params::default());
    assert!((formula - 1.7804).abs() < 5e-4, "formula gives {formula}");
    // One 1024² image estimates σ² to about 2 % (≈ 5000 independent patches of area 1/(2a²)),
    // so the test averages four such images, each of its own seed.
    let mut measured = Vec::new();
    for seed in 1..=4 {
        let params = Params {
            seed,
            ..Params::default()
        };
        let values = point_sampled(&params).render(1024, 1024, &View::default(), false);
        let (mean, variance) = mean_and_variance(&values);
        eprintln!("seed {seed}: mean {mean:.4}, variance {variance:.4}");
        assert!(mean.abs() < 0.1, "mean {mean}");
        assert!(
            (variance / formula - 1.0).abs() < 0.08,
            "one image: {variance} vs {formula}"
        );
        measured.push(variance);
    }
    let average = measured.iter().sum::<f64>() / measured.len() as f64;
    eprintln!(
        "average variance {average:.4}, formula {formula:.4}, ratio {:.4}",
        average / formula
    );
    assert!(
        (average / formula - 1.0).abs() < 0.03,
        "{average} vs {formula}"
    );
    let truncated = stats::variance_truncated(&Params::default());
    assert!(
        (average / truncated - 1.0).abs() < 0.03,
        "{average} vs truncated {truncated}"
    );
}

#[test]
fn spectrum_centroid_lies_on_the_principal_frequency() {
    for omega0 in [std::f32::consts::FRAC_PI_4, 2.0, -1.0] {
        let params = Params {
            a: 0.02,
            f0: 0.0625,
            omega0,
            ..Params::default()
        };
        let p = averaged_periodogram(&params);
        let dir = (f64::from(omega0.cos()), f64::from(omega0.sin()));
        let expected = (0.0625 * dir.0, 0.0625 * dir.1);
        let (cx, cy) = p.centroid_in_half_plane(dir);
        let error = ((cx - expected.0).powi(2) + (cy - expected.1).powi(2)).sqrt();
        eprintln!(
            "ω0 = {omega0}: centroid ({cx:.5}, {cy:.5}), expected ({:.5}, {:.5}), error {:.2} bins",
            expected.0,
            expected.1,
            error / p.bin()
        );
        assert!(
            error <= p.bin(),
            "ω0 = {omega0}: centroid off by {} bins",
            error / p.bin()
        );
    }
}

#[test]
fn isotropic_noise_is_a_ring_of_radius_f0_with_no_preferred_direction() {
    let params = Params {
        kernel: Kernel::Isotropic,
        a: 0.02,
        f0: 0.0625,
        ..Params::default()
    };
    let p = averaged_periodogram(&params);
    let profile = p.radial_profile();
    let peak_ring = (1..profile.len())
        .max_by(|&a, &b| profile[a].total_cmp(&profile[b]))
        .unwrap();
    let peak = peak_ring as f64 * p.bin();
    eprintln!("isotropic radial peak at {peak:.5} (F0 = 0.0625)");
    assert!(
        (peak - 0.0625).abs() <= 1.5 * p.bin(),
        "radial peak at {peak}"
    );
    let sectors = p.sector_power(8, 0.0625 - 0.04, 0.0625 + 0.04);
    let (min, max) = sectors
        .iter()
        .fold((f64::MAX, 0.0f64), |(lo, hi), &s| (lo.min(s), hi.max(s)));
    eprintln!("isotropic sector power max/min {:.3}", max / min);
    assert!(max / min < 1.5, "sectors {sectors:?}");
    // The same statistic on the anisotropic kernel does see a direction.
    let p = averaged_periodogram(&Params {
        kernel: Kernel::Gabor,
        ..params
    });
    let sectors = p.sector_power(8, 0.0625 - 0.04, 0.0625 + 0.04);
    let (min, max) = sectors
        .iter()
        .fold((f64::MAX, 0.0f64), |(lo, hi), &s| (lo.min(s), hi.max(s)));
    assert!(max / min > 10.0, "anisotropic sectors {sectors:?}");
}

/// The fraction of the power below `cutoff` cycles per pixel.
fn power_below(p: &Periodogram, cutoff: f64) -> f64 {
    let profile = p.radial_profile();
    let mut below = 0.0;
    let mut total = 0.0;
    for (k, mean) in profile.iter().enumerate() {
        let ring = mean * (2.0 * std::f64::consts::PI * k.max(1) as f64);
        total += ring;
        if (k as f64) * p.bin() < cutoff {
            below += ring;
        }
    }
    below / total
}

#[test]
fn cosine_kernel_is_low_pass() {
    let params = Params {
        kernel: Kernel::Cosine,
        a: 0.05,
        ..Params::default()
    };
    let r = f64::from(gabor_lab::noise::kernel::support_radius(params.a));
    let cosine = power_below(&averaged_periodogram(&params), 1.0 / r);
    let gabor = power_below(
        &averaged_periodogram(&Params {
            kernel: Kernel::Gabor,
            ..params
        }),
        1.0 / r,
    );
    eprintln!("power below 1/r: cosine {cosine:.3}, gabor {gabor:.3}");
    assert!(cosine > 0.9, "cosine kernel keeps only {cosine} below 1/r");
    assert!(
        gabor < 0.5,
        "the band-pass Gabor kernel has {gabor} below 1/r"
    );
}

#[test]
fn same_seed_same_image_other_seed_other_image() {
    let render = |seed| {
        point_sampled(&Params {
            seed,
            ..Params::default()
        })
        .render(128, 128, &View::default(), false)
    };
    let (a, b, c) = (render(5), render(5), render(6));
    assert_eq!(a, b);
    let dot: f64 = a
        .iter()
        .zip(&c)
        .map(|(x, y)| f64::from(*x) * f64::from(*y))
        .sum();
    let norm = (a.iter().map(|x| f64::from(*x).powi(2)).sum::<f64>()
        * c.iter().map(|x| f64::from(*x).powi(2)).sum::<f64>())
    .sqrt();
    eprintln!("correlation between seeds 5 and 6: {:.3}", dot / norm);
    assert!((dot / norm).abs() < 0.3);
    assert!(a.iter().zip(&c).filter(|(x, y)| x != y).count() > 128 * 128 * 9 / 10);
}

#[test]
fn analytic_spectrum_and_measured_spectrum_agree_in_level() {
    // λ E[w²] |G(f)|² at the lobe centre against the averaged periodogram there.
    let params = Params {
        a: 0.02,
        ..Params::default()
    };
    let p = averaged_periodogram(&params);
    let (fx, fy) = (
        0.0625 * f64::from(params.omega0.cos()),
        0.0625 * f64::from(params.omega0.sin()),
    );
    let analytic = stats::power_spectrum(&params, fx, fy, Sym2::ZERO).unwrap();
    // Mean of the measured power over the bins within 2 bins of the lobe centre (4 tiles summed).
    let mut sum = 0.0;
    let mut count = 0;
    for y in 0..p.size {
        for x in 0..p.size {
            let (gx, gy) = p.frequency(x, y);
            if ((gx - fx).powi(2) + (gy - fy).powi(2)).sqrt() <= 2.0 * p.bin() {
                sum += p.power[y * p.size + x] / 4.0;
                count += 1;
            }
        }
    }
    let measured = sum / f64::from(count);
    eprintln!("lobe power: measured {measured:.1}, analytic {analytic:.1}");
    assert!(
        (measured / analytic - 1.0).abs() < 0.35,
        "{measured} vs {analytic}"
    );
}

#[test]
fn anisotropic_kernel_variance_matches_eq_13_formula() {
    // σ does not change with the aspect (impulses per elliptical support): measured at aspect 4
    // against the formula, on the average of four 1024² images.
    let base = Params {
        kernel: Kernel::Anisotropic,
        aspect: 4.0,
        omega0: 0.5,
        ..Params::default()
    };
    let formula = stats::variance_formula(&base);
    assert!((formula - stats::variance_formula(&Params::default())).abs() < 1e-4);
    let mut average = 0.0;
    for seed in 1..=4 {
        let params = Params {
            seed,
            ..base.clone()
        };
        let values = point_sampled(&params).render(1024, 1024, &View::default(), false);
        let (_, variance) = mean_and_variance(&values);
        eprintln!("aspect 4, seed {seed}: variance {variance:.4}");
        average += variance / 4.0;
    }
    let truncated = stats::variance_truncated(&base);
    eprintln!(
        "aspect 4: average variance {average:.4}, formula {formula:.4} (ratio {:.4}), truncated {truncated:.4}",
        average / formula
    );
    assert!(
        (average / formula - 1.0).abs() < 0.03,
        "{average} vs {formula}"
    );
}

#[test]
fn anisotropic_kernel_lobe_is_aspect_times_narrower_across_omega() {
    // The envelope is `aspect` times longer across ω0, so the spectral lobe is `aspect` times
    // narrower across ω0 than along it: width along / width across = aspect. The widths are the
    // lobe's second moments in a window of ±3 expected standard deviations per axis (the same
    // factor for both, so the ratio is unbiased).
    for aspect in [2.0f32, 4.0] {
        let params = Params {
            kernel: Kernel::Anisotropic,
            aspect,
            a: 0.15,
            f0: 0.2,
            omega0: 0.6,
            ..Params::default()
        };
        let p = averaged_periodogram(&params);
        let (c, s) = (
            f64::from(params.omega0.cos()),
            f64::from(params.omega0.sin()),
        );
        let f0 = f64::from(params.f0);
        // Power ∝ exp(-2π f_along² / a²) along: σ = a / (2√π); across σ / aspect.
        let sd_along = f64::from(params.a) / (2.0 * std::f64::consts::PI.sqrt());
        let sd_across = sd_along / f64::from(aspect);
        let (mut w, mut m_along, mut m_across) = (0.0, 0.0, 0.0);
        for y in 0..p.size {
            for x in 0..p.size {
                let (fx, fy) = p.frequency(x, y);
                let along = fx * c + fy * s - f0;
                let across = -fx * s + fy * c;
                if along.abs() <= 3.0 * sd_along && across.abs() <= 3.0 * sd_across {
                    let power = p.power[y * p.size + x];
                    w += power;
                    m_along += power * along * along;
                    m_across += power * across * across;
                }
            }
        }
        let ratio = (m_along / w).sqrt() / (m_across / w).sqrt();
        eprintln!(
            "aspect {aspect}: lobe width along ω0 {:.4}, across {:.4} cycles/px, ratio {ratio:.3}",
            (m_along / w).sqrt(),
            (m_across / w).sqrt()
        );
        assert!(
            (ratio / f64::from(aspect) - 1.0).abs() < 0.15,
            "aspect {aspect}: ratio {ratio}"
        );
    }
}
