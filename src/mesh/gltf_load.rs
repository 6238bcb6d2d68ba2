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

use std::collections::hash_map::Entry;
use std::collections::{BTreeSet, HashMap};
use std::path::Path;

use glam::{Mat3, Mat4, Vec3};
use gltf::Document;

use super::normals::smooth_normals;
use super::{MAX_TRIANGLES, Mesh, MeshError};
use buffers::Buffers;
use primitive::Part;
use scene::Instance;

/// Loads every triangle primitive of the default scene (or the first scene if none is marked; or
/// all root-less mesh nodes if there are no scenes), with node transforms applied (positions by the
/// world matrix, normals by its inverse transpose, renormalized; flip winding when the determinant
/// is negative); TRIANGLE_STRIP and TRIANGLE_FAN converted to lists; POINTS/LINES primitives
/// skipped; u8/u16/u32 or no indices; sparse accessors; KHR_mesh_quantization; normals computed
/// with smooth_normals when a primitive has none. Refuses with a message naming the extension any
/// file whose extensionsRequired includes one we do not support (e.g. KHR_draco_mesh_compression,
/// EXT_meshopt_compression); a malformed or truncated file, a missing buffer, an out-of-range
/// index, or a mesh over MAX_TRIANGLES gives an error message, never a panic. `base_dir` is where
/// external buffers are looked up (None in the browser: then an external buffer is an error saying
/// to use a .glb or an embedded .gltf).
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
    check_size(&document, &instances)?;

    let mut used = BTreeSet::new();
    for primitive in triangle_primitives(&document, &instances) {
        primitive::buffers_used(&primitive, &mut used);
    }
    let buffers = Buffers::resolve(&document, blob, base_dir, &used)?;

    // A mesh used by several nodes is decoded once.
    let mut parts: HashMap<usize, Vec<Part>> = HashMap::new();
    let mut mesh = Mesh {
        name: mesh_name(&document, &instances),
        ..Mesh::default()
    };
    for instance in &instances {
        if let Entry::Vacant(slot) = parts.entry(instance.mesh) {
            slot.insert(read_mesh(&document, instance.mesh, &buffers)?);
        }
        for part in parts.get(&instance.mesh).into_iter().flatten() {
            append(&mut mesh, part, instance.world)?;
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
    let bytes = std::fs::read(path).map_err(|e| context(format!("cannot read the file: {e}")))?;
    let base_dir = path.parent().unwrap_or(Path::new(""));
    let mut mesh = load_gltf(&bytes, Some(base_dir)).map_err(|e| context(e.0))?;
    if let Some(stem) = path.file_stem() {
        mesh.name = stem.to_string_lossy().into_owned();
    }
    Ok(mesh)
}

/// The triangle primitives of every instance (with repeats for shared meshes).
fn triangle_primitives<'a>(
    document: &'a Document,
    instances: &'a [Instance],
) -> impl Iterator<Item = gltf::Primitive<'a>> + 'a {
    instances
        .iter()
        .filter_map(|instance| document.meshes().nth(instance.mesh))
        .flat_map(|mesh| mesh.primitives())
        .filter(primitive::is_triangles)
}

/// Refuses a scene over [`MAX_TRIANGLES`] (or with too many vertices for u32 indices) from the
/// accessor counts, before decoding or allocating anything.
fn check_size(document: &Document, instances: &[Instance]) -> Result<(), MeshError> {
    let (mut triangles, mut vertices) = (0_usize, 0_usize);
    for primitive in triangle_primitives(document, instances) {
        triangles = triangles.saturating_add(primitive::triangle_bound(&primitive));
        vertices = vertices.saturating_add(primitive::vertex_count(&primitive));
    }
    if triangles > MAX_TRIANGLES {
        return Err(MeshError(format!(
            "the scene has {triangles} triangles, more than the limit of {MAX_TRIANGLES}"
        )));
    }
    if vertices > 3 * MAX_TRIANGLES {
        return Err(MeshError(format!(
            "the scene has {vertices} vertices, more than the limit of {}",
            3 * MAX_TRIANGLES
        )));
    }
    Ok(())
}

/// The triangle primitives of mesh `index`, decoded; errors name the mesh and primitive.
fn read_mesh(document: &Document, index: usize, buffers: &Buffers) -> Result<Vec<Part>, MeshError> {
    let mesh = document
        .meshes()
        .nth(index)
        .ok_or_else(|| MeshError(format!("mesh {index} does not exist")))?;
    mesh.primitives()
        .filter(primitive::is_triangles)
        .map(|p| {
            primitive::read(&p, buffers)
                .map_err(|e| MeshError(format!("mesh {index}, primitive {}: {}", p.index(), e.0)))
        })
        .collect()
}

/// Appends a part placed by `world`: positions transformed, normals by the inverse transpose and
/// renormalized, winding flipped under a mirroring transform so that front faces stay front.
fn append(mesh: &mut Mesh, part: &Part, world: Mat4) -> Result<(), MeshError> {
    let first = mesh.positions.len();
    let first_index = u32::try_from(first)
        .ok()
        .filter(|f| f.checked_add(part.positions.len() as u32).is_some())
        .ok_or_else(|| {
            MeshError("the scene has too many vertices for 32-bit indices".to_string())
        })?;
    let linear = Mat3::from_mat4(world);
    let mirrored = linear.determinant() < 0.0;
    let normal_matrix = linear.inverse().transpose();

    let positions: Vec<[f32; 3]> = part
        .positions
        .iter()
        .map(|&p| world.transform_point3(Vec3::from(p)).to_array())
        .collect();
    let indices: Vec<u32> = part
        .indices
        .chunks_exact(3)
        .flat_map(|t| {
            if mirrored {
                [t[0], t[2], t[1]]
            } else {
                [t[0], t[1], t[2]]
            }
        })
        .collect();
    let mut normals: Vec<Option<[f32; 3]>> = match &part.normals {
        Some(normals) => normals
            .iter()
            .map(|&n| {
                (normal_matrix * Vec3::from(n))
                    .try_normalize()
                    .map(<[f32; 3]>::from)
            })
            .collect(),
        None => vec![None; positions.len()],
    };
    if normals.iter().any(Option::is_none) {
        let smooth = smooth_normals(&positions, &indices);
        for (normal, smooth) in normals.iter_mut().zip(smooth) {
            normal.get_or_insert(smooth);
        }
    }

    mesh.positions.extend(positions);
    mesh.normals
        .extend(normals.into_iter().map(|n| n.unwrap_or([0.0, 0.0, 1.0])));
    mesh.indices
        .extend(indices.into_iter().map(|i| i + first_index));
    Ok(())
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
