//! Reading accessors (typed, strided, possibly sparse arrays inside buffers) with every offset and
//! length checked.
//!
//! Our own reader rather than gltf's `Reader`: in gltf 1.4 its iterator computes `count - 1`
//! unchecked (an accessor with `count: 0` overflows), only `debug_assert`s that the stored type is
//! the one asked for (so quantized data cannot go through `read_positions`), and does unchecked
//! offset arithmetic. Here a bad file yields an error naming the accessor.

use gltf::Accessor;
use gltf::accessor::{DataType, Dimensions};
use gltf::buffer::View;

use super::buffers::Buffers;
use crate::mesh::{MAX_TRIANGLES, MeshError};

/// The most elements one accessor may have: far more than a mesh within [`MAX_TRIANGLES`] needs,
/// and a guard against allocating for a huge `count` that no data backs (a sparse accessor
/// without a bufferView).
const MAX_ELEMENTS: usize = 3 * MAX_TRIANGLES;

/// Reads a VEC`N` float attribute, dequantizing integer components (`KHR_mesh_quantization`).
///
/// Normalized integers map to [0, 1] or [-1, 1] by the glTF rules; other integers keep their value
/// (the node transform then scales them, as that extension intends).
pub(super) fn read_vectors<const N: usize>(
    accessor: &Accessor,
    buffers: &Buffers,
) -> Result<Vec<[f32; N]>, MeshError> {
    if accessor.dimensions().multiplicity() != N {
        return Err(error(
            accessor,
            format!(
                "has type {}, expected VEC{N}",
                type_name(accessor.dimensions())
            ),
        ));
    }
    let component = accessor.data_type();
    let normalized = accessor.normalized();
    let size = component.size();
    read(accessor, buffers, size * N, [0.0; N], |bytes| {
        std::array::from_fn(|k| decode_float(component, normalized, &bytes[k * size..]))
    })
}

/// Reads a vertex index accessor (unsigned SCALAR).
pub(super) fn read_indices(accessor: &Accessor, buffers: &Buffers) -> Result<Vec<u32>, MeshError> {
    if accessor.dimensions() != Dimensions::Scalar {
        let found = type_name(accessor.dimensions());
        return Err(error(
            accessor,
            format!("holds indices but has type {found}, not SCALAR"),
        ));
    }
    let component = accessor.data_type();
    if !matches!(component, DataType::U8 | DataType::U16 | DataType::U32) {
        return Err(error(
            accessor,
            format!("holds indices but has component type {component:?}, not an unsigned integer"),
        ));
    }
    read(accessor, buffers, component.size(), 0, |bytes| {
        decode_index(component, bytes)
    })
}

/// The common part: base values from the bufferView (zeros without one), then sparse substitutions.
fn read<T: Copy>(
    accessor: &Accessor,
    buffers: &Buffers,
    element_size: usize,
    zero: T,
    decode: impl Fn(&[u8]) -> T,
) -> Result<Vec<T>, MeshError> {
    let count = accessor.count();
    if count > MAX_ELEMENTS {
        return Err(error(
            accessor,
            format!("has {count} elements, more than the limit of {MAX_ELEMENTS}"),
        ));
    }
    let mut values = match accessor.view() {
        Some(view) => Strided::new(buffers, &view, accessor.offset(), count, element_size, None)
            .map_err(|reason| error(accessor, reason))?
            .elements()
            .map(&decode)
            .collect(),
        None => vec![zero; count],
    };
    if let Some(sparse) = accessor.sparse() {
        let substituted = sparse.count();
        if substituted > count {
            return Err(error(
                accessor,
                format!("has {substituted} sparse values but only {count} elements"),
            ));
        }
        // Sparse indices and values are tightly packed: the specification forbids a byteStride on
        // their bufferViews.
        let indices = sparse.indices();
        let index_type = match indices.index_type() {
            gltf::accessor::sparse::IndexType::U8 => DataType::U8,
            gltf::accessor::sparse::IndexType::U16 => DataType::U16,
            gltf::accessor::sparse::IndexType::U32 => DataType::U32,
        };
        let index_size = index_type.size();
        let positions = Strided::new(
            buffers,
            &indices.view(),
            indices.offset(),
            substituted,
            index_size,
            Some(index_size),
        )
        .map_err(|reason| error(accessor, format!("sparse indices: {reason}")))?;
        let new_values = sparse.values();
        let new_values = Strided::new(
            buffers,
            &new_values.view(),
            new_values.offset(),
            substituted,
            element_size,
            Some(element_size),
        )
        .map_err(|reason| error(accessor, format!("sparse values: {reason}")))?;
        for (at, value) in positions.elements().zip(new_values.elements()) {
            let at = decode_index(index_type, at);
            let slot = values.get_mut(at as usize).ok_or_else(|| {
                error(
                    accessor,
                    format!("has sparse index {at}, out of range for {count} elements"),
                )
            })?;
            *slot = decode(value);
        }
    }
    Ok(values)
}

