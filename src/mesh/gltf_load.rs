//! Loading glTF 2.0 (.gltf and .glb) into one [`Mesh`]: every triangle primitive of the scene,
//! placed by its node, merged.
//!
//! Materials, textures, cameras, skins and animations are ignored: the app shades surfaces with
//! procedural noise and needs only the shape. Skinned and morphed meshes load in their rest pose
//! (base positions, placed by their node).

mod accessor;
mod buffers;
mod document;
mod glb;
mod primitive;
mod scene;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;

use glam::{DVec3, Mat3, Mat4, Vec3};
use gltf::Document;

#[cfg(not(target_arch = "wasm32"))]
use super::MAX_FILE_BYTES;
use super::normals::smooth_normals;
use super::{MAX_TRIANGLES, MAX_VERTICES, Mesh, MeshError};
use buffers::Buffers;
#[cfg(not(target_arch = "wasm32"))]
pub use buffers::read_file;
use primitive::{Part, Size};
use scene::Instance;

/// The most bytes decoding may allocate for the meshes' own arrays (each mesh decoded once),
/// counted from the accessors' counts before anything is decoded; a sparse accessor counts in full
/// even without a bufferView, since its zeros are allocated too. It is what a scene at
/// [`MAX_VERTICES`] and [`MAX_TRIANGLES`] decodes (273 MB): positions and normals as f32x3,
/// texture coordinates as f32x2, and u32 indices twice (the file's order and the triangle list).
pub const MAX_DECODED_BYTES: u64 =
    MAX_VERTICES as u64 * (2 * 12 + 8) + MAX_TRIANGLES as u64 * 3 * 4 * 2;

/// Loads every triangle primitive of the default scene (or the first scene if none is marked; or
/// all root-less mesh nodes if there are no scenes), with node transforms applied (positions by the
/// world matrix, normals by its inverse transpose, renormalized; flip winding when the determinant
/// is negative); TRIANGLE_STRIP and TRIANGLE_FAN converted to lists; POINTS/LINES primitives
/// skipped; u8/u16/u32 or no indices; sparse accessors; KHR_mesh_quantization; normals computed
/// with smooth_normals when a primitive has none. Refuses with a message naming the extension any
/// file whose extensionsRequired includes one we do not support (e.g. KHR_draco_mesh_compression,
/// EXT_meshopt_compression); a malformed or truncated file, a missing buffer, an out-of-range
/// index, or a mesh over MAX_TRIANGLES or MAX_VERTICES gives an error message, never a panic (the
/// sizes are checked from the accessors' counts before anything is decoded). `base_dir` is where
/// external buffers are looked up: only regular files inside it, each exactly its byteLength (None
/// in the browser: then an external buffer is an error saying to use a .glb or an embedded .gltf).
///
/// The format is told by content (GLB magic or JSON), not by name. Normals in the file that are
/// zero or not finite (or become so under a singular transform) are replaced by smooth ones. The
/// mesh is named after its only mesh, else its scene, else "gltf".
pub fn load_gltf(bytes: &[u8], base_dir: Option<&Path>) -> Result<Mesh, MeshError> {
    let (json, blob) = if bytes.starts_with(glb::MAGIC) {
        glb::split(bytes)?
    } else {
        (bytes, None)
    };
    let document = document::parse(json)?;
    let instances = scene::instances(&document)?;
    let uses = check_size(&document, &instances)?;
    let used_meshes = || uses.keys().copied();

    let mut used = BTreeSet::new();
    for primitive in used_meshes().flat_map(|m| triangle_primitives(&document, m)) {
        primitive::buffers_used(&primitive, &mut used);
    }
    let buffers = Buffers::resolve(&document, blob, base_dir, &used)?;

    // Each mesh is decoded once, however many nodes use it, and dropped after its last use.
    let mut parts: HashMap<usize, Vec<Part>> = HashMap::new();
    for index in used_meshes() {
        parts.insert(index, read_mesh(&document, index, &buffers)?);
    }
    let mut left = uses;
    let mut mesh = Mesh {
        name: mesh_name(&document, &instances),
        ..Mesh::default()
    };
    let mut origin = None;
    for instance in &instances {
        for part in parts.get(&instance.mesh).into_iter().flatten() {
            append(&mut mesh, part, instance.world, &mut origin)?;
        }
        if let Some(n) = left.get_mut(&instance.mesh) {
            *n -= 1;
            if *n == 0 {
                parts.remove(&instance.mesh);
            }
        }
    }
    if mesh.indices.is_empty() {
        return Err(MeshError(
            "the file has no triangles to show (no triangle primitives in its scene)".to_string(),
        ));
    }
    mesh.validate()?;
    Ok(mesh)
}

