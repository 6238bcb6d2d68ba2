//! The binary glTF (GLB) container: a 12-byte header, a JSON chunk, an optional BIN chunk.
//!
//! Parsed here rather than by `gltf::Glb`: gltf 1.4 subtracts the header size from the length
//! field unchecked, so a GLB whose header claims under 12 bytes overflows (a panic in debug
//! builds), and its messages do not say which length was wrong.

use crate::mesh::MeshError;

/// The first four bytes of every GLB file.
pub(super) const MAGIC: &[u8; 4] = b"glTF";

const HEADER_LEN: usize = 12;
const CHUNK_HEADER_LEN: usize = 8;
const JSON_CHUNK: &[u8; 4] = b"JSON";
const BIN_CHUNK: &[u8; 4] = b"BIN\0";

/// Splits a GLB file into its JSON chunk and its BIN chunk (if any), checking every length.
///
/// Chunks of unknown types are skipped, as the specification asks; bytes after the length the
/// header declares are ignored.
pub(super) fn split(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>), MeshError> {
    let error = |message: String| MeshError(format!("invalid GLB file: {message}"));
    if bytes.len() < HEADER_LEN {
        return Err(error(format!(
            "the header needs {HEADER_LEN} bytes but the file has {} (truncated?)",
            bytes.len()
        )));
    }
    let version = read_u32(bytes, 4);
    if version != 2 {
        return Err(error(format!(
            "version {version} is not supported (only glTF 2.0 is)"
        )));
    }
    let declared = read_u32(bytes, 8) as usize;
    if declared < HEADER_LEN + CHUNK_HEADER_LEN {
        return Err(error(format!(
            "the header says the file is {declared} bytes, too short for any content"
        )));
    }
    if declared > bytes.len() {
        return Err(error(format!(
            "the header says the file is {declared} bytes but it has only {} (truncated?)",
            bytes.len()
        )));
    }
    let bytes = &bytes[..declared];

    let mut json = None;
    let mut bin = None;
    let mut at = HEADER_LEN;
    while at < bytes.len() {
        let Some(header) = bytes.get(at..at + CHUNK_HEADER_LEN) else {
            return Err(error(format!(
                "{} stray bytes at offset {at}, too few for a chunk header",
                bytes.len() - at
            )));
        };
        let length = read_u32(header, 0) as usize;
        let kind = &header[4..8];
        let start = at + CHUNK_HEADER_LEN;
        let Some(data) = start
            .checked_add(length)
            .and_then(|end| bytes.get(start..end))
        else {
            return Err(error(format!(
                "chunk '{}' at offset {at} says it holds {length} bytes but only {} remain \
                 (truncated?)",
                String::from_utf8_lossy(kind).trim_end_matches('\0'),
                bytes.len() - start
            )));
        };
        if json.is_none() {
            if kind != JSON_CHUNK {
                return Err(error("the first chunk is not the JSON chunk".to_string()));
            }
            json = Some(data);
        } else if kind == BIN_CHUNK && bin.is_none() {
            bin = Some(data);
        }
        at = start + length;
    }
    let json = json.ok_or_else(|| error("there is no JSON chunk".to_string()))?;
    Ok((json, bin))
}

/// A little-endian u32 at `at`; callers have checked that the four bytes exist.
fn read_u32(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
}
