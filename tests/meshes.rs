//! The mesh module: built-in shapes, smooth normals, bounds, and the glTF loader against the
//! Khronos sample models (shared/data/gltf, see its SOURCES.md), glTFs built here for the features
//! the samples lack (quantization, strips, fans, mirroring, GLB packing, external buffers), and
//! malformed input of every kind, which must give errors and never panic.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;
use gabor_lab::mesh::gltf_load::{load_gltf, load_gltf_file};
use gabor_lab::mesh::normals::smooth_normals;
use gabor_lab::mesh::shapes::{bunny, cube, icosphere, square, torus};
use gabor_lab::mesh::{BUILTIN_NAMES, MAX_TRIANGLES, Mesh, builtin, load};
use glam::{Mat4, Quat, Vec3};
use serde_json::{Value, json};

/// Where CI lays shared/ beside the clone.
const SAMPLES_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/gltf");
const BUNNY_GLB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/bunny.glb");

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

fn sample_path(name: &str) -> PathBuf {
    Path::new(SAMPLES_DIR).join(name)
}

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
    let mut text = serde_json::to_vec(json).unwrap();
    while !text.len().is_multiple_of(4) {
        text.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut glb = Vec::with_capacity(total);
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&(total as u32).to_le_bytes());
    glb.extend_from_slice(&(text.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&text);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bin);
    glb
}

/// A fresh directory under the system temp dir for one test.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gabor-lab-meshes-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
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

// ---------------------------------------------------------------------------------------------
// The sample models

#[test]
fn every_sample_loads_with_the_expected_counts() {
    for (name, triangles, vertices) in SAMPLES {
        let mesh = load_sample(name);
        assert_eq!(mesh.triangle_count(), triangles, "{name}");
        assert_eq!(mesh.positions.len(), vertices, "{name}");
        assert_eq!(mesh.name, name.trim_end_matches(".gltf"));
        mesh.validate().unwrap();
        assert_unit_normals(&mesh);
        // Loading from bytes gives the same geometry (only the name differs).
        let from_bytes = load_gltf(&sample_bytes(name), None).unwrap();
        assert_eq!(from_bytes.positions, mesh.positions, "{name}");
        assert_eq!(from_bytes.indices, mesh.indices, "{name}");
    }
}

#[test]
fn box_node_matrix_rotates_z_up_to_y_up() {
    let mesh = load_sample("Box.gltf");
    assert_eq!(mesh.triangle_count(), 12);
    let (min, max) = mesh.bounds();
    assert_close(min, [-0.5; 3], 1e-6, "min");
    assert_close(max, [0.5; 3], 1e-6, "max");
    // The root's matrix has columns (1,0,0), (0,0,-1), (0,1,0): (x, y, z) -> (x, z, -y).
    let gltf = sample_json("Box.gltf");
    let rotate = |[x, y, z]: [f32; 3]| [x, z, -y];
    let positions = raw_vec3(&gltf, 2);
    let normals = raw_vec3(&gltf, 1);
    assert_eq!(mesh.positions.len(), positions.len());
    for i in 0..positions.len() {
        assert_close(mesh.positions[i], rotate(positions[i]), 1e-6, "position");
        assert_close(mesh.normals[i], rotate(normals[i]), 1e-6, "normal");
    }
    // The file's normals were not the rotated ones, so the check above sees the rotation.
    assert!((0..positions.len()).any(|i| v(normals[i]).distance(v(rotate(normals[i]))) > 0.5));
}

#[test]
fn duck_root_scale_is_applied() {
    let mesh = load_sample("Duck.gltf");
    assert_eq!(mesh.triangle_count(), 4212);
    // The POSITION accessor's min/max, times the root's 0.01.
    let (min, max) = mesh.bounds();
    assert_close(min, [-0.692985, 0.0992937, -0.613282], 1e-4, "min");
    assert_close(max, [0.961799, 1.6397, 0.539252], 1e-4, "max");
    let largest = (v(max) - v(min)).max_element();
    assert!(
        largest > 1.0 && largest < 2.0,
        "of order 1, not 100: {largest}"
    );
}

#[test]
fn triangle_with_and_without_indices() {
    for name in ["Triangle.gltf", "TriangleWithoutIndices.gltf"] {
        let mesh = load_sample(name);
        assert_eq!(mesh.triangle_count(), 1, "{name}");
        assert_eq!(
            mesh.positions,
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        );
        assert_eq!(mesh.indices, [0, 1, 2]);
        // No normals in the file: computed, facing the counter-clockwise side.
        assert_eq!(mesh.normals, [[0.0, 0.0, 1.0]; 3], "{name}");
    }
}

#[test]
fn simple_meshes_shows_the_shared_mesh_once_per_node() {
    let mesh = load_sample("SimpleMeshes.gltf");
    assert_eq!(mesh.triangle_count(), 2);
    assert_eq!(mesh.positions.len(), 6);
    for i in 0..3 {
        let moved = (v(mesh.positions[i]) + Vec3::X).to_array();
        assert_close(
            mesh.positions[i + 3],
            moved,
            0.0,
            "second copy translated by (1,0,0)",
        );
    }
    assert_eq!(
        mesh.indices[3..].iter().map(|i| i - 3).collect::<Vec<_>>(),
        mesh.indices[..3]
    );
}

#[test]
fn multiple_scenes_loads_the_default_scene() {
    let mesh = load_sample("MultipleScenes.gltf");
    // Scene 1 (the default) shows mesh 1: a quad. Scene 0 would be mesh 0, one triangle.
    assert_eq!(mesh.triangle_count(), 2);
    assert_eq!(
        mesh.positions,
        raw_vec3(&sample_json("MultipleScenes.gltf"), 3)
    );
}

