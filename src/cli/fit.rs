//! `gabor-lab fit`: a photograph's Welch spectrum fitted by a table of lobes (src/example/),
//! written as a `--params` file; one JSON line on stdout says what was fitted and how well.

use super::{CliError, usage};
use crate::example::{Exemplar, WelchSpectrum, fit_exemplar};
use crate::noise::Params;
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args, Debug)]
pub struct FitArgs {
    /// The exemplar: a PNG or JPEG (at most 4096 × 4096 pixels, at least 64 × 64).
    #[arg(long, value_name = "IMG")]
    example: PathBuf,
    /// Where the parameters go (JSON, for `render --params`).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// A setting the fit starts from (the kernel's other parameters: impulses, seed,
    /// filtering, filter_width, ...), as in the page's URL; repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
}

pub fn run(args: FitArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let mut base = Params::default();
    for pair in &args.set {
        let (name, value) = pair
            .split_once('=')
            .ok_or_else(|| usage(format!("--set {pair}: expected NAME=VALUE")))?;
        base.set(name, value)
            .map_err(|e| usage(format!("--set {e}")))?;
    }
    let bytes = read_capped(&args.example)?;
    let exemplar = Exemplar::decode(&bytes)
        .map_err(|e| usage(format!("--example {}: {e}", args.example.display())))?;
    let spectrum = WelchSpectrum::of_image(
        &exemplar.values,
        exemplar.width as usize,
        exemplar.height as usize,
    )
    .ok_or_else(|| {
        usage(format!(
            "--example {}: the image is flat: it has no spectrum to fit",
            args.example.display()
        ))
    })?;
    let fit = fit_exemplar(&spectrum, &base);
    let json = serde_json::to_string_pretty(&fit.params)
        .map_err(|e| CliError::Failed(format!("the parameters: {e}")))?;
    std::fs::write(&args.out, json + "\n")
        .map_err(|e| CliError::Failed(format!("--out {}: {e}", args.out.display())))?;
    let line = serde_json::json!({
        "example": args.example.display().to_string(),
        "size": [exemplar.width, exemplar.height],
        "tiles": spectrum.tiles,
        "lobes": fit.params.lobes.to_string(),
        "count": fit.params.lobes.len(),
        "residual": fit.residual,
        "impulses_lowered": fit.impulses_lowered.map(|(from, to)| serde_json::json!({"from": from, "to": to})),
        "seconds": started.elapsed().as_secs_f64(),
        "out": args.out.display().to_string(),
    });
    println!("{line}");
    Ok(())
}

/// The file's bytes, refused past the exemplar's limit before it is read.
fn read_capped(path: &std::path::Path) -> Result<Vec<u8>, CliError> {
    use std::io::Read;
    let limit = crate::example::exemplar::MAX_FILE_BYTES;
    let file = std::fs::File::open(path)
        .map_err(|e| usage(format!("--example {}: {e}", path.display())))?;
    let mut bytes = Vec::new();
    file.take(limit as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| usage(format!("--example {}: {e}", path.display())))?;
    if bytes.len() > limit {
        return Err(usage(format!(
            "--example {}: the file is larger than the limit of {limit} bytes",
            path.display()
        )));
    }
    Ok(bytes)
}
