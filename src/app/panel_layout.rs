//! Where the panel goes: a column of fixed width on the left (its width does not follow its
//! content, so the view does not jump between modes), or on a phone-sized canvas a sheet over
//! the bottom half with touch-sized controls. The link stays in view below the scrolling
//! controls.

use super::panel::{self, Figures, PanelActions};
use super::state::{AppState, Controls, Mode};
use super::{GaborApp, files::open_file_dialog};

/// Below this width (CSS pixels) `controls=full` starts with the panel collapsed.
pub const NARROW_WIDTH: f32 = 960.0;
/// Below this width (CSS pixels) the panel is a sheet under the view (a phone held upright).
pub const PHONE_WIDTH: f32 = 600.0;
/// The side panel's width, CSS pixels.
pub const PANEL_WIDTH: f32 = 360.0;
/// The height of a touch target on a phone-sized canvas, CSS pixels.
pub const TOUCH_TARGET: f32 = 40.0;

/// Whether the canvas is phone-sized.
pub fn phone(ctx: &egui::Context) -> bool {
    ctx.content_rect().width() < PHONE_WIDTH
}

/// Controls the size of a finger: taller rows, wider padding.
pub fn touch_sized(ui: &mut egui::Ui) {
    let spacing = ui.spacing_mut();
    spacing.interact_size.y = TOUCH_TARGET;
    spacing.button_padding = egui::vec2(12.0, 10.0);
    spacing.item_spacing.y = 6.0;
    spacing.slider_width = spacing.slider_width.max(160.0);
}

impl GaborApp {
    /// The panel: open by default where the view stays wide (controls=full on a wide canvas),
    /// collapsed behind its button otherwise, absent with controls=none.
    pub(super) fn side_panel(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut AppState,
        figures: &Figures,
    ) -> PanelActions {
        let ctx = ui.ctx().clone();
        let wide = ctx.content_rect().width() >= NARROW_WIDTH;
        let open = *self
            .panel_open
            .get_or_insert(state.controls == Controls::Full && wide);
        if state.controls == Controls::None || !open {
            return PanelActions::default();
        }
        let mut actions = PanelActions::default();
        let mut contents = |ui: &mut egui::Ui, app: &mut GaborApp, actions: &mut PanelActions| {
            ui.spacing_mut().slider_width = 140.0;
            if phone(ui.ctx()) {
                touch_sized(ui);
            }
            egui::Panel::bottom("link").show(ui, |ui| panel::share_link(ui, state));
            egui::CentralPanel::default()
                .frame(egui::Frame::NONE)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .auto_shrink([false, false])
                        .show(ui, |ui| *actions = app.controls(ui, state, figures));
                });
        };
        if phone(&ctx) {
            let height = (ctx.content_rect().height() * 0.5).round();
            egui::Panel::bottom("controls")
                .exact_size(height)
                .show(ui, |ui| contents(ui, self, &mut actions));
        } else {
            let width = PANEL_WIDTH.min((ctx.content_rect().width() * 0.8).round());
            egui::Panel::left("controls")
                .exact_size(width)
                .show(ui, |ui| contents(ui, self, &mut actions));
        }
        actions
    }

    /// The header and the current mode's controls; what they show of the background work is
    /// recorded in `Shared::panel_shows` (the page's `panelShows()`, for tests of what a user
    /// sees).
    fn controls(
        &mut self,
        ui: &mut egui::Ui,
        state: &mut AppState,
        figures: &Figures,
    ) -> PanelActions {
        panel::header(ui, state, &figures.backend);
        let (actions, shows) = match state.mode {
            Mode::Plane => {
                let (measured, analytic) = figures.peak.unzip();
                let shows = serde_json::json!({"mode": "plane", "sigma_measured": figures.sigma_measured,
                    "lobe_measured": measured, "lobe_analytic": analytic});
                (panel::controls(ui, state, figures), shows)
            }
            Mode::Surface => {
                let surface_figures = self.surface.as_mut().map(|s| s.figures(state));
                let shows = surface_figures.as_ref().map_or(serde_json::Value::Null, |f| {
                    serde_json::json!({"mode": "surface",
                        "mesh": f.mesh.as_ref().map(|m| &m.0), "triangles": f.mesh.as_ref().map(|m| m.1),
                        "samples": f.samples.map(|s| s.0), "sigma": f.sigma})
                });
                let asked = panel::surface_controls(ui, state, surface_figures);
                if asked.open_file {
                    open_file_dialog(&self.shared);
                }
                if let (true, Some(surface)) = (asked.reframe, &mut self.surface) {
                    surface.reframe_next();
                }
                if let Some(message) = asked.message {
                    self.shared.borrow_mut().report(message);
                }
                (panel::controls(ui, state, figures), shows)
            }
            Mode::Samples => {
                let finished = self.samples.as_ref().and_then(|s| s.finished.as_ref());
                let shows = serde_json::json!({"mode": "samples",
                    "samples": finished.map(|f| f.count), "radius": finished.map(|f| f.params.radius)});
                panel::sampler_controls(ui, state, finished);
                (PanelActions::default(), shows)
            }
        };
        let mut shows = shows;
        if state.mode != Mode::Samples {
            if self.example.panel_section(ui) {
                open_file_dialog(&self.shared);
            }
            if let Some(object) = shows.as_object_mut() {
                object.insert("fit".into(), self.example.panel_value());
            }
        }
        self.shared.borrow_mut().panel_shows = shows.to_string();
        actions
    }
}
