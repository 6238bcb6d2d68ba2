//! Bridson sampling and the lookup grid: the Poisson-disk property checked exhaustively, coverage,
//! density per strategy, determinism, the grid against brute force, and refused input.

use gabor_lab::sampling::attributes::with_attributes;
use gabor_lab::sampling::poisson::{packing_fraction, sample};
use gabor_lab::sampling::rng::SplitMix64;
use gabor_lab::sampling::{Grid, GridSample, PoissonParams, Strategy};

fn params3(radius: f64, strategy: Strategy) -> PoissonParams<3> {
    PoissonParams {
        strategy,
        candidates: strategy.default_candidates(),
        ..PoissonParams::new(radius)
    }
}

fn as_grid_samples(points: &[[f64; 3]]) -> Vec<GridSample> {
    with_attributes(points, 1)
}

/// The smallest distance between two samples, found through a grid of cell r (exhaustive:
/// every pair closer than r shares a cell or neighbouring cells).
fn min_distance_f64(points: &[[f64; 3]], r: f64, max: [f32; 3]) -> f64 {
    let samples = as_grid_samples(points);
    let grid = Grid::build(&samples, [0.0; 3], max, r as f32).unwrap();
    let mut min = f64::MAX;
    for s in &grid.samples {
        let p = points[s.id as usize];
        grid.query(s.position, (r * 1.01) as f32, |t| {
            if t.id != s.id {
                let q = points[t.id as usize];
                let d =
                    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
                min = min.min(d);
            }
        });
    }
    min
}

/// The same on the f32 coordinates (distances computed in f64 from them).
fn min_distance_f32(samples: &[GridSample], r: f64, max: [f32; 3]) -> f64 {
    let grid = Grid::build(samples, [0.0; 3], max, r as f32).unwrap();
    let mut min = f64::MAX;
    for s in &grid.samples {
        grid.query(s.position, (r * 1.01) as f32, |t| {
            if t.id != s.id {
                let d: f64 = (0..3)
                    .map(|i| (f64::from(s.position[i]) - f64::from(t.position[i])).powi(2))
                    .sum::<f64>()
                    .sqrt();
                min = min.min(d);
            }
        });
    }
    min
}

/// The strategies that keep samples r apart (`random` does not, on purpose).
const POISSON_DISK: [Strategy; 2] = [Strategy::Annulus, Strategy::Sphere];

#[test]
fn the_strategies_that_keep_r_are_named_so() {
    let kept: Vec<Strategy> = (Strategy::ALL.into_iter())
        .filter(|s| s.is_poisson_disk())
        .collect();
    assert_eq!(kept, POISSON_DISK);
}

/// Figure 5's left: as many points as the sphere strategy's set, uniform in the box, so some
/// fall close together and some regions stay empty.
#[test]
fn random_samples_are_as_many_as_the_poisson_disk_set_and_uniform() {
    let radius = 0.04;
    let poisson = sample(params3(radius, Strategy::Sphere)).unwrap();
    let random = sample(params3(radius, Strategy::Random)).unwrap();
    assert_eq!(random.len(), poisson.len());
    assert!(
        random
            .iter()
            .all(|p| p.iter().all(|x| (0.0..1.0).contains(x)))
    );
    // Uniform: each octant holds an eighth, within 4 standard deviations of a binomial count.
    let n = random.len() as f64;
    for octant in 0..8 {
        let inside = (random.iter())
            .filter(|p| (0..3).all(|i| (p[i] >= 0.5) == ((octant >> i) & 1 == 1)))
            .count() as f64;
        assert!(
            (inside - n / 8.0).abs() < 4.0 * (n * 0.125 * 0.875).sqrt(),
            "{inside}"
        );
    }
    let d = min_distance_f64(&random, radius, [1.0; 3]);
    // A Poisson process of this density puts its nearest pair far closer than r.
    eprintln!(
        "random: {} samples, min distance {d} (r = {radius})",
        random.len()
    );
    assert!(d < 0.1 * radius, "{d}");
    // Another seed, other places; the same seed, the same ones.
    let again = sample(params3(radius, Strategy::Random)).unwrap();
    assert_eq!(again, random);
    let other = sample(PoissonParams {
        seed: 77,
        ..params3(radius, Strategy::Random)
    })
    .unwrap();
    assert_ne!(other, random);
}