/// Same, from a file path (.gltf or .glb), base_dir = the file's directory.
///
/// The mesh is named after the file, and errors start with its path.
#[cfg(not(target_arch = "wasm32"))]
pub fn load_gltf_file(path: &Path) -> Result<Mesh, MeshError> {
    let context = |message: String| MeshError(format!("{}: {message}", path.display()));
    let limit = format!("the limit of {MAX_FILE_BYTES} bytes for a model");
    let bytes = read_file(path, MAX_FILE_BYTES, &limit)
        .map_err(|reason| context(format!("cannot read the file: {reason}")))?;
    let base_dir = path.parent().unwrap_or(Path::new(""));
    let mut mesh = load_gltf(&bytes, Some(base_dir)).map_err(|e| context(e.0))?;
    if let Some(stem) = path.file_stem() {
        mesh.name = stem.to_string_lossy().into_owned();
    }
    Ok(mesh)
}

/// The triangle primitives of mesh `index` (none if there is no such mesh).
fn triangle_primitives(
    document: &Document,
    index: usize,
) -> impl Iterator<Item = gltf::Primitive<'_>> + '_ {
    document
        .meshes()
        .nth(index)
        .into_iter()
        .flat_map(|mesh| mesh.primitives())
        .filter(primitive::is_triangles)
}

/// Refuses a scene over [`MAX_TRIANGLES`], [`MAX_VERTICES`] or [`MAX_DECODED_BYTES`] from the
/// accessor counts, before decoding or allocating anything; returns how many instances use each
/// mesh.
///
/// Each mesh's size is counted once, and the instances add them up with saturating sums, stopping
/// at the first limit passed: the work is one pass over the nodes plus one over the primitives,
/// never nodes × primitives (30 000 nodes sharing a mesh of 30 000 one-triangle primitives are
/// refused after 63 nodes).
fn check_size(
    document: &Document,
    instances: &[Instance],
) -> Result<BTreeMap<usize, usize>, MeshError> {
    let mut sizes: HashMap<usize, Size> = HashMap::new();
    let mut uses: BTreeMap<usize, usize> = BTreeMap::new();
    let mut total = Size::default();
    for (done, instance) in instances.iter().enumerate() {
        let size = match sizes.get(&instance.mesh) {
            Some(size) => *size,
            None => {
                let size = mesh_size(document, instance.mesh)?;
                // Decoded once per mesh, however many nodes use it.
                total.decoded_bytes = total.decoded_bytes.saturating_add(size.decoded_bytes);
                sizes.insert(instance.mesh, size);
                size
            }
        };
        *uses.entry(instance.mesh).or_default() += 1;
        total.triangles = total.triangles.saturating_add(size.triangles);
        total.vertices = total.vertices.saturating_add(size.vertices);
        over_limits(&total, done + 1, instances.len())?;
    }
    Ok(uses)
}

