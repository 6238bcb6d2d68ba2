//! Hostile input, one test per finding of the input audit: each is refused with a message, fast,
//! before the work or the memory it asks for. The CLI rows run the built binary under a 1.5 GB
//! address-space limit (`ulimit -v`), so a command that still allocated what the input asks for
//! would die instead of exiting with status 2.
//!
//! | input | before | now |
//! | --- | --- | --- |
//! | a 0.6 KB glTF with a sparse POSITION accessor of count 15 000 000 and no bufferView | 5 M triangles, 1.26 GB, then a GPU panic | refused by the vertex limit |
//! | buffer uris `/etc/shadow`, `../../x.bin`, `%2e%2e/x.bin` | read | refused, saying why |
//! | buffer uri `/dev/zero` | read without end | refused |
//! | 10 000 nodes × 10 000 primitives; 30 000 × 30 000 | 4.5-39 s | refused after a few hundred nodes |
//! | `sample --radius 1 --box 8000,8000,0.000001` | a 3.7 GB grid for 1 point | refused |
//! | `sample --radius 1 --box 2000,2000,0.3 --strategy annulus` | 1 988 636 points past a "bound" of 1.03 M | the bound is a true one |
//! | `sample --radius 0.002 --max-samples 999999999999` | runs for minutes | refused |
//! | `render --params /dev/zero` | reads until out of memory | refused |

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;
use gabor_lab::mesh::gltf_load::{load_gltf, load_gltf_file};
use gabor_lab::mesh::{
    GpuBytes, MAX_TRIANGLES, MAX_VERTICES, PORTABLE_BUFFER_BYTES, VERTEX_BYTES, load,
};
use gabor_lab::noise::Params;
use gabor_lab::noise::surface::{Falloff, sampler_params};
use gabor_lab::sampling::poisson::{
    DEFAULT_MAX_SAMPLES, MAX_SAMPLES_CEILING, PoissonParams, Strategy, sample,
};
use serde_json::{Value, json};

/// A library call on hostile input must answer within this: a hang detector (they take
/// milliseconds; the old code took seconds to minutes), far from what a loaded machine measures.
const CALL_BOUND: Duration = Duration::from_secs(5);

/// A CLI run must exit within this (process start included; they take a few hundred ms).
const CLI_BOUND: Duration = Duration::from_secs(20);

/// A fresh folder for one test under cargo's temp dir inside target/.
fn temp_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hostile-input-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `f`, returning its result and how long it took.
fn timed<T>(f: impl FnOnce() -> T) -> (T, Duration) {
    let started = Instant::now();
    let result = f();
    (result, started.elapsed())
}

/// Runs the CLI with `args` under a 1.5 GB address-space limit; returns its output and time.
fn cli(args: &[&str]) -> (Output, Duration) {
    let (output, time) = timed(|| {
        Command::new("sh")
            .arg("-c")
            .arg("ulimit -v 1500000 && exec \"$0\" \"$@\"")
            .arg(env!("CARGO_BIN_EXE_gabor-lab"))
            .args(args)
            .output()
            .unwrap()
    });
    (output, time)
}

/// Asserts that a CLI run exited with status 2, within [`CLI_BOUND`], with `expected` in its
/// message.
fn assert_refused(args: &[&str], expected: &str) {
    let (out, time) = cli(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(stderr.contains(expected), "{args:?}: {stderr}");
    assert!(time < CLI_BOUND, "{args:?} took {time:?}");
    println!("{args:?}: exit 2 in {:.3} s", time.as_secs_f64());
}

/// One triangle's positions as little-endian f32 (36 bytes).
fn triangle_bytes(scale: f32) -> Vec<u8> {
    [0.0, 0.0, 0.0, scale, 0.0, 0.0, 0.0, scale, 0.0]
        .iter()
        .flat_map(|c: &f32| c.to_le_bytes())
        .collect()
}

/// A glTF with one triangle whose 36-byte buffer has the given `uri`.
fn triangle_with_uri(uri: &str) -> Value {
    json!({
        "asset": { "version": "2.0" },
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 } }] }],
        "accessors": [{
            "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
            "min": [0, 0, 0], "max": [1, 1, 0]
        }],
        "bufferViews": [{ "buffer": 0, "byteLength": 36 }],
        "buffers": [{ "byteLength": 36, "uri": uri }]
    })
}

fn data_uri(bytes: &[u8]) -> String {
    format!(
        "data:application/octet-stream;base64,{}",
        BASE64.encode(bytes)
    )
}

/// Writes `gltf` to `dir/name` and returns its path.
fn write_gltf(dir: &Path, name: &str, gltf: &Value) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_vec(gltf).unwrap()).unwrap();
    path
}

/// Loads `path` with the library, within [`CALL_BOUND`]; returns the error message.
fn refused_file(path: &Path) -> String {
    let (result, time) = timed(|| load_gltf_file(path));
    assert!(time < CALL_BOUND, "{}: {time:?}", path.display());
    match result {
        Ok(mesh) => panic!(
            "{} loaded {} triangles; it should have been refused",
            path.display(),
            mesh.triangle_count()
        ),
        Err(e) => e.0,
    }
}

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
// Rows 5-7: the sampler's grid, its bound and its budget

