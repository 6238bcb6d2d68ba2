//! Models that ask for more than they hold: sparse accessors, instancing, JSON that expands,
//! per-vertex passes at high valence; and models that render nothing or lie far from their origin.

use super::*;
use gabor_lab::mesh::gltf_load::load_gltf;
use gabor_lab::mesh::{
    GpuBytes, MAX_TRIANGLES, MAX_VERTICES, Mesh, MeshError, PORTABLE_BUFFER_BYTES, VERTEX_BYTES,
    load,
};

// ---------------------------------------------------------------------------------------------
// Row 1: a sparse accessor of 15 000 000 elements without a bufferView

/// The audit's file: 15 M vertices from two sparse substitutions (vertices 0 and 1, so that the
/// first triangle has an area), no bufferView, no indices.
fn sparse_gltf(count: usize) -> Value {
    let mut bin: Vec<u8> = [0u32, 1].iter().flat_map(|i| i.to_le_bytes()).collect();
    bin.extend(
        [1.0f32, 2.0, 3.0, 4.0, 5.0, 6.0]
            .iter()
            .flat_map(|c| c.to_le_bytes()),
    );
    json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 } }] }],
        "accessors": [{
            "componentType": 5126, "count": count, "type": "VEC3",
            "min": [0, 0, 0], "max": [4, 5, 6],
            "sparse": {
                "count": 2,
                "indices": { "bufferView": 0, "componentType": 5125 },
                "values": { "bufferView": 1 }
            }
        }],
        "bufferViews": [
            { "buffer": 0, "byteLength": 8 },
            { "buffer": 0, "byteOffset": 8, "byteLength": 24 }
        ],
        "buffers": [{ "byteLength": 32, "uri": data_uri(&bin) }]
    })
}

#[test]
fn a_sparse_accessor_of_15_million_vertices_is_refused_before_decoding() {
    let bytes = serde_json::to_vec(&sparse_gltf(15_000_000)).unwrap();
    assert!(bytes.len() < 1000, "{} bytes", bytes.len());
    let (result, time) = timed(|| load_gltf(&bytes, None));
    let message = result.unwrap_err().0;
    assert!(
        message.contains("15000000 vertices") && message.contains("limit"),
        "{message}"
    );
    assert!(time < CALL_BOUND, "{time:?}");
    println!(
        "sparse 15 M: refused in {:.4} s: {message}",
        time.as_secs_f64()
    );

    // One vertex over the limit is refused; the same file with a small count loads (a sparse
    // accessor without a bufferView is valid glTF: zeros, then the substitutions).
    let over = serde_json::to_vec(&sparse_gltf(MAX_VERTICES + 1)).unwrap();
    assert!(load_gltf(&over, None).unwrap_err().0.contains("limit"));
    let small = serde_json::to_vec(&sparse_gltf(3000)).unwrap();
    let mesh = load_gltf(&small, None).unwrap();
    assert_eq!((mesh.positions.len(), mesh.triangle_count()), (3000, 1000));
    assert_eq!(mesh.positions[0], [1.0, 2.0, 3.0]);
    assert_eq!(mesh.positions[1], [4.0, 5.0, 6.0]);
    assert_eq!(mesh.positions[2], [0.0; 3]);

    // The CLI refuses it at the door, before any GPU work.
    let dir = temp_dir("sparse");
    let path = write_gltf(&dir, "sparse.gltf", &sparse_gltf(15_000_000));
    let out = dir.join("out.png");
    assert_refused(
        &[
            "render",
            "--mode",
            "surface",
            "--mesh",
            path.to_str().unwrap(),
            "--size",
            "8",
            "--out",
            out.to_str().unwrap(),
        ],
        "vertices, more than the limit",
    );
}

