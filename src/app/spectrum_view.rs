//! The live power spectrum (the paper's Figure 1): the periodogram of the noise read back from
//! the GPU target, log-scaled and centred, with the analytic lobes drawn over it.

use super::spectrum_edit;
use super::state::AppState;
use crate::gpu::plane_pass::PlaneFrame;
use crate::noise::Kernel;
use crate::noise::PlaneNoise;
use crate::noise::kernel::{FilteredKernel, KernelShape};
use crate::noise::spectrum::{Periodogram, mean_and_variance};

#[derive(Default)]
pub struct SpectrumView {
    texture: Option<egui::TextureHandle>,
    /// The frame the spectrum was measured on.
    pub measured_on: Option<PlaneFrame>,
    pub measured_sigma: Option<f64>,
    /// The measured lobe's centre, cycles per screen pixel: the power-weighted centroid of the
    /// half-plane facing the analytic lobe (the argmax of a periodogram is one noisy bin). None
    /// where the spectrum has no lobe pair (the isotropic kernel's ring, the cosine kernel).
    pub peak: Option<(f64, f64)>,
    /// The analytic lobe's centre, cycles per screen pixel (the filtered kernel's μ').
    pub expected_peak: Option<(f64, f64)>,
}

/// The half-extents the inset can zoom to, cycles per screen pixel (the whole spectrum: ½).
const EXTENTS: [f32; 5] = [1.0 / 32.0, 1.0 / 16.0, 1.0 / 8.0, 1.0 / 4.0, 1.0 / 2.0];

/// Below this contrast the filter has taken the noise away (what is left is rounding).
const FILTERED_OUT: f32 = 0.02;

impl SpectrumView {
    /// Measures the spectrum and σ of a crop of the image drawn for `frame`.
    pub fn update(
        &mut self,
        ctx: &egui::Context,
        values: &[f32],
        width: usize,
        height: usize,
        frame: PlaneFrame,
    ) {
        self.measured_on = Some(frame);
        self.measured_sigma = Some(mean_and_variance(values).1.sqrt());
        let Some(periodogram) = Periodogram::of_image(values, width, height) else {
            (self.peak, self.expected_peak) = (None, None);
            return;
        };
        let shape = &frame.noise.shape;
        let fk = shape.filter(frame.noise.footprint(&frame.view));
        // Several lobes have no one lobe pair to face.
        let lobe = matches!(shape.kernel, Kernel::Gabor | Kernel::Anisotropic)
            && fk.amplitude > FILTERED_OUT
            && frame.noise.lobes.count == 1;
        self.expected_peak = lobe.then(|| {
            let (x, y) = shape.to_kernel_frame(fk.frequency[0], fk.frequency[1]);
            let scale = f64::from(frame.view.scale);
            (f64::from(x) * scale, f64::from(y) * scale)
        });
        self.peak = self
            .expected_peak
            .map(|dir| periodogram.centroid_in_half_plane(dir));
        let n = periodogram.size;
        let image = egui::ColorImage::from_gray([n, n], &periodogram.to_log_image());
        match &mut self.texture {
            Some(texture) => texture.set(image, egui::TextureOptions::NEAREST),
            None => {
                self.texture =
                    Some(ctx.load_texture("spectrum", image, egui::TextureOptions::NEAREST))
            }
        }
    }

