//! The command line as a user runs it: render to PNG and raw f32, the documented raw layout,
//! and bad input refused with exit status 2 and a message naming what is allowed.

use gabor_lab::noise::{Params, PlaneNoise, View};

use crate::common::cli::{gabor_lab as cli, read_f32};
use crate::common::temp_dir;

/// A path named `name` in a fresh folder.
fn temp(name: &str) -> std::path::PathBuf {
    temp_dir("cli").join(name)
}

#[test]
fn cpu_render_writes_the_documented_raw_layout_and_a_png() {
    let (png, raw) = (temp("cpu.png"), temp("cpu.f32"));
    let out = cli()
        .args([
            "render",
            "--mode",
            "plane",
            "--size",
            "48x32",
            "--backend",
            "cpu",
            "--set",
            "kernel=isotropic",
            "--set",
            "seed=3",
        ])
        .arg("--out")
        .arg(&png)
        .arg("--raw")
        .arg(&raw)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let values = read_f32(&raw);
    assert_eq!(values.len(), 48 * 32);
    // Pixel (i, j), column i and row j, is the noise at (i + 0.5, j + 0.5).
    let noise = PlaneNoise::new(&Params {
        kernel: gabor_lab::noise::Kernel::Isotropic,
        seed: 3,
        ..Params::default()
    });
    // The CLI filters by the pixel footprint (the default): the same kernel here.
    let fk = noise.shape.filter(noise.footprint(&View::default()));
    for (i, j) in [(0, 0), (47, 0), (5, 31), (20, 17)] {
        let expected = noise.value_at(i as f64 + 0.5, j as f64 + 0.5, &fk)[0];
        assert!(
            (values[j * 48 + i] - expected).abs() < 1e-5,
            "pixel ({i}, {j}): {} vs {expected}",
            values[j * 48 + i]
        );
    }
    let image = image::open(&png).unwrap();
    assert_eq!((image.width(), image.height()), (48, 32));
}

