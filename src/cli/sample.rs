//! `sample`: Bridson's sampler in the box [0, X] × [0, Y] × [0, Z], as the app runs it.

use super::{CliError, usage};
use crate::sampling::poisson::{
    MAX_SAMPLES_CEILING, PoissonParams, PoissonSampler, Strategy, packing_fraction,
};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct SampleArgs {
    /// r, the smallest distance between two samples.
    #[arg(long, value_parser = parse_radius)]
    radius: f64,
    /// k, candidates per active sample (default: the strategy's).
    #[arg(long, value_parser = parse_candidates)]
    candidates: Option<u32>,
    /// How candidates are drawn (random: as many points as sphere, placed uniformly).
    #[arg(long, value_parser = parse_strategy, default_value = "sphere")]
    strategy: Strategy,
    /// The box's edges.
    #[arg(long = "box", value_name = "X,Y,Z", value_parser = parse_box, default_value = "1,1,1")]
    r#box: [f64; 3],
    /// The random seed.
    #[arg(long, default_value = "0")]
    seed: u64,
    /// Writes the samples as little-endian f32 x, y, z triples.
    #[arg(long, value_name = "FILE.f32")]
    out: Option<PathBuf>,
    /// The budget: requests that could make more samples are refused.
    #[arg(long, value_name = "N", value_parser = parse_max_samples)]
    max_samples: Option<u64>,
}

fn parse_radius(text: &str) -> Result<f64, String> {
    text.parse()
        .map_err(|_| "allowed a number above 0".to_string())
}

fn parse_candidates(text: &str) -> Result<u32, String> {
    text.parse::<u32>()
        .ok()
        .filter(|k| (1..=1000).contains(k))
        .ok_or_else(|| "allowed a whole number from 1 to 1000".to_string())
}

fn parse_strategy(text: &str) -> Result<Strategy, String> {
    Strategy::from_name(text).ok_or_else(|| "allowed annulus, sphere, random".to_string())
}

fn parse_box(text: &str) -> Result<[f64; 3], String> {
    let parts: Option<Vec<f64>> = text.split(',').map(|x| x.trim().parse().ok()).collect();
    parts
        .and_then(|p| <[f64; 3]>::try_from(p).ok())
        .ok_or_else(|| "allowed X,Y,Z".to_string())
}

fn parse_max_samples(text: &str) -> Result<u64, String> {
    text.parse::<u64>()
        .ok()
        .filter(|n| (1..=MAX_SAMPLES_CEILING).contains(n))
        .ok_or_else(|| {
            format!(
                "allowed a whole number from 1 to {MAX_SAMPLES_CEILING} (each sample takes about \
                 100 bytes of memory)"
            )
        })
}

pub fn run(args: SampleArgs) -> Result<(), CliError> {
    let mut params = PoissonParams::<3> {
        strategy: args.strategy,
        max: args.r#box,
        seed: args.seed,
        ..PoissonParams::new(args.radius)
    };
    if let Some(n) = args.max_samples {
        params.max_samples = n;
    }
    params.candidates = (args.candidates).unwrap_or(params.strategy.default_candidates());
    let out = args.out;
    let sampler = PoissonSampler::new(params.clone()).map_err(|e| usage(e.0))?;
    if let Some(path) = &out {
        super::render::check_writable("--out", path)?;
    }
    let started = Instant::now();
    let points = sampler.run();
    let seconds = started.elapsed().as_secs_f64();
    if let Some(path) = &out {
        let bytes: Vec<u8> = points
            .iter()
            .flat_map(|p| p.iter().flat_map(|&x| (x as f32).to_le_bytes()))
            .collect();
        std::fs::write(path, bytes)
            .map_err(|e| CliError::Failed(format!("writing {}: {e}", path.display())))?;
    }
    let line = serde_json::json!({
        "points": points.len(),
        "seconds": super::render::round4(seconds),
        "strategy": params.strategy.name(),
        "candidates": params.candidates,
        "radius": params.radius,
        "packing_fraction": (packing_fraction(&params, points.len()) * 1e4).round() / 1e4,
    });
    println!("{line}");
    Ok(())
}
