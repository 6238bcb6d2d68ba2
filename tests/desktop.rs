//! The desktop app itself, in a real window on a virtual X display (Xvfb, installed by
//! scripts/setup.sh) drawn by the software adapter: its fault drill (src/desktop/self_test.rs)
//! makes the device report a validation error and then loses the device; the app must show the
//! error in its messages, open a new window on a new device with the same settings and model
//! file, and draw the same pixels there; and a big model's load must leave its frames short.

use std::path::Path;
use std::process::Command;

const DUCK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/gltf/Duck.gltf");

/// The raw view a drill wrote: (width, height, values).
fn read_raw(path: &Path) -> (u32, u32, Vec<f32>) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let word = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
    let (width, height) = (word(0), word(4));
    let values: Vec<f32> = bytemuck::pod_collect_to_vec(&bytes[8..]);
    assert_eq!(
        values.len(),
        (width * height) as usize,
        "{}",
        path.display()
    );
    (width, height, values)
}

fn read_text(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Duck.gltf with its primitive repeated 200 times (0.85 M triangles), written into `dir`.
fn duck_herd(dir: &Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(DUCK).expect("tests/data/gltf/Duck.gltf");
    let mut gltf: serde_json::Value = serde_json::from_str(&text).unwrap();
    let primitive = gltf["meshes"][0]["primitives"][0].clone();
    gltf["meshes"][0]["primitives"] = serde_json::Value::Array(vec![primitive; 200]);
    let path = dir.join("DuckHerd.gltf");
    std::fs::write(&path, gltf.to_string()).unwrap();
    path
}

#[test]
fn a_lost_device_reopens_the_window_with_the_same_settings_file_and_pixels() {
    let dir = std::env::temp_dir().join(format!("gabor-lab-drill-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let herd = duck_herd(&dir);
    let output = Command::new("xvfb-run")
        // -noreset: an X server resets when its last client leaves, and a window opened again
        // while it does (after the drill loses the device) failed to connect ("Failed to open
        // connection to X server", seen once in a full run on a loaded machine).
        .args(["-a", "-s", "-screen 0 1024x768x24 -noreset"])
        .arg(env!("CARGO_BIN_EXE_gabor-lab"))
        .args([
            "window",
            "--set",
            "mode=surface",
            "--set",
            "orientation=curvature",
        ])
        .arg("--open")
        .arg(&herd)
        .env("GABOR_LAB_SELF_TEST", &dir)
        .output()
        .expect("xvfb-run (Debian's xvfb package; scripts/setup.sh installs it)");
    let stderr = String::from_utf8_lossy(&output.stderr);
    println!("stderr:\n{stderr}");
    assert!(output.status.success(), "exit {}", output.status);
    assert!(
        !dir.join("failed.txt").exists(),
        "{}",
        read_text(&dir, "failed.txt")
    );
    assert!(!stderr.contains("panicked"), "a panic on the way");

    // The first window showed the provoked validation error, with its cause, in its messages.
    let before = read_text(&dir, "before.txt");
    assert!(
        before
            .lines()
            .any(|l| l.starts_with("GPU error: Validation Error: `MAP` usage")),
        "messages of the first window:\n{before}"
    );
    // The device was lost and the window reopened once, saying why.
    let reopened = "the window closed because its GPU device was lost; opening it again with the same settings";
    assert_eq!(stderr.matches(reopened).count(), 1, "{stderr}");
    let after = read_text(&dir, "after.txt");
    assert!(
        after.contains("The window was opened again because its GPU device was lost"),
        "messages of the second window:\n{after}"
    );
    assert!(!after.contains("not loaded"), "{after}");

    // The same settings, the model file loaded again, the same noise.
    let (query_before, query_after) = (
        read_text(&dir, "before.query"),
        read_text(&dir, "after.query"),
    );
    assert!(
        query_before.contains("mesh=DuckHerd.gltf"),
        "{query_before}"
    );
    assert_eq!(query_before, query_after);
    let (w0, h0, v0) = read_raw(&dir.join("before.f32"));
    let (w1, h1, v1) = read_raw(&dir.join("after.f32"));
    assert_eq!((w0, h0), (w1, h1));
    let covered: Vec<f32> = v0.iter().copied().filter(|v| v.is_finite()).collect();
    assert!(
        covered.len() > v0.len() / 20,
        "the ducks cover {} of {} pixels",
        covered.len(),
        v0.len()
    );
    let mean = covered.iter().sum::<f32>() / covered.len() as f32;
    let spread = covered.iter().map(|v| (v - mean).abs()).fold(0.0, f32::max);
    assert!(
        spread > 0.5,
        "the noise is flat: within {spread} of its mean"
    );
    let differing = v0
        .iter()
        .zip(&v1)
        .filter(|(a, b)| a.to_bits() != b.to_bits())
        .count();
    assert_eq!(differing, 0, "pixels differ after the new device");
    println!(
        "the device lost, the window back with the same {w0}x{h0} pixels in {} s",
        read_text(&dir, "back-after")
    );
    // The 0.85 M triangles were read, decoded and prepared on a thread and uploaded a slice per
    // frame: the app's frames went on while they came (the longest is a figure, not a bound: it
    // follows the machine's load; `gpu_surface.rs` holds the upload to one slice per step).
    let loading = read_text(&dir, "loading-frames");
    let (frames, longest_ms) = loading.split_once(' ').expect("two figures");
    let (frames, longest_ms): (u32, f64) = (frames.parse().unwrap(), longest_ms.parse().unwrap());
    println!(
        "while DuckHerd.gltf loaded: {frames} frames, the longest {longest_ms:.1} ms of the app's time"
    );
    assert!(frames >= 2, "{frames} frames while loading");
    let _ = std::fs::remove_dir_all(&dir);
}
