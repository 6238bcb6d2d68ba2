//! Which meshes a glTF shows, and where: the node hierarchy flattened to (mesh, world matrix).

use glam::{Mat4, Quat, Vec3, Vec4};
use gltf::Document;
use gltf::scene::{Node, Transform};

use crate::mesh::MeshError;

/// One mesh placed in the world.
pub(super) struct Instance {
    /// The mesh's index in the document.
    pub mesh: usize,
    /// Its node's local-to-world matrix.
    pub world: Mat4,
}

/// The meshes of the default scene (or the first scene if none is marked; or, in a file without
/// scenes, those under every node that is no node's child; or, in a file without nodes, every mesh
/// as it is), in depth-first order.
///
/// The walk uses its own stack and refuses a node reached twice, so a cyclic or shared hierarchy
/// (both forbidden by glTF) gives an error rather than a stack overflow or an explosion of copies.
pub(super) fn instances(document: &Document) -> Result<Vec<Instance>, MeshError> {
    let nodes: Vec<Node> = document.nodes().collect();
    let scene = match document.as_json().scene {
        Some(index) => Some(document.scenes().nth(index.value()).ok_or_else(|| {
            MeshError(format!(
                "the default scene {} does not exist",
                index.value()
            ))
        })?),
        None => document.scenes().next(),
    };
    let roots: Vec<usize> = match scene {
        Some(scene) => scene.nodes().map(|n| n.index()).collect(),
        None if !nodes.is_empty() => {
            let mut is_child = vec![false; nodes.len()];
            for child in nodes.iter().flat_map(|n| n.children()) {
                if let Some(flag) = is_child.get_mut(child.index()) {
                    *flag = true;
                }
            }
            (0..nodes.len()).filter(|&i| !is_child[i]).collect()
        }
        None => {
            let identity = |mesh| Instance {
                mesh,
                world: Mat4::IDENTITY,
            };
            return Ok((0..document.meshes().len()).map(identity).collect());
        }
    };

    let mut visited = vec![false; nodes.len()];
    let mut found = Vec::new();
    // Reversed so that popping visits the roots, and each node's children, in file order.
    let mut stack: Vec<(usize, Mat4)> = roots.iter().rev().map(|&i| (i, Mat4::IDENTITY)).collect();
    while let Some((index, parent)) = stack.pop() {
        let node = nodes
            .get(index)
            .ok_or_else(|| MeshError(format!("node {index} does not exist")))?;
        if std::mem::replace(&mut visited[index], true) {
            return Err(MeshError(format!(
                "node {index} is reached twice: the node hierarchy has a cycle or a node with two \
                 parents"
            )));
        }
        let world = parent * local_matrix(node)?;
        if let Some(mesh) = node.mesh() {
            found.push(Instance {
                mesh: mesh.index(),
                world,
            });
        }
        let children: Vec<usize> = node.children().map(|c| c.index()).collect();
        stack.extend(children.into_iter().rev().map(|c| (c, world)));
    }
    Ok(found)
}

/// The node's transform: its column-major `matrix`, or translation * rotation * scale.
fn local_matrix(node: &Node) -> Result<Mat4, MeshError> {
    match node.transform() {
        Transform::Matrix { matrix } => Ok(Mat4::from_cols_array_2d(&matrix)),
        Transform::Decomposed {
            translation,
            rotation,
            scale,
        } => {
            // Exporters round quaternions; renormalize, and refuse one that cannot be.
            let rotation = Vec4::from_array(rotation).try_normalize().ok_or_else(|| {
                MeshError(format!(
                    "node {} has an invalid rotation {rotation:?}",
                    node.index()
                ))
            })?;
            Ok(Mat4::from_scale_rotation_translation(
                Vec3::from(scale),
                Quat::from_vec4(rotation),
                Vec3::from(translation),
            ))
        }
    }
}
