//! Everything that talks to wgpu (and nothing that talks to egui): the device, the shaders, the
//! offscreen noise target, the plane pass and the read-back. The window, the browser, the CLI
//! and the tests all render through these same passes.

pub mod camera;
#[cfg(not(target_arch = "wasm32"))]
pub mod context;
pub mod errors;
pub mod impulse_tiles;
pub mod kernel_uniform;
pub mod plane_pass;
pub mod readback;
pub mod sample_buffers;
pub mod samples_pass;
pub mod shaders;
pub mod specialized;
pub mod surface_mesh;
pub mod surface_pass;
pub mod target;
pub mod uniform;

pub use errors::ErrorLog;
pub use plane_pass::PlanePass;
pub use readback::Readback;
pub use target::NoiseTarget;
