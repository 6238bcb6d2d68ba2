//! The built-in shapes, smooth normals, bounds, normalization, validation, transforms and texture
//! coordinates.

use super::*;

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
