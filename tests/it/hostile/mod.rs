//! Hostile input: each finding of the input audits is refused with a message, fast, before the
//! work or the memory it asks for, or handled right; one regression test per example and a
//! property test per class. The CLI rows run the built binary under a 1.5 GB address-space limit
//! (`ulimit -v`), so a command that still allocated what its input asks for dies instead of
//! exiting with status 2; the time bounds are hang detectors far from what any machine measures.
//!
//! | input | before | now |
//! | --- | --- | --- |
//! | a 0.6 KB glTF with a sparse POSITION accessor of count 15 000 000 and no bufferView | 5 M triangles, 1.26 GB, then a GPU panic | refused by the vertex limit (`models`) |
//! | buffer uris `/etc/shadow`, `../../x.bin`, `%2e%2e/x.bin` | read | refused, saying why (`buffers`) |
//! | buffer uri `/dev/zero` | read without end | refused (`buffers`) |
//! | 10 000 nodes × 10 000 primitives; 30 000 × 30 000 | 4.5-39 s | refused after a few hundred nodes (`models`) |
//! | `sample --radius 1 --box 8000,8000,0.000001` | a 3.7 GB grid for 1 point | refused (`sampler`) |
//! | `sample --radius 1 --box 2000,2000,0.3 --strategy annulus` | 1 988 636 points past a "bound" of 1.03 M | the bound is a true one (`sampler`) |
//! | `sample --radius 0.002 --max-samples 999999999999` | runs for minutes | refused (`sampler`) |
//! | a bound that became NaN or ∞: `sample --radius 1e-200 --box 1e-200,1e-200,1e-200` | NaN in the output | exit 2 (`sampler`; sampling/extreme_floats.rs holds every combination) |
//! | `render --params /dev/zero` | reads until out of memory | refused (`files`) |
//! | a quadratic per-vertex pass: a million-triangle fan, `orientation=curvature` | minutes | linear: one-rings by sorted edges (`models`) |
//! | JSON that expands: one triangle and 16 MB of `{}` materials | built in memory | refused by counting before parsing (`models`) |
//! | a model that renders nothing: 1e-37 across; ±3e38; one point; zero area | a blank image | drawn, or exit 2 saying why (`models`) |
//! | a model named `a","triangles":999999,"x":"y.glb` | output that is not JSON | the name is a string of the line (`files`) |
//! | `render --out x.jpg`, a folder, a missing folder | checked after the work | exit 2 before rendering, no file left (`files`) |
//! | `bench polygonize --bogus flag` | ignored | exit 2 naming the flag (`files`) |
//! | `--set direction=1e-6,0,0` | a boundary that refused itself | accepted (`settings`) |

mod buffers;
mod files;
mod models;
mod sampler;
mod settings;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;
use gabor_lab::mesh::gltf_load::load_gltf_file;
use serde_json::{Value, json};

pub use crate::common::temp_dir;

/// A library call on hostile input must answer within this: a hang detector (they take
/// milliseconds; the old code took seconds to minutes), far from what a loaded machine measures.
const CALL_BOUND: Duration = Duration::from_secs(5);

/// A CLI run must exit within this (process start included; they take a few hundred ms to a few
/// seconds).
const CLI_BOUND: Duration = Duration::from_secs(60);

/// Runs `f`, returning its result and how long it took.
fn timed<T>(f: impl FnOnce() -> T) -> (T, Duration) {
    let started = Instant::now();
    let result = f();
    (result, started.elapsed())
}

/// Runs the CLI with `args` under a 1.5 GB address-space limit; returns its output and time.
fn cli(args: &[&str]) -> (Output, Duration) {
    timed(|| {
        Command::new("sh")
            .arg("-c")
            .arg("ulimit -v 1500000 && exec \"$0\" \"$@\"")
            .arg(env!("CARGO_BIN_EXE_gabor-lab"))
            .args(args)
            .output()
            .unwrap()
    })
}

/// Asserts exit status 2 within [`CLI_BOUND`], `expected` in a message of under 2000 bytes;
/// returns the message.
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