/// Why a scene whose first `done` of `of` mesh instances add up to `total` is refused, if it is.
fn over_limits(total: &Size, done: usize, of: usize) -> Result<(), MeshError> {
    if !total.is_over_limits() {
        return Ok(());
    }
    let counted = if done < of {
        format!(" (counted in its first {done} of {of} mesh instances)")
    } else {
        String::new()
    };
    if total.triangles > MAX_TRIANGLES {
        return Err(MeshError(format!(
            "the scene has {} triangles{counted}, more than the limit of {MAX_TRIANGLES}",
            total.triangles
        )));
    }
    if total.vertices > MAX_VERTICES {
        return Err(MeshError(format!(
            "the scene has {} vertices{counted}, more than the limit of {MAX_VERTICES} (one {} MiB \
             vertex buffer)",
            total.vertices,
            super::PORTABLE_BUFFER_BYTES >> 20
        )));
    }
    if total.decoded_bytes > MAX_DECODED_BYTES {
        return Err(MeshError(format!(
            "decoding the scene's meshes would take {:.0} MB, more than the limit of {:.0} MB",
            total.decoded_bytes as f64 / 1e6,
            MAX_DECODED_BYTES as f64 / 1e6
        )));
    }
    Ok(())
}

impl Size {
    /// Whether a scene of this size passes any of the loader's limits.
    fn is_over_limits(&self) -> bool {
        self.triangles > MAX_TRIANGLES
            || self.vertices > MAX_VERTICES
            || self.decoded_bytes > MAX_DECODED_BYTES
    }
}

/// The size of mesh `index` from its triangle primitives' accessor counts, stopping as soon as it
/// alone passes a limit (so a mesh of millions of primitives costs no more than it must).
fn mesh_size(document: &Document, index: usize) -> Result<Size, MeshError> {
    let mut total = Size::default();
    for p in triangle_primitives(document, index) {
        let size = primitive::size(&p)
            .map_err(|e| MeshError(format!("mesh {index}, primitive {}: {}", p.index(), e.0)))?;
        total = total.plus(&size);
        if total.is_over_limits() {
            break;
        }
    }
    Ok(total)
}

/// The triangle primitives of mesh `index`, decoded; errors name the mesh and primitive.
fn read_mesh(document: &Document, index: usize, buffers: &Buffers) -> Result<Vec<Part>, MeshError> {
    let mesh = document
        .meshes()
        .nth(index)
        .ok_or_else(|| MeshError(format!("mesh {index} does not exist")))?;
    let mut parts = Vec::new();
    for p in mesh.primitives().filter(primitive::is_triangles) {
        let part = primitive::read(&p, buffers)
            .map_err(|e| MeshError(format!("mesh {index}, primitive {}: {}", p.index(), e.0)))?;
        // A part without triangles adds nothing to draw; dropping it keeps a scene of many
        // empty primitives from costing work per node.
        if !part.indices.is_empty() {
            parts.push(part);
        }
    }
    Ok(parts)
}

