//! The sampler's grid, its count bound and its budget; bounds that were NaN.

use super::*;
use gabor_lab::noise::Params;
use gabor_lab::noise::surface::{Falloff, sampler_params};
use gabor_lab::sampling::poisson::{
    DEFAULT_MAX_SAMPLES, MAX_SAMPLES_CEILING, PoissonParams, Strategy, sample,
};

// ---------------------------------------------------------------------------------------------
// Rows 5-7: the sampler's grid, its bound and its budget

#[test]
fn a_box_thinner_than_r_gets_no_grid_out_of_proportion() {
    assert_refused(
        &["sample", "--radius", "1", "--box", "8000,8000,0.000001"],
        "above the budget of 4000000",
    );
    // Where the count fits the budget but the grid does not: a slab at its budget needs about
    // 11 cells per sample, more than the 8 allowed.
    let slab = |max_samples| PoissonParams {
        max: [1000.0, 1000.0, 1e-6],
        max_samples,
        ..PoissonParams::<3>::new(1.0)
    };
    let bound = slab(0).expected_count_bound();
    assert!((1.4e6..1.5e6).contains(&bound), "{bound}");
    let message = slab(1_500_000).validate().unwrap_err().0;
    assert!(
        message.contains("background grid of") && message.contains("(12000000 cells)"),
        "{message}"
    );
    slab(2_000_000).validate().unwrap();
    // A box so far from the origin that f32 rounding swamps r.
    let far = PoissonParams {
        min: [1e7; 3],
        max: [1e7 + 1.0; 3],
        ..PoissonParams::<3>::new(0.1)
    };
    assert!(
        far.validate()
            .unwrap_err()
            .0
            .contains("too far from the origin")
    );
}

#[test]
fn the_count_bound_holds_for_thin_and_thick_boxes() {
    // The audit's slab, scaled down 10x in x and y: the old "bound" (0.45 of the box) was 10 313.
    let mut worst: f64 = 0.0;
    let boxes = [
        [200.0, 200.0, 0.3],
        [200.0, 200.0, 0.01],
        [3000.0, 0.5, 0.5],
        [20.0, 20.0, 1.5],
        [6.0, 6.0, 6.0],
        [1.0, 1.0, 1.0],
        [0.1, 0.1, 0.1],
    ];
    for size in boxes {
        for strategy in Strategy::ALL {
            let params = PoissonParams {
                max: size,
                strategy,
                candidates: 100,
                ..PoissonParams::<3>::new(1.0)
            };
            let bound = params.expected_count_bound();
            let count = sample(params).unwrap().len();
            assert!(
                count as f64 <= bound,
                "{size:?} {strategy:?}: {count} > {bound}"
            );
            worst = worst.max(count as f64 / bound);
        }
    }
    // 2D: the same argument with the densest circle packing.
    for size in [[300.0, 0.2], [40.0, 40.0]] {
        let params = PoissonParams {
            max: size,
            strategy: Strategy::Annulus,
            candidates: 100,
            ..PoissonParams::<2>::new(1.0)
        };
        let bound = params.expected_count_bound();
        let count = sample(params).unwrap().len();
        assert!(count as f64 <= bound, "{size:?}: {count} > {bound}");
        worst = worst.max(count as f64 / bound);
    }
    println!("largest count / bound: {worst:.3}");
    // The audit's case itself (1 988 636 samples) is now refused by the default budget.
    assert_refused(
        &[
            "sample",
            "--radius",
            "1",
            "--box",
            "2000,2000,0.3",
            "--strategy",
            "annulus",
        ],
        "up to 7361266 samples, above the budget of 4000000",
    );
}

#[test]
fn the_budget_has_a_ceiling() {
    assert_refused(
        &[
            "sample",
            "--radius",
            "0.002",
            "--max-samples",
            "999999999999",
        ],
        "allowed a whole number from 1 to 50000000",
    );
    assert_refused(
        &["sample", "--radius", "0.1", "--max-samples", "0"],
        "allowed a whole number from 1",
    );
    // Every door refuses it, not only the CLI: the page's worker reads the budget from JSON.
    let params = PoissonParams {
        max_samples: MAX_SAMPLES_CEILING + 1,
        ..PoissonParams::<3>::new(0.5)
    };
    assert!(params.validate().unwrap_err().0.contains("most allowed"));
    let json = params.to_json();
    let back = PoissonParams::<3>::from_json(&json).unwrap();
    assert!(back.validate().is_err());
    // Past the ceiling, the message does not send the user to raise the budget.
    let message = PoissonParams::<3>::new(0.002).validate().unwrap_err().0;
    assert!(message.contains("smaller box"), "{message}");
}

#[test]
fn the_apps_usual_settings_stay_within_the_default_budget() {
    // The samples view: Figure 6 (r = 1 in a 6³ box) and the finest the audit measured (r = 0.07:
    // 438 269 samples, a bound of 922 k).
    for radius in [1.0, 0.25, 0.07] {
        let params = PoissonParams {
            max: [6.0; 3],
            ..PoissonParams::<3>::new(radius)
        };
        params.validate().unwrap();
        println!(
            "samples view r = {radius}: bound {:.0}",
            params.expected_count_bound()
        );
    }
    // The surface view at the reference parameters and the figures' settings.
    for (a, impulses) in [(0.05, 64.0), (0.01, 64.0), (0.1, 64.0), (0.05, 256.0)] {
        let params = Params {
            a,
            impulses,
            ..Params::default()
        };
        for falloff in [Falloff::Gaussian, Falloff::Linear] {
            let sampler = sampler_params(&params, falloff);
            assert_eq!(sampler.max_samples, DEFAULT_MAX_SAMPLES);
            sampler
                .validate()
                .unwrap_or_else(|e| panic!("a = {a}, {impulses} impulses, {falloff:?}: {e}"));
        }
    }
    // For the record: the largest a the default budget allows (Gaussian falloff).
    for impulses in [16.0, 64.0, 256.0] {
        let allowed = (5..=1000)
            .map(|i| i as f32 * 0.001)
            .take_while(|&a| {
                let params = Params {
                    a,
                    impulses,
                    ..Params::default()
                };
                sampler_params(&params, Falloff::Gaussian)
                    .validate()
                    .is_ok()
            })
            .last();
        println!("surface view, {impulses} impulses: a up to {allowed:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// Extreme floats

#[test]
fn the_sampler_refuses_bounds_that_were_nan_and_prints_only_json() {
    for x in ["1e-200", "1e200", "1e-160"] {
        let b = format!("{x},{x},{x}");
        let message = assert_refused(&["sample", "--radius", x, "--box", &b], "normal number");
        // The value is quoted in its short form, not as 200 digits.
        assert!(message.contains(x), "{message}");
    }
    for radius in ["0", "-0", "5e-324", "1e-300", "1e300", "NaN", "inf", "-inf"] {
        assert_refused(&["sample", "--radius", radius], "radius");
    }
    for edge in ["0", "5e-324", "1e-300", "1e300", "NaN", "inf"] {
        let b = format!("{edge},1,1");
        assert_refused(&["sample", "--radius", "0.1", "--box", &b], "box");
    }
    // Accepted extremes print finite numbers that parse as JSON.
    let line = json_line(&["sample", "--radius", "1e-12", "--box", "1e-11,1e-11,1e-11"]);
    assert!(line["points"].as_u64().unwrap() > 0, "{line}");
    let line = json_line(&["sample", "--radius", "1e11", "--box", "1e12,1e12,1e12"]);
    assert!(line["packing_fraction"].as_f64().unwrap() > 0.0, "{line}");
}
