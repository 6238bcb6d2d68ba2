//! The surface pass's mesh on the GPU: one vertex buffer (position, normal and line field
//! interleaved) and one index buffer. A mesh goes up whole (`MeshBuffers::write_all`, the small
//! and per-frame meshes) or a slice per frame (`MeshUpload`, a model file: no frame spends more
//! than its budget copying, and the mesh shown stays until the new one is complete).

use crate::mesh::Mesh;
use crate::noise::surface::Guide;
use std::ops::Range;
use web_time::{Duration, Instant};

/// One vertex: position and normal, object space, the mesh's line field there (a `Guide`, zero
/// when the frame follows the direction) and its texture coordinates (zero when it has none).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SurfaceVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub guide: [f32; 6],
    pub uv: [f32; 2],
}

/// Vertices interleaved and written per slice (3.5 MiB).
pub const SLICE_VERTICES: usize = 1 << 16;
/// Indices written per slice (1 MiB).
pub const SLICE_INDICES: usize = 1 << 18;

/// The bytes `mesh` needs in each buffer, or why the device cannot hold them (the limit named).
fn buffer_sizes(device: &wgpu::Device, mesh: &Mesh) -> Result<[u64; 2], String> {
    let sizes = [
        mesh.positions.len() as u64 * std::mem::size_of::<SurfaceVertex>() as u64,
        mesh.indices.len() as u64 * 4,
    ];
    let limit = device.limits().max_buffer_size;
    for (what, bytes) in ["vertex", "index"].into_iter().zip(sizes) {
        if bytes > limit {
            return Err(format!(
                "mesh '{}' needs a {what} buffer of {bytes} bytes, over this device's max_buffer_size of {limit} bytes",
                mesh.name
            ));
        }
    }
    Ok(sizes)
}

pub struct MeshBuffers {
    pub vertex: wgpu::Buffer,
    pub index: wgpu::Buffer,
    /// Indices drawn.
    pub count: u32,
}

impl MeshBuffers {
    /// Buffers for `mesh` with room to grow by a half (so a surface that changes every frame
    /// reallocates rarely), nothing written yet; refuses what the device cannot hold.
    fn new(device: &wgpu::Device, mesh: &Mesh) -> Result<Self, String> {
        let sizes = buffer_sizes(device, mesh)?;
        let limit = device.limits().max_buffer_size.max(4);
        let buffer = |label, bytes: u64, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: (bytes * 3 / 2).clamp(4, limit).next_multiple_of(4),
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        Ok(Self {
            vertex: buffer("surface vertices", sizes[0], wgpu::BufferUsages::VERTEX),
            index: buffer("surface indices", sizes[1], wgpu::BufferUsages::INDEX),
            count: mesh.indices.len() as u32,
        })
    }

    /// `mesh` written whole into `slot`'s buffers where it fits them, else into new ones; an
    /// error (the device cannot hold it) leaves `slot` as it was.
    pub fn write_all(
        slot: &mut Option<Self>,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        mesh: &Mesh,
        guides: Option<&[Guide]>,
    ) -> Result<(), String> {
        let sizes = buffer_sizes(device, mesh)?;
        let fits = |b: &Self| b.vertex.size() >= sizes[0] && b.index.size() >= sizes[1];
        if !slot.as_ref().is_some_and(fits) {
            *slot = Some(Self::new(device, mesh)?);
        }
        let buffers = slot.as_mut().expect("made above");
        buffers.count = mesh.indices.len() as u32;
        write_vertices(
            queue,
            &buffers.vertex,
            mesh,
            guides,
            0..mesh.positions.len(),
        );
        write_indices(queue, &buffers.index, &mesh.indices, 0..mesh.indices.len());
        Ok(())
    }
}

/// Vertices `range` of `mesh`, interleaved with their guides (zero where there are none).
fn write_vertices(
    queue: &wgpu::Queue,
    buffer: &wgpu::Buffer,
    mesh: &Mesh,
    guides: Option<&[Guide]>,
    range: Range<usize>,
) {
    let offset = (range.start * std::mem::size_of::<SurfaceVertex>()) as u64;
    let vertices: Vec<SurfaceVertex> = range
        .map(|i| SurfaceVertex {
            position: mesh.positions[i],
            normal: mesh.normals[i],
            guide: guides.and_then(|g| g.get(i)).copied().unwrap_or([0.0; 6]),
            uv: mesh.uvs.get(i).copied().unwrap_or([0.0; 2]),
        })
        .collect();
    if !vertices.is_empty() {
        queue.write_buffer(buffer, offset, bytemuck::cast_slice(&vertices));
    }
}

fn write_indices(queue: &wgpu::Queue, buffer: &wgpu::Buffer, indices: &[u32], range: Range<usize>) {
    // write_buffer wants a multiple of 4 bytes: every u32 slice is one.
    if !range.is_empty() {
        let offset = (range.start * 4) as u64;
        queue.write_buffer(buffer, offset, bytemuck::cast_slice(&indices[range]));
    }
}

/// A mesh on its way to the GPU: its buffers made at the start (the limits checked before any
/// copy), then written a slice at a time.
pub struct MeshUpload {
    buffers: MeshBuffers,
    vertices_written: usize,
    indices_written: usize,
}

impl MeshUpload {
    /// Makes the buffers for `mesh`; refuses, naming the limit, what the device cannot hold.
    pub fn begin(device: &wgpu::Device, mesh: &Mesh) -> Result<Self, String> {
        Ok(Self {
            buffers: MeshBuffers::new(device, mesh)?,
            vertices_written: 0,
            indices_written: 0,
        })
    }

    /// Writes slices of `mesh` (the one given to `begin`; vertices first, then indices) until
    /// `budget` has passed, at least one slice; returns whether the whole mesh is written.
    pub fn step(
        &mut self,
        queue: &wgpu::Queue,
        mesh: &Mesh,
        guides: Option<&[Guide]>,
        budget: Duration,
    ) -> bool {
        let started = Instant::now();
        loop {
            let (v, i) = (self.vertices_written, self.indices_written);
            if v < mesh.positions.len() {
                let end = (v + SLICE_VERTICES).min(mesh.positions.len());
                write_vertices(queue, &self.buffers.vertex, mesh, guides, v..end);
                self.vertices_written = end;
            } else if i < mesh.indices.len() {
                let end = (i + SLICE_INDICES).min(mesh.indices.len());
                write_indices(queue, &self.buffers.index, &mesh.indices, i..end);
                self.indices_written = end;
            }
            if self.is_done(mesh) {
                return true;
            }
            if started.elapsed() >= budget {
                return false;
            }
        }
    }

    fn is_done(&self, mesh: &Mesh) -> bool {
        self.vertices_written >= mesh.positions.len() && self.indices_written >= mesh.indices.len()
    }

    /// The part written so far, by bytes, in [0, 1].
    pub fn fraction(&self, mesh: &Mesh) -> f32 {
        let vertex = std::mem::size_of::<SurfaceVertex>();
        let total = mesh.positions.len() * vertex + mesh.indices.len() * 4;
        let done = self.vertices_written * vertex + self.indices_written * 4;
        if total == 0 {
            1.0
        } else {
            done as f32 / total as f32
        }
    }

    /// The written buffers (call once `step` returned true).
    pub fn finish(self) -> MeshBuffers {
        self.buffers
    }
}
