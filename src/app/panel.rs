//! The side panel: a slider or picker for every parameter, the colour map, presets, and the
//! analytic figures beside the measured ones. Each control's tooltip gives its URL/CLI name.

use super::presets;
use super::samples_view::Finished;
use super::state::{AppState, Mode, ZOOM_RANGE};
use crate::noise::params::range_of;
use crate::noise::params::{Filtering, Output};
use crate::noise::plane_tiles::{PlaneImpulses, TileWindow};
use crate::noise::{Colormap, Kernel, Truncation};
use crate::sampling::Strategy;

mod light;
mod link;
mod lobes;
mod surface;
pub use link::share_link;
pub use surface::{SurfaceActions, SurfaceFigures, surface_controls};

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
    /// σ' of the view's filtered noise, closed form (None on a surface, where each fragment's
    /// footprint is its own).
    pub sigma_filtered: Option<f64>,
    pub sigma_measured: Option<f64>,
    /// The spectrum's lobe facing ω0: measured (its centroid) and analytic, cycles per pixel.
    pub peak: Option<((f64, f64), (f64, f64))>,
    pub backend: String,
    /// The scale the view draws at (below 1 while it changes: dynamic resolution).
    pub render_scale: f32,
    /// Where the plane's last frame took its impulses (plane_view.rs `impulses_path`).
    pub impulses_path: Option<Result<TileWindow, String>>,
    /// The time between the last two frames where the view was drawn, in seconds.
    pub frame_seconds: Option<f64>,
}

fn slider(ui: &mut egui::Ui, value: &mut f32, name: &str, label: &str, logarithmic: bool) {
    let (lo, hi) = range_of(name).expect("a numeric parameter");
    let help = crate::noise::params::RANGES
        .iter()
        .find(|r| r.0 == name)
        .map_or("", |r| r.3);
    // The slider's range is the allowed range (noise::params::RANGES), and it never changes a
    // value it did not edit. ω0 spans one turn, −π to π (the kernel repeats past it), shown in
    // degrees too; F0 is logarithmic down to 0.005 (0 at the slider's left end).
    use std::f32::consts::PI;
    let range = if name == "omega0" { -PI..=PI } else { lo..=hi };
    let mut slider = egui::Slider::new(value, range)
        .logarithmic(logarithmic || name == "f0")
        .smallest_positive(0.005)
        .clamping(egui::SliderClamping::Edits);
    if name == "omega0" {
        slider = slider
            .custom_formatter(|v, _| format!("{v:.3} ({:.1}°)", v.to_degrees()))
            .custom_parser(|t| t.split_whitespace().next()?.parse().ok());
    }
    ui.horizontal(|ui| {
        ui.add(slider);
        // The help on the name, not the slider: a tooltip after a drag would cover the next one.
        ui.label(label)
            .on_hover_text(format!("{help}\nURL / CLI / JSON name: {name}"));
    });
}

fn picker<T: PartialEq + Copy>(
    ui: &mut egui::Ui,
    value: &mut T,
    name: &str,
    options: &[(T, &str)],
) -> egui::InnerResponse<()> {
    // Wrapped: six outputs do not fit the panel's width in one row.
    ui.horizontal_wrapped(|ui| {
        ui.label(name)
            .on_hover_text(format!("URL / CLI / JSON name: {name}"));
        for (option, label) in options {
            ui.selectable_value(value, *option, *label);
        }
    })
}

/// A control whose value is taken when its drag ends (or at once when typed or clicked): while
/// it is dragged it shows its own value, kept in egui's memory under `key`.
fn on_release<T: Copy + Send + Sync + 'static>(
    ui: &mut egui::Ui,
    value: &mut T,
    key: impl std::hash::Hash + std::fmt::Debug,
    add: impl FnOnce(&mut egui::Ui, &mut T) -> egui::Response,
) -> egui::Response {
    let id = ui.scope_id().with(key);
    let mut shown = ui.data(|d| d.get_temp::<T>(id)).unwrap_or(*value);
    let response = add(ui, &mut shown);
    if response.dragged() {
        ui.data_mut(|d| d.insert_temp(id, shown));
    } else {
        ui.data_mut(|d| d.remove::<T>(id));
        if response.changed() || response.drag_stopped() {
            *value = shown;
        }
    }
    response
}