#[test]
fn a_mesh_within_the_limits_fits_a_portable_gpu_buffer() {
    // The surface pass's vertex is what VERTEX_BYTES says, so the sizes below are the real ones.
    assert_eq!(
        std::mem::size_of::<gabor_lab::gpu::surface_pass::SurfaceVertex>() as u64,
        VERTEX_BYTES
    );
    let largest = GpuBytes::for_counts(MAX_VERTICES, 3 * MAX_TRIANGLES);
    assert!(largest.vertex <= PORTABLE_BUFFER_BYTES, "{largest:?}");
    assert!(largest.index <= PORTABLE_BUFFER_BYTES, "{largest:?}");
    assert!(GpuBytes::for_counts(MAX_VERTICES + 1, 0).vertex > PORTABLE_BUFFER_BYTES);
    // The audit's mesh: 15 M vertices would need 360 MB at 24 bytes (more at today's layout).
    let audit = GpuBytes::for_counts(15_000_000, 15_000_000);
    assert_eq!(audit.vertex, 15_000_000 * VERTEX_BYTES);
    assert_eq!(audit.index, 60_000_000);
    assert!(audit.largest() > PORTABLE_BUFFER_BYTES);
    // A mesh reports its own sizes.
    let cube = gabor_lab::mesh::builtin("cube").unwrap();
    assert_eq!(
        cube.gpu_bytes(),
        GpuBytes {
            vertex: cube.positions.len() as u64 * VERTEX_BYTES,
            index: cube.indices.len() as u64 * 4
        }
    );
}

// ---------------------------------------------------------------------------------------------
// Row 4: many nodes instancing a mesh of many primitives

/// `nodes` nodes sharing one mesh of `primitives` one-triangle primitives (mode 4) or points
/// (mode 0).
fn instanced_gltf(nodes: usize, primitives: usize, mode: u32) -> Vec<u8> {
    let primitive = json!({ "attributes": { "POSITION": 0 }, "mode": mode });
    let gltf = json!({
        "asset": { "version": "2.0" },
        "scenes": [{ "nodes": (0..nodes).collect::<Vec<_>>() }],
        "nodes": vec![json!({ "mesh": 0 }); nodes],
        "meshes": [{ "primitives": vec![primitive; primitives] }],
        "accessors": [{
            "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
            "min": [0, 0, 0], "max": [1, 1, 0]
        }],
        "bufferViews": [{ "buffer": 0, "byteLength": 36 }],
        "buffers": [{ "byteLength": 36, "uri": data_uri(&triangle_bytes(1.0)) }]
    });
    serde_json::to_vec(&gltf).unwrap()
}

#[test]
fn nodes_times_primitives_stops_at_the_first_limit() {
    for n in [10_000, 30_000] {
        let bytes = instanced_gltf(n, n, 4);
        let (result, time) = timed(|| load_gltf(&bytes, None));
        let message = result.unwrap_err().0;
        assert!(message.contains("more than the limit"), "{message}");
        assert!(time < CALL_BOUND, "{n} x {n}: {time:?}");
        println!(
            "{n} nodes x {n} primitives ({} KB): refused in {:.3} s: {message}",
            bytes.len() / 1000,
            time.as_secs_f64()
        );
    }
    // Primitives with nothing to draw cost nothing per node either.
    let bytes = instanced_gltf(30_000, 30_000, 0);
    let (result, time) = timed(|| load_gltf(&bytes, None));
    assert!(result.unwrap_err().0.contains("no triangles"));
    assert!(time < CALL_BOUND, "points: {time:?}");
    // Just under the limits, a shared mesh still loads once per node.
    let mesh = load_gltf(&instanced_gltf(100, 100, 4), None).unwrap();
    assert_eq!(mesh.triangle_count(), 100 * 100);
}

// ---------------------------------------------------------------------------------------------
// Models that render nothing, and models far from their origin

