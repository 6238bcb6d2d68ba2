//! Bridson Poisson-disk sampling (the paper's section 3.1) and the uniform grid that finds the
//! samples near a point. No GPU, no UI.

pub mod attributes;
pub mod grid;
pub mod poisson;
pub mod rng;
pub mod strategy;

pub use grid::{Grid, GridSample};
pub use poisson::{PoissonParams, PoissonSampler, SampleError, Strategy};
