//! One GPU device for the whole test process: lavapipe compiles each pipeline on the CPU, so a
//! device made per test paid the instance, the adapter and the first pipelines again each time.
//! The tests run on parallel threads over it (a wgpu device is shared across threads); each
//! still checks that no wgpu error was logged (`GpuContext::check_errors`).

use std::sync::OnceLock;

use gabor_lab::gpu::context::GpuContext;

/// The process's GPU context: the adapter `WGPU_BACKEND` / `WGPU_ADAPTER_NAME` name (lavapipe in
/// `scripts/test.sh`).
pub fn gpu() -> &'static GpuContext {
    static CONTEXT: OnceLock<GpuContext> = OnceLock::new();
    CONTEXT.get_or_init(|| {
        let ctx = GpuContext::new_headless()
            .expect("a GPU adapter (lavapipe: apt-get install mesa-vulkan-drivers libvulkan1)");
        eprintln!("adapter: {}", ctx.describe());
        ctx
    })
}