/// The sampler's strategies, with their labels.
const STRATEGIES: [(Strategy, &str); 3] = [
    (Strategy::Annulus, "annulus [r, 2r]"),
    (Strategy::Sphere, "sphere r(1+ε)"),
    (Strategy::Random, "random"),
];

/// What a user on WebGL2 (no WebGPU in this browser) gets otherwise.
pub const WEBGL2_DIFFERS: &str = "WebGL2 (this browser has no WebGPU): every mode and setting \
    works and draws the same images; the plane's impulses are made per pixel (WebGL2 has no \
    compute pass for plane_impulses=per-frame) and the surface keeps its samples in data textures \
    instead of storage buffers.";

/// The mode picker and the title, common to every mode.
pub fn header(ui: &mut egui::Ui, state: &mut AppState, backend: &str) {
    ui.heading("gabor-lab");
    ui.label(format!("procedural Gabor noise · {backend}"));
    if backend == "webgl2" {
        ui.add(egui::Label::new(egui::RichText::new(WEBGL2_DIFFERS).small()).wrap());
    }
    picker(
        ui,
        &mut state.mode,
        "mode",
        &[
            (Mode::Plane, "2D noise"),
            (Mode::Samples, "samples"),
            (Mode::Surface, "surface"),
        ],
    );
    ui.separator();
}

/// The sampler's settings and figures (the samples view).
pub fn sampler_controls(ui: &mut egui::Ui, state: &mut AppState, finished: Option<&Finished>) {
    let s = &mut state.sampler;
    let edge = s.box_size.iter().cloned().fold(f64::MAX, f64::min);
    // A run per setting: each is taken when the drag ends, not at every value on the way.
    let _ = on_release(ui, &mut s.radius, "radius", |ui, r| {
        ui.add(egui::Slider::new(r, edge / 400.0..=edge / 2.0).logarithmic(true).clamping(egui::SliderClamping::Edits).text("r min distance"))
            .on_hover_text("No two samples closer than r (the spheres drawn have radius r/2).\nURL / CLI / JSON name: radius")
    });
    let (k_lo, k_hi) = super::state::CANDIDATES_RANGE;
    let _ = on_release(ui, &mut s.candidates, "candidates", |ui, k| {
        ui.add(egui::Slider::new(k, k_lo..=k_hi).logarithmic(true).clamping(egui::SliderClamping::Edits).text("k candidates"))
            .on_hover_text("Candidates tried around an active sample before it is retired.\nURL / CLI / JSON name: candidates")
    });
    let before = s.strategy;
    picker(ui, &mut s.strategy, "strategy", &STRATEGIES);
    if s.strategy != before {
        s.candidates = s.strategy.default_candidates();
    }
    ui.horizontal(|ui| {
        ui.label("box")
            .on_hover_text("The box [0, X] × [0, Y] × [0, Z].\nURL / CLI / JSON name: box");
        for (axis, x) in s.box_size.iter_mut().enumerate() {
            let _ = on_release(ui, x, ("box", axis), |ui, x| {
                ui.add(
                    egui::DragValue::new(x)
                        .range(0.1..=1000.0)
                        .clamp_existing_to_range(false)
                        .speed(0.05),
                )
            });
        }
    });
    ui.horizontal(|ui| {
        ui.label("seed")
            .on_hover_text("URL / CLI / JSON name: seed");
        ui.add(egui::DragValue::new(&mut state.params.seed));
    });
    ui.separator();
    if let Some(f) = finished {
        egui::Grid::new("sample figures")
            .num_columns(2)
            .show(ui, |ui| {
                ui.label("samples");
                ui.label(f.count.to_string());
                ui.end_row();
                ui.label("sampling time");
                ui.label(format!(
                    "{:.3} s ({})",
                    f.seconds,
                    per_second(f.count as f64 / f.seconds.max(1e-9))
                ));
                ui.end_row();
                ui.label("packing φ (balls r/2)");
                ui.label(format!("{:.3}", f.packing));
                ui.end_row();
                ui.label("density");
                ui.label(format!(
                    "{:.4} per unit³",
                    f.count as f64 / f.params.volume()
                ));
                ui.end_row();
                ui.label("smallest distance");
                ui.label(f.min_distance.map_or("(not checked live)".into(), |d| {
                    format!("{d:.6} (r = {})", f.params.radius)
                }));
                ui.end_row();
            });
    }
    ui.label("Drag to orbit, scroll or pinch to zoom, double-click to reframe.");
}