#[test]
fn a_box_thinner_than_r_gets_no_grid_out_of_proportion() {
    assert_refused(
        &["sample", "--radius", "1", "--box", "8000,8000,0.000001"],
        "above the budget of 4000000",
    );
    // Where the count fits the budget but the grid does not: a slab at its budget needs about
    // 11 cells per sample, more than the 8 allowed.
    let slab = |max_samples| PoissonParams {
        max: [1000.0, 1000.0, 1e-6],
        max_samples,
        ..PoissonParams::<3>::new(1.0)
    };
    let bound = slab(0).expected_count_bound();
    assert!((1.4e6..1.5e6).contains(&bound), "{bound}");
    let message = slab(1_500_000).validate().unwrap_err().0;
    assert!(
        message.contains("background grid of") && message.contains("(12000000 cells)"),
        "{message}"
    );
    slab(2_000_000).validate().unwrap();
    // A box so far from the origin that f32 rounding swamps r.
    let far = PoissonParams {
        min: [1e7; 3],
        max: [1e7 + 1.0; 3],
        ..PoissonParams::<3>::new(0.1)
    };
    assert!(
        far.validate()
            .unwrap_err()
            .0
            .contains("too far from the origin")
    );
}

#[test]
fn the_count_bound_holds_for_thin_and_thick_boxes() {
    // The audit's slab, scaled down 10x in x and y: the old "bound" (0.45 of the box) was 10 313.
    let mut worst: f64 = 0.0;
    let boxes = [
        [200.0, 200.0, 0.3],
        [200.0, 200.0, 0.01],
        [3000.0, 0.5, 0.5],
        [20.0, 20.0, 1.5],
        [6.0, 6.0, 6.0],
        [1.0, 1.0, 1.0],
        [0.1, 0.1, 0.1],
    ];
    for size in boxes {
        for strategy in Strategy::ALL {
            let params = PoissonParams {
                max: size,
                strategy,
                candidates: 100,
                ..PoissonParams::<3>::new(1.0)
            };
            let bound = params.expected_count_bound();
            let count = sample(params).unwrap().len();
            assert!(
                count as f64 <= bound,
                "{size:?} {strategy:?}: {count} > {bound}"
            );
            worst = worst.max(count as f64 / bound);
        }
    }
    // 2D: the same argument with the densest circle packing.
    for size in [[300.0, 0.2], [40.0, 40.0]] {
        let params = PoissonParams {
            max: size,
            strategy: Strategy::Annulus,
            candidates: 100,
            ..PoissonParams::<2>::new(1.0)
        };
        let bound = params.expected_count_bound();
        let count = sample(params).unwrap().len();
        assert!(count as f64 <= bound, "{size:?}: {count} > {bound}");
        worst = worst.max(count as f64 / bound);
    }
    println!("largest count / bound: {worst:.3}");
    // The audit's case itself (1 988 636 samples) is now refused by the default budget.
    assert_refused(
        &[
            "sample",
            "--radius",
            "1",
            "--box",
            "2000,2000,0.3",
            "--strategy",
            "annulus",
        ],
        "up to 7361266 samples, above the budget of 4000000",
    );
}

#[test]
fn the_budget_has_a_ceiling() {
    assert_refused(
        &[
            "sample",
            "--radius",
            "0.002",
            "--max-samples",
            "999999999999",
        ],
        "allowed a whole number from 1 to 50000000",
    );
    assert_refused(
        &["sample", "--radius", "0.1", "--max-samples", "0"],
        "allowed a whole number from 1",
    );
    // Every door refuses it, not only the CLI: the page's worker reads the budget from JSON.
    let params = PoissonParams {
        max_samples: MAX_SAMPLES_CEILING + 1,
        ..PoissonParams::<3>::new(0.5)
    };
    assert!(params.validate().unwrap_err().0.contains("most allowed"));
    let json = params.to_json();
    let back = PoissonParams::<3>::from_json(&json).unwrap();
    assert!(back.validate().is_err());
    // Past the ceiling, the message does not send the user to raise the budget.
    let message = PoissonParams::<3>::new(0.002).validate().unwrap_err().0;
    assert!(message.contains("smaller box"), "{message}");
}

#[test]
fn the_apps_usual_settings_stay_within_the_default_budget() {
    // The samples view: Figure 6 (r = 1 in a 6³ box) and the finest the audit measured (r = 0.07:
    // 438 269 samples, a bound of 922 k).
    for radius in [1.0, 0.25, 0.07] {
        let params = PoissonParams {
            max: [6.0; 3],
            ..PoissonParams::<3>::new(radius)
        };
        params.validate().unwrap();
        println!(
            "samples view r = {radius}: bound {:.0}",
            params.expected_count_bound()
        );
    }
    // The surface view at the reference parameters and the figures' settings.
    for (a, impulses) in [(0.05, 64.0), (0.01, 64.0), (0.1, 64.0), (0.05, 256.0)] {
        let params = Params {
            a,
            impulses,
            ..Params::default()
        };
        for falloff in [Falloff::Gaussian, Falloff::Linear] {
            let sampler = sampler_params(&params, falloff);
            assert_eq!(sampler.max_samples, DEFAULT_MAX_SAMPLES);
            sampler
                .validate()
                .unwrap_or_else(|e| panic!("a = {a}, {impulses} impulses, {falloff:?}: {e}"));
        }
    }
    // For the record: the largest a the default budget allows (Gaussian falloff).
    for impulses in [16.0, 64.0, 256.0] {
        let allowed = (5..=1000)
            .map(|i| i as f32 * 0.001)
            .take_while(|&a| {
                let params = Params {
                    a,
                    impulses,
                    ..Params::default()
                };
                sampler_params(&params, Falloff::Gaussian)
                    .validate()
                    .is_ok()
            })
            .last();
        println!("surface view, {impulses} impulses: a up to {allowed:?}");
    }
}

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
