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
    bands_of(width, height, MAX_BAND_PIXELS)
}

/// The impulses per cell that [`MAX_BAND_PIXELS`] is sized for: the reference demo's 64 per
/// kernel support, 64/π per cell of r.
pub const REFERENCE_IMPULSES_PER_CELL: f32 = 64.0 / std::f32::consts::PI;

/// The bands of a plane whose cells hold `impulses_per_cell` on average: a pixel's work grows
/// with the impulses it visits (9 cells' worth), so a band holds [`MAX_BAND_PIXELS`] scaled by
/// the reference's impulses over these (never more pixels than that: a light noise keeps the
/// usual bands). A fitted table of lobes of different widths holds up to
/// `noise::lobes::MAX_MEAN_PER_CELL` (96) per cell of the widest lobe: about 4.7 times the
/// reference's, in bands 4.7 times smaller.
pub fn bands_for_impulses(
    width: u32,
    height: u32,
    impulses_per_cell: f32,
) -> impl Iterator<Item = (u32, u32)> {
    // At the reference (within rounding: the mean comes back from exp(-mean) in f32), fewer,
    // or NaN: the usual bands.
    let heavier = impulses_per_cell > REFERENCE_IMPULSES_PER_CELL * (1.0 + 1e-3);
    let scale = if heavier {
        REFERENCE_IMPULSES_PER_CELL / impulses_per_cell
    } else {
        1.0
    };
    bands_of(width, height, (MAX_BAND_PIXELS as f32 * scale) as u32)
}

fn bands_of(width: u32, height: u32, pixels: u32) -> impl Iterator<Item = (u32, u32)> {
    let rows = (pixels / width.max(1)).max(1);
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

    #[test]
    fn bands_shrink_with_the_impulses_a_pixel_visits() {
        let rows = |impulses: f32| bands_for_impulses(1024, 4096, impulses).next().unwrap().1;
        assert_eq!(rows(REFERENCE_IMPULSES_PER_CELL), 1024);
        // The default noise's mean as the pass reads it back from exp(-N/π) in f32.
        let default = -(-64.0f32 / std::f32::consts::PI).exp().ln();
        assert_eq!(rows(default), 1024);
        // Fewer impulses than the reference: the usual bands, never larger.
        assert_eq!(rows(1.0), 1024);
        // The most a table of lobes may hold per cell: 96, 4.7 times the reference.
        let most = rows(96.0);
        assert_eq!(most, (1024.0 * REFERENCE_IMPULSES_PER_CELL / 96.0) as u32);
        assert_eq!(rows(f32::NAN), 1024);
        assert_eq!(rows(0.0), 1024);
        let all: Vec<_> = bands_for_impulses(1024, 4096, 96.0).collect();
        assert_eq!(all.iter().map(|b| b.1).sum::<u32>(), 4096);
    }
}
