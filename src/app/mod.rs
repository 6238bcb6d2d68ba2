//! The app (egui only, no pipelines of its own): the panel, the noise image, the spectrum, and
//! the wiring between the state, the GPU passes and the read-backs.

mod background;
pub mod distortion_figures;
mod example_view;
mod files;
pub mod fonts;
mod gpu_pace;
mod overlays;
pub mod panel;
mod panel_layout;
pub mod plane_view;
pub mod presets;
pub mod progress;
mod readbacks;
pub mod resolution;
pub mod samples_view;
pub mod save;
pub mod shared;
pub mod spectrum_edit;
pub mod spectrum_view;
pub mod state;
pub mod surface_view;

use crate::gpu::Readback;
use crate::gpu::plane_pass::PlaneFrame;
use crate::gpu::readback::to_f32;
use crate::jobs::mesh::MeshFile;
use crate::noise::{Params, PlaneNoise, kernel, plane, spectrum, stats};
use eframe::egui_wgpu::RenderState;
#[cfg(not(target_arch = "wasm32"))]
pub(crate) use files::queue_file;
use files::{take_dropped_file, toggle_fullscreen};
use plane_view::PlaneView;
use readbacks::Purpose;
use samples_view::SamplesView;
use shared::{Pixels, SharedHandle};
use spectrum_view::SpectrumView;
use state::{AppState, Controls, Mode, ZOOM_RANGE};
use surface_view::SurfaceView;

/// Derived values that only change with the parameters (σ by quadrature is ~65 k evaluations).
struct Analytic {
    params: Params,
    noise: PlaneNoise,
    sigma_formula: f64,
    sigma_truncated: f64,
}

impl Analytic {
    fn new(params: &Params) -> Self {
        Self {
            params: params.clone(),
            noise: PlaneNoise::new(params),
            sigma_formula: stats::variance_formula(params).sqrt(),
            sigma_truncated: stats::variance_truncated(params).sqrt(),
        }
    }
}

pub struct GaborApp {
    shared: SharedHandle,
    render_state: Option<RenderState>,
    plane: Option<PlaneView>,
    samples: Option<SamplesView>,
    surface: Option<SurfaceView>,
    spectrum: SpectrumView,
    analytic: Analytic,
    readbacks: Vec<(Purpose, Readback)>,
    /// The frame drawn last, whose spectrum is wanted.
    spectrum_wanted: Option<PlaneFrame>,
    /// Whether the side panel is open (decided on the first frame from `controls` and the width).
    panel_open: Option<bool>,
    /// The view's top-right corner, where its buttons go.
    view_corner: egui::Pos2,
    /// Dynamic resolution: the scale the views draw at while they change.
    resolution: resolution::Resolution,
    /// Whether the last frame's state differed from the one before (a drag, a slider, the
    /// metaballs' time), and whether that frame drew the view.
    changed_last_frame: bool,
    drew_view: bool,
    /// One view draw on the GPU at a time, and its measured time there.
    pace: gpu_pace::GpuPace,
    /// The time between the last two frames where the view was drawn.
    frame_seconds: Option<f64>,
    /// What the panel showed of the background work at the end of the last frame.
    background: Option<background::BackgroundKey>,
    /// The mode the last frame showed.
    last_mode: Option<Mode>,
    /// Noise by example: the fit running, and the inset of the last.
    example: example_view::ExampleView,
}

impl GaborApp {
    pub fn new(cc: &eframe::CreationContext<'_>, shared: SharedHandle) -> Self {
        let render_state = cc.wgpu_render_state.clone();
        cc.egui_ctx.set_fonts(fonts::definitions());
        {
            let mut s = shared.borrow_mut();
            s.egui_ctx = Some(cc.egui_ctx.clone());
            match &render_state {
                Some(rs) => {
                    s.backend = backend_name(rs.adapter.get_info().backend);
                }
                None => {
                    s.report("No GPU renderer: this app needs WebGPU, WebGL2 or a native GPU API.")
                }
            }
        }
        shared.borrow_mut().gpu_errors = render_state.as_ref().map(|rs| {
            let ctx = cc.egui_ctx.clone();
            crate::gpu::ErrorLog::attach_with(&rs.device, move || ctx.request_repaint())
        });
        let plane = render_state.as_ref().map(PlaneView::new);
        let samples = render_state.as_ref().map(SamplesView::new);
        // The surface pass keeps its samples in storage buffers, or in data textures where the
        // device has no storage buffers (WebGL2).
        let surface = render_state.as_ref().map(SurfaceView::new);
        let analytic = Analytic::new(&shared.borrow().state.params);
        Self {
            shared,
            render_state,
            plane,
            samples,
            surface,
            spectrum: SpectrumView::default(),
            analytic,
            readbacks: Vec::new(),
            spectrum_wanted: None,
            panel_open: None,
            view_corner: egui::Pos2::ZERO,
            resolution: resolution::Resolution::default(),
            changed_last_frame: false,
            drew_view: false,
            pace: gpu_pace::GpuPace::default(),
            frame_seconds: None,
            background: None,
            last_mode: None,
            example: example_view::ExampleView::default(),
        }
    }

