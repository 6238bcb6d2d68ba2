//! The usual way, for comparison: the plane's 2D noise (eq. 4 on the plane's impulse grid, the
//! plane view's own noise) at `uv_scale` × the mesh's texture coordinates, filtered by the pixel's
//! footprint in texture space (J from the screen derivatives of the texture coordinates, as a
//! GPU's texture sampling does). What is left to differ from the setup-free noise is the map:
//! its distortion (features squeezed where it shrinks, as at a sphere's poles) and its seams (a
//! jump where it cuts the surface). `shaders/surface_uv.wgsl` is its twin.

use super::frame::dot;
use super::{Fragment, SurfaceNoise, SurfaceValue, tangent_jacobian};
use crate::noise::kernel::{KernelShape, Sym2};
use crate::noise::params::{Filtering, Kernel};

/// The largest distortion reported: where the map or the view degenerates (a silhouette, a
/// collapsed triangle) the ratio is capped here rather than infinite.
pub const DISTORTION_MAX: f32 = 1024.0;

/// The plane's cell and the point's place in it for a point `x` of the plane in noise pixels:
/// the kernel's frame y = A x in cells of r (`PlaneNoise::view_cells`, in f32 as on the GPU).
pub fn texture_cell(shape: &KernelShape, x: [f32; 2]) -> ([i32; 2], [f32; 2]) {
    let (u, v) = shape.to_kernel_frame(x[0], x[1]);
    let cell = [u / shape.radius, v / shape.radius];
    let base = [cell[0].floor(), cell[1].floor()];
    (
        [base[0] as i32, base[1] as i32],
        [cell[0] - base[0], cell[1] - base[1]],
    )
}

/// How much a map of Jacobian `texture` (screen to noise pixels: columns x, y) over `surface`
/// (screen to the tangent plane, `tangent_jacobian`) multiplies the kernel's frequency on the
/// surface: with J = texture · surface⁻¹ (tangent plane to texture) the surface sees the
/// frequency Jᵀ f, so |Jᵀ ω̂| for the oriented kernels and √(½ |J|²_F), the RMS over directions,
/// for the isotropic and cosine ones. Capped at [`DISTORTION_MAX`].
pub fn texture_stretch(shape: &KernelShape, texture: [[f32; 2]; 2], surface: [[f32; 2]; 2]) -> f32 {
    let det = surface[0][0] * surface[1][1] - surface[0][1] * surface[1][0];
    // NaN fails the comparison: a map that degenerates reads as the cap.
    let regular = det.abs() > 1e-30;
    if !regular {
        return DISTORTION_MAX;
    }
    // w = S⁻ᵀ Tᵀ e: the surface frequency of texture frequency e.
    let through = |e: [f32; 2]| {
        let v = [
            texture[0][0] * e[0] + texture[1][0] * e[1],
            texture[0][1] * e[0] + texture[1][1] * e[1],
        ];
        let w = [
            (surface[1][1] * v[0] - surface[1][0] * v[1]) / det,
            (-surface[0][1] * v[0] + surface[0][0] * v[1]) / det,
        ];
        w[0] * w[0] + w[1] * w[1]
    };
    let squared = match shape.kernel {
        Kernel::Gabor | Kernel::Anisotropic => through([shape.cos_omega0, shape.sin_omega0]),
        Kernel::Isotropic | Kernel::Cosine => 0.5 * (through([1.0, 0.0]) + through([0.0, 1.0])),
    };
    squared.sqrt().min(DISTORTION_MAX)
}

impl SurfaceNoise {
    /// The texture-coordinate noise at a fragment (shaders/surface_uv.wgsl `uv_value`).
    pub(super) fn uv_value(&self, f: &Fragment, unfiltered: bool) -> SurfaceValue {
        let scale = self.uv_scale;
        let x = [scale * f.uv[0], scale * f.uv[1]];
        // Screen to noise pixels, columns x and y, as Sym2::footprint takes it.
        let texture = [
            [scale * f.duv[0][0], scale * f.duv[1][0]],
            [scale * f.duv[0][1], scale * f.duv[1][1]],
        ];
        let kernel = if unfiltered {
            KernelShape {
                filtering: Filtering::None,
                ..self.shape
            }
            .filter(Sym2::ZERO)
        } else {
            self.shape
                .filter(Sym2::footprint(texture, self.shape.filter_width))
        };
        let (cell, frac) = texture_cell(&self.shape, x);
        let sum = self.plane().plane_noise(cell, frac, &kernel);
        let (t, b) = self.frame(f.normal, &f.guide);
        SurfaceValue {
            sum,
            visits: 0,
            contrast: kernel.contrast,
            distortion: texture_stretch(&self.shape, texture, tangent_jacobian(f.dp, t, b)),
        }
    }
}

/// The texture coordinates' screen derivatives that a map with gradient `gradient` (∇u, ∇v in
/// object space) gives a fragment whose point moves by `dp` per pixel: duv = ∇uv · dp.
pub fn uv_derivatives(gradient: [[f32; 3]; 2], dp: [[f32; 3]; 2]) -> [[f32; 2]; 2] {
    dp.map(|d| [dot(gradient[0], d), dot(gradient[1], d)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::Params;

    #[test]
    fn a_map_that_scales_by_two_doubles_the_frequency() {
        let shape = KernelShape::new(&Params::default());
        let surface = [[1.0, 0.0], [0.0, 1.0]];
        let same = texture_stretch(&shape, [[1.0, 0.0], [0.0, 1.0]], surface);
        assert!((same - 1.0).abs() < 1e-6, "{same}");
        let twice = texture_stretch(&shape, [[2.0, 0.0], [0.0, 2.0]], surface);
        assert!((twice - 2.0).abs() < 1e-6, "{twice}");
        // Squeezed along x only: ω0 = π/4 sees √((4 + 1)/2).
        let along_x = texture_stretch(&shape, [[2.0, 0.0], [0.0, 1.0]], surface);
        assert!((along_x - 2.5f32.sqrt()).abs() < 1e-5, "{along_x}");
        assert_eq!(
            texture_stretch(&shape, surface, [[0.0; 2]; 2]),
            DISTORTION_MAX
        );
    }

    #[test]
    fn texture_cells_split_the_point_exactly() {
        let shape = KernelShape::new(&Params::default());
        let (cell, frac) = texture_cell(&shape, [100.0, -30.0]);
        let r = shape.radius;
        assert!((((cell[0] as f32) + frac[0]) * r - 100.0).abs() < 1e-3);
        assert!((((cell[1] as f32) + frac[1]) * r + 30.0).abs() < 1e-3);
        assert!(frac.iter().all(|f| (0.0..1.0).contains(f)));
    }
}
