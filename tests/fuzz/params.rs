//! The CLI's `--params` JSON: good parameter files mutated; what is accepted validates, reads
//! back the same and sets up a noise.

use super::mutate::mutate_text;
use super::*;

/// Good parameter files: the defaults, each kernel, and every key set.
fn params_seeds() -> Vec<Vec<u8>> {
    let mut seeds = vec![
        serde_json::to_vec(&gabor_lab::noise::Params::default()).unwrap(),
        br#"{"kernel": "cosine", "a": 0.1}"#.to_vec(),
        br#"{"kernel": "anisotropic", "aspect": 4, "filtering": "isotropic", "filter_width": 2}"#
            .to_vec(),
        br#"{"output": "phasor", "truncation": "smooth", "seed": 4294967295, "impulses": 256}"#
            .to_vec(),
        b"{}".to_vec(),
    ];
    let mut all = AppState::default().to_json();
    if let Some(map) = all.as_object_mut() {
        map.retain(|key, _| NAMES.contains(&key.as_str()));
    }
    seeds.push(serde_json::to_vec(&all).unwrap());
    seeds
}

/// Whatever the bytes, `parse_params` answers; what it accepts validates, reads back the same
/// from its own JSON, and sets up a plane noise without panicking.
fn check_params(bytes: &[u8]) -> Result<Verdict, String> {
    let params = match gabor_lab::cli::parse_params(bytes) {
        Ok(params) => params,
        Err(message) if message.is_empty() => return Err("an error without a message".into()),
        Err(_) => return Ok(Verdict::Refused),
    };
    params
        .validate()
        .map_err(|e| format!("accepted invalid parameters: {e}"))?;
    let again = serde_json::to_vec(&params).unwrap();
    match gabor_lab::cli::parse_params(&again) {
        Ok(back) if back == params => {}
        other => return Err(format!("{params:?} does not read back: {other:?}")),
    }
    let noise = gabor_lab::noise::PlaneNoise::new(&params);
    let view = gabor_lab::noise::View::default();
    let kernel = noise.shape.filter(noise.footprint(&view));
    let value = noise.value_at(10.5, 20.5, &kernel);
    if !value.iter().all(|v| v.is_finite()) {
        return Err(format!("{params:?} gives the noise value {value:?}"));
    }
    Ok(Verdict::Accepted)
}

#[test]
fn fuzz_params_json() {
    run(
        "params",
        &params_seeds(),
        cases(1_000_000),
        Duration::from_secs(2),
        &mutate_text,
        &check_params,
    );
}
