//! Noise by example in the app: a dropped or opened photograph fitted off the frame
//! (jobs/fit.rs), a progress line over the view while it runs, then the fitted table made the
//! noise's and an inset in the view's bottom-left corner: the exemplar at zoom 1 (one exemplar
//! pixel per screen pixel) beside its Welch spectrum and the table's, on one log scale.

use super::shared::SharedHandle;
use super::state::{AppState, Mode};
use crate::example::FitOutcome;
use crate::example::welch::TILE;
use crate::jobs::fit::{FitJob, FitPoll};
use crate::noise::Params;

/// What the inset shows of the last fit.
struct Shown {
    name: String,
    lobes: usize,
    bhattacharyya: f64,
    log_correlation: f64,
    /// The fit's own time (from its first step to its last, wherever it ran).
    seconds: f64,
    preview: egui::TextureHandle,
    spectra: [egui::TextureHandle; 2],
}

#[derive(Default)]
pub struct ExampleView {
    job: Option<FitJob>,
    /// The job's last progress line.
    progress: Option<String>,
    shown: Option<Shown>,
    /// Whether the inset is open (a new fit opens it).
    open: bool,
}

/// Decades of power the spectra's grey spans.
const DECADES: f32 = 5.0;

impl ExampleView {
    /// Starts a fit of a file the view was given; polls the one running; a finished fit's table
    /// becomes the noise's.
    pub fn advance(&mut self, ctx: &egui::Context, shared: &SharedHandle, state: &mut AppState) {
        let pending = shared.borrow_mut().pending_example.take();
        if let Some(file) = pending {
            // A new file replaces a fit still running (its result is dropped).
            self.job = Some(FitJob::start(file, state.params.clone()));
        }
        let Some(job) = &mut self.job else {
            return;
        };
        match job.poll() {
            FitPoll::Running { steps_done } => {
                self.progress = Some(job.progress_line(steps_done));
                ctx.request_repaint_after(job.repaint_after());
            }
            FitPoll::Done(result) => {
                let name = job.name.clone();
                self.job = None;
                self.progress = None;
                let message = match result {
                    Ok(outcome) => {
                        let message = apply_fit(&outcome, state);
                        self.shown = Some(Shown::new(ctx, &outcome));
                        self.open = true;
                        message
                    }
                    Err(why) => format!("{name} not fitted: {why}; the noise stays as it was."),
                };
                shared.borrow_mut().report(message);
            }
        }
    }

    /// What the panel's `panelShows().fit` reports: the fit running (its progress line) and
    /// the last one fitted.
    pub fn panel_value(&self) -> serde_json::Value {
        serde_json::json!({
            "running": self.progress,
            "fitted": self.shown.as_ref().map(|s| serde_json::json!({
                "name": s.name, "lobes": s.lobes, "bhattacharyya": s.bhattacharyya,
                "log_correlation": s.log_correlation, "seconds": s.seconds})),
            "inset": self.open && self.shown.is_some(),
        })
    }

    /// The panel's "By example" section; returns whether "Open an image…" was clicked.
    pub fn panel_section(&self, ui: &mut egui::Ui) -> bool {
        ui.separator();
        ui.strong("By example");
        let open = ui
            .button("Open an image…")
            .on_hover_text(
                "A PNG or JPEG of a texture (or drop one on the view): its power spectrum is \
                 fitted by a table of lobes, which becomes the noise's",
            )
            .clicked();
        if let Some(line) = &self.progress {
            ui.label(line);
        } else if let Some(s) = &self.shown {
            ui.label(format!(
                "{}: {} lobes; Bhattacharyya {:.3}, log correlation {:.3}",
                s.name, s.lobes, s.bhattacharyya, s.log_correlation
            ));
        }
        open
    }

    /// The progress line over the view, and the inset.
    pub fn show(&mut self, ui: &mut egui::Ui, view: egui::Rect) {
        if let Some(line) = &self.progress {
            let at = view.left_top() + egui::vec2(12.0, 68.0);
            ui.put(
                egui::Rect::from_min_size(at, egui::vec2(480.0, 22.0)),
                egui::Label::new(
                    egui::RichText::new(line)
                        .background_color(egui::Color32::from_black_alpha(160)),
                ),
            );
        }
        if self.open
            && let Some(shown) = &self.shown
            && !shown.inset(ui, view)
        {
            self.open = false;
        }
    }
}

/// The fitted table made the noise's (the kernel, the lobes, and the impulses where the fit
/// lowered them); in the plane the zoom goes to 1, where one noise pixel is one exemplar pixel.
/// Returns the message that says what changed.
fn apply_fit(outcome: &FitOutcome, state: &mut AppState) -> String {
    let fitted = &outcome.params;
    let params = &mut state.params;
    let mut changes = Vec::new();
    if params.kernel != fitted.kernel {
        changes.push(format!("kernel={}", fitted.kernel.name()));
    }
    *params = Params {
        kernel: fitted.kernel,
        f0: fitted.f0,
        omega0: fitted.omega0,
        a: fitted.a,
        aspect: fitted.aspect,
        lobes: fitted.lobes.clone(),
        ..params.clone()
    };
    if params.surface_scale != fitted.surface_scale {
        params.surface_scale = fitted.surface_scale;
        changes.push(format!(
            "surface_scale={} (on a mesh the photograph's pixels are magnified so its samples \
             stay few)",
            fitted.surface_scale
        ));
    }
    if let Some([from, to]) = outcome.impulses_lowered {
        params.impulses = to;
        changes.push(format!(
            "impulses {from} to {to} (the narrowest lobe's cells would be too crowded)"
        ));
    }
    if state.mode == Mode::Plane && state.zoom != 1.0 {
        state.zoom = 1.0;
        changes.push("zoom=1 (one noise pixel per exemplar pixel)".into());
    }
    let changed = if changes.is_empty() {
        String::new()
    } else {
        format!("; {}", changes.join(", "))
    };
    format!(
        "{} fitted by {} lobes in {:.2} s (residual {:.3}; the table's spectrum against the \
         photograph's: Bhattacharyya {:.4}, log-power correlation {:.4}){changed}.",
        outcome.name,
        fitted.lobes.len(),
        outcome.seconds,
        outcome.residual,
        outcome.bhattacharyya,
        outcome.log_correlation
    )
}

