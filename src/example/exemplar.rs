//! An exemplar image: a PNG or JPEG decoded to luminance in [0, 1]. Every limit is checked before
//! the work it limits: the file's size, then the dimensions read from the header, then the
//! decoder's allocations (`image::Limits`).

use std::fmt;
use std::io::Cursor;

/// The largest file read (bytes).
pub const MAX_FILE_BYTES: usize = 64 << 20;
/// The most pixels decoded (4096 × 4096).
pub const MAX_PIXELS: u64 = 4096 * 4096;
/// The smallest side: one Welch tile.
pub const MIN_SIDE: u32 = super::welch::TILE as u32;
/// What the decoder may allocate: the largest image as 16-bit RGBA, with room to spare.
const MAX_DECODE_BYTES: u64 = MAX_PIXELS * 8 + (16 << 20);

/// A grey image, row-major, values in [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct Exemplar {
    pub width: u32,
    pub height: u32,
    pub values: Vec<f32>,
}

/// Why a file was refused, in words for the user.
#[derive(Clone, Debug, PartialEq)]
pub struct ExemplarError(pub String);

impl fmt::Display for ExemplarError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ExemplarError {}

fn refuse(message: impl Into<String>) -> ExemplarError {
    ExemplarError(message.into())
}

impl Exemplar {
    /// Decodes a PNG or JPEG from its bytes; refuses anything else, a header that claims more
    /// than [`MAX_PIXELS`] or less than [`MIN_SIDE`] a side, and a truncated or corrupt file.
    pub fn decode(bytes: &[u8]) -> Result<Self, ExemplarError> {
        if bytes.len() > MAX_FILE_BYTES {
            return Err(refuse(format!(
                "the file is {} bytes, more than the limit of {MAX_FILE_BYTES}",
                bytes.len()
            )));
        }
        let reader = || {
            image::ImageReader::new(Cursor::new(bytes))
                .with_guessed_format()
                .map_err(|e| refuse(format!("the file cannot be read: {e}")))
        };
        match reader()?.format() {
            Some(image::ImageFormat::Png | image::ImageFormat::Jpeg) => {}
            Some(other) => {
                return Err(refuse(format!(
                    "a {other:?} image is not read here; allowed: PNG, JPEG"
                )));
            }
            None => return Err(refuse("the file is not a PNG or JPEG image")),
        }
        let (width, height) = reader()?
            .into_dimensions()
            .map_err(|e| refuse(format!("the image's header cannot be read: {e}")))?;
        let pixels = u64::from(width) * u64::from(height);
        if pixels > MAX_PIXELS {
            return Err(refuse(format!(
                "the image is {width} × {height} pixels, more than the limit of {MAX_PIXELS} \
                 (4096 × 4096)"
            )));
        }
        if width.min(height) < MIN_SIDE {
            return Err(refuse(format!(
                "the image is {width} × {height} pixels; its spectrum needs at least \
                 {MIN_SIDE} × {MIN_SIDE}"
            )));
        }
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(width);
        limits.max_image_height = Some(height);
        limits.max_alloc = Some(MAX_DECODE_BYTES);
        let mut decoder = reader()?;
        decoder.limits(limits);
        let image = decoder
            .decode()
            .map_err(|e| refuse(format!("the image cannot be decoded: {e}")))?;
        let grey = image.into_luma16();
        let values = grey
            .as_raw()
            .iter()
            .map(|&v| f32::from(v) / 65535.0)
            .collect();
        Ok(Exemplar {
            width,
            height,
            values,
        })
    }

    /// A grey image of `width` × `height` from values (any range), for exemplars made in code.
    pub fn from_values(width: u32, height: u32, values: Vec<f32>) -> Self {
        Exemplar {
            width,
            height,
            values,
        }
    }
}

/// A file's bytes, refused past [`MAX_FILE_BYTES`] before it is read (the CLI, the desktop's
/// thread); a device or a pipe is refused unread.
#[cfg(not(target_arch = "wasm32"))]
pub fn read_capped(path: &std::path::Path) -> Result<Vec<u8>, ExemplarError> {
    let limit = format!("the limit of {MAX_FILE_BYTES} bytes for an image");
    crate::mesh::gltf_load::read_file(path, MAX_FILE_BYTES as u64, &limit).map_err(refuse)
}
