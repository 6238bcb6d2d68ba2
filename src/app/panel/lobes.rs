//! The panel's list of lobes (noise/lobes.rs): lobe 1 is the sliders above; the others each a
//! row of weight, F0, ω0, a and aspect with a remove button; "add a lobe" below. Every edit goes
//! through the table's own checks: a table that would crowd the cells is refused with the reason
//! shown, and the noise keeps the last good one.

use crate::app::state::{AppState, Mode};
use crate::noise::Params;
use crate::noise::lobes::{Lobe, Lobes, MAX_LOBES, WEIGHT_RANGE};
use crate::noise::params::range_of;

/// Where the last refusal is kept between frames (it stays until the next edit).
fn message_id() -> egui::Id {
    egui::Id::unique("lobes refused")
}

/// One lobe's row; true where it asks to be removed.
fn lobe_row(ui: &mut egui::Ui, index: usize, lobe: &mut Lobe) -> bool {
    let mut remove = false;
    // Wrapped: five numbers and a button are wider than the panel.
    ui.horizontal_wrapped(|ui| {
        ui.label(format!("{}", index + 1));
        let drag = |ui: &mut egui::Ui, value: &mut f32, name: &str, label: &str| {
            let (lo, hi) = match name {
                "weight" => WEIGHT_RANGE,
                _ => range_of(name).expect("a lobe field is a parameter"),
            };
            ui.add(
                egui::DragValue::new(value)
                    .range(lo..=hi)
                    .speed(if name == "omega0" { 0.01 } else { 0.001 })
                    .prefix(label),
            )
            .on_hover_text(format!(
                "lobe {}'s {name}, {lo} to {hi}\nURL / CLI / JSON: lobes=w:f0:omega0:a:aspect;…",
                index + 1
            ));
        };
        drag(ui, &mut lobe.weight, "weight", "w ");
        drag(ui, &mut lobe.f0, "f0", "F0 ");
        drag(ui, &mut lobe.omega0, "omega0", "ω0 ");
        drag(ui, &mut lobe.a, "a", "a ");
        drag(ui, &mut lobe.aspect, "aspect", "asp ");
        remove = ui
            .small_button("×")
            .on_hover_text("remove this lobe")
            .clicked();
    });
    remove
}

/// The lobe list under the kernel's sliders. `before`: the parameters as the frame began, which
/// a refused edit goes back to.
pub fn lobe_controls(ui: &mut egui::Ui, state: &mut AppState, before: &Params) {
    let p = &mut state.params;
    // The sliders above are lobe 1.
    if let Some(first) = p.lobes.0.first().map(|l| l.weight) {
        p.lobes.0[0] = Lobe::of(p, first);
    }
    let mut table = p.lobes.0.clone();
    ui.horizontal(|ui| {
        ui.label(format!("lobes: {}", table.len().max(1)))
            .on_hover_text(
                "Each impulse draws its kernel from the lobes, with probability proportional to \
                 the weight: the spectrum is the weighted sum of the lobes' (analytic lobes in the \
                 spectrum inset). Lobe 1 is the sliders above.\nURL / CLI / JSON name: lobes",
            );
        let full = table.len() >= MAX_LOBES;
        if ui
            .add_enabled(!full, egui::Button::new("add a lobe"))
            .on_hover_text("a lobe at ω0 + 90°, the same F0 and a")
            .clicked()
        {
            if table.is_empty() {
                table.push(Lobe::of(p, 1.0));
            }
            let last = *table.last().expect("a lobe");
            let turned = (last.omega0 + std::f32::consts::FRAC_PI_2 + std::f32::consts::PI)
                .rem_euclid(std::f32::consts::TAU)
                - std::f32::consts::PI;
            table.push(Lobe {
                omega0: turned,
                weight: 1.0,
                ..last
            });
        }
        if !table.is_empty()
            && ui
                .button("one lobe")
                .on_hover_text("back to the sliders' lobe alone")
                .clicked()
        {
            table.clear();
        }
    });
    let mut removed = None;
    if let Some((first, rest)) = table.split_first_mut() {
        ui.horizontal(|ui| {
            ui.label("1: the sliders above,");
            ui.add(
                egui::DragValue::new(&mut first.weight)
                    .range(WEIGHT_RANGE.0..=WEIGHT_RANGE.1)
                    .speed(0.01)
                    .prefix("w "),
            );
        });
        for (k, lobe) in rest.iter_mut().enumerate() {
            if lobe_row(ui, k + 1, lobe) {
                removed = Some(k + 1);
            }
        }
    }
    if let Some(k) = removed {
        table.remove(k);
        if table.len() == 1 {
            table.clear();
        }
    }
    if table != p.lobes.0 || *p != *before {
        let next = Lobes(table);
        let mut candidate = p.clone();
        candidate.lobes = next;
        match candidate.lobes.validate(&candidate) {
            Ok(()) => {
                *p = candidate;
                ui.data_mut(|d| d.remove::<String>(message_id()));
            }
            Err(e) => {
                // The edit is refused: back to the parameters the frame began with.
                *p = before.clone();
                ui.data_mut(|d| d.insert_temp(message_id(), format!("Refused: {e}")));
            }
        }
    }
    if let Some(message) = ui.data(|d| d.get_temp::<String>(message_id())) {
        ui.colored_label(egui::Color32::from_rgb(255, 150, 120), message);
    }
    if state.params.lobes.is_mixture() && state.mode == Mode::Surface && state.shows_solid() {
        ui.label(
            "The solid noise draws lobe 1 (the sliders') for now; the setup-free and \
             texture-coordinate noise draw every lobe.",
        );
    }
}
