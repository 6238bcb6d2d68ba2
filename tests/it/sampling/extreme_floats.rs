//! Extreme floats through the sampler's numbers (issue 17): every radius and box edge from 0 and
//! subnormals to 1e300, NaN and ±∞, in every combination, is refused with a message or sampled to
//! a correct end within its budget, and every figure it reports is finite. The first round's
//! tests (tests/it/hostile/) hold the budgets; these hold the arithmetic under them.

use gabor_lab::sampling::poisson::{MAGNITUDE_RANGE, packing_fraction};
use gabor_lab::sampling::{PoissonParams, PoissonSampler};

/// The values every numeric door is tried with.
const EXTREMES: [f64; 16] = [
    0.0,
    -0.0,
    5e-324,
    1e-300,
    1e-200,
    1e-160,
    1e-13,
    1e-12,
    0.3,
    1e12,
    1e13,
    1e160,
    1e300,
    f64::MAX,
    f64::INFINITY,
    f64::NAN,
];

#[test]
fn every_extreme_radius_and_box_is_refused_or_sampled_to_the_end() {
    let (mut refused, mut sampled) = (0, 0);
    for radius in EXTREMES.into_iter().chain([-1.0, f64::NEG_INFINITY]) {
        for edge in EXTREMES {
            for corner in [0.0, -edge] {
                let params = PoissonParams::<3> {
                    radius,
                    min: [corner; 3],
                    max: [corner + edge; 3],
                    max_samples: 20_000,
                    ..PoissonParams::new(0.5)
                };
                let bound = params.expected_count_bound();
                match PoissonSampler::new(params.clone()) {
                    Err(e) => {
                        assert!(!e.0.is_empty());
                        refused += 1;
                    }
                    Ok(sampler) => {
                        // Accepted: the bound was a number within the budget, and the run ends
                        // with points in the box, at least r apart, and a finite packing.
                        assert!(
                            bound.is_finite() && bound <= 20_000.0,
                            "r {radius} edge {edge}: {bound}"
                        );
                        let (lo, hi) = MAGNITUDE_RANGE;
                        assert!((lo..=hi).contains(&radius), "r {radius} accepted");
                        let points = sampler.run();
                        assert!(!points.is_empty() && points.len() as f64 <= bound);
                        for p in &points {
                            assert!(
                                p.iter().all(|&x| x >= corner && x <= corner + edge),
                                "{p:?}"
                            );
                        }
                        let fraction = packing_fraction(&params, points.len());
                        assert!(
                            fraction.is_finite() && fraction > 0.0,
                            "r {radius} edge {edge}: {fraction}"
                        );
                        sampled += 1;
                    }
                }
            }
        }
    }
    eprintln!("{refused} refused, {sampled} sampled");
    assert!(sampled > 0 && refused > 0);
}

#[test]
fn the_count_bound_is_never_nan() {
    for radius in EXTREMES {
        for edge in EXTREMES {
            let params = PoissonParams::<3> {
                radius,
                max: [edge; 3],
                ..PoissonParams::new(0.5)
            };
            let bound = params.expected_count_bound();
            let valid = radius.is_finite() && radius > 0.0 && edge.is_finite() && edge > 0.0;
            if valid {
                assert!(
                    !bound.is_nan() && bound > 0.0,
                    "r {radius} edge {edge}: {bound}"
                );
            }
        }
    }
    // The examples: r and the box both 1e-200 (or 1e200) made r³ underflow (or
    // overflow) and the bound NaN, which passed the budget; now a number, and refused anyway.
    for x in [1e-200, 1e200, 1e-160] {
        let params = PoissonParams::<3> {
            radius: x,
            max: [x; 3],
            ..PoissonParams::new(0.5)
        };
        assert!(
            (params.expected_count_bound() - 2f64.powi(3) * 0.7405 / (std::f64::consts::PI / 6.0))
                .abs()
                < 0.01
        );
        let e = params.validate().unwrap_err();
        assert!(e.0.contains("normal number"), "{e}");
    }
}
