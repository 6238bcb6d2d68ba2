//! The side panel: a slider or picker for every parameter, the colour map, presets, and the
//! analytic figures beside the measured ones. Each control's tooltip gives its URL/CLI name.

use super::presets;
use super::state::{AppState, ZOOM_RANGE};
use crate::noise::params::range_of;
use crate::noise::{Colormap, Kernel, Truncation};

/// What the panel asks the app to do besides editing the state.
#[derive(Default)]
pub struct PanelActions {
    pub save_png: bool,
}

/// Figures shown under the sliders.
pub struct Figures {
    pub radius: f32,
    pub density: f32,
    pub sigma_formula: f64,
    pub sigma_truncated: f64,
    pub sigma_measured: Option<f64>,
    pub peak: Option<(f64, f64)>,
    pub backend: String,
}

fn slider(ui: &mut egui::Ui, value: &mut f32, name: &str, label: &str, logarithmic: bool) {
    let (lo, hi) = range_of(name).expect("a numeric parameter");
    let help = crate::noise::params::RANGES
        .iter()
        .find(|r| r.0 == name)
        .map_or("", |r| r.3);
    ui.add(
        egui::Slider::new(value, lo..=hi)
            .logarithmic(logarithmic)
            .text(label),
    )
    .on_hover_text(format!("{help}\nURL / CLI / JSON name: {name}"));
}

fn picker<T: PartialEq + Copy>(
    ui: &mut egui::Ui,
    value: &mut T,
    name: &str,
    options: &[(T, &str)],
) {
    ui.horizontal(|ui| {
        ui.label(name)
            .on_hover_text(format!("URL / CLI / JSON name: {name}"));
        for (option, label) in options {
            ui.selectable_value(value, *option, *label);
        }
    });
}

pub fn controls(ui: &mut egui::Ui, state: &mut AppState, figures: &Figures) -> PanelActions {
    let mut actions = PanelActions::default();
    ui.heading("gabor-lab");
    ui.label(format!(
        "2D sparse Gabor convolution noise · {}",
        figures.backend
    ));
    ui.separator();

    egui::ComboBox::from_id_salt("preset")
        .selected_text("Presets (paper figures)")
        .show_ui(ui, |ui| {
            for preset in presets::all() {
                if ui
                    .selectable_label(state.params == preset.params, &preset.name)
                    .clicked()
                {
                    state.params = preset.params;
                }
            }
        });

    let p = &mut state.params;
    picker(
        ui,
        &mut p.kernel,
        "kernel",
        &[
            (Kernel::Gabor, "gabor"),
            (Kernel::Isotropic, "isotropic"),
            (Kernel::Cosine, "cosine"),
        ],
    );
    slider(ui, &mut p.magnitude, "magnitude", "K magnitude", true);
    slider(ui, &mut p.a, "a", "a bandwidth", true);
    ui.add_enabled_ui(p.kernel != Kernel::Cosine, |ui| {
        slider(ui, &mut p.f0, "f0", "F0 frequency", false);
    });
    ui.add_enabled_ui(p.kernel == Kernel::Gabor, |ui| {
        slider(ui, &mut p.omega0, "omega0", "ω0 orientation", false);
    });
    slider(ui, &mut p.impulses, "impulses", "impulses / kernel", true);
    ui.horizontal(|ui| {
        ui.label("seed")
            .on_hover_text("URL / CLI / JSON name: seed");
        ui.add(egui::DragValue::new(&mut p.seed));
    });
    ui.add_enabled_ui(p.kernel != Kernel::Cosine, |ui| {
        picker(
            ui,
            &mut p.truncation,
            "truncation",
            &[
                (Truncation::Hard, "hard (5 %)"),
                (Truncation::Smooth, "smooth (Hann)"),
            ],
        );
    });

    ui.separator();
    picker(
        ui,
        &mut state.colormap,
        "colormap",
        &[
            (Colormap::Gray, "gray"),
            (Colormap::Viridis, "viridis"),
            (Colormap::Coolwarm, "coolwarm"),
        ],
    );
    ui.add(egui::Slider::new(&mut state.zoom, ZOOM_RANGE.0..=ZOOM_RANGE.1).logarithmic(true).text("zoom"))
        .on_hover_text("Screen pixels per noise pixel. Drag the image to pan, scroll or pinch to zoom.\nURL name: zoom");
    ui.horizontal(|ui| {
        if ui.button("Reset view").clicked() {
            state.zoom = 1.0;
            state.pan_x = 0.0;
            state.pan_y = 0.0;
        }
        actions.save_png = ui.button("Save PNG").clicked();
    });

    ui.separator();
    egui::Grid::new("figures").num_columns(2).show(ui, |ui| {
        ui.label("kernel radius r");
        ui.label(format!("{:.3} px", figures.radius));
        ui.end_row();
        ui.label("impulse density λ");
        ui.label(format!("{:.6} /px²", figures.density));
        ui.end_row();
        ui.label("σ (2009 formula)");
        ui.label(format!("{:.4}", figures.sigma_formula));
        ui.end_row();
        ui.label("σ (as truncated)");
        ui.label(format!("{:.4}", figures.sigma_truncated));
        ui.end_row();
        ui.label("σ measured");
        ui.label(
            figures
                .sigma_measured
                .map_or("…".into(), |s| format!("{s:.4}")),
        );
        ui.end_row();
        if let Some((fx, fy)) = figures.peak {
            ui.label("spectrum peak");
            ui.label(format!("({fx:.4}, {fy:.4}) c/px"));
            ui.end_row();
        }
    });
    ui.separator();
    ui.label("Link to this setting:");
    let mut query = format!("?{}", state.to_query());
    ui.add(egui::TextEdit::singleline(&mut query).desired_width(f32::INFINITY));
    actions
}