    fn frame_for(&mut self, state: &AppState, pixels_per_point: f32) -> PlaneFrame {
        if self.analytic.params != state.params {
            self.analytic = Analytic::new(&state.params);
        }
        PlaneFrame {
            noise: self.analytic.noise,
            view: state.view_at(pixels_per_point),
            three_sigma: (3.0 * self.analytic.sigma_truncated) as f32,
            colormap: state.colormap,
            compare: state.compare,
            impulses: state.plane_impulses,
        }
    }

    /// Drag to pan, scroll or pinch to zoom about the pointer, double-click to reset. All in CSS
    /// pixels (points), as the zoom is. The raw scroll, not egui's smoothed one, so nothing keeps
    /// moving after a reset.
    fn handle_view_input(ui: &egui::Ui, response: &egui::Response, state: &mut AppState) {
        if response.double_clicked() {
            state.zoom = 1.0;
            state.pan_x = 0.0;
            state.pan_y = 0.0;
            return;
        }
        if response.dragged() {
            let delta = response.drag_delta() / state.zoom;
            state.pan_x -= f64::from(delta.x);
            state.pan_y -= f64::from(delta.y);
        }
        if let Some(pointer) = response.hover_pos() {
            let (scroll, pinch) = ui.input(|i| (raw_scroll(i), i.zoom_delta()));
            let factor = pinch * (scroll * 0.003).exp();
            if factor != 1.0 {
                let local = pointer - response.rect.min;
                let wanted = state.zoom * factor;
                let new_zoom = wanted.clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
                if new_zoom != wanted {
                    let now = ui.input(|i| i.time);
                    ui.data_mut(|d| d.insert_temp(egui::Id::unique("zoom limit"), now));
                }
                // Keep the plane point under the pointer where it is.
                state.pan_x += f64::from(local.x / state.zoom - local.x / new_zoom);
                state.pan_y += f64::from(local.y / state.zoom - local.y / new_zoom);
                state.zoom = new_zoom;
            }
        }
    }
}

