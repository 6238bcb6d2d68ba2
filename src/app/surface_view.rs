//! The surface view: setup-free noise on a mesh (the paper's section 3) with an orbit camera.
//! The samples come from a time-sliced Bridson run (with its progress bar); the mesh from the
//! built-in shapes or a glTF file. Bad files and refused settings leave the last good state.

mod figures;

use super::distortion_figures::DistortionReadback;
use super::progress::show_progress;
use super::state::AppState;
use crate::gpu::camera::OrbitCamera;
use crate::gpu::surface_mesh::MeshUpload;
use crate::gpu::surface_pass::{SurfaceFrame, SurfacePass, SurfaceTarget};
use crate::jobs::mesh::{MeshFile, MeshJob, PreparedMesh};
use crate::jobs::sampling::SamplingJob;
use crate::mesh::{Evolution, Mesh};
use crate::noise::Params;
use crate::noise::kernel::support_radius;
use crate::noise::params::{Method, Output};
use crate::noise::surface::{
    Falloff, OBJECT_SIZE, Orientation, SurfaceNoise, SurfaceSamples, VisitStats, mesh_guides,
    method_variance, resolved_uv_scale, sampler_params_for,
};
use crate::sampling::{PoissonParams, Strategy};
use eframe::egui_wgpu::RenderState;

pub struct SurfaceView {
    pass: SurfacePass,
    pub target: SurfaceTarget,
    pub texture_id: egui::TextureId,
    /// The mesh on the GPU.
    pub mesh: Option<ShownMesh>,
    job: Option<SamplingJob>,
    /// The sample set on the GPU: its parameters and density.
    samples: Option<(PoissonParams<3>, f64, usize)>,
    refused: Option<PoissonParams<3>>,
    /// σ of each method (by `Method::id`) for the current (params, falloff, density), computed
    /// when first asked for.
    sigma: Option<(Params, Falloff, f64, [Option<f64>; 3])>,
    /// The sampler's parameters for (params, falloff, strategy): derived once, not every frame
    /// (the density integrates the falloff).
    sampler: Option<(Params, Falloff, Strategy, PoissonParams<3>)>,
    /// The noise for (params, falloff, direction): made once, not every frame (a table of lobes
    /// integrates each lobe's falloff for its gain).
    noise: Option<(Params, Falloff, [f32; 3], SurfaceNoise)>,
    /// The methods last drawn (right and left): what a refused method goes back to.
    methods_shown: (Method, Option<Method>),
    /// Draws so far, and the distortion figures' read-back of the last.
    draws: u64,
    distortion: DistortionReadback,
    drawn: Option<(SurfaceFrame, [u32; 2], u64)>,
    generation: u64,
    /// The samples' lookup grid on the CPU.
    grid: Option<crate::sampling::Grid>,
    /// The lookup's figures at the mesh's vertices, and what they were measured for.
    visits: Option<(VisitKey, VisitStats)>,
    /// A model file loading off the frame.
    loading: Option<MeshJob>,
    /// A loaded file going to the GPU a slice per frame (the mesh shown stays until it is done).
    uploading: Option<Uploading>,
    /// The state's mesh name when the file's load started: another name chosen since drops it.
    load_replaces: String,
    /// Whether the next mesh shown gets the camera that frames it (a shape picked in the panel).
    reframe: bool,
    /// The camera the last framing put (see `camera_is_the_apps`).
    framed: Option<[f32; 3]>,
}

/// A prepared file mesh on its way to the GPU.
struct Uploading {
    upload: MeshUpload,
    prepared: PreparedMesh,
    file: MeshFile,
}

pub use crate::jobs::mesh::UPLOAD_BUDGET;

/// What the visit figures depend on: the mesh, the samples, and the support.
#[derive(Clone, Debug, PartialEq)]
struct VisitKey {
    mesh: String,
    samples: PoissonParams<3>,
    noise: SurfaceNoise,
}

/// The most mesh vertices the visit figures are measured at.
const VISIT_PROBES: usize = 400;

/// The mesh on the GPU and what it was made from.
pub struct ShownMesh {
    pub name: String,
    pub triangles: usize,
    /// The evolving surface's time and resolution (None for a fixed mesh).
    pub evolution: Option<Evolution>,
    /// The line field the frame follows on it.
    pub orientation: Orientation,
    /// The mesh in object space, kept to recompute its line field for another orientation.
    object: Mesh,
    /// How long its polygonization took (the evolving surface), seconds.
    pub polygonize_seconds: Option<f64>,
    /// Its default `uv_scale` (`Mesh::texture_scale`); None: it has no texture coordinates.
    pub texture_scale: Option<f32>,
    /// The file it came from (None for a built-in shape): loaded again for another orientation
    /// or on a new device.
    pub file: Option<MeshFile>,
}