    /// The spectrum in a square of `side` points, zoomed to where its energy is, with axes in
    /// cycles per screen pixel and the analytic lobes: ±F0 (cos ω0, sin ω0) for the Gabor kernel,
    /// a ring of radius F0 for the isotropic one, each filtered by the view's footprint. The
    /// lobes are `state`'s (they follow an edit at once, the measured spectrum a frame later),
    /// and they are the control (spectrum_edit.rs): drag a centre or an edge, double-click to
    /// add a lobe, right-click a centre to remove it.
    pub fn show(&self, ui: &mut egui::Ui, side: f32, state: &mut AppState) {
        let (rect, response) =
            ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::click_and_drag());
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 0.0, egui::Color32::BLACK);
        let note = |text: &str| {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                text,
                egui::FontId::proportional(13.0),
                egui::Color32::from_gray(200),
            )
        };
        let (Some(texture), Some(measured)) = (&self.texture, &self.measured_on) else {
            note("measuring…");
            return;
        };
        // The view measured, the noise as set now.
        let frame = &PlaneFrame {
            noise: PlaneNoise::new(&state.params),
            ..*measured
        };
        let kernels = lobe_kernels(frame);
        let kernel = frame.noise.shape.kernel;
        if kernel != Kernel::Cosine && kernels.iter().all(|(_, fk)| fk.amplitude < FILTERED_OUT) {
            note("filtered out at this zoom:\nF0 is above what the\nscreen's pixels can show");
            return;
        }
        // The lobes drawn at their 1/e power contour 4π² (f - μ')ᵀ C' (f - μ') = 1, centred at
        // ±μ' (the plane's frequency is A μ', A the kernel frame's stretch); a plane frequency f
        // shows at f·scale cycles per screen pixel.
        // While a lobe is dragged the mapping holds (the zoom, and the scale, which dynamic
        // resolution changes while the view moves), so the lobe stays under the pointer.
        let held_id = egui::Id::unique("spectrum mapping held");
        let held = (response.dragged() || response.drag_stopped())
            .then(|| ui.data(|d| d.get_temp::<(f32, f32)>(held_id)))
            .flatten();
        // Cycles per screen pixel at the view's full resolution: the measured target may be
        // smaller while the view changes (dynamic resolution), and the lobes must not move then.
        let display_scale = state.view_at(ui.ctx().pixels_per_point()).scale;
        let scale = held.map_or(display_scale, |h| h.1);
        let lobes: Vec<Vec<(f32, f32)>> = kernels
            .iter()
            .filter(|(_, fk)| fk.amplitude > 0.0)
            .flat_map(|(shape, fk)| lobe_outlines(shape, fk, scale))
            .collect();
        // Zoomed so that the lobes fill at most two thirds of the half-extent (the cosine
        // kernel's spectrum is centred: the whole range).
        let reach = (lobes.iter().flatten()).fold(0.0f32, |m, &(x, y)| m.max(x.abs()).max(y.abs()));
        let fitted = if lobes.is_empty() {
            0.5
        } else {
            *EXTENTS.iter().find(|&&e| reach * 1.5 <= e).unwrap_or(&0.5)
        };
        let extent = held.map_or(fitted, |h| h.0);
        if response.drag_started() {
            ui.data_mut(|d| d.insert_temp(held_id, (extent, scale)));
        } else if !response.dragged() {
            ui.data_mut(|d| d.remove::<(f32, f32)>(held_id));
        }
        // The measured texture spans ±½ cycle per pixel of its target, whose pixels are
        // measured.scale / scale screen pixels: ±extent on screen is ±extent · that on it.
        let texture_extent = extent * measured.view.scale / scale;
        let uv = egui::Rect::from_center_size(
            egui::pos2(0.5, 0.5),
            egui::vec2(2.0 * texture_extent, 2.0 * texture_extent),
        );
        painter.image(texture.id(), rect, uv, egui::Color32::WHITE);
        let centre = rect.center();
        let to_screen = |(x, y): (f32, f32)| centre + egui::vec2(x, y) * (side * 0.5 / extent);
        let stroke = egui::Stroke::new(1.5, egui::Color32::from_rgb(255, 80, 80));
        for lobe in lobes {
            painter.add(egui::Shape::line(
                lobe.into_iter().map(to_screen).collect(),
                stroke,
            ));
        }
        // The handles: each lobe's centres.
        for lobe in spectrum_edit::lobes_of(state) {
            let (x, y) = spectrum_edit::centre(&lobe);
            if kernel != Kernel::Isotropic && kernel != Kernel::Cosine {
                for sign in [1.0, -1.0] {
                    let at = to_screen((sign * x * scale, sign * y * scale));
                    painter.circle_stroke(at, 3.0, stroke);
                }
            }
        }
        axes(&painter, rect, extent / scale);
        // The pointer in cycles per noise pixel, and 8 points of reach in the same units.
        let points_per_cycle = side * 0.5 / extent / scale;
        let frequency = |p: egui::Pos2| {
            let d = (p - centre) / points_per_cycle;
            (d.x, d.y)
        };
        let reach = 8.0 / points_per_cycle;
        self.edit(ui, &response, state, frequency, reach);
    }

    /// The edits the pointer makes on the inset (spectrum_edit.rs); a refusal is shown under it.
    fn edit(
        &self,
        ui: &egui::Ui,
        response: &egui::Response,
        state: &mut AppState,
        frequency: impl Fn(egui::Pos2) -> (f32, f32),
        reach: f32,
    ) {
        use spectrum_edit::Handle;
        let id = egui::Id::unique("spectrum handle");
        let at = response.interact_pointer_pos().or(response.hover_pos());
        let Some(at) = at else { return };
        let f = frequency(at);
        let mut result = Ok(());
        if response.drag_started() {
            // Where the button went down: the drag starts a few points further.
            let origin = ui.input(|i| i.pointer.press_origin()).unwrap_or(at);
            let handle = spectrum_edit::handle_at(state, frequency(origin), reach);
            ui.data_mut(|d| match handle {
                Some(h) => {
                    d.insert_temp(id, h);
                }
                None => d.remove::<Handle>(id),
            });
        }
        if response.dragged()
            && let Some(handle) = ui.data(|d| d.get_temp::<Handle>(id))
        {
            result = spectrum_edit::drag(state, handle, f);
        }
        if response.drag_stopped() {
            ui.data_mut(|d| d.remove::<Handle>(id));
        }
        if response.double_clicked() && spectrum_edit::handle_at(state, f, reach).is_none() {
            result = spectrum_edit::add(state, f);
        }
        if response.secondary_clicked()
            && let Some(Handle::Centre { index, .. }) = spectrum_edit::handle_at(state, f, reach)
        {
            result = spectrum_edit::remove(state, index);
        }
        let message = egui::Id::unique("spectrum edit refused");
        match result {
            Err(e) => {
                ui.data_mut(|d| {
                    d.insert_temp(message, e);
                });
            }
            Ok(()) if response.dragged() || response.clicked() => {
                ui.data_mut(|d| d.remove::<String>(message))
            }
            Ok(()) => {}
        }
        if let Some(text) = ui.data(|d| d.get_temp::<String>(message)) {
            ui.painter().text(
                response.rect.left_bottom() + egui::vec2(4.0, -4.0),
                egui::Align2::LEFT_BOTTOM,
                format!("refused: {text}"),
                egui::FontId::proportional(11.0),
                egui::Color32::from_rgb(255, 170, 140),
            );
        }
        let hover = "Drag a red centre to move its lobe (F0, ω0), its outline to widen or narrow it                      (a); double-click to add a lobe there, right-click a centre to remove it.";
        response.clone().on_hover_text(hover);
    }
}

