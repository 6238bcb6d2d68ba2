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