#[test]
fn sparse_accessor_substitutions_are_present() {
    let mesh = load_sample("SimpleSparseAccessor.gltf");
    assert_eq!(mesh.positions.len(), 14);
    // The file's sparse indices 8, 10, 12 replace (1,1,0), (3,1,0), (5,1,0) by these:
    assert_eq!(mesh.positions[8], [1.0, 2.0, 0.0]);
    assert_eq!(mesh.positions[10], [3.0, 3.0, 0.0]);
    assert_eq!(mesh.positions[12], [5.0, 4.0, 0.0]);
    // Those not listed keep their base values.
    assert_eq!(mesh.positions[9], [2.0, 1.0, 0.0]);
    assert_eq!(mesh.positions[13], [6.0, 1.0, 0.0]);
    assert_eq!(mesh.bounds().1, [6.0, 4.0, 0.0]);
}

#[test]
fn orientation_test_applies_every_node_transform_and_reads_u8_indices() {
    let gltf = sample_json("OrientationTest.gltf");
    let index_types: Vec<u64> = gltf["meshes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            let accessor = m["primitives"][0]["indices"].as_u64().unwrap() as usize;
            gltf["accessors"][accessor]["componentType"]
                .as_u64()
                .unwrap()
        })
        .collect();
    assert!(index_types.contains(&5121), "the sample has u8 indices");

    let mesh = load_sample("OrientationTest.gltf");
    assert_eq!(mesh.triangle_count(), 524);
    // The scene's nodes are all roots with a mesh each; the loader appends them in scene order.
    let mut at = 0;
    let mut rotated_nodes = 0;
    for node_index in gltf["scenes"][0]["nodes"].as_array().unwrap() {
        let node = &gltf["nodes"][node_index.as_u64().unwrap() as usize];
        let primitive = &gltf["meshes"][node["mesh"].as_u64().unwrap() as usize]["primitives"][0];
        let positions = raw_vec3(
            &gltf,
            primitive["attributes"]["POSITION"].as_u64().unwrap() as usize,
        );
        let normals = raw_vec3(
            &gltf,
            primitive["attributes"]["NORMAL"].as_u64().unwrap() as usize,
        );
        let origin = apply_node(node, Vec3::ZERO);
        for (p, n) in positions.iter().zip(&normals) {
            let expected = apply_node(node, v(*p));
            assert_close(mesh.positions[at], expected.to_array(), 1e-4, "position");
            // Rotation (and near-unit scale) only: the normal turns like a direction.
            let turned = (apply_node(node, v(*n)) - origin).normalize();
            assert_close(mesh.normals[at], turned.to_array(), 1e-4, "normal");
            at += 1;
        }
        if node.get("rotation").is_some() || node.get("matrix").is_some() {
            rotated_nodes += 1;
        }
    }
    assert_eq!(at, mesh.positions.len());
    assert!(rotated_nodes >= 6, "{rotated_nodes} nodes with a rotation");
}

#[test]
fn normals_are_unit_length_everywhere() {
    for (name, _, _) in SAMPLES {
        assert_unit_normals(&load_sample(name));
    }
    for name in BUILTIN_NAMES {
        assert_unit_normals(&builtin(name).unwrap());
    }
    assert_unit_normals(&icosphere(0));
    assert_unit_normals(&torus(2.0, 0.1, 7, 3));
    assert_unit_normals(&square(1));
}

// ---------------------------------------------------------------------------------------------
// Features the samples lack, in glTFs built here

#[test]
fn quantized_normalized_positions_and_normals_are_dequantized() {
    let mut builder = Builder::default();
    // i16 normalized VEC3 positions, padded to an 8-byte stride as KHR_mesh_quantization asks.
    let shorts: [[i16; 3]; 3] = [[32767, 0, 0], [0, 32767, -32768], [-32767, -16384, 16384]];
    let bytes: Vec<u8> = shorts
        .iter()
        .flat_map(|p| p.iter().flat_map(|c| c.to_le_bytes()).chain([0, 0]))
        .collect();
    let view = builder.view(&bytes, Some(8));
    let positions = builder.accessor(json!({
        "bufferView": view, "componentType": 5122, "normalized": true, "count": 3, "type": "VEC3",
        "min": [-32767, -16384, -32768], "max": [32767, 32767, 16384]
    }));
    // i8 normalized VEC3 normals, padded to a 4-byte stride.
    let bytes: Vec<u8> = [[0i8, 0, 127], [0, 0, 127], [0, 0, 127]]
        .iter()
        .flat_map(|n| n.iter().map(|&c| c as u8).chain([0]))
        .collect();
    let view = builder.view(&bytes, Some(4));
    let normals = builder.accessor(json!({
        "bufferView": view, "componentType": 5120, "normalized": true, "count": 3, "type": "VEC3"
    }));
    // u8 indices.
    let view = builder.view(&[0, 1, 2], None);
    let indices = builder.accessor(json!({
        "bufferView": view, "componentType": 5121, "count": 3, "type": "SCALAR"
    }));
    let mut gltf = builder.build(
        json!([{ "primitives": [{
            "attributes": { "POSITION": positions, "NORMAL": normals }, "indices": indices
        }] }]),
        json!([{ "mesh": 0 }]),
    );
    gltf["extensionsUsed"] = json!(["KHR_mesh_quantization"]);
    gltf["extensionsRequired"] = json!(["KHR_mesh_quantization"]);

    let mesh = load_json(&gltf).unwrap();
    assert_eq!(mesh.triangle_count(), 1);
    // c / 32767, with -32768 clamped to -1.
    let expected = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, -1.0],
        [-1.0, -16384.0 / 32767.0, 16384.0 / 32767.0],
    ];
    for (got, want) in mesh.positions.iter().zip(expected) {
        assert_close(*got, want, 1e-6, "dequantized position");
    }
    assert_eq!(mesh.normals, [[0.0, 0.0, 1.0]; 3]);
}

