//! The bump and the light (issue 20): the `bump` slider and a small pad that points the light,
//! the view's frame seen from the viewer (x to the right, y up the screen, z toward the viewer:
//! the pad's centre is a light from the eye, its rim a grazing one).

use super::slider;
use crate::noise::params::Params;

/// The pad's side in points.
const PAD: f32 = 56.0;

pub(super) fn bump_controls(ui: &mut egui::Ui, params: &mut Params) {
    slider(ui, &mut params.bump, "bump", "bump height", false);
    ui.horizontal(|ui| {
        let (rect, response) =
            ui.allocate_exact_size(egui::vec2(PAD, PAD), egui::Sense::click_and_drag());
        let centre = rect.center();
        let radius = 0.5 * PAD - 2.0;
        if let Some(pointer) = response.interact_pointer_pos() {
            params.light = pad_light((pointer - centre) / radius);
        }
        let painter = ui.painter_at(rect);
        let visuals = ui.visuals();
        painter.circle_filled(centre, radius, visuals.extreme_bg_color);
        painter.circle_stroke(centre, radius, visuals.widgets.inactive.fg_stroke);
        let l = params.light_direction();
        let dot = centre + radius * egui::vec2(l[0], -l[1]);
        let colour = if l[2] >= 0.0 {
            egui::Color32::from_rgb(255, 210, 80)
        } else {
            visuals.weak_text_color()
        };
        painter.circle_filled(dot, 4.0, colour);
        let [x, y, z] = params.light;
        ui.label(format!("light\n{x:.2}, {y:.2}, {z:.2}"))
            .on_hover_text(
                "Drag in the circle to point the light: x to the right, y up the screen, z toward \
                 you (the centre: from your eye; the rim: grazing). It stays put on the screen \
                 while the camera orbits. The noise's colours are the albedo under Lambert's law \
                 plus ambient light; output shading shows Lambert's term alone.\n\
                 URL / CLI / JSON name: light (X,Y,Z)",
            );
    });
}

/// The light for a point of the pad (its radius 1): (x, y) on the unit disk, z the rest of a
/// unit vector toward the viewer; outside the disk, grazing.
fn pad_light(at: egui::Vec2) -> [f32; 3] {
    let (x, y) = (at.x, -at.y);
    let length = (x * x + y * y).sqrt();
    let round = |v: f32| (v * 100.0).round() / 100.0;
    if length >= 1.0 {
        return [round(x / length), round(y / length), 0.0];
    }
    let (x, y) = (round(x), round(y));
    [x, y, round((1.0 - x * x - y * y).max(0.0).sqrt())]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pad_points_the_light() {
        assert_eq!(pad_light(egui::vec2(0.0, 0.0)), [0.0, 0.0, 1.0]);
        // Up on the screen is -y in the pad's points.
        assert_eq!(pad_light(egui::vec2(0.0, -0.6)), [0.0, 0.6, 0.8]);
        assert_eq!(pad_light(egui::vec2(3.0, 0.0)), [1.0, 0.0, 0.0]);
        // Every light the pad gives is one the parameters take.
        for (x, y) in [(0.999, 0.0), (0.6, 0.8), (-2.0, 5.0)] {
            let mut p = Params::default();
            let [a, b, c] = pad_light(egui::vec2(x, y));
            p.set("light", &format!("{a},{b},{c}")).unwrap();
        }
    }
}
