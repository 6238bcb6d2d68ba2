//! A pass's uniform blocks alone in their bind group: the layout, the buffers (sized from the
//! Rust twins of the WGSL structs, written before each draw) and the bind group that joins them.

pub struct UniformBinding {
    pub layout: wgpu::BindGroupLayout,
    /// Binding i's buffer.
    pub buffers: Vec<wgpu::Buffer>,
    pub bind_group: wgpu::BindGroup,
}

impl UniformBinding {
    /// A binding 0 of `T`'s size, seen by the `visibility` stages.
    pub fn new<T: bytemuck::Pod>(
        device: &wgpu::Device,
        label: &str,
        visibility: wgpu::ShaderStages,
    ) -> Self {
        Self::with_sizes(
            device,
            label,
            visibility,
            &[std::mem::size_of::<T>() as u64],
        )
    }

    /// Bindings 0, 1, … of these sizes, seen by the `visibility` stages.
    pub fn with_sizes(
        device: &wgpu::Device,
        label: &str,
        visibility: wgpu::ShaderStages,
        sizes: &[u64],
    ) -> Self {
        let entries: Vec<_> = (0..sizes.len() as u32)
            .map(|binding| wgpu::BindGroupLayoutEntry {
                binding,
                visibility,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            })
            .collect();
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries: &entries,
        });
        let buffers: Vec<wgpu::Buffer> = (sizes.iter())
            .map(|&size| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            })
            .collect();
        let entries: Vec<_> = (buffers.iter().enumerate())
            .map(|(binding, buffer)| wgpu::BindGroupEntry {
                binding: binding as u32,
                resource: buffer.as_entire_binding(),
            })
            .collect();
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &layout,
            entries: &entries,
        });
        Self {
            layout,
            buffers,
            bind_group,
        }
    }

    /// Writes binding 0.
    pub fn write<T: bytemuck::Pod>(&self, queue: &wgpu::Queue, value: &T) {
        self.write_at(queue, 0, value);
    }

    /// Writes binding `binding`.
    pub fn write_at<T: bytemuck::Pod>(&self, queue: &wgpu::Queue, binding: usize, value: &T) {
        queue.write_buffer(&self.buffers[binding], 0, bytemuck::bytes_of(value));
    }
}