/// A rate in samples per second, in the unit that gives it three digits or so.
pub fn per_second(rate: f64) -> String {
    if rate >= 1e6 {
        format!("{:.2} M samples/s", rate / 1e6)
    } else if rate >= 1e4 {
        format!("{:.0} k samples/s", rate / 1e3)
    } else if rate >= 1e3 {
        format!("{:.1} k samples/s", rate / 1e3)
    } else {
        format!("{rate:.0} samples/s")
    }
}

pub fn controls(ui: &mut egui::Ui, state: &mut AppState, figures: &Figures) -> PanelActions {
    let mut actions = PanelActions::default();

    // One preset lit: the first that the view shows (several may match the same settings).
    let presets = presets::all();
    let shown = presets
        .iter()
        .find(|p| p.is_shown(state))
        .map(|p| p.name.clone());
    let shown = shown.as_deref();
    egui::ComboBox::from_id_salt("preset")
        .selected_text("Presets (paper figures)")
        .show_ui(ui, |ui| {
            for preset in &presets {
                if ui
                    .selectable_label(shown == Some(preset.name.as_str()), &preset.name)
                    .on_hover_text(format!("?{}", preset.query))
                    .clicked()
                {
                    *state = preset.applied_to(state);
                }
            }
        });

    let before = state.params.clone();
    let p = &mut state.params;
    picker(
        ui,
        &mut p.kernel,
        "kernel",
        &[
            (Kernel::Gabor, "gabor"),
            (Kernel::Isotropic, "isotropic"),
            (Kernel::Cosine, "cosine"),
            (Kernel::Anisotropic, "anisotropic"),
        ],
    );
    ui.add_enabled_ui(p.kernel == Kernel::Anisotropic, |ui| {
        slider(ui, &mut p.aspect, "aspect", "aspect (eq. 13)", true);
    });
    slider(ui, &mut p.magnitude, "magnitude", "K magnitude", true);
    slider(ui, &mut p.a, "a", "a bandwidth", true);
    ui.add_enabled_ui(p.kernel != Kernel::Cosine, |ui| {
        slider(ui, &mut p.f0, "f0", "F0 frequency", false);
    });
    ui.add_enabled_ui(
        matches!(p.kernel, Kernel::Gabor | Kernel::Anisotropic),
        |ui| {
            slider(ui, &mut p.omega0, "omega0", "ω0 orientation", false);
        },
    );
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
                (Truncation::Smooth, "smooth"),
            ],
        );
    })
    .response
    .on_hover_text(
        "smooth: the kernel times 1/2 + 1/2 cos(π d²/r²), zero with zero slope at r (no ring in \
         bump maps); it keeps 83 % of the kernel's energy and its bandwidth, so σ is a little \
         lower.",
    );
    lobes::lobe_controls(ui, state, &before);
    let p = &mut state.params;

    ui.separator();
    picker(
        ui,
        &mut p.filtering,
        "filtering",
        &[
            (Filtering::None, "none"),
            (Filtering::Isotropic, "isotropic"),
            (Filtering::Anisotropic, "anisotropic"),
        ],
    );
    ui.add_enabled_ui(p.filtering != Filtering::None, |ui| {
        slider(
            ui,
            &mut p.filter_width,
            "filter_width",
            "filter width s (px)",
            true,
        );
    });
    ui.checkbox(
        &mut state.compare,
        "compare: left unfiltered, right filtered",
    )
    .on_hover_text("URL / CLI / JSON name: compare");
    // The plane is its own texture: its distortion is 1 everywhere (offered on surfaces).
    let outputs: Vec<(Output, &str)> = Output::ALL
        .into_iter()
        .filter(|o| state.mode == Mode::Surface || *o != Output::Distortion)
        .map(|o| (o, o.name()))
        .collect();
    picker(ui, &mut state.params.output, "output", &outputs);
    light::bump_controls(ui, &mut state.params);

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
    resolution_controls(ui, state, figures.render_scale);
    if state.mode != Mode::Plane {
        actions.save_png = ui.button("Save PNG").clicked();
        // The surface shows its own figures (surface_figures).
        return actions;
    }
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
    impulse_controls(ui, state, figures);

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
        ui.label("σ filtered (closed form)");
        ui.label(
            figures
                .sigma_filtered
                .map_or("per fragment".into(), |s| format!("{s:.4}")),
        );
        ui.end_row();
        ui.label(if state.compare { "σ measured (right half)" } else { "σ measured" });
        ui.label(
            figures
                .sigma_measured
                .map_or("…".into(), |s| format!("{s:.4}")),
        );
        ui.end_row();
        if let Some(((fx, fy), (ex, ey))) = figures.peak {
            ui.label("lobe centre measured")
                .on_hover_text("The power-weighted centroid of the measured spectrum's half facing ω0, in cycles per pixel (x right, y down).");
            ui.label(format!("({fx:.4}, {fy:.4}) c/px"));
            ui.end_row();
            ui.label("lobe centre analytic")
                .on_hover_text("F0 (cos ω0, sin ω0) of the kernel as filtered for this view.");
            ui.label(format!("({ex:.4}, {ey:.4}) c/px"));
            ui.end_row();
        }
    });
    actions
}

