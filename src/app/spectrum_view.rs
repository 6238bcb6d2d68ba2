//! The live power spectrum (the paper's Figure 1): the periodogram of the noise read back from
//! the GPU target, log-scaled and centred, with the analytic lobes drawn over it.

use crate::gpu::plane_pass::PlaneFrame;
use crate::noise::Kernel;
use crate::noise::spectrum::{Periodogram, mean_and_variance};

#[derive(Default)]
pub struct SpectrumView {
    texture: Option<egui::TextureHandle>,
    /// The frame the spectrum was measured on.
    pub measured_on: Option<PlaneFrame>,
    pub measured_sigma: Option<f64>,
    /// The strongest frequency, cycles per screen pixel.
    pub peak: Option<(f64, f64)>,
}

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
            self.peak = None;
            return;
        };
        self.peak = Some(periodogram.peak());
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

    /// The spectrum in a square of `side` points, with the analytic lobes: ±F0 (cos ω0, sin ω0)
    /// for the Gabor kernel, a ring of radius F0 for the isotropic one.
    pub fn show(&self, ui: &mut egui::Ui, side: f32) {
        let (rect, _) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::hover());
        let painter = ui.painter_at(rect);
        painter.rect_filled(rect, 0.0, egui::Color32::BLACK);
        let (Some(texture), Some(frame)) = (&self.texture, &self.measured_on) else {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "measuring…",
                egui::FontId::proportional(14.0),
                egui::Color32::GRAY,
            );
            return;
        };
        painter.image(
            texture.id(),
            rect,
            egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
            egui::Color32::WHITE,
        );
        // The image spans [-1/2, 1/2) cycles per screen pixel; a plane frequency f shows at
        // f·scale. The lobes are the filtered kernel's: centred at ±μ' (the plane's frequency is
        // A μ', A the kernel frame's stretch), each drawn at its 1/e power contour
        // 4π² (f - μ')ᵀ C' (f - μ') = 1.
        let centre = rect.center();
        let shape = &frame.noise.shape;
        let fk = shape.filter(frame.noise.footprint(&frame.view));
        let to_screen = |fx: f32, fy: f32| {
            let (x, y) = shape.to_kernel_frame(fx, fy);
            centre + egui::vec2(x, y) * frame.view.scale * side
        };
        let stroke = egui::Stroke::new(1.5, egui::Color32::from_rgb(255, 80, 80));
        let [pxx, pxy, pyy] = fk.envelope;
        // C' = (2P)⁻¹.
        let det = 4.0 * (pxx * pyy - pxy * pxy);
        let contour = |sign: f32| -> Vec<egui::Pos2> {
            (0..=48)
                .map(|i| {
                    let t = i as f32 / 48.0 * std::f32::consts::TAU;
                    let (ux, uy) = (t.cos(), t.sin());
                    let u_c_u =
                        (2.0 * pyy * ux * ux - 4.0 * pxy * ux * uy + 2.0 * pxx * uy * uy) / det;
                    let rho = 1.0 / (std::f32::consts::TAU * u_c_u.max(1e-12).sqrt());
                    to_screen(
                        sign * fk.frequency[0] + rho * ux,
                        sign * fk.frequency[1] + rho * uy,
                    )
                })
                .collect()
        };
        match shape.kernel {
            Kernel::Gabor | Kernel::Anisotropic if fk.amplitude > 0.0 => {
                painter.add(egui::Shape::line(contour(1.0), stroke));
                painter.add(egui::Shape::line(contour(-1.0), stroke));
            }
            Kernel::Isotropic if fk.amplitude > 0.0 => {
                // The ring of radius F0 mapped by M (an ellipse under anisotropic filtering).
                let ring = (0..=64)
                    .map(|i| {
                        let t = i as f32 / 64.0 * std::f32::consts::TAU;
                        let (mu, _) = fk.oriented(shape.f0 * t.cos(), shape.f0 * t.sin());
                        to_screen(mu[0], mu[1])
                    })
                    .collect();
                painter.add(egui::Shape::line(ring, stroke));
            }
            _ => {}
        }
        painter.line_segment(
            [centre - egui::vec2(4.0, 0.0), centre + egui::vec2(4.0, 0.0)],
            egui::Stroke::new(1.0, egui::Color32::GRAY),
        );
        painter.line_segment(
            [centre - egui::vec2(0.0, 4.0), centre + egui::vec2(0.0, 4.0)],
            egui::Stroke::new(1.0, egui::Color32::GRAY),
        );
    }
}