impl Shown {
    fn new(ctx: &egui::Context, outcome: &FitOutcome) -> Self {
        let p = &outcome.preview;
        let preview = egui::ColorImage::from_gray([p.width as usize, p.height as usize], &p.grey);
        let nearest = egui::TextureOptions::NEAREST;
        // One log scale for both: the brighter spectrum's peak is white, DECADES below it black.
        let peak = (outcome.exemplar_spectrum.iter())
            .chain(&outcome.fitted_spectrum)
            .fold(f32::MIN_POSITIVE, |m, &v| m.max(v));
        let grey = |spectrum: &[f32]| -> Vec<u8> {
            spectrum
                .iter()
                .map(|&v| {
                    let decades = (v.max(f32::MIN_POSITIVE) / peak).log10();
                    ((1.0 + decades / DECADES).clamp(0.0, 1.0) * 255.0).round() as u8
                })
                .collect()
        };
        let spectrum = |name: &str, values: &[f32]| {
            let image = egui::ColorImage::from_gray([TILE, TILE], &grey(values));
            ctx.load_texture(name, image, nearest)
        };
        Self {
            name: outcome.name.clone(),
            lobes: outcome.params.lobes.len(),
            bhattacharyya: outcome.bhattacharyya,
            log_correlation: outcome.log_correlation,
            seconds: outcome.seconds,
            preview: ctx.load_texture("exemplar", preview, nearest),
            spectra: [
                spectrum("exemplar spectrum", &outcome.exemplar_spectrum),
                spectrum("fitted spectrum", &outcome.fitted_spectrum),
            ],
        }
    }

    /// Draws the inset in the view's bottom-left corner; false when its button hid it.
    fn inset(&self, ui: &mut egui::Ui, view: egui::Rect) -> bool {
        let ppp = ui.ctx().pixels_per_point();
        let (margin, line) = (8.0, 20.0);
        let side = (view.height() / 4.0).clamp(64.0, 160.0);
        // The exemplar at one pixel per screen pixel, cropped to what fits (a third of the
        // view's width, the spectra's height and a half).
        let [w, h] = self.preview.size().map(|v| v as f32 / ppp);
        let crop = egui::vec2(w.min(view.width() / 3.0), h.min(side * 1.5));
        let height = crop.y.max(side) + 2.0 * line;
        let width = crop.x + 2.0 * (side + margin);
        let origin = egui::pos2(
            view.min.x + margin,
            view.max.y - height - 2.0 * margin - line,
        );
        let area = egui::Rect::from_min_size(origin, egui::vec2(width, height));
        let painter = ui.painter();
        painter.rect_filled(area.expand(4.0), 4.0, egui::Color32::from_black_alpha(220));
        let title = format!("{}: {} lobes", self.name, self.lobes);
        let text = |at: egui::Pos2, s: &str| {
            painter.text(
                at,
                egui::Align2::LEFT_TOP,
                s,
                egui::FontId::proportional(13.0),
                egui::Color32::LIGHT_GRAY,
            );
        };
        text(area.min, &title);
        let top = area.min.y + line;
        let uv_crop = egui::vec2(crop.x / w, crop.y / h);
        let uv_min = (egui::vec2(1.0, 1.0) - uv_crop) / 2.0;
        let uv = egui::Rect::from_min_size(uv_min.to_pos2(), uv_crop);
        let exemplar = egui::Rect::from_min_size(egui::pos2(area.min.x, top), crop);
        painter.image(self.preview.id(), exemplar, uv, egui::Color32::WHITE);
        let full = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        for (k, (texture, label)) in self
            .spectra
            .iter()
            .zip(["photograph", "fitted"])
            .enumerate()
        {
            let x = area.min.x + crop.x + margin + k as f32 * (side + margin);
            let rect = egui::Rect::from_min_size(egui::pos2(x, top), egui::vec2(side, side));
            painter.image(texture.id(), rect, full, egui::Color32::WHITE);
            text(egui::pos2(x, top + side + 2.0), label);
        }
        let note = format!(
            "Bhattacharyya {:.3}, log correlation {:.3}; {DECADES} decades",
            self.bhattacharyya, self.log_correlation
        );
        text(
            egui::pos2(area.min.x + crop.x + margin, top + side + line),
            &note,
        );
        let button = egui::Rect::from_min_size(
            egui::pos2(area.max.x - 44.0, area.min.y - 2.0),
            egui::vec2(44.0, line),
        );
        !ui.put(button, egui::Button::new("Hide").small())
            .on_hover_text("Hide the exemplar and the spectra")
            .clicked()
    }
}
