//! Copies a texture into a mappable buffer and hands its bytes back once the GPU is done:
//! blocking on native (`wait`), or polled each frame (`try_take`), which is all the browser allows.

use std::sync::{Arc, Mutex};

type MapResult = Arc<Mutex<Option<Result<(), String>>>>;

pub struct Readback {
    buffer: wgpu::Buffer,
    pub width: u32,
    pub height: u32,
    bytes_per_pixel: u32,
    padded_bytes_per_row: u32,
    mapped: MapResult,
}

impl Readback {
    /// Encodes and submits the copy of the whole `texture` and asks for the map.
    pub fn start(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture) -> Self {
        Self::start_region(
            device,
            queue,
            texture,
            [0, 0],
            [texture.width(), texture.height()],
        )
    }

    /// The same for the `size` pixels at `origin` (4 bytes per pixel formats).
    pub fn start_region(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        texture: &wgpu::Texture,
        origin: [u32; 2],
        size: [u32; 2],
    ) -> Self {
        let [width, height] = size;
        let bytes_per_pixel = texture.format().block_copy_size(None).unwrap_or(4);
        let unpadded = width * bytes_per_pixel;
        let padded_bytes_per_row = unpadded.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_bytes_per_row) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d {
                    x: origin[0],
                    y: origin[1],
                    z: 0,
                },
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_bytes_per_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([encoder.finish()]);
        let mapped = request_map(&buffer);
        Self {
            buffer,
            width,
            height,
            bytes_per_pixel,
            padded_bytes_per_row,
            mapped,
        }
    }

    /// The tightly packed bytes, once mapped; None while the GPU is still busy.
    pub fn try_take(&self) -> Option<Result<Vec<u8>, String>> {
        let state = self.mapped.lock().ok()?.clone()?;
        Some(state.and_then(|()| self.unpad()))
    }

    /// Blocks until the copy is done (native; on the web use `try_take` each frame).
    pub fn wait(self, device: &wgpu::Device) -> Result<Vec<u8>, String> {
        block_until_mapped(device, &self.mapped)?;
        self.try_take()
            .unwrap_or_else(|| Err("the read-back was not mapped".into()))
    }

    fn unpad(&self) -> Result<Vec<u8>, String> {
        let data = self
            .buffer
            .get_mapped_range(..)
            .map_err(|e| e.to_string())?;
        let row = (self.width * self.bytes_per_pixel) as usize;
        let mut out = Vec::with_capacity(row * self.height as usize);
        for chunk in data
            .chunks(self.padded_bytes_per_row as usize)
            .take(self.height as usize)
        {
            out.extend_from_slice(&chunk[..row]);
        }
        drop(data);
        self.buffer.unmap();
        Ok(out)
    }
}

/// Asks for the whole of `buffer` to be mapped for reading; the slot returned holds the outcome
/// once the GPU is done.
fn request_map(buffer: &wgpu::Buffer) -> MapResult {
    let mapped: MapResult = Arc::default();
    let slot = mapped.clone();
    buffer
        .slice(..)
        .map_async(wgpu::MapMode::Read, move |result| {
            if let Ok(mut slot) = slot.lock() {
                *slot = Some(result.map_err(|e| e.to_string()));
            }
        });
    mapped
}

/// How long a blocking read-back waits for the GPU before it gives up.
const WAIT_LIMIT: std::time::Duration = std::time::Duration::from_secs(120);

/// Polls `device` until the map callback has filled `mapped` (native only). The callback runs in
/// whichever thread's poll sees the copy done: with another thread polling the same device it
/// may run there, after this thread's poll returned, so one poll is not enough.
fn block_until_mapped(device: &wgpu::Device, mapped: &MapResult) -> Result<(), String> {
    let started = web_time::Instant::now();
    loop {
        if mapped.lock().map_err(|e| e.to_string())?.is_some() {
            return Ok(());
        }
        let left = WAIT_LIMIT.saturating_sub(started.elapsed());
        if left.is_zero() {
            return Err(format!(
                "the GPU did not finish in {} s",
                WAIT_LIMIT.as_secs()
            ));
        }
        device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: Some(left),
            })
            .map_err(|e| format!("waiting for the GPU: {e}"))?;
        if mapped.lock().map_err(|e| e.to_string())?.is_none() {
            std::thread::yield_now();
        }
    }
}

/// The whole of a `MAP_READ` buffer once the GPU has written it (native: blocks, as
/// [`Readback::wait`] does), unmapped again after.
pub fn read_mapped(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, String> {
    let mapped = request_map(buffer);
    block_until_mapped(device, &mapped)?;
    let outcome = mapped.lock().map_err(|e| e.to_string())?.clone();
    outcome.unwrap_or_else(|| Err("the buffer was not mapped".into()))?;
    let bytes = buffer
        .get_mapped_range(..)
        .map_err(|e| e.to_string())?
        .to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// What the surface pass clears its raw target to where no surface is hit (no noise value comes
/// near it); read back as NaN.
pub const NO_SURFACE: f32 = f32::MAX;

/// Little-endian f32 values from read-back bytes, [`NO_SURFACE`] as NaN.
pub fn to_f32(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .map(|v| if v == NO_SURFACE { f32::NAN } else { v })
        .collect()
}
