//! The surface view: setup-free noise on a mesh (the paper's section 3) with an orbit camera.
//! The samples come from a time-sliced Bridson run (with its progress bar); the mesh from the
//! built-in shapes or a glTF file. Bad files and refused settings leave the last good state.

use super::sampling_job::{SamplingJob, show_progress};
use super::state::AppState;
use crate::gpu::camera::OrbitCamera;
use crate::gpu::surface_pass::{SurfaceFrame, SurfacePass, SurfaceTarget};
use crate::mesh::Mesh;
use crate::noise::Params;
use crate::noise::kernel::support_radius;
use crate::noise::surface::{
    Falloff, OBJECT_SIZE, SurfaceNoise, SurfaceSamples, sampler_params, surface_variance,
};
use crate::sampling::PoissonParams;
use eframe::egui_wgpu::RenderState;

pub struct SurfaceView {
    pass: SurfacePass,
    pub target: SurfaceTarget,
    pub texture_id: egui::TextureId,
    /// The name of the mesh on the GPU, and its triangle count.
    pub mesh: Option<(String, usize)>,
    job: Option<SamplingJob>,
    /// The sample set on the GPU: its parameters and density.
    samples: Option<(PoissonParams<3>, f64, usize)>,
    refused: Option<PoissonParams<3>>,
    /// σ for the current (params, falloff, density).
    sigma: Option<(Params, Falloff, f64, f64)>,
    /// The sampler's parameters for (params, falloff): derived once, not every frame (the density
    /// integrates the falloff).
    sampler: Option<(Params, Falloff, PoissonParams<3>)>,
    drawn: Option<(SurfaceFrame, [u32; 2], u64)>,
    generation: u64,
}

impl SurfaceView {
    pub fn new(render_state: &RenderState) -> Self {
        let device = &render_state.device;
        let target = SurfaceTarget::new(device, 256, 256);
        let texture_id = render_state.renderer.write().register_native_texture(
            device,
            &target.noise.colour_view,
            wgpu::FilterMode::Linear,
        );
        Self {
            pass: SurfacePass::new(device),
            target,
            texture_id,
            mesh: None,
            job: None,
            samples: None,
            refused: None,
            sigma: None,
            sampler: None,
            drawn: None,
            generation: 0,
        }
    }

    /// Puts `mesh` on the GPU, scaled to the object size (after validating it).
    pub fn set_mesh(
        &mut self,
        render_state: &RenderState,
        name: &str,
        mesh: Mesh,
    ) -> Result<(), String> {
        mesh.validate().map_err(|e| e.to_string())?;
        let mesh = mesh.normalized(OBJECT_SIZE);
        self.pass.set_mesh(&render_state.device, &mesh);
        self.mesh = Some((name.to_string(), mesh.triangle_count()));
        self.generation += 1;
        Ok(())
    }

    /// Loads the built-in mesh the state names (if it is not the one shown), restarts the sampler
    /// when its parameters changed, and advances it one slice. Returns messages for the user.
    pub fn advance(&mut self, render_state: &RenderState, state: &AppState) -> Vec<String> {
        let mut messages = Vec::new();
        let wanted = &state.surface.mesh;
        let shown = self.mesh.as_ref().map(|(n, _)| n.as_str());
        if shown != Some(wanted.as_str()) && crate::mesh::BUILTIN_NAMES.contains(&wanted.as_str()) {
            match crate::mesh::builtin(wanted) {
                Ok(mesh) => messages.extend(self.set_mesh(render_state, wanted, mesh).err()),
                Err(e) => messages.push(format!("mesh {wanted}: {e}")),
            }
        }
        let falloff = state.surface.falloff;
        if !self
            .sampler
            .as_ref()
            .is_some_and(|(p, f, _)| *p == state.params && *f == falloff)
        {
            self.sampler = Some((
                state.params.clone(),
                falloff,
                sampler_params(&state.params, falloff),
            ));
        }
        let params = self
            .sampler
            .as_ref()
            .map(|s| s.2.clone())
            .expect("set above");
        let current = self
            .job
            .as_ref()
            .map(|j| &j.params)
            .or(self.samples.as_ref().map(|s| &s.0));
        if current != Some(&params) && self.refused.as_ref() != Some(&params) {
            match SamplingJob::new(params.clone()) {
                Ok(job) => self.job = Some(job),
                Err(e) => {
                    self.refused = Some(params);
                    messages.push(format!("Sampling refused: {e}"));
                }
            }
        }
        if let Some(points) = self.job.as_mut().and_then(SamplingJob::advance) {
            let job = self.job.take().expect("a job in progress");
            let kernel_radius = support_radius(state.params.a);
            let uploaded =
                SurfaceSamples::new(&job.params, &points, state.params.seed, kernel_radius)
                    .and_then(|s| {
                        self.pass
                            .set_samples(&render_state.device, &render_state.queue, &s.grid)
                            .map(|()| s.density)
                    });
            match uploaded {
                Ok(density) => {
                    self.samples = Some((job.params, density, points.len()));
                    self.generation += 1;
                }
                Err(e) => {
                    self.refused = Some(job.params);
                    messages.push(format!("The samples cannot be used: {e}"));
                }
            }
        }
        messages
    }

