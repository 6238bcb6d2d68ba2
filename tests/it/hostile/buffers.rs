//! A glTF's buffer files: uris that leave the model's folder, and special or wrong-sized files.

use super::*;
use gabor_lab::mesh::load;

// ---------------------------------------------------------------------------------------------
// Rows 2 and 3: buffer uris outside the .gltf's folder, and special files

/// A model folder `dir/model/` beside a valid buffer `dir/x.bin` that the old code would read.
fn folders(test: &str) -> (PathBuf, PathBuf) {
    let dir = temp_dir(test);
    let model = dir.join("model");
    std::fs::create_dir_all(model.join("sub")).unwrap();
    std::fs::write(dir.join("x.bin"), triangle_bytes(5.0)).unwrap();
    (dir, model)
}

#[test]
fn buffer_uris_leaving_the_folder_are_refused() {
    let (dir, model) = folders("uris");
    let outside = dir.join("x.bin");
    let absolute = outside.to_str().unwrap().to_string();
    let cases: &[(&str, &str)] = &[
        (&absolute, "absolute path"),
        ("/etc/shadow", "absolute path"),
        ("../x.bin", "'..'"),
        ("sub/../../x.bin", "'..'"),
        ("%2e%2e/x.bin", "'..'"),
        ("%2E%2E%2Fx.bin", "'..'"),
        ("..%5Cx.bin", "backslash"),
        ("..\\x.bin", "backslash"),
        ("C:/x.bin", "':'"),
        ("c:x.bin", "':'"),
        ("x.bin%00.png", "NUL"),
        ("", "empty"),
    ];
    for (i, (uri, why)) in cases.iter().enumerate() {
        let path = write_gltf(&model, &format!("case{i}.gltf"), &triangle_with_uri(uri));
        let message = refused_file(&path);
        assert!(
            message.contains(why) && message.contains("only files in the .gltf's own folder"),
            "{uri:?}: {message}"
        );
    }
    // A symbolic link inside the folder that points out of it.
    std::os::unix::fs::symlink(&outside, model.join("out.bin")).unwrap();
    let path = write_gltf(&model, "link.gltf", &triangle_with_uri("out.bin"));
    let message = refused_file(&path);
    assert!(message.contains("outside the .gltf's folder"), "{message}");

    // The CLI gives the same messages with exit status 2.
    for (i, why) in [(1, "absolute path"), (2, "'..'"), (4, "'..'")] {
        let path = model.join(format!("case{i}.gltf"));
        let png = dir.join("out.png");
        let args = [
            "render",
            "--mode",
            "surface",
            "--mesh",
            path.to_str().unwrap(),
            "--size",
            "8",
            "--out",
            png.to_str().unwrap(),
        ];
        assert_refused(&args, why);
    }
}

#[test]
fn buffer_files_inside_the_folder_still_load() {
    let (_dir, model) = folders("inside");
    std::fs::write(model.join("my file.bin"), triangle_bytes(1.0)).unwrap();
    std::fs::write(model.join("sub").join("y.bin"), triangle_bytes(2.0)).unwrap();
    std::os::unix::fs::symlink(model.join("sub").join("y.bin"), model.join("link.bin")).unwrap();
    for (uri, scale) in [
        ("my%20file.bin", 1.0),
        ("sub/y.bin", 2.0),
        ("./sub/y.bin", 2.0),
        ("link.bin", 2.0),
    ] {
        let path = write_gltf(&model, "ok.gltf", &triangle_with_uri(uri));
        let mesh = load_gltf_file(&path).unwrap_or_else(|e| panic!("{uri}: {e}"));
        assert_eq!(mesh.positions[1], [scale, 0.0, 0.0], "{uri}");
    }
}

#[test]
fn special_and_wrong_sized_buffer_files_are_refused() {
    let (_dir, model) = folders("special");
    std::os::unix::fs::symlink("/dev/zero", model.join("zero.bin")).unwrap();
    let _socket = std::os::unix::net::UnixListener::bind(model.join("socket.bin")).unwrap();
    let mut long = triangle_bytes(1.0);
    long.extend([0u8; 4]);
    std::fs::write(model.join("long.bin"), long).unwrap();
    std::fs::write(model.join("short.bin"), &triangle_bytes(1.0)[..30]).unwrap();
    let cases = [
        ("/dev/zero", "absolute path"),
        ("zero.bin", "outside the .gltf's folder"),
        ("socket.bin", "not a regular file (it is a socket)"),
        ("sub", "not a regular file (it is a folder)"),
        (
            "long.bin",
            "40 bytes, more than the buffer's byteLength of 36",
        ),
        ("short.bin", "truncated"),
    ];
    for (uri, why) in cases {
        let path = write_gltf(&model, "special.gltf", &triangle_with_uri(uri));
        let message = refused_file(&path);
        assert!(message.contains(why), "{uri}: {message}");
    }
    // External buffers together over the file limit are refused before any is read.
    let mut gltf = triangle_with_uri("long.bin");
    gltf["buffers"][0]["byteLength"] = json!(1u64 << 40);
    let message = refused_file(&write_gltf(&model, "huge.gltf", &gltf));
    assert!(message.contains("more than the limit"), "{message}");

    // The model file itself: a device, and through the CLI, with its address space limited.
    let message = load("/dev/zero").unwrap_err().0;
    assert!(
        message.contains("not a regular file (it is a device)"),
        "{message}"
    );
    let path = write_gltf(&model, "zero.gltf", &triangle_with_uri("/dev/zero"));
    let png = model.join("out.png");
    for mesh in [path.to_str().unwrap(), "/dev/zero"] {
        let args = [
            "render",
            "--mode",
            "surface",
            "--mesh",
            mesh,
            "--size",
            "8",
            "--out",
            png.to_str().unwrap(),
        ];
        assert_refused(&args, "--mesh");
    }
}
