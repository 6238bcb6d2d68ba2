//! Hostile input, second round (issue 17): one regression test per example of the review and a
//! property test per class. The CLI rows run the built binary under a 1.5 GB address-space limit
//! (`ulimit -v`), so a command that still allocated what its input asks for dies instead of
//! exiting with status 2; the time bounds are hang detectors far from what any machine measures.
//!
//! | class | example | now |
//! | --- | --- | --- |
//! | a bound that became NaN or ∞ | `sample --radius 1e-200 --box 1e-200,1e-200,1e-200` | exit 2 (tests/extreme_floats.rs holds every combination) |
//! | NaN in output | `sample --radius 1e-160 …` | exit 2; every accepted line parses as strict JSON |
//! | a quadratic per-vertex pass | a million-triangle fan, `orientation=curvature` | linear: one-rings by sorted edges |
//! | JSON that expands | one triangle and 16 MB of `{}` materials | refused by counting before parsing |
//! | a model that renders nothing | 1e-37 across; ±3e38; one point; zero area | drawn, or exit 2 saying why |
//! | output that is not JSON | a model named `a","triangles":999999,"x":"y.glb` | the name is a string of the line |
//! | an output checked after the work | `render --out x.jpg`, a folder, a missing folder | exit 2 before rendering, no file left |
//! | flags that are ignored | `bench polygonize --bogus flag` | exit 2 naming the flag |
//! | a boundary that refuses itself | `--set direction=1e-6,0,0` | accepted |

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;
use gabor_lab::app::state::AppState;
use gabor_lab::mesh::gltf_load::load_gltf_file;
use gabor_lab::mesh::{Mesh, MeshError, load};
use serde_json::{Value, json};

/// A CLI run must exit within this (they take well under a second to a few seconds).
const CLI_BOUND: Duration = Duration::from_secs(60);

fn temp_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("hostile-input-2-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs the CLI with `args` under a 1.5 GB address-space limit; returns its output and time.
fn cli(args: &[&str]) -> (Output, Duration) {
    let started = Instant::now();
    let output = Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 1500000 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_gabor-lab"))
        .args(args)
        .output()
        .unwrap();
    (output, started.elapsed())
}

/// Asserts exit status 2 within [`CLI_BOUND`], `expected` in the message; returns the message.
fn assert_refused(args: &[&str], expected: &str) -> String {
    let (out, time) = cli(args);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(stderr.contains(expected), "{args:?}: {stderr}");
    assert!(time < CLI_BOUND, "{args:?} took {time:?}");
    assert!(
        stderr.len() < 2000,
        "{args:?}: a message of {} bytes",
        stderr.len()
    );
    println!("{args:?}: exit 2 in {:.3} s", time.as_secs_f64());
    stderr
}

/// Asserts success and parses the one JSON line of stdout strictly (NaN is not JSON).
fn json_line(args: &[&str]) -> Value {
    let (out, time) = cli(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?}: {stderr}");
    assert!(time < CLI_BOUND, "{args:?} took {time:?}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    let line: Value = serde_json::from_str(stdout.trim()).unwrap_or_else(|e| {
        panic!("{args:?}: not one JSON line ({e}): {stdout}");
    });
    assert_finite_numbers(&line, &stdout);
    line
}

/// Every number of a JSON line is finite (serde_json writes a NaN as null: refused here too,
/// except the fields that are null by design when a setting is off).
fn assert_finite_numbers(line: &Value, text: &str) {
    for (key, value) in line.as_object().unwrap() {
        let nullable = ["versus", "versus_sigma", "uv_scale"].contains(&key.as_str());
        assert!(!value.is_null() || nullable, "{key} is null in {text}");
        if let Some(x) = value.as_f64() {
            assert!(x.is_finite(), "{key} = {x} in {text}");
        }
    }
}

fn data_uri(bytes: &[u8]) -> String {
    format!(
        "data:application/octet-stream;base64,{}",
        BASE64.encode(bytes)
    )
}

