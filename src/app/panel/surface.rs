//! The surface mode's part of the panel: the method and its comparison, the mesh, the samples
//! and the orientation, the evolving surface, and the figures under them.

use super::{STRATEGIES, picker, slider};
use crate::app::state::AppState;
use crate::noise::params::Method;
use crate::noise::surface::{Falloff, Orientation};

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
    pub distortion: Option<crate::app::distortion_figures::DistortionFigures>,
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
    // A noise fitted to a photograph's pixels is too fine for a mesh's samples: magnified here.
    slider(
        ui,
        &mut state.params.surface_scale,
        "surface_scale",
        "surface scale",
        true,
    );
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
    let mut picked = false;
    ui.horizontal(|ui| {
        ui.label("mesh").on_hover_text(
            "A built-in mesh, or drop a .glb / .gltf file on the view.\nURL / CLI name: mesh",
        );
        egui::ComboBox::from_id_salt("mesh")
            .selected_text(state.surface.mesh.clone())
            .show_ui(ui, |ui| {
                for name in crate::mesh::BUILTIN_NAMES {
                    if ui
                        .selectable_value(&mut state.surface.mesh, name.to_string(), name)
                        .clicked()
                    {
                        picked = true;
                    }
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
    if state.surface.orientation == Orientation::Curvature {
        ui.add(
            egui::Label::new(
                egui::RichText::new(
                    "Stripes run across the line of greatest curvature (ω0 = 90° runs them along \
                     it). Where the two curvatures are equal in size (umbilics; the metaballs' \
                     necks, convex one way and concave the other) that line turns by 90°: the \
                     field fades to the direction there, across about a triangle, which can show \
                     as a seam.",
                )
                .small(),
            )
            .wrap(),
        );
    }
    if crate::mesh::evolves(&state.surface.mesh) {
        evolution_controls(ui, state);
    }
    ui.checkbox(&mut state.surface.show_samples, "show the samples near the surface")
        .on_hover_text("Marks each Poisson-disk sample that lies near the surface, at its projection.\nURL / CLI name: show_samples");
    let direction_reset = !crate::app::state::normalizes(state.surface.direction);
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
        reframe: picked,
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
    let (lo, hi) = crate::app::state::SPEED_RANGE;
    ui.add(
        egui::Slider::new(&mut s.speed, lo..=hi)
            .logarithmic(true)
            .text("speed"),
    )
    .on_hover_text("Seconds of the surface's time per second shown.\nURL / CLI name: speed");
    let (lo, hi) = crate::mesh::metaballs::RESOLUTION_RANGE;
    ui.add(egui::Slider::new(&mut s.resolution, lo..=hi).text("resolution"))
        .on_hover_text("Cells along the box for the polygonization (marching cubes).\nURL / CLI name: resolution");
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
            ui.label(format!("{:.3} ({:.3} to {:.3})", d.mean, d.min, d.max));
            ui.end_row();
        }
        if figures.texture_scale.is_some() {
            ui.label("uv scale");
            ui.label(match figures.texture_scale.flatten() {
                Some(own) => format!("{:.1} px per unit (mesh: {own:.1})", figures.uv_scale),
                None => "no texture coordinates".to_string(),
            });
            ui.end_row();
        }
        if let Some(v) = &figures.visits {
            ui.label("samples per fragment")
                .on_hover_text("At the mesh's vertices (CPU twin): those that can contribute (what the cap counts) and their most.");
            ui.label(format!(
                "{:.0} contribute (most {})",
                v.mean_contributing, v.max_contributing
            ));
            ui.end_row();
            ui.label("in the lookup's reach")
                .on_hover_text("At the mesh's vertices: the samples the grid lookup visits, contributing or not.");
            ui.label(format!("{:.0}", v.mean_in_reach));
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
    /// A shape was picked: the camera frames it once shown.
    pub reframe: bool,
    pub message: Option<String>,
}
