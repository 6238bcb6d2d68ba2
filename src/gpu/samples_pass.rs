//! The samples pass: the Poisson-disk samples as spheres of radius r/2 and the box's edges,
//! drawn with an orbit camera into an offscreen colour + depth target (shaders/samples.wgsl).
//! Vertex buffers only, so it runs on WebGL2 too.

use super::camera::OrbitCamera;
use super::shaders;
use super::target::{
    COLOUR_FORMAT, DEPTH_FORMAT, clamp_size, cleared_depth, depth_test, texture_2d,
};
use super::uniform::UniformBinding;
use wgpu::util::DeviceExt;

/// shaders/samples.wgsl `Camera`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct CameraUniform {
    view_proj: [[f32; 4]; 4],
    right: [f32; 4],
    up: [f32; 4],
}

/// The colour (sRGB, shown by egui) and depth targets of the samples view.
pub struct SamplesTarget {
    pub width: u32,
    pub height: u32,
    pub colour: wgpu::Texture,
    pub colour_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
}

impl SamplesTarget {
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let (width, height) = clamp_size(device, width, height);
        let make = |label, format, usage| texture_2d(device, label, [width, height], format, usage);
        let colour = make(
            "samples colour",
            COLOUR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = make(
            "samples depth",
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let colour_view = colour.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        Self {
            width,
            height,
            colour,
            colour_view,
            depth_view,
        }
    }
}

/// One sample as the vertex shader reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SampleInstance {
    pub position: [f32; 3],
    pub weight: f32,
}

pub struct SamplesPass {
    spheres: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
    uniform: UniformBinding,
    instances: Option<(wgpu::Buffer, u32)>,
    box_lines: Option<wgpu::Buffer>,
}

impl SamplesPass {
    pub fn new(device: &wgpu::Device) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("samples.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::samples_module().into()),
        });
        let uniform = UniformBinding::new::<CameraUniform>(
            device,
            "samples camera",
            wgpu::ShaderStages::VERTEX,
        );
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("samples"),
            bind_group_layouts: &[Some(&uniform.layout)],
            immediate_size: 0,
        });
        let depth = Some(depth_test());
        let pipeline =
            |label, vs, fs, buffers: &[Option<wgpu::VertexBufferLayout<'_>>], topology| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(label),
                    layout: Some(&pipeline_layout),
                    vertex: wgpu::VertexState {
                        module: &module,
                        entry_point: Some(vs),
                        compilation_options: Default::default(),
                        buffers,
                    },
                    primitive: wgpu::PrimitiveState {
                        topology,
                        ..Default::default()
                    },
                    depth_stencil: depth.clone(),
                    multisample: Default::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &module,
                        entry_point: Some(fs),
                        compilation_options: Default::default(),
                        targets: &[Some(COLOUR_FORMAT.into())],
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            };
        let instance_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<SampleInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32],
        };
        let line_layout = wgpu::VertexBufferLayout {
            array_stride: 12,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3],
        };
        let spheres = pipeline(
            "samples spheres",
            "vs_sphere",
            "fs_sphere",
            &[Some(instance_layout)],
            wgpu::PrimitiveTopology::TriangleList,
        );
        let lines = pipeline(
            "samples box",
            "vs_line",
            "fs_line",
            &[Some(line_layout)],
            wgpu::PrimitiveTopology::LineList,
        );
        Self {
            spheres,
            lines,
            uniform,
            instances: None,
            box_lines: None,
        }
    }

    /// Replaces the samples drawn (called when a sample set is finished, not per frame).
    pub fn upload(
        &mut self,
        device: &wgpu::Device,
        samples: &[SampleInstance],
        box_size: [f32; 3],
    ) {
        self.instances = (!samples.is_empty()).then(|| {
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("sample instances"),
                contents: bytemuck::cast_slice(samples),
                usage: wgpu::BufferUsages::VERTEX,
            });
            (buffer, samples.len() as u32)
        });
        let [x, y, z] = box_size;
        let corner = |i: u32| {
            [
                if i & 1 != 0 { x } else { 0.0 },
                if i & 2 != 0 { y } else { 0.0 },
                if i & 4 != 0 { z } else { 0.0 },
            ]
        };
        let mut lines = Vec::new();
        for a in 0..8u32 {
            for bit in [1, 2, 4] {
                if a & bit == 0 {
                    lines.push(corner(a));
                    lines.push(corner(a | bit));
                }
            }
        }
        self.box_lines = Some(
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("box edges"),
                contents: bytemuck::cast_slice(&lines),
                usage: wgpu::BufferUsages::VERTEX,
            }),
        );
    }

    pub fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &SamplesTarget,
        camera: &OrbitCamera,
        sphere_radius: f32,
    ) {
        let (view_proj, right, up) = camera.matrices(target.width as f32 / target.height as f32);
        let uniform = CameraUniform {
            view_proj,
            right: [right[0], right[1], right[2], sphere_radius],
            up: [up[0], up[1], up[2], 0.0],
        };
        self.uniform.write(queue, &uniform);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("samples"),
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("samples"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target.colour_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        // sRGB-encoded (COLOUR_FORMAT), as the surface view's.
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: 0.1,
                            g: 0.11,
                            b: 0.14,
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(cleared_depth(&target.depth_view)),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.uniform.bind_group, &[]);
            if let Some(lines) = &self.box_lines {
                pass.set_pipeline(&self.lines);
                pass.set_vertex_buffer(0, lines.slice(..));
                pass.draw(0..24, 0..1);
            }
            if let Some((buffer, count)) = &self.instances {
                pass.set_pipeline(&self.spheres);
                pass.set_vertex_buffer(0, buffer.slice(..));
                pass.draw(0..6, 0..*count);
            }
        }
        queue.submit([encoder.finish()]);
    }
}
