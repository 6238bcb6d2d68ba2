//! The mesh module: built-in shapes, smooth normals, bounds (`shapes`), and the glTF loader
//! against the Khronos sample models (tests/data/gltf, see its SOURCES.md: `gltf_samples`), glTFs
//! built here for the features the samples lack (quantization, strips, fans, mirroring, GLB
//! packing, external buffers: `gltf_built`), and malformed input of every kind, which must give
//! errors and never panic (`gltf_malformed`); the evolving metaballs (`metaballs`). This file
//! holds what they share.

mod gltf_built;
mod gltf_malformed;
mod gltf_samples;
mod metaballs;
mod shapes;

use std::collections::HashMap;
use std::path::Path;

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;
use gabor_lab::mesh::gltf_load::{load_gltf, load_gltf_file};
use gabor_lab::mesh::normals::smooth_normals;
use gabor_lab::mesh::shapes::{bunny, cube, icosphere, square, torus};
use gabor_lab::mesh::{BUILTIN_NAMES, MAX_TRIANGLES, Mesh, builtin, load};
use glam::{Mat4, Quat, Vec3};
use serde_json::{Value, json};

use crate::common::data::{BUNNY_GLB, sample_path};
use crate::common::temp_dir;

/// Every sample with the triangles and vertices its scene shows (counted from the files' JSON:
/// index or vertex counts over the meshes of the default or first scene's nodes).
const SAMPLES: [(&str, usize, usize); 12] = [
    ("Box.gltf", 12, 24),
    ("BoxVertexColors.gltf", 12, 24),
    ("Cameras.gltf", 2, 4),
    ("Duck.gltf", 4212, 2399),
    ("MultipleScenes.gltf", 2, 4),
    ("OrientationTest.gltf", 524, 1048),
    ("RiggedSimple.gltf", 188, 96),
    ("SimpleMeshes.gltf", 2, 6),
    ("SimpleSparseAccessor.gltf", 12, 14),
    ("TextureCoordinateTest.gltf", 10, 20),
    ("Triangle.gltf", 1, 3),
    ("TriangleWithoutIndices.gltf", 1, 3),
];

// ---------------------------------------------------------------------------------------------
// Helpers

