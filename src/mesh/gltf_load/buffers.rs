//! The bytes behind a glTF's buffers: the GLB binary chunk, base64 `data:` URIs, or files next to
//! the .gltf.
//!
//! The `import` feature of the gltf crate would do this, but it pulls in image decoding and only
//! reads from the file system; this works from a byte slice, which is what the browser has.

use std::borrow::Cow;
use std::collections::BTreeSet;
use std::path::{Component, Path, PathBuf};

use base64::Engine as _;
use base64::alphabet::STANDARD;
use base64::engine::{DecodePaddingMode, GeneralPurpose, GeneralPurposeConfig};
use gltf::Document;
use gltf::buffer::Source;

use crate::mesh::{MAX_FILE_BYTES, MeshError};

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
        check_external_total(document, needed)?;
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
                Source::Uri(uri) => load_uri(uri, index, buffer.length(), base_dir)?,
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

/// Refuses, before reading any, external buffers that together declare more than
/// [`MAX_FILE_BYTES`].
fn check_external_total(document: &Document, needed: &BTreeSet<usize>) -> Result<(), MeshError> {
    let external = document
        .buffers()
        .filter(|b| needed.contains(&b.index()))
        .filter(|b| matches!(b.source(), Source::Uri(uri) if !uri.starts_with("data:")))
        .fold(0_u64, |sum, b| sum.saturating_add(b.length() as u64));
    if external > MAX_FILE_BYTES {
        return Err(MeshError(format!(
            "the buffers in separate files declare {external} bytes together, more than the \
             limit of {MAX_FILE_BYTES}"
        )));
    }
    Ok(())
}

/// A buffer's bytes from its `uri`: a base64 `data:` URI, or a file in `base_dir` (exactly
/// `declared` bytes long).
fn load_uri<'a>(
    uri: &str,
    index: usize,
    declared: usize,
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
    let refused = |reason: String| {
        MeshError(format!(
            "buffer {index}: its uri '{}' {reason}; only files in the .gltf's own folder (or \
             embedded data: URIs) can be loaded",
            shorten(uri)
        ))
    };
    let relative = percent_decode(uri)
        .ok_or_else(|| refused("is not valid percent-encoded UTF-8".to_string()))
        .and_then(|decoded| relative_path(&decoded).map_err(refused))?;
    read_beside(base_dir, &relative, declared)
        .map(Cow::Owned)
        .map_err(|reason| MeshError(format!("buffer {index}: {reason}")))
}

/// The decoded uri as a path inside the .gltf's folder, or why it cannot be one: absolute paths,
/// `..`, backslashes, drive letters and NULs are refused, whatever the platform.
fn relative_path(decoded: &str) -> Result<PathBuf, String> {
    let reason = if decoded.is_empty() {
        "is empty"
    } else if decoded.contains('\0') {
        "contains a NUL character"
    } else if decoded.contains('\\') {
        "contains a backslash (folders are separated by '/')"
    } else if decoded.starts_with('/') {
        "is an absolute path"
    } else if decoded.contains(':') {
        "contains ':' (a drive letter or a scheme)"
    } else if decoded.split('/').any(|part| part == "..") {
        "goes up out of the folder with '..'"
    } else {
        let path = PathBuf::from(decoded);
        // Checked again through the platform's own parsing, in case it sees more than '/'.
        let inside = path
            .components()
            .all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
        return if inside {
            Ok(path)
        } else {
            Err("is not a plain relative path".to_string())
        };
    };
    Err(reason.to_string())
}

/// Reads `relative` in `base_dir`: its canonical path (symbolic links resolved) must lie inside
/// the folder's, it must be a regular file, and it must have exactly `declared` bytes.
#[cfg(not(target_arch = "wasm32"))]
fn read_beside(base_dir: &Path, relative: &Path, declared: usize) -> Result<Vec<u8>, String> {
    // `Path::parent` gives "" for a bare file name: the working directory.
    let base_dir = if base_dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        base_dir
    };
    let path = base_dir.join(relative);
    let cannot = |e: std::io::Error| format!("cannot read '{}': {e}", path.display());
    let folder = base_dir.canonicalize().map_err(cannot)?;
    let file = path.canonicalize().map_err(cannot)?;
    if !file.starts_with(&folder) {
        return Err(format!(
            "'{}' leads to '{}', outside the .gltf's folder (through a symbolic link); only files \
             in that folder can be loaded",
            path.display(),
            file.display()
        ));
    }
    let limit = format!("the buffer's byteLength of {declared}");
    let bytes = read_file(&file, declared as u64, &limit)
        .map_err(|reason| format!("cannot use '{}': {reason}", path.display()))?;
    if bytes.len() < declared {
        return Err(format!(
            "'{}' is truncated: it has {} bytes but the buffer's byteLength is {declared}",
            path.display(),
            bytes.len()
        ));
    }
    Ok(bytes)
}

/// The browser has no files to read (never reached: there is no base folder there).
#[cfg(target_arch = "wasm32")]
fn read_beside(_: &Path, relative: &Path, _: usize) -> Result<Vec<u8>, String> {
    Err(format!("cannot read '{}' here", relative.display()))
}

/// Reads the regular file at `path`, of at most `cap` bytes (`limit` names that cap in messages).
///
/// Devices, pipes and folders are refused from their metadata before anything is read (/dev/zero
/// never ends, a pipe may never answer), and at most `cap + 1` bytes are read, so a file that
/// grows meanwhile is refused too rather than read without end.
#[cfg(not(target_arch = "wasm32"))]
pub fn read_file(path: &Path, cap: u64, limit: &str) -> Result<Vec<u8>, String> {
    use std::io::Read as _;
    let metadata = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !metadata.is_file() {
        return Err(format!(
            "it is not a regular file (it is {})",
            file_kind(&metadata.file_type())
        ));
    }
    let too_long = |length: u64| format!("it has {length} bytes, more than {limit}");
    if metadata.len() > cap {
        return Err(too_long(metadata.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::with_capacity(metadata.len() as usize);
    file.take(cap.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > cap {
        return Err(too_long(bytes.len() as u64));
    }
    Ok(bytes)
}

/// What a file that is not a regular file is, for messages.
#[cfg(not(target_arch = "wasm32"))]
fn file_kind(kind: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if kind.is_char_device() || kind.is_block_device() {
            return "a device";
        }
        if kind.is_fifo() {
            return "a named pipe";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    if kind.is_dir() {
        "a folder"
    } else {
        "a special file"
    }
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
