//! glTFs built here for the features the samples lack: quantization, strips, fans, points and
//! lines, mirroring, scenes, GLB packing, external buffers.

use super::*;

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