fn sample_bytes(name: &str) -> Vec<u8> {
    std::fs::read(sample_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn sample_json(name: &str) -> Value {
    serde_json::from_slice(&sample_bytes(name)).unwrap()
}

fn load_sample(name: &str) -> Mesh {
    load_gltf_file(&sample_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn load_json(value: &Value) -> Result<Mesh, String> {
    load_gltf(&serde_json::to_vec(value).unwrap(), None).map_err(|e| e.0)
}

fn v(p: [f32; 3]) -> Vec3 {
    Vec3::from(p)
}

fn assert_close(a: [f32; 3], b: [f32; 3], tolerance: f32, what: &str) {
    assert!(v(a).distance(v(b)) <= tolerance, "{what}: {a:?} != {b:?}");
}

fn assert_unit_normals(mesh: &Mesh) {
    assert_eq!(mesh.normals.len(), mesh.positions.len(), "{}", mesh.name);
    for (i, n) in mesh.normals.iter().enumerate() {
        let length = v(*n).length();
        assert!(
            (length - 1.0).abs() < 1e-5,
            "{}: normal {i} {n:?} has length {length}",
            mesh.name
        );
    }
}

/// The (unnormalized) normal of triangle `t` from its positions and winding.
fn face_normal(mesh: &Mesh, t: usize) -> Vec3 {
    let [a, b, c] = [0, 1, 2].map(|k| v(mesh.positions[mesh.indices[3 * t + k] as usize]));
    (b - a).cross(c - a)
}

/// Every directed edge appears once and its reverse once: closed, manifold, consistently wound.
fn assert_closed(mesh: &Mesh) {
    let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
    for t in mesh.indices.chunks_exact(3) {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *edges.entry((a, b)).or_default() += 1;
        }
    }
    for (&(a, b), &count) in &edges {
        assert_eq!(count, 1, "{}: edge {a}->{b} used {count} times", mesh.name);
        assert_eq!(
            edges.get(&(b, a)),
            Some(&1),
            "{}: edge {a}-{b} has one side",
            mesh.name
        );
    }
}

/// Every triangle faces away from the origin (for shapes that surround it).
fn assert_outward(mesh: &Mesh) {
    for t in 0..mesh.triangle_count() {
        let centroid = (0..3)
            .map(|k| v(mesh.positions[mesh.indices[3 * t + k] as usize]))
            .sum::<Vec3>()
            / 3.0;
        assert!(
            face_normal(mesh, t).dot(centroid) > 0.0,
            "{}: triangle {t} faces in",
            mesh.name
        );
    }
}

/// The bytes of an embedded glTF's buffer `index`, decoded here independently of the loader.
fn embedded_buffer(gltf: &Value, index: usize) -> Vec<u8> {
    let uri = gltf["buffers"][index]["uri"].as_str().unwrap();
    BASE64.decode(uri.split_once(',').unwrap().1).unwrap()
}

/// A float VEC3 accessor of an embedded glTF, decoded here independently of the loader.
fn raw_vec3(gltf: &Value, accessor: usize) -> Vec<[f32; 3]> {
    let accessor = &gltf["accessors"][accessor];
    assert_eq!(accessor["componentType"], 5126);
    let view = &gltf["bufferViews"][accessor["bufferView"].as_u64().unwrap() as usize];
    let buffer = embedded_buffer(gltf, view["buffer"].as_u64().unwrap() as usize);
    let start = (view["byteOffset"].as_u64().unwrap_or(0)
        + accessor["byteOffset"].as_u64().unwrap_or(0)) as usize;
    let stride = view["byteStride"].as_u64().unwrap_or(12) as usize;
    let float = |at: usize| f32::from_le_bytes(buffer[at..at + 4].try_into().unwrap());
    (0..accessor["count"].as_u64().unwrap() as usize)
        .map(|i| [0, 1, 2].map(|k| float(start + i * stride + 4 * k)))
        .collect()
}

/// A node's local transform applied to a point the long way (scale, rotate, translate; or the
/// column-major matrix), independently of the loader's matrix code.
fn apply_node(node: &Value, p: Vec3) -> Vec3 {
    let floats = |key: &str| -> Option<Vec<f32>> {
        node.get(key).map(|a| {
            a.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap() as f32)
                .collect()
        })
    };
    if let Some(m) = floats("matrix") {
        let column = |c: usize| Vec3::new(m[4 * c], m[4 * c + 1], m[4 * c + 2]);
        return column(0) * p.x + column(1) * p.y + column(2) * p.z + column(3);
    }
    let s = floats("scale").map_or(Vec3::ONE, |s| Vec3::new(s[0], s[1], s[2]));
    let r = floats("rotation").map_or(Quat::IDENTITY, |r| Quat::from_xyzw(r[0], r[1], r[2], r[3]));
    let t = floats("translation").map_or(Vec3::ZERO, |t| Vec3::new(t[0], t[1], t[2]));
    t + r.normalize() * (s * p)
}

/// Builds small glTFs with one embedded buffer, for the features the samples lack.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    /// Appends a bufferView (4-byte aligned) and returns its index.
    fn view(&mut self, bytes: &[u8], stride: Option<usize>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut view =
            json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() });
        if let Some(stride) = stride {
            view["byteStride"] = json!(stride);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(view);
        self.views.len() - 1
    }

    fn accessor(&mut self, accessor: Value) -> usize {
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }

    fn positions(&mut self, positions: &[[f32; 3]]) -> usize {
        let bytes: Vec<u8> = positions
            .iter()
            .flatten()
            .flat_map(|c| c.to_le_bytes())
            .collect();
        let view = self.view(&bytes, None);
        let min = [0, 1, 2].map(|k| positions.iter().map(|p| p[k]).fold(f32::INFINITY, f32::min));
        let max = [0, 1, 2].map(|k| {
            positions
                .iter()
                .map(|p| p[k])
                .fold(f32::NEG_INFINITY, f32::max)
        });
        self.accessor(json!({
            "bufferView": view, "componentType": 5126, "count": positions.len(), "type": "VEC3",
            "min": min, "max": max
        }))
    }

    fn normals(&mut self, normals: &[[f32; 3]]) -> usize {
        let bytes: Vec<u8> = normals
            .iter()
            .flatten()
            .flat_map(|c| c.to_le_bytes())
            .collect();
        let view = self.view(&bytes, None);
        self.accessor(json!({
            "bufferView": view, "componentType": 5126, "count": normals.len(), "type": "VEC3"
        }))
    }

    fn indices(&mut self, indices: &[u16]) -> usize {
        let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.view(&bytes, None);
        self.accessor(json!({
            "bufferView": view, "componentType": 5123, "count": indices.len(), "type": "SCALAR"
        }))
    }

    /// The glTF: the given meshes and nodes, one scene with node 0 as its root.
    fn build(self, meshes: Value, nodes: Value) -> Value {
        json!({
            "asset": { "version": "2.0" },
            "scene": 0,
            "scenes": [{ "nodes": [0] }],
            "nodes": nodes,
            "meshes": meshes,
            "accessors": self.accessors,
            "bufferViews": self.views,
            "buffers": [{
                "byteLength": self.bin.len(),
                "uri": format!("data:application/octet-stream;base64,{}", BASE64.encode(&self.bin))
            }]
        })
    }
}

/// One triangle in the z = 0 plane, counter-clockwise seen from +z, with optional node fields.
fn triangle_gltf(indices: Option<&[u16]>, normals: bool, node: Value) -> Value {
    let mut builder = Builder::default();
    let positions = builder.positions(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let mut primitive = json!({ "attributes": { "POSITION": positions } });
    if normals {
        primitive["attributes"]["NORMAL"] = json!(builder.normals(&[[0.0, 0.0, 1.0]; 3]));
    }
    if let Some(indices) = indices {
        primitive["indices"] = json!(builder.indices(indices));
    }
    let mut node = node;
    node["mesh"] = json!(0);
    builder.build(json!([{ "primitives": [primitive] }]), json!([node]))
}

/// A GLB file from a JSON document and a binary chunk.
fn pack_glb(json: &Value, bin: &[u8]) -> Vec<u8> {
    crate::common::data::pack_glb(&serde_json::to_vec(json).unwrap(), bin)
}

/// A small deterministic generator for garbage input.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

/// Loading must not panic; whatever loads must be a valid mesh with unit normals.
fn load_without_panic(bytes: &[u8]) -> Result<Mesh, String> {
    let result = load_gltf(bytes, None).map_err(|e| e.0);
    match &result {
        Ok(mesh) => {
            mesh.validate().unwrap();
            assert_unit_normals(mesh);
        }
        Err(message) => assert!(!message.is_empty()),
    }
    result
}
