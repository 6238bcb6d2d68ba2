//! The progress bar over a view while a sampling run (`jobs::sampling`) goes on.

/// The progress bar drawn over a view while a run goes on.
pub fn show_progress(ui: &mut egui::Ui, rect: egui::Rect, progress: (usize, f64, f32)) {
    let (count, rate, fraction) = progress;
    let bar = egui::Rect::from_min_size(
        rect.left_top() + egui::vec2(12.0, 12.0),
        egui::vec2((rect.width() - 24.0).min(420.0), 22.0),
    );
    ui.put(
        bar,
        egui::ProgressBar::new(fraction)
            .text(format!("sampling: {count} samples, {:.0} k/s", rate / 1e3)),
    );
}