    /// The sampling run in progress, if any.
    pub fn running_job(&self) -> Option<&SamplingJob> {
        self.job.as_ref()
    }

    pub fn has_drawn(&self) -> bool {
        self.pass.is_ready() && self.drawn.is_some()
    }

    /// (count, density) of the sample set shown.
    pub fn sample_figures(&self) -> Option<(usize, f64)> {
        self.samples
            .as_ref()
            .map(|(_, density, count)| (*count, *density))
    }

    fn three_sigma(&mut self, params: &Params, falloff: Falloff) -> f32 {
        let density = self.samples.as_ref().map_or(1e-3, |s| s.1);
        let fresh = self
            .sigma
            .as_ref()
            .is_some_and(|(p, f, d, _)| p == params && *f == falloff && *d == density);
        if !fresh {
            let sigma = surface_variance(params, falloff, density).sqrt();
            self.sigma = Some((params.clone(), falloff, density, sigma));
        }
        (3.0 * self.sigma.as_ref().map_or(1.0, |s| s.3)) as f32
    }

    /// What the view shows for `state`.
    pub fn frame_for(&mut self, state: &AppState) -> SurfaceFrame {
        SurfaceFrame {
            noise: SurfaceNoise::new(
                &state.params,
                state.surface.falloff,
                state.surface.direction,
            ),
            camera: OrbitCamera::around_origin(state.surface.camera),
            three_sigma: self.three_sigma(&state.params, state.surface.falloff),
            colormap: state.colormap,
            // Dots a third of the sample spacing wide.
            show_samples: state.surface.show_samples.then(|| {
                self.samples
                    .as_ref()
                    .map_or(1.0, |s| s.0.radius as f32 / 3.0)
            }),
            compare: state.compare,
        }
    }

    /// Orbit input (into the state's camera), then the surface drawn into `rect`.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        render_state: &RenderState,
        rect: egui::Rect,
        state: &mut AppState,
    ) {
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let camera = &mut state.surface.camera;
        if response.dragged() {
            let delta = response.drag_delta();
            camera[0] -= delta.x * 0.01;
            camera[1] = (camera[1] + delta.y * 0.01).clamp(-1.5, 1.5);
        }
        if response.hover_pos().is_some() {
            let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            camera[2] = (camera[2] / pinch * (-scroll * 0.002).exp()).clamp(1.0, 1e5);
        }
        if response.double_clicked() {
            *camera = super::state::DEFAULT_CAMERA;
        }
        let ppp = ui.ctx().pixels_per_point();
        let max = render_state
            .device
            .limits()
            .max_texture_dimension_2d
            .min(4096);
        let size = [
            ((rect.width() * ppp) as u32).clamp(16, max),
            ((rect.height() * ppp) as u32).clamp(16, max),
        ];
        if [self.target.noise.width, self.target.noise.height] != size {
            self.target = SurfaceTarget::new(&render_state.device, size[0], size[1]);
            render_state
                .renderer
                .write()
                .update_egui_texture_from_wgpu_texture(
                    &render_state.device,
                    &self.target.noise.colour_view,
                    wgpu::FilterMode::Linear,
                    self.texture_id,
                );
            self.drawn = None;
        }
        let frame = self.frame_for(state);
        let key = (frame, size, self.generation);
        if self.pass.is_ready() && self.drawn != Some(key) {
            self.pass.render(
                &render_state.device,
                &render_state.queue,
                &self.target,
                &frame,
            );
            self.drawn = Some(key);
        }
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter()
            .image(self.texture_id, rect, uv, egui::Color32::WHITE);
        if state.compare {
            super::shared::compare_divider(ui, rect);
        }
        if let Some(job) = &self.job {
            show_progress(ui, rect, job.progress());
        }
    }
}
