//! The app (egui only, no pipelines of its own): the panel, the noise image, the spectrum, and
//! the wiring between the state, the GPU passes and the read-backs.

pub mod panel;
pub mod plane_view;
pub mod presets;
pub mod samples_view;
pub mod sampling_job;
pub mod save;
pub mod shared;
pub mod spectrum_view;
pub mod state;
pub mod surface_view;

use crate::gpu::Readback;
use crate::gpu::plane_pass::PlaneFrame;
use crate::gpu::readback::to_f32;
use crate::noise::{Params, PlaneNoise, kernel, plane, spectrum, stats};
use eframe::egui_wgpu::RenderState;
use plane_view::PlaneView;
use samples_view::SamplesView;
use shared::{Pixels, SharedHandle};
use spectrum_view::SpectrumView;
use state::{AppState, Mode, ZOOM_RANGE};
use surface_view::SurfaceView;

/// What a read-back in flight is for.
enum Purpose {
    Spectrum { frame: PlaneFrame, side: u32 },
    Pixels,
    SavePng,
}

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
}

impl GaborApp {
    pub fn new(cc: &eframe::CreationContext<'_>, shared: SharedHandle) -> Self {
        let render_state = cc.wgpu_render_state.clone();
        {
            let mut s = shared.borrow_mut();
            s.egui_ctx = Some(cc.egui_ctx.clone());
            match &render_state {
                Some(rs) => {
                    s.backend = backend_name(rs.adapter.get_info().backend);
                    crate::gpu::ErrorLog::attach(&rs.device);
                }
                None => {
                    s.report("No GPU renderer: this app needs WebGPU, WebGL2 or a native GPU API.")
                }
            }
        }
        let plane = render_state.as_ref().map(PlaneView::new);
        let samples = render_state.as_ref().map(SamplesView::new);
        // The surface pass reads the samples from storage buffers, which WebGL2 does not have:
        // there the surface mode explains itself instead of making an invalid pipeline.
        let surface = render_state
            .as_ref()
            .filter(|rs| crate::gpu::sample_buffers::storage_supported(&rs.device.limits()))
            .map(SurfaceView::new);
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
        }
    }

    fn frame_for(&mut self, state: &AppState) -> PlaneFrame {
        if self.analytic.params != state.params {
            self.analytic = Analytic::new(&state.params);
        }
        PlaneFrame {
            noise: self.analytic.noise,
            view: state.view(),
            three_sigma: (3.0 * self.analytic.sigma_truncated) as f32,
            colormap: state.colormap,
            compare: state.compare,
        }
    }

    fn busy(&self, f: impl Fn(&Purpose) -> bool) -> bool {
        self.readbacks.iter().any(|(p, _)| f(p))
    }

    /// Starts the read-backs that are wanted and not yet in flight.
    fn start_readbacks(&mut self, rs: &RenderState, save_png: bool, mode: Mode) {
        let Some(plane) = &self.plane else { return };
        let target = &plane.target;
        // readPixels and Save PNG read what the view shows: the plane, or the surface.
        let shown = match (mode, &self.surface) {
            (Mode::Surface, Some(surface)) if surface.has_drawn() => &surface.target.noise,
            (Mode::Surface, _) => return,
            _ if plane.has_drawn() => target,
            _ => return,
        };
        if let Some(frame) = self.spectrum_wanted
            && plane.has_drawn()
            && !self.busy(|p| matches!(p, Purpose::Spectrum { .. }))
        {
            let side = target
                .width
                .min(target.height)
                .min(spectrum::MAX_SIZE as u32);
            let origin = [(target.width - side) / 2, (target.height - side) / 2];
            let readback =
                Readback::start_region(&rs.device, &rs.queue, &target.raw, origin, [side, side]);
            self.readbacks
                .push((Purpose::Spectrum { frame, side }, readback));
            self.spectrum_wanted = None;
        }
        if !self.shared.borrow().pixel_requests.is_empty()
            && !self.busy(|p| matches!(p, Purpose::Pixels))
        {
            self.readbacks.push((
                Purpose::Pixels,
                Readback::start(&rs.device, &rs.queue, &shown.raw),
            ));
        }
        if save_png && !self.busy(|p| matches!(p, Purpose::SavePng)) {
            self.readbacks.push((
                Purpose::SavePng,
                Readback::start(&rs.device, &rs.queue, &shown.colour),
            ));
        }
    }

    /// Hands finished read-backs to whoever wanted them.
    fn finish_readbacks(&mut self, ctx: &egui::Context) {
        let mut pending = Vec::new();
        for (purpose, readback) in std::mem::take(&mut self.readbacks) {
            let Some(result) = readback.try_take() else {
                pending.push((purpose, readback));
                continue;
            };
            let (width, height) = (readback.width, readback.height);
            match (purpose, result) {
                (Purpose::Spectrum { frame, side }, Ok(bytes)) => {
                    self.spectrum
                        .update(ctx, &to_f32(&bytes), side as usize, side as usize, frame);
                }
                (Purpose::Pixels, result) => {
                    let requests = std::mem::take(&mut self.shared.borrow_mut().pixel_requests);
                    for request in requests {
                        request(result.clone().map(|bytes| Pixels {
                            width,
                            height,
                            values: to_f32(&bytes),
                        }));
                    }
                }
                (Purpose::SavePng, Ok(rgba)) => {
                    let name = format!("gabor-lab-{}.png", self.shared.borrow().state.params.seed);
                    let outcome = save::encode_png(&rgba, width, height)
                        .and_then(|png| save::save_file(&name, &png));
                    let message = outcome.map_or_else(
                        |e| format!("Save PNG failed: {e}"),
                        |w| format!("Saved {w}"),
                    );
                    self.shared.borrow_mut().report(message);
                }
                (_, Err(e)) => self
                    .shared
                    .borrow_mut()
                    .report(format!("GPU read-back failed: {e}")),
            }
        }
        self.readbacks = pending;
    }

    /// Drag to pan, scroll or pinch to zoom about the pointer, double-click to reset.
    fn handle_view_input(ui: &egui::Ui, response: &egui::Response, state: &mut AppState) {
        let ppp = ui.ctx().pixels_per_point();
        if response.dragged() {
            let delta = response.drag_delta() * ppp / state.zoom;
            state.pan_x -= f64::from(delta.x);
            state.pan_y -= f64::from(delta.y);
        }
        if response.double_clicked() {
            state.zoom = 1.0;
            state.pan_x = 0.0;
            state.pan_y = 0.0;
        }
        if let Some(pointer) = response.hover_pos() {
            let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = pinch * (scroll * 0.003).exp();
            if factor != 1.0 {
                let local = (pointer - response.rect.min) * ppp;
                let new_zoom = (state.zoom * factor).clamp(ZOOM_RANGE.0, ZOOM_RANGE.1);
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
    fn plane_ui(&mut self, ui: &mut egui::Ui, rs: &RenderState, state: &mut AppState) {
        egui::Panel::right("spectrum")
            .default_size(320.0)
            .show(ui, |ui| {
                ui.label("Power spectrum (log, centred; red: analytic lobes)");
                let side = ui
                    .available_width()
                    .min(ui.available_height() - 20.0)
                    .max(64.0);
                self.spectrum.show(ui, side);
                ui.label("axes: ±½ cycle per screen pixel");
            });
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let rect = ui.available_rect_before_wrap();
                let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
                Self::handle_view_input(ui, &response, state);
                let ppp = ui.ctx().pixels_per_point();
                let size = [
                    (rect.width() * ppp).round() as u32,
                    (rect.height() * ppp).round() as u32,
                ];
                let frame = self.frame_for(state);
                if let Some(plane) = &mut self.plane {
                    if plane.update(rs, size, &frame) {
                        self.spectrum_wanted = Some(frame);
                    }
                    let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                    ui.painter()
                        .image(plane.texture_id, rect, uv, egui::Color32::WHITE);
                    if state.compare {
                        shared::compare_divider(ui, rect);
                    }
                }
            });
    }

    /// The surface: a mesh loaded from a dropped or picked file, the sampler advanced, the view.
    fn surface_ui(&mut self, ui: &mut egui::Ui, rs: &RenderState, state: &mut AppState) {
        let Some(surface) = &mut self.surface else {
            let message = crate::gpu::sample_buffers::NO_STORAGE_MESSAGE;
            if !self.shared.borrow().messages.iter().any(|m| m == message) {
                self.shared.borrow_mut().report(message);
            }
            egui::CentralPanel::default().show(ui, |ui| {
                ui.heading(crate::gpu::sample_buffers::NO_STORAGE_MESSAGE);
                ui.label("The 2D noise and the samples views work here; switch the mode above.");
            });
            return;
        };
        take_dropped_file(ui, &self.shared);
        let pending = self.shared.borrow_mut().pending_mesh.take();
        if let Some((name, bytes, base_dir)) = pending {
            let loaded = crate::mesh::gltf_load::load_gltf(&bytes, base_dir.as_deref())
                .map_err(|e| e.to_string());
            match loaded.and_then(|mesh| surface.set_mesh(rs, &name, mesh)) {
                Ok(()) => state.surface.mesh = name,
                Err(e) => self
                    .shared
                    .borrow_mut()
                    .report(format!("{name} not loaded: {e}; the previous mesh stays")),
            }
        }
        for message in surface.advance(rs, state) {
            self.shared.borrow_mut().report(message);
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let rect = ui.available_rect_before_wrap();
                surface.show(ui, rs, rect, state);
            });
    }

    /// The sampler advanced by one slice, and the samples in 3D.
    fn samples_ui(&mut self, ui: &mut egui::Ui, rs: &RenderState, state: &AppState) {
        let Some(samples) = &mut self.samples else {
            return;
        };
        if let Some(message) = samples.advance(rs, &state.sampler.params(state.params.seed)) {
            self.shared.borrow_mut().report(message);
        }
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let rect = ui.available_rect_before_wrap();
                samples.show(ui, rs, rect);
            });
    }
}

