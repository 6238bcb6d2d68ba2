//! `gabor-lab fit`: a photograph's Welch spectrum fitted by a table of lobes (src/example/),
//! written as a `--params` file; one JSON line on stdout says what was fitted and how well.

use super::{CliError, usage};
use crate::example::FitTask;
use crate::example::exemplar::{ExemplarError, read_capped};
use crate::noise::Params;
use clap::Args;
use std::path::PathBuf;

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
    let mut base = Params::default();
    for pair in &args.set {
        let (name, value) = pair
            .split_once('=')
            .ok_or_else(|| usage(format!("--set {pair}: expected NAME=VALUE")))?;
        base.set(name, value)
            .map_err(|e| usage(format!("--set {e}")))?;
    }
    let refused = |e: ExemplarError| usage(format!("--example {}: {e}", args.example.display()));
    let bytes = read_capped(&args.example).map_err(refused)?;
    let name = args.example.display().to_string();
    // The same steps as the page's worker and the desktop's thread take.
    let outcome = FitTask::new(name.clone(), bytes, base)
        .run()
        .map_err(refused)?;
    let json = serde_json::to_string_pretty(&outcome.params)
        .map_err(|e| CliError::Failed(format!("the parameters: {e}")))?;
    std::fs::write(&args.out, json + "\n")
        .map_err(|e| CliError::Failed(format!("--out {}: {e}", args.out.display())))?;
    let line = serde_json::json!({
        "example": name,
        "size": outcome.size,
        "tiles": outcome.tiles,
        "lobes": outcome.params.lobes.to_string(),
        "count": outcome.params.lobes.len(),
        "residual": outcome.residual,
        "bhattacharyya": outcome.bhattacharyya,
        "log_correlation": outcome.log_correlation,
        "impulses_lowered": outcome.impulses_lowered.map(|[from, to]| serde_json::json!({"from": from, "to": to})),
        "seconds": outcome.seconds,
        "out": args.out.display().to_string(),
    });
    println!("{line}");
    Ok(())
}
