//! The offscreen target the noise is drawn into: raw values (R32Float, read back by the CLI, the
//! tests and `readPixels()`) and their colour-mapped view (shown by egui, saved as PNG).

pub const RAW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
/// sRGB-encoded bytes that the shaders encode themselves (`linear_to_srgb`), in a plain Unorm
/// texture: egui's renderer takes every texture's values as sRGB-encoded, so an
/// `Rgba8UnormSrgb` texture, which it samples decoded to linear, showed twice darkened (the
/// page's mean grey was 64 where the display mapping puts 128). The bytes are the same PNG bytes.
pub const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The depth of the 3D views (surface, samples).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

pub struct NoiseTarget {
    pub width: u32,
    pub height: u32,
    pub raw: wgpu::Texture,
    pub raw_view: wgpu::TextureView,
    pub colour: wgpu::Texture,
    pub colour_view: wgpu::TextureView,
}

impl NoiseTarget {
    /// A target of at least 1 × 1 and at most the device's largest texture.
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let (width, height) = clamp_size(device, width, height);
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::TEXTURE_BINDING;
        let raw = texture_2d(device, "noise raw", [width, height], RAW_FORMAT, usage);
        let colour = texture_2d(
            device,
            "noise colour",
            [width, height],
            COLOUR_FORMAT,
            usage,
        );
        let raw_view = raw.create_view(&Default::default());
        let colour_view = colour.create_view(&Default::default());
        Self {
            width,
            height,
            raw,
            raw_view,
            colour,
            colour_view,
        }
    }
}

/// A size of at least 1 × 1 and at most the device's largest texture.
pub fn clamp_size(device: &wgpu::Device, width: u32, height: u32) -> (u32, u32) {
    let max = device.limits().max_texture_dimension_2d;
    (width.clamp(1, max), height.clamp(1, max))
}

/// A plain 2D texture of one mip level, as the render targets use.
pub fn texture_2d(
    device: &wgpu::Device,
    label: &str,
    [width, height]: [u32; 2],
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// The most pixels one submission draws: a larger draw is split into horizontal bands, each its
/// own render pass and submission, so that no single piece of GPU work runs for long (a driver's
/// watchdog resets a device whose submission runs for seconds; an 8192² surface render on a
/// software adapter would be one draw of minutes).
pub const MAX_BAND_PIXELS: u32 = 1 << 20;

/// The bands (first row, rows) that cover a `width` × `height` target, each at most
/// [`MAX_BAND_PIXELS`] (and at least one row).
pub fn bands(width: u32, height: u32) -> impl Iterator<Item = (u32, u32)> {
    let rows = (MAX_BAND_PIXELS / width.max(1)).max(1);
    (0..height)
        .step_by(rows as usize)
        .map(move |y| (y, rows.min(height - y)))
}

/// The 3D views' depth test: the nearest fragment wins.
pub fn depth_test() -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(true),
        depth_compare: Some(wgpu::CompareFunction::Less),
        stencil: Default::default(),
        bias: Default::default(),
    }
}

/// A depth attachment cleared to the far plane and not kept: each pass draws its depth anew.
pub fn cleared_depth(view: &wgpu::TextureView) -> wgpu::RenderPassDepthStencilAttachment<'_> {
    wgpu::RenderPassDepthStencilAttachment {
        view,
        depth_ops: Some(wgpu::Operations {
            load: wgpu::LoadOp::Clear(1.0),
            store: wgpu::StoreOp::Discard,
        }),
        stencil_ops: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_cover_the_target_once_within_the_budget() {
        for (w, h) in [
            (1, 1),
            (640, 480),
            (1024, 1024),
            (8192, 8192),
            (5000, 7),
            (3, 100_000),
        ] {
            let all: Vec<(u32, u32)> = bands(w, h).collect();
            assert_eq!(all.first().map(|b| b.0), Some(0));
            assert!(
                all.windows(2).all(|p| p[0].0 + p[0].1 == p[1].0),
                "{w}x{h}: gaps"
            );
            let last = all.last().unwrap();
            assert_eq!(last.0 + last.1, h);
            assert!(
                all.iter().all(|b| b.1 * w <= MAX_BAND_PIXELS.max(w)),
                "{w}x{h}"
            );
        }
        assert_eq!(bands(1024, 1024).count(), 1);
        assert_eq!(bands(8192, 8192).count(), 64);
    }
}
