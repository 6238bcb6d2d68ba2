//! Triangle meshes: built-in shapes, glTF loading, normals, bounds.
//!
//! Everything here is plain data and math (no wgpu, no egui), so the same code serves the desktop
//! app, the CLI, the browser and the tests. Every failure is a [`MeshError`] with a message meant
//! for the user; no input, however malformed, makes this module panic.

pub mod gltf_load;
pub mod metaballs;
pub mod normals;
pub mod orientation;
pub mod shapes;
pub mod uv_layout;

use std::fmt;

use glam::{DVec3, Vec3};

/// An indexed triangle list with one unit normal per vertex.
///
/// Plain `[f32; 3]` arrays rather than glam types, so callers can hand the vectors straight to a
/// GPU buffer or a serializer.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// What to call it in the UI and in messages (a shape name or a file name).
    pub name: String,
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<[f32; 3]>,
    /// Three indices into `positions` per triangle, counter-clockwise seen from the front.
    pub indices: Vec<u32>,
    /// Tangents from the file (glTF's TANGENT: xyz and the handedness w), one per position, or
    /// none.
    pub tangents: Vec<[f32; 4]>,
    /// The direction of greatest principal curvature as a line field (`orientation`'s tensor
    /// form), one per position, where the shape knows it exactly (the metaballs); else empty and
    /// estimated from the mesh when asked for.
    pub principal: Vec<[f32; 6]>,
    /// Texture coordinates (glTF's TEXCOORD_0, or a built-in shape's layout), one per position,
    /// or none.
    pub uvs: Vec<[f32; 2]>,
}

/// Why a mesh could not be built or loaded; the message is meant for the user.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshError(pub String);

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MeshError {}

/// The most triangles a mesh may have: keeps a hostile or huge file from exhausting memory (and the
/// GPU buffers sized from it) while leaving room for real scanned models.
pub const MAX_TRIANGLES: usize = 5_000_000;

/// Bytes one vertex takes in the surface pass's vertex buffer: position, normal, line field and
/// texture coordinates, 14 f32 (`gpu::surface_pass::SurfaceVertex`; tests/it/hostile/ holds
/// the two equal).
pub const VERTEX_BYTES: u64 = 56;

/// Bytes one index takes in the surface pass's index buffer (`IndexFormat::Uint32`).
pub const INDEX_BYTES: u64 = 4;

/// The largest buffer every device will create: WebGPU's and wgpu's default `max_buffer_size`
/// (256 MiB), which is what the app and the CLI ask for.
pub const PORTABLE_BUFFER_BYTES: u64 = 256 << 20;

/// The most vertices a mesh may have: as many as fit one vertex buffer of
/// [`PORTABLE_BUFFER_BYTES`] (4 793 490 at 56 bytes each), so a mesh that passes
/// [`Mesh::validate`] can be drawn on any device. (The index buffer of [`MAX_TRIANGLES`] takes
/// 60 MB, well under it.)
pub const MAX_VERTICES: usize = (PORTABLE_BUFFER_BYTES / VERTEX_BYTES) as usize;

/// The most bytes a model file (.gltf or .glb) may have, and the most its external buffers may
/// have together: reading stops there, so a huge or endless file (a device, a pipe) is refused
/// without exhausting memory.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// The GPU buffers a mesh needs, in bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GpuBytes {
    /// The vertex buffer: [`VERTEX_BYTES`] per vertex.
    pub vertex: u64,
    /// The index buffer: [`INDEX_BYTES`] per index.
    pub index: u64,
}

impl GpuBytes {
    /// For `vertices` vertices and `indices` indices (saturating, so any count gives an answer).
    pub fn for_counts(vertices: usize, indices: usize) -> Self {
        let bytes = |n: usize, each: u64| (n as u64).saturating_mul(each);
        Self {
            vertex: bytes(vertices, VERTEX_BYTES),
            index: bytes(indices, INDEX_BYTES),
        }
    }

    /// The larger of the two buffers: what a device's `max_buffer_size` must allow.
    pub fn largest(&self) -> u64 {
        self.vertex.max(self.index)
    }
}

/// The least total area [`Mesh::validate`] accepts, over the area of the bounding box's largest
/// face: 1e-9 of a face 1280 pixels square is under 0.002 pixels.
pub const MIN_RELATIVE_AREA: f64 = 1e-9;

impl Mesh {
    /// The number of triangles (`indices.len() / 3`).
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The vertex and index buffer sizes the surface pass creates for this mesh, so a caller can
    /// check them against the device's limits before uploading.
    pub fn gpu_bytes(&self) -> GpuBytes {
        GpuBytes::for_counts(self.positions.len(), self.indices.len())
    }

