//! Bridson's Poisson-disk sampler and its grid (`poisson`), and the sampler's arithmetic at
//! extreme floats (`extreme_floats`).

mod extreme_floats;
mod poisson;