impl SurfaceView {
    pub fn new(render_state: &RenderState) -> Self {
        let device = &render_state.device;
        let target = SurfaceTarget::new(device, 256, 256);
        let texture_id = render_state.renderer.write().register_native_texture(
            device,
            &target.noise.colour_view,
            wgpu::FilterMode::Linear,
        );
        Self {
            pass: SurfacePass::new(device),
            target,
            texture_id,
            mesh: None,
            job: None,
            samples: None,
            refused: None,
            sigma: None,
            sampler: None,
            noise: None,
            methods_shown: (Method::SetupFree, None),
            draws: 0,
            distortion: DistortionReadback::default(),
            reframe: false,
            framed: None,
            drawn: None,
            generation: 0,
            grid: None,
            visits: None,
            loading: None,
            uploading: None,
            load_replaces: String::new(),
        }
    }

    /// Starts loading a model file off the frame (replacing a load still running); it is shown
    /// once decoded, prepared and uploaded, with the line field of `orientation`.
    pub fn load_file(&mut self, file: MeshFile, state: &AppState) {
        self.uploading = None;
        self.loading = Some(MeshJob::start(file, state.surface.orientation));
        self.load_replaces = state.surface.mesh.clone();
    }

    /// The file being loaded: its name, seconds since the start, and the part uploaded once it
    /// is on its way to the GPU.
    pub fn loading(&self) -> Option<(String, f64, Option<f32>)> {
        if let Some(u) = &self.uploading {
            let fraction = u.upload.fraction(&u.prepared.mesh);
            return Some((u.file.name.clone(), 0.0, Some(fraction)));
        }
        let job = self.loading.as_ref()?;
        Some((job.file.name.clone(), job.seconds(), None))
    }

    /// The file the mesh shown came from.
    pub fn shown_file(&self) -> Option<&MeshFile> {
        self.mesh.as_ref().and_then(|m| m.file.as_ref())
    }

    /// Takes a finished load into an upload, and the upload a slice further (`UPLOAD_BUDGET`);
    /// shows the mesh once all of it is on the GPU (naming it in `state`).
    fn advance_file(&mut self, render_state: &RenderState, state: &mut AppState) -> Vec<String> {
        let mut messages = Vec::new();
        let loaded = self.loading.as_mut().and_then(MeshJob::poll);
        if let Some(loaded) = loaded {
            let file = self.loading.take().expect("a load in progress").file;
            match loaded.and_then(|prepared| {
                let upload = MeshUpload::begin(&render_state.device, &prepared.mesh)?;
                Ok((upload, prepared))
            }) {
                Ok((upload, prepared)) => {
                    self.uploading = Some(Uploading {
                        upload,
                        prepared,
                        file,
                    })
                }
                Err(e) => messages.push(format!(
                    "{} not loaded: {e}; the previous mesh stays",
                    file.name
                )),
            }
        }
        let Some(u) = &mut self.uploading else {
            return messages;
        };
        let guides = u.prepared.guides.as_deref();
        if !u
            .upload
            .step(&render_state.queue, &u.prepared.mesh, guides, UPLOAD_BUDGET)
        {
            return messages;
        }
        let Uploading {
            upload,
            prepared,
            file,
        } = self.uploading.take().expect("checked above");
        self.pass.show_uploaded(upload);
        messages.extend(prepared.notes);
        state.surface.mesh = file.name.clone();
        self.mesh = Some(ShownMesh {
            name: file.name.clone(),
            triangles: prepared.mesh.triangle_count(),
            evolution: None,
            orientation: prepared.orientation,
            texture_scale: prepared.mesh.texture_scale(),
            object: prepared.mesh,
            polygonize_seconds: None,
            file: Some(file),
        });
        self.generation += 1;
        messages
    }