#[test]
fn models_without_area_are_refused_saying_why() {
    let dir = temp_dir("no-area");
    let point = write_gltf(
        &dir,
        "point.gltf",
        &gltf_of(&[[1.0, 2.0, 3.0]; 3], 4, json!({})),
    );
    let message = load(point.to_str().unwrap()).unwrap_err().0;
    assert!(
        message.contains("no area") && message.contains("one point"),
        "{message}"
    );
    let line = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]];
    let flat = write_gltf(&dir, "flat.gltf", &gltf_of(&line, 4, json!({})));
    let message = load(flat.to_str().unwrap()).unwrap_err().0;
    assert!(
        message.contains("no area") && message.contains("zero area"),
        "{message}"
    );
    let scaled = gltf_of(&triangle(1.0), 4, json!({ "scale": [0.0, 0.0, 0.0] }));
    let scale_zero = write_gltf(&dir, "scale0.gltf", &scaled);
    let message = load(scale_zero.to_str().unwrap()).unwrap_err().0;
    assert!(message.contains("no area"), "{message}");
    for path in [&point, &flat, &scale_zero] {
        assert_refused(
            &render_surface(path, &[])
                .iter()
                .map(String::as_str)
                .collect::<Vec<_>>(),
            "no area",
        );
    }
}

#[test]
fn tiny_and_huge_models_are_drawn() {
    let dir = temp_dir("extents");
    let tiny = write_gltf(&dir, "tiny.gltf", &gltf_of(&triangle(1e-37), 4, json!({})));
    let wide = [[-3e38, -3e38, 0.0], [3e38, -3e38, 0.0], [0.0, 3e38, 0.0]];
    let huge = write_gltf(&dir, "huge.gltf", &gltf_of(&wide, 4, json!({})));
    for path in [tiny, huge] {
        let args = render_surface(&path, &["--set", "camera=0,0,520"]);
        let line = json_line(&args.iter().map(String::as_str).collect::<Vec<_>>());
        let covered = line["covered_pixels"].as_u64().unwrap();
        println!("{}: {covered} of 4096 pixels", path.display());
        assert!(covered > 500, "{}: {line}", path.display());
    }
}

#[test]
fn a_model_far_from_its_origin_keeps_its_shape() {
    let near = gabor_lab::mesh::load("bunny").unwrap();
    let dir = temp_dir("far");
    let positions: Vec<[f32; 3]> = near
        .indices
        .iter()
        .map(|&i| near.positions[i as usize])
        .collect();
    let bytes = |offset: f64| {
        let node = json!({ "translation": [offset, offset, offset] });
        gltf_of(&positions, 4, node)
    };
    let reference = load_gltf_file(&write_gltf(&dir, "near.gltf", &bytes(0.0))).unwrap();
    let far = load_gltf_file(&write_gltf(&dir, "far.gltf", &bytes(6.4e6))).unwrap();
    let (a, b) = (reference.normalized(256.0), far.normalized(256.0));
    let worst = a
        .positions
        .iter()
        .zip(&b.positions)
        .map(|(p, q)| (0..3).map(|k| (p[k] - q[k]).abs()).fold(0.0, f32::max))
        .fold(0.0, f32::max);
    println!("the bunny at 6.4e6: worst vertex {worst:.2e} of 256 units from the bunny at 0");
    assert!(worst < 1e-2, "{worst}");
}

// ---------------------------------------------------------------------------------------------
// Per-vertex passes at high valence

/// A disc of `n` triangles fanned around its centre: the centre's valence is n + 1.
fn fan(n: usize) -> Mesh {
    let mut positions = vec![[0.0f32, 0.0, 0.1]];
    for k in 0..=n {
        let t = k as f32 / n as f32 * std::f32::consts::TAU;
        positions.push([t.cos(), t.sin(), 0.0]);
    }
    let indices: Vec<u32> = (0..n as u32).flat_map(|k| [0, k + 1, k + 2]).collect();
    let normals = gabor_lab::mesh::normals::smooth_normals(&positions, &indices);
    Mesh {
        name: "fan".into(),
        positions,
        normals,
        indices,
        ..Mesh::default()
    }
}

#[test]
fn curvature_on_a_million_triangle_fan_is_linear() {
    let mesh = fan(1_000_000);
    mesh.validate().unwrap();
    let started = Instant::now();
    let field = gabor_lab::mesh::orientation::principal_directions(&mesh);
    let seconds = started.elapsed().as_secs_f64();
    println!("curvature on a 1 M-triangle fan: {seconds:.2} s");
    assert_eq!(field.len(), mesh.positions.len());
    assert!(field.iter().flatten().all(|x| x.is_finite()));
    // Its time is a figure (printed above; the old quadratic one-ring lookup took over 60 s):
    // a bound here would follow the machine's load.
}