impl GaborApp {
    /// The spectrum on the right, the noise image in the middle.
    /// The plane drawn at `scale` of the view's resolution (dynamic resolution).
    fn plane_ui(
        &mut self,
        ui: &mut egui::Ui,
        rs: &RenderState,
        state: &mut AppState,
        (scale, may_draw): (f32, bool),
    ) {
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                // On whole screen pixels, so that each target pixel is one screen pixel.
                let rect = view_rect(ui);
                let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
                Self::handle_view_input(ui, &response, state);
                // Target pixels per point: fewer at a lower scale, each covering more of the
                // plane (and filtered as such).
                let ppp = ui.ctx().pixels_per_point() * scale;
                let size = [
                    (rect.width() * ppp).round() as u32,
                    (rect.height() * ppp).round() as u32,
                ];
                let frame = self.frame_for(state, ppp);
                if let Some(plane) = &mut self.plane {
                    // While its last draw is still on the GPU the view shows that one.
                    if may_draw && plane.update(rs, size, &frame, scale < 1.0) {
                        self.spectrum_wanted = Some(frame);
                        self.drew_view = true;
                    }
                    if let Some(note) = plane.new_fallback(&frame) {
                        self.shared.borrow_mut().report(note);
                    }
                    let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                    ui.painter()
                        .image(plane.texture_id, rect, uv, egui::Color32::WHITE);
                    if state.compare {
                        shared::compare_divider(ui, rect, state.params.filtering);
                    }
                }
                if state.spectrum {
                    self.spectrum_inset(ui, rect, state);
                }
                self.example.show(ui, rect);
                overlays::zoom_limit_note(ui, rect);
            });
    }

    /// Destroys the GPU device, as a driver reset would: the loss path's test hook.
    pub fn lose_device(&mut self) {
        if let Some(rs) = &self.render_state {
            rs.device.destroy();
            // Natively the loss is reported once the queue has emptied: wait for it now.
            #[cfg(not(target_arch = "wasm32"))]
            let _ = rs.device.poll(wgpu::PollType::wait_indefinitely());
        }
    }

    /// Makes the device report a validation error (a buffer both mappable for reading and a
    /// vertex buffer, which WebGPU forbids): the error path's test hook.
    pub fn provoke_gpu_error(&mut self) {
        if let Some(rs) = &self.render_state {
            let _ = rs.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("provoked error (test)"),
                size: 16,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::VERTEX,
                mapped_at_creation: false,
            });
        }
        // The browser sends the call to the GPU process (which finds the error) with a frame's.
        self.shared.borrow().request_repaint();
    }

    /// Whether a model file is on its way (queued, loading, or uploading).
    pub fn mesh_loading(&self) -> bool {
        self.shared.borrow().pending_mesh.is_some()
            || self.surface.as_ref().is_some_and(|s| s.loading().is_some())
    }

    /// The file the surface shows (loaded again by a new instance after a device loss).
    pub fn shown_file(&self) -> Option<&MeshFile> {
        self.surface.as_ref().and_then(SurfaceView::shown_file)
    }

    /// Shows the device's errors in the messages (de-duplicated there, a bounded number per
    /// frame), and says so once the device is lost; returns whether it is (nothing can be drawn
    /// then). A lost device starts the app again with the same settings on a new one: the page
    /// makes a new instance on the same canvas (web/gabor-lab.js), the desktop a new window
    /// process (desktop/mod.rs), each loading the file shown again.
    fn report_gpu_errors(&mut self) -> bool {
        let mut shared = self.shared.borrow_mut();
        let Some(log) = shared.gpu_errors.clone() else {
            return false;
        };
        for error in log.take() {
            shared.report(format!(
                "GPU error: {}",
                crate::gpu::errors::summary(&error)
            ));
        }
        let Some(reason) = log.lost() else {
            return false;
        };
        if shared.device_lost.is_none() {
            shared.report(format!(
                "The GPU device was lost ({reason}): starting again with the same settings."
            ));
            shared.device_lost = Some(reason);
        }
        true
    }

    /// Runs the evolving surface's time while it plays (a frame's step at most 0.1 s, so a slow
    /// frame does not jump), wrapped to one period: the motion repeats, and a link holds a short time.
    fn play_evolution(ctx: &egui::Context, state: &mut AppState) {
        let surface = &mut state.surface;
        if !(surface.play && crate::mesh::evolves(&surface.mesh)) {
            return;
        }
        let dt = f64::from(ctx.input(|i| i.unstable_dt).clamp(0.0, 0.1));
        let period = crate::mesh::metaballs::PERIOD;
        surface.time = (surface.time + dt * f64::from(surface.speed)).rem_euclid(period);
        ctx.request_repaint();
    }

    /// The surface: a mesh loaded from a dropped or picked file, the sampler advanced, the view.
    /// The surface drawn at `scale` of the view's resolution (dynamic resolution).
    fn surface_ui(
        &mut self,
        ui: &mut egui::Ui,
        rs: &RenderState,
        state: &mut AppState,
        view: (f32, bool),
    ) {
        let Some(surface) = &mut self.surface else {
            return;
        };
        // A new file replaces a load still running (its result is dropped).
        let pending = self.shared.borrow_mut().pending_mesh.take();
        if let Some(file) = pending {
            if surface.camera_is_the_apps(state.surface.camera) {
                surface.reframe_next();
            }
            surface.load_file(file, state);
        }
        Self::play_evolution(ui.ctx(), state);
        for message in surface.advance(rs, state) {
            self.shared.borrow_mut().report(message);
        }
        let loading = surface.loading();
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let rect = view_rect(ui);
                if surface.show(ui, rs, rect, state, view) {
                    self.drew_view = true;
                }
                self.example.show(ui, rect);
                if let Some((name, seconds, uploaded)) = &loading {
                    // The load runs off the frame: say what is coming, and keep looking.
                    let text = match uploaded {
                        Some(part) => format!("uploading {name}… {:.0} %", part * 100.0),
                        None => format!("loading {name}… {seconds:.1} s"),
                    };
                    let at = rect.left_top() + egui::vec2(12.0, 40.0);
                    ui.put(
                        egui::Rect::from_min_size(at, egui::vec2(420.0, 22.0)),
                        egui::Label::new(
                            egui::RichText::new(text)
                                .background_color(egui::Color32::from_black_alpha(160)),
                        ),
                    );
                    // The upload goes in slices, one a frame; the load itself off the frames.
                    ui.ctx().request_repaint_after(match uploaded {
                        Some(_) => std::time::Duration::from_millis(50),
                        None => crate::jobs::OFF_FRAME_REPAINT,
                    });
                }
            });
    }

    /// The sampler advanced by one slice, and the samples in 3D. Refused settings go back to
    /// those of the set shown; a refusal's message leaves once the settings change again.
    fn samples_ui(&mut self, ui: &mut egui::Ui, rs: &RenderState, state: &mut AppState) {
        let Some(samples) = &mut self.samples else {
            return;
        };
        if let Some(refusal) = samples.advance(rs, &state.sampler.params(state.params.seed)) {
            let mut shared = self.shared.borrow_mut();
            shared.retract(samples_view::REFUSED);
            shared.report(refusal.message);
            if let Some(kept) = refusal.kept {
                state.sampler.radius = kept.radius;
                state.sampler.candidates = kept.candidates;
                state.sampler.strategy = kept.strategy;
                state.sampler.box_size = kept.max;
            }
        } else if samples.running_job().is_some() {
            self.shared.borrow_mut().retract(samples_view::REFUSED);
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let rect = view_rect(ui);
                samples.show(ui, rs, rect);
            });
    }
}