#[test]
fn no_two_samples_closer_than_r_in_3d_also_in_f32() {
    for strategy in POISSON_DISK {
        // The last box reaches x = 100, where f32 rounding moves coordinates by ~4e-6: the
        // sampler's margin must keep them r apart all the same.
        for (radius, size) in [
            (0.05, [1.0; 3]),
            (0.02, [1.0; 3]),
            (0.05, [100.0, 0.5, 0.5]),
        ] {
            let p = PoissonParams {
                max: size,
                ..params3(radius, strategy)
            };
            let points = sample(p).unwrap();
            let max = size.map(|x| x as f32);
            let d = min_distance_f64(&points, radius, max);
            let d32 = min_distance_f32(&as_grid_samples(&points), radius, max);
            eprintln!(
                "{strategy:?} r={radius} box={size:?}: {} samples, min distance {d} (f32: {d32})",
                points.len()
            );
            assert!(d >= radius, "{strategy:?}: {d} < {radius}");
            assert!(d32 >= radius, "{strategy:?} after f32: {d32} < {radius}");
        }
    }
}

#[test]
fn no_two_samples_closer_than_r_in_2d() {
    for strategy in POISSON_DISK {
        let p = PoissonParams::<2> {
            strategy,
            candidates: strategy.default_candidates(),
            ..PoissonParams::new(0.01)
        };
        let points = sample(p).unwrap();
        let flat: Vec<[f64; 3]> = points.iter().map(|p| [p[0], p[1], 0.0]).collect();
        let d = min_distance_f64(&flat, 0.01, [1.0, 1.0, 0.0]);
        let fraction = packing_fraction(&PoissonParams::<2>::new(0.01), points.len());
        eprintln!(
            "2D {strategy:?}: {} samples, φ = {fraction:.3}, min distance {d}",
            points.len()
        );
        assert!(d >= 0.01);
        assert!(fraction > 0.45, "2D packing {fraction}");
    }
}

#[test]
fn samples_cover_the_box() {
    for strategy in POISSON_DISK {
        let radius = 0.04;
        let points = sample(params3(radius, strategy)).unwrap();
        let grid =
            Grid::build(&as_grid_samples(&points), [0.0; 3], [1.0; 3], radius as f32).unwrap();
        let mut rng = SplitMix64::new(99);
        let (mut beyond_r, mut beyond_2r) = (0, 0);
        let probes = 100_000;
        for _ in 0..probes {
            let p = [
                rng.next_f64() as f32,
                rng.next_f64() as f32,
                rng.next_f64() as f32,
            ];
            let mut near = 0;
            grid.query(p, radius as f32, |_| near += 1);
            if near == 0 {
                beyond_r += 1;
                let mut within_2r = 0;
                grid.query(p, 2.0 * radius as f32, |_| within_2r += 1);
                if within_2r == 0 {
                    beyond_2r += 1;
                }
            }
        }
        let fraction = f64::from(beyond_r) / f64::from(probes);
        eprintln!(
            "{strategy:?}: {:.3} % of probes farther than r from every sample, {beyond_2r} farther than 2r",
            100.0 * fraction
        );
        assert!(fraction < 0.005, "{strategy:?}: {fraction}");
        assert_eq!(beyond_2r, 0);
    }
}

#[test]
fn density_is_in_the_expected_band_for_each_strategy() {
    let radius = 0.03;
    let annulus = sample(params3(radius, Strategy::Annulus)).unwrap();
    let sphere = sample(params3(radius, Strategy::Sphere)).unwrap();
    let p = params3(radius, Strategy::Annulus);
    let (fa, fs) = (
        packing_fraction(&p, annulus.len()),
        packing_fraction(&p, sphere.len()),
    );
    eprintln!(
        "φ annulus {fa:.3} ({} samples), sphere {fs:.3} ({} samples)",
        annulus.len(),
        sphere.len()
    );
    // Classic 3D Bridson (k = 30) fills about 0.30 of space with balls of radius r/2; the box's
    // faces lower it a little at this size.
    assert!((0.26..0.34).contains(&fa), "annulus φ = {fa}");
    assert!((0.30..0.45).contains(&fs), "sphere φ = {fs}");
    assert!(fs > fa);
}

