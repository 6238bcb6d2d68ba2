//! One mesh primitive as a triangle list in its mesh's own space.

use std::collections::BTreeSet;

use gltf::mesh::Mode;
use gltf::{Accessor, Primitive, Semantic};

use super::accessor;
use super::buffers::Buffers;
use crate::mesh::MeshError;

/// A primitive's geometry before its node transform: positions, the file's normals and tangents
/// if it has them, and a triangle list.
pub(super) struct Part {
    pub positions: Vec<[f32; 3]>,
    pub normals: Option<Vec<[f32; 3]>>,
    /// TANGENT: xyz and the handedness w.
    pub tangents: Option<Vec<[f32; 4]>>,
    /// TEXCOORD_0.
    pub uvs: Option<Vec<[f32; 2]>>,
    pub indices: Vec<u32>,
}

/// Whether we draw this primitive: triangle lists, strips and fans; points and lines are skipped.
pub(super) fn is_triangles(primitive: &Primitive) -> bool {
    matches!(
        primitive.mode(),
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    )
}

/// What a primitive adds to a scene, from its accessors' counts alone, so that an oversized scene
/// is refused before anything is decoded.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Size {
    /// At most this many triangles.
    pub triangles: usize,
    /// Exactly this many vertices (the POSITION count).
    pub vertices: usize,
    /// What decoding allocates: positions and normals as f32x3, tangents as f32x4, texture
    /// coordinates as f32x2, the index order, the triangle list (sparse accessors by their full
    /// count, with or without a bufferView).
    pub decoded_bytes: u64,
}

impl Size {
    /// Both sizes together (saturating: any counts give an answer).
    pub fn plus(&self, other: &Size) -> Size {
        Size {
            triangles: self.triangles.saturating_add(other.triangles),
            vertices: self.vertices.saturating_add(other.vertices),
            decoded_bytes: self.decoded_bytes.saturating_add(other.decoded_bytes),
        }
    }
}

/// The primitive's [`Size`]; refuses normals, tangents or texture coordinates whose count differs
/// from the positions' before any of them is decoded.
pub(super) fn size(primitive: &Primitive) -> Result<Size, MeshError> {
    let vertices = primitive.get(&Semantic::Positions).map_or(0, |a| a.count());
    let per_vertex = |semantic: Semantic| match primitive.get(&semantic) {
        Some(accessor) if accessor.count() != vertices => {
            Err(count_error(&accessor, &semantic, vertices))
        }
        Some(_) => Ok(vertices),
        None => Ok(0),
    };
    let normals = per_vertex(Semantic::Normals)?;
    let tangents = per_vertex(Semantic::Tangents)?;
    let uvs = per_vertex(Semantic::TexCoords(0))?;
    let order = primitive.indices().map_or(vertices, |a| a.count());
    let triangles = match primitive.mode() {
        Mode::Triangles => order / 3,
        _ => order.saturating_sub(2),
    };
    let bytes = |n: usize, each: u64| (n as u64).saturating_mul(each);
    let decoded_bytes = bytes(vertices, 12)
        .saturating_add(bytes(normals, 12))
        .saturating_add(bytes(tangents, 16))
        .saturating_add(bytes(uvs, 8))
        .saturating_add(bytes(order, 4))
        .saturating_add(bytes(triangles, 12));
    Ok(Size {
        triangles,
        vertices,
        decoded_bytes,
    })
}

/// A NORMAL, TANGENT or TEXCOORD_0 accessor whose count is not the vertex count.
fn count_error(accessor: &Accessor, semantic: &Semantic, vertices: usize) -> MeshError {
    let what = match semantic {
        Semantic::Tangents => "tangents",
        Semantic::TexCoords(_) => "texture coordinates",
        _ => "normals",
    };
    MeshError(format!(
        "accessor {} has {} {what} but the POSITION accessor has {vertices} vertices",
        accessor.index(),
        accessor.count()
    ))
}

/// Adds the indices of the buffers that [`read`] will touch.
pub(super) fn buffers_used(primitive: &Primitive, used: &mut BTreeSet<usize>) {
    let accessors = [
        primitive.get(&Semantic::Positions),
        primitive.get(&Semantic::Normals),
        primitive.get(&Semantic::Tangents),
        primitive.get(&Semantic::TexCoords(0)),
        primitive.indices(),
    ];
    for accessor in accessors.into_iter().flatten() {
        add_buffers(&accessor, used);
    }
}

