//! The Khronos sample models load with the counts, transforms and attributes their files hold.

use super::*;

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
