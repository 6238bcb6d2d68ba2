//! The samples view (the paper's Figure 6): Bridson sampling run a slice at a time (a few
//! milliseconds per frame, so the page never freezes) with its progress, then the samples drawn
//! as spheres of radius r/2 with an orbit camera. A settings change cancels the run in progress;
//! the last finished set stays on screen until the new one is ready.

use super::progress::show_progress;
use crate::gpu::camera::OrbitCamera;
use crate::gpu::samples_pass::{SampleInstance, SamplesPass, SamplesTarget};
use crate::jobs::sampling::SamplingJob;
use crate::sampling::Grid;
use crate::sampling::attributes::with_attributes;
use crate::sampling::poisson::{PoissonParams, SampleError, packing_fraction};
use eframe::egui_wgpu::RenderState;

/// Above this many samples the smallest distance is not searched for live (the search runs in
/// the frame that finishes the set: about 0.1 s for this many in WASM).
const MAX_CHECKED: usize = 100_000;

/// Settings the samples view refused: why, and the settings of the set it keeps showing.
pub struct Refusal {
    pub message: String,
    pub kept: Option<PoissonParams<3>>,
}

/// How the samples view's refusals begin (a message that no longer applies is taken back by it).
pub const REFUSED: &str = "Sampling refused: ";

/// The app's own words for a set over its budget, which the app cannot raise (the CLI's
/// `--max-samples` can): the validation's other refusals as they are.
fn refusal(params: &PoissonParams<3>) -> Option<String> {
    let bound = params.expected_count_bound();
    (bound > params.max_samples as f64).then(|| {
        format!(
            "it would make up to {:.0} samples in this box, more than the app's limit of {}: use a \
             larger r or a smaller box",
            bound, params.max_samples
        )
    })
}

/// A finished sample set and its figures.
pub struct Finished {
    pub params: PoissonParams<3>,
    pub count: usize,
    pub seconds: f64,
    pub packing: f64,
    pub min_distance: Option<f64>,
}

pub struct SamplesView {
    pass: SamplesPass,
    target: SamplesTarget,
    pub texture_id: egui::TextureId,
    pub camera: OrbitCamera,
    job: Option<SamplingJob>,
    pub finished: Option<Finished>,
    /// What the target shows: camera, size and sample set generation.
    drawn: Option<(OrbitCamera, [u32; 2], u64)>,
    generation: u64,
}

impl SamplesView {
    pub fn new(render_state: &RenderState) -> Self {
        let device = &render_state.device;
        let target = SamplesTarget::new(device, 256, 256);
        let texture_id = render_state.renderer.write().register_native_texture(
            device,
            &target.colour_view,
            wgpu::FilterMode::Linear,
        );
        Self {
            pass: SamplesPass::new(device),
            target,
            texture_id,
            camera: OrbitCamera::framing([6.0; 3]),
            job: None,
            finished: None,
            drawn: None,
            generation: 0,
        }
    }

    /// Starts a run when the settings changed, and advances the run by one slice.
    /// Settings that are refused give a message and the settings of the set shown (or being
    /// made), which the app puts back: the sliders never show a set they did not make.
    pub fn advance(
        &mut self,
        render_state: &RenderState,
        params: &PoissonParams<3>,
    ) -> Option<Refusal> {
        let current = self
            .job
            .as_ref()
            .map(|j| &j.params)
            .or(self.finished.as_ref().map(|f| &f.params));
        if current != Some(params) {
            match refusal(params)
                .map_or_else(|| SamplingJob::new(params.clone()), |m| Err(SampleError(m)))
            {
                Ok(job) => self.job = Some(job),
                Err(e) => {
                    let kept = current.cloned();
                    let back = kept
                        .as_ref()
                        .map_or(String::new(), |k| format!("; r stays at {}", k.radius));
                    return Some(Refusal {
                        message: format!("{REFUSED}r = {}: {e}{back}.", params.radius),
                        kept,
                    });
                }
            }
        }
        let points = self.job.as_mut()?.advance()?;
        let job = self.job.take()?;
        self.finish(render_state, &job, &points);
        None
    }

    fn finish(&mut self, render_state: &RenderState, job: &SamplingJob, points: &[[f64; 3]]) {
        let samples = with_attributes(points, job.params.seed as u32);
        let instances: Vec<SampleInstance> = samples
            .iter()
            .map(|s| SampleInstance {
                position: s.position,
                weight: s.weight,
            })
            .collect();
        let size = job.params.max.map(|x| x as f32);
        self.pass.upload(&render_state.device, &instances, size);
        let min_distance = (samples.len() <= MAX_CHECKED)
            .then(|| smallest_distance(&samples, job.params.radius, size))
            .flatten();
        if self
            .finished
            .as_ref()
            .is_none_or(|f| f.params.max != job.params.max)
        {
            self.camera = OrbitCamera::framing(size);
        }
        self.finished = Some(Finished {
            count: points.len(),
            seconds: job.seconds(),
            packing: packing_fraction(&job.params, points.len()),
            min_distance,
            params: job.params.clone(),
        });
        self.generation += 1;
    }

