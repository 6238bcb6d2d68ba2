//! Malformed glTF and GLB input of every kind: errors with messages, never panics.

use super::*;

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
