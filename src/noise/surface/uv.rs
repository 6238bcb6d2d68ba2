//! The usual way, for comparison: the plane's 2D noise (eq. 4 on the plane's impulse grid, the
//! plane view's own noise) at `uv_scale` × the mesh's texture coordinates, filtered by the pixel's
//! footprint in texture space (J from the screen derivatives of the texture coordinates, as a
//! GPU's texture sampling does). What is left to differ from the setup-free noise is the map:
//! its distortion (features squeezed where it shrinks, as at a sphere's poles) and its seams (a
//! jump where it cuts the surface). `shaders/surface_uv.wgsl` is its twin.

use super::frame::dot;
use super::{Fragment, SurfaceGradient, SurfaceNoise, SurfaceValue, tangent_jacobian};
use crate::noise::kernel::{FilteredKernel, KernelShape, Sym2};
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

/// What the texture method reads at a fragment: the point's place in the plane's cells, the
/// kernel filtered by the footprint in texture space, and the texture Jacobian (screen to noise
/// pixels, columns x and y, as Sym2::footprint takes it).
struct TextureLookup {
    cell: [i32; 2],
    frac: [f32; 2],
    kernel: FilteredKernel,
    texture: [[f32; 2]; 2],
}

impl SurfaceNoise {
    /// The texture-coordinate noise at a fragment (shaders/surface_uv.wgsl `uv_value`).
    pub(super) fn uv_value(&self, f: &Fragment, unfiltered: bool) -> SurfaceValue {
        let l = self.texture_lookup(f, unfiltered);
        let sum = self.plane().plane_noise(l.cell, l.frac, &l.kernel);
        self.texture_value(f, sum, l.kernel.contrast, l.texture)
    }

    /// The same value, bit for bit (the plane's gradient sums in the value's loop), and its
    /// gradient on the surface by the chain rule ([`texture_gradient`]; shaders/surface_uv.wgsl
    /// `uv_value` with `want_gradient`).
    pub(super) fn uv_gradient(&self, f: &Fragment, unfiltered: bool) -> SurfaceGradient {
        let l = self.texture_lookup(f, unfiltered);
        let g = self.plane().plane_noise_gradient(l.cell, l.frac, &l.kernel);
        SurfaceGradient {
            value: self.texture_value(f, g.value, l.kernel.contrast, l.texture),
            gradient: texture_gradient(l.texture, f.dp, g.re),
        }
    }

    fn texture_lookup(&self, f: &Fragment, unfiltered: bool) -> TextureLookup {
        let scale = self.uv_scale;
        let x = [scale * f.uv[0], scale * f.uv[1]];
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
        TextureLookup {
            cell,
            frac,
            kernel,
            texture,
        }
    }

    /// A texture method's value at a fragment from its sum (the distortion from the texture
    /// Jacobian over the tangent one).
    pub(super) fn texture_value(
        &self,
        f: &Fragment,
        sum: [f32; 2],
        contrast: f32,
        texture: [[f32; 2]; 2],
    ) -> SurfaceValue {
        let (t, b) = self.frame(f.normal, &f.guide);
        SurfaceValue {
            sum,
            visits: 0,
            contrast,
            distortion: texture_stretch(&self.shape, texture, tangent_jacobian(f.dp, t, b)),
        }
    }
}

/// The gradient on the surface of a noise n(X) read at X = uv_scale · uv, from its gradient
/// `plane` in X: with Jp = [dp/dx dp/dy] (3 × 2) and T = uv_scale [duv/dx duv/dy] (`texture`,
/// rows u and v), a screen step e moves the point by Jp e and X by T e, so the gradient G on the
/// surface (in the span of Jp) has Jpᵀ G = Tᵀ ∇_X n: G = Jp c, (JpᵀJp) c = Tᵀ ∇_X n. Where
/// JpᵀJp is singular (a view edge-on, a point footprint), or nearly (|JpᵀJp| ≤ 1e-6 gxx gyy:
/// dp/dx and dp/dy within 0.06° of parallel), 0 (shaders/surface_uv.wgsl `texture_gradient`).
pub fn texture_gradient(texture: [[f32; 2]; 2], dp: [[f32; 3]; 2], plane: [f32; 2]) -> [f32; 3] {
    let rhs = [
        texture[0][0] * plane[0] + texture[1][0] * plane[1],
        texture[0][1] * plane[0] + texture[1][1] * plane[1],
    ];
    let (gxx, gxy, gyy) = (dot(dp[0], dp[0]), dot(dp[0], dp[1]), dot(dp[1], dp[1]));
    let det = gxx * gyy - gxy * gxy;
    // NaN fails the comparison too (an infinite footprint).
    let regular = det > 1e-6 * gxx * gyy;
    if !regular {
        return [0.0; 3];
    }
    let c = [
        (gyy * rhs[0] - gxy * rhs[1]) / det,
        (gxx * rhs[1] - gxy * rhs[0]) / det,
    ];
    std::array::from_fn(|i| dp[0][i] * c[0] + dp[1][i] * c[1])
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