#[test]
fn quantized_integer_positions_are_scaled_by_their_node() {
    let mut builder = Builder::default();
    let shorts: [[u16; 3]; 3] = [[0, 0, 0], [1000, 0, 0], [0, 1000, 0]];
    let bytes: Vec<u8> = shorts
        .iter()
        .flat_map(|p| p.iter().flat_map(|c| c.to_le_bytes()).chain([0, 0]))
        .collect();
    let view = builder.view(&bytes, Some(8));
    let positions = builder.accessor(json!({
        "bufferView": view, "componentType": 5123, "count": 3, "type": "VEC3",
        "min": [0, 0, 0], "max": [1000, 1000, 0]
    }));
    let mut gltf = builder.build(
        json!([{ "primitives": [{ "attributes": { "POSITION": positions } }] }]),
        json!([{ "mesh": 0, "scale": [0.001, 0.001, 0.001], "translation": [0.0, 0.0, 2.0] }]),
    );
    gltf["extensionsUsed"] = json!(["KHR_mesh_quantization"]);
    gltf["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    let mesh = load_json(&gltf).unwrap();
    let expected = [[0.0, 0.0, 2.0], [1.0, 0.0, 2.0], [0.0, 1.0, 2.0]];
    for (got, want) in mesh.positions.iter().zip(expected) {
        assert_close(*got, want, 1e-6, "dequantized position");
    }
    assert_eq!(mesh.normals, [[0.0, 0.0, 1.0]; 3]);
}

#[test]
fn strips_and_fans_become_consistently_wound_lists() {
    let mut builder = Builder::default();
    let strip = builder.positions(&[
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ]);
    let fan = builder.positions(&[
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 1.0],
        [1.0, 1.0, 1.0],
        [0.0, 1.0, 1.0],
        [-1.0, 1.0, 1.0],
    ]);
    // A strip given through indices, with a repeated index making one degenerate join.
    let stitched = builder.indices(&[0, 1, 2, 3, 3]);
    let gltf = builder.build(
        json!([{ "primitives": [
            { "attributes": { "POSITION": strip }, "mode": 5 },
            { "attributes": { "POSITION": fan }, "mode": 6 },
            { "attributes": { "POSITION": strip }, "mode": 5, "indices": stitched }
        ] }]),
        json!([{ "mesh": 0 }]),
    );
    let mesh = load_json(&gltf).unwrap();
    // 2 from the strip, 3 from the fan, 2 from the indexed strip (its degenerate ones dropped).
    assert_eq!(mesh.triangle_count(), 7);
    for t in 0..mesh.triangle_count() {
        assert!(
            face_normal(&mesh, t).z > 0.0,
            "triangle {t} is wound the other way"
        );
    }
    assert!(mesh.normals.iter().all(|n| *n == [0.0, 0.0, 1.0]));
}

