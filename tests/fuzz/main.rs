//! Mutation fuzzing on stable Rust, for the doors that take untrusted bytes: the glTF/GLB loader,
//! the URL query, and the CLI's `--params` JSON.
//!
//! Each harness mutates real inputs (byte flips, truncation, splicing, and JSON-aware changes:
//! numbers made huge, negative or fractional, counts inflated, uris made hostile, arrays
//! duplicated) with the crate's own SplitMix64, and asserts for every input: no panic
//! (`catch_unwind`), an answer within a time bound, and a valid result (`Mesh::validate`, a query
//! that round-trips, parameters that validate). A run is bounded for CI; more cases on demand:
//!
//! ```text
//! GABOR_FUZZ_CASES=200000 cargo test --test fuzz -- --nocapture
//! GABOR_FUZZ_SEED=7 cargo test --test fuzz -- --nocapture     # another sequence of inputs
//! ```
//!
//! `GABOR_FUZZ_CASES` is the number of inputs per harness. A failing input is written to
//! target/tmp/fuzz-failures/ and named in the failure message; each harness's slowest input is
//! kept there too.

#[path = "../common/mod.rs"]
mod common;
mod models;
mod mutate;
mod params;
mod query;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use gabor_lab::app::state::{AppState, DISPLAY_NAMES};
use gabor_lab::mesh::gltf_load::load_gltf;
use gabor_lab::noise::params::NAMES;
use gabor_lab::sampling::rng::SplitMix64;
use serde_json::Value;

/// The harnesses run one at a time, so that each one's time and peak memory are its own.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Inputs per harness: `GABOR_FUZZ_CASES`, else `default` (sized for about a minute in all on two
/// cores in the dev profile: 200 000 models, 400 000 queries, 1 000 000 parameter files).
fn cases(default: usize) -> usize {
    std::env::var("GABOR_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// The generator's seed: `GABOR_FUZZ_SEED`, else a fixed one, so CI sees the same inputs.
fn seed() -> u64 {
    std::env::var("GABOR_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x0067_6162_6f72)
}

/// Random choices on top of SplitMix64.
struct Rng(SplitMix64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { self.0.below(n) }
    }

    fn chance(&mut self, p: f64) -> bool {
        self.0.next_f64() < p
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

// ---------------------------------------------------------------------------------------------
// The engine

/// What a harness made of one input that is not a failure.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Verdict {
    /// Accepted, and the result checked out (a valid mesh, a round trip, valid parameters).
    Accepted,
    /// Refused with a message.
    Refused,
}

/// What a harness checks about one input: Err(why) is a failure (a panic is one too).
type Check<'a> = dyn Fn(&[u8]) -> Result<Verdict, String> + 'a;

/// How a harness makes one input from its seeds.
type Mutate<'a> = dyn Fn(&mut Rng, &[Vec<u8>]) -> Vec<u8> + 'a;

/// Runs `count` mutated inputs through `check`; fails on a panic, an Err or a slow answer, after
/// saving the input. Prints executions, verdicts, the slowest input and the peak memory.
fn run(
    name: &str,
    seeds: &[Vec<u8>],
    count: usize,
    bound: Duration,
    mutate: &Mutate,
    check: &Check,
) {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    reset_peak_memory();
    let mut rng = Rng(SplitMix64::new(seed() ^ name.len() as u64));
    let started = Instant::now();
    let mut slowest = (Duration::ZERO, Vec::new());
    let mut verdicts = std::collections::BTreeMap::new();
    // The seeds themselves first, then mutants.
    for i in 0..seeds.len() + count {
        let input = match seeds.get(i) {
            Some(seed) => seed.clone(),
            None => mutate(&mut rng, seeds),
        };
        let began = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| check(&input)));
        let time = began.elapsed();
        if time > slowest.0 {
            slowest = (time, input.clone());
        }
        let failure = match outcome {
            Err(_) => Some("panicked".to_string()),
            Ok(Err(why)) => Some(why),
            Ok(Ok(_)) if time > bound => Some(format!("took {time:?}, over {bound:?}")),
            Ok(Ok(verdict)) => {
                *verdicts.entry(verdict).or_insert(0usize) += 1;
                None
            }
        };
        if let Some(why) = failure {
            let saved = save_failure(name, i, &input);
            panic!("{name} input {i} ({}): {why}", saved.display());
        }
    }
    let total = started.elapsed().as_secs_f64();
    let kept = save_input(&format!("{name}-slowest.bin"), &slowest.1);
    println!(
        "fuzz {name}: {} executions in {total:.1} s ({:.0}/s), slowest {:.1} ms ({} bytes, kept in \
         {}), peak memory {}; {verdicts:?}",
        seeds.len() + count,
        (seeds.len() + count) as f64 / total,
        slowest.0.as_secs_f64() * 1e3,
        slowest.1.len(),
        kept.display(),
        peak_memory().map_or("unknown".to_string(), |kb| format!("{} MB", kb / 1000)),
    );
    // A harness whose inputs are all refused tests nothing past the parser.
    assert!(
        verdicts
            .get(&Verdict::Accepted)
            .is_some_and(|&n| n > count / 100),
        "{name}: too few inputs accepted: {verdicts:?}"
    );
}

/// Where a failing input is kept, to replay it.
fn save_failure(name: &str, i: usize, input: &[u8]) -> PathBuf {
    save_input(&format!("{name}-{}-{i}.bin", seed()), input)
}

/// Writes an input to target/tmp/fuzz-failures/ (best effort: the run's verdict matters more).
fn save_input(file: &str, input: &[u8]) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join(file);
    let _ = std::fs::write(&path, input);
    path
}

/// Resets the process's peak resident memory (Linux: writing 5 to clear_refs).
fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The process's peak resident memory in kB (VmHWM), where the system says.
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
