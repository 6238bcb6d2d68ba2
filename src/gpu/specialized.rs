//! One pipeline per kernel, each compiled with its kernel fixed (the WGSL override
//! `SPECIALIZED_KERNEL`, noise.wgsl `kernel_is`), made when first drawn. A shader that picks its
//! kernel from a uniform keeps every kernel's branch in its impulse loops, and software renderers
//! (lavapipe, SwiftShader) run both sides of a branch they cannot prove uniform: the plane's
//! 1024² frame took 1.34 s with the branches and 0.76 s with the kernel fixed (`gabor-lab bench`).

use crate::noise::Kernel;
use std::sync::OnceLock;

/// The override constant's name and its value for `kernel`.
pub fn kernel_constant(kernel: Kernel) -> (&'static str, f64) {
    ("SPECIALIZED_KERNEL", f64::from(kernel.id()))
}

/// A value (a pipeline) per kernel, made by the caller when first asked for.
pub struct PerKernel<T> {
    made: [OnceLock<T>; 4],
}

impl<T> Default for PerKernel<T> {
    fn default() -> Self {
        Self {
            made: std::array::from_fn(|_| OnceLock::new()),
        }
    }
}

impl<T> PerKernel<T> {
    /// The value for `kernel`, made by `make` the first time.
    pub fn get(&self, kernel: Kernel, make: impl FnOnce() -> T) -> &T {
        self.made[kernel.id() as usize].get_or_init(make)
    }
}

// Every kernel has its slot.
const _: () = assert!(Kernel::ALL.len() == 4);