/// The view's rectangle, its edges on whole screen pixels (rounded inward), so that a target
/// of its size in pixels maps one to one onto the screen.
fn view_rect(ui: &egui::Ui) -> egui::Rect {
    let ppp = ui.ctx().pixels_per_point();
    let rect = ui.available_rect_before_wrap();
    let snap = |x: f32, up: bool| {
        if up {
            (x * ppp).ceil() / ppp
        } else {
            (x * ppp).floor() / ppp
        }
    };
    egui::Rect::from_min_max(
        egui::pos2(snap(rect.min.x, true), snap(rect.min.y, true)),
        egui::pos2(snap(rect.max.x, false), snap(rect.max.y, false)),
    )
}

/// This frame's wheel movement in points, from the raw events (egui's smoothed delta keeps
/// moving for a few frames after the wheel stops, which would undo a reset).
fn raw_scroll(input: &egui::InputState) -> f32 {
    input
        .events
        .iter()
        .map(|e| match e {
            egui::Event::MouseWheel { unit, delta, .. } => match unit {
                egui::MouseWheelUnit::Point => delta.y,
                egui::MouseWheelUnit::Line => delta.y * 40.0,
                egui::MouseWheelUnit::Page => delta.y * 400.0,
            },
            _ => 0.0,
        })
        .sum()
}

/// How many messages the strip under the view shows at once.
const VISIBLE_MESSAGES: usize = 3;

pub fn backend_name(backend: wgpu::Backend) -> String {
    match backend {
        wgpu::Backend::BrowserWebGpu => "webgpu".into(),
        wgpu::Backend::Gl if cfg!(target_arch = "wasm32") => "webgl2".into(),
        other => format!("{other:?}").to_lowercase(),
    }
}