/// Where the plane's pixels get their impulses: the setting, the path the last frame took (and
/// why not the one asked for), and the frame time to compare them by.
fn impulse_controls(ui: &mut egui::Ui, state: &mut AppState, figures: &Figures) {
    picker(
        ui,
        &mut state.plane_impulses,
        "plane_impulses",
        &[
            (PlaneImpulses::PerPixel, "per pixel"),
            (PlaneImpulses::PerFrame, "once per frame"),
        ],
    )
    .response
    .on_hover_text(
        "per pixel: every pixel makes the impulses of its 3×3 cells (about 183 at the reference \
         demo) to use those within r (about 64). once per frame: a compute pass makes each cell's \
         impulses once and every pixel reads those in reach (about 86). The same noise; which is \
         faster depends on the GPU (software renderers compute faster than they read memory).",
    );
    let path = match &figures.impulses_path {
        Some(Ok(w)) => format!(
            "made once: {}×{} cells, {:.1} MB",
            w.size[0],
            w.size[1],
            w.cell_count() as f64 * f64::from(w.capacity) * 16.0 / 1e6
        ),
        Some(Err(why)) if state.plane_impulses == PlaneImpulses::PerFrame => {
            format!("made per pixel: {why}")
        }
        _ => "made per pixel".into(),
    };
    ui.add(egui::Label::new(path).wrap());
    if let Some(seconds) = figures.frame_seconds {
        ui.label(format!("last draw on the GPU: {:.0} ms", seconds * 1e3))
            .on_hover_text("The view's last draw, from its submission to the GPU to its completion (drag or zoom the view to measure).");
    }
}

