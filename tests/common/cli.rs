//! The command line as the tests run it: the binary, a run that must succeed, the raw f32 files
//! `render --raw` writes, and the largest difference of two images.

use std::path::Path;
use std::process::{Command, Output};

/// The gabor-lab binary of this build.
pub fn gabor_lab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gabor-lab"))
}

/// Runs `command` and returns its output, failing the test with its stderr if it failed.
pub fn succeeds(command: &mut Command) -> Output {
    let out = command.output().expect("the command runs");
    assert!(
        out.status.success(),
        "{:?}: {}",
        command,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The values of a raw file as `render --raw` writes them: little-endian f32, row-major.
pub fn read_f32(path: &Path) -> Vec<f32> {
    std::fs::read(path)
        .unwrap()
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

/// max |a_k − b_k|.
pub fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max)
}