impl eframe::App for GaborApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let Some(rs) = self.render_state.clone() else {
            egui::CentralPanel::default().show(ui, |ui| {
                ui.heading("gabor-lab needs a GPU renderer (WebGPU, WebGL2, Vulkan, Metal or DX12); none was found.");
            });
            return;
        };
        if self.report_gpu_errors() {
            let message = self
                .shared
                .borrow()
                .messages
                .last()
                .cloned()
                .unwrap_or_default();
            egui::CentralPanel::default().show(ui, |ui| {
                ui.heading(message);
            });
            return;
        }
        self.finish_readbacks(&ctx);
        let mut state = self.shared.borrow().state.clone();
        let before = state.clone();
        // A file dropped on any view: an image is fitted, a model waits for the surface view.
        take_dropped_file(ui, &self.shared);
        self.example.advance(&ctx, &self.shared, &mut state);

        let figures_2d = panel::Figures {
            radius: kernel::support_radius(state.params.a),
            density: plane::impulse_density(&state.params),
            sigma_formula: self.analytic.sigma_formula,
            sigma_truncated: self.analytic.sigma_truncated,
            sigma_filtered: (state.mode == Mode::Plane).then(|| {
                let view = state.view_at(ctx.pixels_per_point());
                stats::filtered_sigma(&state.params, self.analytic.noise.footprint(&view))
            }),
            sigma_measured: self.spectrum.measured_sigma,
            // Cycles per target pixel over plane pixels per target pixel: plane units.
            peak: (self.spectrum.peak.zip(self.spectrum.expected_peak))
                .zip(self.spectrum.measured_on)
                .map(|(((mx, my), (ex, ey)), on)| {
                    let scale = f64::from(on.view.scale);
                    ((mx / scale, my / scale), (ex / scale, ey / scale))
                }),
            backend: self.shared.borrow().backend.clone(),
            render_scale: self.resolution.scale,
            impulses_path: self.plane.as_ref().and_then(|p| p.impulses_path.clone()),
            frame_seconds: self.frame_seconds,
        };
        let actions = self.side_panel(ui, &mut state, &figures_2d);
        self.messages_strip(ui);
        self.view_corner = ui.available_rect_before_wrap().right_top();
        // A read-back (readPixels, Save PNG) draws at once at full resolution; otherwise a view
        // draws only once its last draw has left the GPU (gpu_pace.rs).
        let full = actions.save_png || !self.shared.borrow().pixel_requests.is_empty();
        let may_draw = self.pace.ready(&rs.device) || full;
        let scale = self.render_scale(&ctx, &state, full);
        self.drew_view = false;
        match state.mode {
            Mode::Plane => self.plane_ui(ui, &rs, &mut state, (scale, may_draw)),
            Mode::Samples => self.samples_ui(ui, &rs, &mut state),
            Mode::Surface => self.surface_ui(ui, &rs, &mut state, (scale, may_draw)),
        }
        // Another mode (from the panel or a page's `set`): a refusal no longer applies.
        if self.last_mode.is_some_and(|m| m != state.mode) {
            self.shared.borrow_mut().retract(samples_view::REFUSED);
        }
        self.last_mode = Some(state.mode);
        if self.drew_view {
            self.pace.submitted(&rs.queue, scale, &ctx);
            self.shared.borrow_mut().view_draws += 1;
        }
        if self.pace.busy() {
            // The draw's completion asks for the next frame; natively it is noticed only in a
            // poll, so a slow frame now and then looks for it.
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        if scale < 1.0 {
            Self::scale_note(ui, scale);
        }
        if state.controls != Controls::None {
            self.overlay_buttons(&ctx, &mut state);
        }

        self.start_readbacks(&rs, actions.save_png, state.mode);
        self.changed_last_frame = state != before;
        if self.resolution.settling() {
            // Back to full resolution once the view has rested.
            ctx.request_repaint_after(std::time::Duration::from_secs_f64(
                resolution::SETTLE_SECONDS,
            ));
        }
        {
            let mut shared = self.shared.borrow_mut();
            shared.render_scale = self.resolution.scale;
            if state != before {
                shared.state = state;
            }
            // Every frame counts, whatever it shows (a view, a progress bar, or why a view cannot
            // draw): the page's `ready` settles on the first.
            shared.frames += 1;
        }
        let job = (self.samples.as_ref().and_then(SamplesView::running_job))
            .or(self.surface.as_ref().and_then(SurfaceView::running_job));
        self.shared.borrow_mut().sampling = job.map(crate::jobs::sampling::SamplingJob::count);
        if !self.readbacks.is_empty() || self.spectrum_wanted.is_some() {
            #[cfg(not(target_arch = "wasm32"))]
            let _ = rs.device.poll(wgpu::PollType::Poll);
            ctx.request_repaint();
        } else if let Some(job) = job {
            // A run in the worker needs only its progress bar redrawn now and then.
            ctx.request_repaint_after(job.repaint_after());
        } else if self.mesh_loading() {
            // A model loading in a thread or the page's worker says nothing when it is done:
            // the frames look for it (and show its progress line).
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        self.redraw_after_background(&ctx);
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}
