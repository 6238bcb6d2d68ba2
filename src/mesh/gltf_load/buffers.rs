//! The bytes behind a glTF's buffers: the GLB binary chunk, base64 `data:` URIs, or files next to
//! the .gltf.
//!
//! The `import` feature of the gltf crate would do this, but it pulls in image decoding and only
//! reads from the file system; this works from a byte slice, which is what the browser has.

use std::borrow::Cow;
use std::collections::BTreeSet;
use std::path::Path;

use base64::Engine as _;
use base64::alphabet::STANDARD;
use base64::engine::{DecodePaddingMode, GeneralPurpose, GeneralPurposeConfig};
use gltf::Document;
use gltf::buffer::Source;

use crate::mesh::MeshError;

/// Standard base64 that also accepts missing padding, as some exporters write it.
const BASE64: GeneralPurpose = GeneralPurpose::new(
    &STANDARD,
    GeneralPurposeConfig::new()
        .with_decode_padding_mode(DecodePaddingMode::Indifferent)
        .with_decode_allow_trailing_bits(true),
);

/// The loaded buffers, by buffer index; only those the meshes use are loaded.
pub(super) struct Buffers<'a> {
    data: Vec<Option<Cow<'a, [u8]>>>,
}

impl<'a> Buffers<'a> {
    /// Loads the buffers listed in `needed`, each cut to its declared `byteLength`.
    ///
    /// Only the needed ones, so that an unused external buffer (say, animation data kept in a
    /// separate file) does not stop a model from loading where files cannot be read.
    pub(super) fn resolve(
        document: &Document,
        blob: Option<&'a [u8]>,
        base_dir: Option<&Path>,
        needed: &BTreeSet<usize>,
    ) -> Result<Self, MeshError> {
        let mut data: Vec<Option<Cow<'a, [u8]>>> = vec![None; document.buffers().len()];
        for buffer in document.buffers().filter(|b| needed.contains(&b.index())) {
            let index = buffer.index();
            let mut bytes = match buffer.source() {
                Source::Bin => Cow::Borrowed(blob.ok_or_else(|| {
                    MeshError(format!(
                        "buffer {index} has no uri, so it should be the GLB binary chunk, but the \
                         file has none"
                    ))
                })?),
                Source::Uri(uri) => load_uri(uri, index, base_dir)?,
            };
            let declared = buffer.length();
            if bytes.len() < declared {
                return Err(MeshError(format!(
                    "buffer {index} is truncated: it has {} bytes but its byteLength is {declared}",
                    bytes.len()
                )));
            }
            match &mut bytes {
                Cow::Borrowed(slice) => *slice = &slice[..declared],
                Cow::Owned(vec) => vec.truncate(declared),
            }
            data[index] = Some(bytes);
        }
        Ok(Self { data })
    }

    /// The bytes of buffer `index`, or why there are none.
    pub(super) fn get(&self, index: usize) -> Result<&[u8], String> {
        match self.data.get(index) {
            Some(Some(bytes)) => Ok(bytes),
            _ => Err(format!("buffer {index} was not loaded")),
        }
    }
}

/// A buffer's bytes from its `uri`: a base64 `data:` URI, or a file relative to `base_dir`.
fn load_uri<'a>(
    uri: &str,
    index: usize,
    base_dir: Option<&Path>,
) -> Result<Cow<'a, [u8]>, MeshError> {
    if let Some(rest) = uri.strip_prefix("data:") {
        return decode_data_uri(rest).map(Cow::Owned).map_err(|reason| {
            MeshError(format!(
                "buffer {index}: cannot decode its data: URI: {reason}"
            ))
        });
    }
    if has_scheme(uri) {
        return Err(MeshError(format!(
            "buffer {index} refers to '{}', which is not a local file: only files beside the \
             .gltf and embedded data: URIs can be loaded",
            shorten(uri)
        )));
    }
    let Some(base_dir) = base_dir else {
        return Err(MeshError(format!(
            "buffer {index} is in a separate file '{}', which cannot be read here: use a .glb or \
             a .gltf with embedded buffers",
            shorten(uri)
        )));
    };
    let relative = percent_decode(uri).ok_or_else(|| {
        MeshError(format!(
            "buffer {index}: its uri '{}' is not valid percent-encoded UTF-8",
            shorten(uri)
        ))
    })?;
    let path = base_dir.join(relative);
    std::fs::read(&path).map(Cow::Owned).map_err(|e| {
        MeshError(format!(
            "buffer {index}: cannot read '{}': {e}",
            path.display()
        ))
    })
}

/// The payload of a `data:[<media type>];base64,<data>` URI (without its `data:`).
fn decode_data_uri(rest: &str) -> Result<Vec<u8>, String> {
    let (header, payload) = rest
        .split_once(',')
        .ok_or("it has no ',' before the data")?;
    if !header.ends_with(";base64") {
        return Err("only base64 data: URIs are supported".to_string());
    }
    let payload: Vec<u8> = payload
        .bytes()
        .filter(|b| !b.is_ascii_whitespace())
        .collect();
    BASE64
        .decode(payload)
        .map_err(|e| format!("invalid base64 ({e})"))
}

/// Whether `uri` starts with a scheme such as `http:` (one letter before ':' is taken as a drive).
fn has_scheme(uri: &str) -> bool {
    uri.split_once(':').is_some_and(|(scheme, _)| {
        scheme.len() > 1
            && scheme.starts_with(|c: char| c.is_ascii_alphabetic())
            && scheme
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c))
    })
}

/// Undoes `%XX` escapes (a relative URI such as `my%20mesh.bin`); `None` if the result is not
/// UTF-8.
fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let escaped = (bytes[i] == b'%')
            .then(|| bytes.get(i + 1..i + 3))
            .flatten()
            .filter(|hex| hex.iter().all(u8::is_ascii_hexdigit))
            .and_then(|hex| std::str::from_utf8(hex).ok())
            .and_then(|hex| u8::from_str_radix(hex, 16).ok());
        match escaped {
            Some(byte) => {
                out.push(byte);
                i += 3;
            }
            None => {
                out.push(bytes[i]);
                i += 1;
            }
        }
    }
    String::from_utf8(out).ok()
}

/// A URI cut to a length fit for a message.
fn shorten(uri: &str) -> String {
    const MAX: usize = 80;
    match uri.char_indices().nth(MAX) {
        Some((cut, _)) => format!("{}...", &uri[..cut]),
        None => uri.to_string(),
    }
}