    /// Puts a mesh already in object space on the GPU.
    fn show_mesh(
        &mut self,
        render_state: &RenderState,
        name: &str,
        object: Mesh,
        evolution: Option<Evolution>,
        orientation: Orientation,
    ) -> Result<Vec<String>, String> {
        let mut notes = Vec::new();
        let guides = mesh_guides(&object, orientation).unwrap_or_else(|note| {
            notes.push(format!("orientation={}: {note}", orientation.name()));
            None
        });
        self.pass.set_mesh(
            &render_state.device,
            &render_state.queue,
            &object,
            guides.as_deref(),
        )?;
        let polygonize_seconds = self.mesh.as_ref().and_then(|m| m.polygonize_seconds);
        self.mesh = Some(ShownMesh {
            name: name.to_string(),
            triangles: object.triangle_count(),
            evolution,
            orientation,
            texture_scale: object.texture_scale(),
            object,
            polygonize_seconds,
            file: None,
        });
        self.generation += 1;
        Ok(notes)
    }

    /// Loads the built-in mesh the state names (if it is not the one shown: another name, another
    /// time or resolution of the evolving surface, another orientation), restarts the sampler
    /// when its parameters changed, and advances it. Returns messages for the user.
    pub fn advance(&mut self, render_state: &RenderState, state: &mut AppState) -> Vec<String> {
        let mut messages = self.advance_file(render_state, state);
        let surface = &state.surface;
        let wanted = surface.mesh.as_str();
        let evolution = crate::mesh::evolves(wanted).then_some(Evolution {
            time: surface.time,
            resolution: surface.resolution,
            curvature: surface.orientation == Orientation::Curvature,
        });
        let shown = self.mesh.as_ref();
        let same_shape = shown.is_some_and(|m| m.name == wanted && m.evolution == evolution);
        if wanted != self.load_replaces {
            // A shape chosen since the file's load started is the next load: the file is dropped.
            self.loading = None;
            self.uploading = None;
        }
        if !same_shape && crate::mesh::BUILTIN_NAMES.contains(&wanted) {
            let started = web_time::Instant::now();
            let evolution_or_default = evolution.unwrap_or(Evolution {
                time: 0.0,
                resolution: crate::mesh::metaballs::DEFAULT_RESOLUTION,
                curvature: false,
            });
            match crate::mesh::builtin_in_object_space(wanted, OBJECT_SIZE, evolution_or_default) {
                Ok(object) => {
                    let seconds = started.elapsed().as_secs_f64();
                    match self.show_mesh(
                        render_state,
                        wanted,
                        object,
                        evolution,
                        surface.orientation,
                    ) {
                        Ok(notes) => messages.extend(notes),
                        Err(e) => messages.push(format!("mesh {wanted}: {e}")),
                    }
                    if let Some(m) = &mut self.mesh {
                        m.polygonize_seconds = evolution.map(|_| seconds);
                    }
                }
                Err(e) => messages.push(format!("mesh {wanted}: {e}")),
            }
        } else if let Some(job) = self
            .loading
            .take_if(|job| job.orientation != surface.orientation)
        {
            // The orientation changed while its file loads: load it with the new one.
            self.loading = Some(MeshJob::start(job.file, surface.orientation));
        } else if let Some(file) = self.mesh.as_ref().and_then(|m| {
            let stale = m.orientation != surface.orientation;
            let pending = self.loading.is_some() || self.uploading.is_some();
            (stale && !pending).then(|| m.file.clone()).flatten()
        }) {
            // A file's line field comes from its load (off the frame): load it again.
            self.loading = Some(MeshJob::start(file, surface.orientation));
            self.load_replaces = wanted.to_string();
        } else if let Some(m) = self
            .mesh
            .take_if(|m| m.orientation != surface.orientation && m.file.is_none())
        {
            // A shape: only the line field changes, the same mesh with the other field.
            let (name, evolution) = (m.name.clone(), m.evolution);
            let polygonize_seconds = m.polygonize_seconds;
            match self.show_mesh(
                render_state,
                &name,
                m.object,
                evolution,
                surface.orientation,
            ) {
                Ok(notes) => messages.extend(notes),
                Err(e) => messages.push(format!("mesh {name}: {e}")),
            }
            if let Some(m) = &mut self.mesh {
                m.polygonize_seconds = polygonize_seconds;
            }
        }
        messages.extend(self.check_methods(state));
        let (falloff, strategy) = (state.surface.falloff, state.sampler.strategy);
        // The noise a surface draws: `surface_scale` magnifies it (Params::on_surface).
        let noise = state.params.on_surface();
        if !self
            .sampler
            .as_ref()
            .is_some_and(|(p, f, s, _)| *p == noise && *f == falloff && *s == strategy)
        {
            self.sampler = Some((
                noise.clone(),
                falloff,
                strategy,
                sampler_params_for(&noise, falloff, strategy),
            ));
        }
        let params = self
            .sampler
            .as_ref()
            .map(|s| s.3.clone())
            .expect("set above");
        let current = self
            .job
            .as_ref()
            .map(|j| &j.params)
            .or(self.samples.as_ref().map(|s| &s.0));
        if current != Some(&params) && self.refused.as_ref() != Some(&params) {
            match SamplingJob::new(params.clone()) {
                Ok(job) => self.job = Some(job),
                Err(e) => {
                    self.refused = Some(params);
                    messages.push(format!("Sampling refused: {e}"));
                }
            }
        }
        if let Some(points) = self.job.as_mut().and_then(SamplingJob::advance) {
            let job = self.job.take().expect("a job in progress");
            let kernel_radius = support_radius(noise.a);
            let uploaded = SurfaceSamples::new(&job.params, &points, noise.seed, kernel_radius)
                .and_then(|s| {
                    self.pass
                        .set_samples(&render_state.device, &render_state.queue, &s.grid)
                        .map(|()| s)
                });
            match uploaded {
                Ok(s) => {
                    self.samples = Some((job.params, s.density, points.len()));
                    // Kept for the panel's visit figures (the CPU twin at the mesh's vertices).
                    self.grid = Some(s.grid);
                    self.visits = None;
                    self.generation += 1;
                }
                Err(e) => {
                    self.refused = Some(job.params);
                    messages.push(format!("The samples cannot be used: {e}"));
                }
            }
        }
        messages
    }

