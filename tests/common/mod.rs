//! What the test binaries share: the command line (`cli`), the test data in the repository
//! (`data`), one GPU device per test process (`gpu`), the surface probe (`probe`) and fresh
//! temporary folders.

#![allow(dead_code)]

pub mod cli;
pub mod data;
pub mod differences;
pub mod fragments;
pub mod gpu;
pub mod probe;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A fresh, empty folder under cargo's temporary folder inside target/, named by `test`, this
/// process and a count, so that no two calls (parallel tests, runs) ever share one.
pub fn temp_dir(test: &str) -> PathBuf {
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, Ordering::Relaxed);
    let dir =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{test}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
