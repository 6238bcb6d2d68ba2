//! Pure math of the noise, with no GPU and no UI: the CPU reference the shaders are tested
//! against, the analytic statistics, and the measured spectrum.

pub mod bump;
pub mod colormap;
pub mod kernel;
pub mod kernel_gradient;
pub mod lobes;
pub mod params;
pub mod plane;
pub mod plane_light;
pub mod plane_lobes;
pub mod plane_tiles;
pub mod prng;
pub mod spectrum;
pub mod stats;
pub mod surface;

pub use colormap::Colormap;
pub use params::{Kernel, ParamError, Params, Truncation};
pub use plane::{PlaneNoise, View};