/// Dynamic resolution: the setting, and the scale while it is below 1.
fn resolution_controls(ui: &mut egui::Ui, state: &mut AppState, scale: f32) {
    ui.horizontal(|ui| {
        ui.checkbox(&mut state.dynamic_resolution, "dynamic resolution")
            .on_hover_text("While the view changes, draw it at a lower resolution so that frames keep coming (full resolution again when it rests; readPixels and Save PNG always get full resolution).\nURL / CLI / JSON name: dynamic_resolution");
        if scale < 1.0 {
            ui.label(format!("now {:.0} %", scale * 100.0));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::on_release;

    /// One frame of a 400 × 300 screen with these events, the slider alone in it.
    fn frame(ctx: &egui::Context, events: Vec<egui::Event>, value: &mut f64) -> egui::Rect {
        let input = egui::RawInput {
            events,
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(400.0, 300.0),
            )),
            ..Default::default()
        };
        let mut rect = egui::Rect::NOTHING;
        let mut output = ctx.run_ui(input, |ui| {
            rect = on_release(ui, value, "r", |ui, v| {
                ui.add(egui::Slider::new(v, 0.0..=2.0))
            })
            .rect;
        });
        output.textures_delta.clear(); // no renderer here
        rect
    }

    #[test]
    fn a_dragged_slider_is_taken_when_the_drag_ends() {
        let ctx = egui::Context::default();
        let mut value = 1.0;
        let rect = frame(&ctx, vec![], &mut value);
        let y = rect.center().y;
        let at = |x: f32| egui::pos2(rect.left() + x, y);
        let button = |pos, pressed| egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        let knob = at(rect.width() * 0.25);
        frame(&ctx, vec![egui::Event::PointerMoved(knob)], &mut value);
        frame(&ctx, vec![button(knob, true)], &mut value);
        for x in [10.0, 20.0, 30.0, 5.0] {
            frame(&ctx, vec![egui::Event::PointerMoved(at(x))], &mut value);
            assert_eq!(value, 1.0, "taken while dragged, at x = {x}");
        }
        frame(&ctx, vec![button(at(5.0), false)], &mut value);
        frame(&ctx, vec![], &mut value);
        assert!(value < 0.5, "the value where the drag ended, {value}");
    }

    #[test]
    fn the_orientation_slider_spans_one_turn_and_leaves_a_linked_value_alone() {
        // The ω0 slider drawn, then clicked at `at` (0 to 1) along its track.
        let draw = |value: &mut f32, click: Option<f32>| {
            let ctx = egui::Context::default();
            // One frame; where the slider is and its track's width.
            let run = |events: Vec<egui::Event>, value: &mut f32| {
                let input = egui::RawInput {
                    events,
                    ..Default::default()
                };
                let mut drawn = (egui::Rect::NOTHING, 0.0);
                let mut output = ctx.run_ui(input, |ui| {
                    super::slider(ui, value, "omega0", "ω0 orientation", false);
                    drawn = (ui.min_rect(), ui.spacing().slider_width);
                });
                output.textures_delta.clear(); // no renderer here
                drawn
            };
            let (track, width) = run(vec![], value);
            if let Some(at) = click {
                let pos = egui::pos2(track.left() + at * (width - 1.0), track.center().y);
                let button = |pressed| egui::Event::PointerButton {
                    pos,
                    button: egui::PointerButton::Primary,
                    pressed,
                    modifiers: egui::Modifiers::NONE,
                };
                run(vec![egui::Event::PointerMoved(pos), button(true)], value);
                run(vec![button(false)], value);
            }
        };
        use std::f32::consts::PI;
        // A link's ω0 = 4 (allowed: −2π…2π) is shown, not clamped to the slider's turn.
        let mut linked = 4.0;
        draw(&mut linked, None);
        assert_eq!(linked, 4.0);
        // The track's two ends are −π and π.
        let (mut left, mut right) = (0.0, 0.0);
        draw(&mut left, Some(0.0));
        draw(&mut right, Some(1.0));
        assert!((left + PI).abs() < 0.05, "left end {left}");
        assert!((right - PI).abs() < 0.05, "right end {right}");
    }
}
