//! gabor-lab: an interactive laboratory for procedural Gabor noise.
//!
//! Implements "Setup-free Procedural Surface Noise" on top of Lagae et al. 2009's sparse Gabor
//! convolution. One crate, built natively (desktop app, CLI, tests) and for the browser.

pub mod app; // egui only: panels, sliders, presets, state <-> URL
#[cfg(not(target_arch = "wasm32"))]
pub mod bench_evolution; // the evolving surface's and the lookup's benchmark
#[cfg(not(target_arch = "wasm32"))]
pub mod bench_filtering; // the filtering benchmark: frame-time ratios side by side
#[cfg(not(target_arch = "wasm32"))]
pub mod cli; // the command line: render, bench
#[cfg(not(target_arch = "wasm32"))]
pub mod desktop; // the native window
pub mod example; // noise by example: an exemplar's Welch spectrum fitted by lobes
pub mod gpu; // wgpu only: device, shaders, offscreen target, passes, read-back
pub mod jobs; // work off the frame: sampling runs, model files, the page's worker
pub mod mesh; // triangle meshes: built-in shapes, glTF loading, normals, bounds
pub mod noise; // pure math: kernels, the 2D noise, analytic statistics, spectra
pub mod sampling; // Bridson Poisson-disk sampling and the lookup grid
#[cfg(target_arch = "wasm32")]
pub mod web; // the browser entry and window.gaborLab's API
