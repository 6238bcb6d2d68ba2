//! The side panel: a slider or picker for every parameter, the colour map, presets, and the
//! analytic figures beside the measured ones. Each control's tooltip gives its URL/CLI name.

use super::presets;
use super::samples_view::Finished;
use super::state::{AppState, Mode, ZOOM_RANGE};
use crate::noise::params::range_of;
use crate::noise::params::{Filtering, Method, Output};
use crate::noise::surface::{Falloff, Orientation};
use crate::noise::{Colormap, Kernel, Truncation};
use crate::sampling::Strategy;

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
    pub peak: Option<(f64, f64)>,
    pub backend: String,
    /// The scale the view draws at (below 1 while it changes: dynamic resolution).
    pub render_scale: f32,
}

fn slider(ui: &mut egui::Ui, value: &mut f32, name: &str, label: &str, logarithmic: bool) {
    let (lo, hi) = range_of(name).expect("a numeric parameter");
    let help = crate::noise::params::RANGES
        .iter()
        .find(|r| r.0 == name)
        .map_or("", |r| r.3);
    // The slider's range is the allowed range (noise::params::RANGES), and it never changes
    // a value it did not edit.
    ui.add(
        egui::Slider::new(value, lo..=hi)
            .logarithmic(logarithmic)
            .clamping(egui::SliderClamping::Edits)
            .text(label),
    )
    .on_hover_text(format!("{help}\nURL / CLI / JSON name: {name}"));
}

fn picker<T: PartialEq + Copy>(
    ui: &mut egui::Ui,
    value: &mut T,
    name: &str,
    options: &[(T, &str)],
) -> egui::InnerResponse<()> {
    ui.horizontal(|ui| {
        ui.label(name)
            .on_hover_text(format!("URL / CLI / JSON name: {name}"));
        for (option, label) in options {
            ui.selectable_value(value, *option, *label);
        }
    })
}

/// The sampler's strategies, with their labels.
const STRATEGIES: [(Strategy, &str); 3] = [
    (Strategy::Annulus, "annulus [r, 2r]"),
    (Strategy::Sphere, "sphere r(1+ε)"),
    (Strategy::Random, "random"),
];