/// `count` elements of `size` bytes, `stride` bytes apart, known to lie inside their buffer.
struct Strided<'a> {
    data: &'a [u8],
    stride: usize,
    size: usize,
    count: usize,
}

impl<'a> Strided<'a> {
    /// Checks that the elements fit in the view and the view in its buffer. `stride` overrides the
    /// view's byteStride; by default elements are tightly packed.
    fn new(
        buffers: &'a Buffers,
        view: &View,
        offset: usize,
        count: usize,
        size: usize,
        stride: Option<usize>,
    ) -> Result<Self, String> {
        let buffer = buffers.get(view.buffer().index())?;
        let (start, length) = (view.offset(), view.length());
        let view_bytes = start
            .checked_add(length)
            .and_then(|end| buffer.get(start..end))
            .ok_or_else(|| {
                format!(
                    "bufferView {} (bytes {start}..{start}+{length}) lies outside buffer {} \
                     ({} bytes)",
                    view.index(),
                    view.buffer().index(),
                    buffer.len()
                )
            })?;
        let stride = stride.or(view.stride()).unwrap_or(size);
        if stride < size {
            return Err(format!(
                "bufferView {} has byteStride {stride}, less than the {size} bytes of one element",
                view.index()
            ));
        }
        if count == 0 {
            return Ok(Self {
                data: &[],
                stride,
                size,
                count,
            });
        }
        let data = stride
            .checked_mul(count - 1)
            .and_then(|span| span.checked_add(size))
            .and_then(|span| span.checked_add(offset))
            .and_then(|end| view_bytes.get(offset..end))
            .ok_or_else(|| {
                format!(
                    "{count} elements of {size} bytes every {stride} from byte {offset} run past \
                     the end of bufferView {} ({length} bytes)",
                    view.index()
                )
            })?;
        Ok(Self {
            data,
            stride,
            size,
            count,
        })
    }

    /// The elements' bytes, in order.
    fn elements(&self) -> impl Iterator<Item = &'a [u8]> + '_ {
        // In range: `new` checked that `data` holds `stride * (count - 1) + size` bytes.
        (0..self.count).map(|i| &self.data[i * self.stride..i * self.stride + self.size])
    }
}

/// One component as f32; `bytes` holds at least the component.
fn decode_float(component: DataType, normalized: bool, bytes: &[u8]) -> f32 {
    let (value, scale) = match component {
        DataType::F32 => return f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]),
        DataType::I8 => (f64::from(bytes[0] as i8), f64::from(i8::MAX)),
        DataType::U8 => (f64::from(bytes[0]), f64::from(u8::MAX)),
        DataType::I16 => (
            f64::from(i16::from_le_bytes([bytes[0], bytes[1]])),
            f64::from(i16::MAX),
        ),
        DataType::U16 => (
            f64::from(u16::from_le_bytes([bytes[0], bytes[1]])),
            f64::from(u16::MAX),
        ),
        DataType::U32 => {
            let value = u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]);
            (f64::from(value), f64::from(u32::MAX))
        }
    };
    // glTF: signed normalized values are clamped at -1 (the most negative integer maps below it).
    if normalized {
        (value / scale).max(-1.0) as f32
    } else {
        value as f32
    }
}

/// One unsigned index; `bytes` holds at least the component.
fn decode_index(component: DataType, bytes: &[u8]) -> u32 {
    match component {
        DataType::U8 | DataType::I8 => u32::from(bytes[0]),
        DataType::U16 | DataType::I16 => u32::from(u16::from_le_bytes([bytes[0], bytes[1]])),
        DataType::U32 | DataType::F32 => {
            u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]])
        }
    }
}

/// The glTF name of an accessor type, for messages.
fn type_name(dimensions: Dimensions) -> &'static str {
    match dimensions {
        Dimensions::Scalar => "SCALAR",
        Dimensions::Vec2 => "VEC2",
        Dimensions::Vec3 => "VEC3",
        Dimensions::Vec4 => "VEC4",
        Dimensions::Mat2 => "MAT2",
        Dimensions::Mat3 => "MAT3",
        Dimensions::Mat4 => "MAT4",
    }
}

/// An error about `accessor`.
fn error(accessor: &Accessor, reason: String) -> MeshError {
    MeshError(format!("accessor {}: {reason}", accessor.index()))
}