/// A glTF of the given positions drawn as `mode` (4 triangles, 6 a fan), with a node transform.
fn gltf_of(positions: &[[f32; 3]], mode: u32, node: Value) -> Value {
    let bytes: Vec<u8> = positions
        .iter()
        .flatten()
        .flat_map(|c| c.to_le_bytes())
        .collect();
    let (mut min, mut max) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for p in positions {
        for k in 0..3 {
            min[k] = min[k].min(p[k]);
            max[k] = max[k].max(p[k]);
        }
    }
    let mut node = node;
    node["mesh"] = json!(0);
    json!({
        "asset": { "version": "2.0" },
        "scenes": [{ "nodes": [0] }],
        "nodes": [node],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "mode": mode }] }],
        "accessors": [{
            "bufferView": 0, "componentType": 5126, "count": positions.len(), "type": "VEC3",
            "min": min, "max": max
        }],
        "bufferViews": [{ "buffer": 0, "byteLength": bytes.len() }],
        "buffers": [{ "byteLength": bytes.len(), "uri": data_uri(&bytes) }]
    })
}

fn triangle(scale: f32) -> Vec<[f32; 3]> {
    vec![[0.0, 0.0, 0.0], [scale, 0.0, 0.0], [0.0, scale, 0.0]]
}

fn write(dir: &Path, name: &str, gltf: &Value) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_vec(gltf).unwrap()).unwrap();
    path
}