/// The mode picker and the title, common to every mode.
pub fn header(ui: &mut egui::Ui, state: &mut AppState, backend: &str) {
    ui.heading("gabor-lab");
    ui.label(format!("procedural Gabor noise · {backend}"));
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

/// What the surface panel reports: the mesh (name, triangles, polygonization seconds of the
/// evolving surface), the samples (count, density λ3), the kernel radius in object units, σ, and
/// the lookup's visits per fragment.
pub struct SurfaceFigures {
    pub mesh: Option<(String, usize, Option<f64>)>,
    pub samples: Option<(usize, f64)>,
    pub kernel_radius: f32,
    pub sigma: Option<f64>,
    pub visits: Option<crate::noise::surface::VisitStats>,
    /// The mesh's own `uv_scale` (None inside: it has no texture coordinates; None: no mesh).
    pub texture_scale: Option<Option<f32>>,
    /// The `uv_scale` the noise uses.
    pub uv_scale: f32,
    /// The distortion over the visible surface (`output = distortion`).
    pub distortion: Option<super::distortion_figures::DistortionFigures>,
}

/// The methods in the pickers, with their labels.
const METHODS: [(Method, &str); 3] = [
    (Method::SetupFree, "setup-free"),
    (Method::Solid, "solid"),
    (Method::Uv, "uv"),
];

/// How the noise goes on the surface, what the left half shows beside it, and the texture
/// coordinates' scale where a half uses them.
fn method_controls(ui: &mut egui::Ui, state: &mut AppState, texture_scale: Option<Option<f32>>) {
    picker(ui, &mut state.params.method, "method", &METHODS)
        .response
        .on_hover_text(
            "setup-free: the paper's noise, from 3D samples projected on each tangent plane; \
         solid: 3D noise the surface cuts (Lagae and Drettakis 2011); uv: the 2D noise through \
         the mesh's texture coordinates.",
        );
    ui.horizontal(|ui| {
        ui.label("versus").on_hover_text(
            "The method the left half of the view shows, beside method on the right.\nURL / CLI / JSON name: versus",
        );
        ui.selectable_value(&mut state.versus, None, "none");
        for (method, label) in METHODS {
            ui.selectable_value(&mut state.versus, Some(method), label);
        }
    });
    let uses_uv = state.params.method == Method::Uv || state.versus == Some(Method::Uv);
    if !uses_uv {
        return;
    }
    let own = texture_scale.flatten();
    ui.horizontal(|ui| {
        let mut auto = state.params.uv_scale.is_none();
        if ui
            .checkbox(&mut auto, "auto")
            .on_hover_text("uv_scale=auto: the mesh's own, one noise pixel per object unit on average (the root of the surface's area over its area in texture space).\nURL / CLI / JSON name: uv_scale")
            .changed()
        {
            state.params.uv_scale = if auto { None } else { Some(own.unwrap_or(1.0)) };
        }
        match &mut state.params.uv_scale {
            Some(scale) => slider(ui, scale, "uv_scale", "uv scale", true),
            None => {
                ui.label(match own {
                    Some(v) => format!("uv scale {v:.1} (the mesh's)"),
                    None => "uv scale: the mesh has no texture coordinates".to_string(),
                });
            }
        }
    });
}

/// The surface view's own settings, then the noise parameters (which mean the same on a mesh:
/// meshes are scaled to 256 units).
pub fn surface_controls(
    ui: &mut egui::Ui,
    state: &mut AppState,
    figures: Option<SurfaceFigures>,
) -> SurfaceActions {
    let mut open = false;
    ui.horizontal(|ui| {
        ui.label("mesh").on_hover_text(
            "A built-in mesh, or drop a .glb / .gltf file on the view.\nURL / CLI name: mesh",
        );
        egui::ComboBox::from_id_salt("mesh")
            .selected_text(state.surface.mesh.clone())
            .show_ui(ui, |ui| {
                for name in crate::mesh::BUILTIN_NAMES {
                    ui.selectable_value(&mut state.surface.mesh, name.to_string(), name);
                }
            });
        open = ui
            .button("Open file…")
            .on_hover_text("A .glb or a .gltf with embedded buffers (or drop it on the view)")
            .clicked();
    });
    method_controls(ui, state, figures.as_ref().and_then(|f| f.texture_scale));
    let s = &mut state.sampler;
    let before = s.strategy;
    picker(ui, &mut s.strategy, "strategy", &STRATEGIES)
        .response
        .on_hover_text(
            "How the 3D samples are made: Bridson's Poisson-disk sampling (sphere, annulus), or as \
         many placed uniformly at random (the paper's Figure 5).",
        );
    if s.strategy != before {
        s.candidates = s.strategy.default_candidates();
    }
    picker(
        ui,
        &mut state.surface.falloff,
        "falloff",
        &[
            (Falloff::Gaussian, "gaussian"),
            (Falloff::Linear, "linear (paper)"),
        ],
    );
    ui.horizontal(|ui| {
        ui.label("direction").on_hover_text(
            "The global direction the tangent frame follows.\nURL / CLI name: direction",
        );
        for x in state.surface.direction.iter_mut() {
            ui.add(
                egui::DragValue::new(x)
                    .range(-1.0..=1.0)
                    .clamp_existing_to_range(false)
                    .speed(0.02),
            );
        }
    });
    picker(
        ui,
        &mut state.surface.orientation,
        "orientation",
        &[
            (Orientation::Direction, "direction"),
            (Orientation::Curvature, "curvature"),
            (Orientation::Tangent, "tangent"),
        ],
    );
    if crate::mesh::evolves(&state.surface.mesh) {
        evolution_controls(ui, state);
    }
    ui.checkbox(&mut state.surface.show_samples, "show the samples near the surface")
        .on_hover_text("Marks each Poisson-disk sample that lies near the surface, at its projection.\nURL / CLI name: show_samples");
    let direction_reset = !super::state::normalizes(state.surface.direction);
    if direction_reset {
        state.surface.direction = [0.0, 1.0, 0.0];
    }
    if let Some(figures) = figures {
        surface_figures(ui, &figures);
    }
    ui.label(
        "Drag to orbit, scroll or pinch to zoom. Magenta: the per-fragment sample cap was hit.",
    );
    ui.separator();
    SurfaceActions {
        open_file: open,
        message: direction_reset.then(|| {
            "direction: a vector this short (or long) has no direction; it became 0,1,0".to_string()
        }),
    }
}

/// The evolving surface's time, play/pause, speed and resolution.
fn evolution_controls(ui: &mut egui::Ui, state: &mut AppState) {
    let s = &mut state.surface;
    ui.horizontal(|ui| {
        let label = if s.play { "Pause" } else { "Play" };
        if ui
            .button(label)
            .on_hover_text("URL / CLI name: play")
            .clicked()
        {
            s.play = !s.play;
        }
        ui.add(
            egui::Slider::new(&mut s.time, 0.0..=crate::mesh::metaballs::PERIOD)
                .clamping(egui::SliderClamping::Never)
                .text("time s"),
        )
        .on_hover_text(
            "The surface's time in seconds: a link shows the same frame.\nURL / CLI name: time",
        );
    });
    let (lo, hi) = super::state::SPEED_RANGE;
    ui.add(
        egui::Slider::new(&mut s.speed, lo..=hi)
            .logarithmic(true)
            .text("speed"),
    )
    .on_hover_text("Seconds of the surface's time per second shown.\nURL / CLI name: speed");
    let (lo, hi) = crate::mesh::metaballs::RESOLUTION_RANGE;
    ui.add(egui::Slider::new(&mut s.resolution, lo..=hi).text("resolution"))
        .on_hover_text("Cells along the box for the polygonization (Surface Nets).\nURL / CLI name: resolution");
}

/// The surface's own figures: the mesh, the samples, the kernel in object units, σ, and how many
/// samples the lookup meets per fragment.
fn surface_figures(ui: &mut egui::Ui, figures: &SurfaceFigures) {
    egui::Grid::new("surface figures").num_columns(2).show(ui, |ui| {
        if let Some((name, triangles, seconds)) = &figures.mesh {
            ui.label(name.as_str());
            match seconds {
                Some(s) => ui.label(format!("{triangles} triangles, polygonized in {:.1} ms", s * 1e3)),
                None => ui.label(format!("{triangles} triangles")),
            };
            ui.end_row();
        }
        ui.label("kernel radius r");
        ui.label(format!("{:.2} units (object 256)", figures.kernel_radius));
        ui.end_row();
        if let Some((count, density)) = figures.samples {
            ui.label("samples, λ3");
            ui.label(format!("{count}, {density:.3e} per unit³"));
            ui.end_row();
        }
        if let Some(sigma) = figures.sigma {
            ui.label("σ (surface)");
            ui.label(format!("{sigma:.4}"));
            ui.end_row();
        }
        if let Some(d) = &figures.distortion {
            ui.label("distortion").on_hover_text(
                "The local frequency the method puts on the surface over F0, over the visible surface (right half's method, or both halves with versus).",
            );
            ui.label(format!("mean {:.3}, from {:.3} to {:.3}", d.mean, d.min, d.max));
            ui.end_row();
        }
        if figures.texture_scale.is_some() {
            ui.label("uv scale");
            ui.label(match figures.texture_scale.flatten() {
                Some(own) => format!("{:.1} px per texture unit (the mesh's {own:.1})", figures.uv_scale),
                None => "no texture coordinates".to_string(),
            });
            ui.end_row();
        }
        if let Some(v) = &figures.visits {
            ui.label("samples per fragment")
                .on_hover_text("At the mesh's vertices (CPU twin): those that can contribute (what the cap counts), their most, and those the lookup's reach holds.");
            ui.label(format!(
                "{:.0} contribute (most {}), {:.0} in reach",
                v.mean_contributing, v.max_contributing, v.mean_in_reach
            ));
            ui.end_row();
            ui.label("cap hits");
            ui.label(format!(
                "{} of {} vertices (cap {})",
                v.cap_hits,
                v.points,
                crate::noise::surface::MAX_VISITS
            ));
            ui.end_row();
        }
    });
}

/// What the surface panel asks for: the file dialog, and a message about a value it changed.
pub struct SurfaceActions {
    pub open_file: bool,
    pub message: Option<String>,
}

/// The sampler's settings and figures (the samples view).
pub fn sampler_controls(ui: &mut egui::Ui, state: &mut AppState, finished: Option<&Finished>) {
    let s = &mut state.sampler;
    let edge = s.box_size.iter().cloned().fold(f64::MAX, f64::min);
    ui.add(egui::Slider::new(&mut s.radius, edge / 400.0..=edge / 2.0).logarithmic(true).clamping(egui::SliderClamping::Edits).text("r min distance"))
        .on_hover_text("No two samples closer than r (the spheres drawn have radius r/2).\nURL / CLI / JSON name: radius");
    let (k_lo, k_hi) = super::state::CANDIDATES_RANGE;
    ui.add(egui::Slider::new(&mut s.candidates, k_lo..=k_hi).logarithmic(true).clamping(egui::SliderClamping::Edits).text("k candidates"))
        .on_hover_text("Candidates tried around an active sample before it is retired.\nURL / CLI / JSON name: candidates");
    let before = s.strategy;
    picker(ui, &mut s.strategy, "strategy", &STRATEGIES);
    if s.strategy != before {
        s.candidates = s.strategy.default_candidates();
    }
    ui.horizontal(|ui| {
        ui.label("box")
            .on_hover_text("The box [0, X] × [0, Y] × [0, Z].\nURL / CLI / JSON name: box");
        for x in s.box_size.iter_mut() {
            ui.add(
                egui::DragValue::new(x)
                    .range(0.1..=1000.0)
                    .clamp_existing_to_range(false)
                    .speed(0.05),
            );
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
                    "{:.3} s ({:.0} k/s)",
                    f.seconds,
                    f.count as f64 / f.seconds.max(1e-9) / 1e3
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

pub fn controls(ui: &mut egui::Ui, state: &mut AppState, figures: &Figures) -> PanelActions {
    let mut actions = PanelActions::default();

    egui::ComboBox::from_id_salt("preset")
        .selected_text("Presets (paper figures)")
        .show_ui(ui, |ui| {
            for preset in presets::all() {
                if ui
                    .selectable_label(preset.is_shown(state), &preset.name)
                    .on_hover_text(format!("?{}", preset.query))
                    .clicked()
                {
                    *state = preset.applied_to(state);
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
    let outputs = [
        (Output::Noise, "noise"),
        (Output::Phase, "phase"),
        (Output::Intensity, "intensity"),
        (Output::Phasor, "phasor"),
        (Output::Distortion, "distortion"),
    ];
    // The plane is its own texture: its distortion is 1 everywhere (offered on surfaces).
    let shown = if state.mode == Mode::Surface { 5 } else { 4 };
    picker(ui, &mut state.params.output, "output", &outputs[..shown]);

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
    actions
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

/// The link to what the view shows (the page's address with the current query; the address bar
/// follows it too) and a button that copies it. Returns messages for the user.
pub fn share_link(ui: &mut egui::Ui, state: &AppState) -> Vec<String> {
    ui.separator();
    let query = state.to_query();
    let link = super::shared::page_address().map_or_else(
        || format!("?{query}"),
        |base| {
            if query.is_empty() {
                base
            } else {
                format!("{base}?{query}")
            }
        },
    );
    let mut messages = Vec::new();
    ui.horizontal(|ui| {
        ui.label("Link to this setting");
        if ui.button("Copy link").clicked() {
            ui.ctx().copy_text(link.clone());
            messages.push("Link copied".to_string());
        }
    });
    ui.add(egui::Label::new(egui::RichText::new(&link).monospace().small()).wrap())
        .on_hover_text("The page's address follows the settings too: reload or share it.");
    messages
}
