//! The kernel's uniform block, shared by the plane and surface passes: shaders/noise.wgsl
//! `KernelShape`, field for field (tests/it/gpu/shaders.rs checks the layout through naga).

use crate::noise::kernel::KernelShape;

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct KernelShapeUniform {
    pub magnitude: f32,
    pub pi_a2: f32,
    pub f0: f32,
    pub cos_omega0: f32,
    pub sin_omega0: f32,
    pub radius: f32,
    pub aspect: f32,
    pub filter_width: f32,
    pub kernel: u32,
    pub truncation: u32,
    pub filtering: u32,
    pub _pad: u32,
}

impl From<&KernelShape> for KernelShapeUniform {
    fn from(k: &KernelShape) -> Self {
        Self {
            magnitude: k.magnitude,
            pi_a2: k.pi_a2,
            f0: k.f0,
            cos_omega0: k.cos_omega0,
            sin_omega0: k.sin_omega0,
            radius: k.radius,
            aspect: k.aspect,
            filter_width: k.filter_width,
            kernel: k.kernel.id(),
            truncation: k.truncation.id(),
            filtering: k.filtering.id(),
            _pad: 0,
        }
    }
}
