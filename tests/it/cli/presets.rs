//! The presets as a user picks them, rendered through the command line: a before/after pair
//! shows a difference a user can see.

use std::process::Command;

/// Renders the preset named `name` (its query through `--set`) and returns its raw values.
fn render_preset(name: &str, file: &str) -> Vec<f32> {
    let presets = gabor_lab::app::presets::all();
    let preset = presets
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no preset named {name}"));
    let dir = std::env::temp_dir().join(format!("gabor-lab-presets-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let raw = dir.join(file);
    let mut command = Command::new(env!("CARGO_BIN_EXE_gabor-lab"));
    command.args(["render", "--size", "240x180"]);
    for pair in preset.query.split('&') {
        command.args(["--set", pair]);
    }
    let out = command.arg("--raw").arg(&raw).output().unwrap();
    assert!(
        out.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::read(&raw)
        .unwrap()
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

#[test]
fn the_torus_field_preset_changes_what_a_fixed_direction_shows() {
    // The first release's curvature preset changed the view by 0.07 grey levels on average: its
    // "before" (the default direction) already followed the meridians. The pair now starts from
    // a direction the torus' curvature does not follow, so the field must change the stripes.
    let before = render_preset(
        "Torus, stripes by a fixed direction x (before the field)",
        "a.f32",
    );
    let after = render_preset(
        "Torus, stripes around the tube: along the greatest curvature",
        "b.f32",
    );
    let pairs: Vec<(f32, f32)> = before
        .iter()
        .zip(&after)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect();
    assert!(pairs.len() > 4000, "{} pixels on the torus", pairs.len());
    let n = pairs.len() as f64;
    let rms = (pairs.iter().map(|(a, _)| f64::from(a * a)).sum::<f64>() / n).sqrt();
    let mean_difference = pairs
        .iter()
        .map(|(a, b)| f64::from((a - b).abs()))
        .sum::<f64>()
        / n;
    println!(
        "torus presets: mean |after - before| = {:.3} of the noise's RMS over {} pixels",
        mean_difference / rms,
        pairs.len()
    );
    // Two unrelated fields of the same σ differ by 2σ/√π ≈ 1.13σ on average; one field twice by
    // nothing. Half of that means the stripes turned over most of the torus.
    assert!(
        mean_difference > 0.5 * rms,
        "{mean_difference} against RMS {rms}"
    );
}
