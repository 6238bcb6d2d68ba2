//! Noise by example (issue 19, parts 3 to 5): the fit finds the lobes of exemplars the app
//! rendered, the fitted noise of CC0 photographs (tests/data/exemplars/SOURCES.md) has their Welch
//! spectrum, and bad files are refused, their header checked before anything is decoded.

use crate::common::cli::{gabor_lab, max_abs_diff, read_f32, succeeds};
use crate::common::temp_dir;
use gabor_lab::example::{Exemplar, WelchSpectrum, fit_exemplar};
use gabor_lab::noise::{Params, PlaneNoise, View};

const SIDE: usize = 512;

fn photograph(name: &str) -> Vec<u8> {
    let path = format!("{}/tests/data/exemplars/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read(&path).unwrap()
}

fn welch(values: &[f32]) -> WelchSpectrum {
    WelchSpectrum::of_image(values, SIDE, SIDE).unwrap()
}

/// The noise of `params` rendered at zoom 1 (one noise pixel per exemplar pixel).
fn rendered(params: &Params) -> Vec<f32> {
    PlaneNoise::new(params).render(SIDE as u32, SIDE as u32, &View::default(), false)
}

#[test]
fn the_fit_finds_the_lobes_of_a_noise_the_app_rendered() {
    for table in [
        "1:0.1:0.5:0.04",
        "1:0.0625:0.7853982:0.04;0.7:0.2:-1:0.05",
        "1:0.15:0:0.04;1:0.09:1.9:0.04;0.5:0.25:-0.7:0.05",
    ] {
        let mut params = Params::default();
        params.set("lobes", table).unwrap();
        let exemplar = rendered(&Params {
            seed: 3,
            ..params.clone()
        });
        let fit = fit_exemplar(&welch(&exemplar), &Params::default());
        let bin = 1.0 / 64.0;
        for lobe in &params.lobes.0 {
            let (x, y) = (lobe.f0 * lobe.omega0.cos(), lobe.f0 * lobe.omega0.sin());
            // The fitted lobe of most weight within 3 bins of the true centre (or its mirror).
            let near = fit
                .params
                .lobes
                .0
                .iter()
                .map(|l| {
                    let (fx, fy) = (l.f0 * l.omega0.cos(), l.f0 * l.omega0.sin());
                    let d = ((fx - x).hypot(fy - y)).min((fx + x).hypot(fy + y));
                    (l.weight, d)
                })
                .filter(|(_, d)| *d <= 3.0 * bin)
                .max_by(|a, b| a.0.total_cmp(&b.0));
            eprintln!(
                "{table}: lobe at ({x:.4}, {y:.4}): fitted {near:?} (bins of {bin}); residual {:.3}",
                fit.residual
            );
            let (_, d) =
                near.unwrap_or_else(|| panic!("no lobe near ({x}, {y}): {}", fit.params.lobes));
            assert!(
                d <= bin,
                "{table}: the lobe at ({x}, {y}) was found {d} away"
            );
        }
    }
}

#[test]
fn photographs_fitted_have_their_spectrum() {
    for (name, bhattacharyya, log_correlation) in [
        ("grass.png", 0.98, Some(0.95)),
        ("gravel.png", 0.98, Some(0.95)),
        // A structured texture: the lobes' sum is smooth where the bricks' spectrum has lines.
        ("brick.png", 0.95, None),
    ] {
        let e = Exemplar::decode(&photograph(name)).unwrap();
        assert_eq!((e.width, e.height), (512, 512));
        let target = welch(&e.values);
        let fit = fit_exemplar(&target, &Params::default());
        let measured = welch(&rendered(&Params {
            seed: 1,
            ..fit.params.clone()
        }));
        let (bc, lc) = (
            measured.bhattacharyya(&target),
            measured.log_correlation(&target),
        );
        eprintln!(
            "{name}: {} lobes (a: {:?}), residual {:.3}; the noise's Welch spectrum: \
             Bhattacharyya {bc:.4}, log-power correlation {lc:.4}",
            fit.params.lobes.len(),
            fit.params.lobes.0.iter().map(|l| l.a).collect::<Vec<_>>(),
            fit.residual
        );
        assert!(bc >= bhattacharyya, "{name}: {bc}");
        if let Some(bound) = log_correlation {
            assert!(lc >= bound, "{name}: {lc}");
        }
        assert!(fit.params.lobes.len() <= 16 && fit.impulses_lowered.is_none());
        // The parameters read back as written.
        let json = serde_json::to_string(&fit.params).unwrap();
        assert_eq!(Params::from_json(&json).unwrap(), fit.params);
    }
    // The measures themselves: a spectrum against itself, and two different textures.
    let (grass, gravel) = (
        welch(&Exemplar::decode(&photograph("grass.png")).unwrap().values),
        welch(&Exemplar::decode(&photograph("gravel.png")).unwrap().values),
    );
    assert!((grass.bhattacharyya(&grass) - 1.0).abs() < 1e-9);
    assert!((grass.log_correlation(&grass) - 1.0).abs() < 1e-9);
    eprintln!(
        "grass against gravel: Bhattacharyya {:.4}, log-power correlation {:.4}",
        grass.bhattacharyya(&gravel),
        grass.log_correlation(&gravel)
    );
}

/// A PNG of a valid signature and header that claims `width` × `height` pixels, and an empty
/// data chunk.
fn png_header(width: u32, height: u32) -> Vec<u8> {
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(width.to_be_bytes());
    ihdr.extend(height.to_be_bytes());
    ihdr.extend([8, 0, 0, 0, 0]);
    let mut png = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    png.extend(13u32.to_be_bytes());
    png.extend(&ihdr);
    png.extend(crc32(&ihdr).to_be_bytes());
    for chunk in [b"IDAT", b"IEND"] {
        png.extend(0u32.to_be_bytes());
        png.extend(chunk);
        png.extend(crc32(chunk).to_be_bytes());
    }
    png
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[test]
fn bad_images_are_refused_before_they_are_decoded() {
    let grass = photograph("grass.png");
    for (what, bytes, says) in [
        ("text", b"lobes=1:0.1:0:0.05".to_vec(), "not a PNG or JPEG"),
        (
            "a truncated PNG",
            grass[..grass.len() / 3].to_vec(),
            "cannot be decoded",
        ),
        (
            "a header of 100000 x 100000",
            png_header(100_000, 100_000),
            "more than the limit",
        ),
        (
            "a header of 40 x 40",
            png_header(40, 40),
            "at least 64 × 64",
        ),
        (
            "a GIF",
            b"GIF89a\x01\x00\x01\x00\x00\x00\x00".to_vec(),
            "allowed: PNG, JPEG",
        ),
    ] {
        let started = std::time::Instant::now();
        let e = Exemplar::decode(&bytes).unwrap_err();
        eprintln!(
            "{what}: refused in {:.1} ms: {e}",
            started.elapsed().as_secs_f64() * 1e3
        );
        assert!(e.0.contains(says), "{what}: {e}");
    }
}

#[test]
fn the_command_line_fits_and_renders_the_fit() {
    let dir = temp_dir("fit");
    let example = format!(
        "{}/tests/data/exemplars/gravel.png",
        env!("CARGO_MANIFEST_DIR")
    );
    let params = dir.join("gravel.json");
    let out = succeeds(
        gabor_lab()
            .args(["fit", "--example", &example, "--out"])
            .arg(&params),
    );
    let line: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    eprintln!("fit: {line}");
    let written = Params::from_json(&std::fs::read_to_string(&params).unwrap()).unwrap();
    assert_eq!(line["lobes"], written.lobes.to_string());
    // The residual is a fit's quality; the seconds are a figure, printed above, not bounded.
    assert!(line["residual"].as_f64().unwrap() < 0.5);
    // The line carries the field (a figure: never compared with anything).
    let seconds = line["seconds"]
        .as_f64()
        .expect("the JSON line has the fit's seconds");
    eprintln!("fit took {seconds} s");
    let raw = dir.join("gravel.f32");
    succeeds(
        gabor_lab()
            .args([
                "render",
                "--mode",
                "plane",
                "--size",
                "32",
                "--backend",
                "cpu",
            ])
            .arg("--params")
            .arg(&params)
            .arg("--raw")
            .arg(&raw),
    );
    let want = PlaneNoise::new(&written).render(32, 32, &View::default(), false);
    assert!(max_abs_diff(&read_f32(&raw), &want) < 1e-5);
    // A file that is not an image: exit 2, a message, no parameters written.
    let bad = dir.join("not-an-image.png");
    std::fs::write(&bad, png_header(100_000, 100_000)).unwrap();
    let out = gabor_lab()
        .args(["fit", "--example"])
        .arg(&bad)
        .arg("--out")
        .arg(dir.join("none.json"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("100000 × 100000 pixels"));
    assert!(!dir.join("none.json").exists());
}
