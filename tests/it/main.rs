//! The integration tests, in one binary (one link of the whole dependency graph instead of one
//! per file, and one GPU device for all: tests/common/gpu.rs). Each module is named by what it
//! tests; `cargo test --test it plane::` runs one part. The fuzzers (tests/fuzz/) and the
//! desktop window's self-test (tests/desktop.rs) are binaries of their own.

#[path = "../common/mod.rs"]
mod common;

mod cli;
mod gpu;
mod hostile;
mod mesh;
mod plane;
mod sampling;
mod self_contained;
mod surface;
mod ui_glyphs;