    /// The axis-aligned bounding box as (min, max); both zero for a mesh without vertices.
    pub fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        if self.positions.is_empty() {
            return ([0.0; 3], [0.0; 3]);
        }
        let (min, max) = self
            .positions
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(min, max), &p| {
                (min.min(Vec3::from(p)), max.max(Vec3::from(p)))
            });
        (min.to_array(), max.to_array())
    }

    /// The bounding box in f64, as (min, max): its extent cannot overflow (a model spanning
    /// ±3e38, each coordinate a finite f32, is 6e38 wide).
    fn bounds_f64(&self) -> (DVec3, DVec3) {
        self.positions
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(min, max), p| {
                let p = DVec3::from(p.map(f64::from));
                (min.min(p), max.max(p))
            })
    }

    /// Centred on the origin and scaled uniformly so the bounding box's largest edge is `size`.
    ///
    /// Lets the viewer frame any model the same way whatever units its file used. The scale is
    /// uniform and positive, so normals and winding stay valid. Computed in f64, so a model
    /// 1e-37 across (whose scale is ∞ in f32) or ±3e38 wide (whose extent is) is scaled as any
    /// other. A mesh with a zero-size box (refused by [`Mesh::validate`]), or a `size` that is
    /// not positive and finite, is only centred.
    pub fn normalized(mut self, size: f32) -> Mesh {
        if self.positions.is_empty() {
            return self;
        }
        let (min, max) = self.bounds_f64();
        let centre = 0.5 * (min + max);
        let edge = (max - min).max_element();
        let size = f64::from(size);
        let scale = if edge > 0.0 && edge.is_finite() && size > 0.0 && size.is_finite() {
            size / edge
        } else {
            1.0
        };
        for p in &mut self.positions {
            *p = ((DVec3::from(p.map(f64::from)) - centre) * scale)
                .as_vec3()
                .to_array();
        }
        self
    }

    /// The triangles' total area over the area of the bounding box's largest face, in f64: 0
    /// when every vertex is at one point or every triangle is degenerate.
    pub fn relative_area(&self) -> f64 {
        let (min, max) = self.bounds_f64();
        let edge = (max - min).max_element();
        if !(edge > 0.0 && edge.is_finite()) {
            return 0.0;
        }
        let at = |i: u32| {
            self.positions.get(i as usize).map_or(DVec3::ZERO, |p| {
                (DVec3::from(p.map(f64::from)) - min) / edge
            })
        };
        let twice: f64 = self
            .indices
            .chunks_exact(3)
            .map(|t| (at(t[1]) - at(t[0])).cross(at(t[2]) - at(t[0])).length())
            .sum();
        0.5 * twice
    }

    /// Checks: non-empty, indices in range, finite positions, triangle count <= MAX_TRIANGLES,
    /// vertex count <= MAX_VERTICES.
    ///
    /// Also that the index count is a multiple of three and that there is one finite normal per
    /// vertex: the renderer relies on all of these and must never see a bad mesh.
    pub fn validate(&self) -> Result<(), MeshError> {
        let name = &self.name;
        if self.positions.is_empty() || self.indices.is_empty() {
            return Err(MeshError(format!("mesh '{name}' has no triangles")));
        }
        if !self.indices.len().is_multiple_of(3) {
            return Err(MeshError(format!(
                "mesh '{name}' has {} indices, not a multiple of 3",
                self.indices.len()
            )));
        }
        if self.triangle_count() > MAX_TRIANGLES {
            return Err(MeshError(format!(
                "mesh '{name}' has {} triangles, more than the limit of {MAX_TRIANGLES}",
                self.triangle_count()
            )));
        }
        if self.positions.len() > MAX_VERTICES {
            return Err(MeshError(format!(
                "mesh '{name}' has {} vertices, more than the limit of {MAX_VERTICES} (one \
                 {} MiB vertex buffer)",
                self.positions.len(),
                PORTABLE_BUFFER_BYTES >> 20
            )));
        }
        if self.normals.len() != self.positions.len() {
            return Err(MeshError(format!(
                "mesh '{name}' has {} normals for {} vertices",
                self.normals.len(),
                self.positions.len()
            )));
        }
        let n = self.positions.len();
        if let Some(&i) = self.indices.iter().find(|&&i| i as usize >= n) {
            return Err(MeshError(format!(
                "mesh '{name}' has index {i}, out of range for {n} vertices"
            )));
        }
        if let Some(i) = self
            .positions
            .iter()
            .position(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(MeshError(format!(
                "mesh '{name}' has a non-finite position at vertex {i}: {:?}",
                self.positions[i]
            )));
        }
        if let Some(i) = self
            .normals
            .iter()
            .position(|v| !v.iter().all(|c| c.is_finite()))
        {
            return Err(MeshError(format!(
                "mesh '{name}' has a non-finite normal at vertex {i}: {:?}",
                self.normals[i]
            )));
        }
        if !self.uvs.is_empty() && self.uvs.len() != self.positions.len() {
            return Err(MeshError(format!(
                "mesh '{name}' has {} texture coordinates for {} vertices",
                self.uvs.len(),
                self.positions.len()
            )));
        }
        if let Some(i) = self
            .uvs
            .iter()
            .position(|v| !v.iter().all(|c| c.is_finite()))
        {
            return Err(MeshError(format!(
                "mesh '{name}' has non-finite texture coordinates at vertex {i}: {:?}",
                self.uvs[i]
            )));
        }
        // Below a billionth of the box's face, the model covers no pixel at any size the app
        // draws (a face of 1280² pixels): refused rather than drawn blank.
        let area = self.relative_area();
        // (NaN cannot arise: the positions were checked finite above.)
        if area < MIN_RELATIVE_AREA {
            let (min, max) = self.bounds_f64();
            let why = if min == max {
                "all its vertices are at one point".to_string()
            } else {
                format!(
                    "its triangles' area is {area:.1e} of its bounding box's largest face (every \
                     triangle has zero area, or nearly)"
                )
            };
            return Err(MeshError(format!(
                "mesh '{name}' has no area to draw: {why}"
            )));
        }
        Ok(())
    }

    /// The default `uv_scale` of `method = uv` on this mesh: √(surface area / texture area), so
    /// that one noise pixel is one unit of the surface on average; None when the mesh has no
    /// texture coordinates or they cover no area.
    pub fn texture_scale(&self) -> Option<f32> {
        if self.uvs.len() != self.positions.len() || self.uvs.is_empty() {
            return None;
        }
        let (mut surface, mut texture) = (0.0f64, 0.0f64);
        for t in self.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
            let p = |i: usize| glam::DVec3::from(self.positions[i].map(f64::from));
            let q = |i: usize| glam::DVec2::from(self.uvs[i].map(f64::from));
            surface += 0.5 * (p(b) - p(a)).cross(p(c) - p(a)).length();
            texture += 0.5 * (q(b) - q(a)).perp_dot(q(c) - q(a)).abs();
        }
        let scale = (surface / texture).sqrt();
        (texture > 0.0 && scale.is_finite() && scale > 0.0).then_some(scale as f32)
    }
}