#[test]
fn same_seed_same_samples_other_seed_other_samples() {
    let a = sample(params3(0.05, Strategy::Sphere)).unwrap();
    let b = sample(params3(0.05, Strategy::Sphere)).unwrap();
    let c = sample(PoissonParams {
        seed: 1,
        ..params3(0.05, Strategy::Sphere)
    })
    .unwrap();
    assert_eq!(a, b);
    assert_ne!(a, c);
    // The attributes are a function of the position and the seed alone.
    let with = with_attributes(&a, 7);
    let shifted = with_attributes(&a[1..], 7);
    assert_eq!(with[1].weight, shifted[0].weight);
    assert!(with.iter().all(|s| (-1.0..=1.0).contains(&s.weight)
        && (0.0..std::f32::consts::TAU).contains(&s.orientation)));
    let mean_weight = with.iter().map(|s| f64::from(s.weight)).sum::<f64>() / with.len() as f64;
    assert!(mean_weight.abs() < 0.05, "{mean_weight}");
}

#[test]
fn grid_query_returns_exactly_the_brute_force_neighbours() {
    let points = sample(PoissonParams {
        max: [2.0, 1.0, 0.5],
        ..params3(0.03, Strategy::Annulus)
    })
    .unwrap();
    let samples = as_grid_samples(&points);
    let grid = Grid::build(&samples, [0.0; 3], [2.0, 1.0, 0.5], 0.1).unwrap();
    assert_eq!(grid.samples.len(), samples.len());
    assert_eq!(*grid.cell_start.last().unwrap() as usize, samples.len());
    let mut rng = SplitMix64::new(3);
    for _ in 0..300 {
        let p = [
            (rng.next_f64() * 2.4 - 0.2) as f32,
            (rng.next_f64() * 1.4 - 0.2) as f32,
            (rng.next_f64() * 0.9 - 0.2) as f32,
        ];
        let radius = (0.02 + rng.next_f64() * 0.2) as f32;
        let mut found: Vec<u32> = Vec::new();
        grid.query(p, radius, |s| found.push(s.id));
        found.sort_unstable();
        let mut brute: Vec<u32> = samples
            .iter()
            .filter(|s| {
                (0..3).map(|i| (s.position[i] - p[i]).powi(2)).sum::<f32>() <= radius * radius
            })
            .map(|s| s.id)
            .collect();
        brute.sort_unstable();
        assert_eq!(found, brute, "at {p:?} radius {radius}");
    }
}

#[test]
fn bad_input_is_refused_with_a_message() {
    let cases = [
        PoissonParams {
            radius: 0.0,
            ..PoissonParams::<3>::new(0.1)
        },
        PoissonParams {
            radius: -1.0,
            ..PoissonParams::new(0.1)
        },
        PoissonParams {
            radius: f64::NAN,
            ..PoissonParams::new(0.1)
        },
        PoissonParams {
            candidates: 0,
            ..PoissonParams::new(0.1)
        },
        PoissonParams {
            max: [1.0, 0.0, 1.0],
            ..PoissonParams::new(0.1)
        },
        PoissonParams {
            min: [2.0, 0.0, 0.0],
            ..PoissonParams::new(0.1)
        },
        PoissonParams {
            max: [f64::INFINITY, 1.0, 1.0],
            ..PoissonParams::new(0.1)
        },
    ];
    for p in cases {
        let e = sample(p.clone()).unwrap_err();
        assert!(!e.0.is_empty(), "{p:?}");
    }
    let e = sample(PoissonParams::<3>::new(0.0005)).unwrap_err();
    assert!(e.0.contains("budget of 4000000"), "{e}");
    assert!(e.0.contains("samples"), "{e}");
}

#[test]
fn a_request_for_the_sampler_worker_reads_back_identically() {
    // The page hands each run to a worker as JSON; every field must survive, seeds above 2^53
    // and boxes off the origin included, or the worker would sample something else.
    let params = PoissonParams {
        radius: 0.012_345_678_901_234_5,
        candidates: 17,
        strategy: Strategy::Annulus,
        min: [-1.5, 0.25, -1e-3],
        max: [2.0, 1.0 / 3.0, 7.5],
        seed: u64::MAX - 12_345,
        max_samples: 123_456_789,
    };
    let back = PoissonParams::<3>::from_json(&params.to_json()).expect("reads back");
    assert_eq!(back, params);
    let error = PoissonParams::<3>::from_json("{\"radius\": 1}").unwrap_err();
    assert!(error.0.contains("could not be read"), "{error}");
}