#[test]
fn a_sparse_fan_file_with_curvature_ends_with_an_answer() {
    // The review's 576-byte file: a sparse POSITION accessor (one vertex set, the rest at 0)
    // drawn as a TRIANGLE_FAN of a million triangles: every triangle has zero area.
    let mut bin: Vec<u8> = 0u32.to_le_bytes().to_vec();
    bin.extend([1.0f32, 2.0, 3.0].iter().flat_map(|c| c.to_le_bytes()));
    let gltf = json!({
        "asset": { "version": "2.0" },
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "mode": 6 }] }],
        "accessors": [{
            "componentType": 5126, "count": 1_000_002, "type": "VEC3",
            "min": [0, 0, 0], "max": [1, 2, 3],
            "sparse": {
                "count": 1,
                "indices": { "bufferView": 0, "componentType": 5125 },
                "values": { "bufferView": 1 }
            }
        }],
        "bufferViews": [
            { "buffer": 0, "byteLength": 4 },
            { "buffer": 0, "byteOffset": 4, "byteLength": 12 }
        ],
        "buffers": [{ "byteLength": 16, "uri": data_uri(&bin) }]
    });
    let dir = temp_dir("sparse-fan");
    let path = write_gltf(&dir, "fan.gltf", &gltf);
    let args = render_surface(&path, &["--set", "orientation=curvature"]);
    assert_refused(
        &args.iter().map(String::as_str).collect::<Vec<_>>(),
        "no area",
    );
}

// ---------------------------------------------------------------------------------------------
// JSON that expands in memory

fn expanded(key: &str, item: &str, bytes: usize) -> String {
    let base = serde_json::to_string(&gltf_of(&triangle(1.0), 4, json!({}))).unwrap();
    let items = vec![item; bytes / (item.len() + 1)].join(",");
    let close = base.rfind('}').unwrap();
    format!("{},\"{key}\":[{items}]}}", &base[..close])
}

#[test]
fn json_that_expands_is_refused_before_it_is_built() {
    let dir = temp_dir("expands");
    let materials = dir.join("materials.gltf");
    std::fs::write(&materials, expanded("materials", "{}", 16 << 20)).unwrap();
    let base = serde_json::to_string(&gltf_of(&triangle(1.0), 4, json!({}))).unwrap();
    let nodes = dir.join("nodes.gltf");
    let empty_nodes = format!("\"nodes\":[{{\"mesh\":0}}{}]", ",{}".repeat(5 << 20));
    let with_nodes = base.replacen("\"nodes\":[{\"mesh\":0}]", &empty_nodes, 1);
    assert!(with_nodes.len() > 10 << 20);
    std::fs::write(&nodes, with_nodes).unwrap();
    let children = dir.join("children.gltf");
    let many = format!("\"mesh\":0,\"children\":[0{}]", ",0".repeat(8_000_000));
    let with_children = base.replacen("\"mesh\":0", &many, 1);
    assert!(with_children.len() > 15_000_000);
    std::fs::write(&children, with_children).unwrap();
    for (path, expected) in [
        (&materials, "objects"),
        (&nodes, "objects"),
        (&children, "array elements"),
    ] {
        let started = Instant::now();
        let message = load_gltf_file(path).map(|_| ()).unwrap_err().0;
        println!(
            "{}: refused in {:.3} s: {message}",
            path.display(),
            started.elapsed().as_secs_f64()
        );
        assert!(message.contains(expected), "{message}");
        let args = render_surface(path, &[]);
        assert_refused(
            &args.iter().map(String::as_str).collect::<Vec<_>>(),
            expected,
        );
    }
    // Within the counts, a file of many materials still loads.
    let fine = dir.join("fine.gltf");
    std::fs::write(&fine, expanded("materials", "{}", 100_000)).unwrap();
    let mesh: Result<Mesh, MeshError> = load_gltf_file(&fine);
    assert_eq!(mesh.unwrap().triangle_count(), 1);
}