/// Appends a part placed by `world`: positions transformed, normals by the inverse transpose and
/// renormalized, winding flipped under a mirroring transform so that front faces stay front.
///
/// Written straight into the mesh's arrays (no copies of the part), since a scene may append
/// millions of small parts.
///
/// Positions are transformed in f64 and kept relative to `origin` (set by the first call, see
/// [`far_origin`]): a model placed 6.4e6 units from its file's origin, as geo-referenced ones
/// are, would otherwise be rounded to f32's 0.5-unit steps there before it is centred (a
/// jagged outline). The mesh is centred later anyway ([`Mesh::normalized`]).
fn append(
    mesh: &mut Mesh,
    part: &Part,
    world: Mat4,
    origin: &mut Option<DVec3>,
) -> Result<(), MeshError> {
    let first = mesh.positions.len();
    let first_index = u32::try_from(first)
        .ok()
        .filter(|&f| u32::try_from(part.positions.len()).is_ok_and(|n| f.checked_add(n).is_some()))
        .ok_or_else(|| {
            MeshError("the scene has too many vertices for 32-bit indices".to_string())
        })?;
    let linear = Mat3::from_mat4(world);
    let mirrored = linear.determinant() < 0.0;
    let normal_matrix = linear.inverse().transpose();

    let world64 = world.as_dmat4();
    let placed = |p: &[f32; 3]| world64.transform_point3(DVec3::from(p.map(f64::from)));
    let origin = *origin.get_or_insert_with(|| far_origin(part.positions.iter().map(placed)));
    mesh.positions.extend(
        part.positions
            .iter()
            .map(|p| (placed(p) - origin).as_vec3().to_array()),
    );
    let winding = |t: &[u32]| {
        if mirrored {
            [t[0], t[2], t[1]]
        } else {
            [t[0], t[1], t[2]]
        }
    };
    let first_triangle = mesh.indices.len();
    mesh.indices.extend(
        part.indices
            .chunks_exact(3)
            .flat_map(winding)
            .map(|i| i + first_index),
    );
    // The file's normals where they survive the transform; NaN marks those that do not.
    let transformed = |n: &[f32; 3]| {
        (normal_matrix * Vec3::from(*n))
            .try_normalize()
            .map_or([f32::NAN; 3], <[f32; 3]>::from)
    };
    match &part.normals {
        Some(normals) => mesh.normals.extend(normals.iter().map(transformed)),
        None => mesh.normals.resize(mesh.positions.len(), [f32::NAN; 3]),
    }
    // Tangents are kept only if every part has them (xyz by the linear part, the handedness
    // flipped under a mirroring transform); a finite unit xyz, else zero (no direction there).
    match &part.tangents {
        Some(tangents) if mesh.tangents.len() == first => {
            mesh.tangents.extend(tangents.iter().map(|t| {
                let xyz = (linear * Vec3::new(t[0], t[1], t[2]))
                    .try_normalize()
                    .unwrap_or(Vec3::ZERO);
                let w = if mirrored { -t[3] } else { t[3] };
                [xyz.x, xyz.y, xyz.z, if w.is_finite() { w } else { 1.0 }]
            }));
        }
        _ => mesh.tangents.clear(),
    }
    // Texture coordinates likewise only if every part has them (as they are: a node transform
    // moves the surface, not its map); non-finite ones are refused by `Mesh::validate`.
    match &part.uvs {
        Some(uvs) if mesh.uvs.len() == first => mesh.uvs.extend_from_slice(uvs),
        _ => mesh.uvs.clear(),
    }
    let new_normals = &mut mesh.normals[first..];
    if new_normals.iter().any(|n| n[0].is_nan()) {
        let local: Vec<u32> = mesh.indices[first_triangle..]
            .iter()
            .map(|i| i - first_index)
            .collect();
        let smooth = smooth_normals(&mesh.positions[first..], &local);
        for (normal, smooth) in new_normals.iter_mut().zip(smooth) {
            if normal[0].is_nan() {
                *normal = smooth;
            }
        }
    }
    Ok(())
}

/// Where the loaded positions are measured from: the file's own origin (0) while f32 holds the
/// first part to within 1e-4 of its size there (|p| up to 1000 sizes), else that part's first
/// vertex, so a model far from its origin keeps its shape.
fn far_origin(first_part: impl Iterator<Item = DVec3>) -> DVec3 {
    let (min, max) = first_part.fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(min, max), p| {
        (min.min(p), max.max(p))
    });
    let size = (max - min).max_element();
    let reach = min.abs().max(max.abs()).max_element();
    if !(size > 0.0 && reach.is_finite()) || reach <= 1e3 * size {
        DVec3::ZERO
    } else {
        min
    }
}

/// The name of the only mesh shown, else of the scene, else "gltf".
fn mesh_name(document: &Document, instances: &[Instance]) -> String {
    let meshes: BTreeSet<usize> = instances.iter().map(|i| i.mesh).collect();
    let only_mesh = match meshes.iter().next() {
        Some(&index) if meshes.len() == 1 => document.meshes().nth(index).and_then(|m| m.name()),
        _ => None,
    };
    let scene = || {
        let index = document.as_json().scene.map_or(0, |i| i.value());
        document.scenes().nth(index).and_then(|s| s.name())
    };
    only_mesh
        .or_else(scene)
        .filter(|name| !name.trim().is_empty())
        .unwrap_or("gltf")
        .to_string()
}
