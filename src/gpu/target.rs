//! The offscreen target the noise is drawn into: raw values (R32Float, read back by the CLI, the
//! tests and `readPixels()`) and their colour-mapped view (sRGB, shown by egui, saved as PNG).

pub const RAW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;
pub const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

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
