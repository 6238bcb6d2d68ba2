//! The noise image: the GPU plane pass drawn into an offscreen target the size of the image
//! area, shown by egui as a native texture. Redrawn only when what it shows changes.

use crate::gpu::plane_pass::PlaneFrame;
use crate::gpu::{NoiseTarget, PlanePass};
use crate::noise::plane_tiles::{PlaneImpulses, TileWindow};
use eframe::egui_wgpu::RenderState;

pub struct PlaneView {
    pass: PlanePass,
    pub target: NoiseTarget,
    pub texture_id: egui::TextureId,
    drawn: Option<PlaneFrame>,
    /// Where the last frame drawn took its impulses: the compute pass's window, or why its pixels
    /// made their own.
    pub impulses_path: Option<Result<TileWindow, String>>,
    /// The last reason reported for making per pixel what the setting asked per frame.
    reported: Option<String>,
}

impl PlaneView {
    pub fn new(render_state: &RenderState) -> Self {
        let device = &render_state.device;
        let pass = PlanePass::new(device);
        let target = NoiseTarget::new(device, 256, 256);
        let texture_id = render_state.renderer.write().register_native_texture(
            device,
            &target.colour_view,
            wgpu::FilterMode::Nearest,
        );
        Self {
            pass,
            target,
            texture_id,
            drawn: None,
            impulses_path: None,
            reported: None,
        }
    }

    /// Makes the target `size` physical pixels and draws `frame` into it if it does not show it
    /// already. Returns whether it drew. `stretched`: the target is smaller than the view (dynamic
    /// resolution), so egui samples it smoothly instead of pixel for pixel.
    pub fn update(
        &mut self,
        render_state: &RenderState,
        size: [u32; 2],
        frame: &PlaneFrame,
        stretched: bool,
    ) -> bool {
        let device = &render_state.device;
        let max = device.limits().max_texture_dimension_2d.min(4096);
        let size = [size[0].clamp(16, max), size[1].clamp(16, max)];
        if [self.target.width, self.target.height] != size {
            self.target = NoiseTarget::new(device, size[0], size[1]);
            render_state
                .renderer
                .write()
                .update_egui_texture_from_wgpu_texture(
                    device,
                    &self.target.colour_view,
                    if stretched {
                        wgpu::FilterMode::Linear
                    } else {
                        wgpu::FilterMode::Nearest
                    },
                    self.texture_id,
                );
            self.drawn = None;
        }
        if self.drawn.as_ref() == Some(frame) {
            return false;
        }
        self.impulses_path =
            Some(
                self.pass
                    .tile_window(device, frame, self.target.width, self.target.height),
            );
        self.pass
            .render(device, &render_state.queue, &self.target, frame);
        self.drawn = Some(*frame);
        true
    }

    /// Why the last frame made per pixel the impulses the setting asked per frame, when the
    /// reason is new (so the user hears it once, not every frame).
    pub fn new_fallback(&mut self, frame: &PlaneFrame) -> Option<String> {
        let why = match (&self.impulses_path, frame.impulses) {
            (Some(Err(why)), PlaneImpulses::PerFrame) => Some(why.clone()),
            _ => None,
        };
        if why == self.reported {
            return None;
        }
        self.reported = why.clone();
        why.map(|w| format!("plane_impulses=per-frame: the impulses are made per pixel: {w}"))
    }

    pub fn has_drawn(&self) -> bool {
        self.drawn.is_some()
    }
}