/// Each lobe's kernel and its filtering by the view's footprint: the table's lobes, or the one.
fn lobe_kernels(frame: &PlaneFrame) -> Vec<(KernelShape, FilteredKernel)> {
    let footprint = frame.noise.footprint(&frame.view);
    let lobes = &frame.noise.lobes;
    if lobes.count > 1 {
        let shapes = lobes.shapes.iter().take(lobes.count as usize);
        shapes.map(|s| (*s, s.filter(footprint))).collect()
    } else {
        let shape = frame.noise.shape;
        vec![(shape, shape.filter(footprint))]
    }
}

/// One lobe's outlines in cycles per screen pixel (a view of `scale` noise pixels per screen
/// pixel): the pair ±μ' for the Gabor kernels, the ring for the isotropic one, none for the
/// cosine kernel.
fn lobe_outlines(shape: &KernelShape, fk: &FilteredKernel, scale: f32) -> Vec<Vec<(f32, f32)>> {
    let [pxx, pxy, pyy] = fk.envelope;
    // C' = (2P)⁻¹.
    let det = 4.0 * (pxx * pyy - pxy * pxy);
    let contour = |sign: f32| -> Vec<(f32, f32)> {
        (0..=48)
            .map(|i| {
                let t = i as f32 / 48.0 * std::f32::consts::TAU;
                let (ux, uy) = (t.cos(), t.sin());
                let u_c_u = (2.0 * pyy * ux * ux - 4.0 * pxy * ux * uy + 2.0 * pxx * uy * uy) / det;
                let rho = 1.0 / (std::f32::consts::TAU * u_c_u.max(1e-12).sqrt());
                let (x, y) = shape.to_kernel_frame(
                    sign * fk.frequency[0] + rho * ux,
                    sign * fk.frequency[1] + rho * uy,
                );
                (x * scale, y * scale)
            })
            .collect()
    };
    match shape.kernel {
        Kernel::Gabor | Kernel::Anisotropic => vec![contour(1.0), contour(-1.0)],
        Kernel::Isotropic => vec![
            (0..=64)
                .map(|i| {
                    // The ring of radius F0 mapped by M (an ellipse under anisotropic filtering).
                    let t = i as f32 / 64.0 * std::f32::consts::TAU;
                    let (mu, _) = fk.oriented(shape.f0 * t.cos(), shape.f0 * t.sin());
                    let (x, y) = shape.to_kernel_frame(mu[0], mu[1]);
                    (x * scale, y * scale)
                })
                .collect(),
        ],
        Kernel::Cosine => Vec::new(),
    }
}

