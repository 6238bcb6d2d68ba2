//! The glTF and GLB loader: every sample model, the bunny and GLB packings of three samples,
//! mutated; whatever loads is a mesh the renderer accepts, with a finite curvature field.

use super::mutate::{mutate_bytes, mutate_text};
use super::*;
use crate::common::data::{BUNNY_GLB, SAMPLES_DIR, pack_glb};

/// The real models: every .gltf of the samples, the bunny, and GLB packings of three samples.
fn model_seeds() -> Vec<Vec<u8>> {
    let mut names: Vec<PathBuf> = std::fs::read_dir(SAMPLES_DIR)
        .expect("the sample models in tests/data/gltf")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "gltf"))
        .collect();
    names.sort();
    let mut seeds: Vec<Vec<u8>> = names.iter().map(|p| std::fs::read(p).unwrap()).collect();
    assert!(seeds.len() >= 10, "{} sample models", seeds.len());
    seeds.push(std::fs::read(BUNNY_GLB).unwrap());
    for name in ["Triangle.gltf", "Box.gltf", "SimpleSparseAccessor.gltf"] {
        let json: Value =
            serde_json::from_slice(&std::fs::read(Path::new(SAMPLES_DIR).join(name)).unwrap())
                .unwrap();
        seeds.push(glb_from_gltf(json));
    }
    seeds
}

/// A GLB holding `gltf` with its first (embedded) buffer moved to the BIN chunk.
fn glb_from_gltf(mut gltf: Value) -> Vec<u8> {
    use base64::Engine as _;
    let uri = gltf["buffers"][0]["uri"].as_str().unwrap_or("").to_string();
    let bin = uri
        .split_once(',')
        .and_then(|(_, data)| base64::engine::general_purpose::STANDARD.decode(data).ok())
        .unwrap_or_default();
    if let Some(buffer) = gltf["buffers"][0].as_object_mut() {
        buffer.remove("uri");
    }
    pack_glb(&serde_json::to_vec(&gltf).unwrap(), &bin)
}

/// A GLB's JSON and BIN chunks, when it is a well-formed GLB.
fn split_glb(bytes: &[u8]) -> Option<(Vec<u8>, Vec<u8>)> {
    let u32_at =
        |at: usize| Some(u32::from_le_bytes(bytes.get(at..at + 4)?.try_into().ok()?) as usize);
    if !bytes.starts_with(b"glTF") {
        return None;
    }
    let json_len = u32_at(12)?;
    let json = bytes.get(20..20 + json_len)?.to_vec();
    let bin_at = 20 + json_len;
    let bin = u32_at(bin_at)
        .and_then(|n| bytes.get(bin_at + 8..bin_at + 8 + n))
        .map(<[u8]>::to_vec)
        .unwrap_or_default();
    Some((json, bin))
}

/// A model mutated: a GLB's JSON chunk as JSON (then repacked), else the text or bytes.
fn mutate_model(rng: &mut Rng, seeds: &[Vec<u8>]) -> Vec<u8> {
    let seed = rng.pick(seeds);
    match split_glb(seed) {
        Some((json, bin)) if rng.chance(0.6) => {
            let json = mutate_text(rng, &[json]);
            let bin = if rng.chance(0.2) {
                mutate_bytes(rng, &bin, seeds)
            } else {
                bin
            };
            pack_glb(&json, &bin)
        }
        _ if rng.chance(0.15) => mutate_bytes(rng, seed, seeds),
        _ => mutate_text(rng, std::slice::from_ref(seed)),
    }
}

/// The folder external buffers are looked up in: a valid buffer, one in a subfolder, a link
/// out of the folder, a link to /dev/zero and a socket; `outside.bin` lies beside it.
fn buffer_folder() -> (PathBuf, std::os::unix::net::UnixListener) {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let dir = root.join("model");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let triangle: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|c| c.to_le_bytes())
        .collect();
    std::fs::write(root.join("outside.bin"), &triangle).unwrap();
    std::fs::write(dir.join("x.bin"), &triangle).unwrap();
    std::fs::write(dir.join("sub").join("y.bin"), &triangle).unwrap();
    std::os::unix::fs::symlink(root.join("outside.bin"), dir.join("out.bin")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.bin")).unwrap();
    let socket = std::os::unix::net::UnixListener::bind(dir.join("socket.bin")).unwrap();
    (dir, socket)
}

#[test]
fn fuzz_gltf_and_glb_loader() {
    let seeds = model_seeds();
    let (dir, _socket) = buffer_folder();
    // Errors are expected for most mutants; whatever loads must be a mesh the renderer accepts.
    let check = |bytes: &[u8]| -> Result<Verdict, String> {
        match load_gltf(bytes, Some(&dir)) {
            Ok(mesh) => match mesh.validate() {
                // The per-vertex passes a loaded model goes through (issue 17: they were
                // quadratic in the valence), within the same time bound.
                Ok(()) => {
                    let field = gabor_lab::mesh::orientation::principal_directions(&mesh);
                    if field.iter().flatten().all(|x| x.is_finite()) {
                        Ok(Verdict::Accepted)
                    } else {
                        Err("a curvature field that is not finite".to_string())
                    }
                }
                Err(e) => Err(format!("loaded an invalid mesh: {e}")),
            },
            Err(e) if e.0.is_empty() => Err("an error without a message".to_string()),
            Err(_) => Ok(Verdict::Refused),
        }
    };
    run(
        "gltf",
        &seeds,
        cases(200_000),
        // Hang detectors far from what any machine measures (the slowest case: 445 ms for a
        // model of 367 400 triangles through the curvature field, 1.2 ms for a query; 11.8 s for
        // that model with the machine's two cores busy elsewhere), so a loaded machine's stall
        // does not fail the run; the quadratic one-rings took over 60 s.
        Duration::from_secs(40),
        &mutate_model,
        &check,
    );
}