fn add_buffers(accessor: &Accessor, used: &mut BTreeSet<usize>) {
    if let Some(view) = accessor.view() {
        used.insert(view.buffer().index());
    }
    if let Some(sparse) = accessor.sparse() {
        used.insert(sparse.indices().view().buffer().index());
        used.insert(sparse.values().view().buffer().index());
    }
}

/// Decodes a triangle primitive; strips and fans become lists, with the degenerate triangles that
/// strips use for stitching dropped. Every index is checked against the vertex count.
pub(super) fn read(primitive: &Primitive, buffers: &Buffers) -> Result<Part, MeshError> {
    let position_accessor = primitive
        .get(&Semantic::Positions)
        .ok_or_else(|| MeshError("a primitive has no POSITION attribute".to_string()))?;
    let positions = accessor::read_vectors::<3>(&position_accessor, buffers)?;
    let vertex_count = positions.len();
    let vertices = u32::try_from(vertex_count).map_err(|_| {
        MeshError(format!(
            "a primitive has {vertex_count} vertices, too many to index"
        ))
    })?;

    // A per-vertex attribute, if present, with one value per position.
    fn per_vertex<const N: usize>(
        primitive: &Primitive,
        semantic: Semantic,
        vertex_count: usize,
        buffers: &Buffers,
    ) -> Result<Option<Vec<[f32; N]>>, MeshError> {
        match primitive.get(&semantic) {
            Some(a) if a.count() != vertex_count => Err(count_error(&a, &semantic, vertex_count)),
            Some(a) => accessor::read_vectors::<N>(&a, buffers).map(Some),
            None => Ok(None),
        }
    }
    let normals = per_vertex::<3>(primitive, Semantic::Normals, vertex_count, buffers)?;
    let tangents = per_vertex::<4>(primitive, Semantic::Tangents, vertex_count, buffers)?;
    let uvs = per_vertex::<2>(primitive, Semantic::TexCoords(0), vertex_count, buffers)?;

    let order = match primitive.indices() {
        Some(index_accessor) => {
            let order = accessor::read_indices(&index_accessor, buffers)?;
            if let Some(&bad) = order.iter().find(|&&i| i >= vertices) {
                return Err(MeshError(format!(
                    "accessor {}: index {bad} is out of range for {vertex_count} vertices",
                    index_accessor.index()
                )));
            }
            order
        }
        None => (0..vertices).collect(),
    };

    let indices = match primitive.mode() {
        Mode::TriangleStrip => strip_to_list(&order),
        Mode::TriangleFan => fan_to_list(&order),
        // An incomplete last triangle is ignored.
        _ => order[..order.len() - order.len() % 3].to_vec(),
    };
    Ok(Part {
        positions,
        normals,
        tangents,
        uvs,
        indices,
    })
}

/// Triangle `i` of a strip is (v_i, v_{i+1+i%2}, v_{i+2-i%2}) (glTF 2.0, 3.7.2.1), which keeps
/// every triangle's winding the same as the first's.
fn strip_to_list(order: &[u32]) -> Vec<u32> {
    let triangles = order.windows(3).enumerate().map(|(i, w)| {
        if i % 2 == 0 {
            [w[0], w[1], w[2]]
        } else {
            [w[0], w[2], w[1]]
        }
    });
    triangles.filter(|&t| !degenerate(t)).flatten().collect()
}

/// Triangle `i` of a fan is (v_{i+1}, v_{i+2}, v_0) (glTF 2.0, 3.7.2.1).
fn fan_to_list(order: &[u32]) -> Vec<u32> {
    let Some((&centre, rim)) = order.split_first() else {
        return Vec::new();
    };
    let triangles = rim.windows(2).map(|w| [w[0], w[1], centre]);
    triangles.filter(|&t| !degenerate(t)).flatten().collect()
}

/// A triangle that names a vertex twice covers no area.
fn degenerate([a, b, c]: [u32; 3]) -> bool {
    a == b || b == c || a == c
}