#[test]
fn gpu_render_agrees_with_cpu_render() {
    let (gpu, cpu) = (temp("gpu.f32"), temp("cpu2.f32"));
    for (backend, path) in [("gpu", &gpu), ("cpu", &cpu)] {
        let out = cli()
            .args([
                "render",
                "--mode",
                "plane",
                "--size",
                "64",
                "--backend",
                backend,
                "--set",
                "truncation=smooth",
            ])
            .arg("--raw")
            .arg(path)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{backend}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let (g, c) = (read_f32(&gpu), read_f32(&cpu));
    assert_eq!(g.len(), 64 * 64);
    let max = g
        .iter()
        .zip(&c)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(max < 1e-3, "{max}");
}

#[test]
fn plane_impulses_per_frame_says_where_they_were_made() {
    let (per_pixel, per_frame) = (temp("per-pixel.f32"), temp("per-frame.f32"));
    let render = |path: &std::path::Path, extra: &[&str]| {
        let out = cli()
            .args(["render", "--mode", "plane", "--size", "96"])
            .args(extra)
            .arg("--raw")
            .arg(path)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let line = render(&per_pixel, &[]);
    assert_eq!(line["plane_impulses"], "per-pixel");
    assert!(line.get("plane_impulses_note").is_none(), "{line}");
    let line = render(&per_frame, &["--set", "plane_impulses=per-frame"]);
    assert_eq!(line["plane_impulses"], "per-frame", "{line}");
    let (a, b) = (read_f32(&per_pixel), read_f32(&per_frame));
    let max = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    assert!(max < 1e-4, "{max}");
    // Asked for but not taken: said, with why (the CPU reference; a window past its budget).
    let line = render(
        &per_frame,
        &["--set", "plane_impulses=per-frame", "--backend", "cpu"],
    );
    assert_eq!(line["plane_impulses"], "per-pixel");
    assert!(
        line["plane_impulses_note"]
            .as_str()
            .unwrap()
            .contains("CPU reference"),
        "{line}"
    );
    let far = [
        "--set",
        "plane_impulses=per-frame",
        "--set",
        "a=0.3",
        "--set",
        "zoom=0.05",
    ];
    let line = render(&per_frame, &far);
    assert_eq!(line["plane_impulses"], "per-pixel");
    let note = line["plane_impulses_note"].as_str().unwrap();
    assert!(note.contains("more than a window holds"), "{note}");
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let cases: &[(&[&str], &str)] = &[
        (&["--set", "a=NaN"], "allowed: 0.005 to 1"),
        (&["--set", "a=0"], "allowed: 0.005 to 1"),
        (&["--set", "a=-0.1"], "allowed: 0.005 to 1"),
        (&["--set", "f0=-0.01"], "allowed: 0 to 0.5"),
        (&["--set", "impulses=1000000000"], "allowed: 1 to 256"),
        (
            &["--set", "kernel=perlin"],
            "allowed: gabor, isotropic, cosine",
        ),
        (&["--set", "nonsense"], "NAME=VALUE"),
        (&["--size", "0"], "allowed N or WxH"),
        (&["--size", "100000"], "allowed N or WxH"),
        (&["--backend", "tpu"], "possible values: gpu, cpu"),
        (&["--mode", "volume"], "possible values: plane, surface"),
        (&["--frobnicate", "1"], "unexpected argument '--frobnicate'"),
    ];
    for (args, expected) in cases {
        let out = cli()
            .args(["render", "--mode", "plane", "--out", "/nonexistent/x.png"])
            .args(*args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
    let out = cli().arg("fly").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    // Every command has its --help (on stdout, status 0); a mistyped one is named.
    for command in ["render", "sample", "bench"] {
        let out = cli().args([command, "--help"]).output().unwrap();
        assert_eq!(out.status.code(), Some(0), "{command}");
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage: gabor-lab"));
    }
    let out = cli().arg("rnder").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("'render'"));
    let out = cli().arg("--help").output().unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    for name in [
        "kernel", "method", "versus", "uv_scale", "strategy", "camera", "spectrum",
    ] {
        assert!(help.contains(&format!("  {name} ")), "{name} in --help");
    }
    let out = cli().args(["render", "--mode", "plane"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "render without an output");
}

#[test]
fn params_json_is_read_and_validated() {
    let (json, bad, raw) = (temp("p.json"), temp("bad.json"), temp("json.f32"));
    std::fs::write(&json, r#"{"kernel": "cosine", "a": 0.1}"#).unwrap();
    std::fs::write(&bad, r#"{"a": "wide"}"#).unwrap();
    let ok = cli()
        .args([
            "render",
            "--mode",
            "plane",
            "--size",
            "8",
            "--backend",
            "cpu",
            "--params",
        ])
        .arg(&json)
        .arg("--raw")
        .arg(&raw)
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let noise = PlaneNoise::new(&Params {
        kernel: gabor_lab::noise::Kernel::Cosine,
        a: 0.1,
        ..Params::default()
    });
    let fk = noise.shape.filter(noise.footprint(&View::default()));
    assert!((read_f32(&raw)[0] - noise.value_at(0.5, 0.5, &fk)[0]).abs() < 1e-5);
    let refused = cli()
        .args(["render", "--mode", "plane", "--size", "8", "--params"])
        .arg(&bad)
        .arg("--raw")
        .arg(&raw)
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
}

#[test]
fn a_gpu_render_prints_only_its_own_line() {
    // Even with no desktop session and no NODEVICE_SELECT set by the caller: the CLI turns Mesa's
    // device-select layer off itself (src/main.rs), so users see only the JSON line.
    let raw = temp("quiet.f32");
    let out = cli()
        .env_remove("NODEVICE_SELECT")
        .env_remove("XDG_RUNTIME_DIR")
        .args(["render", "--mode", "plane", "--size", "16", "--raw"])
        .arg(&raw)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    let line: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(
        (line["width"].as_u64(), line["backend"].as_str()),
        (Some(16), Some("gpu"))
    );
}

#[test]
fn the_metaballs_render_at_a_time_from_the_command_line() {
    // `--set time=T` reproduces a frame; another time is another frame; orientation=curvature
    // takes the field from the metaballs' Hessian; a bad time or resolution is refused.
    let render = |name: &str, sets: &[&str]| {
        let raw = temp(name);
        let mut command = cli();
        command.args([
            "render",
            "--mode",
            "surface",
            "--mesh",
            "metaballs",
            "--size",
            "96",
        ]);
        for set in sets {
            command.args(["--set", set]);
        }
        let out = command.arg("--raw").arg(&raw).output().unwrap();
        assert!(
            out.status.success(),
            "{sets:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout = String::from_utf8_lossy(&out.stdout).to_string();
        assert!(stdout.contains("\"mesh\":\"metaballs\""), "{stdout}");
        read_f32(&raw)
    };
    let same = |a: &[f32], b: &[f32]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| x == y || (x.is_nan() && y.is_nan()))
    };
    let a = render("mb1.f32", &["time=1.5"]);
    let b = render("mb2.f32", &["time=1.5"]);
    let c = render("mb3.f32", &["time=3.5"]);
    let d = render("mb4.f32", &["time=1.5", "orientation=curvature"]);
    assert!(
        a.iter().filter(|v| v.is_finite()).count() > 500,
        "the surface is in view"
    );
    assert!(same(&a, &b), "the same time, the same pixels");
    assert!(!same(&a, &c), "another time, another frame");
    assert!(!same(&a, &d), "the curvature field turns the frame");
    for bad in ["time=-2", "resolution=500", "orientation=sideways"] {
        let out = cli()
            .args([
                "render",
                "--mode",
                "surface",
                "--mesh",
                "metaballs",
                "--size",
                "16",
                "--set",
                bad,
            ])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("allowed"),
            "{bad}"
        );
    }
}

#[test]
fn the_surface_methods_at_the_command_line() {
    // method=setup-free is the default, bit for bit; --params and --set name the same method;
    // versus puts the left half of another method's image beside the right half of this one's;
    // uv on a mesh without texture coordinates is refused with exit 2.
    let render = |name: &str, args: &[&str]| {
        let raw = temp(name);
        let out = cli()
            .args([
                "render",
                "--mode",
                "surface",
                "--mesh",
                "icosphere",
                "--size",
                "64x48",
            ])
            .args(args)
            .arg("--raw")
            .arg(&raw)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let line: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (read_f32(&raw), line)
    };
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let (default, line) = render("m0.f32", &[]);
    let (explicit, _) = render("m1.f32", &["--set", "method=setup-free"]);
    assert_eq!(bits(&default), bits(&explicit));
    assert_eq!(line["method"], "setup-free");
    assert!(default.iter().filter(|v| v.is_finite()).count() > 500);
    let json = temp("solid.json");
    std::fs::write(&json, r#"{"method": "solid"}"#).unwrap();
    let (solid, line) = render("m2.f32", &["--params", json.to_str().unwrap()]);
    let (solid_set, _) = render("m3.f32", &["--set", "method=solid"]);
    assert_eq!(bits(&solid), bits(&solid_set));
    assert_eq!(line["method"], "solid");
    assert!(line["sigma"].as_f64().unwrap() > 0.0);
    assert_ne!(bits(&solid), bits(&default));
    let (both, line) = render("m4.f32", &["--set", "versus=solid"]);
    assert_eq!(
        (line["method"].as_str(), line["versus"].as_str()),
        (Some("setup-free"), Some("solid"))
    );
    for (k, v) in both.iter().enumerate() {
        let expected = if k % 64 < 32 { solid[k] } else { default[k] };
        assert_eq!(v.to_bits(), expected.to_bits(), "pixel {k}");
    }
    let (uv, line) = render("m5.f32", &["--set", "method=uv", "--set", "uv_scale=300"]);
    assert_eq!(line["uv_scale"], 300.0);
    assert_ne!(bits(&uv), bits(&default));
    for (mesh, set) in [("bunny", "method=uv"), ("metaballs", "versus=uv")] {
        let out = cli()
            .args([
                "render", "--mode", "surface", "--mesh", mesh, "--size", "16",
            ])
            .args(["--set", set, "--raw"])
            .arg(temp("refused.f32"))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{mesh} {set}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("no texture coordinates"),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// The bump, the light and the shading output at the command line (issue 20): `--params` JSON
/// and `--set` give the same pixels, the CPU reference's and the GPU pass's, the shading is
/// Lambert's term of the bumped normal at the pixel (the CPU twin's), and a light of length 0 is
/// refused with exit status 2.
#[test]
fn the_bump_and_the_light_at_the_command_line() {
    let (json, by_json, by_set, gpu) = (
        temp("bump.json"),
        temp("bump-json.f32"),
        temp("bump-set.f32"),
        temp("bump-gpu.f32"),
    );
    std::fs::write(
        &json,
        r#"{"bump": 2.5, "light": [-0.5, 0.6, 0.62], "output": "shading", "truncation": "smooth"}"#,
    )
    .unwrap();
    let render = |args: &[&str], raw: &std::path::Path| {
        let out = cli()
            .args(["render", "--mode", "plane", "--size", "64x48"])
            .args(args)
            .arg("--raw")
            .arg(raw)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        read_f32(raw)
    };
    let a = render(
        &["--backend", "cpu", "--params", json.to_str().unwrap()],
        &by_json,
    );
    let sets = [
        "--set",
        "bump=2.5",
        "--set",
        "light=-0.5,0.6,0.62",
        "--set",
        "output=shading",
        "--set",
        "truncation=smooth",
    ];
    let b = render(&[&["--backend", "cpu"][..], &sets].concat(), &by_set);
    let c = render(&[&["--backend", "gpu"][..], &sets].concat(), &gpu);
    assert_eq!(a, b);
    let worst = b
        .iter()
        .zip(&c)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max);
    assert!(worst < 1e-4, "gpu against cpu: {worst}");
    // Pixel (3, 5) against the CPU twin: Lambert's term of its gradient.
    let params = Params::from_json(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let noise = PlaneNoise::new(&params);
    let setup = noise.setup(&View::default(), 64, false);
    let lambert = noise.light.lambert(noise.pixel_gradient(&setup, 3, 5).re);
    assert!(
        (a[5 * 64 + 3] - lambert).abs() < 1e-6,
        "{} {lambert}",
        a[5 * 64 + 3]
    );
    assert!(a.iter().any(|v| *v < 0.5) && a.iter().all(|v| (0.0..=1.0).contains(v)));
    let refused = cli()
        .args([
            "render",
            "--mode",
            "plane",
            "--size",
            "8",
            "--set",
            "light=0,0,0",
        ])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(
        message.contains("light") && message.contains("allowed: X,Y,Z"),
        "{message}"
    );
}
