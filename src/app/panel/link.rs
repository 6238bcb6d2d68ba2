//! The panel's link to the view: the page's address with the current query, a copy button that
//! says "copied", and what the link cannot carry.

use crate::app::state::AppState;

/// The link to what the view shows (the page's address with the current query; the address bar
/// follows it too), a button that copies it and says so, and what the link cannot carry.
pub fn share_link(ui: &mut egui::Ui, state: &AppState) {
    let query = state.to_query();
    let link = crate::app::shared::page_address().map_or_else(
        || format!("?{query}"),
        |base| {
            if query.is_empty() {
                base
            } else {
                format!("{base}?{query}")
            }
        },
    );
    let copied_id = egui::Id::unique("link copied at");
    let now = ui.input(|i| i.time);
    ui.horizontal(|ui| {
        ui.label("Link to this view");
        if ui.button("Copy link").clicked() {
            ui.ctx().copy_text(link.clone());
            ui.data_mut(|d| d.insert_temp(copied_id, now));
        }
        // Said beside the button for two seconds.
        if let Some(at) = ui.data(|d| d.get_temp::<f64>(copied_id))
            && now - at < COPIED_SECONDS
        {
            ui.colored_label(egui::Color32::from_rgb(120, 220, 120), "copied");
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_secs_f64(
                    COPIED_SECONDS - (now - at),
                ));
        }
    });
    if let Some(note) = state.left_out_of_link() {
        ui.add(
            egui::Label::new(
                egui::RichText::new(note).color(egui::Color32::from_rgb(240, 200, 120)),
            )
            .wrap(),
        );
    }
    ui.add(egui::Label::new(egui::RichText::new(&link).monospace().small()).wrap())
        .on_hover_text("The link carries the settings this view uses; the page's address follows them too: reload or share it.");
}

/// How long "copied" shows beside the link's button, seconds.
const COPIED_SECONDS: f64 = 2.0;