#[test]
fn points_and_lines_are_skipped() {
    let mut builder = Builder::default();
    let positions = builder.positions(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let gltf = builder.build(
        json!([{ "primitives": [
            { "attributes": { "POSITION": positions }, "mode": 0 },
            { "attributes": { "POSITION": positions }, "mode": 1 },
            { "attributes": { "POSITION": positions }, "mode": 4 }
        ] }]),
        json!([{ "mesh": 0 }]),
    );
    let mesh = load_json(&gltf).unwrap();
    assert_eq!(mesh.triangle_count(), 1);
    assert_eq!(mesh.positions.len(), 3);

    let mut lines_only = gltf.clone();
    lines_only["meshes"][0]["primitives"] = json!([
        { "attributes": { "POSITION": positions }, "mode": 0 },
        { "attributes": { "POSITION": positions }, "mode": 3 }
    ]);
    let message = load_json(&lines_only).unwrap_err();
    assert!(message.contains("no triangles"), "{message}");
}

#[test]
fn mirroring_nodes_flip_the_winding() {
    for scale in [[-1.0, 1.0, 1.0], [1.0, 1.0, -1.0], [-2.0, -2.0, -2.0]] {
        let gltf = triangle_gltf(Some(&[0, 1, 2]), true, json!({ "scale": scale }));
        let mesh = load_json(&gltf).unwrap();
        let face = face_normal(&mesh, 0).normalize();
        for n in &mesh.normals {
            // The file's normal, turned by the inverse transpose, agrees with the new winding.
            assert_close(*n, face.to_array(), 1e-6, "normal vs winding");
        }
        let expected_z = if scale[2] < 0.0 { -1.0 } else { 1.0 };
        assert_eq!(face.z.signum(), expected_z, "scale {scale:?}");
    }
}

#[test]
fn nodes_without_a_scene_and_meshes_without_nodes_load() {
    let mut gltf = triangle_gltf(None, false, json!({ "translation": [0.0, 0.0, 5.0] }));
    gltf.as_object_mut().unwrap().remove("scene");
    gltf.as_object_mut().unwrap().remove("scenes");
    let mesh = load_json(&gltf).unwrap();
    assert_eq!(
        mesh.bounds().0[2],
        5.0,
        "the root-less node's translation applies"
    );

    gltf.as_object_mut().unwrap().remove("nodes");
    let mesh = load_json(&gltf).unwrap();
    assert_eq!(mesh.triangle_count(), 1);
    assert_eq!(mesh.bounds().0[2], 0.0);
}

#[test]
fn a_glb_packed_from_a_sample_loads_the_same() {
    let mut gltf = sample_json("Box.gltf");
    let bin = embedded_buffer(&gltf, 0);
    gltf["buffers"][0].as_object_mut().unwrap().remove("uri");
    let glb = pack_glb(&gltf, &bin);
    let from_glb = load_gltf(&glb, None).unwrap();
    let from_gltf = load_sample("Box.gltf");
    assert_eq!(from_glb.positions, from_gltf.positions);
    assert_eq!(from_glb.normals, from_gltf.normals);
    assert_eq!(from_glb.indices, from_gltf.indices);
}

#[test]
fn external_buffers_are_read_beside_the_file() {
    let mut gltf = sample_json("Triangle.gltf");
    let bin = embedded_buffer(&gltf, 0);
    gltf["buffers"][0]["uri"] = json!("my%20triangle.bin");
    let dir = temp_dir("external");
    std::fs::write(dir.join("my triangle.bin"), &bin).unwrap();
    let path = dir.join("triangle.gltf");
    std::fs::write(&path, serde_json::to_vec(&gltf).unwrap()).unwrap();

    let mesh = load_gltf_file(&path).unwrap();
    assert_eq!(mesh.name, "triangle");
    assert_eq!(mesh.positions, load_sample("Triangle.gltf").positions);
    assert_eq!(
        load(path.to_str().unwrap()).unwrap().positions,
        mesh.positions
    );

    // Without a directory (the browser), the message says what to use instead.
    let message = load_json(&gltf).unwrap_err();
    assert!(
        message.contains(".glb") && message.contains("my%20triangle.bin"),
        "{message}"
    );
    // A missing file is named.
    std::fs::remove_file(dir.join("my triangle.bin")).unwrap();
    let message = load_gltf_file(&path).unwrap_err().0;
    assert!(message.contains("my triangle.bin"), "{message}");
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// Malformed input: errors with messages, never panics

#[test]
fn empty_truncated_and_garbage_input_are_errors() {
    let message = load_gltf(&[], None).unwrap_err().0;
    assert!(message.contains("empty"), "{message}");
    assert!(load_without_panic(b"   \n").is_err());
    assert!(load_without_panic(br#"{"asset": {"version": "2.0"}, "meshes": ["#).is_err());
    assert!(load_without_panic(b"solid cube\nfacet normal 0 0 1\n").is_err());
    assert!(load_without_panic(br#"{"asset": {"version": "2.0"}}"#).is_err());
    assert!(load_without_panic(b"[1, 2, 3]").is_err());
    // Deep nesting stops at the JSON parser's recursion limit, not in a stack overflow.
    let deep = format!(
        "{{\"asset\": {{\"version\": \"2.0\"}}, \"extras\": {}",
        "{\"a\": ".repeat(100_000)
    );
    assert!(load_without_panic(deep.as_bytes()).is_err());

    let mut random = XorShift(0x9E37_79B9_7F4A_7C15);
    for round in 0..300 {
        let length = (random.next() % 3000) as usize;
        let mut bytes = random.bytes(length);
        // Some start like a GLB (with a plausible header) or like JSON, to get past the sniffing.
        match round % 3 {
            0 if bytes.len() >= 12 => {
                bytes[..4].copy_from_slice(b"glTF");
                bytes[4..8].copy_from_slice(&2u32.to_le_bytes());
                if round % 2 == 0 {
                    let length = bytes.len() as u32;
                    bytes[8..12].copy_from_slice(&length.to_le_bytes());
                }
            }
            1 if !bytes.is_empty() => bytes[0] = b'{',
            _ => {}
        }
        assert!(
            load_without_panic(&bytes).is_err(),
            "garbage round {round} loaded"
        );
    }
}

#[test]
fn truncated_copies_of_every_file_are_errors() {
    let mut files: Vec<(String, Vec<u8>)> = SAMPLES
        .iter()
        .map(|(name, _, _)| (name.to_string(), sample_bytes(name)))
        .collect();
    files.push(("bunny.glb".to_string(), std::fs::read(BUNNY_GLB).unwrap()));
    for (name, bytes) in &files {
        let mut cuts: Vec<usize> = (0..16).map(|k| bytes.len() * k / 16).collect();
        // Just before the closing brace (a .gltf) or the last byte (a .glb).
        cuts.push(
            bytes
                .iter()
                .rposition(|&b| b == b'}')
                .filter(|_| name.ends_with(".gltf"))
                .unwrap_or(bytes.len() - 1),
        );
        for cut in cuts {
            let result = load_without_panic(&bytes[..cut]);
            assert!(
                result.is_err(),
                "{name} cut to {cut} of {} bytes loaded",
                bytes.len()
            );
        }
    }
}

#[test]
fn a_glb_with_lying_lengths_is_an_error() {
    let bunny = std::fs::read(BUNNY_GLB).unwrap();
    assert!(load_gltf(&bunny, None).is_ok());
    let with = |at: usize, value: u32| {
        let mut bytes = bunny.clone();
        bytes[at..at + 4].copy_from_slice(&value.to_le_bytes());
        bytes
    };
    let json_length = u32::from_le_bytes(bunny[12..16].try_into().unwrap()) as usize;
    let bin_header = 20 + json_length;
    let cases = [
        (
            "total length beyond the file",
            with(8, bunny.len() as u32 + 1),
            "truncated",
        ),
        ("total length 0", with(8, 0), "too short"),
        ("total length 11", with(8, 11), "too short"),
        ("total length u32::MAX", with(8, u32::MAX), "truncated"),
        ("version 1", with(4, 1), "version 1"),
        (
            "JSON chunk beyond the file",
            with(12, u32::MAX - 3),
            "truncated",
        ),
        (
            "BIN chunk beyond the file",
            with(bin_header, bunny.len() as u32),
            "truncated",
        ),
        (
            "BIN chunk shorter than its buffer",
            with(bin_header, 400),
            "truncated",
        ),
        (
            "first chunk not JSON",
            with(16, u32::from_le_bytes(*b"BIN\0")),
            "JSON",
        ),
    ];
    for (what, bytes, needle) in cases {
        let message = load_without_panic(&bytes).unwrap_err();
        assert!(message.contains(needle), "{what}: {message}");
    }
    // Only the header: no chunks at all.
    let mut header = with(8, 12);
    header.truncate(12);
    assert!(load_without_panic(&header).is_err());
}

#[test]
fn required_compression_extensions_are_refused_by_name() {
    for names in [
        vec!["KHR_draco_mesh_compression"],
        vec!["EXT_meshopt_compression"],
        vec![
            "KHR_materials_unlit",
            "KHR_draco_mesh_compression",
            "EXT_meshopt_compression",
        ],
    ] {
        let mut gltf = sample_json("Triangle.gltf");
        gltf["extensionsUsed"] = json!(names);
        gltf["extensionsRequired"] = json!(names);
        let message = load_json(&gltf).unwrap_err();
        for name in names.iter().filter(|n| !n.starts_with("KHR_materials")) {
            assert!(message.contains(name), "{message}");
        }
        assert!(
            !message.contains("KHR_materials_unlit"),
            "a supported one is not listed: {message}"
        );
    }
    // Used but not required: the uncompressed data is there and loads.
    let mut gltf = sample_json("Triangle.gltf");
    gltf["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
    assert_eq!(load_json(&gltf).unwrap().triangle_count(), 1);
    // Unknown extensions that are required are refused too.
    gltf["extensionsRequired"] = json!(["EXT_something_new"]);
    assert!(load_json(&gltf).unwrap_err().contains("EXT_something_new"));
}

#[test]
fn application_specific_attributes_are_ignored() {
    let mut gltf = triangle_gltf(Some(&[0, 1, 2]), false, json!({}));
    gltf["meshes"][0]["primitives"][0]["attributes"]["_BATCHID"] = json!(0);
    assert_eq!(load_json(&gltf).unwrap().triangle_count(), 1);
}

#[test]
fn an_index_out_of_range_is_an_error() {
    let gltf = triangle_gltf(Some(&[0, 1, 5]), false, json!({}));
    let message = load_json(&gltf).unwrap_err();
    assert!(
        message.contains("out of range") && message.contains('5'),
        "{message}"
    );
}

#[test]
fn missing_or_short_buffers_are_errors() {
    // No uri in a .gltf: it would be a GLB's binary chunk.
    let mut gltf = sample_json("Triangle.gltf");
    gltf["buffers"][0].as_object_mut().unwrap().remove("uri");
    let message = load_json(&gltf).unwrap_err();
    assert!(message.contains("binary chunk"), "{message}");
    // A data: URI shorter than the byteLength.
    let mut gltf = sample_json("Triangle.gltf");
    let bin = embedded_buffer(&gltf, 0);
    gltf["buffers"][0]["uri"] = json!(format!(
        "data:application/octet-stream;base64,{}",
        BASE64.encode(&bin[..20])
    ));
    let message = load_json(&gltf).unwrap_err();
    assert!(message.contains("truncated"), "{message}");
    // Not base64.
    gltf["buffers"][0]["uri"] = json!("data:application/octet-stream;base64,@@@@");
    assert!(load_json(&gltf).unwrap_err().contains("base64"));
    // A web address.
    gltf["buffers"][0]["uri"] = json!("https://example.com/triangle.bin");
    assert!(load_json(&gltf).unwrap_err().contains("not a local file"));
    // A bufferView beyond its buffer.
    let mut gltf = sample_json("Triangle.gltf");
    gltf["bufferViews"][1]["byteLength"] = json!(3600);
    assert!(load_json(&gltf).unwrap_err().contains("outside buffer"));
}

#[test]
fn node_cycles_are_errors() {
    let mut gltf = triangle_gltf(None, false, json!({ "children": [1] }));
    gltf["nodes"] = json!([{ "children": [1] }, { "children": [0], "mesh": 0 }]);
    let message = load_json(&gltf).unwrap_err();
    assert!(message.contains("cycle"), "{message}");
    // Two parents for one node.
    gltf["nodes"] = json!([{ "children": [1, 2] }, { "children": [2] }, { "mesh": 0 }]);
    assert!(load_json(&gltf).unwrap_err().contains("two parents"));
}

#[test]
fn a_scene_over_the_triangle_limit_is_an_error() {
    let mut gltf = triangle_gltf(Some(&[0, 1, 2]), false, json!({}));
    let claimed = 3 * (MAX_TRIANGLES + 1);
    gltf["accessors"][1]["count"] = json!(claimed);
    let message = load_json(&gltf).unwrap_err();
    assert!(message.contains("limit"), "{message}");
    // Many nodes sharing a mesh add up too.
    let mut gltf = triangle_gltf(Some(&[0, 1, 2]), false, json!({}));
    gltf["accessors"][1]["count"] = json!(3 * (MAX_TRIANGLES / 4));
    let nodes: Vec<Value> = (0..5).map(|_| json!({ "mesh": 0 })).collect();
    gltf["nodes"] = json!(nodes);
    gltf["scenes"][0]["nodes"] = json!([0, 1, 2, 3, 4]);
    assert!(load_json(&gltf).unwrap_err().contains("limit"));
}

/// Every number and every object key of several samples, changed or removed one at a time: the
/// loader must answer each variant without panicking (and anything it loads must be valid).
#[test]
fn mutated_samples_never_panic() {
    fn leaves(value: &Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
        match value {
            Value::Object(map) => {
                for (key, child) in map {
                    path.push(key.clone());
                    out.push(path.clone());
                    leaves(child, path, out);
                    path.pop();
                }
            }
            Value::Array(items) => {
                for (i, child) in items.iter().enumerate() {
                    path.push(i.to_string());
                    if !child.is_object() && !child.is_array() {
                        out.push(path.clone());
                    }
                    leaves(child, path, out);
                    path.pop();
                }
            }
            _ => {}
        }
    }
    fn at<'a>(value: &'a mut Value, path: &[String]) -> &'a mut Value {
        path.iter().fold(value, |v, key| match v {
            Value::Array(items) => &mut items[key.parse::<usize>().unwrap()],
            _ => &mut v[key.as_str()],
        })
    }
    let replacements = [
        json!(0),
        json!(1),
        json!(2),
        json!(3),
        json!(4),
        json!(7),
        json!(255),
        json!(65535),
        json!(4294967295u64),
        json!(18446744073709551615u64),
        json!(-1),
        json!(0.5),
        json!(1e30),
        json!(null),
        json!("SCALAR"),
        json!([]),
    ];
    let mut variants = 0;
    let mut loaded = 0;
    for name in [
        "Triangle.gltf",
        "TriangleWithoutIndices.gltf",
        "Box.gltf",
        "SimpleMeshes.gltf",
        "SimpleSparseAccessor.gltf",
        "MultipleScenes.gltf",
    ] {
        let original = sample_json(name);
        let mut paths = Vec::new();
        leaves(&original, &mut Vec::new(), &mut paths);
        for path in paths {
            let is_uri = path.last().is_some_and(|k| k == "uri");
            for replacement in &replacements {
                if is_uri && !replacement.is_string() {
                    continue;
                }
                let mut gltf = original.clone();
                *at(&mut gltf, &path) = replacement.clone();
                variants += 1;
                loaded +=
                    usize::from(load_without_panic(&serde_json::to_vec(&gltf).unwrap()).is_ok());
            }
            // And the key removed (array elements are left in place).
            if let Some((last, parent)) = path.split_last() {
                let mut gltf = original.clone();
                if let Value::Object(map) = at(&mut gltf, parent) {
                    map.remove(last);
                    variants += 1;
                    loaded += usize::from(
                        load_without_panic(&serde_json::to_vec(&gltf).unwrap()).is_ok(),
                    );
                }
            }
        }
    }
    assert!(variants > 3000, "{variants} variants");
    assert!(
        loaded > 0 && loaded < variants,
        "{loaded} of {variants} variants loaded"
    );
}

// ---------------------------------------------------------------------------------------------
// Built-in shapes

#[test]
fn icosphere_is_a_closed_unit_sphere_with_exact_normals() {
    for subdivisions in 0..=4 {
        let mesh = icosphere(subdivisions);
        assert_eq!(mesh.triangle_count(), 20 * 4_usize.pow(subdivisions));
        assert_eq!(mesh.positions.len(), 10 * 4_usize.pow(subdivisions) + 2);
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            assert!((v(*p).length() - 1.0).abs() < 1e-6);
            assert_eq!(n, p, "normal = position");
            assert_close(
                *n,
                v(*p).normalize().to_array(),
                1e-6,
                "normal = normalized position",
            );
        }
        assert_closed(&mesh);
        assert_outward(&mesh);
        mesh.validate().unwrap();
    }
    // Clamped, not allowed to explode.
    assert!(icosphere(u32::MAX).triangle_count() <= MAX_TRIANGLES);
}

#[test]
fn square_is_a_grid_facing_z() {
    let mesh = square(100);
    assert_eq!(mesh.triangle_count(), 20000);
    assert_eq!(mesh.positions.len(), 101 * 101);
    assert_eq!(mesh.bounds(), ([-1.0, -1.0, 0.0], [1.0, 1.0, 0.0]));
    assert!(mesh.normals.iter().all(|n| *n == [0.0, 0.0, 1.0]));
    for t in 0..mesh.triangle_count() {
        assert!(face_normal(&mesh, t).z > 0.0);
    }
    let one = square(1);
    assert_eq!(one.triangle_count(), 2);
    assert_eq!(one.positions.len(), 4);
    assert_eq!(square(0).triangle_count(), 2, "n is clamped to at least 1");
    mesh.validate().unwrap();
}

#[test]
fn cube_has_sharp_face_normals() {
    let mesh = cube();
    assert_eq!(mesh.triangle_count(), 12);
    assert_eq!(mesh.positions.len(), 24);
    assert_eq!(mesh.bounds(), ([-1.0; 3], [1.0; 3]));
    for t in 0..12 {
        let face = face_normal(&mesh, t).normalize();
        for k in 0..3 {
            let n = mesh.normals[mesh.indices[3 * t + k] as usize];
            assert_close(n, face.to_array(), 1e-6, "vertex normal = face normal");
        }
    }
    let distinct: std::collections::BTreeSet<[i32; 3]> =
        mesh.normals.iter().map(|n| n.map(|c| c as i32)).collect();
    assert_eq!(distinct.len(), 6);
    assert_outward(&mesh);
    mesh.validate().unwrap();
}

#[test]
fn torus_is_closed_with_analytic_normals() {
    let (major, minor) = (1.0_f32, 0.25_f32);
    let mesh = torus(major, minor, 48, 24);
    assert_eq!(mesh.triangle_count(), 2 * 48 * 24);
    assert_eq!(mesh.positions.len(), 48 * 24);
    assert_closed(&mesh);
    let (min, max) = mesh.bounds();
    assert_close(min, [-1.25, -0.25, -1.25], 1e-5, "min");
    assert_close(max, [1.25, 0.25, 1.25], 1e-5, "max");
    for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
        // The normal points from the nearest point of the core circle (in the XZ plane) to p.
        let p = v(*p);
        let core = Vec3::new(p.x, 0.0, p.z).normalize() * major;
        assert_close(*n, ((p - core) / minor).to_array(), 1e-5, "analytic normal");
    }
    // Winding agrees with the normals.
    for t in 0..mesh.triangle_count() {
        let n = v(mesh.normals[mesh.indices[3 * t] as usize]);
        assert!(face_normal(&mesh, t).dot(n) > 0.0, "triangle {t}");
    }
    mesh.validate().unwrap();
    assert!(
        torus(1.0, 0.1, 0, 1).triangle_count() >= 18,
        "clamped to at least 3 x 3"
    );
}

#[test]
fn bunny_has_3674_triangles_and_smooth_normals() {
    let mesh = bunny().unwrap();
    assert_eq!(mesh.name, "bunny");
    assert_eq!(mesh.triangle_count(), 3674);
    assert_eq!(mesh.positions.len(), 1839);
    let smooth = smooth_normals(&mesh.positions, &mesh.indices);
    for (n, s) in mesh.normals.iter().zip(&smooth) {
        assert_close(*n, *s, 1e-6, "smooth normal");
    }
    // Y is up: the bunny is taller than it is deep, and sits on y = 0.
    let (min, max) = mesh.bounds();
    assert!(min[1].abs() < 0.01 && max[1] > 9.0, "{min:?} {max:?}");
    // The same file through the loader from disk.
    let from_file = load_gltf_file(Path::new(BUNNY_GLB)).unwrap();
    assert_eq!(from_file.positions, mesh.positions);
    assert_eq!(from_file.indices, mesh.indices);
}

#[test]
fn builtin_names_and_load() {
    for name in BUILTIN_NAMES {
        let mesh = builtin(name).unwrap();
        assert_eq!(mesh.name, name);
        mesh.validate().unwrap();
        assert_eq!(load(name).unwrap(), mesh);
    }
    assert_eq!(builtin("Torus").unwrap().name, "torus");
    let message = builtin("teapot").unwrap_err().0;
    for name in BUILTIN_NAMES {
        assert!(message.contains(name), "{message}");
    }
    let message = load("no/such/mesh.glb").unwrap_err().0;
    assert!(
        message.contains("icosphere") && message.contains("no/such/mesh.glb"),
        "{message}"
    );
    let from_path = load(sample_path("Box.gltf").to_str().unwrap()).unwrap();
    assert_eq!(from_path.triangle_count(), 12);
}

// ---------------------------------------------------------------------------------------------
// Normals, bounds, normalization, validation

#[test]
fn smooth_normals_of_a_flat_grid_face_z() {
    let grid = square(10);
    for n in smooth_normals(&grid.positions, &grid.indices) {
        assert_eq!(n, [0.0, 0.0, 1.0]);
    }
}

#[test]
fn smooth_normals_weight_by_area_and_skip_degenerates() {
    // Vertex 0 is shared by a big triangle in the XY plane (area 2, normal +z) and a small one in
    // the XZ plane (area 0.5, normal -y); vertex 5 belongs to no triangle; the last triangle is
    // degenerate (a repeated vertex); the one after names a missing vertex.
    let positions = [
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [0.0, 2.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [5.0, 5.0, 5.0],
    ];
    let indices = [0, 1, 2, 0, 3, 4, 1, 1, 2, 0, 1, 99];
    let normals = smooth_normals(&positions, &indices);
    let expected = (Vec3::Z * 2.0 + Vec3::NEG_Y * 0.5).normalize();
    assert_close(normals[0], expected.to_array(), 1e-6, "area-weighted");
    assert_eq!(normals[1], [0.0, 0.0, 1.0]);
    assert_eq!(normals[3], [0.0, -1.0, 0.0]);
    assert_eq!(normals[5], [0.0, 0.0, 1.0], "unused vertex");
    // Vertices split by position (not index) are not merged: the cube stays sharp.
    let mesh = cube();
    for (n, s) in mesh
        .normals
        .iter()
        .zip(smooth_normals(&mesh.positions, &mesh.indices))
    {
        assert_close(*n, s, 1e-6, "cube");
    }
    assert!(smooth_normals(&[], &[0, 1, 2]).is_empty());
}

#[test]
fn normalized_centres_and_scales_to_the_largest_edge() {
    for (mesh, size) in [
        (bunny().unwrap(), 2.0),
        (torus(3.0, 1.0, 16, 8), 0.5),
        (load_sample("Duck.gltf"), 10.0),
    ] {
        let name = mesh.name.clone();
        let normals = mesh.normals.clone();
        let (before_min, before_max) = mesh.bounds();
        let before = v(before_max) - v(before_min);
        let mesh = mesh.normalized(size);
        let (min, max) = mesh.bounds();
        let edges = v(max) - v(min);
        assert!(
            (edges.max_element() - size).abs() < 1e-5 * size,
            "{name}: {edges}"
        );
        assert!(
            (v(min) + v(max)).abs().max_element() < 1e-5 * size,
            "{name}: centre"
        );
        // Uniform: proportions kept, normals untouched.
        assert_close(
            (edges / edges.max_element()).to_array(),
            (before / before.max_element()).to_array(),
            1e-5,
            &name,
        );
        assert_eq!(mesh.normals, normals);
    }
    // Degenerate sizes only centre.
    let moved = Mesh {
        positions: vec![[1.0, 1.0, 1.0]],
        normals: vec![[0.0, 0.0, 1.0]],
        ..Mesh::default()
    };
    assert_eq!(moved.normalized(2.0).positions, [[0.0; 3]]);
    assert_eq!(square(1).normalized(f32::NAN).bounds(), square(1).bounds());
}

#[test]
fn validate_catches_broken_meshes() {
    assert!(
        Mesh::default()
            .validate()
            .unwrap_err()
            .0
            .contains("no triangles")
    );
    let good = square(1);
    good.validate().unwrap();
    let mut bad = good.clone();
    bad.indices[4] = 4;
    assert!(bad.validate().unwrap_err().0.contains("out of range"));
    let mut bad = good.clone();
    bad.positions[2][1] = f32::NAN;
    assert!(bad.validate().unwrap_err().0.contains("non-finite"));
    let mut bad = good.clone();
    bad.normals.pop();
    assert!(bad.validate().is_err());
    let mut bad = good.clone();
    bad.indices.pop();
    assert!(bad.validate().is_err());
    let huge = Mesh {
        indices: vec![0; 3 * (MAX_TRIANGLES + 1)],
        ..good
    };
    assert!(huge.validate().unwrap_err().0.contains("limit"));
}

#[test]
fn bounds_of_an_empty_mesh_are_zero() {
    assert_eq!(Mesh::default().bounds(), ([0.0; 3], [0.0; 3]));
    assert_eq!(Mesh::default().triangle_count(), 0);
}

#[test]
fn transforms_compose_down_the_hierarchy() {
    // Parent translates by (10,0,0) and turns 90 degrees about y; the child scales by 2.
    let mut gltf = triangle_gltf(None, true, json!({ "scale": [2.0, 2.0, 2.0] }));
    let turn = Quat::from_rotation_y(std::f32::consts::FRAC_PI_2);
    gltf["nodes"] = json!([
        { "children": [1], "translation": [10.0, 0.0, 0.0], "rotation": turn.to_array() },
        { "mesh": 0, "scale": [2.0, 2.0, 2.0] }
    ]);
    let mesh = load_json(&gltf).unwrap();
    let world = Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0))
        * Mat4::from_quat(turn)
        * Mat4::from_scale(Vec3::splat(2.0));
    for (got, p) in mesh
        .positions
        .iter()
        .zip([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    {
        assert_close(
            *got,
            world.transform_point3(v(p)).to_array(),
            1e-5,
            "position",
        );
    }
    for n in &mesh.normals {
        assert_close(*n, (turn * Vec3::Z).to_array(), 1e-6, "normal");
    }
}

#[test]
fn texture_coordinates_are_read_where_every_part_has_them() {
    let duck = load_sample("Duck.gltf");
    assert_eq!(duck.uvs.len(), duck.positions.len());
    assert!(duck.uvs.iter().flatten().all(|x| x.is_finite()));
    let scale = duck.normalized(256.0).texture_scale().unwrap();
    eprintln!("Duck: {scale:.1} object units per texture unit on average");
    assert!(scale > 10.0 && scale < 1e5, "{scale}");
    // TextureCoordinateTest's back plane has none: the scene's mesh has none (no zeros made up).
    let test = load_sample("TextureCoordinateTest.gltf");
    assert!(test.uvs.is_empty());
    assert_eq!(test.texture_scale(), None);
    // A TEXCOORD_0 of another count than POSITION's is refused, naming it.
    let mut builder = Builder::default();
    let positions = builder.positions(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let bytes: Vec<u8> = [[0.0f32, 0.0], [1.0, 0.0]]
        .iter()
        .flatten()
        .flat_map(|c| c.to_le_bytes())
        .collect();
    let view = builder.view(&bytes, None);
    let uvs = builder.accessor(json!({
        "bufferView": view, "componentType": 5126, "count": 2, "type": "VEC2"
    }));
    let gltf = builder.build(
        json!([{ "primitives": [{ "attributes": { "POSITION": positions, "TEXCOORD_0": uvs } }] }]),
        json!([{ "mesh": 0 }]),
    );
    let error = load_json(&gltf).unwrap_err();
    assert!(error.contains("texture coordinates"), "{error}");
    // Non-finite ones are refused by validation; a mesh of one triangle's uvs has its scale.
    let mut mesh = square(1);
    mesh.uvs = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [f32::NAN, 0.0]];
    assert!(
        mesh.validate()
            .unwrap_err()
            .0
            .contains("texture coordinates")
    );
    mesh.uvs[3] = [1.0, 1.0];
    mesh.validate().unwrap();
    // The square [-1, 1]² over the unit texture square: 2 units per texture unit.
    assert!((mesh.texture_scale().unwrap() - 2.0).abs() < 1e-6);
}