    /// The sampling run in progress, if any.
    pub fn running_job(&self) -> Option<&SamplingJob> {
        self.job.as_ref()
    }

    pub fn has_drawn(&self) -> bool {
        self.pass.is_ready() && self.drawn.is_some()
    }

    /// 3σ of the noise `method` puts on the surface, for the samples shown.
    fn three_sigma(&mut self, params: &Params, falloff: Falloff, method: Method) -> f32 {
        let density = self.samples.as_ref().map_or(1e-3, |s| s.1);
        let fresh = self
            .sigma
            .as_ref()
            .is_some_and(|(p, f, d, _)| p == params && *f == falloff && *d == density);
        if !fresh {
            self.sigma = Some((params.clone(), falloff, density, [None; 3]));
        }
        let cached = &mut self.sigma.as_mut().expect("set above").3[method.id() as usize];
        let sigma =
            *cached.get_or_insert_with(|| method_variance(params, method, falloff, density).sqrt());
        (3.0 * sigma) as f32
    }

    /// Refuses a method the mesh shown cannot draw (`uv` needs texture coordinates), putting
    /// back the one drawn before, with a message; accepts the others as the ones drawn.
    fn check_methods(&mut self, state: &mut AppState) -> Vec<String> {
        let pending = self.loading.is_some() || self.uploading.is_some();
        let Some(mesh) = self.mesh.as_ref().filter(|_| !pending) else {
            return Vec::new();
        };
        let mut messages = Vec::new();
        let has_uvs = mesh.texture_scale.is_some();
        let refuse = |method: Method, name: &str, back: String| {
            format!(
                "{name}={}: mesh '{}' has no texture coordinates (a glTF TEXCOORD_0), so the \
                 noise cannot go through them; {name} stays {back}",
                method.name(),
                mesh.name,
            )
        };
        let (shown, shown_versus) = self.methods_shown;
        if state.params.method == Method::Uv && !has_uvs {
            let back = if shown == Method::Uv {
                Method::SetupFree
            } else {
                shown
            };
            messages.push(refuse(Method::Uv, "method", back.name().to_string()));
            state.params.method = back;
        }
        if state.versus == Some(Method::Uv) && !has_uvs {
            let back = shown_versus.filter(|m| *m != Method::Uv);
            let text = back.map_or("none", Method::name).to_string();
            messages.push(refuse(Method::Uv, "versus", text));
            state.versus = back;
        }
        self.methods_shown = (state.params.method, state.versus);
        messages
    }