/// "Open file…": the page's file picker in the browser (index.html's `gaborLabOpenFile`, which
/// calls `loadMesh`), a native file dialog on the desktop.
fn open_file_dialog(shared: &SharedHandle) {
    #[cfg(target_arch = "wasm32")]
    {
        let opened = web_sys::window()
            .and_then(|w| js_sys::Reflect::get(&w, &"gaborLabOpenFile".into()).ok())
            .and_then(|f| wasm_bindgen::JsCast::dyn_into::<js_sys::Function>(f).ok())
            .map(|f| f.call0(&wasm_bindgen::JsValue::NULL));
        if opened.is_none() {
            shared
                .borrow_mut()
                .report("This page has no file picker; drop a .glb file on the view instead.");
        }
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        let picked = rfd::FileDialog::new()
            .add_filter("glTF", &["glb", "gltf"])
            .pick_file();
        if let Some(path) = picked {
            let name = path
                .file_name()
                .map_or_else(|| "mesh".into(), |n| n.to_string_lossy().into_owned());
            match std::fs::read(&path) {
                Ok(bytes) => {
                    shared.borrow_mut().pending_mesh =
                        Some((name, bytes, path.parent().map(Into::into)))
                }
                Err(e) => shared
                    .borrow_mut()
                    .report(format!("{name} could not be read: {e}")),
            }
        }
    }
}

