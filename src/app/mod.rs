//! The app (egui only, no pipelines of its own): the panel, the noise image, the spectrum, and
//! the wiring between the state, the GPU passes and the read-backs.

pub mod distortion_figures;
pub mod fonts;
pub mod panel;
pub mod plane_view;
pub mod presets;
pub mod progress;
pub mod resolution;
pub mod samples_view;
pub mod save;
pub mod shared;
pub mod spectrum_view;
pub mod state;
pub mod surface_view;

use crate::gpu::Readback;
use crate::gpu::plane_pass::PlaneFrame;
use crate::gpu::readback::to_f32;
use crate::jobs::mesh::MeshFile;
use crate::noise::{Params, PlaneNoise, kernel, plane, spectrum, stats};
use eframe::egui_wgpu::RenderState;
use plane_view::PlaneView;
use samples_view::SamplesView;
use shared::{Pixels, SharedHandle};
use spectrum_view::SpectrumView;
use state::{AppState, Controls, Mode, ZOOM_RANGE};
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
        }
    }

    fn busy(&self, f: impl Fn(&Purpose) -> bool) -> bool {
        self.readbacks.iter().any(|(p, _)| f(p))
    }

    /// Why `readPixels` cannot be answered in this mode now, if it cannot (it is then refused at
    /// once rather than left pending). A view that will draw (the first frame, a sampling run in
    /// progress) keeps the request until it has.
    fn unreadable(&self, mode: Mode) -> Option<String> {
        match mode {
            Mode::Samples => Some(
                "readPixels reads the raw noise of the plane and surface views; the samples view has none"
                    .into(),
            ),
            Mode::Surface => match &self.surface {
                None => Some("the surface view has no GPU renderer".into()),
                Some(s) if !s.has_drawn() && s.running_job().is_none() => Some(
                    "the surface view has nothing to show (its samples were refused; see the messages)"
                        .into(),
                ),
                Some(_) => None,
            },
            Mode::Plane => None,
        }
    }

    /// Starts the read-backs that are wanted and not yet in flight.
    fn start_readbacks(&mut self, rs: &RenderState, save_png: bool, mode: Mode) {
        if let Some(reason) = self.unreadable(mode) {
            let requests = std::mem::take(&mut self.shared.borrow_mut().pixel_requests);
            for request in requests {
                request(Err(reason.clone()));
            }
        }
        let Some(plane) = &self.plane else { return };
        let target = &plane.target;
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
        // readPixels and Save PNG read what the view shows: the plane, or the surface.
        let shown = match (mode, &self.surface) {
            (Mode::Surface, Some(surface)) if surface.has_drawn() => &surface.target.noise,
            (Mode::Plane, _) if plane.has_drawn() => target,
            _ => {
                if save_png {
                    self.shared
                        .borrow_mut()
                        .report("Save PNG saves the plane and surface views (once drawn)");
                }
                return;
            }
        };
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
    /// The plane drawn at `scale` of the view's resolution (dynamic resolution).
    fn plane_ui(&mut self, ui: &mut egui::Ui, rs: &RenderState, state: &mut AppState, scale: f32) {
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let rect = ui.available_rect_before_wrap();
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
                    if plane.update(rs, size, &frame, scale < 1.0) {
                        self.spectrum_wanted = Some(frame);
                        self.drew_view = true;
                    }
                    let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                    ui.painter()
                        .image(plane.texture_id, rect, uv, egui::Color32::WHITE);
                    if state.compare {
                        shared::compare_divider(ui, rect);
                    }
                }
                if state.spectrum {
                    self.spectrum_inset(ui, rect, state);
                }
            });
    }

    /// The newest messages, at most [`VISIBLE_MESSAGES`], each with its own ×, in a strip under
    /// the view (never over it).
    fn messages_strip(&mut self, ui: &mut egui::Ui) {
        let messages = self.shared.borrow().messages.clone();
        if messages.is_empty() {
            return;
        }
        egui::Panel::bottom("messages").show(ui, |ui| {
            let hidden = messages.len().saturating_sub(VISIBLE_MESSAGES);
            for (k, m) in messages.iter().enumerate().skip(hidden) {
                ui.horizontal(|ui| {
                    if ui.small_button("×").on_hover_text("Dismiss").clicked() {
                        self.shared.borrow_mut().dismiss(k);
                    }
                    ui.colored_label(egui::Color32::from_rgb(255, 120, 100), m);
                });
            }
            if hidden > 0
                && ui
                    .small_button(format!("dismiss all ({})", messages.len()))
                    .clicked()
            {
                self.shared.borrow_mut().messages.clear();
            }
        });
    }

    /// The panel's toggle, full screen and (plane) the spectrum's, over the view's top-right
    /// corner (progress bars take the top-left, the spectrum the bottom-right).
    fn overlay_buttons(&mut self, ctx: &egui::Context, state: &mut AppState) {
        let corner = self.view_corner + egui::vec2(-6.0, 6.0);
        egui::Area::new(egui::Id::unique("view buttons"))
            .fixed_pos(corner)
            .pivot(egui::Align2::RIGHT_TOP)
            .order(egui::Order::Foreground)
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    let open = self.panel_open.unwrap_or(false);
                    if ui
                        .button(if open { "« controls" } else { "» controls" })
                        .on_hover_text(
                            "Show or hide the controls (URL: controls=full|compact|none)",
                        )
                        .clicked()
                    {
                        self.panel_open = Some(!open);
                    }
                    if ui.button("full screen").clicked() {
                        toggle_fullscreen(ctx, &self.shared);
                    }
                    if state.mode == Mode::Plane
                        && !state.spectrum
                        && ui.button("spectrum").clicked()
                    {
                        state.spectrum = true;
                    }
                });
            });
    }

    /// The spectrum in the view's bottom-right corner: a third of the view's shorter side (at
    /// most 300 points), with a button that hides it.
    fn spectrum_inset(&mut self, ui: &mut egui::Ui, view: egui::Rect, state: &mut AppState) {
        let side = (view.width().min(view.height()) / 3.0).clamp(72.0, 300.0);
        let margin = 8.0;
        let inset = egui::Rect::from_min_size(
            view.max - egui::vec2(side + margin, side + 2.0 * margin + 18.0),
            egui::vec2(side, side + 18.0),
        );
        ui.painter()
            .rect_filled(inset.expand(4.0), 4.0, egui::Color32::from_black_alpha(210));
        ui.scope_builder(egui::UiBuilder::new().max_rect(inset), |ui| {
            ui.horizontal(|ui| {
                ui.small("power spectrum").on_hover_text(
                    "The measured power spectrum (log, centred; axes ±½ cycle per screen pixel) \
                     and, in red, the filtered kernel's lobes.\nURL / CLI name: spectrum",
                );
                if ui
                    .small_button("×")
                    .on_hover_text("Hide the spectrum")
                    .clicked()
                {
                    state.spectrum = false;
                }
            });
            self.spectrum.show(ui, side);
        });
    }

    /// The scale the views draw at this frame: lower while they change (input on them, a state
    /// that changed last frame, the metaballs playing), full when a read-back (readPixels, Save
    /// PNG) is waiting or `dynamic_resolution` is off.
    fn render_scale(&mut self, ctx: &egui::Context, state: &AppState, save_png: bool) -> f32 {
        let (input, dt) = ctx.input(|i| {
            let moving = i.pointer.any_down() || raw_scroll(i) != 0.0 || i.zoom_delta() != 1.0;
            (moving, f64::from(i.unstable_dt))
        });
        let playing = state.mode == Mode::Surface
            && state.surface.play
            && crate::mesh::evolves(&state.surface.mesh);
        let changing = input || self.changed_last_frame || playing;
        let full = save_png || !self.shared.borrow().pixel_requests.is_empty();
        let drawn = self.drew_view.then_some(dt);
        let enabled = state.dynamic_resolution && state.mode != Mode::Samples;
        self.resolution.update(changing, drawn, full, enabled)
    }

    /// Says, in the view's bottom-left corner, that it draws at a lower resolution while it
    /// changes.
    fn scale_note(ui: &egui::Ui, scale: f32) {
        let rect = ui.ctx().content_rect();
        let text = format!("drawing at {:.0} % while the view changes", scale * 100.0);
        let at = egui::pos2(rect.left() + 8.0, rect.bottom() - 8.0);
        egui::Area::new(egui::Id::unique("scale note"))
            .fixed_pos(at)
            .pivot(egui::Align2::LEFT_BOTTOM)
            .order(egui::Order::Foreground)
            .interactable(false)
            .show(ui.ctx(), |ui| {
                ui.label(
                    egui::RichText::new(text)
                        .small()
                        .background_color(egui::Color32::from_black_alpha(170)),
                );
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
            shared.report(format!("GPU error: {}", error_summary(&error)));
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
        scale: f32,
    ) {
        let Some(surface) = &mut self.surface else {
            return;
        };
        take_dropped_file(ui, &self.shared);
        // A new file replaces a load still running (its result is dropped).
        let pending = self.shared.borrow_mut().pending_mesh.take();
        if let Some(file) = pending {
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
                let rect = ui.available_rect_before_wrap();
                if surface.show(ui, rs, rect, state, scale) {
                    self.drew_view = true;
                }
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
                    ui.ctx()
                        .request_repaint_after(std::time::Duration::from_millis(50));
                }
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

/// A wgpu error in one line: its kind and its innermost cause ("Validation Error: `MAP` usage
/// can only be combined with …"), the lines naming the call (wgpu's "In …", the browser's
/// "- While calling …") left to the log.
fn error_summary(error: &str) -> String {
    let mut lines = (error.lines().map(str::trim))
        .filter(|l| !(l.is_empty() || *l == "Caused by:" || l.starts_with("- While calling")));
    let kind = lines.next().unwrap_or("");
    match lines.rfind(|l| !l.starts_with("In ")) {
        Some(cause) => format!("{kind}: {cause}"),
        None => kind.to_string(),
    }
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

/// Below this width (CSS pixels) `controls=full` starts with the panel collapsed.
const NARROW_WIDTH: f32 = 960.0;

/// How many messages the strip under the view shows at once.
const VISIBLE_MESSAGES: usize = 3;

/// Full screen: the canvas in the browser (the page's fullscreen API), the window on the desktop.
fn toggle_fullscreen(ctx: &egui::Context, shared: &SharedHandle) {
    #[cfg(target_arch = "wasm32")]
    {
        let _ = ctx;
        let document = web_sys::window().and_then(|w| w.document());
        if let Some(document) = document {
            if document.fullscreen_element().is_some() {
                document.exit_fullscreen();
            } else if let Some(canvas) = shared.borrow().canvas.clone()
                && canvas.request_fullscreen().is_err()
            {
                shared.borrow_mut().report(
                    "This page may not go full screen (an iframe needs allow=\"fullscreen\").",
                );
            }
        }
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = shared;
        let fullscreen = ctx.input(|i| i.viewport().fullscreen.unwrap_or(false));
        ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(!fullscreen));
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
            queue_model_file(shared, &path);
        }
    }
}

/// Queues a model file on disk to load (it is read on the loading thread, not in a frame).
#[cfg(not(target_arch = "wasm32"))]
pub(crate) fn queue_model_file(shared: &SharedHandle, path: &std::path::Path) {
    shared.borrow_mut().pending_mesh = Some(MeshFile::from_path(path));
}

/// Hands a file dropped on the window to `pending_mesh`: at once on the desktop, once the browser
/// has read it on the web.
fn take_dropped_file(ui: &egui::Ui, shared: &SharedHandle) {
    let Some(file) = ui.input(|i| i.raw.dropped_files.first().cloned()) else {
        return;
    };
    #[cfg(not(target_arch = "wasm32"))]
    queue_model_file(shared, file.path());
    #[cfg(target_arch = "wasm32")]
    {
        let name = file.path().file_name().map_or_else(
            || "dropped file".into(),
            |n| n.to_string_lossy().into_owned(),
        );
        let shared = shared.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let read = file.bytes_async().await;
            let mut shared = shared.borrow_mut();
            let limit = crate::mesh::MAX_FILE_BYTES;
            match read {
                Ok(bytes) if bytes.len() as u64 > limit => shared.report(format!(
                    "{name} not loaded: it has {} bytes, more than the limit of {limit} for a model",
                    bytes.len()
                )),
                Ok(bytes) => shared.pending_mesh = Some(MeshFile::from_bytes(name, bytes)),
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
            peak: self
                .spectrum
                .peak
                .zip(self.spectrum.measured_on)
                .map(|((fx, fy), on)| {
                    // The spectrum of a real image is symmetric: name the lobe facing ω0, in plane units.
                    let sign = if fx * f64::from(state.params.omega0.cos())
                        + fy * f64::from(state.params.omega0.sin())
                        < 0.0
                    {
                        -1.0
                    } else {
                        1.0
                    };
                    // Cycles per target pixel over plane pixels per target pixel.
                    let scale = f64::from(on.view.scale);
                    (sign * fx / scale, sign * fy / scale)
                }),
            backend: self.shared.borrow().backend.clone(),
            render_scale: self.resolution.scale,
        };
        let mut actions = panel::PanelActions::default();
        // The panel: open by default where the view stays wide (controls=full on a wide canvas),
        // collapsed behind its button otherwise, absent with controls=none.
        let wide = ctx.content_rect().width() >= NARROW_WIDTH;
        let panel_open = *self
            .panel_open
            .get_or_insert(state.controls == Controls::Full && wide);
        if state.controls != Controls::None && panel_open {
            egui::Panel::left("controls")
                .default_size(300.0)
                .max_size((ctx.content_rect().width() * 0.8).max(200.0))
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| {
                        panel::header(ui, &mut state, &figures_2d.backend);
                        match state.mode {
                            Mode::Plane => actions = panel::controls(ui, &mut state, &figures_2d),
                            Mode::Surface => {
                                let figures = self.surface.as_mut().map(|s| s.figures(&state));
                                let asked = panel::surface_controls(ui, &mut state, figures);
                                if asked.open_file {
                                    open_file_dialog(&self.shared);
                                }
                                if let Some(message) = asked.message {
                                    self.shared.borrow_mut().report(message);
                                }
                                actions = panel::controls(ui, &mut state, &figures_2d);
                            }
                            Mode::Samples => {
                                let finished =
                                    self.samples.as_ref().and_then(|s| s.finished.as_ref());
                                panel::sampler_controls(ui, &mut state, finished);
                            }
                        }
                        for message in panel::share_link(ui, &state) {
                            self.shared.borrow_mut().report(message);
                        }
                    });
                });
        }
        self.messages_strip(ui);
        self.view_corner = ui.available_rect_before_wrap().right_top();
        let scale = self.render_scale(&ctx, &state, actions.save_png);
        self.drew_view = false;
        match state.mode {
            Mode::Plane => self.plane_ui(ui, &rs, &mut state, scale),
            Mode::Samples => self.samples_ui(ui, &rs, &state),
            Mode::Surface => self.surface_ui(ui, &rs, &mut state, scale),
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
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}

#[cfg(test)]
mod tests {
    use super::error_summary;

    #[test]
    fn a_wgpu_error_reads_as_its_kind_and_innermost_cause() {
        // As wgpu 30 words a validation error (the one the fault drills provoke).
        let error = "Validation Error\n\nCaused by:\n  In Device::create_buffer, label = 'x'\n    `MAP` usage can only be combined with the opposite `COPY`, requested BufferUsages(MAP_READ | VERTEX)\n";
        assert_eq!(
            error_summary(error),
            "Validation Error: `MAP` usage can only be combined with the opposite `COPY`, requested BufferUsages(MAP_READ | VERTEX)"
        );
        // As Chromium words it.
        let browser = "Buffer usages (BufferUsage::(MapRead|Vertex)) is invalid.\n - While calling [Device \"egui wgpu device\"].CreateBuffer([BufferDescriptor \"\"x\"\"]).\n";
        assert_eq!(
            error_summary(browser),
            "Buffer usages (BufferUsage::(MapRead|Vertex)) is invalid."
        );
        assert_eq!(error_summary("Out of Memory"), "Out of Memory");
        assert_eq!(error_summary(""), "");
    }
}
