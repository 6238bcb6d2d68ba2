//! The files the CLI reads and writes: parameter files that must be small regular files, JSON
//! lines that stay JSON, outputs checked before the work, and flags that are never ignored.

use super::*;

// ---------------------------------------------------------------------------------------------
// Row 8: files the CLI reads

#[test]
fn params_files_must_be_small_regular_files() {
    assert_refused(
        &[
            "render",
            "--mode",
            "plane",
            "--params",
            "/dev/zero",
            "--out",
            "x.png",
        ],
        "not a regular file (it is a device)",
    );
    let dir = temp_dir("params");
    let big = dir.join("big.json");
    std::fs::write(&big, vec![b' '; 2 << 20]).unwrap();
    let socket = dir.join("socket.json");
    let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    let not_utf8 = dir.join("latin1.json");
    std::fs::write(&not_utf8, b"{\"kernel\": \"caf\xe9\"}").unwrap();
    for (path, why) in [
        (big, "more than the limit of 1048576 bytes"),
        (socket, "it is a socket"),
        (dir.clone(), "it is a folder"),
        (not_utf8, "not UTF-8"),
        (dir.join("missing.json"), "No such file"),
    ] {
        let png = dir.join("x.png");
        assert_refused(
            &[
                "render",
                "--mode",
                "plane",
                "--params",
                path.to_str().unwrap(),
                "--out",
                png.to_str().unwrap(),
            ],
            why,
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Output: JSON lines, outputs checked first, flags

#[test]
fn a_forged_file_name_stays_a_string_of_the_json_line() {
    let dir = temp_dir("forged");
    let name = "a\",\"triangles\":999999,\"x\":\"y.gltf";
    let path = write_gltf(&dir, name, &gltf_of(&triangle(1.0), 4, json!({})));
    let args = render_surface(&path, &[]);
    let line = json_line(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(line["triangles"], 1, "{line}");
    assert_eq!(line["mesh"].as_str(), path.to_str(), "{line}");
    assert!(line.get("x").is_none(), "{line}");
}

#[test]
fn outputs_are_checked_before_the_work() {
    let dir = temp_dir("outputs");
    let jpg = dir.join("x.jpg");
    let j = jpg.to_str().unwrap();
    assert_refused(
        &["render", "--mode", "plane", "--size", "2048", "--out", j],
        "PNG",
    );
    assert!(!jpg.exists(), "a refused render left {j}");
    let d = dir.to_str().unwrap();
    assert_refused(
        &["render", "--mode", "plane", "--size", "2048", "--out", d],
        "PNG",
    );
    let missing = dir.join("no/such/folder/x.png");
    let m = missing.to_str().unwrap();
    assert_refused(
        &["render", "--mode", "plane", "--size", "2048", "--out", m],
        "cannot be written",
    );
    assert_refused(
        &["render", "--mode", "plane", "--size", "2048", "--raw", d],
        "folder",
    );
    assert_refused(
        &["sample", "--radius", "0.05", "--out", m],
        "cannot be written",
    );
    assert!(!missing.exists());
    // A good output is still written.
    let png = dir.join("ok.png");
    json_line(&[
        "render",
        "--mode",
        "plane",
        "--size",
        "32",
        "--backend",
        "cpu",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(png.exists());
}

#[test]
fn unknown_flags_exit_2_naming_them() {
    for bench in ["polygonize", "surface", "filtering", "evolution"] {
        assert_refused(&["bench", bench, "--bogus", "flag"], "--bogus");
    }
    assert_refused(&["bench", "--bogus", "flag"], "--bogus");
    assert_refused(&["render", "--bogus"], "--bogus");
}