    /// The sampling run in progress, if any.
    pub fn running_job(&self) -> Option<&SamplingJob> {
        self.job.as_ref()
    }

    /// Which finished set the panel's figures describe (a new one when a run finishes).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    pub fn has_drawn(&self) -> bool {
        self.drawn.is_some_and(|(_, _, g)| g > 0)
    }

    /// Orbit input, then the samples drawn into `rect` (re-rendered only when something changed).
    pub fn show(&mut self, ui: &mut egui::Ui, render_state: &RenderState, rect: egui::Rect) {
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        if response.dragged() {
            let delta = response.drag_delta();
            self.camera.yaw -= delta.x * 0.01;
            self.camera.pitch = (self.camera.pitch + delta.y * 0.01).clamp(-1.5, 1.5);
        }
        if response.hover_pos().is_some() {
            let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            self.camera.distance =
                (self.camera.distance / pinch * (-scroll * 0.002).exp()).clamp(1e-4, 1e7);
        }
        if response.double_clicked()
            && let Some(f) = &self.finished
        {
            self.camera = OrbitCamera::framing(f.params.max.map(|x| x as f32));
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
        if [self.target.width, self.target.height] != size {
            self.target = SamplesTarget::new(&render_state.device, size[0], size[1]);
            render_state
                .renderer
                .write()
                .update_egui_texture_from_wgpu_texture(
                    &render_state.device,
                    &self.target.colour_view,
                    wgpu::FilterMode::Linear,
                    self.texture_id,
                );
            self.drawn = None;
        }
        let state = (self.camera, size, self.generation);
        if self.drawn != Some(state) {
            let radius = self
                .finished
                .as_ref()
                .map_or(0.0, |f| f.params.radius as f32 * 0.5);
            self.pass.render(
                &render_state.device,
                &render_state.queue,
                &self.target,
                &self.camera,
                radius,
            );
            self.drawn = Some(state);
        }
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter()
            .image(self.texture_id, rect, uv, egui::Color32::WHITE);
        if let Some(job) = &self.job {
            show_progress(ui, rect, job.progress());
        }
        weight_legend(ui, rect);
    }
}

/// What the spheres' colours mean: each sample's random weight, from −1 (blue) to +1 (orange),
/// as shaders/samples.wgsl mixes them.
fn weight_legend(ui: &egui::Ui, view: egui::Rect) {
    let bar = egui::Rect::from_min_size(
        view.left_bottom() + egui::vec2(12.0, -30.0),
        egui::vec2(120.0, 10.0),
    );
    let painter = ui.painter_at(view);
    painter.rect_filled(
        bar.expand2(egui::vec2(64.0, 12.0))
            .translate(egui::vec2(52.0, -2.0)),
        4.0,
        egui::Color32::from_black_alpha(170),
    );
    let colour = |t: f32| {
        let mix = |a: f32, b: f32| ((a + (b - a) * t).powf(1.0 / 2.2) * 255.0) as u8;
        egui::Color32::from_rgb(mix(0.05, 0.95), mix(0.2, 0.35), mix(0.75, 0.05))
    };
    let steps = 24;
    for i in 0..steps {
        let t = i as f32 / steps as f32;
        let x = bar.left() + bar.width() * t;
        let piece = egui::Rect::from_min_max(
            egui::pos2(x, bar.top()),
            egui::pos2(x + bar.width() / steps as f32 + 0.5, bar.bottom()),
        );
        painter.rect_filled(piece, 0.0, colour(t + 0.5 / steps as f32));
    }
    let font = egui::FontId::proportional(12.0);
    let text = egui::Color32::from_gray(230);
    painter.text(
        bar.left_top() - egui::vec2(0.0, 2.0),
        egui::Align2::LEFT_BOTTOM,
        "sample weight",
        font.clone(),
        text,
    );
    painter.text(
        bar.right_center() + egui::vec2(6.0, 0.0),
        egui::Align2::LEFT_CENTER,
        "−1 … +1",
        font,
        text,
    );
}

/// The smallest distance between two samples (through a grid of cell r: exhaustive).
fn smallest_distance(
    samples: &[crate::sampling::GridSample],
    radius: f64,
    size: [f32; 3],
) -> Option<f64> {
    let grid = Grid::build(samples, [0.0; 3], size, radius as f32).ok()?;
    let mut min = f64::INFINITY;
    for s in &grid.samples {
        grid.query(s.position, (radius * 1.5) as f32, |t| {
            if t.id != s.id {
                let d2: f64 = (0..3)
                    .map(|i| (f64::from(s.position[i]) - f64::from(t.position[i])).powi(2))
                    .sum();
                min = min.min(d2.sqrt());
            }
        });
    }
    min.is_finite().then_some(min)
}
