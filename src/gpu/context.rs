//! A headless device for the CLI, the benchmark and the tests (native only; the app uses
//! eframe's). `WGPU_BACKEND=vulkan WGPU_ADAPTER_NAME=llvmpipe` picks the software adapter.

use super::plane_pass::PlaneFrame;
use super::readback::to_f32;
use super::{ErrorLog, NoiseTarget, PlanePass, Readback};

pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    pub errors: ErrorLog,
}

impl GpuContext {
    /// The adapter named by the environment, else the default one.
    pub fn new_headless() -> Result<Self, String> {
        pollster::block_on(async {
            let instance = wgpu::Instance::new(
                wgpu::InstanceDescriptor::new_without_display_handle_from_env(),
            );
            let adapter = wgpu::util::initialize_adapter_from_env_or_default(&instance, None)
                .await
                .map_err(|e| format!("no GPU adapter found ({e}); on Debian, apt-get install mesa-vulkan-drivers libvulkan1 gives the lavapipe software adapter"))?;
            let info = adapter.get_info();
            let (device, queue) = adapter
                .request_device(&wgpu::DeviceDescriptor {
                    label: Some("gabor-lab headless"),
                    // WebGPU's defaults, as a browser's device has them.
                    required_limits: wgpu::Limits::default().using_resolution(adapter.limits()),
                    ..Default::default()
                })
                .await
                .map_err(|e| format!("could not open the GPU device: {e}"))?;
            let errors = ErrorLog::attach(&device);
            Ok(Self {
                device,
                queue,
                info,
                errors,
            })
        })
    }

    /// Fails with every wgpu error logged since the last check.
    pub fn check_errors(&self) -> Result<(), String> {
        let errors = self.errors.take();
        if errors.is_empty() {
            Ok(())
        } else {
            Err(format!("wgpu errors: {}", errors.join("; ")))
        }
    }

    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.info.name, self.info.backend, self.info.device_type
        )
    }
}

/// One plane image, blocking: the raw values and the sRGB colours (RGBA8), row-major.
pub struct PlaneImage {
    pub width: u32,
    pub height: u32,
    pub raw: Vec<f32>,
    pub rgba: Vec<u8>,
}

impl GpuContext {
    /// Renders `frame` at width × height and reads both targets back.
    pub fn render_plane(
        &self,
        pass: &PlanePass,
        frame: &PlaneFrame,
        width: u32,
        height: u32,
    ) -> Result<PlaneImage, String> {
        let target = NoiseTarget::new(&self.device, width, height);
        pass.render(&self.device, &self.queue, &target, frame);
        let raw = Readback::start(&self.device, &self.queue, &target.raw).wait(&self.device)?;
        let rgba = Readback::start(&self.device, &self.queue, &target.colour).wait(&self.device)?;
        self.check_errors()?;
        Ok(PlaneImage {
            width: target.width,
            height: target.height,
            raw: to_f32(&raw),
            rgba,
        })
    }
}

impl GpuContext {
    /// Renders a surface frame at width × height (the pass holds the mesh and the samples) and
    /// reads both targets back; raw values are NaN where no surface is hit.
    pub fn render_surface(
        &self,
        pass: &super::surface_pass::SurfacePass,
        frame: &super::surface_pass::SurfaceFrame,
        width: u32,
        height: u32,
    ) -> Result<PlaneImage, String> {
        let target = super::surface_pass::SurfaceTarget::new(&self.device, width, height);
        pass.render(&self.device, &self.queue, &target, frame);
        let raw =
            Readback::start(&self.device, &self.queue, &target.noise.raw).wait(&self.device)?;
        let rgba =
            Readback::start(&self.device, &self.queue, &target.noise.colour).wait(&self.device)?;
        self.check_errors()?;
        Ok(PlaneImage {
            width: target.noise.width,
            height: target.noise.height,
            raw: to_f32(&raw),
            rgba,
        })
    }
}