/// The names [`builtin`] accepts, in the order the UI lists them.
pub const BUILTIN_NAMES: [&str; 6] = ["icosphere", "torus", "cube", "square", "bunny", "metaballs"];

/// A built-in shape by name (error lists the names).
///
/// The shapes keep their natural size (radius 1, edge 2, the bunny in its file's units); callers
/// frame them with [`Mesh::normalized`]. Names are matched ignoring ASCII case.
pub fn builtin(name: &str) -> Result<Mesh, MeshError> {
    match name.trim().to_ascii_lowercase().as_str() {
        // 20 480 triangles: smooth enough that faceting never shows under per-pixel noise.
        // Each with its usual texture layout (uv_layout), for `method = uv`.
        "icosphere" => Ok(uv_layout::latitude_longitude(shapes::icosphere(5))),
        "torus" => Ok(uv_layout::torus_angles(
            shapes::torus(1.0, 0.4, 128, 64),
            1.0,
            0.4,
        )),
        "cube" => Ok(uv_layout::cube_faces(shapes::cube())),
        "square" => Ok(uv_layout::square_corners(shapes::square(100))),
        "bunny" => shapes::bunny(),
        // At time 0 in its box [-1, 1]³; `surface_mesh` places it at any time.
        "metaballs" => metaballs::polygonize(0.0, metaballs::DEFAULT_RESOLUTION, 2.0),
        _ => Err(MeshError(format!(
            "no built-in mesh named '{name}'; the built-in meshes are: {}",
            BUILTIN_NAMES.join(", ")
        ))),
    }
}

/// How a surface scene's mesh changes with time: the metaballs' time and resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evolution {
    pub time: f64,
    pub resolution: u32,
    /// Whether to derive the exact curvature line field too (`orientation=curvature`).
    pub curvature: bool,
}

/// Whether the named mesh evolves with time (and is placed in a fixed box, not by its bounds).
pub fn evolves(name: &str) -> bool {
    name.trim().eq_ignore_ascii_case("metaballs")
}

/// A built-in mesh by name in the object space of edge `size` around the origin: a shape scaled
/// by its bounding box (as files are); the metaballs at `evolution`'s time, in their box scaled to
/// `size` once, so the noise never swims as the shape changes.
pub fn builtin_in_object_space(
    name: &str,
    size: f32,
    evolution: Evolution,
) -> Result<Mesh, MeshError> {
    if evolves(name) {
        metaballs::polygonize_with(
            evolution.time,
            evolution.resolution,
            size,
            evolution.curvature,
        )
    } else {
        Ok(builtin(name)?.normalized(size))
    }
}

/// A built-in name or a file path (for the CLI's --mesh).
///
/// A built-in name wins over a file of the same name in the working directory; write `./cube` to
/// load such a file.
#[cfg(not(target_arch = "wasm32"))]
pub fn load(name_or_path: &str) -> Result<Mesh, MeshError> {
    let lower = name_or_path.trim().to_ascii_lowercase();
    if BUILTIN_NAMES.contains(&lower.as_str()) {
        return builtin(&lower);
    }
    let path = std::path::Path::new(name_or_path);
    if !path.exists() {
        return Err(MeshError(format!(
            "'{name_or_path}' is neither a built-in mesh ({}) nor an existing .gltf or .glb file",
            BUILTIN_NAMES.join(", ")
        )));
    }
    gltf_load::load_gltf_file(path)
}