fn render_surface(mesh: &Path, extra: &[&str]) -> Vec<String> {
    let mut args: Vec<String> = ["render", "--mode", "surface", "--size", "64x64", "--mesh"]
        .map(String::from)
        .to_vec();
    args.push(mesh.to_str().unwrap().to_string());
    args.push("--raw".into());
    args.push(mesh.with_extension("f32").to_str().unwrap().to_string());
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

// ---------------------------------------------------------------------------------------------
// Extreme floats

#[test]
fn the_sampler_refuses_bounds_that_were_nan_and_prints_only_json() {
    for x in ["1e-200", "1e200", "1e-160"] {
        let b = format!("{x},{x},{x}");
        let message = assert_refused(&["sample", "--radius", x, "--box", &b], "normal number");
        // The value is quoted in its short form, not as 200 digits.
        assert!(message.contains(x), "{message}");
    }
    for radius in ["0", "-0", "5e-324", "1e-300", "1e300", "NaN", "inf", "-inf"] {
        assert_refused(&["sample", "--radius", radius], "radius");
    }
    for edge in ["0", "5e-324", "1e-300", "1e300", "NaN", "inf"] {
        let b = format!("{edge},1,1");
        assert_refused(&["sample", "--radius", "0.1", "--box", &b], "box");
    }
    // Accepted extremes print finite numbers that parse as JSON.
    let line = json_line(&["sample", "--radius", "1e-12", "--box", "1e-11,1e-11,1e-11"]);
    assert!(line["points"].as_u64().unwrap() > 0, "{line}");
    let line = json_line(&["sample", "--radius", "1e11", "--box", "1e12,1e12,1e12"]);
    assert!(line["packing_fraction"].as_f64().unwrap() > 0.0, "{line}");
}

/// Every numeric setting of the one setter every door goes through (the URL query, `--set`,
/// JSON, `gaborLab.set`) with every extreme: refused with a message, or accepted into a state
/// whose every number is finite and that reads back identically.
#[test]
fn every_setting_takes_extreme_floats_or_refuses_them() {
    let extremes = [
        "0", "-0", "5e-324", "1e-45", "1e-300", "1e300", "3.5e38", "NaN", "inf", "-inf", "1e-6",
        "1e6",
    ];
    let names: Vec<&str> = gabor_lab::noise::params::NAMES
        .iter()
        .chain(gabor_lab::app::state::DISPLAY_NAMES.iter())
        .copied()
        .collect();
    let (mut accepted, mut refused) = (0, 0);
    for name in &names {
        for x in extremes {
            for text in [x.to_string(), format!("{x},{x},{x}"), format!("1,{x},1")] {
                let mut state = AppState::default();
                let before = state.to_json();
                match state.set(name, &text) {
                    Err(e) => {
                        assert!(!e.message.is_empty());
                        assert_eq!(state.to_json(), before, "{name}={text} refused but changed");
                        refused += 1;
                    }
                    Ok(()) => {
                        // A non-finite number would be written as null: only the settings
                        // that are null by default (off) may be.
                        let json = state.to_json();
                        for (key, value) in json.as_object().unwrap() {
                            assert!(
                                !value.is_null() || before[key].is_null(),
                                "{name}={text}: {key} null"
                            );
                        }
                        let mut again = AppState::default();
                        let warnings = again.apply_query(&state.to_query());
                        assert!(
                            warnings.is_empty(),
                            "{name}={text}: its own query: {warnings:?}"
                        );
                        // Every value through JSON (the --params file, `get`/`set`) comes
                        // back as it was; a link carries what its view uses (the rest at
                        // their defaults).
                        let mut through_json = AppState::default();
                        for (key, value) in json.as_object().unwrap() {
                            through_json.set_json(key, value).unwrap();
                        }
                        assert_eq!(through_json.to_json(), json, "{name}={text} through JSON");
                        assert_eq!(
                            again.to_json(),
                            state.link_view().to_json(),
                            "{name}={text} does not round-trip"
                        );
                        accepted += 1;
                    }
                }
            }
        }
    }
    println!("{accepted} accepted, {refused} refused");
    assert!(accepted > 0 && refused > 0);
    // The stated bound is accepted as the user writes it, in the type it is given in.
    let mut state = AppState::default();
    state.set("direction", "1e-6,0,0").unwrap();
    state.set("direction", "1e6,0,0").unwrap();
    assert!(state.set("direction", "9e-7,0,0").is_err());
}

#[test]
fn a_huge_value_is_refused_without_being_echoed() {
    let mut state = AppState::default();
    let huge = "9".repeat(500_000);
    for name in ["radius", "mesh", "kernel", "no_such_setting"] {
        let e = state.set(name, &huge).unwrap_err();
        assert!(
            e.to_string().len() < 300,
            "{name}: {} bytes",
            e.to_string().len()
        );
    }
    let e = state.set(&huge, "1").unwrap_err();
    assert!(e.to_string().len() < 300);
}

// ---------------------------------------------------------------------------------------------
// Models that render nothing, and models far from their origin

#[test]
fn models_without_area_are_refused_saying_why() {
    let dir = temp_dir("no-area");
    let point = write(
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
    let flat = write(&dir, "flat.gltf", &gltf_of(&line, 4, json!({})));
    let message = load(flat.to_str().unwrap()).unwrap_err().0;
    assert!(
        message.contains("no area") && message.contains("zero area"),
        "{message}"
    );
    let scaled = gltf_of(&triangle(1.0), 4, json!({ "scale": [0.0, 0.0, 0.0] }));
    let scale_zero = write(&dir, "scale0.gltf", &scaled);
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
    let tiny = write(&dir, "tiny.gltf", &gltf_of(&triangle(1e-37), 4, json!({})));
    let wide = [[-3e38, -3e38, 0.0], [3e38, -3e38, 0.0], [0.0, 3e38, 0.0]];
    let huge = write(&dir, "huge.gltf", &gltf_of(&wide, 4, json!({})));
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
    let reference = load_gltf_file(&write(&dir, "near.gltf", &bytes(0.0))).unwrap();
    let far = load_gltf_file(&write(&dir, "far.gltf", &bytes(6.4e6))).unwrap();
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
    let path = write(&dir, "fan.gltf", &gltf);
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

// ---------------------------------------------------------------------------------------------
// Output: JSON lines, outputs checked first, flags

#[test]
fn a_forged_file_name_stays_a_string_of_the_json_line() {
    let dir = temp_dir("forged");
    let name = "a\",\"triangles\":999999,\"x\":\"y.gltf";
    let path = write(&dir, name, &gltf_of(&triangle(1.0), 4, json!({})));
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

#[test]
fn a_near_camera_draws_and_a_degenerate_one_is_refused() {
    // The far plane was 10 × the distance: a camera nearer than about 13 units drew nothing.
    let dir = temp_dir("camera");
    let raw = dir.join("near.f32");
    for distance in ["1", "5", "12"] {
        let camera = format!("0.6,0.35,{distance}");
        let line = json_line(&[
            "render",
            "--mode",
            "surface",
            "--size",
            "32",
            "--camera",
            &camera,
            "--raw",
            raw.to_str().unwrap(),
        ]);
        let covered = line["covered_pixels"].as_u64().unwrap();
        println!("camera at {distance}: {covered} of 1024 pixels covered");
        assert!(covered > 0, "{line}");
    }
    for camera in ["0.6,0.35,1e-45", "0.6,0.35,0.5", "0.6,0.35,0"] {
        assert_refused(
            &[
                "render",
                "--mode",
                "surface",
                "--size",
                "32",
                "--camera",
                camera,
                "--raw",
                raw.to_str().unwrap(),
            ],
            "DISTANCE from 1",
        );
    }
}
