//! The orbit camera shared by the 3D passes: yaw and pitch around a target, at a distance.

use glam::Vec3;

/// An orbit camera around a point: yaw and pitch in radians, distance in scene units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: [f32; 3],
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
}

impl OrbitCamera {
    /// Around the origin (where meshes are centred), from `[yaw, pitch, distance]`: the surface
    /// view's `camera` setting.
    pub fn around_origin([yaw, pitch, distance]: [f32; 3]) -> Self {
        Self {
            target: [0.0; 3],
            yaw,
            pitch,
            distance,
        }
    }

    /// Looking at the centre of the box [0, size], from far enough to see all of it.
    pub fn framing(size: [f32; 3]) -> Self {
        let diagonal = Vec3::from(size).length();
        Self {
            target: (Vec3::from(size) * 0.5).into(),
            yaw: 0.6,
            pitch: 0.45,
            distance: 1.6 * diagonal,
        }
    }

    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::from(self.target) + self.distance * Vec3::new(cp * sy, sp, cp * cy)
    }

    /// The view-projection matrix (WebGPU clip space) and the camera's right and up axes.
    pub fn matrices(&self, aspect: f32) -> ([[f32; 4]; 4], [f32; 3], [f32; 3]) {
        let eye = self.eye();
        let target = Vec3::from(self.target);
        let view = glam::camera::rh::view::look_at_mat4(eye, target, Vec3::Y);
        // WebGPU's clip space is DirectX's: z in [0, 1], y up.
        let proj = glam::camera::rh::proj::directx::perspective(
            45f32.to_radians(),
            aspect.max(1e-3),
            self.distance * 0.01,
            // Past the object's far side wherever the camera is: meshes are scaled to
            // OBJECT_SIZE (256) around the origin, so 2 · 256 beyond the distance holds all of it
            // (at 10 · distance alone, a camera nearer than 13 units drew nothing).
            (self.distance * 10.0).max(self.distance + 2.0 * crate::noise::surface::OBJECT_SIZE),
        );
        let forward = (target - eye).normalize();
        let right = forward.cross(Vec3::Y).normalize();
        let up = right.cross(forward);
        ((proj * view).to_cols_array_2d(), right.into(), up.into())
    }
}
