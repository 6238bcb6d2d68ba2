//! What the app draws over and under the views: the messages strip, the view's corner buttons,
//! the spectrum inset, and dynamic resolution's scale (chosen here each frame) and its note.

use super::*;

impl GaborApp {
    /// The newest messages, at most [`VISIBLE_MESSAGES`], each with its own ×, in a strip under
    /// the view (never over it).
    pub(super) fn messages_strip(&mut self, ui: &mut egui::Ui) {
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
    pub(super) fn overlay_buttons(&mut self, ctx: &egui::Context, state: &mut AppState) {
        let corner = self.view_corner + egui::vec2(-6.0, 6.0);
        egui::Area::new(egui::Id::unique("view buttons"))
            .fixed_pos(corner)
            .pivot(egui::Align2::RIGHT_TOP)
            .order(egui::Order::Foreground)
            .show(ctx, |ui| {
                if super::panel_layout::phone(ctx) {
                    super::panel_layout::touch_sized(ui);
                }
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
    pub(super) fn spectrum_inset(
        &mut self,
        ui: &mut egui::Ui,
        view: egui::Rect,
        state: &mut AppState,
    ) {
        let side = (view.width().min(view.height()) / 3.0).clamp(120.0, 300.0);
        let margin = 8.0;
        let (title, legend) = (22.0, 22.0);
        let inset = egui::Rect::from_min_size(
            view.max - egui::vec2(side + margin, side + 2.0 * margin + title + legend),
            egui::vec2(side, side + title + legend),
        );
        ui.painter()
            .rect_filled(inset.expand(4.0), 4.0, egui::Color32::from_black_alpha(220));
        ui.scope_builder(egui::UiBuilder::new().max_rect(inset), |ui| {
            // The close button first, from the right, so that a narrow inset shortens the
            // title (with an ellipsis) rather than pushing the button out.
            let layout = egui::Layout::right_to_left(egui::Align::Center);
            ui.allocate_ui_with_layout(egui::vec2(side, title), layout, |ui| {
                if ui
                    .small_button("×")
                    .on_hover_text("Hide the spectrum")
                    .clicked()
                {
                    state.spectrum = false;
                }
                let half = self.spectrum.measured_on.is_some_and(|f| f.compare);
                let title = if half {
                    "spectrum · right half · cycles/px"
                } else {
                    "power spectrum · cycles / px"
                };
                ui.with_layout(egui::Layout::left_to_right(egui::Align::Center), |ui| {
                    ui.add(
                        egui::Label::new(
                            egui::RichText::new(title).color(egui::Color32::from_gray(240)),
                        )
                        .truncate(),
                    )
                    .on_hover_text(
                        "The measured power spectrum of the view (log scale, centred, zoomed to \
                         where its energy is; axes in cycles per screen pixel) and, in red, the \
                         filtered kernel's lobes at their 1/e power contour.\nURL / CLI name: \
                         spectrum",
                    );
                });
            });
            self.spectrum.show(ui, side, state);
            ui.horizontal(|ui| {
                let (swatch, _) =
                    ui.allocate_exact_size(egui::vec2(16.0, 10.0), egui::Sense::hover());
                ui.painter().line_segment(
                    [swatch.left_center(), swatch.right_center()],
                    egui::Stroke::new(2.0, egui::Color32::from_rgb(255, 80, 80)),
                );
                ui.label(
                    egui::RichText::new("analytic lobes").color(egui::Color32::from_gray(240)),
                );
                if side >= 200.0 {
                    ui.label(
                        egui::RichText::new("· grey: measured")
                            .color(egui::Color32::from_gray(200)),
                    );
                }
            });
        });
    }

    /// The scale the views draw at this frame: lower while they change (input on them, a state
    /// that changed last frame, the metaballs playing), full when a read-back (readPixels, Save
    /// PNG) is waiting or `dynamic_resolution` is off.
    pub(super) fn render_scale(
        &mut self,
        ctx: &egui::Context,
        state: &AppState,
        full: bool,
    ) -> f32 {
        let input =
            ctx.input(|i| i.pointer.any_down() || raw_scroll(i) != 0.0 || i.zoom_delta() != 1.0);
        let playing = state.mode == Mode::Surface
            && state.surface.play
            && crate::mesh::evolves(&state.surface.mesh);
        let changing = input || self.changed_last_frame || playing;
        // The last draw's time on the GPU, from its submission to its completion.
        let measured = self.pace.take_measurement();
        if let Some((seconds, _)) = measured {
            self.frame_seconds = Some(seconds);
        }
        let enabled = state.dynamic_resolution && state.mode != Mode::Samples;
        self.resolution.update(changing, measured, full, enabled)
    }

    /// Says, in the view's bottom-left corner, that it draws at a lower resolution while it
    /// changes.
    pub(super) fn scale_note(ui: &egui::Ui, scale: f32) {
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
}

/// For a second and a half after the wheel or a pinch met the end of `ZOOM_RANGE`: says so at
/// the view's top-left corner.
pub(super) fn zoom_limit_note(ui: &egui::Ui, view: egui::Rect) {
    const SHOWN_SECONDS: f64 = 1.5;
    let now = ui.input(|i| i.time);
    let Some(at) = ui.data(|d| d.get_temp::<f64>(egui::Id::unique("zoom limit"))) else {
        return;
    };
    if now - at > SHOWN_SECONDS {
        return;
    }
    let (lo, hi) = super::state::ZOOM_RANGE;
    let text = format!("zoom limit: {lo} to {hi} screen pixels per noise pixel");
    let corner = view.left_top() + egui::vec2(18.0, 15.0);
    super::shared::plate_text(
        &ui.painter_at(view),
        &text,
        (corner, egui::Align2::LEFT_TOP),
        14.0,
    );
    ui.ctx()
        .request_repaint_after(std::time::Duration::from_secs_f64(
            SHOWN_SECONDS - (now - at) + 0.01,
        ));
}