    /// What the view shows for `state`.
    pub fn frame_for(&mut self, state: &AppState) -> SurfaceFrame {
        let mesh = self.mesh.as_ref();
        let orientation = mesh.map_or(Orientation::Direction, |m| m.orientation);
        let uv_scale = resolved_uv_scale(&state.params, mesh.and_then(|m| m.texture_scale));
        let falloff = state.surface.falloff;
        let params = state.params.on_surface();
        let versus = state.versus.map(|v| {
            let three_sigma = self.three_sigma(&params, falloff, v);
            (v, three_sigma)
        });
        let direction = state.surface.direction;
        let fresh = (self.noise.as_ref())
            .is_some_and(|(p, f, d, _)| *p == params && *f == falloff && *d == direction);
        if !fresh {
            let noise = SurfaceNoise::new(&params, falloff, direction);
            self.noise = Some((params.clone(), falloff, direction, noise));
        }
        let noise = self.noise.as_ref().expect("set above").3;
        SurfaceFrame {
            noise: noise.with_orientation(orientation).with_uv_scale(uv_scale),
            camera: OrbitCamera::around_origin(state.surface.camera),
            three_sigma: self.three_sigma(&params, falloff, params.method),
            colormap: state.colormap,
            // Dots a third of the sample spacing wide.
            show_samples: state.surface.show_samples.then(|| {
                self.samples
                    .as_ref()
                    .map_or(1.0, |s| s.0.radius as f32 / 3.0)
            }),
            compare: state.compare,
            versus,
        }
    }

    /// Frames the next mesh shown (a shape picked in the panel) as a double-click does.
    pub fn reframe_next(&mut self) {
        self.reframe = true;
    }

    /// Whether `camera` is where the app put it (the default, or its last framing), not where
    /// the user or a link put it: a model file loaded then is framed; otherwise the camera the
    /// user gave stays (a double-click frames it).
    pub fn camera_is_the_apps(&self, camera: [f32; 3]) -> bool {
        camera == super::state::DEFAULT_CAMERA || Some(camera) == self.framed
    }

    /// Orbit input (into the state's camera), then the surface drawn into `rect` at `scale` of
    /// its resolution if `may_draw` (else the last image stays); returns whether it drew.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        render_state: &RenderState,
        rect: egui::Rect,
        state: &mut AppState,
        (scale, may_draw): (f32, bool),
    ) -> bool {
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let camera = &mut state.surface.camera;
        if response.dragged() {
            let delta = response.drag_delta();
            camera[0] -= delta.x * 0.01;
            camera[1] = (camera[1] + delta.y * 0.01).clamp(-1.5, 1.5);
        }
        if response.hover_pos().is_some() {
            let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            camera[2] = (camera[2] / pinch * (-scroll * 0.002).exp()).clamp(1.0, 1e5);
        }
        let aspect = rect.width() / rect.height().max(1.0);
        let shown = self
            .mesh
            .as_ref()
            .is_some_and(|m| m.name == state.surface.mesh);
        if response.double_clicked() || (self.reframe && shown) {
            // The default view of the object: its whole bounding sphere in view.
            let distance = self.framing_distance(aspect);
            state.surface.camera = super::state::DEFAULT_CAMERA;
            state.surface.camera[2] = distance.unwrap_or(super::state::DEFAULT_CAMERA[2]);
            self.reframe = false;
            self.framed = Some(state.surface.camera);
        }
        let ppp = ui.ctx().pixels_per_point() * scale;
        let max = render_state
            .device
            .limits()
            .max_texture_dimension_2d
            .min(4096);
        let size = [
            ((rect.width() * ppp) as u32).clamp(16, max),
            ((rect.height() * ppp) as u32).clamp(16, max),
        ];
        if may_draw && [self.target.noise.width, self.target.noise.height] != size {
            self.target = SurfaceTarget::new(&render_state.device, size[0], size[1]);
            render_state
                .renderer
                .write()
                .update_egui_texture_from_wgpu_texture(
                    &render_state.device,
                    &self.target.noise.colour_view,
                    wgpu::FilterMode::Linear,
                    self.texture_id,
                );
            self.drawn = None;
        }
        let frame = self.frame_for(state);
        let key = (frame, size, self.generation);
        let draws = may_draw && self.pass.is_ready() && self.drawn != Some(key);
        if draws {
            self.pass.render(
                &render_state.device,
                &render_state.queue,
                &self.target,
                &frame,
            );
            self.drawn = Some(key);
            self.draws += 1;
        }
        if state.params.output == Output::Distortion && self.drawn.is_some() {
            let raw = &self.target.noise.raw;
            self.distortion.want(render_state, raw, self.draws);
        }
        if self.distortion.poll(render_state) {
            ui.ctx().request_repaint();
        }
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter()
            .image(self.texture_id, rect, uv, egui::Color32::WHITE);
        if state.compare {
            super::shared::compare_divider(ui, rect, state.params.filtering);
        }
        if let Some((left, _)) = frame.versus {
            super::shared::method_labels(ui, rect, left, frame.noise.method);
        }
        if let Some(job) = &self.job {
            show_progress(ui, rect, job.progress());
        }
        draws
    }
}
