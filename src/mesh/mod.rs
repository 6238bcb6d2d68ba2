//! Triangle meshes: built-in shapes, glTF loading, normals, bounds.
