//! The test data in the repository (tests/data, assets/), found from the crate's own folder so
//! the tests read nothing outside the clone; and the GLB packing the glTF tests build models with.

/// The Khronos glTF sample models (tests/data/gltf/SOURCES.md: origins and licences).
pub const SAMPLES_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/gltf");
/// The Stanford bunny the app ships (assets/SOURCES.md).
pub const BUNNY_GLB: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/bunny.glb");
/// The CC0 photographs of noise by example (tests/data/exemplars/SOURCES.md).
pub const EXEMPLARS_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/exemplars");

/// The path of a sample model.
pub fn sample_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(SAMPLES_DIR).join(name)
}

/// A GLB file from a JSON chunk and a BIN chunk, each padded to 4 bytes (JSON with spaces, BIN
/// with zeros), as the glTF 2.0 specification lays them out.
pub fn pack_glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |bytes: &[u8], with: u8| {
        let mut v = bytes.to_vec();
        while !v.len().is_multiple_of(4) {
            v.push(with);
        }
        v
    };
    let (json, bin) = (pad(json, b' '), pad(bin, 0));
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut glb = Vec::with_capacity(total);
    glb.extend_from_slice(b"glTF");
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&(total as u32).to_le_bytes());
    glb.extend_from_slice(&(json.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"JSON");
    glb.extend_from_slice(&json);
    glb.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    glb.extend_from_slice(b"BIN\0");
    glb.extend_from_slice(&bin);
    glb
}