/// Hands a file dropped on the window to `pending_mesh`: at once on the desktop, once the browser
/// has read it on the web.
fn take_dropped_file(ui: &egui::Ui, shared: &SharedHandle) {
    let Some(file) = ui.input(|i| i.raw.dropped_files.first().cloned()) else {
        return;
    };
    let path = file.path().to_path_buf();
    let name = path.file_name().map_or_else(
        || "dropped file".into(),
        |n| n.to_string_lossy().into_owned(),
    );
    #[cfg(not(target_arch = "wasm32"))]
    match file.bytes() {
        Ok(bytes) => {
            shared.borrow_mut().pending_mesh = Some((name, bytes, path.parent().map(Into::into)))
        }
        Err(e) => shared
            .borrow_mut()
            .report(format!("{name} could not be read: {e}")),
    }
    #[cfg(target_arch = "wasm32")]
    {
        let shared = shared.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let read = file.bytes_async().await;
            let mut shared = shared.borrow_mut();
            match read {
                Ok(bytes) => shared.pending_mesh = Some((name, bytes, None)),
                Err(e) => shared.report(format!("{name} could not be read: {e}")),
            }
            shared.request_repaint();
        });
    }
}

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
        self.finish_readbacks(&ctx);
        let mut state = self.shared.borrow().state.clone();
        let before = state.clone();

        let figures_2d = panel::Figures {
            radius: kernel::support_radius(state.params.a),
            density: plane::impulse_density(&state.params),
            sigma_formula: self.analytic.sigma_formula,
            sigma_truncated: self.analytic.sigma_truncated,
            sigma_filtered: (state.mode == Mode::Plane).then(|| {
                stats::filtered_sigma(&state.params, self.analytic.noise.footprint(&state.view()))
            }),
            sigma_measured: self.spectrum.measured_sigma,
            peak: self.spectrum.peak.map(|(fx, fy)| {
                // The spectrum of a real image is symmetric: name the lobe facing ω0, in plane units.
                let sign = if fx * f64::from(state.params.omega0.cos())
                    + fy * f64::from(state.params.omega0.sin())
                    < 0.0
                {
                    -1.0
                } else {
                    1.0
                };
                (
                    sign * fx * f64::from(state.zoom),
                    sign * fy * f64::from(state.zoom),
                )
            }),
            backend: self.shared.borrow().backend.clone(),
        };
        let mut actions = panel::PanelActions::default();
        egui::Panel::left("controls")
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    panel::header(ui, &mut state, &figures_2d.backend);
                    match state.mode {
                        Mode::Plane => actions = panel::controls(ui, &mut state, &figures_2d),
                        Mode::Surface => {
                            let figures = self.surface.as_ref().map(|s| panel::SurfaceFigures {
                                mesh: s.mesh.clone(),
                                samples: s.sample_figures(),
                            });
                            if panel::surface_controls(ui, &mut state, figures) {
                                open_file_dialog(&self.shared);
                            }
                            actions = panel::controls(ui, &mut state, &figures_2d);
                        }
                        Mode::Samples => {
                            let finished = self.samples.as_ref().and_then(|s| s.finished.as_ref());
                            panel::sampler_controls(ui, &mut state, finished);
                        }
                    }
                });
            });
        let messages = self.shared.borrow().messages.clone();
        if !messages.is_empty() {
            egui::Panel::bottom("messages").show(ui, |ui| {
                for m in &messages {
                    ui.colored_label(egui::Color32::from_rgb(255, 120, 100), m);
                }
                if ui.small_button("dismiss").clicked() {
                    self.shared.borrow_mut().messages.clear();
                }
            });
        }
        match state.mode {
            Mode::Plane => self.plane_ui(ui, &rs, &mut state),
            Mode::Samples => self.samples_ui(ui, &rs, &state),
            Mode::Surface => self.surface_ui(ui, &rs, &mut state),
        }

        self.start_readbacks(&rs, actions.save_png, state.mode);
        {
            let mut shared = self.shared.borrow_mut();
            if state != before {
                shared.state = state;
            }
            let drawn = match shared.state.mode {
                Mode::Plane => self.plane.as_ref().is_some_and(PlaneView::has_drawn),
                Mode::Samples => self.samples.as_ref().is_some_and(SamplesView::has_drawn),
                Mode::Surface => self.surface.as_ref().is_some_and(SurfaceView::has_drawn),
            };
            if drawn {
                shared.frames += 1;
            }
        }
        let sampling = self.samples.as_ref().is_some_and(SamplesView::is_running)
            || self.surface.as_ref().is_some_and(SurfaceView::is_running);
        self.shared.borrow_mut().sampling = sampling;
        if !self.readbacks.is_empty() || self.spectrum_wanted.is_some() || sampling {
            #[cfg(not(target_arch = "wasm32"))]
            let _ = rs.device.poll(wgpu::PollType::Poll);
            ctx.request_repaint();
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}