/// The inset's axes: a cross at 0 and ticks at ±half and ±the edge, the edges labelled in cycles
/// per noise pixel (`edge`).
fn axes(painter: &egui::Painter, rect: egui::Rect, edge: f32) {
    let centre = rect.center();
    let axis = egui::Stroke::new(1.0, egui::Color32::from_white_alpha(70));
    painter.line_segment(
        [
            egui::pos2(rect.left(), centre.y),
            egui::pos2(rect.right(), centre.y),
        ],
        axis,
    );
    painter.line_segment(
        [
            egui::pos2(centre.x, rect.top()),
            egui::pos2(centre.x, rect.bottom()),
        ],
        axis,
    );
    let half = rect.width() * 0.5;
    for k in [-1.0f32, -0.5, 0.5, 1.0] {
        let x = centre.x + k * half;
        let y = centre.y + k * half; // rows (the plane's y) grow downward
        painter.line_segment(
            [egui::pos2(x, centre.y - 3.0), egui::pos2(x, centre.y + 3.0)],
            axis,
        );
        painter.line_segment(
            [egui::pos2(centre.x - 3.0, y), egui::pos2(centre.x + 3.0, y)],
            axis,
        );
        if k == 1.0 {
            // The edges' frequencies, each on a plate so it reads over the spectrum.
            let label = tick_label(edge);
            for place in [
                (egui::pos2(x - 3.0, centre.y + 5.0), egui::Align2::RIGHT_TOP),
                (
                    egui::pos2(centre.x + 5.0, y - 3.0),
                    egui::Align2::LEFT_BOTTOM,
                ),
            ] {
                super::shared::plate_text(painter, &label, place, 11.0);
            }
        }
    }
}

/// A tick's frequency in as few digits as show it (0.25, 0.0625, 3.1e-3).
fn tick_label(f: f32) -> String {
    if f >= 0.01 {
        format!("{}", (f * 1e4).round() / 1e4)
    } else {
        format!("{f:.1e}")
    }
}
